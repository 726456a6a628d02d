/**
 * @file
 * A manufactured solution of the whole two-fluid system: smooth fields of
 * α_p, U_g, U_p, p and q2p chosen in advance, and the sources that make
 * them an exact solution of the continuous equations that the solver
 * discretises (Two-fluid/Manufactured solution; doc/verification/v5-mms.md).
 *
 * The equations, per volume, in the form the solver discretises them
 * (k = g, p; the momentum in its non-conservative form, as the prediction
 * has it: Σ_f M_f (U_f − U_c) is ρ α U·∇U):
 *
 *   ∂α_k/∂t + ∇·(α_k U_k) = s_k,
 *   α_k ρ_k (∂U_k/∂t + U_k·∇U_k) = −α_k ∇p [− ∇Π] + α_k ρ_k g
 *       + ∇·τ_k − K (U_k − U_other) + S_k,
 *   α_p ρ_p (∂q2p/∂t + U_p·∇q2p) = ∇·(α_p ρ_p (K_kin + K_col) ∇q2p)
 *       + λ_p (∇·U_p)² + μ_p,kt S_p:S_p/2 − P_p ∇·U_p
 *       − 2 α_p ρ_p q2p/τ^F − α_p ρ_p (1 − e_c²) q2p/(3 τ_c) + S_q,
 *
 * with τ_k = μ_k (∇U + ∇Uᵀ) + (λ_k − (2/3) μ_k)(∇·U) I, μ_g = α_g μ_g,
 * λ_g = 0, μ_p the kinetic-collisional viscosity plus the friction's μ_f,
 * Π = P_p + p_c, K = α_p ρ_p/τ^F, the relative speed √(|U_p − U_g|² +
 * 2 q2p) in the drag. Every closure is the solver's own (physics/),
 * evaluated with forward-mode automatic differentiation (dual_number.h):
 * the sources are exact to round-off, derivatives of the closures included.
 * The sum s_g + s_p is the volume source of the pressure equation; α_g =
 * 1 − α_p carries the gas's part.
 *
 * The fields vanish (velocities) or have zero normal derivative (q2p) on
 * every wall: with w(x) a smooth envelope that is zero on the walls —
 * sin(π ξ) sin(π η) on the box (ξ, η its parallelogram coordinates), 1 −
 * r²/R² on the drum's disk, (1 − r²/R²) sin(π z/H) in the 3D cylinder
 * (Mesh/Type = cylinder) — U_k = U₀ w V_k(x, t) and q2p = q₀ (1 + w² Q(x,
 * t)), so walls at rest and zero q2p flux hold exactly. α_p spans about
 * 0.06 to 0.60: dilute, kinetic and frictional (α_min 0.5) at once.
 */
#ifndef gyre_solver_manufactured_solution_h
#define gyre_solver_manufactured_solution_h

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <gyre/mesh/composite_mesh.h>
#include <gyre/physics/drag.h>
#include <gyre/physics/friction.h>
#include <gyre/physics/particle_parameters.h>
#include <gyre/physics/radial_distribution.h>

#include <array>
#include <memory>
#include <string>

namespace gyre
{
  using namespace dealii;

  /// The sources of one point, per volume.
  template <int dim>
  struct ManufacturedSources
  {
    std::array<double, 2>         volume{};   ///< s_g, s_p [1/s]
    std::array<Tensor<1, dim>, 2> momentum{}; ///< S_g, S_p [N/m³]
    double                        agitation = 0; ///< S_q [W/m³]
  };

  /// What the manufactured solution needs of the case besides the mesh.
  struct ManufacturedModel
  {
    std::array<double, 2> density{};       ///< ρ_g, ρ_p
    double                gas_viscosity = 0; ///< μ_g
    Tensor<1, 3>          gravity;
    ParticleParameters    particles;
    /// "steady" (the fields do not change) or "unsteady" (they oscillate
    /// at `frequency`).
    std::string kind      = "steady";
    double      frequency = 2; ///< [rad/s], unsteady only
  };

  template <int dim>
  class ManufacturedSolution
  {
  public:
    /// The fields on the domain of `mesh` (Mesh/Type box or drum in 2D,
    /// cylinder in 3D).
    ManufacturedSolution(const MeshParameters &mesh, const ManufacturedModel &model);

    double
    alpha_p(const Point<dim> &x, const double t) const;
    /// Phase k's velocity (0 gas, 1 particles).
    Tensor<1, dim>
    velocity(const unsigned int k, const Point<dim> &x, const double t) const;
    double
    pressure(const Point<dim> &x, const double t) const;
    double
    q2p(const Point<dim> &x, const double t) const;

    ManufacturedSources<dim>
    sources(const Point<dim> &x, const double t) const;

    /// The fields in any number type (double, or a dual number for the
    /// sources' derivatives).
    template <typename Number>
    struct Fields
    {
      Number                                    alpha, pressure, q2p;
      std::array<std::array<Number, dim>, 2>    velocity;
    };
    template <typename Number>
    Fields<Number>
    fields(const std::array<Number, dim> &x, const Number &t) const;

  private:
    /// The fields at a point, in doubles.
    Fields<double>
    at(const Point<dim> &x, const double t) const;
    template <typename Number>
    Number
    envelope(const std::array<Number, dim> &x) const;

    ManufacturedModel                   model;
    bool                                disk = false;
    double                              radius = 0, width = 0, height = 0, skew = 0;
    Point<dim>                          center;
    double                              length = 0; ///< the domain's size
    std::unique_ptr<DragLaw>            drag;
    std::unique_ptr<RadialDistribution> g0;
    std::unique_ptr<FrictionModel>      friction;
  };
} // namespace gyre

#endif
