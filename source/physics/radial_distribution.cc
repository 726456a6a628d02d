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

  RadialDistributionOutputs
  LunSavageRadialDistribution::evaluate(const double alpha_p) const
  {
    AssertThrow(alpha_p < alpha_max,
                dealii::ExcMessage("g0 (Lun-Savage) needs alpha_p < alpha_max"));
    const double x = 1 - alpha_p / alpha_max;
    const double g = std::pow(x, -2.5 * alpha_max);
    // d/dα x^(−2.5 α_max) = −2.5 α_max x^(−2.5 α_max − 1) · (−1/α_max)
    return {g, 2.5 * g / x};
  }

  RadialDistributionOutputs
  CarnahanStarlingRadialDistribution::evaluate(const double a) const
  {
    const double one_minus = 1 - a;
    const double g         = (2 - a) / (2 * std::pow(one_minus, 3));
    // d/dα: [−(1−α)³ + 3 (2 − α)(1 − α)²] / (2 (1 − α)⁶) = (5 − 2α) / (2 (1 − α)⁴)
    return {g, (5 - 2 * a) / (2 * std::pow(one_minus, 4))};
  }
} // namespace gyre
