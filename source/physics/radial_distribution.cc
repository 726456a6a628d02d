#include <deal.II/base/exceptions.h>

#include <gyre/physics/radial_distribution.h>

#include <cmath>

namespace gyre
{
  std::string
  RadialDistribution::names()
  {
    return "lun-savage|carnahan-starling";
  }

  std::unique_ptr<RadialDistribution>
  RadialDistribution::create(const std::string &name, const double alpha_max)
  {
    if (name == "lun-savage")
      return std::make_unique<LunSavageRadialDistribution>(alpha_max);
    if (name == "carnahan-starling")
      return std::make_unique<CarnahanStarlingRadialDistribution>();
    AssertThrow(false, dealii::ExcMessage("unknown radial distribution '" + name +
                                          "': use one of " + names()));
    return nullptr;
  }

  template <typename Number>
  BasicRadialDistributionOutputs<Number>
  LunSavageRadialDistribution::evaluate_at(const Number &alpha_p) const
  {
    using std::pow;
    AssertThrow(alpha_p < alpha_max,
                dealii::ExcMessage("g0 (Lun-Savage) needs alpha_p < alpha_max"));
    const Number x = 1 - alpha_p / alpha_max;
    const Number g = pow(x, -2.5 * alpha_max);
    // d/dα x^(−2.5 α_max) = −2.5 α_max x^(−2.5 α_max − 1) · (−1/α_max)
    return {g, 2.5 * g / x};
  }

  RadialDistributionOutputs
  LunSavageRadialDistribution::evaluate(const double alpha_p) const
  {
    return evaluate_at(alpha_p);
  }

  BasicRadialDistributionOutputs<ADNumber>
  LunSavageRadialDistribution::evaluate(const ADNumber &alpha_p) const
  {
    return evaluate_at(alpha_p);
  }

  template <typename Number>
  BasicRadialDistributionOutputs<Number>
  CarnahanStarlingRadialDistribution::evaluate_at(const Number &a) const
  {
    using std::pow;
    const Number one_minus = 1 - a;
    const Number g         = (2 - a) / (2 * pow(one_minus, 3));
    // d/dα: [−(1−α)³ + 3 (2 − α)(1 − α)²] / (2 (1 − α)⁶) = (5 − 2α) / (2 (1 − α)⁴)
    return {g, (5 - 2 * a) / (2 * pow(one_minus, 4))};
  }

  RadialDistributionOutputs
  CarnahanStarlingRadialDistribution::evaluate(const double alpha_p) const
  {
    return evaluate_at(alpha_p);
  }

  BasicRadialDistributionOutputs<ADNumber>
  CarnahanStarlingRadialDistribution::evaluate(const ADNumber &alpha_p) const
  {
    return evaluate_at(alpha_p);
  }
} // namespace gyre
