/**
 * @file
 * Gas–particle drag closures (reference paper, Appendix A; design.md §6).
 *
 * All give the inverse particle relaxation time of the mean drag,
 * 1/τ^F_gp = (3/4) (ρ_g/ρ_p) ⟨|v_r|⟩ C_d / d_p, with the particle Reynolds
 * number Re_p = α_g ρ_g ⟨|v_r|⟩ d_p / μ_g. Pure functions of local state.
 */
#ifndef gyre_physics_drag_h
#define gyre_physics_drag_h

#include <gyre/physics/dual_number.h>

#include <memory>
#include <string>
#include <vector>

namespace gyre
{
  /// Local state a drag law needs, in any number type: double for the
  /// solver, ADNumber for derivatives.
  template <typename Number>
  struct BasicDragInputs
  {
    Number alpha_p;        ///< particle volume fraction [-]
    Number rho_g, rho_p;   ///< densities [kg/m³]
    Number d_p;            ///< particle diameter [m]
    Number mu_g;           ///< gas viscosity [Pa s]
    Number relative_speed; ///< ⟨|v_r|⟩ [m/s]
  };
  using DragInputs = BasicDragInputs<double>;

  template <typename Number>
  struct BasicDragOutputs
  {
    Number reynolds;          ///< Re_p
    Number drag_coefficient;  ///< C_d
    Number inverse_tau;       ///< 1/τ^F_gp [1/s]
  };
  using DragOutputs = BasicDragOutputs<double>;

  /// A drag law, chosen by name.
  class DragLaw
  {
  public:
    virtual ~DragLaw() = default;
    /// C_d at the given state (Re_p computed by the caller).
    virtual double
    drag_coefficient(const double reynolds, const double alpha_p) const = 0;
    /// The same with derivatives.
    virtual ADNumber
    drag_coefficient(const ADNumber &reynolds, const ADNumber &alpha_p) const = 0;

    DragOutputs
    evaluate(const DragInputs &in) const;
    /// The same for Number double or ADNumber.
    template <typename Number>
    BasicDragOutputs<Number>
    evaluate(const BasicDragInputs<Number> &in) const;

    /// "gobin|wen-yu|ergun|gidaspow" (for Patterns::Selection).
    static std::string
    names();
    static std::unique_ptr<DragLaw>
    create(const std::string &name);
  };

  /// Wen & Yu (paper eq. A.9): 24/Re (1 + 0.15 Re^0.687) α_g^−1.7 for
  /// Re < 1000, else 0.44 α_g^−1.7.
  class WenYuDrag : public DragLaw
  {
  public:
    double
    drag_coefficient(const double reynolds, const double alpha_p) const override;
    ADNumber
    drag_coefficient(const ADNumber &reynolds, const ADNumber &alpha_p) const override;
  };

  /// Ergun (eq. A.10): 200 α_p / Re + 7/3.
  class ErgunDrag : public DragLaw
  {
  public:
    double
    drag_coefficient(const double reynolds, const double alpha_p) const override;
    ADNumber
    drag_coefficient(const ADNumber &reynolds, const ADNumber &alpha_p) const override;
  };

  /// Gobin et al. (eq. A.8): min(Ergun, Wen–Yu) where α_p > 0.3, else Wen–Yu.
  class GobinDrag : public DragLaw
  {
  public:
    double
    drag_coefficient(const double reynolds, const double alpha_p) const override;
    ADNumber
    drag_coefficient(const ADNumber &reynolds, const ADNumber &alpha_p) const override;
  };

  /// Gidaspow: Ergun where α_g < 0.8, else Wen–Yu.
  class GidaspowDrag : public DragLaw
  {
  public:
    double
    drag_coefficient(const double reynolds, const double alpha_p) const override;
    ADNumber
    drag_coefficient(const ADNumber &reynolds, const ADNumber &alpha_p) const override;
  };
} // namespace gyre

#endif
