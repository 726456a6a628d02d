/**
 * @file
 * The composite mesh of a Gyre case: a stator and a rotor, each a
 * distributed p4est triangulation, meeting on a surface of revolution about
 * the case's axis (a circle in 2D, a cylinder in 3D).
 */
#ifndef gyre_mesh_composite_mesh_h
#define gyre_mesh_composite_mesh_h

#include <deal.II/base/parameter_handler.h>
#include <deal.II/distributed/tria.h>

#include <gyre/mesh/rotation_axis.h>

#include <array>
#include <string>
#include <vector>

namespace gyre
{
  using namespace dealii;

  /// Boundary ids used by every mesh builder (Gmsh files must use the same).
  namespace BoundaryIds
  {
    constexpr types::boundary_id outer_wall = 0; ///< r = outer radius
    constexpr types::boundary_id inner_wall = 1; ///< r = inner radius (annulus)
    constexpr types::boundary_id bottom     = 2; ///< z = 0 (3D)
    constexpr types::boundary_id top        = 3; ///< z = height (3D)
    constexpr types::boundary_id blade      = 4; ///< mixer: the blades' faces
    constexpr types::boundary_id interface  = 10; ///< sliding interface
    // Mesh type `box` (2D): the side walls x = const carry outer_wall (0),
    // the bottom y = 0 `bottom` (2) and the top y = H `top` (3).
  } // namespace BoundaryIds

  /// The two parts of a composite mesh.
  enum class Part : unsigned char
  {
    stator = 0,
    rotor  = 1
  };

  /// Geometry and resolution of the composite mesh, read from `subsection Mesh`.
  struct MeshParameters
  {
    std::string  type             = "drum";
    double       outer_radius     = 0.12;
    double       inner_radius     = 0.05;
    double       interface_radius = 0.10;
    bool         rotor_outside    = true;
    unsigned int core_square_cells   = 48;
    unsigned int core_ring_cells     = 8;
    unsigned int core_polar_layers   = 0;
    unsigned int stator_cells_around = 192;
    unsigned int stator_radial_cells = 4;
    unsigned int rotor_cells_around  = 256;
    unsigned int rotor_radial_cells  = 5;
    double       height              = 0.1;
    double       rotor_bottom        = 0.03;
    double       rotor_top           = 0.07;
    double       blade_thickness     = 0.01;
    double       blade_bottom        = 0.002;
    double       blade_top           = 0.042;
    double       blade_tip_radius    = 0.1225;
    unsigned int blade_cells_across  = 4;
    unsigned int stator_axial_cells  = 10;
    unsigned int rotor_axial_cells   = 10;
    unsigned int refinements         = 0;
    std::string  stator_file;
    std::string  rotor_file;
    double       gap_tolerance = 1e-8;
    double       box_width        = 0.05;
    double       box_height       = 0.2;
    unsigned int box_cells_x      = 10;
    unsigned int box_cells_y      = 40;
    double       box_skew_degrees = 0;
    std::array<double, 3> axis_origin{{0, 0, 0}};
    std::array<double, 3> axis_direction{{0, 0, 1}};

    static void declare(ParameterHandler &prm);
    void        parse(ParameterHandler &prm);
  };

  /**
   * Stator and rotor triangulations. The rotor triangulation is kept in its
   * reference configuration (angle 0); its current position is the exact
   * rigid rotation of that configuration (see RotorMotion), so no drift of
   * radius or angle can build up.
   */
  template <int dim>
  struct CompositeMesh
  {
    explicit CompositeMesh(const MPI_Comm comm);

    parallel::distributed::Triangulation<dim> stator;
    parallel::distributed::Triangulation<dim> rotor;
    double                                    interface_radius = 0;
    /// The axis the rotor turns about and the interface is a surface of
    /// revolution of.
    RotationAxis<dim> axis;
    /// Distance from the interface surface, relative to its radius, below
    /// which a vertex is on it (MeshParameters::gap_tolerance).
    double gap_tolerance = 1e-8;
    /// False for the `box` mesh, whose rotor triangulation is left empty
    /// (an empty p4est triangulation cannot report its size).
    bool rotor_present = true;

    const parallel::distributed::Triangulation<dim> &
    part(const Part p) const
    {
      return p == Part::stator ? stator : rotor;
    }

    /// Whether there is a rotor (the `box` mesh has none: no interface).
    bool
    has_rotor() const
    {
      return rotor_present;
    }

    /// The parts that have cells: the stator, then the rotor if any.
    std::vector<Part>
    parts() const
    {
      if (has_rotor())
        return {Part::stator, Part::rotor};
      return {Part::stator};
    }
  };

  /**
   * Build both parts from the parameters and check that their interface
   * surfaces meet: every interface vertex of both parts lies on the surface
   * of revolution of radius MeshParameters::interface_radius (relative
   * tolerance MeshParameters::gap_tolerance) and, in 3D, both interfaces span
   * the same axial range. Throws ExcMessage with a user-readable text on bad
   * input.
   */
  template <int dim>
  void
  build_composite_mesh(const MeshParameters &params, CompositeMesh<dim> &mesh);

  /// The interface check used by build_composite_mesh(), exposed for tests.
  template <int dim>
  void
  check_interface_surfaces(const CompositeMesh<dim> &mesh,
                           const double              relative_tolerance);
} // namespace gyre

#endif
