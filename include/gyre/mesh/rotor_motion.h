/**
 * @file
 * The rotor's angle in time (the turn itself is RotationAxis's).
 */
#ifndef gyre_mesh_rotor_motion_h
#define gyre_mesh_rotor_motion_h

#include <deal.II/base/function_parser.h>
#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <memory>
#include <string>

namespace gyre
{
  using namespace dealii;

  /**
   * The rotor angle θ(t) = ∫₀ᵗ ω(s) ds for an angular velocity ω [rad/s]
   * given as a constant or as an expression in t. A constant ω gives
   * θ = ω t directly; an expression is integrated step by step with
   * five-point Gauss–Legendre quadrature (exact for polynomials of degree 9).
   *
   * Positions are always obtained by rotating the reference configuration
   * by θ, never by composing incremental rotations, so the radius of a rotor
   * point and its angle cannot drift however many steps are taken.
   */
  class RotorMotion
  {
  public:
    /// @param omega  a number, or a muparser expression of t.
    explicit RotorMotion(const std::string &omega = "0");

    /// Angular velocity at time t [rad/s].
    double
    omega(const double t) const;

    /// True when ω does not depend on time.
    bool
    is_constant() const
    {
      return !function;
    }

    /// Advance from the current time to t_new; returns the new angle.
    double
    advance_to(const double t_new);

    /// Set the state directly (restart).
    void
    set_state(const double t, const double theta);

    double
    time() const
    {
      return t_current;
    }

    /// Rotor angle at the current time [rad].
    double
    angle() const
    {
      return theta;
    }

    /// Largest |ω| over [t0, t1], sampled (used by the rotation limit of Δt).
    double
    max_abs_omega(const double t0, const double t1) const;

    /// Set the current time and angle (a restart from a checkpoint).
    void
    restore(const double time, const double angle)
    {
      t_current = time;
      theta     = angle;
    }

  private:
    double                               omega_constant = 0;
    std::unique_ptr<FunctionParser<1>>   function;
    std::string                          expression;
    double                               t_current = 0;
    double                               theta     = 0;
  };
} // namespace gyre

#endif
