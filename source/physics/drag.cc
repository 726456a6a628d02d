#include <deal.II/base/exceptions.h>

#include <gyre/physics/drag.h>

#include <algorithm>
#include <cmath>

namespace gyre
{
  DragOutputs
  DragLaw::evaluate(const DragInputs &in) const
  {
    DragOutputs out;
    const double alpha_g = 1 - in.alpha_p;
    out.reynolds         = alpha_g * in.rho_g * in.relative_speed * in.d_p / in.mu_g;
    out.drag_coefficient = drag_coefficient(out.reynolds, in.alpha_p);
    out.inverse_tau =
      0.75 * in.rho_g / in.rho_p * in.relative_speed * out.drag_coefficient / in.d_p;
    return out;
  }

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
    const double factor = std::pow(1 - alpha_p, -1.7);
    if (re >= 1000)
      return 0.44 * factor;
    // Re → 0: C_d ~ 24/Re, finite 1/τ since 1/τ ∝ v C_d and Re ∝ v.
    return 24. / std::max(re, 1e-300) * (1 + 0.15 * std::pow(re, 0.687)) * factor;
  }

  double
  ErgunDrag::drag_coefficient(const double re, const double alpha_p) const
  {
    return 200. * alpha_p / std::max(re, 1e-300) + 7. / 3.;
  }

  double
  GobinDrag::drag_coefficient(const double re, const double alpha_p) const
  {
    const double wen_yu = WenYuDrag().drag_coefficient(re, alpha_p);
    return alpha_p > 0.3 ? std::min(ErgunDrag().drag_coefficient(re, alpha_p), wen_yu) : wen_yu;
  }

  double
  GidaspowDrag::drag_coefficient(const double re, const double alpha_p) const
  {
    return 1 - alpha_p < 0.8 ? ErgunDrag().drag_coefficient(re, alpha_p) :
                               WenYuDrag().drag_coefficient(re, alpha_p);
  }
} // namespace gyre
