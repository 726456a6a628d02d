/**
 * @file
 * Radial distribution functions g0(α_p) at contact, with dg0/dα_p.
 */
#ifndef gyre_physics_radial_distribution_h
#define gyre_physics_radial_distribution_h

#include <gyre/physics/dual_number.h>

#include <memory>
#include <string>

namespace gyre
{
  template <typename Number>
  struct BasicRadialDistributionOutputs
  {
    Number g0;
    Number dg0_dalpha;
  };
  using RadialDistributionOutputs = BasicRadialDistributionOutputs<double>;

  class RadialDistribution
  {
  public:
    virtual ~RadialDistribution() = default;
    virtual RadialDistributionOutputs
    evaluate(const double alpha_p) const = 0;
    /// The same with derivatives.
    virtual BasicRadialDistributionOutputs<ADNumber>
    evaluate(const ADNumber &alpha_p) const = 0;

    /// "lun-savage|carnahan-starling".
    static std::string
    names();
    static std::unique_ptr<RadialDistribution>
    create(const std::string &name, const double alpha_max);
  };

  /// Lun & Savage (paper eq. A.16): g0 = (1 − α_p/α_max)^(−2.5 α_max).
  class LunSavageRadialDistribution : public RadialDistribution
  {
  public:
    explicit LunSavageRadialDistribution(const double alpha_max)
      : alpha_max(alpha_max)
    {}
    RadialDistributionOutputs
    evaluate(const double alpha_p) const override;
    BasicRadialDistributionOutputs<ADNumber>
    evaluate(const ADNumber &alpha_p) const override;

  private:
    template <typename Number>
    BasicRadialDistributionOutputs<Number>
    evaluate_at(const Number &alpha_p) const;

    double alpha_max;
  };

  /// Carnahan & Starling: g0 = (2 − α_p) / (2 (1 − α_p)³).
  class CarnahanStarlingRadialDistribution : public RadialDistribution
  {
  public:
    RadialDistributionOutputs
    evaluate(const double alpha_p) const override;
    BasicRadialDistributionOutputs<ADNumber>
    evaluate(const ADNumber &alpha_p) const override;

  private:
    template <typename Number>
    BasicRadialDistributionOutputs<Number>
    evaluate_at(const Number &alpha_p) const;
  };
} // namespace gyre

#endif
