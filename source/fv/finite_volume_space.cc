#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q1.h>

#include <gyre/fv/finite_volume_space.h>
#include <gyre/mesh/rotor_motion.h>

#include <algorithm>

namespace gyre
{
  namespace
  {
    /// MPI_Allgatherv of a vector of doubles, concatenated in rank order.
    std::vector<double>
    all_gather(const MPI_Comm comm, const std::vector<double> &mine)
    {
      const unsigned int n_ranks = Utilities::MPI::n_mpi_processes(comm);
      const int          n       = mine.size();
      std::vector<int>   counts(n_ranks), offsets(n_ranks + 1, 0);
      int ierr = MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, comm);
      AssertThrowMPI(ierr);
      for (unsigned int r = 0; r < n_ranks; ++r)
        offsets[r + 1] = offsets[r] + counts[r];
      std::vector<double> all(offsets[n_ranks]);
      ierr = MPI_Allgatherv(mine.data(), n, MPI_DOUBLE, all.data(), counts.data(),
                            offsets.data(), MPI_DOUBLE, comm);
      AssertThrowMPI(ierr);
      return all;
    }

    constexpr unsigned int record_size = 1 + 1 + 3 + 2 + 1 + 2 * ParameterPolygon::capacity;

    /// The exact cylinder integrals of the mortar pieces equal the flat mesh
    /// face's only for edges along θ or along z.
    void
    check_aligned_with_axis(const ParameterPolygon &poly)
    {
      for (unsigned int i = 0; i < poly.n; ++i)
        {
          const auto  &a = poly.v[i], &b = poly.v[(i + 1) % poly.n];
          const double dt = std::abs(b[0] - a[0]), dz = std::abs(b[1] - a[1]);
          AssertThrow(dt <= 1e-10 * (dt + dz) || dz <= 1e-10 * (dt + dz),
                      ExcMessage("an interface face on the cylinder has an edge that runs "
                                 "neither round the axis nor along it; the sliding interface "
                                 "needs faces whose edges are one or the other"));
        }
    }

  } // namespace

  template <int dim>
  FiniteVolumeSpace<dim>::FiniteVolumeSpace(CompositeMesh<dim> &mesh, const MPI_Comm comm)
    : mesh(mesh)
    , comm(comm)
    , fe(0)
    , interface(mesh.interface_radius, mesh.axis)
  {}

  template <int dim>
  types::global_dof_index
  FiniteVolumeSpace<dim>::global_index(const Part p, const types::global_dof_index dof) const
  {
    const auto &first = p == Part::stator ? first_stator_dof : first_rotor_dof;
    const unsigned int r =
      std::upper_bound(first.begin(), first.end(), dof) - first.begin() - 1;
    const types::global_dof_index start = first_stator_dof[r] + first_rotor_dof[r];
    if (p == Part::stator)
      return start + (dof - first_stator_dof[r]);
    return start + (first_stator_dof[r + 1] - first_stator_dof[r]) + (dof - first_rotor_dof[r]);
  }

  template <int dim>
  unsigned int
  FiniteVolumeSpace<dim>::local_index(
    const Part                                            p,
    const typename DoFHandler<dim>::active_cell_iterator &cell) const
  {
    std::vector<types::global_dof_index> dof(1);
    cell->get_dof_indices(dof);
    return partitioner->global_to_local(global_index(p, dof[0]));
  }

  template <int dim>
  bool
  FiniteVolumeSpace<dim>::add_rim_segments(
    const typename Triangulation<dim>::face_iterator &face,
    FvFace<dim>                                      &ff) const
  {
    // Cells that touch the interface cylinder are taken with their side on
    // it made circular. A face normal to the axis with an edge (a chord) on
    // the interface circle then gains (inside the circle) or loses
    // (outside) the circular segment between chord and arc. Both cells of
    // the face see the same change, every such cell has two such faces (top
    // and bottom), so the cells stay closed; and on a disc of the
    // interface the faces of both sides then tile the disc exactly.
    const RotationAxis<dim> &axis = mesh.axis;
    Tensor<1, dim>           S    = axis.vector_to_axis(ff.area_vector);
    if (std::abs(S[dim - 1]) < (1 - 1e-10) * ff.area_vector.norm())
      return false;
    const double R = mesh.interface_radius, tol = mesh.gap_tolerance * R;
    const std::array<unsigned int, 5> cycle{{0, 1, 3, 2, 0}};
    double                            segments = 0;
    for (unsigned int e = 0; e < 4; ++e)
      {
        const Point<dim> a = axis.to_axis(face->vertex(cycle[e]));
        const Point<dim> b = axis.to_axis(face->vertex(cycle[e + 1]));
        if (std::abs(std::hypot(a[0], a[1]) - R) < tol && std::abs(std::hypot(b[0], b[1]) - R) < tol)
          {
            const double delta =
              std::abs(std::atan2(a[0] * b[1] - a[1] * b[0], a[0] * b[0] + a[1] * b[1]));
            segments += 0.5 * R * R * (delta - std::sin(delta));
          }
      }
    if (segments == 0)
      return false;
    const double inside = axis.radius(ff.centroid) < R ? 1. : -1.;
    S[dim - 1] += (S[dim - 1] > 0 ? 1. : -1.) * inside * segments;
    ff.area_vector = axis.vector_from_axis(S);
    return true;
  }

  /// What the stages of setup() integrate with: one mapping, one pair of
  /// quadrature rules and their evaluators for all cells and faces.
  template <int dim>
  struct FiniteVolumeSpace<dim>::SetupScratch
  {
    explicit SetupScratch(const FE_DGQ<dim> &fe)
      : quadrature(2)
      , face_quadrature(2)
      , fe_values(mapping, fe, quadrature, update_JxW_values | update_quadrature_points)
      , fe_face_values(mapping, fe, face_quadrature,
                       update_JxW_values | update_quadrature_points | update_normal_vectors)
      , dof(1)
    {}

    const MappingQ1<dim>                 mapping;
    const QGauss<dim>                    quadrature;
    const QGauss<dim - 1>                face_quadrature;
    FEValues<dim>                        fe_values;
    FEFaceValues<dim>                    fe_face_values;
    std::vector<types::global_dof_index> dof;
  };

  template <int dim>
  types::global_dof_index
  FiniteVolumeSpace<dim>::global_cell_index(
    SetupScratch                                  &scratch,
    const Part                                     p,
    const typename DoFHandler<dim>::cell_iterator &cell) const
  {
    cell->get_dof_indices(scratch.dof);
    return global_index(p, scratch.dof[0]);
  }

  template <int dim>
  std::pair<double, Point<dim>>
  FiniteVolumeSpace<dim>::cell_geometry(
    SetupScratch                                         &scratch,
    const typename DoFHandler<dim>::active_cell_iterator &cell) const
  {
    FEValues<dim> &fe_values = scratch.fe_values;
    fe_values.reinit(cell);
    double     v = 0;
    Point<dim> c;
    for (unsigned int q = 0; q < scratch.quadrature.size(); ++q)
      {
        v += fe_values.JxW(q);
        c += fe_values.JxW(q) * fe_values.quadrature_point(q);
      }
    c /= v;
    // A cell with a side on the interface cylinder is taken with that
    // side circular (see add_rim_segments()): its volume gains or loses
    // the circular segment times its height.
    if (dim == 3)
      {
        // (z along the axis, in the axis frame.)
        const RotationAxis<dim> &axis = mesh.axis;
        double z_lo = std::numeric_limits<double>::max(), z_hi = -z_lo;
        for (const auto w : cell->vertex_indices())
          {
            z_lo = std::min(z_lo, axis.axial(cell->vertex(w)));
            z_hi = std::max(z_hi, axis.axial(cell->vertex(w)));
          }
        for (const auto f : cell->face_indices())
          {
            FvFace<dim> probe;
            const auto  face = cell->face(f);
            double      zf_lo = std::numeric_limits<double>::max(), zf_hi = -zf_lo;
            for (const auto w : face->vertex_indices())
              {
                zf_lo = std::min(zf_lo, axis.axial(face->vertex(w)));
                zf_hi = std::max(zf_hi, axis.axial(face->vertex(w)));
              }
            if (zf_hi - zf_lo > 1e-12 * (z_hi - z_lo))
              continue; // not normal to the axis
            Tensor<1, dim> along;
            along[dim - 1]    = 1;
            probe.area_vector = axis.vector_from_axis(along);
            probe.centroid    = face->center();
            if (add_rim_segments(face, probe))
              {
                v += (axis.vector_to_axis(probe.area_vector)[dim - 1] - 1) * (z_hi - z_lo);
                break; // top and bottom carry the same segment
              }
          }
      }
    return std::make_pair(v, c);
  }

  template <int dim>
  IndexSet
  FiniteVolumeSpace<dim>::number_cells()
  {
    const unsigned int n_ranks = Utilities::MPI::n_mpi_processes(comm);
    const unsigned int me      = Utilities::MPI::this_mpi_process(comm);

    first_rotor_dof.assign(n_ranks + 1, 0); // stays so without a rotor
    for (const Part p : mesh.parts())
      {
        DoFHandler<dim> &dh = p == Part::stator ? dof_stator : dof_rotor;
        dh.reinit(mesh.part(p));
        dh.distribute_dofs(fe);
        const IndexSet owned = dh.locally_owned_dofs();
        AssertThrow(owned.n_elements() == 0 || owned.is_contiguous(), ExcInternalError());
        const auto counts = Utilities::MPI::all_gather(comm, owned.n_elements());
        auto      &first  = p == Part::stator ? first_stator_dof : first_rotor_dof;
        first.assign(n_ranks + 1, 0);
        for (unsigned int r = 0; r < n_ranks; ++r)
          first[r + 1] = first[r] + counts[r];
        AssertThrow(owned.n_elements() == 0 || owned.nth_index_in_set(0) == first[me],
                    ExcInternalError());
      }
    AssertThrow(first_stator_dof.back() > 0, ExcMessage("the stator has no cell"));

    const types::global_dof_index n_total = first_stator_dof.back() + first_rotor_dof.back();
    const types::global_dof_index my_start = first_stator_dof[me] + first_rotor_dof[me];
    n_owned_cells = (first_stator_dof[me + 1] - first_stator_dof[me]) +
                    (first_rotor_dof[me + 1] - first_rotor_dof[me]);
    IndexSet owned(n_total);
    owned.add_range(my_start, my_start + n_owned_cells);
    return owned;
  }

  template <int dim>
  void
  FiniteVolumeSpace<dim>::record_interface_faces(SetupScratch                       &scratch,
                                                 IndexSet                           &ghosts,
                                                 std::array<std::vector<double>, 2> &records) const
  {
    const double R_j               = mesh.interface_radius;
    auto         on_interface_circle = [&](const std::vector<Point<dim>> &x) {
      for (const auto &p : x)
        if (std::abs(std::hypot(p[0], p[1]) - R_j) > mesh.gap_tolerance * R_j)
          return false;
      return true;
    };
    for (const Part p : mesh.parts())
      for (const auto &cell : dof_handler(p).active_cell_iterators())
        {
          if (cell->is_ghost())
            ghosts.add_index(global_cell_index(scratch, p, cell));
          if (!cell->is_locally_owned())
            continue;
          for (const auto f : cell->face_indices())
            if (cell->face(f)->at_boundary() &&
                cell->face(f)->boundary_id() == BoundaryIds::interface)
              {
                // The vertices in the axis frame, where the surfaces are
                // r = R and z = const.
                std::vector<Point<dim>> x;
                for (const auto v : cell->face(f)->vertex_indices())
                  x.push_back(mesh.axis.to_axis(cell->face(f)->vertex(v)));
                // A 3D face off the cylinder lies on a disc z = const (the
                // mesh check has made sure of that).
                const bool on_disc = dim == 3 && !on_interface_circle(x);
                const ParameterPolygon poly =
                  on_disc ? SlidingInterface<dim>::disc_polygon(x, mesh.interface_radius,
                                                                mesh.gap_tolerance) :
                            SlidingInterface<dim>::parameter_polygon(x);
                if (dim == 3 && !on_disc)
                  check_aligned_with_axis(poly);
                const auto [v, c] = cell_geometry(scratch, cell);
                auto      &rec    = records[static_cast<int>(p)];
                rec.push_back(global_cell_index(scratch, p, cell));
                rec.push_back(v);
                for (unsigned int d = 0; d < 3; ++d)
                  rec.push_back(d < dim ? c[d] : 0.);
                rec.push_back(on_disc ? 1. : 0.);
                rec.push_back(on_disc ? x[0][dim - 1] : 0.);
                rec.push_back(poly.n);
                for (unsigned int k = 0; k < ParameterPolygon::capacity; ++k)
                  {
                    rec.push_back(poly.v[k][0]);
                    rec.push_back(poly.v[k][1]);
                  }
              }
        }
  }

  template <int dim>
  void
  FiniteVolumeSpace<dim>::gather_interface_faces(
    const std::array<std::vector<double>, 2>  &records,
    const IndexSet                            &owned,
    IndexSet                                  &ghosts,
    std::array<std::vector<InterfaceFace>, 2> &faces,
    std::array<std::vector<double>, 2>        &face_volume) const
  {
    for (const int s : {0, 1})
      {
        const std::vector<double> all = all_gather(comm, records[s]);
        for (std::size_t k = 0; k < all.size(); k += record_size)
          {
            InterfaceFace f;
            f.cell = static_cast<types::global_dof_index>(all[k]);
            face_volume[s].push_back(all[k + 1]);
            for (unsigned int d = 0; d < 3; ++d)
              f.cell_centroid[d] = all[k + 2 + d];
            f.surface   = all[k + 5] > 0.5 ? InterfaceSurface::disc : InterfaceSurface::cylinder;
            f.plane_z   = all[k + 6];
            f.polygon.n = static_cast<unsigned int>(all[k + 7]);
            for (unsigned int i = 0; i < ParameterPolygon::capacity; ++i)
              f.polygon.v[i] = {{all[k + 8 + 2 * i], all[k + 9 + 2 * i]}};
            if (!owned.is_element(f.cell))
              ghosts.add_index(f.cell);
            faces[s].push_back(f);
          }
      }
  }

  template <int dim>
  void
  FiniteVolumeSpace<dim>::compute_geometry(
    SetupScratch                                    &scratch,
    const std::array<std::vector<InterfaceFace>, 2> &faces,
    const std::array<std::vector<double>, 2>        &face_volume)
  {
    volume.assign(n_local(), 0.);
    centroid_reference.assign(n_local(), Point<dim>());
    on_rotor.assign(n_local(), false);
    for (const int s : {0, 1})
      for (unsigned int i = 0; i < faces[s].size(); ++i)
        {
          const unsigned int l = partitioner->global_to_local(faces[s][i].cell);
          volume[l]            = face_volume[s][i];
          for (unsigned int d = 0; d < dim; ++d)
            centroid_reference[l][d] = faces[s][i].cell_centroid[d];
          on_rotor[l] = s == 1;
        }
    interior_reference.clear();
    boundary_reference.clear();
    for (const Part p : mesh.parts())
      for (const auto &cell : dof_handler(p).active_cell_iterators())
        {
          if (!cell->is_locally_owned() && !cell->is_ghost())
            continue;
          const unsigned int l = partitioner->global_to_local(global_cell_index(scratch, p, cell));
          const auto [v, c]    = cell_geometry(scratch, cell);
          volume[l]             = v;
          centroid_reference[l] = c;
          on_rotor[l]           = p == Part::rotor;
          if (!cell->is_locally_owned())
            continue;
          for (const auto f : cell->face_indices())
            add_face(scratch, p, cell, f, l);
        }
  }

  template <int dim>
  void
  FiniteVolumeSpace<dim>::add_face(SetupScratch                                         &scratch,
                                   const Part                                            p,
                                   const typename DoFHandler<dim>::active_cell_iterator &cell,
                                   const unsigned int                                    f,
                                   const unsigned int                                    l)
  {
    const auto face = cell->face(f);
    if (face->at_boundary() && face->boundary_id() == BoundaryIds::interface)
      return;
    FvFace<dim> ff;
    ff.on_rotor = p == Part::rotor;
    ff.cell     = {{l, invalid}};
    if (!face->at_boundary())
      {
        const auto nb = cell->neighbor(f);
        AssertThrow(!nb->has_children() && nb->level() == cell->level(),
                    ExcNotImplemented("hanging faces"));
        const types::global_dof_index g_nb = global_cell_index(scratch, p, nb);
        if (nb->is_locally_owned() && g_nb < global_cell_index(scratch, p, cell))
          return; // counted from the other side
        ff.cell[1] = partitioner->global_to_local(g_nb);
      }
    // Each face is integrated from one side only, the cell with the
    // smaller CellId, whichever rank does it, so that its two cells
    // see exactly opposite area vectors and moments.
    FEFaceValues<dim> &fe_face_values = scratch.fe_face_values;
    double             sign           = 1;
    if (!face->at_boundary() && cell->neighbor(f)->id() < cell->id())
      {
        fe_face_values.reinit(cell->neighbor(f), cell->neighbor_face_no(f));
        sign = -1;
      }
    else
      fe_face_values.reinit(cell, f);
    double area = 0;
    for (unsigned int q = 0; q < scratch.face_quadrature.size(); ++q)
      {
        const double         w = fe_face_values.JxW(q);
        const Tensor<1, dim> n = fe_face_values.normal_vector(q);
        const Point<dim>    &x = fe_face_values.quadrature_point(q);
        area += w;
        ff.area_vector += w * n;
        ff.centroid += w * x;
        ff.axial_moment += w * mesh.axis.moment(x, n);
      }
    ff.centroid /= area;
    ff.area_vector *= sign;
    ff.axial_moment *= sign;
    if (dim == 3)
      add_rim_segments(face, ff);
    if (face->at_boundary())
      {
        ff.boundary_id = face->boundary_id();
        boundary_reference.push_back(ff);
      }
    else
      interior_reference.push_back(ff);
  }

  template <int dim>
  void
  FiniteVolumeSpace<dim>::install_interface(std::array<std::vector<InterfaceFace>, 2> &faces)
  {
    for (const int s : {0, 1})
      {
        local_of_interface_face[s].resize(faces[s].size());
        for (unsigned int i = 0; i < faces[s].size(); ++i)
          local_of_interface_face[s][i] = partitioner->global_to_local(faces[s][i].cell);
      }
    interface = SlidingInterface<dim>(mesh.interface_radius, mesh.axis);
    interface.set_faces(std::move(faces[0]), std::move(faces[1]));
  }

  template <int dim>
  void
  FiniteVolumeSpace<dim>::setup()
  {
    const IndexSet owned = number_cells();
    IndexSet       ghosts(owned.size());

    // Off-rank face neighbours, and the interface faces of all ranks.
    SetupScratch                              scratch(fe);
    std::array<std::vector<double>, 2>        records;
    std::array<std::vector<InterfaceFace>, 2> faces;
    std::array<std::vector<double>, 2>        face_volume;
    record_interface_faces(scratch, ghosts, records);
    gather_interface_faces(records, owned, ghosts, faces, face_volume);
    ghosts.compress();
    partitioner   = std::make_shared<Utilities::MPI::Partitioner>(owned, ghosts, comm);
    n_ghost_cells = partitioner->n_ghost_indices();

    compute_geometry(scratch, faces, face_volume);
    install_interface(faces);

    // The current geometry: the reference one at angle 0.
    if (mesh.has_rotor())
      rotor_vertices_reference = mesh.rotor.get_vertices();
    centroid       = centroid_reference;
    interior_faces = interior_reference;
    boundary_faces = boundary_reference;
    set_rotor_angle(0.);
  }

  template <int dim>
  void
  FiniteVolumeSpace<dim>::set_rotor_angle(const double angle)
  {
    theta = angle;
    ++geometry_counter;
    for (unsigned int i = 0; i < n_local(); ++i)
      if (on_rotor[i])
        centroid[i] = mesh.axis.rotate_point(centroid_reference[i], theta);
    for (auto [faces, reference] : {std::make_pair(&interior_faces, &interior_reference),
                                    std::make_pair(&boundary_faces, &boundary_reference)})
      for (unsigned int f = 0; f < faces->size(); ++f)
        if ((*reference)[f].on_rotor)
          {
            (*faces)[f].area_vector = mesh.axis.rotate_vector((*reference)[f].area_vector, theta);
            (*faces)[f].centroid    = mesh.axis.rotate_point((*reference)[f].centroid, theta);
          }

    if (mesh.has_rotor())
      interface.update(theta);
    std::vector<std::array<unsigned int, 2>> old_pairs;
    old_pairs.reserve(mortar_faces.size());
    for (const FvFace<dim> &m : mortar_faces)
      old_pairs.push_back(m.cell);
    mortar_faces.clear();
    for (const MortarFace<dim> &m : interface.mortar_faces())
      {
        const unsigned int ls = local_of_interface_face[0][m.face[0]];
        const unsigned int lr = local_of_interface_face[1][m.face[1]];
        if (ls >= n_owned_cells && lr >= n_owned_cells)
          continue;
        FvFace<dim> ff;
        ff.cell        = {{ls, lr}};
        ff.area_vector = m.area_vector;
        ff.centroid    = m.centroid;
        // On a surface of revolution e·((x − o) × n) = 0: the rotation field
        // neither enters nor leaves through the interface.
        ff.axial_moment = 0;
        mortar_faces.push_back(ff);
      }
    bool same = old_pairs.size() == mortar_faces.size();
    for (unsigned int f = 0; same && f < mortar_faces.size(); ++f)
      same = old_pairs[f] == mortar_faces[f].cell;
    if (!same)
      ++version;
  }

  template <int dim>
  void
  FiniteVolumeSpace<dim>::initialize_vector(LinearAlgebra::distributed::Vector<double> &v) const
  {
    v.reinit(partitioner);
  }

  template <int dim>
  void
  FiniteVolumeSpace<dim>::cell_averages(const std::function<double(const Point<dim> &)> &f,
                                        std::vector<double> &averages,
                                        const unsigned int   n_points) const
  {
    averages.assign(n_owned_cells, 0.);
    const MappingQ1<dim> mapping;
    const QGauss<dim>    quadrature(n_points);
    FEValues<dim>        fe_values(mapping, fe, quadrature,
                                   update_JxW_values | update_quadrature_points);
    for (const Part p : mesh.parts())
      for (const auto &cell : dof_handler(p).active_cell_iterators())
        if (cell->is_locally_owned())
          {
            fe_values.reinit(cell);
            double sum = 0, v = 0;
            for (unsigned int q = 0; q < quadrature.size(); ++q)
              {
                Point<dim> x = fe_values.quadrature_point(q);
                if (p == Part::rotor)
                  x = mesh.axis.rotate_point(x, theta);
                sum += fe_values.JxW(q) * f(x);
                v += fe_values.JxW(q);
              }
            averages[local_index(p, cell)] = sum / v;
          }
  }

  template <int dim>
  void
  FiniteVolumeSpace<dim>::place_rotor_vertices(const bool at_current_angle)
  {
    const double angle = at_current_angle ? theta : 0.;
    if (!mesh.has_rotor())
      return;
    for (const auto &cell : mesh.rotor.active_cell_iterators())
      for (const auto v : cell->vertex_indices())
        cell->vertex(v) = mesh.axis.rotate_point(rotor_vertices_reference[cell->vertex_index(v)], angle);
  }

  template class FiniteVolumeSpace<2>;
  template class FiniteVolumeSpace<3>;
} // namespace gyre
