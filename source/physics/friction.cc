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

  template <typename Number>
  BasicFrictionOutputs<Number>
  SrivastavaSundaresanFriction::evaluate_at(const BasicFrictionInputs<Number> &in) const
  {
    using std::pow;
    using std::sqrt;
    const Number a = in.alpha_p;
    if (a <= alpha_min)
      return {0., 0., 0.};
    AssertThrow(a < alpha_max, dealii::ExcMessage("friction: alpha_p must stay below alpha_max"));
    const Number up = pow(a - alpha_min, r), down = pow(alpha_max - a, s);
    const Number p  = F * up / down;
    // d/dα [F (α − α_min)^r (α_max − α)^−s] = p [r/(α − α_min) + s/(α_max − α)]
    const Number dp = p * (r / (a - alpha_min) + s / (alpha_max - a));
    const Number mu =
      std::sqrt(2.) * sin_phi * p / sqrt(in.strain_norm + 8. * in.q2p / (3. * in.d_p * in.d_p));
    return {p, dp, mu};
  }

  FrictionOutputs
  SrivastavaSundaresanFriction::evaluate(const FrictionInputs &in) const
  {
    return evaluate_at(in);
  }

  BasicFrictionOutputs<ADNumber>
  SrivastavaSundaresanFriction::evaluate(const BasicFrictionInputs<ADNumber> &in) const
  {
    return evaluate_at(in);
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

  template <typename Number>
  BasicFrictionOutputs<Number>
  SchaefferFriction::evaluate_at(const BasicFrictionInputs<Number> &in) const
  {
    using std::min;
    using std::pow;
    using std::sqrt;
    const Number a = in.alpha_p;
    if (a <= alpha_min)
      return {0., 0., 0.};
    const Number p  = A * pow(a - alpha_min, n);
    const Number dp = n * p / (a - alpha_min);
    const Number i2 = 0.5 * in.strain_norm;
    const Number mu = i2 > 0 ? min(max_viscosity, p * sin_phi / (2. * sqrt(i2))) :
                               Number(max_viscosity);
    return {p, dp, mu};
  }

  FrictionOutputs
  SchaefferFriction::evaluate(const FrictionInputs &in) const
  {
    return evaluate_at(in);
  }

  BasicFrictionOutputs<ADNumber>
  SchaefferFriction::evaluate(const BasicFrictionInputs<ADNumber> &in) const
  {
    return evaluate_at(in);
  }
} // namespace gyre
