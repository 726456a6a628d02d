// The passive-scalar transport through a spinning rotor: conservation,
// discrete geometric conservation, exactness of the operators on linear
// fields across mortar faces, and the convergence order.
#include <gtest/gtest.h>

#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>

#include <gyre/fv/linear_solve.h>
#include <gyre/fv/scalar_operators.h>
#include <gyre/solver/passive_scalar.h>

#include <array>
#include <cmath>
#include <iomanip>
#include <iostream>

using namespace gyre;

namespace
{
  bool
  root()
  {
    return Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
  }

  /// A small drum: 12x12 core block + 4-cell ring (48 interface faces),
  /// crown 64 x 2 (64 faces); in 3D extruded with 3 (stator) / 4 (rotor)
  /// layers.
  MeshParameters
  small_drum()
  {
    MeshParameters m;
    m.core_square_cells  = 12;
    m.core_ring_cells    = 4;
    m.rotor_cells_around = 64;
    m.rotor_radial_cells = 2;
    m.stator_axial_cells = 3;
    m.rotor_axial_cells  = 4;
    return m;
  }

  PassiveScalarParameters
  steps(const unsigned int n, const std::string &name)
  {
    PassiveScalarParameters p;
    p.end_time         = 1e9;
    p.max_steps        = n;
    p.max_dt           = 0.01;
    p.write_vtu        = false;
    p.progress_interval = 1e9;
    p.output_directory = "output-" + name;
    return p;
  }

  template <int dim>
  PassiveScalarSummary
  run(const MeshParameters &m, const PassiveScalarParameters &p)
  {
    PassiveScalarProblem<dim> problem(m, p, MPI_COMM_WORLD);
    return problem.run();
  }

  /// A mesh built from m with its finite-volume space and operators set up
  /// (the order TwoFluidProblem uses: members first, then the mesh).
  template <int dim>
  struct Discretisation
  {
    explicit Discretisation(const MeshParameters &m)
      : mesh(MPI_COMM_WORLD)
      , space(mesh, MPI_COMM_WORLD)
      , ops(space)
    {
      build_composite_mesh(m, mesh);
      space.setup();
      ops.reinit();
    }
    CompositeMesh<dim>     mesh;
    FiniteVolumeSpace<dim> space;
    ScalarOperators<dim>   ops;
  };
} // namespace

TEST(PassiveScalar, mass_conserved_over_2000_steps_with_spinning_rotor_2d)
{
  for (const std::string integrator : {"explicit", "implicit"})
    {
      auto p          = steps(2000, "mass-2d-" + integrator);
      p.integrator    = integrator;
      p.rotor_omega   = "-2.3";
      p.fluid_omega   = 1.7;
      p.blob_centre   = Point<3>(0.1, 0., 0.);
      const auto s    = run<2>(small_drum(), p);
      EXPECT_EQ(s.n_steps, 2000u);
      EXPECT_LE(s.max_relative_mass_change, 1e-12) << integrator;
      if (root())
        std::cout << integrator << " 2D: largest relative mass change over 2000 steps "
                  << s.max_relative_mass_change << std::endl;
    }
}

TEST(PassiveScalar, mass_conserved_over_2000_steps_with_spinning_rotor_3d)
{
  auto p        = steps(2000, "mass-3d");
  p.rotor_omega = "-2.3";
  p.fluid_omega = 1.7;
  p.blob_centre = Point<3>(0.1, 0., 0.);
  MeshParameters m = small_drum();
  m.core_square_cells  = 6;
  m.core_ring_cells    = 2;
  m.rotor_cells_around = 32;
  const auto s         = run<3>(m, p);
  EXPECT_LE(s.max_relative_mass_change, 1e-12);
  if (root())
    std::cout << "3D: largest relative mass change over 2000 steps " << s.max_relative_mass_change
              << std::endl;
}

TEST(PassiveScalar, uniform_field_preserved_on_spinning_rotor)
{
  // Zero fluid velocity (the mesh alone moves: discrete GCL) and rigid
  // co-rotation of the fluid with the rotor, 2D and 3D.
  for (const double fluid : {0., 1.21})
    {
      auto p              = steps(1000, "uniform");
      p.rotor_omega       = "1.21";
      p.fluid_omega       = fluid;
      p.initial_condition = "uniform";
      p.uniform_value     = 1.;
      const auto s2       = run<2>(small_drum(), p);
      EXPECT_LE(s2.max_deviation_from_uniform, 1e-12) << "2D, fluid Ω = " << fluid;
      MeshParameters m     = small_drum();
      m.core_square_cells  = 6;
      m.core_ring_cells    = 2;
      m.rotor_cells_around = 32;
      p.max_steps          = 300;
      const auto s3        = run<3>(m, p);
      EXPECT_LE(s3.max_deviation_from_uniform, 1e-12) << "3D, fluid Ω = " << fluid;
      if (root())
        std::cout << "fluid Ω = " << fluid << ": largest |u − 1| " << s2.max_deviation_from_uniform
                  << " (2D, 1000 steps), " << s3.max_deviation_from_uniform
                  << " (3D, 300 steps)" << std::endl;
    }
}

template <int dim>
void
check_linear_fields_exact(const MeshParameters &m)
{
  Discretisation<dim>     d(m);
  FiniteVolumeSpace<dim> &space = d.space;
  ScalarOperators<dim>   &ops   = d.ops;
  Tensor<1, dim> a;
  a[0] = 0.7;
  a[1] = -1.3;
  if (dim == 3)
    a[dim - 1] = 0.4;
  for (const double theta : {0.0, 0.3731, 2.0})
    {
      space.set_rotor_angle(theta);
      DistributedVector u;
      space.initialize_vector(u);
      for (unsigned int i = 0; i < space.n_local(); ++i)
        u.local_element(i) = 2. + a * space.centroid[i];
      // With the mortar neighbours in every interface cell's fit, and (the
      // default) only where a cell's own part does not span the space.
      for (const bool always : {true, false})
        {
          ops.set_mortar_gradients(always);
          ops.compute_gradients(u, false);
          double worst = 0;
          for (unsigned int i = 0; i < space.n_owned(); ++i)
            worst = std::max(worst, (ops.gradients()[i] - a).norm() / a.norm());
          // Including the ghosts, which come from their owners.
          for (unsigned int i = space.n_owned(); i < space.n_local(); ++i)
            worst = std::max(worst, (ops.gradients()[i] - a).norm() / a.norm());
          EXPECT_LE(worst, 1e-9) << dim << "D, theta = " << theta << ", always " << always;
        }

      // Two-point flux + correction is exact for a linear field: the net
      // diffusive outflow of a cell is −κ a·ΣS over its inner faces,
      // which vanishes for cells that touch no wall.
      std::vector<double> out(space.n_owned(), 0.);
      ops.add_diffusive_outflow(u, 1., true, out);
      std::vector<bool> at_wall(space.n_owned(), false);
      for (const auto &f : space.boundary_faces)
        at_wall[f.cell[0]] = true;
      double worst_flux = 0, scale = 0;
      for (unsigned int i = 0; i < space.n_owned(); ++i)
        {
          scale = std::max(scale, a.norm() * std::pow(space.volume[i], (dim - 1.) / dim));
          if (!at_wall[i])
            worst_flux = std::max(worst_flux, std::abs(out[i]));
        }
      EXPECT_LE(worst_flux, 1e-9 * scale) << dim << "D, theta = " << theta;
    }
}

TEST(ScalarOperators, gradient_and_diffusion_exact_for_linear_fields_across_mortar_faces)
{
  check_linear_fields_exact<2>(small_drum());
  MeshParameters m     = small_drum();
  m.core_square_cells  = 6;
  m.core_ring_cells    = 2;
  m.rotor_cells_around = 32;
  check_linear_fields_exact<3>(m);
}

// A column one cell wide: each cell's neighbours lie along y only, so its
// normal matrix is singular. The fit must still give the slope along the
// column (it used to give no slope at all) and none across it.
TEST(ScalarOperators, gradient_along_a_column_one_cell_wide)
{
  if (Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD) > 1)
    GTEST_SKIP() << "one column of 8 cells";
  MeshParameters m;
  m.type        = "box";
  m.box_width   = 0.01;
  m.box_height  = 0.08;
  m.box_cells_x = 1;
  m.box_cells_y = 8;
  Discretisation<2>     d(m);
  FiniteVolumeSpace<2> &space = d.space;
  ScalarOperators<2>   &ops   = d.ops;
  DistributedVector u;
  space.initialize_vector(u);
  for (unsigned int i = 0; i < space.n_local(); ++i)
    u.local_element(i) = 2. + 5. * space.centroid[i][0] - 3. * space.centroid[i][1];
  ops.compute_gradients(u, false);
  ASSERT_EQ(space.n_owned(), 8u);
  for (unsigned int i = 0; i < space.n_owned(); ++i)
    {
      EXPECT_NEAR(ops.gradients()[i][0], 0., 1e-12) << "cell " << i;
      EXPECT_NEAR(ops.gradients()[i][1], -3., 1e-12) << "cell " << i;
    }
}

TEST(ScalarOperators, gradient_next_to_the_interface_is_as_accurate_as_inside_whatever_the_other_side)
{
  // An annulus whose stator (48 cells around) meets a rotor of 48 (matching
  // faces) or 64 (non-matching) cells around, and a quadratic field. Three
  // fits for the stator's cells next to the interface:
  // - every mortar neighbour in the fit: an irregular stencil that changes
  //   with the other side's mesh (it cost the convective Couette flow its
  //   order);
  // - the stator's own neighbours alone: independent of the other side but
  //   one-sided across the interface, an O(h) error;
  // - own neighbours plus virtual neighbours mirrored across the interface
  //   (the default): regular, and as accurate as in the stator's interior.
  if (Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD) > 1)
    GTEST_SKIP() << "compares cells of two meshes in serial";
  struct Errors
  {
    double interface = 0, inside = 0;
    std::vector<Tensor<1, 2>> at_interface;
  };
  auto stator_gradients = [](const unsigned int rotor_around, const int mode) {
    MeshParameters m;
    m.type                = "annulus";
    m.rotor_outside       = false;
    m.interface_radius    = 0.075;
    m.stator_cells_around = 48;
    m.stator_radial_cells = 4;
    m.rotor_cells_around  = rotor_around;
    m.rotor_radial_cells  = 4;
    Discretisation<2>     d(m);
    FiniteVolumeSpace<2> &space = d.space;
    ScalarOperators<2>   &ops   = d.ops;
    ops.set_mortar_gradients(mode == 0);
    ops.set_mirror_neighbours(mode == 2);
    DistributedVector u;
    space.initialize_vector(u);
    for (unsigned int i = 0; i < space.n_local(); ++i)
      {
        const Point<2> &x = space.centroid[i];
        u.local_element(i) = 100. * (x[0] * x[0] + 3. * x[0] * x[1]);
      }
    ops.compute_gradients(u, false);
    std::vector<bool> at_interface(space.n_local(), false), at_wall(space.n_local(), false);
    for (const auto &f : space.mortar_faces)
      at_interface[f.cell[0]] = at_interface[f.cell[1]] = true;
    for (const auto &f : space.boundary_faces)
      at_wall[f.cell[0]] = true;
    Errors e;
    for (unsigned int i = 0; i < space.n_owned(); ++i)
      if (!space.on_rotor[i] && !at_wall[i])
        {
          const Point<2> &x = space.centroid[i];
          Tensor<1, 2>    exact;
          exact[0]            = 100. * (2 * x[0] + 3 * x[1]);
          exact[1]            = 100. * 3 * x[0];
          const double error  = (ops.gradients()[i] - exact).norm() / exact.norm();
          double      &worst  = at_interface[i] ? e.interface : e.inside;
          worst               = std::max(worst, error);
          if (at_interface[i])
            e.at_interface.push_back(ops.gradients()[i]);
        }
    return e;
  };
  const char *names[] = {"every mortar neighbour", "own part alone", "own part + mirrored"};
  std::cout << "largest relative gradient error of the stator's cells (not at a wall)\n"
            << "fit                       rotor cells  next to the interface  inside  "
               "change with the rotor's mesh\n";
  std::array<std::array<Errors, 2>, 3> e;
  double                               e0_change = 0;
  for (int mode = 0; mode < 3; ++mode)
    {
      e[mode] = {{stator_gradients(48, mode), stator_gradients(64, mode)}};
      ASSERT_EQ(e[mode][0].at_interface.size(), e[mode][1].at_interface.size());
      double change = 0;
      for (unsigned int i = 0; i < e[mode][0].at_interface.size(); ++i)
        change = std::max(change, (e[mode][0].at_interface[i] - e[mode][1].at_interface[i]).norm() /
                                    e[mode][0].at_interface[i].norm());
      for (int k = 0; k < 2; ++k)
        std::cout << std::left << std::setw(26) << names[mode] << std::setw(13) << (k ? 64 : 48)
                  << std::setw(23) << e[mode][k].interface << std::setw(12) << e[mode][k].inside
                  << (k ? std::to_string(change) : "") << "\n";
      if (mode == 0)
        {
          EXPECT_GT(change, 1e-3) << "the premise: the other side's mesh changes the fit";
          e0_change = change;
        }
      if (mode == 1)
        {
          EXPECT_LE(change, 1e-12);
        }
      if (mode == 2)
        {
          // The other side's mesh changes it by less than the fit's own
          // error inside, and by less than half as much as the irregular
          // stencil's.
          EXPECT_LE(change, e[2][0].inside);
          EXPECT_LE(change, 0.5 * e0_change);
          for (int k = 0; k < 2; ++k)
            EXPECT_LE(e[mode][k].interface, 1.5 * e[mode][k].inside) << k;
        }
    }
  // The one-sided fit is the less accurate next to the interface.
  EXPECT_GT(e[1][0].interface, 2 * e[1][0].inside);
}

namespace
{
  /// The blob case p on mesh m at refinement levels 1 to 3, with the rotor
  /// still and turning at `rotor_omega`: L1 errors [still, spinning] per
  /// level, after printing the table with the observed orders.
  std::array<std::vector<double>, 2>
  blob_convergence(MeshParameters m, PassiveScalarParameters p, const double rotor_omega)
  {
    p.end_time          = 2.;
    p.write_vtu         = false;
    p.progress_interval = 1e9;
    std::array<std::vector<double>, 2> error;
    std::vector<unsigned int>          cells, n_steps[2];
    for (unsigned int level = 1; level <= 3; ++level)
      {
        m.refinements = level;
        for (const int spinning : {0, 1})
          {
            p.rotor_omega      = spinning ? std::to_string(rotor_omega) : "0";
            p.output_directory = "output-convergence";
            const auto s       = run<2>(m, p);
            error[spinning].push_back(s.l1_error);
            n_steps[spinning].push_back(s.n_steps);
            if (spinning)
              cells.push_back(s.n_cells);
          }
      }
    if (root())
      {
        std::cout << "\n  cells | still: steps   L1 error  order | spinning: steps   L1 error  order"
                     " | spinning/still\n";
        for (unsigned int k = 0; k < cells.size(); ++k)
          {
            std::cout << std::setw(7) << cells[k];
            for (const int s : {0, 1})
              {
                std::cout << " | " << std::setw(13) << n_steps[s][k] << std::setw(11)
                          << std::setprecision(4) << error[s][k] << std::setw(7);
                if (k > 0)
                  std::cout << std::setprecision(3) << std::log2(error[s][k - 1] / error[s][k]);
                else
                  std::cout << "-";
              }
            std::cout << " | " << std::setprecision(4) << error[1][k] / error[0][k] << "\n";
          }
        std::cout << std::endl;
      }
    for (unsigned int k = 1; k < cells.size(); ++k)
      for (const int s : {0, 1})
        EXPECT_GE(std::log2(error[s][k - 1] / error[s][k]), 1.8)
          << (s ? "spinning" : "still") << ", level " << k + 1;
    return error;
  }
} // namespace

TEST(PassiveScalar, blob_converges_at_second_order_through_spinning_rotor)
{
  // One revolution of the fluid (Ω = π rad/s, 2 s) with the blob on the
  // interface, unlimited SOLU + Heun, Δt from CFL 0.5 and the rotation
  // limit. The rotor turns at 2Ω, so that the blob moves over the rotor's
  // cells as fast as over a still mesh, only the other way: any difference
  // to the still mesh comes from the interface sliding by 2Ω. The flow is
  // tangential to the interface, so nothing crosses it (see the next test).
  PassiveScalarParameters p;
  p.fluid_omega = M_PI;
  p.blob_centre = Point<3>(0.1, 0., 0.);
  p.blob_width  = 0.03;
  const auto error = blob_convergence(small_drum(), p, 2 * M_PI);
  for (unsigned int k = 0; k < error[0].size(); ++k)
    EXPECT_NEAR(error[1][k] / error[0][k], 1., 0.1) << "level " << k + 1;
}

TEST(PassiveScalar, blob_crossing_the_spinning_interface_converges_at_second_order)
{
  // The fluid turns about c = (0.02, 0) m, off the drum's axis: the blob
  // (σ = 0.012 m, starting at r = 0.07 m) crosses the interface, moved in
  // to r = 0.05 m, twice in its revolution, and stays clear of the wall.
  // Still rotor against a rotor turning at 2Ω: both converge at second
  // order, and the sliding interface costs at most 10 % of the error.
  MeshParameters m     = small_drum();
  m.interface_radius   = 0.05;
  m.rotor_radial_cells = 7;
  PassiveScalarParameters p;
  p.fluid_omega     = M_PI;
  p.rotation_centre = Point<3>(0.02, 0., 0.);
  p.blob_centre     = Point<3>(0.07, 0., 0.);
  p.blob_width      = 0.012;
  const auto error  = blob_convergence(m, p, 2 * M_PI);
  for (unsigned int k = 0; k < error[0].size(); ++k)
    EXPECT_LE(error[1][k] / error[0][k], 1.1) << "level " << k + 1;
}

namespace
{
  /// A rotor shorter than the stator: the interface is a cylinder and two
  /// discs, non-matching on all three.
  MeshParameters
  short_rotor_cylinder()
  {
    MeshParameters m;
    m.type                = "cylinder";
    m.outer_radius        = 0.12;
    m.interface_radius    = 0.08;
    m.height              = 0.1;
    m.rotor_bottom        = 0.03;
    m.rotor_top           = 0.07;
    m.core_square_cells   = 6;
    m.core_ring_cells     = 2;
    m.stator_radial_cells = 3;
    m.stator_axial_cells  = 10;
    m.rotor_cells_around  = 32;
    m.rotor_radial_cells  = 3;
    m.rotor_axial_cells   = 5;
    return m;
  }

  /// Largest |Σ_f S_f| over the owned cells, relative to V^((d−1)/d), with
  /// each cell's interface faces replaced by its mortar pieces.
  template <int dim>
  double
  worst_cell_closure(const FiniteVolumeSpace<dim> &space)
  {
    std::vector<Tensor<1, dim>> sum(space.n_owned());
    for (const auto *faces : {&space.interior_faces, &space.mortar_faces, &space.boundary_faces})
      for (const auto &f : *faces)
        {
          if (f.cell[0] < space.n_owned())
            sum[f.cell[0]] += f.area_vector;
          if (f.cell[1] != FiniteVolumeSpace<dim>::invalid && f.cell[1] < space.n_owned())
            sum[f.cell[1]] -= f.area_vector;
        }
    double worst = 0;
    for (unsigned int i = 0; i < space.n_owned(); ++i)
      worst = std::max(worst, sum[i].norm() / std::pow(space.volume[i], (dim - 1.) / dim));
    return Utilities::MPI::max(worst, MPI_COMM_WORLD);
  }

  template <int dim>
  void
  check_closure_and_tiling(const MeshParameters &m, const double expected_interface_measure)
  {
    CompositeMesh<dim> mesh(MPI_COMM_WORLD);
    build_composite_mesh(m, mesh);
    FiniteVolumeSpace<dim> space(mesh, MPI_COMM_WORLD);
    space.setup();
    for (const double theta : {0., 1e-9, 0.2345, 2 * M_PI / 32, 17.3})
      {
        space.set_rotor_angle(theta);
        EXPECT_LE(worst_cell_closure(space), 1e-12) << dim << "D " << m.type << ", θ = " << theta;
        // The interface's own invariants on this mesh (every rank has them all).
        const auto         &interface = space.sliding_interface();
        std::vector<double> sum[2];
        double              total = 0;
        for (const int s : {0, 1})
          sum[s].assign(interface.faces(static_cast<Part>(s)).size(), 0.);
        for (const auto &mortar : interface.mortar_faces())
          {
            sum[0][mortar.face[0]] += mortar.measure;
            sum[1][mortar.face[1]] += mortar.measure;
            total += mortar.measure;
          }
        double worst = 0;
        for (const int s : {0, 1})
          for (unsigned int i = 0; i < sum[s].size(); ++i)
            {
              const double measure = interface.face_measure(static_cast<Part>(s), i);
              worst = std::max(worst, std::abs(sum[s][i] - measure) / measure);
            }
        EXPECT_LE(worst, 1e-12) << dim << "D " << m.type << ", θ = " << theta;
        EXPECT_NEAR(total, expected_interface_measure, 1e-12 * expected_interface_measure);
      }
  }
} // namespace

TEST(FiniteVolumeSpace, cells_stay_closed_and_mortars_tile_the_interface)
{
  const double R = 0.1;
  check_closure_and_tiling<2>(small_drum(), 2 * M_PI * R);
  MeshParameters m     = small_drum();
  m.core_square_cells  = 6;
  m.core_ring_cells    = 2;
  m.rotor_cells_around = 32;
  check_closure_and_tiling<3>(m, 2 * M_PI * R * m.height);
  // Cylinder + two discs: 2πR(z1 − z0) + 2πR².
  const MeshParameters c = short_rotor_cylinder();
  check_closure_and_tiling<3>(c, 2 * M_PI * c.interface_radius * (c.rotor_top - c.rotor_bottom) +
                                   2 * M_PI * c.interface_radius * c.interface_radius);
}

TEST(PassiveScalar, short_rotor_cylinder_conserves_mass_and_preserves_uniform_field)
{
  auto p        = steps(2000, "cylinder-mass");
  p.rotor_omega = "-2.3";
  p.fluid_omega = 1.7;
  p.blob_centre = Point<3>(0.08, 0., 0.);
  const auto s  = run<3>(short_rotor_cylinder(), p);
  EXPECT_LE(s.max_relative_mass_change, 1e-12);
  for (const double fluid : {0., 1.21})
    {
      auto q              = steps(500, "cylinder-uniform");
      q.rotor_omega       = "1.21";
      q.fluid_omega       = fluid;
      q.initial_condition = "uniform";
      const auto u        = run<3>(short_rotor_cylinder(), q);
      EXPECT_LE(u.max_deviation_from_uniform, 1e-12) << "fluid Ω = " << fluid;
    }
  if (root())
    std::cout << "short-rotor cylinder: largest relative mass change over 2000 steps "
              << s.max_relative_mass_change << std::endl;
}

namespace
{
  /// c I on n rows spread over the ranks.
  void
  scaled_identity(TrilinosWrappers::SparseMatrix &A, const IndexSet &owned, const double c)
  {
    TrilinosWrappers::SparsityPattern sp(owned, MPI_COMM_WORLD, 1);
    for (const auto i : owned)
      sp.add(i, i);
    sp.compress();
    A.reinit(sp);
    for (const auto i : owned)
      A.set(i, i, c);
    A.compress(VectorOperation::insert);
  }
} // namespace

TEST(ReusedPreconditioner, rebuilds_when_old_or_slow_and_keeps_its_own_matrix)
{
  const unsigned int n_ranks = Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD);
  const IndexSet     owned   = Utilities::create_evenly_distributed_partitioning(
    Utilities::MPI::this_mpi_process(MPI_COMM_WORLD), n_ranks, 8 * n_ranks);
  TrilinosWrappers::SparseMatrix A;
  scaled_identity(A, owned, 2.);

  ReusedPreconditioner<TrilinosWrappers::PreconditionILU> P(3);
  // Three solves on one build, then a new one.
  for (unsigned int k = 0; k < 3; ++k)
    {
      P.get(A);
      P.record(5);
    }
  EXPECT_EQ(P.builds(), 1u);
  P.get(A);
  EXPECT_EQ(P.builds(), 2u);
  // A solve slower than 1.5 x 4 + 2 iterations forces the next build.
  P.record(4);
  P.get(A);
  P.record(8);
  P.get(A);
  EXPECT_EQ(P.builds(), 2u);
  P.record(9);

  // The kept preconditioner is that of the matrix it was built from, even
  // after the caller's matrix is rebuilt (another pattern's object).
  const auto &kept = P.get(A); // built from 2 I
  EXPECT_EQ(P.builds(), 3u);
  scaled_identity(A, owned, 4.);
  TrilinosWrappers::MPI::Vector x(owned, MPI_COMM_WORLD), y(owned, MPI_COMM_WORLD);
  for (const auto i : owned)
    x[i] = 1. + i;
  x.compress(VectorOperation::insert);
  kept.vmult(y, x);
  for (const auto i : owned)
    EXPECT_DOUBLE_EQ(y[i], 0.5 * (1. + i));

  // max_age 1: a build for every use.
  ReusedPreconditioner<TrilinosWrappers::PreconditionILU> every(1);
  for (unsigned int k = 0; k < 4; ++k)
    {
      every.get(A);
      every.record(1);
    }
  EXPECT_EQ(every.builds(), 4u);
}

TEST(KrylovSolve, a_bicgstab_breakdown_is_solved_by_gmres)
{
  // Blocks [[0, 1], [-1, 0]] and b = 1 on the even rows: r·Ar = 0 for the
  // first residual, so BiCGStab breaks down at its first step; the
  // solution is 1 on the odd rows.
  const unsigned int n_ranks = Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD);
  const IndexSet     owned   = Utilities::create_evenly_distributed_partitioning(
    Utilities::MPI::this_mpi_process(MPI_COMM_WORLD), n_ranks, 8 * n_ranks);
  TrilinosWrappers::SparsityPattern sp(owned, MPI_COMM_WORLD, 1);
  for (const auto i : owned)
    sp.add(i, i % 2 == 0 ? i + 1 : i - 1);
  sp.compress();
  TrilinosWrappers::SparseMatrix A(sp);
  for (const auto i : owned)
    A.set(i, i % 2 == 0 ? i + 1 : i - 1, i % 2 == 0 ? 1. : -1.);
  A.compress(VectorOperation::insert);
  auto partitioner = std::make_shared<Utilities::MPI::Partitioner>(owned, MPI_COMM_WORLD);
  DistributedVector b(partitioner), x(partitioner);
  for (const auto i : owned)
    b[i] = i % 2 == 0 ? 1. : 0.;
  const TrilinosWrappers::PreconditionIdentity identity;
  {
    // The premise: BiCGStab alone fails on this system.
    TrilinosWrappers::MPI::Vector xt(owned, MPI_COMM_WORLD), bt(owned, MPI_COMM_WORLD);
    for (const auto i : owned)
      bt[i] = b[i];
    bt.compress(VectorOperation::insert);
    SolverControl                  control(10, 1e-12);
    TrilinosWrappers::SolverBicgstab bicgstab(control);
    EXPECT_ANY_THROW(bicgstab.solve(A, xt, bt, identity));
  }
  const unsigned int iterations =
    krylov_solve<TrilinosWrappers::SolverBicgstab>("skew", 1.5, A, b, x, identity, 1e-12, 10);
  EXPECT_LE(iterations, 10u);
  for (const auto i : owned)
    EXPECT_NEAR(x[i], i % 2 == 0 ? 0. : 1., 1e-12) << "row " << i;
}

TEST(KrylovSolve, a_stale_preconditioner_is_rebuilt_once)
{
  // A diagonal system with nine distinct scales (1 … 1e8): GMRES needs nine
  // iterations with a preconditioner built on another matrix (the identity
  // here), one with Jacobi built on this one. With five allowed, the stale
  // solve fails; given `rebuild`, the solve succeeds after one rebuild.
  const unsigned int n_ranks = Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD);
  const IndexSet     owned   = Utilities::create_evenly_distributed_partitioning(
    Utilities::MPI::this_mpi_process(MPI_COMM_WORLD), n_ranks, 18 * n_ranks);
  TrilinosWrappers::SparsityPattern sp(owned, MPI_COMM_WORLD, 1);
  for (const auto i : owned)
    sp.add(i, i);
  sp.compress();
  TrilinosWrappers::SparseMatrix A(sp), I(sp);
  for (const auto i : owned)
    {
      A.set(i, i, std::pow(10., double(i % 9)));
      I.set(i, i, 1.);
    }
  A.compress(VectorOperation::insert);
  I.compress(VectorOperation::insert);
  auto partitioner = std::make_shared<Utilities::MPI::Partitioner>(owned, MPI_COMM_WORLD);
  DistributedVector b(partitioner), x(partitioner);
  for (const auto i : owned)
    b[i] = 1.;
  TrilinosWrappers::PreconditionJacobi jacobi;
  jacobi.initialize(I);
  EXPECT_ANY_THROW(
    krylov_solve<TrilinosWrappers::SolverGMRES>("stale", 0., A, b, x, jacobi, 1e-12, 5));
  unsigned int rebuilds = 0;
  x                     = 0;
  const unsigned int iterations = krylov_solve<TrilinosWrappers::SolverGMRES>(
    "rebuilt", 0., A, b, x, jacobi, 1e-12, 5, 0., [&]() {
      ++rebuilds;
      jacobi.initialize(A);
    });
  EXPECT_EQ(rebuilds, 1u);
  EXPECT_LE(iterations, 2u);
  for (const auto i : owned)
    EXPECT_NEAR(x[i] * std::pow(10., double(i % 9)), 1., 1e-10) << "row " << i;
}
