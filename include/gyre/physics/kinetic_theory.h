/**
 * @file
 * Simonin's kinetic theory of the particle phase with laminar gas
 * (q_gp = 0, τ^t_gp = 0): reference paper Appendix A, design.md §6.
 */
#ifndef gyre_physics_kinetic_theory_h
#define gyre_physics_kinetic_theory_h

#include <gyre/physics/dual_number.h>

namespace gyre
{
  /// The inputs in any number type: double for the solver, ADNumber for
  /// their derivatives.
  template <typename Number>
  struct BasicKineticTheoryInputs
  {
    Number alpha_p;     ///< particle volume fraction
    Number rho_p;       ///< [kg/m³]
    Number d_p;         ///< [m]
    Number e_c;         ///< restitution coefficient
    Number q2p;         ///< particle agitation [m²/s²]
    Number g0;          ///< radial distribution at contact
    Number inverse_tau; ///< 1/τ^F_gp of the drag [1/s]
    /// γ² = S:S/2 of the particles' strain S = ∇U + ∇Uᵀ − (2/3)(∇·U) I
    /// (γ is the rate of a simple shear) [1/s²], for the kinetic
    /// viscosity's anisotropy factor; 0 gives Simonin's ν_kin unchanged.
    Number shear_rate_squared = 0;
    Number dg0_dalpha         = 0; ///< dg0/dα_p, for ∂P_p/∂α_p
  };
  using KineticTheoryInputs = BasicKineticTheoryInputs<double>;

  template <typename Number>
  struct BasicKineticTheoryOutputs
  {
    Number pressure;        ///< P_p = (2/3) α_p ρ_p q2p [1 + 2 α_p g0 (1 + e_c)] [Pa]
    /// ∂P_p/∂α_p at fixed q2p = (2/3) ρ_p q2p [1 + 4 α_p g0 (1 + e_c)
    /// + 2 α_p² (dg0/dα_p)(1 + e_c)] [Pa]
    Number dpressure_dalpha;
    Number bulk_viscosity;  ///< λ_p = (4/3) α_p² ρ_p d_p g0 (1 + e_c) √(2 q2p/(3π)) [Pa s]
    Number inverse_tau_c;   ///< 1/τ_c = 4 g0 n_p d_p² √((2π/3) q2p), n_p = 6 α_p/(π d_p³)
    /// ν_kin = β ν⁰_kin [m²/s]: Simonin's ν⁰_kin = (q2p/3)(1 + α_p g0 Φ_c)
    /// / (1/τ^F + σ_c/(2 τ_c)) times the anisotropy factor β.
    Number nu_kinetic;
    /// β = 2/(1 + √(1 + 4x)), x = ν⁰_kin γ² τ_c/(σ_c q2p): the share of
    /// the kinetic stress's anisotropy, produced by the shear, that the
    /// collisions restore. Simonin's ν⁰_kin takes the kinetic stress as
    /// nearly isotropic where the shear works on it; but the cross-stream
    /// agitation R_22 that the shear turns into R_12 is refilled only by
    /// collisions, at the rate σ_c/τ_c, while the drag damps every R_ij
    /// alike. The balance of R_22 at constant anisotropy gives R_22 =
    /// β (2/3) q2p with β (P + σ_c q2p/τ_c) = σ_c q2p/τ_c and the
    /// production P = β ν⁰_kin γ²: the quadratic solved here. Dense (x →
    /// 0): β → 1, Simonin's ν_kin. Without collisions (α_p → 0, τ_c → ∞):
    /// β → 0, as the collisionless moment equations give: a shear cannot
    /// sustain agitation that only the drag relaxes.
    Number anisotropy;
    Number nu_collisional;  ///< ν_col [m²/s]
    Number viscosity;       ///< μ_p = α_p ρ_p (ν_kin + ν_col) [Pa s]
    Number K_kinetic;       ///< K_kin [m²/s]
    Number K_collisional;   ///< K_col [m²/s]
    Number dissipation;     ///< α_p ρ_p (1 − e_c²) q2p / (3 τ_c) [W/m³]
  };
  using KineticTheoryOutputs = BasicKineticTheoryOutputs<double>;

  /// All the kinetic-collisional closures at one state, for Number double
  /// or ADNumber (instantiated for these two).
  template <typename Number>
  BasicKineticTheoryOutputs<Number>
  simonin_kinetic_theory(const BasicKineticTheoryInputs<Number> &in);

  /// The same for doubles, as a plain function, so that a braced list of
  /// doubles, simonin_kinetic_theory({α_p, ρ_p, ...}), finds it.
  KineticTheoryOutputs
  simonin_kinetic_theory(const KineticTheoryInputs &in);
} // namespace gyre

#endif
