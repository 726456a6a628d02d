#include <deal.II/base/exceptions.h>
#include <deal.II/base/numbers.h>

#include <gyre/physics/friction.h>

#include <algorithm>
#include <cmath>

namespace gyre
{
  std::string
  FrictionModel::names()
  {
    return "srivastava-sundaresan|schaeffer|none";
  }

  SrivastavaSundaresanFriction::SrivastavaSundaresanFriction(const double F,
                                                             const double r,
                                                             const double s,
                                                             const double alpha_min,
                                                             const double alpha_max,
                                                             const double phi_degrees)
    : F(F)
    , r(r)
    , s(s)
    , alpha_min(alpha_min)
    , alpha_max(alpha_max)
    , sin_phi(std::sin(phi_degrees * dealii::numbers::PI / 180.))
  {
    AssertThrow(alpha_min < alpha_max,
                dealii::ExcMessage("friction: alpha_min must be below alpha_max"));
  }

  FrictionOutputs
  SrivastavaSundaresanFriction::evaluate(const FrictionInputs &in) const
  {
    const double a = in.alpha_p;
    if (a <= alpha_min)
      return {0., 0., 0.};
    AssertThrow(a < alpha_max, dealii::ExcMessage("friction: alpha_p must stay below alpha_max"));
    const double up = std::pow(a - alpha_min, r), down = std::pow(alpha_max - a, s);
    const double p  = F * up / down;
    // d/dα [F (α − α_min)^r (α_max − α)^−s] = p [r/(α − α_min) + s/(α_max − α)]
    const double dp = p * (r / (a - alpha_min) + s / (alpha_max - a));
    const double mu =
      std::sqrt(2.) * sin_phi * p / std::sqrt(in.strain_norm + 8. * in.q2p / (3. * in.d_p * in.d_p));
    return {p, dp, mu};
  }

  SchaefferFriction::SchaefferFriction(const double A,
                                       const double n,
                                       const double alpha_min,
                                       const double phi_degrees,
                                       const double max_viscosity)
    : A(A)
    , n(n)
    , alpha_min(alpha_min)
    , sin_phi(std::sin(phi_degrees * dealii::numbers::PI / 180.))
    , max_viscosity(max_viscosity)
  {}

  FrictionOutputs
  SchaefferFriction::evaluate(const FrictionInputs &in) const
  {
    const double a = in.alpha_p;
    if (a <= alpha_min)
      return {0., 0., 0.};
    const double p  = A * std::pow(a - alpha_min, n);
    const double dp = n * p / (a - alpha_min);
    const double i2 = 0.5 * in.strain_norm;
    const double mu = i2 > 0 ? std::min(max_viscosity, p * sin_phi / (2. * std::sqrt(i2))) :
                               max_viscosity;
    return {p, dp, mu};
  }
} // namespace gyre
