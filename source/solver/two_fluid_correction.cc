// TwoFluidProblem: the cell velocities from the corrected face fluxes (the
// files and their instantiation: two_fluid.cc).

#include <gyre/solver/two_fluid.h>
#include <gyre/solver/two_fluid_internal.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

namespace gyre
{
  using two_fluid_internal::FluxFit;

  namespace
  {
    /// v minimising Σ_f (v·S_f − ψ_f)²/|S_f| over a cell's faces (M v = b)
    /// subject to v·S_b = ψ_b for each row (S_b, ψ_b): the KKT system by
    /// Gaussian elimination with partial pivoting. False if it is singular
    /// (constraints that are not independent).
    template <int dim>
    bool
    constrained_fit(const SymmetricTensor<2, dim> &M, const Tensor<1, dim> &b,
                    const std::vector<std::pair<Tensor<1, dim>, double>> &rows, Tensor<1, dim> &v)
    {
      const unsigned int  n = dim + rows.size();
      std::vector<double> A(n * n, 0.), x(n, 0.);
      double              scale = 0;
      for (unsigned int i = 0; i < dim; ++i)
        {
          for (unsigned int j = 0; j < dim; ++j)
            A[i * n + j] = M[i][j];
          x[i]  = b[i];
          scale = std::max(scale, std::abs(M[i][i]));
        }
      for (unsigned int c = 0; c < rows.size(); ++c)
        {
          // Rows of unit normals, scaled like M so that the pivots compare.
          const double area = rows[c].first.norm();
          for (unsigned int j = 0; j < dim; ++j)
            A[(dim + c) * n + j] = A[j * n + dim + c] = scale * rows[c].first[j] / area;
          x[dim + c] = scale * rows[c].second / area;
        }
      for (unsigned int col = 0; col < n; ++col)
        {
          unsigned int pivot = col;
          for (unsigned int r = col + 1; r < n; ++r)
            if (std::abs(A[r * n + col]) > std::abs(A[pivot * n + col]))
              pivot = r;
          if (!(std::abs(A[pivot * n + col]) > 1e-10 * scale))
            return false;
          if (pivot != col)
            {
              for (unsigned int j = 0; j < n; ++j)
                std::swap(A[col * n + j], A[pivot * n + j]);
              std::swap(x[col], x[pivot]);
            }
          for (unsigned int r = col + 1; r < n; ++r)
            {
              const double m = A[r * n + col] / A[col * n + col];
              for (unsigned int j = col; j < n; ++j)
                A[r * n + j] -= m * A[col * n + j];
              x[r] -= m * x[col];
            }
        }
      for (int r = n - 1; r >= 0; --r)
        {
          for (unsigned int j = r + 1; j < n; ++j)
            x[r] -= A[r * n + j] * x[j];
          x[r] /= A[r * n + r];
        }
      for (unsigned int j = 0; j < dim; ++j)
        v[j] = x[j];
      return true;
    }

  } // namespace

  template <int dim>
  void
  TwoFluidProblem<dim>::correct_velocities()
  {
    // U_k = Ū_k + v_k, with v_k reconstructed from the faces' force fluxes
    // ψ_f = φ_k,f − Ū_k,f·S (gravity, pressure, particle pressure as the
    // face fluxes carry them): v minimises Σ_f (v·S_f − ψ_f)²/|S_f|, exact
    // for a uniform field. Where the face fluxes balance (a bed at rest
    // under gravity), the cells see no force either; a cell gradient of p
    // and Π instead leaves a spurious circulation of 0.1 m/s in a settled
    // bed of the drum.
    //
    // With particles, both phases take the vector that best fits their
    // face fluxes themselves (Ū_k = 0 below): a cell velocity is then its
    // phase's volume flux, and faces at rest give cells at rest. Ū_k +
    // fit(φ − Ū_k,f) keeps whatever part of Ū_k the faces' interpolation
    // does not see (a cell-to-cell oscillation, the bend at a bed's
    // surface): 1e-3 m/s of both phases in a settled bed whose every face
    // flux is zero, and, through the frictional viscosity's strain rate, a
    // growing wave in a dense sheared layer at its CFL step. The gas alone
    // keeps Ū + fit(φ − Ū_f), whose Couette flow is verified (v2-couette.md).
    const unsigned int n_owned = space.n_owned();
    velocity_old               = velocity; // U^n becomes U^{n−1} of the next step
    for (unsigned int k = 0; k < (parameters.with_particles ? 2u : 1u); ++k)
      {
        const bool fluxes_alone = parameters.with_particles && !parameters.cell_velocity_with_prediction;
        // With the packed cells' forces in the prediction, the particles'
        // base is their prediction as solved, Ū_p plus its response to those
        // forces: the faces then carry the forces' change and their own
        // smoothing, which the fit puts back. Ū_p itself holds −F/a_p
        // cell by cell, whose cell-to-cell part the faces do not see and the
        // fit cannot take off: the V4 box diverged at 0.12 s when its beads
        // packed at the bottom.
        const bool with_response = k == solid && !prediction_response[0].empty();
        auto       base          = [&](const unsigned int d, const unsigned int i) {
          return fluxes_alone ? 0. :
                                eliminated[k][d][i] + (with_response ? prediction_response[d][i] : 0.);
        };
        FluxFit<dim>                          fit(n_owned);
        std::vector<SymmetricTensor<2, dim>> &M   = fit.M;
        std::vector<Tensor<1, dim>>          &b   = fit.b;
        auto add = [&](const unsigned int c, const Tensor<1, dim> &S, const double psi) {
          fit.add(c, S, psi);
        };
        auto face_velocity = [&](const FvFace<dim> &face) {
          const unsigned int l = face.cell[0], r = face.cell[1];
          const double       wl =
              interpolation_weight(face.centroid, space.centroid[l], space.centroid[r]);
          Tensor<1, dim> u;
          for (unsigned int d = 0; d < dim; ++d)
            u[d] = wl * base(d, l) + (1 - wl) * base(d, r);
          if (!fluxes_alone)
            u += skew_correction(k, face, wl);
          return u;
        };
        // With Face velocity = gradient-corrected, a cell fitted to the
        // fluxes alone takes each face's flux less the linear part of Ū_k
        // between its centroid and the face's, (∇Ū_k (x_f − x_c))·S: the
        // fit is then exact for a linear field, where a constant fitted to
        // a skewed cell's fluxes is off by O(h |∇U|).
        const bool linear_part = fluxes_alone && !eliminated_gradient[k][0].empty();
        auto       own_linear  = [&](const unsigned int c, const FvFace<dim> &face) {
          if (!linear_part)
            return 0.;
          Tensor<1, dim> u;
          for (unsigned int d = 0; d < dim; ++d)
            u[d] = eliminated_gradient[k][d][c] * (face.centroid - space.centroid[c]);
          return u * face.area_vector;
        };
        for (const auto &[faces, phi] : {std::make_pair(&space.interior_faces, &flux[k].interior),
                                         std::make_pair(&space.mortar_faces, &flux[k].mortar)})
          for (unsigned int f = 0; f < faces->size(); ++f)
            {
              const FvFace<dim> &face = (*faces)[f];
              // (The gas's interpolation memory is no force: it stays out.)
              const auto &memory =
                  faces == &space.interior_faces ? memory_flux.interior : memory_flux.mortar;
              const double psi = (*phi)[f] - face_velocity(face) * face.area_vector -
                                 (k == gas && f < memory.size() ? memory[f] : 0.);
              add(face.cell[0], face.area_vector, psi - own_linear(face.cell[0], face));
              add(face.cell[1], face.area_vector, psi - own_linear(face.cell[1], face));
            }
        // With particles a wall's row takes Ū_k at the wall, extrapolated by
        // its cell's gradient (an outlet's flux has the cell's value): with
        // the centroid's, U_k·n of a wall cell was off by O(h), as ∂U_n/∂n ≠ 0
        // where α_k varies, and the manufactured box's α_p drifted there at a
        // rate that did not fall with h (doc/verification/v5-mms.md).
        const bool extrapolated_base = parameters.with_particles && !fluxes_alone;
        using Gradients = std::array<std::vector<Tensor<1, dim>>, dim>;
        const Gradients base_gradient =
            extrapolated_base ? two_fluid_internal::component_gradients(space, operators, base) :
                              Gradients();
        auto base_at = [&](const FvFace<dim> &face) {
          const unsigned int i = face.cell[0];
          Tensor<1, dim>     u;
          for (unsigned int d = 0; d < dim; ++d)
            u[d] = base(d, i);
          if (extrapolated_base && boundary_type(face.boundary_id) != FlowBoundary::outlet)
            for (unsigned int d = 0; d < dim; ++d)
              u[d] += base_gradient[d][i] * (face.centroid - space.centroid[i]);
          return u;
        };
        // The gas alone with the steady interpolation: a wall's or symmetry
        // plane's flux is a constraint on the cell velocity, not a row of
        // its least squares. As a row it is a penalty a_t (U·S_b − w) on
        // the force the next prediction sees, which moves a steady state
        // with Δt; its limit Δt → 0 is the constraint.
        const bool kinematic_walls = k == gas && steady_interpolation();
        std::vector<std::vector<std::pair<Tensor<1, dim>, double>>> walls_of(
            kinematic_walls ? n_owned : 0);
        for (unsigned int f = 0; f < space.boundary_faces.size(); ++f)
          {
            const FvFace<dim> &face = space.boundary_faces[f];
            const unsigned int i    = face.cell[0];
            const double       psi =
                flux[k].boundary[f] - base_at(face) * face.area_vector - own_linear(i, face);
            if (kinematic_walls && i < n_owned &&
                boundary_type(face.boundary_id) != FlowBoundary::outlet)
              walls_of[i].emplace_back(face.area_vector, psi);
            else
              add(i, face.area_vector, psi);
          }
        std::array<DistributedVector, dim> force;
        const bool                         keep_force = k == gas && steady_interpolation();
        for (unsigned int d = 0; d < dim; ++d)
          if (keep_force)
            force[d].reinit(space.get_partitioner());
        for (unsigned int i = 0; i < n_owned; ++i)
          {
            Tensor<1, dim> v;
            if (walls_of.empty() || walls_of[i].empty())
              v = invert(M[i]) * b[i];
            else if (!constrained_fit(M[i], b[i], walls_of[i], v))
              {
                // Walls not independent (a cell between two parallel
                // walls): their rows in the least squares, as elsewhere.
                for (const auto &[S, psi] : walls_of[i])
                  add(i, S, psi);
                v = invert(M[i]) * b[i];
              }
            for (unsigned int d = 0; d < dim; ++d)
              {
                velocity[k][d].local_element(i) = base(d, i) + v[d];
                if (keep_force)
                  force[d].local_element(i) = diagonal_per_volume[gas][i] * v[d];
              }
          }
        for (unsigned int d = 0; d < dim; ++d)
          velocity[k][d].update_ghost_values();
        if (keep_force)
          fitted_force = two_fluid_internal::ghosted_vectors<dim>(space, force);
      }
  }

  // The members defined here, for each dimension (two_fluid.cc instantiates
  // the class itself).
#define GYRE_INSTANTIATE(DIM) template void TwoFluidProblem<DIM>::correct_velocities();

  GYRE_INSTANTIATE(2)
  GYRE_INSTANTIATE(3)
#undef GYRE_INSTANTIATE
} // namespace gyre
