/**
 * @file
 * Simonin's kinetic theory of the particle phase with laminar gas
 * (q_gp = 0, τ^t_gp = 0): reference paper Appendix A, design.md §6.
 */
#ifndef gyre_physics_kinetic_theory_h
#define gyre_physics_kinetic_theory_h

namespace gyre
{
  struct KineticTheoryInputs
  {
    double alpha_p;     ///< particle volume fraction
    double rho_p;       ///< [kg/m³]
    double d_p;         ///< [m]
    double e_c;         ///< restitution coefficient
    double q2p;         ///< particle agitation [m²/s²]
    double g0;          ///< radial distribution at contact
    double inverse_tau; ///< 1/τ^F_gp of the drag [1/s]
  };

  struct KineticTheoryOutputs
  {
    double pressure;        ///< P_p = (2/3) α_p ρ_p q2p [1 + 2 α_p g0 (1 + e_c)] [Pa]
    double bulk_viscosity;  ///< λ_p = (4/3) α_p² ρ_p d_p g0 (1 + e_c) √(2 q2p/(3π)) [Pa s]
    double inverse_tau_c;   ///< 1/τ_c = 4 g0 n_p d_p² √((2π/3) q2p), n_p = 6 α_p/(π d_p³)
    double nu_kinetic;      ///< ν_kin [m²/s]
    double nu_collisional;  ///< ν_col [m²/s]
    double viscosity;       ///< μ_p = α_p ρ_p (ν_kin + ν_col) [Pa s]
    double K_kinetic;       ///< K_kin [m²/s]
    double K_collisional;   ///< K_col [m²/s]
    double dissipation;     ///< α_p ρ_p (1 − e_c²) q2p / (3 τ_c) [W/m³]
  };

  /// All the kinetic-collisional closures at one state.
  KineticTheoryOutputs
  simonin_kinetic_theory(const KineticTheoryInputs &in);
} // namespace gyre

#endif
