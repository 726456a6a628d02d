/**
 * @file
 * The particles' wall condition of Johnson & Jackson (1987, J. Fluid Mech.
 * 176:67–93): a wall that the particles slide along, resisted by their
 * collisions with it and by Coulomb friction, and the flux of agitation
 * through it — what the slip produces less what inelastic wall collisions
 * dissipate. With Θ = 2 q2p / 3, the wall cell's α_p, g0 and p_c:
 *
 *     τ_w = C_s u_s + p_c tan δ_w u_s/|u_s|,  C_s = (π√3/6) φ' (α_p/α_max) ρ_p g0 √Θ,
 *     flux into the particles = C_s |u_s|² − (√3π/4)(1 − e_w²) (α_p/α_max) ρ_p g0 Θ^{3/2},
 *
 * φ' the specularity coefficient (0: a smooth wall), e_w the particle–wall
 * restitution coefficient and δ_w the wall friction angle.
 */
#ifndef gyre_physics_wall_condition_h
#define gyre_physics_wall_condition_h

namespace gyre
{
  /// The wall cell's state, as its closures see it.
  struct ParticleWallState
  {
    double alpha_p;             ///< α_p (floored, below α_max)
    double g0;                  ///< g0(α_p)
    double q2p;                 ///< q2p (floored) [m²/s²]
    double frictional_pressure; ///< p_c(α_p) [Pa]
  };

  /// The wall's resistance to a wall cell's pull, joined in series with the
  /// cell's own viscous conductance G = μ_p/d (d: the cell centre's distance
  /// from the wall). w is the tangential velocity relative to the wall that
  /// the traction of the half cell, G (w − u_s), acts on: the cell's own
  /// relative velocity less the part of the stress that the one-sided
  /// difference does not see (the solver's particle_wall_face()). That
  /// traction equals the wall's τ_w(u_s), u_s parallel to w.
  struct WallTraction
  {
    double slip;          ///< |u_s|, the slip at the wall [m/s] (0: stuck)
    double traction;      ///< |τ_w| [Pa]
    double slip_fraction; ///< |u_s| / |w| in [0, 1] (0: stuck; 1: free; at w = 0 its limit)
    double production;    ///< C_s u_s², the agitation the slip makes [W/m²]
  };

  class JohnsonJacksonWall
  {
  public:
    /// φ', e_w, δ_w [degrees], the particles' ρ_p and α_max.
    JohnsonJacksonWall(const double specularity,
                       const double wall_restitution,
                       const double wall_friction_angle,
                       const double rho_p,
                       const double alpha_max);

    /// C_s [kg/(m² s)].
    double
    slip_coefficient(const ParticleWallState &s) const;

    /// The dissipation by the wall's inelastic collisions [W/m²].
    double
    dissipation(const ParticleWallState &s) const;

    /// b with dissipation = b q2p^{3/2}.
    double
    dissipation_factor(const ParticleWallState &s) const;

    /// The slip and traction of a cell that pulls at |w| ≥ 0, G the cell's
    /// conductance μ_p/d > 0: stuck where G |w| ≤ p_c tan δ_w, else
    /// |u_s| = (G |w| − p_c tan δ_w)/(G + C_s).
    WallTraction
    traction(const ParticleWallState &s, const double conductance, const double w) const;

    double specularity, wall_restitution, tan_friction, rho_p, alpha_max;
  };
} // namespace gyre

#endif
