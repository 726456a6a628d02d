// Cost of one rebuild of the sliding interface (rotate the rotor geometry,
// intersect the interface faces into mortar faces, refresh the mortar face
// array) against one explicit transport step (two SOLU stages) and one
// assembly of the implicit matrix, on the reference drum (5120 cells) and
// on a 3D extruded drum of about 100 000 cells.
//
//   build/benchmarks/bench_interface        (or scripts/bench-interface.sh)
#include <deal.II/base/mpi.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>

#include <gyre/fv/scalar_operators.h>

#include <chrono>
#include <iomanip>
#include <iostream>

using namespace gyre;

namespace
{
  using Clock = std::chrono::steady_clock;

  template <typename F>
  double
  microseconds_per_call(const unsigned int n, F &&f)
  {
    const auto start = Clock::now();
    for (unsigned int i = 0; i < n; ++i)
      f(i);
    return std::chrono::duration<double, std::micro>(Clock::now() - start).count() / n;
  }

  template <int dim>
  void
  bench(const std::string &name, const MeshParameters &m, const unsigned int n_repeat)
  {
    CompositeMesh<dim> mesh(MPI_COMM_WORLD);
    build_composite_mesh(m, mesh);
    FiniteVolumeSpace<dim> space(mesh, MPI_COMM_WORLD);
    space.setup();
    ScalarOperators<dim> ops(space);
    ops.reinit();

    const double omega = 1.21, dtheta = 0.37 * space.min_interface_tangential_size() /
                                        space.interface_radius();
    // Rebuild: rotate the rotor's geometry and intersect the interface.
    const double t_rebuild = microseconds_per_call(n_repeat, [&](unsigned int i) {
      space.set_rotor_angle((i + 1) * dtheta);
    });
    SlidingInterface<dim> interface = space.sliding_interface();
    const double t_intersect = microseconds_per_call(n_repeat, [&](unsigned int i) {
      interface.update((i + 1) * dtheta);
    });

    // One Heun step of SOLU transport by the rotation field, without the
    // rebuild.
    FaceFluxes f;
    auto       flux = [&](const FvFace<dim> &face) {
      return face.axial_moment - (face.on_rotor ? omega * face.axial_moment : 0.);
    };
    for (const auto &face : space.interior_faces)
      f.interior.push_back(flux(face));
    for (const auto &face : space.boundary_faces)
      f.boundary.push_back(flux(face));
    for (const auto &face : space.mortar_faces)
      f.mortar.push_back(flux(face));
    DistributedVector u, v;
    space.initialize_vector(u);
    space.initialize_vector(v);
    for (unsigned int i = 0; i < space.n_owned(); ++i)
      u.local_element(i) = std::sin(40 * space.centroid[i][0]) * std::cos(30 * space.centroid[i][1]);
    u.update_ghost_values();
    std::vector<double> out(space.n_owned());
    auto                zero = [](types::boundary_id, const Point<dim> &, double) { return 0.; };
    const double        dt   = 1e-4;
    const double t_step = microseconds_per_call(n_repeat, [&](unsigned int) {
      for (DistributedVector *w : {&u, &v})
        {
          std::fill(out.begin(), out.end(), 0.);
          ops.compute_gradients(*w, false);
          ops.add_convective_outflow(*w, f, Reconstruction::solu, zero, out);
          for (unsigned int i = 0; i < space.n_owned(); ++i)
            (w == &u ? v : u).local_element(i) = w->local_element(i) - dt / space.volume[i] * out[i];
          (w == &u ? v : u).update_ghost_values();
        }
    });
    TrilinosWrappers::SparseMatrix matrix;
    const double t_matrix = microseconds_per_call(std::max(1u, n_repeat / 4), [&](unsigned int) {
      ops.assemble_implicit_matrix(f, dt, 0., matrix);
    });

    if (Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
      std::cout << std::left << std::setw(22) << name << std::right << std::setw(9)
                << space.n_global() << std::setw(8)
                << space.sliding_interface().faces(Part::stator).size() << "/" << std::left
                << std::setw(6) << space.sliding_interface().faces(Part::rotor).size()
                << std::right << std::setw(8) << space.sliding_interface().mortar_faces().size()
                << std::fixed << std::setprecision(1) << std::setw(12) << t_rebuild
                << std::setw(12) << t_intersect << std::setw(12) << t_step << std::setw(9)
                << std::setprecision(3) << t_rebuild / t_step << std::setprecision(1)
                << std::setw(12) << t_matrix << std::endl;
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  if (Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
    std::cout << "Times in microseconds per call, " << Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD)
              << " rank(s).\n"
              << "rebuild = rotate rotor geometry + intersect + mortar array; "
                 "intersect = mortar faces alone;\n"
                 "step = one explicit SOLU Heun step without the rebuild; "
                 "matrix = implicit matrix (sparsity + values).\n\n"
              << std::left << std::setw(22) << "mesh" << std::right << std::setw(9) << "cells"
              << std::setw(15) << "faces S/R" << std::setw(8) << "mortars" << std::setw(12)
              << "rebuild" << std::setw(12) << "intersect" << std::setw(12) << "step"
              << std::setw(9) << "reb/step" << std::setw(12) << "matrix" << std::endl;
  MeshParameters drum; // the reference drum: 3840 + 1280 cells
  bench<2>("2D drum", drum, 400);
  MeshParameters drum3 = drum;
  drum3.stator_axial_cells = 20;
  drum3.rotor_axial_cells  = 16; // non-matching along the axis too
  bench<3>("3D drum (extruded)", drum3, 20);
  return 0;
}
