#include <gyre/mesh/composite_mesh.h>
#include <gyre/mesh/extrusion.h>
#include <gyre/mesh/mixer_mesh.h>

#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_in.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/tria.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>

namespace gyre
{
  namespace
  {
    /// Mesh/Axis origin and Mesh/Axis direction.
    void
    declare_axis(ParameterHandler &prm)
    {
      prm.declare_entry("Axis origin", "0, 0, 0", Patterns::List(Patterns::Double(), 3, 3),
                        "A point of the rotation axis [m] (in 2D the point the "
                        "case turns about; the third number is ignored). Every "
                        "radius, azimuthal velocity, rotation and torque is taken "
                        "about this axis. The built-in meshes are built about "
                        "the z axis and then moved rigidly so that their axis is "
                        "this one; Gmsh meshes are taken as they are.");
      prm.declare_entry("Axis direction", "0, 0, 1", Patterns::List(Patterns::Double(), 3, 3),
                        "Direction of the rotation axis (any length; 0, 0, 1 in "
                        "2D). The rotor turns right-handed about it at ω > 0.");
    }
  } // namespace

  void
  MeshParameters::declare(ParameterHandler &prm)
  {
    prm.enter_subsection("Mesh");
    prm.declare_entry(
      "Type",
      "drum",
      Patterns::Selection("drum|annulus|cylinder|mixer|box|gmsh"),
      "drum: a disk whose fixed core (a square block inside an O-grid ring) "
      "is the stator and whose outer crown is the rotor. annulus: a ring "
      "split at the interface radius, the rotor inside or outside. In 3D "
      "both are extruded along z over the whole height. cylinder (3D only): "
      "a rotor r < 'Interface radius', 'Rotor bottom' < z < 'Rotor top' "
      "inside a stator cylinder r < 'Outer radius', 0 < z < 'Height'; the "
      "interface is a cylinder and two discs. mixer (3D only): a vessel "
      "r < 'Outer radius', 0 < z < 'Height', with a shaft r < 'Inner radius' "
      "and two opposed flat blades along x (the Blade entries); the rotor is "
      "r < 'Interface radius' over the whole height, the stator the ring "
      "outside it; ids 0 vessel wall, 1 shaft, 2 floor, 3 lid, 4 blades "
      "(doc/validation/mixer.md). gmsh: read each part from a "
      ".msh file (boundary ids: 0 outer wall, 1 inner wall, 2 bottom, 3 top, "
      "10 interface). box (2D only): a single fixed part, no rotor and no "
      "interface, the parallelogram 0 < y < 'Box height' with its sides "
      "x = y tan('Box skew angle') and x = 'Box width' + y tan(...); "
      "boundary ids 0 sides, 2 bottom, 3 top (for settling and at-rest "
      "checks; set 'Rotation method' = sliding-wall, no wall moving).");
    prm.declare_entry("Outer radius",
                      "0.12",
                      Patterns::Double(0),
                      "Radius of the outer wall [m].");
    prm.declare_entry("Inner radius",
                      "0.05",
                      Patterns::Double(0),
                      "Radius of the inner wall of the annulus [m].");
    prm.declare_entry("Interface radius",
                      "0.10",
                      Patterns::Double(0),
                      "Radius of the sliding interface between stator and "
                      "rotor [m]; must lie strictly inside the domain.");
    prm.declare_entry("Rotor position",
                      "outside",
                      Patterns::Selection("inside|outside"),
                      "annulus: whether the rotor is the part inside or "
                      "outside the interface radius (the drum's rotor is "
                      "always the outer crown).");
    prm.declare_entry("Core square cells",
                      "48",
                      Patterns::Integer(1),
                      "drum: cells along each side of the square block at the "
                      "centre of the core; the core then has 4x this many "
                      "faces on the interface.");
    prm.declare_entry("Core ring cells",
                      "8",
                      Patterns::Integer(1),
                      "drum: radial cells of the O-grid ring between the "
                      "square block and the interface.");
    prm.declare_entry("Core polar layers",
                      "0",
                      Patterns::Integer(0),
                      "drum: circular cell layers of the core between its O-grid "
                      "ring and the interface, each as thick as the crown's "
                      "layers, (Outer radius - Interface radius)/(Rotor radial "
                      "cells), with 4 x (Core square cells) cells around. With "
                      "'Rotor cells around' = 4 x (Core square cells), moving "
                      "the interface by k layers while adding k here and taking "
                      "k from 'Rotor radial cells' keeps every cell of the mesh "
                      "and moves only the interface.");
    prm.declare_entry("Stator cells around",
                      "192",
                      Patterns::Integer(3),
                      "annulus: cells around the stator.");
    prm.declare_entry("Stator radial cells",
                      "4",
                      Patterns::Integer(1),
                      "annulus: radial cells of the stator.");
    prm.declare_entry("Rotor cells around",
                      "256",
                      Patterns::Integer(3),
                      "Cells around the rotor (drum crown or annulus rotor).");
    prm.declare_entry("Rotor radial cells",
                      "5",
                      Patterns::Integer(1),
                      "Radial cells of the rotor.");
    prm.declare_entry("Height",
                      "0.1",
                      Patterns::Double(0),
                      "3D: axial length of both parts [m].");
    prm.declare_entry("Stator axial cells",
                      "10",
                      Patterns::Integer(1),
                      "3D: cells of the stator along the axis.");
    prm.declare_entry("Rotor axial cells",
                      "10",
                      Patterns::Integer(1),
                      "3D: cells of the rotor along the axis (may differ from "
                      "the stator's: the interface is then non-matching in z "
                      "too).");
    prm.declare_entry("Rotor bottom",
                      "0.03",
                      Patterns::Double(0),
                      "cylinder: z of the rotor's lower disc [m].");
    prm.declare_entry("Rotor top",
                      "0.07",
                      Patterns::Double(0),
                      "cylinder: z of the rotor's upper disc [m].");
    prm.declare_entry("Blade thickness", "0.01", Patterns::Double(0),
                      "mixer: thickness of each blade [m] (its sides are y = +-t/2).");
    prm.declare_entry("Blade bottom", "0.002", Patterns::Double(0),
                      "mixer: z of the blades' lower edge [m].");
    prm.declare_entry("Blade top", "0.042", Patterns::Double(0),
                      "mixer: z of the blades' upper edge [m].");
    prm.declare_entry("Blade tip radius", "0.1225", Patterns::Double(0),
                      "mixer: radius of the blades' tips [m], below 'Interface radius'.");
    prm.declare_entry("Blade cells across", "4", Patterns::Integer(1),
                      "mixer: cells across each blade's thickness (the O-grid's lines "
                      "along y = const there); 'Rotor cells around' less twice this is "
                      "shared by the four quarters between the blades, 'Rotor radial "
                      "cells' go from the shaft to the tips.");
    prm.declare_entry("Refinements",
                      "0",
                      Patterns::Integer(0, 6),
                      "Global refinements of the built-in meshes: each one "
                      "doubles every cell count above (4x cells in 2D, 8x in "
                      "3D), keeping every vertex exactly on its circle.");
    prm.declare_entry("Stator file",
                      "",
                      Patterns::Anything(),
                      "gmsh: the stator's .msh file.");
    prm.declare_entry("Rotor file",
                      "",
                      Patterns::Anything(),
                      "gmsh: the rotor's .msh file.");
    prm.declare_entry("Gap tolerance",
                      "1e-8",
                      Patterns::Double(0),
                      "Largest distance, relative to the interface radius, "
                      "of an interface vertex from the interface surface.");
    prm.declare_entry("Box width", "0.05", Patterns::Double(0), "box: width along x [m].");
    prm.declare_entry("Box height", "0.2", Patterns::Double(0), "box: height along y [m].");
    prm.declare_entry("Box cells x", "10", Patterns::Integer(1), "box: cells along x.");
    prm.declare_entry("Box cells y", "40", Patterns::Integer(1), "box: cells along y.");
    prm.declare_entry("Box skew angle",
                      "0",
                      Patterns::Double(-60, 60),
                      "box: angle [degrees] of the sides from the vertical: 0 is a "
                      "rectangle, anything else a parallelogram whose cells are "
                      "skewed by that angle.");
    declare_axis(prm);
    prm.leave_subsection();
  }

  void
  MeshParameters::parse(ParameterHandler &prm)
  {
    prm.enter_subsection("Mesh");
    type                = prm.get("Type");
    outer_radius        = prm.get_double("Outer radius");
    inner_radius        = prm.get_double("Inner radius");
    interface_radius    = prm.get_double("Interface radius");
    rotor_outside       = prm.get("Rotor position") == "outside";
    core_square_cells   = prm.get_integer("Core square cells");
    core_ring_cells     = prm.get_integer("Core ring cells");
    core_polar_layers   = prm.get_integer("Core polar layers");
    stator_cells_around = prm.get_integer("Stator cells around");
    stator_radial_cells = prm.get_integer("Stator radial cells");
    rotor_cells_around  = prm.get_integer("Rotor cells around");
    rotor_radial_cells  = prm.get_integer("Rotor radial cells");
    height              = prm.get_double("Height");
    stator_axial_cells  = prm.get_integer("Stator axial cells");
    rotor_axial_cells   = prm.get_integer("Rotor axial cells");
    rotor_bottom        = prm.get_double("Rotor bottom");
    rotor_top           = prm.get_double("Rotor top");
    blade_thickness     = prm.get_double("Blade thickness");
    blade_bottom        = prm.get_double("Blade bottom");
    blade_top           = prm.get_double("Blade top");
    blade_tip_radius    = prm.get_double("Blade tip radius");
    blade_cells_across  = prm.get_integer("Blade cells across");
    refinements         = prm.get_integer("Refinements");
    stator_file         = prm.get("Stator file");
    rotor_file          = prm.get("Rotor file");
    gap_tolerance       = prm.get_double("Gap tolerance");
    box_width           = prm.get_double("Box width");
    box_height          = prm.get_double("Box height");
    box_cells_x         = prm.get_integer("Box cells x");
    box_cells_y         = prm.get_integer("Box cells y");
    box_skew_degrees    = prm.get_double("Box skew angle");
    for (const bool origin : {true, false})
      {
        const std::vector<double> v = Utilities::string_to_double(
          Utilities::split_string_list(prm.get(origin ? "Axis origin" : "Axis direction")));
        std::copy(v.begin(), v.end(), (origin ? axis_origin : axis_direction).begin());
      }
    prm.leave_subsection();
  }

  template <int dim>
  CompositeMesh<dim>::CompositeMesh(const MPI_Comm comm)
    : stator(comm)
    , rotor(comm)
  {}

  namespace
  {
    using mesh_internal::append_levels;
    using mesh_internal::extrude;
    using mesh_internal::Section;

    /// Structured polar ring r0 < r < r1, vertices exactly on the circles.
    Section
    polar_ring(const double       r0,
               const double       r1,
               const unsigned int n_around,
               const unsigned int n_radial)
    {
      Section s;
      for (unsigned int k = 0; k <= n_radial; ++k)
        {
          const double r = r0 + (r1 - r0) * k / n_radial;
          for (unsigned int l = 0; l < n_around; ++l)
            {
              const double phi = 2. * numbers::PI * l / n_around;
              s.vertices.emplace_back(r * std::cos(phi), r * std::sin(phi));
            }
        }
      for (unsigned int k = 0; k < n_radial; ++k)
        for (unsigned int l = 0; l < n_around; ++l)
          {
            const unsigned int l1 = (l + 1) % n_around;
            s.quads.push_back({{k * n_around + l,
                                (k + 1) * n_around + l,
                                k * n_around + l1,
                                (k + 1) * n_around + l1}});
          }
      return s;
    }

    /// Append to s a polar ring from the circle of vertices `inner` (at
    /// radius r0, angles phase + 2πl/n) out to r1.
    void
    append_ring(Section                         &s,
                const std::vector<unsigned int> &inner,
                const double                     r0,
                const double                     r1,
                const double                     phase,
                const unsigned int               n_radial)
    {
      const unsigned int        n = inner.size();
      std::vector<unsigned int> previous = inner;
      for (unsigned int k = 1; k <= n_radial; ++k)
        {
          const double              r = r0 + (r1 - r0) * k / n_radial;
          std::vector<unsigned int> layer(n);
          for (unsigned int l = 0; l < n; ++l)
            {
              const double phi = phase + 2. * numbers::PI * l / n;
              layer[l]         = s.vertices.size();
              s.vertices.emplace_back(r * std::cos(phi), r * std::sin(phi));
            }
          for (unsigned int l = 0; l < n; ++l)
            s.quads.push_back({{previous[l], layer[l], previous[(l + 1) % n], layer[(l + 1) % n]}});
          previous = layer;
        }
    }

    /// Disk r < radius: an n x n square block of half-width radius/2 inside
    /// an O-grid ring of m layers whose outer vertices lie on the circle at
    /// 4n equal angles.
    Section
    square_core_disk(const double               radius,
                     const unsigned int         n,
                     const unsigned int         m,
                     std::vector<unsigned int> *rim = nullptr)
    {
      Section      s;
      const double a = 0.5 * radius;
      for (unsigned int j = 0; j <= n; ++j)
        for (unsigned int i = 0; i <= n; ++i)
          s.vertices.emplace_back(-a + 2. * a * i / n, -a + 2. * a * j / n);
      for (unsigned int j = 0; j < n; ++j)
        for (unsigned int i = 0; i < n; ++i)
          s.quads.push_back({{j * (n + 1) + i,
                              j * (n + 1) + i + 1,
                              (j + 1) * (n + 1) + i,
                              (j + 1) * (n + 1) + i + 1}});

      // The square's boundary, counter-clockwise from the corner (-a,-a).
      const unsigned int        n_around = 4 * n;
      std::vector<unsigned int> ring(n_around);
      for (unsigned int i = 0; i < n; ++i)
        {
          ring[i]         = i;                         // bottom, left to right
          ring[n + i]     = i * (n + 1) + n;           // right, upwards
          ring[2 * n + i] = n * (n + 1) + (n - i);     // top, right to left
          ring[3 * n + i] = (n - i) * (n + 1);         // left, downwards
        }
      std::vector<unsigned int> previous = ring;
      for (unsigned int k = 1; k <= m; ++k)
        {
          std::vector<unsigned int> layer(n_around);
          for (unsigned int l = 0; l < n_around; ++l)
            {
              const double    phi = 1.25 * numbers::PI + 2. * numbers::PI * l / n_around;
              const Point<2> &q   = s.vertices[ring[l]];
              Point<2>        p;
              if (k == m)
                p = Point<2>(radius * std::cos(phi), radius * std::sin(phi));
              else
                {
                  const double t = double(k) / m;
                  p = Point<2>((1 - t) * q[0] + t * radius * std::cos(phi),
                               (1 - t) * q[1] + t * radius * std::sin(phi));
                }
              layer[l] = s.vertices.size();
              s.vertices.push_back(p);
            }
          for (unsigned int l = 0; l < n_around; ++l)
            {
              const unsigned int l1 = (l + 1) % n_around;
              s.quads.push_back({{previous[l], layer[l], previous[l1], layer[l1]}});
            }
          previous = layer;
        }
      if (rim)
        *rim = previous;
      return s;
    }

    template <int dim>
    void
    make_part(const Section      &s,
              const double        height,
              const unsigned int  n_axial,
              Triangulation<dim> &tria);

    template <>
    void
    make_part<2>(const Section &s, const double, const unsigned int, Triangulation<2> &tria)
    {
      std::vector<CellData<2>> cells(s.quads.size());
      for (unsigned int c = 0; c < s.quads.size(); ++c)
        for (unsigned int v = 0; v < 4; ++v)
          cells[c].vertices[v] = s.quads[c][v];
      tria.create_triangulation(s.vertices, cells, SubCellData());
    }

    template <>
    void
    make_part<3>(const Section     &s,
                 const double       height,
                 const unsigned int n_axial,
                 Triangulation<3>  &tria)
    {
      std::vector<double> z;
      append_levels(z, 0., height, n_axial);
      extrude(s, z, [](unsigned int, unsigned int) { return true; }, tria);
    }

    /// Boundary ids of a built-in part from where its face vertices lie.
    template <int dim>
    void
    assign_boundary_ids(Triangulation<dim>        &tria,
                        const double               r_interface,
                        const double               r_inner,
                        const double               r_outer,
                        const double               height,
                        const std::vector<double> &disc_z = {})
    {
      const double tol    = 1e-10 * r_outer;
      const auto   radius = [](const Point<dim> &p) { return std::hypot(p[0], p[1]); };
      mesh_internal::set_boundary_ids(tria, [&](const auto &all) {
        types::boundary_id id = numbers::invalid_boundary_id;
        if (all([&](const Point<dim> &p) { return std::abs(radius(p) - r_interface) < tol; }))
          id = BoundaryIds::interface;
        else if (dim == 3 && std::any_of(disc_z.begin(), disc_z.end(), [&](const double z) {
                   return all([&](const Point<dim> &p) {
                     return std::abs(p[dim - 1] - z) < tol && radius(p) < r_interface + tol;
                   });
                 }))
          id = BoundaryIds::interface;
        else if (all([&](const Point<dim> &p) { return std::abs(radius(p) - r_outer) < tol; }))
          id = BoundaryIds::outer_wall;
        else if (all([&](const Point<dim> &p) { return std::abs(radius(p) - r_inner) < tol; }))
          id = BoundaryIds::inner_wall;
        else if (dim == 3 && all([&](const Point<dim> &p) { return std::abs(p[dim - 1]) < tol; }))
          id = BoundaryIds::bottom;
        else if (dim == 3 &&
                 all([&](const Point<dim> &p) { return std::abs(p[dim - 1] - height) < tol; }))
          id = BoundaryIds::top;
        Assert(id != numbers::invalid_boundary_id, ExcInternalError());
        return id;
      });
    }

    /// A rotor r < R_j, z0 < z < z1 inside a stator r < R_o, 0 < z < H.
    template <int dim>
    void
    build_short_rotor_cylinder(const MeshParameters &, Triangulation<dim> &, Triangulation<dim> &)
    {
      AssertThrow(false, ExcMessage("Mesh type 'cylinder' is three-dimensional: set Dimension = 3"));
    }

    template <>
    void
    build_short_rotor_cylinder<3>(const MeshParameters &p,
                                  Triangulation<3>     &stator,
                                  Triangulation<3>     &rotor)
    {
      const unsigned int scale = 1u << p.refinements;
      const double       z0 = p.rotor_bottom, z1 = p.rotor_top, H = p.height;
      AssertThrow(0 < z0 && z0 < z1 && z1 < H,
                  ExcMessage("the rotor must lie strictly inside the stator along the axis: "
                             "0 < 'Rotor bottom' < 'Rotor top' < 'Height'"));
      AssertThrow(p.rotor_cells_around % 4 == 0,
                  ExcMessage("Mesh type 'cylinder': 'Rotor cells around' must be a multiple of 4 "
                             "(the rotor is a square block inside an O-grid ring)"));
      const unsigned int n = p.core_square_cells * scale;
      // Stator section: the core disk (used below and above the rotor) and
      // the ring out to the wall (used over the whole height).
      std::vector<unsigned int> rim;
      Section s = square_core_disk(p.interface_radius, n, p.core_ring_cells * scale, &rim);
      const unsigned int n_core = s.quads.size();
      append_ring(s, rim, p.interface_radius, p.outer_radius, 1.25 * numbers::PI,
                  p.stator_radial_cells * scale);
      const unsigned int  n_z = p.stator_axial_cells * scale;
      const unsigned int  n_b = std::max(1u, static_cast<unsigned int>(std::lround(n_z * z0 / H)));
      const unsigned int  n_m = std::max(1u, static_cast<unsigned int>(std::lround(n_z * (z1 - z0) / H)));
      const unsigned int  n_t = std::max(1u, static_cast<unsigned int>(std::lround(n_z * (H - z1) / H)));
      std::vector<double> z;
      append_levels(z, 0., z0, n_b);
      append_levels(z, z0, z1, n_m);
      append_levels(z, z1, H, n_t);
      extrude(s, z,
              [&](const unsigned int q, const unsigned int k) {
                return q >= n_core || k < n_b || k >= n_b + n_m;
              },
              stator);
      // Rotor: its own core disk between the discs.
      const Section r = square_core_disk(p.interface_radius, p.rotor_cells_around * scale / 4,
                                         p.rotor_radial_cells * scale);
      std::vector<double> zr;
      append_levels(zr, z0, z1, p.rotor_axial_cells * scale);
      extrude(r, zr, [](unsigned int, unsigned int) { return true; }, rotor);
      for (Triangulation<3> *t : {&stator, &rotor})
        assign_boundary_ids(*t, p.interface_radius, 0., p.outer_radius, H, {z0, z1});
    }

    template <int dim>
    void
    build_mixer(const MeshParameters &p, Triangulation<dim> &stator, Triangulation<dim> &rotor)
    {
      if constexpr (dim == 3)
        build_mixer_mesh(p, stator, rotor);
      else
        AssertThrow(false, ExcMessage("Mesh type 'mixer' is three-dimensional: set Dimension = 3"));
    }

    template <int dim>
    void
    read_gmsh(const std::string &file, Triangulation<dim> &tria)
    {
      AssertThrow(!file.empty(),
                  ExcMessage("Mesh type 'gmsh' needs both 'Stator file' and "
                             "'Rotor file' in subsection Mesh."));
      std::ifstream in(file);
      AssertThrow(in, ExcMessage("cannot open mesh file '" + file + "'"));
      GridIn<dim> grid_in(tria);
      try
        {
          grid_in.read_msh(in);
        }
      catch (const ExceptionBase &e)
        {
          // deal.II's reader knows the stream, not the file.
          std::ostringstream what;
          e.print_info(what);
          AssertThrow(false, ExcMessage("cannot read the mesh file '" + file + "': " + what.str()));
        }
    }
  } // namespace

  template <int dim>
  void
  check_interface_surfaces(const CompositeMesh<dim> &mesh, const double relative_tolerance)
  {
    // Every interface face lies on the surface r = R or, in 3D, on a disc
    // z = const inside it; the cylinder parts of both sides span the same
    // axial range (the discs are matched when the interface is set up).
    const double R   = mesh.interface_radius;
    const double tol = relative_tolerance * R;
    double       z_range[2][2];
    for (const Part part : {Part::stator, Part::rotor})
      {
        const std::string name    = part == Part::stator ? "stator" : "rotor";
        unsigned int      n_faces = 0;
        double            worst   = 0;
        double            zmin = std::numeric_limits<double>::max(), zmax = -zmin;
        for (const auto &cell : mesh.part(part).active_cell_iterators())
          for (const auto f : cell->face_indices())
            if (cell->face(f)->at_boundary() &&
                cell->face(f)->boundary_id() == BoundaryIds::interface)
              {
                ++n_faces;
                const auto face = cell->face(f);
                double     off = 0, z_lo = std::numeric_limits<double>::max(), z_hi = -z_lo,
                       r_max = 0;
                for (const auto v : face->vertex_indices())
                  {
                    const Point<dim> p = mesh.axis.to_axis(face->vertex(v));
                    const double     r = std::hypot(p[0], p[1]);
                    off                = std::max(off, std::abs(r - R));
                    r_max              = std::max(r_max, r);
                    z_lo               = std::min(z_lo, p[dim - 1]);
                    z_hi               = std::max(z_hi, p[dim - 1]);
                  }
                const bool on_disc = dim == 3 && off > tol && z_hi - z_lo <= tol && r_max <= R + tol;
                if (!on_disc)
                  {
                    worst = std::max(worst, off);
                    if (dim == 3)
                      {
                        zmin = std::min(zmin, z_lo);
                        zmax = std::max(zmax, z_hi);
                      }
                  }
              }
        AssertThrow(n_faces > 0,
                    ExcMessage("the " + name + " has no face with the interface "
                               "boundary id " + std::to_string(BoundaryIds::interface)));
        std::ostringstream what;
        what << "the " << name << "'s interface does not meet the interface surface r = " << R
             << " m: a vertex lies " << worst << " m away (gap tolerance " << tol << " m)";
        AssertThrow(worst <= tol, ExcMessage(what.str()));
        z_range[static_cast<int>(part)][0] = zmin;
        z_range[static_cast<int>(part)][1] = zmax;
      }
    if (dim == 3)
      AssertThrow(std::abs(z_range[0][0] - z_range[1][0]) <= tol &&
                    std::abs(z_range[0][1] - z_range[1][1]) <= tol,
                  ExcMessage("the stator's and rotor's cylindrical interfaces span different "
                             "axial ranges: the surfaces do not meet"));
  }

  template <int dim>
  void
  build_composite_mesh(const MeshParameters &p, CompositeMesh<dim> &mesh)
  {
    const unsigned int scale = 1u << p.refinements;
    mesh.interface_radius    = p.interface_radius;
    mesh.gap_tolerance       = p.gap_tolerance;
    mesh.axis                = RotationAxis<dim>(p.axis_origin, p.axis_direction);
    Triangulation<dim> stator, rotor;
    if (p.type == "box")
      {
        AssertThrow(dim == 2, ExcMessage("Mesh type 'box' is two-dimensional: set Dimension = 2"));
        AssertThrow(p.box_width > 0 && p.box_height > 0,
                    ExcMessage("Mesh type 'box': 'Box width' and 'Box height' must be positive"));
        const std::vector<unsigned int> cells = {p.box_cells_x * scale, p.box_cells_y * scale};
        Point<dim> top;
        top[0] = p.box_width;
        top[1] = p.box_height;
        GridGenerator::subdivided_hyper_rectangle(stator, cells, Point<dim>(), top, true);
        // colorize: 0 x = 0, 1 x = W, 2 y = 0, 3 y = H.
        for (const auto &cell : stator.active_cell_iterators())
          for (const auto f : cell->face_indices())
            if (cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == 1)
              cell->face(f)->set_boundary_id(BoundaryIds::outer_wall);
        const double shear = std::tan(p.box_skew_degrees * numbers::PI / 180.);
        GridTools::transform(
          [shear](const Point<dim> &x) {
            Point<dim> y = x;
            y[0] += shear * x[1];
            return y;
          },
          stator);
        mesh.stator.copy_triangulation(stator);
        mesh.rotor_present = false;
        return;
      }
    if (p.type == "gmsh")
      {
        AssertThrow(p.refinements == 0,
                    ExcMessage("'Refinements' applies to the built-in meshes "
                               "only; refine the Gmsh meshes in Gmsh."));
        read_gmsh(p.stator_file, stator);
        read_gmsh(p.rotor_file, rotor);
      }
    else
      {
        const double r_in = p.type == "annulus" || p.type == "mixer" ? p.inner_radius : 0.;
        AssertThrow(p.outer_radius > 0, ExcMessage("'Outer radius' must be positive"));
        AssertThrow(r_in < p.interface_radius && p.interface_radius < p.outer_radius,
                    ExcMessage("'Interface radius' = " +
                               std::to_string(p.interface_radius) +
                               " m lies outside the domain: it must be strictly "
                               "between " + std::to_string(r_in) + " and " +
                               std::to_string(p.outer_radius) + " m"));
        Section s_stator, s_rotor;
        if (p.type == "cylinder")
          build_short_rotor_cylinder(p, stator, rotor);
        else if (p.type == "mixer")
          build_mixer(p, stator, rotor);
        else if (p.type == "drum")
          {
            // The O-grid ends k crown layers inside the interface; k polar
            // layers of the same thickness fill the rest of the core.
            const double layer = (p.outer_radius - p.interface_radius) / p.rotor_radial_cells;
            const double r_ogrid = p.interface_radius - p.core_polar_layers * layer;
            AssertThrow(r_ogrid > 0,
                        ExcMessage("'Core polar layers' = " + std::to_string(p.core_polar_layers) +
                                   " crown layers of " + std::to_string(layer) +
                                   " m do not fit inside 'Interface radius'"));
            std::vector<unsigned int> rim;
            s_stator = square_core_disk(r_ogrid,
                                        p.core_square_cells * scale,
                                        p.core_ring_cells * scale,
                                        &rim);
            if (p.core_polar_layers > 0)
              append_ring(s_stator, rim, r_ogrid, p.interface_radius, 1.25 * numbers::PI,
                          p.core_polar_layers * scale);
            s_rotor  = polar_ring(p.interface_radius,
                                 p.outer_radius,
                                 p.rotor_cells_around * scale,
                                 p.rotor_radial_cells * scale);
          }
        else
          {
            const double r_mid = p.interface_radius;
            const bool   out   = p.rotor_outside;
            s_stator = polar_ring(out ? r_in : r_mid,
                                  out ? r_mid : p.outer_radius,
                                  p.stator_cells_around * scale,
                                  p.stator_radial_cells * scale);
            s_rotor  = polar_ring(out ? r_mid : r_in,
                                 out ? p.outer_radius : r_mid,
                                 p.rotor_cells_around * scale,
                                 p.rotor_radial_cells * scale);
          }
        if (p.type != "cylinder" && p.type != "mixer")
          {
            make_part<dim>(s_stator, p.height, p.stator_axial_cells * scale, stator);
            make_part<dim>(s_rotor, p.height, p.rotor_axial_cells * scale, rotor);
            for (Triangulation<dim> *t : {&stator, &rotor})
              assign_boundary_ids(*t, p.interface_radius, r_in, p.outer_radius, p.height);
          }
      }
    // The built-in meshes are made about the z axis: move them onto the
    // case's axis.
    if (p.type != "gmsh" && !mesh.axis.is_standard())
      for (Triangulation<dim> *t : {&stator, &rotor})
        GridTools::transform([&](const Point<dim> &x) { return mesh.axis.from_axis(x); }, *t);
    mesh.stator.copy_triangulation(stator);
    mesh.rotor.copy_triangulation(rotor);
    check_interface_surfaces(mesh, p.gap_tolerance);
  }

  template struct CompositeMesh<2>;
  template struct CompositeMesh<3>;
  template void build_composite_mesh(const MeshParameters &, CompositeMesh<2> &);
  template void build_composite_mesh(const MeshParameters &, CompositeMesh<3> &);
  template void check_interface_surfaces(const CompositeMesh<2> &, double);
  template void check_interface_surfaces(const CompositeMesh<3> &, double);
} // namespace gyre
