/**
 * @file
 * What the source files of TwoFluidProblem (source/solver/two_fluid*.cc)
 * share beyond the class itself: the momentum's volume fraction floor and
 * two face formulas. Not for other code: each of those files takes the names
 * it uses with a using-declaration.
 */
#ifndef gyre_solver_two_fluid_internal_h
#define gyre_solver_two_fluid_internal_h

#include <gyre/fv/finite_volume_space.h>
#include <gyre/fv/scalar_operators.h>

#include <algorithm>
#include <cmath>

namespace gyre
{
  namespace two_fluid_internal
  {
    template <int dim> using Coupling = typename ScalarOperators<dim>::FaceCoupling;

    /// The two-point coefficient of a face between x_l and x_r.
    template <int dim>
    inline double
    two_point(const FvFace<dim> &face, const Point<dim> &xl, const Point<dim> &xr)
    {
      return two_point_coefficient(face.area_vector, xr - xl);
    }

    /// ∂Π/∂α_p on a face: for the frictional p_c(α_p) the secant
    /// (p_c,r − p_c,l)/(α_r − α_l), so that its Δα term is the exact
    /// difference Δp_c that holds a packed bed up (the tangents' mean where
    /// Δα is too small to divide by); for the kinetic P_p, which depends on
    /// q2p too, the mean of the tangents at fixed q2p (a secant would divide
    /// a difference of q2p by one of α_p).
    inline double
    face_stiffness(const double dalpha, const double pc_l, const double pc_r,
                   const double friction_tangent_l, const double friction_tangent_r,
                   const double kinetic_l, const double kinetic_r)
    {
      const double friction_slope = std::abs(dalpha) > 1e-12
                                        ? std::max((pc_r - pc_l) / dalpha, 0.)
                                        : 0.5 * (friction_tangent_l + friction_tangent_r);
      return friction_slope + 0.5 * (kinetic_l + kinetic_r);
    }
  } // namespace two_fluid_internal
} // namespace gyre

#endif
