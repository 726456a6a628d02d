#include <gtest/gtest.h>

#include <gyre/mesh/composite_mesh.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <fstream>

using namespace gyre;

namespace
{
  template <int dim>
  unsigned int
  n_interface_faces(const Triangulation<dim> &tria)
  {
    unsigned int n = 0;
    for (const auto &cell : tria.active_cell_iterators())
      if (cell->is_locally_owned())
        for (const auto f : cell->face_indices())
          if (cell->face(f)->at_boundary() &&
              cell->face(f)->boundary_id() == BoundaryIds::interface)
            ++n;
    return Utilities::MPI::sum(n, MPI_COMM_WORLD);
  }

  // deal.II wraps long messages over several lines.
  std::string
  collapse(const std::string &s)
  {
    std::string out;
    for (const char c : s)
      if (!std::isspace(static_cast<unsigned char>(c)))
        out += c;
      else if (!out.empty() && out.back() != ' ')
        out += ' ';
    return out;
  }

  template <int dim>
  std::string
  build_error(const MeshParameters &p)
  {
    CompositeMesh<dim> mesh(MPI_COMM_WORLD);
    try
      {
        build_composite_mesh(p, mesh);
      }
    catch (const std::exception &e)
      {
        return e.what();
      }
    return "";
  }
} // namespace

TEST(CompositeMesh, reference_drum_has_1280_crown_and_3840_core_cells)
{
  MeshParameters     p; // the defaults are the reference drum
  CompositeMesh<2>   mesh(MPI_COMM_WORLD);
  build_composite_mesh(p, mesh);
  EXPECT_EQ(mesh.stator.n_global_active_cells(), 3840u);
  EXPECT_EQ(mesh.rotor.n_global_active_cells(), 1280u);
  EXPECT_EQ(n_interface_faces(mesh.stator), 192u);
  EXPECT_EQ(n_interface_faces(mesh.rotor), 256u);
}

TEST(CompositeMesh, refinement_multiplies_cells_by_four)
{
  MeshParameters p;
  p.refinements = 1;
  CompositeMesh<2> mesh(MPI_COMM_WORLD);
  build_composite_mesh(p, mesh);
  EXPECT_EQ(mesh.stator.n_global_active_cells() + mesh.rotor.n_global_active_cells(), 20480u);
}

TEST(CompositeMesh, annulus_with_rotor_inside_and_outside)
{
  for (const bool outside : {true, false})
    {
      MeshParameters p;
      p.type                = "annulus";
      p.inner_radius        = 0.05;
      p.interface_radius    = 0.075;
      p.outer_radius        = 0.1;
      p.rotor_outside       = outside;
      p.stator_cells_around = 96;
      p.rotor_cells_around  = 128;
      CompositeMesh<2> mesh(MPI_COMM_WORLD);
      build_composite_mesh(p, mesh);
      EXPECT_EQ(n_interface_faces(mesh.stator), 96u);
      EXPECT_EQ(n_interface_faces(mesh.rotor), 128u);
      // The rotor's cells lie on the side asked for.
      for (const auto &cell : mesh.rotor.active_cell_iterators())
        EXPECT_EQ(cell->center().norm() > 0.075, outside);
    }
}

TEST(CompositeMesh, extruded_cylinder_is_non_matching_along_the_axis)
{
  MeshParameters p;
  p.core_square_cells  = 4;
  p.core_ring_cells    = 2;
  p.rotor_cells_around = 24;
  p.rotor_radial_cells = 2;
  p.stator_axial_cells = 3;
  p.rotor_axial_cells  = 4;
  CompositeMesh<3> mesh(MPI_COMM_WORLD);
  build_composite_mesh(p, mesh);
  EXPECT_EQ(mesh.stator.n_global_active_cells(), (16u + 16u * 2u) * 3u);
  EXPECT_EQ(mesh.rotor.n_global_active_cells(), 24u * 2u * 4u);
  EXPECT_EQ(n_interface_faces(mesh.stator), 16u * 3u);
  EXPECT_EQ(n_interface_faces(mesh.rotor), 24u * 4u);
}

TEST(CompositeMesh, interface_radius_outside_the_domain_is_refused)
{
  MeshParameters p;
  p.interface_radius = 0.13;
  EXPECT_NE(collapse(build_error<2>(p)).find("lies outside the domain"), std::string::npos);
  p.type             = "annulus";
  p.interface_radius = 0.04; // below the inner radius 0.05
  EXPECT_NE(collapse(build_error<2>(p)).find("lies outside the domain"), std::string::npos);
}

TEST(CompositeMesh, parts_that_do_not_meet_are_refused)
{
  // tests/prm/gap-*.msh: a stator annulus 0.05 < r < 0.1 and a rotor
  // 0.1001 < r < 0.12 (tests/prm/make_gap_meshes.py).
  const std::string dir = GYRE_TEST_DATA_DIR;
  MeshParameters    p;
  p.type             = "gmsh";
  p.stator_file      = dir + "/gap-stator.msh";
  p.rotor_file       = dir + "/gap-rotor.msh";
  p.interface_radius = 0.1;
  EXPECT_NE(collapse(build_error<2>(p)).find("the rotor's interface does not meet"),
            std::string::npos)
    << build_error<2>(p);
  // Within a looser tolerance the same files are accepted.
  p.gap_tolerance = 2e-3;
  EXPECT_EQ(build_error<2>(p), "");
  p.rotor_file = "no-such-file.msh";
  EXPECT_NE(collapse(build_error<2>(p)).find("cannot open mesh file 'no-such-file.msh'"),
            std::string::npos);
}

TEST(CompositeMesh, short_rotor_cylinder_has_a_cylinder_and_two_discs)
{
  MeshParameters p;
  p.type                = "cylinder";
  p.interface_radius    = 0.08;
  p.core_square_cells   = 6;
  p.core_ring_cells     = 2;
  p.stator_radial_cells = 3;
  p.stator_axial_cells  = 10;
  p.rotor_cells_around  = 32;
  p.rotor_radial_cells  = 3;
  p.rotor_axial_cells   = 5;
  CompositeMesh<3> mesh(MPI_COMM_WORLD);
  build_composite_mesh(p, mesh);
  // Stator: core (36 + 24*2 cells a layer) below and above the rotor (3 + 3
  // layers), ring (24*3) over all 10 layers. Rotor: (64 + 32*3) x 5.
  EXPECT_EQ(mesh.stator.n_global_active_cells(), 84u * 6u + 72u * 10u);
  EXPECT_EQ(mesh.rotor.n_global_active_cells(), 160u * 5u);
  // Interface: cylinder (24 x 4 / 32 x 5) + two discs (84 / 160 each).
  EXPECT_EQ(n_interface_faces(mesh.stator), 24u * 4u + 2u * 84u);
  EXPECT_EQ(n_interface_faces(mesh.rotor), 32u * 5u + 2u * 160u);
  // A rotor that reaches the stator's ends is refused.
  p.rotor_top = 0.1;
  EXPECT_NE(collapse(build_error<3>(p)).find("strictly inside the stator"), std::string::npos);
  EXPECT_NE(collapse(build_error<2>(p)).find("three-dimensional"), std::string::npos);
}

TEST(CompositeMesh, core_polar_layers_move_the_interface_and_keep_every_cell)
{
  // A drum whose crown has as many cells around as the core's rim: moving
  // the interface out by k crown layers (k core polar layers, k fewer crown
  // layers) must leave every cell where it was and only relabel it.
  auto centres = [](const unsigned int k, unsigned int &n_rotor) {
    MeshParameters p;
    p.core_square_cells  = 6;
    p.core_ring_cells    = 2;
    p.rotor_cells_around = 24;
    p.rotor_radial_cells = 4 - k;
    p.core_polar_layers  = k;
    p.interface_radius   = 0.08 + 0.01 * k; // crown layers 0.01 m thick
    CompositeMesh<2> mesh(MPI_COMM_WORLD);
    build_composite_mesh(p, mesh);
    std::vector<std::array<double, 3>> c; // (x, y, measure)
    n_rotor = 0;
    for (const Part part : mesh.parts())
      for (const auto &cell : mesh.part(part).active_cell_iterators())
        if (cell->is_locally_owned())
          {
            c.push_back({{cell->center()[0], cell->center()[1], cell->measure()}});
            n_rotor += part == Part::rotor;
            if (part == Part::rotor)
              EXPECT_GT(cell->center().norm(), p.interface_radius);
            else
              EXPECT_LT(cell->center().norm(), p.interface_radius);
          }
    // Sort on rounded positions: equal coordinates may differ in the last bit.
    auto key = [](const std::array<double, 3> &a) {
      return std::make_pair(std::lround(a[0] * 1e9), std::lround(a[1] * 1e9));
    };
    std::sort(c.begin(), c.end(), [&](const auto &a, const auto &b) { return key(a) < key(b); });
    return c;
  };
  unsigned int n0, n2;
  const auto   c0 = centres(0, n0);
  const auto   c2 = centres(2, n2);
  if (Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD) == 1)
    {
      EXPECT_EQ(n0, 24u * 4u);
      EXPECT_EQ(n2, 24u * 2u);
      ASSERT_EQ(c0.size(), 36u + 24u * 2u + 24u * 4u);
      ASSERT_EQ(c2.size(), c0.size());
      for (unsigned int i = 0; i < c0.size(); ++i)
        for (unsigned int d = 0; d < 3; ++d)
          EXPECT_NEAR(c0[i][d], c2[i][d], 1e-14) << "cell " << i;
    }
  // Layers that do not fit inside the interface are refused.
  MeshParameters p;
  p.core_polar_layers = 30; // 30 x 0.004 m > 0.1 m
  EXPECT_NE(collapse(build_error<2>(p)).find("do not fit inside"), std::string::npos);
}

TEST(CompositeMesh, mixer_has_a_shaft_two_flat_blades_and_a_ring_stator)
{
  // The coarse mesh of prm/mixer/: 96 lines around (4 across each blade,
  // 22 in each quarter), 20 layers from the shaft to the tips and 1 to the
  // interface; axially 1 under the blades, 10 over them, 10 above.
  MeshParameters p;
  p.type                = "mixer";
  p.outer_radius        = 0.1245;
  p.interface_radius    = 0.1235;
  p.inner_radius        = 0.016;
  p.height              = 0.1;
  p.rotor_cells_around  = 96;
  p.rotor_radial_cells  = 20;
  p.stator_radial_cells = 1;
  p.rotor_axial_cells   = 10;
  p.stator_axial_cells  = 10;
  CompositeMesh<3> mesh(MPI_COMM_WORLD);
  build_composite_mesh(p, mesh);
  EXPECT_EQ(mesh.rotor.n_global_active_cells(), 96u * 21u * 21u - 2u * 4u * 20u * 10u);
  EXPECT_EQ(mesh.stator.n_global_active_cells(), 96u * 21u);
  EXPECT_EQ(n_interface_faces(mesh.rotor), 96u * 21u);
  EXPECT_EQ(n_interface_faces(mesh.stator), 96u * 21u);

  // Every blade face is a side y = ±t/2, the tip r = 0.1225, or the lower
  // or upper edge; the sides have their exact area, the blades are where
  // the volume is missing (the polygonal wall's own deficit is 7e-4).
  const double h = 0.005, tol = 1e-12;
  double       side_area = 0, volume = 0;
  unsigned int misplaced = 0;
  for (const auto &tria : {&mesh.stator, &mesh.rotor})
    for (const auto &cell : tria->active_cell_iterators())
      {
        volume += cell->measure();
        for (const auto f : cell->face_indices())
          if (cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == BoundaryIds::blade)
            {
              const auto face = cell->face(f);
              auto       all  = [&](auto &&pred) {
                for (const auto v : face->vertex_indices())
                  if (!pred(face->vertex(v)))
                    return false;
                return true;
              };
              if (all([&](const Point<3> &x) { return std::abs(std::abs(x[1]) - h) < tol; }))
                side_area += face->measure();
              else if (!all([&](const Point<3> &x) {
                         return std::abs(std::hypot(x[0], x[1]) - p.blade_tip_radius) < tol;
                       }) &&
                       !all([&](const Point<3> &x) { return std::abs(x[2] - p.blade_bottom) < tol; }) &&
                       !all([&](const Point<3> &x) { return std::abs(x[2] - p.blade_top) < tol; }))
                ++misplaced;
            }
      }
  EXPECT_EQ(misplaced, 0u);
  const double length = std::sqrt(std::pow(p.blade_tip_radius, 2) - h * h) -
                        std::sqrt(std::pow(p.inner_radius, 2) - h * h);
  EXPECT_NEAR(side_area, 4 * length * (p.blade_top - p.blade_bottom), 1e-12);
  const double vessel =
      numbers::PI * (std::pow(p.outer_radius, 2) - std::pow(p.inner_radius, 2)) * p.height;
  const double blades = 2 * 2 * h * length * (p.blade_top - p.blade_bottom);
  EXPECT_NEAR(volume / (vessel - blades), 1., 1e-3);
  EXPECT_GT(std::abs(volume / vessel - 1.), 1e-2);

  // Geometries that do not close are refused with their reason.
  MeshParameters bad = p;
  bad.blade_thickness = 0.04;
  EXPECT_NE(collapse(build_error<3>(bad)).find("thinner than the shaft"), std::string::npos);
  bad                  = p;
  bad.blade_tip_radius = 0.124;
  EXPECT_NE(collapse(build_error<3>(bad)).find("in the gap between the blade tips"),
            std::string::npos);
  bad                    = p;
  bad.rotor_cells_around = 98;
  EXPECT_NE(collapse(build_error<3>(bad)).find("multiple of 4"), std::string::npos);
  EXPECT_NE(collapse(build_error<2>(p)).find("three-dimensional"), std::string::npos);
}
