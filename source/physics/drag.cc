#include <deal.II/base/exceptions.h>

#include <gyre/physics/drag.h>

#include <algorithm>
#include <cmath>

namespace gyre
{
  namespace
  {
    // The laws' C_d, each written once for Number double and ADNumber.
    // The floors 1e-300 of Re_p compare and choose by value.

    template <typename Number>
    Number
    wen_yu_coefficient(const Number &re, const Number &alpha_p)
    {
      using std::max;
      using std::pow;
      const Number factor = pow(1 - alpha_p, -1.7);
      if (re >= 1000)
        return 0.44 * factor;
      // Re → 0: C_d ~ 24/Re, finite 1/τ since 1/τ ∝ v C_d and Re ∝ v.
      return 24. / max(re, 1e-300) * (1 + 0.15 * pow(re, 0.687)) * factor;
    }

    template <typename Number>
    Number
    ergun_coefficient(const Number &re, const Number &alpha_p)
    {
      using std::max;
      return 200. * alpha_p / max(re, 1e-300) + 7. / 3.;
    }

    template <typename Number>
    Number
    gobin_coefficient(const Number &re, const Number &alpha_p)
    {
      using std::min;
      const Number wen_yu = wen_yu_coefficient(re, alpha_p);
      return alpha_p > 0.3 ? min(ergun_coefficient(re, alpha_p), wen_yu) : wen_yu;
    }

    template <typename Number>
    Number
    gidaspow_coefficient(const Number &re, const Number &alpha_p)
    {
      return 1 - alpha_p < 0.8 ? ergun_coefficient(re, alpha_p) : wen_yu_coefficient(re, alpha_p);
    }
  } // namespace

  DragOutputs
  DragLaw::evaluate(const DragInputs &in) const
  {
    return evaluate<double>(in);
  }

  template <typename Number>
  BasicDragOutputs<Number>
  DragLaw::evaluate(const BasicDragInputs<Number> &in) const
  {
    BasicDragOutputs<Number> out;
    const Number alpha_g = 1 - in.alpha_p;
    out.reynolds         = alpha_g * in.rho_g * in.relative_speed * in.d_p / in.mu_g;
    out.drag_coefficient = drag_coefficient(out.reynolds, in.alpha_p);
    out.inverse_tau =
      0.75 * in.rho_g / in.rho_p * in.relative_speed * out.drag_coefficient / in.d_p;
    return out;
  }

  template BasicDragOutputs<double>
  DragLaw::evaluate<double>(const BasicDragInputs<double> &) const;
  template BasicDragOutputs<ADNumber>
  DragLaw::evaluate<ADNumber>(const BasicDragInputs<ADNumber> &) const;

  std::string
  DragLaw::names()
  {
    return "gobin|wen-yu|ergun|gidaspow";
  }

  std::unique_ptr<DragLaw>
  DragLaw::create(const std::string &name)
  {
    if (name == "gobin")
      return std::make_unique<GobinDrag>();
    if (name == "wen-yu")
      return std::make_unique<WenYuDrag>();
    if (name == "ergun")
      return std::make_unique<ErgunDrag>();
    if (name == "gidaspow")
      return std::make_unique<GidaspowDrag>();
    AssertThrow(false, dealii::ExcMessage("unknown drag law '" + name + "': use one of " + names()));
    return nullptr;
  }

  double
  WenYuDrag::drag_coefficient(const double re, const double alpha_p) const
  {
    return wen_yu_coefficient(re, alpha_p);
  }

  ADNumber
  WenYuDrag::drag_coefficient(const ADNumber &re, const ADNumber &alpha_p) const
  {
    return wen_yu_coefficient(re, alpha_p);
  }

  double
  ErgunDrag::drag_coefficient(const double re, const double alpha_p) const
  {
    return ergun_coefficient(re, alpha_p);
  }

  ADNumber
  ErgunDrag::drag_coefficient(const ADNumber &re, const ADNumber &alpha_p) const
  {
    return ergun_coefficient(re, alpha_p);
  }

  double
  GobinDrag::drag_coefficient(const double re, const double alpha_p) const
  {
    return gobin_coefficient(re, alpha_p);
  }

  ADNumber
  GobinDrag::drag_coefficient(const ADNumber &re, const ADNumber &alpha_p) const
  {
    return gobin_coefficient(re, alpha_p);
  }

  double
  GidaspowDrag::drag_coefficient(const double re, const double alpha_p) const
  {
    return gidaspow_coefficient(re, alpha_p);
  }

  ADNumber
  GidaspowDrag::drag_coefficient(const ADNumber &re, const ADNumber &alpha_p) const
  {
    return gidaspow_coefficient(re, alpha_p);
  }
} // namespace gyre
