/**
 * @file
 * What the source files of TwoFluidProblem (source/solver/two_fluid*.cc)
 * share beyond the class itself: the momentum's volume fraction floor, two
 * face formulas and the fit of a cell vector to face fluxes. Not for other code: each of those files takes the names
 * it uses with a using-declaration.
 */
#ifndef gyre_solver_two_fluid_internal_h
#define gyre_solver_two_fluid_internal_h

#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/base/tensor.h>

#include <gyre/fv/finite_volume_space.h>
#include <gyre/fv/scalar_operators.h>
#include <gyre/solver/granular_temperature.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace gyre
{
  namespace two_fluid_internal
  {
    template <int dim> using Coupling = typename ScalarOperators<dim>::FaceCoupling;

    /// The least-squares fit of a vector per cell to its faces' normal
    /// fluxes ψ_f: v minimising Σ_f (v·S_f − ψ_f)²/|S_f|, i.e. M v = b with
    /// M = Σ_f S_f S_fᵀ/|S_f| and b = Σ_f S_f ψ_f/|S_f|; exact for a
    /// uniform field. It makes the cell velocities from the face fluxes and a
    /// packed cell's force from its faces' forces.
    template <int dim>
    struct FluxFit
    {
      explicit FluxFit(const unsigned int n_owned)
          : M(n_owned), b(n_owned)
      {}
      /// Face S_f of cell c (ignored unless c is owned) with flux ψ.
      void
      add(const unsigned int c, const Tensor<1, dim> &S, const double psi)
      {
        if (c >= M.size())
          return;
        const double area = S.norm();
        M[c] += symmetrize(outer_product(S, S)) / area;
        b[c] += S * (psi / area);
      }
      Tensor<1, dim>
      solve(const unsigned int i) const
      {
        return invert(M[i]) * b[i];
      }
      std::vector<SymmetricTensor<2, dim>> M;
      std::vector<Tensor<1, dim>>          b;
    };

    /// The two-point coefficient of a face between x_l and x_r.
    template <int dim>
    inline double
    two_point(const FvFace<dim> &face, const Point<dim> &xl, const Point<dim> &xr)
    {
      return two_point_coefficient(face.area_vector, xr - xl);
    }

    /// A Johnson–Jackson wall face's inputs, and the part of the particles'
    /// stress that its one-sided difference does not see.
    template <int dim>
    struct ParticleWallPull
    {
      ParticleWallFace face;
      /// [(∇U)ᵀ n]_t, the tangential part of the stress's transpose per μ
      /// (the cell's gradient; n outwards). With it the traction of the
      /// half cell is G (v − u_s) − μ [(∇U)ᵀ n]_t = G (w − u_s), w = v − d
      /// [(∇U)ᵀ n]_t: on a curved wall [(∇U)ᵀ n]_t is −κ U_t, and without
      /// it a bed turning rigidly with the drum would pull at its wall by μ ω.
      Tensor<1, dim> transpose;
    };

    /// The inputs of a wall face: its cell's conductance μ/d to the face (d
    /// along the normal, as the matrix's two-point coefficient) and the
    /// pull |w|, from the cell's velocity U relative to the wall's velocity
    /// at the face and the cell's ∇U (gradient[e] of component e, as
    /// component_gradients() gives them).
    template <int dim>
    inline ParticleWallPull<dim>
    particle_wall_face(const FvFace<dim> &face, const Point<dim> &centroid,
                       const std::array<DistributedVector, dim>           &U,
                       const std::array<std::vector<Tensor<1, dim>>, dim> &gradient,
                       const Tensor<1, dim> &wall_velocity, const double mu, const double p_c)
    {
      const unsigned int i     = face.cell[0];
      Tensor<1, dim>     u_rel = -wall_velocity;
      Tensor<2, dim>     grad_u; // grad_u[e][d] = ∂U_e/∂x_d
      for (unsigned int e = 0; e < dim; ++e)
        {
          u_rel[e] += U[e].local_element(i);
          grad_u[e] = gradient[e][i];
        }
      ParticleWallPull<dim> out;
      ParticleWallFace     &w = out.face;
      w.cell                  = face.cell[0];
      w.area                  = face.area_vector.norm();
      const Tensor<1, dim> n  = face.area_vector / w.area;
      const double distance   = w.area / two_point(face, centroid, face.centroid);
      w.conductance           = mu / distance;
      const Tensor<1, dim> tr = n * grad_u; // Σ_e n_e ∂U_e/∂x_d
      out.transpose           = tr - (tr * n) * n;
      const Tensor<1, dim> v  = u_rel - (u_rel * n) * n;
      w.tangential_speed      = (v - distance * out.transpose).norm();
      w.frictional_pressure   = p_c;
      return out;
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

    /// The least-squares gradients (owned cells and ghosts) of each
    /// component d of the field value(d, i) given on the owned cells.
    template <int dim, typename Value>
    std::array<std::vector<Tensor<1, dim>>, dim>
    component_gradients(const FiniteVolumeSpace<dim> &space, ScalarOperators<dim> &operators,
                        const Value &value)
    {
      std::array<std::vector<Tensor<1, dim>>, dim> g;
      DistributedVector                            u(space.get_partitioner());
      for (unsigned int d = 0; d < dim; ++d)
        {
          for (unsigned int i = 0; i < space.n_owned(); ++i)
            u.local_element(i) = value(d, i);
          u.update_ghost_values();
          operators.compute_gradients(u, false);
          g[d] = operators.gradients();
        }
      return g;
    }

    /// The vectors of every local cell whose components are given on the
    /// owned cells (ghost values sent here).
    template <int dim>
    std::vector<Tensor<1, dim>>
    ghosted_vectors(const FiniteVolumeSpace<dim> &space, std::array<DistributedVector, dim> &c)
    {
      std::vector<Tensor<1, dim>> v(space.n_local());
      for (unsigned int d = 0; d < dim; ++d)
        {
          c[d].update_ghost_values();
          for (unsigned int i = 0; i < space.n_local(); ++i)
            v[i][d] = c[d].local_element(i);
        }
      return v;
    }
  } // namespace two_fluid_internal
} // namespace gyre

#endif
