#include <gyre/mesh/rotor_motion.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/base/quadrature_lib.h>

#include <cmath>

namespace gyre
{
  RotorMotion::RotorMotion(const std::string &omega)
  {
    std::size_t used = 0;
    try
      {
        omega_constant = std::stod(omega, &used);
      }
    catch (const std::exception &)
      {
        used = 0;
      }
    if (used == omega.size() && used > 0)
      return;
    expression = omega;
    function   = std::make_unique<FunctionParser<1>>(1);
    try
      {
        function->initialize("t", omega, {{"pi", numbers::PI}}, false);
        function->value(Point<1>(0.));
      }
    catch (const std::exception &)
      {
        AssertThrow(false,
                    ExcMessage("the rotor's angular velocity '" + omega +
                               "' is neither a number nor an expression of t"));
      }
  }

  double
  RotorMotion::omega(const double t) const
  {
    if (!function)
      return omega_constant;
    const double w = function->value(Point<1>(t));
    AssertThrow(std::isfinite(w),
                ExcMessage("the rotor's angular velocity '" + expression + "' is " +
                           std::to_string(w) + " at t = " + std::to_string(t) + " s"));
    return w;
  }

  double
  RotorMotion::advance_to(const double t_new)
  {
    if (!function)
      theta = omega_constant * t_new;
    else
      {
        static const QGauss<1> gauss(5);
        double                 integral = 0;
        for (unsigned int q = 0; q < gauss.size(); ++q)
          integral += gauss.weight(q) *
                      omega(t_current + gauss.point(q)[0] * (t_new - t_current));
        theta += integral * (t_new - t_current);
      }
    t_current = t_new;
    return theta;
  }

  void
  RotorMotion::set_state(const double t, const double angle)
  {
    t_current = t;
    theta     = angle;
  }

  double
  RotorMotion::max_abs_omega(const double t0, const double t1) const
  {
    if (!function)
      return std::abs(omega_constant);
    double m = 0;
    for (unsigned int i = 0; i <= 8; ++i)
      m = std::max(m, std::abs(omega(t0 + (t1 - t0) * i / 8.)));
    return m;
  }
} // namespace gyre
