/**
 * @file
 * The particle phase of a two-fluid case, read from `subsection Particles`:
 * material, the closures chosen by name, and the initial state. Parsing
 * checks every value against the others (α_p0 < α_max, α_min < α_max,
 * 0 < e_c ≤ 1), so a bad file stops before any mesh is built.
 */
#ifndef gyre_physics_particle_parameters_h
#define gyre_physics_particle_parameters_h

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>

#include <gyre/physics/drag.h>
#include <gyre/physics/friction.h>
#include <gyre/physics/kinetic_theory.h>
#include <gyre/physics/radial_distribution.h>
#include <gyre/physics/wall_condition.h>

#include <algorithm>
#include <functional>
#include <memory>
#include <string>

namespace gyre
{
  using namespace dealii;

  struct ParticleParameters
  {
    double density     = 2500;   ///< ρ_p [kg/m³]
    double diameter    = 3e-3;   ///< d_p [m]
    double restitution = 0.9;    ///< e_c
    double alpha_max   = 0.64;   ///< packing limit
    double alpha_min   = 0.5;    ///< onset of friction
    double friction_F  = 0.05;   ///< Srivastava–Sundaresan F [Pa]
    double friction_r  = 2;
    double friction_s  = 5;
    double friction_angle = 25;  ///< φ [degrees]
    std::string drag                = "gobin";
    std::string radial_distribution = "lun-savage";
    std::string friction            = "srivastava-sundaresan";
    /// Initial volume fraction as written: a number or an expression of
    /// x, y (, z).
    std::string initial_alpha_expression = "0.44";
    /// Whether initial_alpha_expression is a plain number; then α_p at
    /// t = 0 is initial_alpha in every cell, exactly.
    bool   initial_alpha_uniform = true;
    double initial_alpha       = 0.44; ///< α_p at t = 0 where uniform
    double initial_temperature = 0;    ///< Θ0 = 2 q2p(0) / 3 [m²/s²]
    /// Floor of q2p in the closures' square roots only (q2p itself is kept
    /// positive by the scheme) [m²/s²].
    double agitation_floor = 1e-12;
    /// The q2p step's Newton iterations stop when the last change is below
    /// this fraction of the step's change of q2p.
    double agitation_tolerance = 1e-4;
    /// The face conductivity of q2p: the harmonic mean of α_p ρ_p times
    /// the mean of K (true), or the harmonic mean of α_p ρ_p K (false).
    bool conductivity_mass_harmonic = false;
    /// The face value of q2p in its convection: "first-order" (upwind, and
    /// the conduction's two-point part alone), "solu" or "solu-limited"
    /// (second order, the conduction's non-orthogonal part too;
    /// Particles/Agitation reconstruction).
    std::string agitation_reconstruction = "first-order";
    /// Whether ν_kin carries the anisotropy factor β of the kinetic
    /// stress (KineticTheoryOutputs::anisotropy); false is Simonin's.
    bool kinetic_anisotropy = false;
    /// Below this volume fraction a phase's momentum keeps this much mass
    /// and drag, and the closures and the q2p equation see this much
    /// (Particles/Residual volume fraction).
    double residual_alpha = 1e-6;
    /// The particles' wall condition on every wall: no slip (false), or
    /// Johnson & Jackson's partial slip (true; physics/wall_condition.h)
    /// with the three values below (Particles/Wall condition).
    bool   johnson_jackson_wall = false;
    double specularity          = 0.05; ///< φ'
    double wall_restitution     = 0.9;  ///< e_w
    double wall_friction_angle  = 0;    ///< δ_w [degrees]

    /// The α_p that the closures and the q2p equation see: α_p in
    /// [residual_alpha, α_max (1 − 1e-10)], so that every closure of a
    /// cell sees the same value.
    double
    closure_alpha(const double alpha_p) const
    {
      return closure_alpha<double>(alpha_p);
    }

    /// The same for Number double or ADNumber: std::clamp's choice,
    /// written out so that it takes a dual number (whose derivatives are
    /// zero where the bounds are chosen).
    template <typename Number>
    Number
    closure_alpha(const Number &alpha_p) const
    {
      const double low = residual_alpha, high = alpha_max * (1 - 1e-10);
      return alpha_p < low ? Number(low) : high < alpha_p ? Number(high) : alpha_p;
    }

    /// The kinetic theory's inputs of a cell: α_p as closure_alpha() gives
    /// it, q2p floored at agitation_floor, g0 and dg0/dα_p there, and the
    /// strain only where Kinetic stress anisotropy asks for it.
    KineticTheoryInputs
    kinetic_inputs(const double              alpha_p,
                   const double              q2p,
                   const RadialDistribution &g0,
                   const double              inverse_tau,
                   const double              shear_rate_squared) const
    {
      return kinetic_inputs<double>(alpha_p, q2p, g0, inverse_tau, shear_rate_squared);
    }

    /// The same for Number double or ADNumber.
    template <typename Number>
    BasicKineticTheoryInputs<Number>
    kinetic_inputs(const Number             &alpha_p,
                   const Number             &q2p,
                   const RadialDistribution &g0,
                   const Number             &inverse_tau,
                   const Number             &shear_rate_squared) const
    {
      using std::max;
      const Number a  = closure_alpha(alpha_p);
      const auto   rd = g0.evaluate(a);
      BasicKineticTheoryInputs<Number> in;
      in.alpha_p            = a;
      in.rho_p              = density;
      in.d_p                = diameter;
      in.e_c                = restitution;
      in.q2p                = max(q2p, agitation_floor);
      in.g0                 = rd.g0;
      in.inverse_tau        = inverse_tau;
      in.shear_rate_squared = kinetic_anisotropy ? shear_rate_squared : Number(0.);
      in.dg0_dalpha         = rd.dg0_dalpha;
      return in;
    }

    /// α_p at t = 0 as a function of the position: the constant
    /// initial_alpha, or the parsed expression in x, y (and z in 3D).
    /// Throws a message naming the expression if it is not one of these
    /// variables (a 2D case's expression that uses z, say).
    template <int dim>
    std::function<double(const Point<dim> &)>
    initial_alpha_function() const;

    static void
    declare(ParameterHandler &prm);
    void
    parse(ParameterHandler &prm);

    std::unique_ptr<DragLaw>
    make_drag() const;
    std::unique_ptr<RadialDistribution>
    make_radial_distribution() const;
    std::unique_ptr<FrictionModel>
    make_friction() const;
    JohnsonJacksonWall
    make_wall_condition() const;
  };
} // namespace gyre

#endif
