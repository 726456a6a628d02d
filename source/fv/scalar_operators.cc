#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/lac/trilinos_sparsity_pattern.h>

#include <Epetra_CrsMatrix.h>

#include <gyre/fv/scalar_operators.h>

#include <algorithm>

namespace gyre
{
  namespace
  {
    // The least-squares slope of a cell whose neighbours do not span the
    // space (a column one cell wide, a cell of a single row): the fit in
    // the directions they span, zero across them (the pseudo-inverse of
    // the normal matrix). A slope of zero in every direction would hide
    // the gradient along the column, its pressure gradient included.
    template <int dim>
    Tensor<1, dim>
    spanned_fit(const SymmetricTensor<2, dim> &N, const Tensor<1, dim> &b)
    {
      Tensor<1, dim> g;
      const double   size = trace(N);
      if (!(size > 0))
        return g;
      for (const auto &[lambda, v] : eigenvectors(N))
        if (lambda > 1e-6 * size)
          g += ((v * b) / lambda) * v;
      return g;
    }
  } // namespace

  template <int dim>
  ScalarOperators<dim>::ScalarOperators(const FiniteVolumeSpace<dim> &space)
    : space(space)
  {}

  template <int dim>
  void
  ScalarOperators<dim>::reinit()
  {
    gradient.assign(space.n_local(), Tensor<1, dim>());
    normal_matrix.assign(space.n_owned(), SymmetricTensor<2, dim>());
    rhs.assign(space.n_owned(), Tensor<1, dim>());
    u_min.assign(space.n_owned(), 0.);
    u_max.assign(space.n_owned(), 0.);
    limiter.assign(space.n_owned(), 1.);
    fit_version = numbers::invalid_unsigned_int;
    for (auto &v : exchange)
      space.initialize_vector(v);
  }

  template <int dim>
  template <typename Visitor>
  void
  ScalarOperators<dim>::for_each_inner_face(Visitor &&visit) const
  {
    for (unsigned int f = 0; f < space.interior_faces.size(); ++f)
      visit(space.interior_faces[f], 0, f);
    for (unsigned int f = 0; f < space.mortar_faces.size(); ++f)
      visit(space.mortar_faces[f], 2, f);
  }

  template <int dim>
  void
  ScalarOperators<dim>::update_fit_geometry()
  {
    if (fit_version == space.geometry_version() && fit_mortar_always == mortar_always &&
        fit_mirror_neighbours == mirror_neighbours)
      return;
    const unsigned int n_owned = space.n_owned();
    for (unsigned int i = 0; i < n_owned; ++i)
      normal_matrix[i] = SymmetricTensor<2, dim>();
    auto add_face = [&](const FvFace<dim> &face, const bool fit_l, const bool fit_r) {
      const unsigned int            l  = face.cell[0], r = face.cell[1];
      const Tensor<1, dim>          d  = space.centroid[r] - space.centroid[l];
      const double                  w  = 1. / d.norm_square();
      const SymmetricTensor<2, dim> dd = w * symmetrize(outer_product(d, d));
      for (const unsigned int c : {l, r})
        if (c < n_owned && (c == l ? fit_l : fit_r))
          normal_matrix[c] += dd;
    };
    for (const auto &face : space.interior_faces)
      add_face(face, true, true);
    // Its own part's neighbours suffice when they span the space well:
    // det / (trace/dim)^dim, 1 for neighbours all round, above 0.05 (an
    // eigenvalue ratio above about 1/80).
    own_part_spans.resize(n_owned);
    for (unsigned int i = 0; i < n_owned; ++i)
      own_part_spans[i] = determinant(normal_matrix[i]) >
                          0.05 * std::pow(trace(normal_matrix[i]) / dim, dim);
    mortar_fits.resize(space.mortar_faces.size());
    for (unsigned int f = 0; f < space.mortar_faces.size(); ++f)
      {
        const FvFace<dim> &face = space.mortar_faces[f];
        const unsigned int l = face.cell[0], r = face.cell[1];
        mortar_fits[f] = {{mortar_always || (l < n_owned && !own_part_spans[l]),
                           mortar_always || (r < n_owned && !own_part_spans[r])}};
        add_face(face, mortar_fits[f][0], mortar_fits[f][1]);
      }
    // A cell's neighbours span the space when their normal matrix is
    // regular relative to its size.
    fit_regular.resize(n_owned);
    fit_matrix.resize(n_owned);
    for (unsigned int i = 0; i < n_owned; ++i)
      {
        fit_regular[i] = std::abs(determinant(normal_matrix[i])) >
                         1e-12 * std::pow(trace(normal_matrix[i]), dim);
        fit_matrix[i]  = fit_regular[i] ? invert(normal_matrix[i]) : normal_matrix[i];
      }

    mirrored.clear();
    mirrored_inverse.clear();
    if (mirror_neighbours && !mortar_always && !space.mortar_faces.empty())
      {
        // (cell, mortar face) for each owned cell whose own part spans the
        // space, grouped by cell; see compute_gradients().
        interface_sides.clear();
        for (unsigned int f = 0; f < space.mortar_faces.size(); ++f)
          for (unsigned int side = 0; side < 2; ++side)
            {
              const unsigned int c = space.mortar_faces[f].cell[side];
              if (c < n_owned && own_part_spans[c])
                interface_sides.emplace_back(c, f);
            }
        std::sort(interface_sides.begin(), interface_sides.end());
        for (std::size_t begin = 0; begin < interface_sides.size();)
          {
            const unsigned int c   = interface_sides[begin].first;
            std::size_t        end = begin;
            while (end < interface_sides.size() && interface_sides[end].first == c)
              ++end;
            for (std::size_t j = begin; j < end; ++j)
              {
                const FvFace<dim>   &face = space.mortar_faces[interface_sides[j].second];
                const unsigned int   m    = face.cell[0] == c ? face.cell[1] : face.cell[0];
                const double         area = face.area_vector.norm();
                const Tensor<1, dim> n    = face.area_vector / area;
                // The area of the cell face this sub-face belongs to: the
                // cell's sub-faces whose normals agree within about 25°.
                double group = 0;
                for (std::size_t g = begin; g < end; ++g)
                  {
                    const Tensor<1, dim> &sg =
                      space.mortar_faces[interface_sides[g].second].area_vector;
                    if (std::abs(sg * n) > 0.9 * sg.norm())
                      group += sg.norm();
                  }
                const Tensor<1, dim> d  = 2 * ((face.centroid - space.centroid[c]) * n) * n;
                const Point<dim>     xs = space.centroid[c] + d;
                const double         w  = area / group / d.norm_square();
                normal_matrix[c] += w * symmetrize(outer_product(d, d));
                mirrored.push_back({c, m, xs, d, w});
              }
            mirrored_inverse.emplace_back(c, invert(normal_matrix[c]));
            begin = end;
          }
      }
    fit_version           = space.geometry_version();
    fit_mortar_always     = mortar_always;
    fit_mirror_neighbours = mirror_neighbours;
  }

  template <int dim>
  void
  ScalarOperators<dim>::compute_gradients(const DistributedVector &u, const bool limit)
  {
    // The normal matrices depend on the geometry alone: kept between calls
    // (update_fit_geometry()), the same arithmetic as forming them anew.
    update_fit_geometry();
    const unsigned int n_owned = space.n_owned();
    for (unsigned int i = 0; i < n_owned; ++i)
      {
        rhs[i]   = Tensor<1, dim>();
        u_min[i] = u_max[i] = u.local_element(i);
      }
    auto add_face = [&](const FvFace<dim> &face, const bool fit_l, const bool fit_r) {
      const unsigned int   l  = face.cell[0], r = face.cell[1];
      const Tensor<1, dim> d  = space.centroid[r] - space.centroid[l];
      const double         w  = 1. / d.norm_square();
      const double         du = u.local_element(r) - u.local_element(l);
      for (const unsigned int c : {l, r})
        if (c < n_owned && (c == l ? fit_l : fit_r))
          rhs[c] += (w * du) * d;
      if (l < n_owned)
        {
          u_min[l] = std::min(u_min[l], u.local_element(r));
          u_max[l] = std::max(u_max[l], u.local_element(r));
        }
      if (r < n_owned)
        {
          u_min[r] = std::min(u_min[r], u.local_element(l));
          u_max[r] = std::max(u_max[r], u.local_element(l));
        }
    };
    for (const auto &face : space.interior_faces)
      add_face(face, true, true);
    for (unsigned int f = 0; f < space.mortar_faces.size(); ++f)
      add_face(space.mortar_faces[f], mortar_fits[f][0], mortar_fits[f][1]);
    for (unsigned int i = 0; i < n_owned; ++i)
      gradient[i] = fit_regular[i] ? fit_matrix[i] * rhs[i] : spanned_fit(fit_matrix[i], rhs[i]);

    if (!mirrored.empty())
      {
        // A cell next to the interface fitted to its own part alone has a
        // one-sided stencil across it. Complete it with a virtual
        // neighbour: its own centroid mirrored across each interface
        // sub-face, x* = x_c + 2((x_f − x_c)·n) n, valued by the linear
        // extrapolation of the other side's cell, u_m + g_m·(x* − x_m),
        // and weighted by the sub-face's share of that face of the cell.
        // The sub-faces of one cell face share its plane, hence x*: the
        // virtual neighbour sits where a neighbour across a matching face
        // would, in every cell of the ring, however the other side's
        // cells lie.
        // The other side's values come from the first fit's gradients,
        // the same on every rank whichever cells it has refitted already.
        exchange_gradients();
        first_fit = gradient;
        for (const MirroredNeighbour &v : mirrored)
          {
            const double us =
              u.local_element(v.other) + first_fit[v.other] * (v.position - space.centroid[v.other]);
            rhs[v.cell] += (v.weight * (us - u.local_element(v.cell))) * v.offset;
          }
        for (const auto &[c, inverse] : mirrored_inverse)
          gradient[c] = inverse * rhs[c];
      }

    if (limit)
      {
        // Barth–Jespersen: the reconstruction at every face stays within
        // the range of the cell and its neighbours.
        std::fill(limiter.begin(), limiter.end(), 1.);
        auto restrict = [&](const unsigned int c, const Point<dim> &x_f) {
          if (c >= n_owned)
            return;
          const double delta = gradient[c] * (x_f - space.centroid[c]);
          const double u_c   = u.local_element(c);
          if (delta > 1e-300)
            limiter[c] = std::min(limiter[c], std::min(1., (u_max[c] - u_c) / delta));
          else if (delta < -1e-300)
            limiter[c] = std::min(limiter[c], std::min(1., (u_min[c] - u_c) / delta));
        };
        for_each_inner_face([&](const FvFace<dim> &face, int, unsigned int) {
          restrict(face.cell[0], face.centroid);
          restrict(face.cell[1], face.centroid);
        });
        for (const auto &face : space.boundary_faces)
          restrict(face.cell[0], face.centroid);
        for (unsigned int i = 0; i < n_owned; ++i)
          gradient[i] *= limiter[i];
      }

    exchange_gradients();
  }

  template <int dim>
  void
  ScalarOperators<dim>::exchange_gradients()
  {
    const unsigned int n_owned = space.n_owned();
    for (unsigned int d = 0; d < dim; ++d)
      {
        for (unsigned int i = 0; i < n_owned; ++i)
          exchange[d].local_element(i) = gradient[i][d];
        exchange[d].update_ghost_values();
      }
    for (unsigned int i = n_owned; i < space.n_local(); ++i)
      for (unsigned int d = 0; d < dim; ++d)
        gradient[i][d] = exchange[d].local_element(i);
  }

  template <int dim>
  void
  ScalarOperators<dim>::add_convective_outflow(
    const DistributedVector &u,
    const FaceFluxes        &fluxes,
    const Reconstruction     reconstruction,
    const std::function<double(types::boundary_id, const Point<dim> &, double)> &boundary_value,
    std::vector<double> &net_outflow) const
  {
    const unsigned int n_owned = space.n_owned();
    const bool         solu    = reconstruction != Reconstruction::first_order;
    auto               face_value = [&](const unsigned int c, const Point<dim> &x_f) {
      const double u_c = u.local_element(c);
      return solu ? u_c + gradient[c] * (x_f - space.centroid[c]) : u_c;
    };
    for_each_inner_face([&](const FvFace<dim> &face, const int kind, const unsigned int f) {
      const double F = kind == 0 ? fluxes.interior[f] : fluxes.mortar[f];
      const unsigned int l = face.cell[0], r = face.cell[1];
      const double flux = fv::upwind_flux(F, face_value(l, face.centroid), face_value(r, face.centroid));
      if (l < n_owned)
        net_outflow[l] += flux;
      if (r < n_owned)
        net_outflow[r] -= flux;
    });
    for (unsigned int f = 0; f < space.boundary_faces.size(); ++f)
      {
        const FvFace<dim> &face = space.boundary_faces[f];
        const double       u_in = face_value(face.cell[0], face.centroid);
        net_outflow[face.cell[0]] +=
          fv::upwind_flux(fluxes.boundary[f], u_in,
                          boundary_value(face.boundary_id, face.centroid, u_in));
      }
  }

  template <int dim>
  void
  ScalarOperators<dim>::add_reconstruction_correction(
    const DistributedVector &u,
    const FaceFluxes        &fluxes,
    const Reconstruction     reconstruction,
    const std::function<double(types::boundary_id, const Point<dim> &, double)> &boundary_value,
    std::vector<double> &correction) const
  {
    std::vector<double> high(space.n_owned(), 0.), low(space.n_owned(), 0.);
    add_convective_outflow(u, fluxes, reconstruction, boundary_value, high);
    add_convective_outflow(u, fluxes, Reconstruction::first_order, boundary_value, low);
    for (unsigned int i = 0; i < space.n_owned(); ++i)
      correction[i] += high[i] - low[i];
  }

  template <int dim>
  void
  ScalarOperators<dim>::add_diffusive_outflow(const DistributedVector &u,
                                              const double             kappa,
                                              const bool               two_point,
                                              std::vector<double>     &net_outflow) const
  {
    if (kappa == 0)
      return;
    add_diffusive_outflow(
      u, [kappa](unsigned int, unsigned int) { return kappa; }, two_point, net_outflow);
  }

  template <int dim>
  void
  ScalarOperators<dim>::add_diffusive_outflow(
    const DistributedVector                                    &u,
    const std::function<double(unsigned int, unsigned int)> &kappa,
    const bool                                                  two_point,
    std::vector<double>                                        &net_outflow) const
  {
    const unsigned int n_owned = space.n_owned();
    for_each_inner_face([&](const FvFace<dim> &face, int, unsigned int) {
      const unsigned int    l = face.cell[0], r = face.cell[1];
      const Tensor<1, dim> &S = face.area_vector;
      const Tensor<1, dim>  d = space.centroid[r] - space.centroid[l];
      const double          alpha = two_point_coefficient(S, d);
      // Over-relaxed split S = alpha d + k: the k part is the correction.
      const Tensor<1, dim> k     = S - alpha * d;
      double               gradient_flux = 0.5 * (gradient[l] + gradient[r]) * k;
      if (two_point)
        gradient_flux += alpha * (u.local_element(r) - u.local_element(l));
      const double flux = -kappa(l, r) * gradient_flux;
      if (l < n_owned)
        net_outflow[l] += flux;
      if (r < n_owned)
        net_outflow[r] -= flux;
    });
  }

  template <int dim>
  void
  ScalarOperators<dim>::prepare_structure(TrilinosWrappers::SparseMatrix &matrix) const
  {
    const auto        &part    = *space.get_partitioner();
    const unsigned int n_owned = space.n_owned();
    auto g = [&](const unsigned int l) { return part.local_to_global(l); };
    if (!pattern || pattern_version != space.connectivity_version())
      {
        // The owned rows' columns (global), straight into the CSR image:
        // the cell itself and both cells of each of its faces. (Through a
        // DynamicSparsityPattern this cost as much as everything else a
        // rotor/stator step adds to a sliding-wall one.)
        row_start.assign(n_owned + 1, 0);
        for (unsigned int i = 0; i < n_owned; ++i)
          row_start[i + 1] = 1;
        for_each_inner_face([&](const FvFace<dim> &face, int, unsigned int) {
          for (const unsigned int c : {face.cell[0], face.cell[1]})
            if (c < n_owned)
              ++row_start[c + 1];
        });
        for (unsigned int i = 0; i < n_owned; ++i)
          row_start[i + 1] += row_start[i];
        columns.resize(row_start[n_owned]);
        std::vector<unsigned int> fill(row_start.begin(), row_start.end() - 1);
        for (unsigned int i = 0; i < n_owned; ++i)
          columns[fill[i]++] = g(i);
        for_each_inner_face([&](const FvFace<dim> &face, int, unsigned int) {
          const unsigned int l = face.cell[0], r = face.cell[1];
          if (l < n_owned)
            columns[fill[l]++] = g(r);
          if (r < n_owned)
            columns[fill[r]++] = g(l);
        });
        // Sort each row and drop repeats (two faces between the same
        // cells, e.g. several mortar pieces), compacting in place.
        unsigned int out = 0;
        for (unsigned int i = 0; i < n_owned; ++i)
          {
            const auto begin = columns.begin() + row_start[i];
            const auto end   = columns.begin() + row_start[i + 1];
            std::sort(begin, end);
            const auto last = std::unique(begin, end);
            row_start[i]    = out;
            for (auto it = begin; it != last; ++it)
              columns[out++] = *it;
          }
        row_start[n_owned] = out;
        columns.resize(out);
        pattern = std::make_unique<TrilinosWrappers::SparsityPattern>();
        // (The per-row-length variant of reinit() wants every global row's
        // length on every rank; the longest owned row is enough here.)
        unsigned int longest = 0;
        for (unsigned int i = 0; i < n_owned; ++i)
          longest = std::max(longest, row_start[i + 1] - row_start[i]);
        pattern->reinit(part.locally_owned_range(), part.locally_owned_range(),
                        space.get_communicator(), longest);
        for (unsigned int i = 0; i < n_owned; ++i)
          pattern->add_entries(g(i), columns.begin() + row_start[i],
                               columns.begin() + row_start[i + 1], true);
        pattern->compress();
        pattern_version = space.connectivity_version();
        structured.clear();
        storage_known = false;
        auto position = [&](const unsigned int row, const unsigned int col) {
          if (row >= n_owned)
            return numbers::invalid_unsigned_int;
          const auto begin = columns.begin() + row_start[row];
          const auto end   = columns.begin() + row_start[row + 1];
          return static_cast<unsigned int>(std::lower_bound(begin, end, g(col)) - columns.begin());
        };
        diagonal_position.resize(n_owned);
        for (unsigned int i = 0; i < n_owned; ++i)
          diagonal_position[i] = position(i, i);
        face_position.clear();
        for_each_inner_face([&](const FvFace<dim> &face, int, unsigned int) {
          const unsigned int l = face.cell[0], r = face.cell[1];
          face_position.push_back({{position(l, l), position(l, r), position(r, l), position(r, r)}});
        });
      }
    // (The address alone could be a new matrix in the place of an old one.)
    // A matrix that has the pattern keeps its values: write_entries()
    // overwrites every one of them.
    if (!(std::find(structured.begin(), structured.end(), &matrix) != structured.end() &&
          matrix.m() == space.n_global() &&
          matrix.n_nonzero_elements() == pattern->n_nonzero_elements()))
      {
        matrix.reinit(*pattern);
        structured.push_back(&matrix);
      }
    entries.assign(columns.size(), 0.);
  }

  template <int dim>
  void
  ScalarOperators<dim>::write_entries(TrilinosWrappers::SparseMatrix &matrix) const
  {
    const auto        &part    = *space.get_partitioner();
    const unsigned int n_owned = space.n_owned();
    // The matrix is compressed with this pattern (prepare_structure()):
    // its rows are in place, only values change. SumIntoGlobalValues would
    // search each column, an eighth of a sliding-wall step's instructions.
    auto &A = const_cast<Epetra_CrsMatrix &>(matrix.trilinos_matrix());
    // A compressed matrix keeps its values in one array (Epetra's
    // optimised storage): each entry's place in it is computed once per
    // pattern, and a matrix is then written without a call per row.
    int    *offsets = nullptr, *indices = nullptr;
    double *all_values = nullptr;
    const bool contiguous = A.ExtractCrsDataPointers(offsets, indices, all_values) == 0;
    if (!storage_known)
      {
        storage_position.assign(columns.size(), -1);
        value_position.assign(columns.size(), -1);
        for (unsigned int i = 0; i < n_owned; ++i)
          {
            const int row = A.LRID(static_cast<int>(part.local_to_global(i)));
            int       n   = 0;
            int      *index = nullptr;
            AssertThrow(row >= 0 && A.Graph().ExtractMyRowView(row, n, index) == 0 &&
                          n == static_cast<int>(row_start[i + 1] - row_start[i]),
                        ExcInternalError());
            for (int k = 0; k < n; ++k)
              {
                const auto global = static_cast<types::global_dof_index>(A.GCID64(index[k]));
                const auto begin  = columns.begin() + row_start[i];
                const auto end    = columns.begin() + row_start[i + 1];
                const auto at     = std::lower_bound(begin, end, global);
                AssertThrow(at != end && *at == global, ExcInternalError());
                storage_position[at - columns.begin()] = k;
                if (contiguous)
                  value_position[at - columns.begin()] = offsets[row] + k;
              }
          }
        storage_known = true;
      }
    if (contiguous && (columns.empty() || value_position[0] >= 0))
      {
        for (unsigned int e = 0; e < columns.size(); ++e)
          all_values[value_position[e]] = entries[e];
        return;
      }
    for (unsigned int i = 0; i < n_owned; ++i)
      {
        const int row = A.LRID(static_cast<int>(part.local_to_global(i)));
        int       n   = 0;
        double   *values = nullptr;
        A.ExtractMyRowView(row, n, values);
        for (unsigned int e = row_start[i]; e < row_start[i + 1]; ++e)
          values[storage_position[e]] = entries[e];
      }
  }

  template <int dim>
  void
  ScalarOperators<dim>::assemble_matrix(const std::vector<double>       &diagonal,
                                        const std::vector<FaceCoupling> &interior,
                                        const std::vector<FaceCoupling> &mortar,
                                        TrilinosWrappers::SparseMatrix  &matrix) const
  {
    prepare_structure(matrix);
    const unsigned int n_owned = space.n_owned();
    for (unsigned int i = 0; i < n_owned; ++i)
      entries[diagonal_position[i]] += diagonal[i];
    unsigned int face_index = 0;
    for_each_inner_face([&](const FvFace<dim> &face, const int kind, const unsigned int f) {
      const FaceCoupling &c  = kind == 0 ? interior[f] : mortar[f];
      const auto         &at = face_position[face_index++];
      if (face.cell[0] < n_owned)
        {
          entries[at[0]] += c.ll;
          entries[at[1]] += c.lr;
        }
      if (face.cell[1] < n_owned)
        {
          entries[at[2]] += c.rl;
          entries[at[3]] += c.rr;
        }
    });
    write_entries(matrix);
  }

  template <int dim>
  void
  ScalarOperators<dim>::assemble_implicit_matrix(const FaceFluxes               &fluxes,
                                                 const double                    dt,
                                                 const double                    kappa,
                                                 TrilinosWrappers::SparseMatrix &matrix) const
  {
    const unsigned int n_owned = space.n_owned();
    prepare_structure(matrix);

    // Entries are summed in the CSR image, then written a row at a time
    // (owned rows only).
    for (unsigned int i = 0; i < n_owned; ++i)
      entries[diagonal_position[i]] += space.volume[i] / dt;
    unsigned int face_index = 0;
    for_each_inner_face([&](const FvFace<dim> &face, const int kind, const unsigned int f) {
      const double       F = kind == 0 ? fluxes.interior[f] : fluxes.mortar[f];
      const unsigned int l = face.cell[0], r = face.cell[1];
      // Flux out of l: F⁺ u_l + F⁻ u_r + κα (u_l − u_r).
      double alpha = 0;
      if (kappa != 0)
        {
          const Tensor<1, dim> d = space.centroid[r] - space.centroid[l];
          alpha = kappa * two_point_coefficient(face.area_vector, d);
        }
      const double cl = std::max(F, 0.) + alpha, cr = std::min(F, 0.) - alpha;
      const auto  &at = face_position[face_index++];
      if (l < n_owned)
        {
          entries[at[0]] += cl;
          entries[at[1]] += cr;
        }
      if (r < n_owned)
        {
          entries[at[2]] -= cl;
          entries[at[3]] -= cr;
        }
    });
    for (unsigned int f = 0; f < space.boundary_faces.size(); ++f)
      {
        // Outflow is implicit; inflow enters the right-hand side.
        const unsigned int c = space.boundary_faces[f].cell[0];
        entries[diagonal_position[c]] += std::max(fluxes.boundary[f], 0.);
      }
    write_entries(matrix);
  }

  template <int dim>
  void
  ScalarOperators<dim>::assemble_laplacian(const double                    coefficient,
                                           TrilinosWrappers::SparseMatrix &matrix) const
  {
    FaceFluxes none;
    none.interior.assign(space.interior_faces.size(), 0.);
    none.boundary.assign(space.boundary_faces.size(), 0.);
    none.mortar.assign(space.mortar_faces.size(), 0.);
    // The implicit operator with no convection and an infinite time step.
    assemble_implicit_matrix(none, std::numeric_limits<double>::infinity(), coefficient, matrix);
  }

  template class ScalarOperators<2>;
  template class ScalarOperators<3>;
} // namespace gyre
