/**
 * @file
 * Frictional stress of the packed regime, Σ^f_p = p_c I − μ_f S_p
 * (design.md §6), with S_p = ∇U_p + ∇U_pᵀ − (2/3)(∇·U_p) I.
 */
#ifndef gyre_physics_friction_h
#define gyre_physics_friction_h

#include <gyre/physics/dual_number.h>

#include <memory>
#include <string>

namespace gyre
{
  /// The inputs in any number type: double for the solver, ADNumber for
  /// derivatives.
  template <typename Number>
  struct BasicFrictionInputs
  {
    Number alpha_p;     ///< particle volume fraction
    Number strain_norm; ///< S_p : S_p [1/s²]
    Number q2p;         ///< particle agitation [m²/s²]
    Number d_p;         ///< diameter [m]
  };
  using FrictionInputs = BasicFrictionInputs<double>;

  template <typename Number>
  struct BasicFrictionOutputs
  {
    Number pressure;            ///< p_c [Pa]
    Number dpressure_dalpha;    ///< ∂p_c/∂α_p [Pa]
    Number viscosity;           ///< μ_f [Pa s], the coefficient of −S_p
  };
  using FrictionOutputs = BasicFrictionOutputs<double>;

  /// Both evaluate()s take four numbers in a struct, so that a braced list
  /// of doubles would match either: name the type, as in
  /// evaluate(FrictionInputs{α_p, S_p:S_p, q2p, d_p}).
  class FrictionModel
  {
  public:
    virtual ~FrictionModel() = default;
    virtual FrictionOutputs
    evaluate(const FrictionInputs &in) const = 0;
    /// The same with derivatives.
    virtual BasicFrictionOutputs<ADNumber>
    evaluate(const BasicFrictionInputs<ADNumber> &in) const = 0;
    /// "srivastava-sundaresan|schaeffer|none".
    static std::string
    names();
  };

  /// Srivastava & Sundaresan (2003), paper Table 1:
  /// p_c = F (α_p − α_min)^r / (α_max − α_p)^s for α_p > α_min, else 0;
  /// μ_f = √2 sin φ p_c / √(S_p:S_p + 8 q2p / (3 d_p²)).
  class SrivastavaSundaresanFriction : public FrictionModel
  {
  public:
    SrivastavaSundaresanFriction(const double F = 0.05,
                                 const double r = 2,
                                 const double s = 5,
                                 const double alpha_min = 0.5,
                                 const double alpha_max = 0.64,
                                 const double phi_degrees = 25);
    FrictionOutputs
    evaluate(const FrictionInputs &in) const override;
    BasicFrictionOutputs<ADNumber>
    evaluate(const BasicFrictionInputs<ADNumber> &in) const override;

  private:
    template <typename Number>
    BasicFrictionOutputs<Number>
    evaluate_at(const BasicFrictionInputs<Number> &in) const;

    double F, r, s, alpha_min, alpha_max, sin_phi;
  };

  /// Schaeffer (1987): p_c = A (α_p − α_min)^n for α_p > α_min, else 0;
  /// μ_f = p_c sin φ / (2 √(S_p:S_p / 2)) (the second invariant of the
  /// deviatoric strain rate), bounded by a largest viscosity.
  class SchaefferFriction : public FrictionModel
  {
  public:
    SchaefferFriction(const double A = 1e25,
                      const double n = 10,
                      const double alpha_min = 0.5,
                      const double phi_degrees = 25,
                      const double max_viscosity = 1e3);
    FrictionOutputs
    evaluate(const FrictionInputs &in) const override;
    BasicFrictionOutputs<ADNumber>
    evaluate(const BasicFrictionInputs<ADNumber> &in) const override;

  private:
    template <typename Number>
    BasicFrictionOutputs<Number>
    evaluate_at(const BasicFrictionInputs<Number> &in) const;

    double A, n, alpha_min, sin_phi, max_viscosity;
  };

  /// No friction.
  class NoFriction : public FrictionModel
  {
  public:
    FrictionOutputs
    evaluate(const FrictionInputs &) const override
    {
      return {0., 0., 0.};
    }
    BasicFrictionOutputs<ADNumber>
    evaluate(const BasicFrictionInputs<ADNumber> &) const override
    {
      return {0., 0., 0.};
    }
  };
} // namespace gyre

#endif
