/**
 * @file
 * The coefficients of the variable-step BDF2 time derivative, shared by
 * every equation that uses it.
 */
#ifndef gyre_fv_bdf_h
#define gyre_fv_bdf_h

namespace gyre
{
  /// du/dt at t_{n+1} ≈ (a0 u^{n+1} + a1 u^n + a2 u^{n−1}) / Δt.
  struct BdfCoefficients
  {
    double a0, a1, a2;
  };

  /// Variable-step BDF2 with r = Δt_n+1 / Δt_n; r = 0 is backward Euler
  /// (a0 = 1, a1 = −1, a2 = 0), as on a first step.
  inline BdfCoefficients
  bdf2_coefficients(const double r)
  {
    return {(1 + 2 * r) / (1 + r), -(1 + r), r * r / (1 + r)};
  }
} // namespace gyre

#endif
