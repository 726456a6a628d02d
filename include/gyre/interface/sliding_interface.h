/**
 * @file
 * Geometry of the sliding interface between the stator and the rotor:
 * intersection of the two sides' interface faces into mortar faces.
 */
#ifndef gyre_interface_sliding_interface_h
#define gyre_interface_sliding_interface_h

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>
#include <deal.II/base/types.h>

#include <gyre/mesh/composite_mesh.h>

#include <array>
#include <vector>

namespace gyre
{
  using namespace dealii;

  /**
   * A convex polygon in the interface's parameter space, counter-clockwise:
   * (θ, z) [rad, m] on a cylinder, (x, y) [m] on a disc normal to the axis.
   * On the circle of a 2D interface it degenerates to the interval
   * [v[0][0], v[1][0]] of angles (n == 2).
   */
  struct ParameterPolygon
  {
    static constexpr unsigned int capacity = 16;
    unsigned int                                n = 0;
    std::array<std::array<double, 2>, capacity> v{};

    /// Smallest and largest first coordinate (θ on a cylinder).
    double
    theta_min() const;
    double
    theta_max() const;
    /// Smallest and largest second coordinate.
    double
    y_min() const;
    double
    y_max() const;
    /// Area (shoelace), or the angular length in 2D.
    double
    parameter_measure(const int dim) const;
  };

  /// Which surface of the interface a face lies on.
  enum class InterfaceSurface : unsigned char
  {
    cylinder = 0, ///< r = R (the circle in 2D)
    disc     = 1  ///< a plane z = const inside r < R (3D)
  };

  /// One face of the stator or the rotor on the interface, in its part's
  /// reference frame.
  struct InterfaceFace
  {
    types::global_dof_index cell = 0;        ///< global cell number
    std::array<double, 3>   cell_centroid{}; ///< reference-frame centroid of the cell
    InterfaceSurface        surface = InterfaceSurface::cylinder;
    double                  plane_z = 0;     ///< disc: its z in the axis frame
    /// Cylinder: θ_min in [0, 2π). Disc: the face's (x, y) with each rim
    /// edge (a chord of r = R) replaced by the two tangents at its ends, so
    /// that the polygon ∩ {r ≤ R} is the face with its rim made circular.
    ParameterPolygon polygon;
  };

  /**
   * A piece of the interface shared by exactly one stator face and one rotor
   * face. Every flux across the interface is evaluated once per mortar face
   * and added with opposite signs to its two cells, which makes the coupling
   * conservative to round-off.
   */
  template <int dim>
  struct MortarFace
  {
    /// Faces (indices into the stator's and the rotor's face lists).
    std::array<unsigned int, 2> face;
    /// Their cells: [0] stator, [1] rotor (global cell numbers).
    std::array<types::global_dof_index, 2> cell;
    /// Measure on the surface of revolution (arc length in 2D, area in 3D).
    double measure;
    /// The point of the surface at the piece's parameter centroid.
    Point<dim> centroid;
    /// ∫ n dA over the piece, n pointing from the stator into the rotor.
    /// Exact on the surface, so the area vectors of the pieces of a face add
    /// up to the area vector of the (chordal) face itself.
    Tensor<1, dim> area_vector;
  };

  /**
   * The sliding interface about the case's axis (z below is along it, in
   * the axis frame): the surface r = R — a circle in
   * 2D, a cylinder in 3D — and, in 3D, any discs z = const, r < R that close
   * a rotor shorter than the stator. Faces of both sides are mapped to the
   * parameter space of their surface — angle θ on the circle, (θ, z) on the
   * cylinder, (x, y) on a disc — and, after every rotation of the rotor by
   * θ_r, intersected into mortar faces: on the circle by a sorted sweep of
   * the two angular partitions (O(N log N)); on the cylinder and the discs by
   * clipping each rotor polygon against the stator polygons found in a
   * uniform bin grid (O(N)). 2π-periodicity is handled throughout.
   *
   * On a disc the chordal rims of the two sides do not coincide; each face
   * is taken with its rim made circular (the circular segment between chord
   * and arc added), which the finite-volume geometry of the rim cells does
   * as well, so that the pieces still tile the disc exactly.
   */
  template <int dim>
  class SlidingInterface
  {
  public:
    /// The interface of radius `radius` about `axis`. Faces are given to
    /// it in the axis frame (RotationAxis::to_axis: parameter_polygon(),
    /// disc_polygon(), InterfaceFace::plane_z); cell centroids and the
    /// mortar faces it makes are in the case's frame.
    explicit SlidingInterface(const double radius = 1., const RotationAxis<dim> &axis = {});

    /// Map a face on the circle / cylinder, given by its vertices in
    /// deal.II order (in the axis frame), to parameter space.
    static ParameterPolygon
    parameter_polygon(const std::vector<Point<dim>> &face_vertices);

    /// Map a face on a disc z = const of radius R to its (x, y) polygon with
    /// circular rim (see InterfaceFace::polygon).
    static ParameterPolygon
    disc_polygon(const std::vector<Point<dim>> &face_vertices,
                 const double                   R,
                 const double                   relative_tolerance = 1e-8);

    /// Area of polygon ∩ {r ≤ R} and its centroid (exact: triangles and
    /// circular sectors).
    static std::pair<double, std::array<double, 2>>
    area_inside_circle(const ParameterPolygon &polygon, const double R);

    /// Set the faces of both sides (global lists, the same on every rank).
    void
    set_faces(std::vector<InterfaceFace> stator_faces,
              std::vector<InterfaceFace> rotor_faces);

    /// Rebuild the mortar faces for the rotor at angle theta.
    void
    update(const double theta);

    const std::vector<MortarFace<dim>> &
    mortar_faces() const
    {
      return mortars;
    }

    const std::vector<InterfaceFace> &
    faces(const Part p) const
    {
      return p == Part::stator ? stator : rotor;
    }

    /// Measure of an original face on the surface (arc length / area).
    double
    face_measure(const Part p, const unsigned int i) const;

    double
    radius() const
    {
      return R;
    }

    /// Smallest tangential extent R·Δθ of a face of either side.
    double
    min_tangential_size() const;

    /// Pieces smaller than this fraction of a face are rounding error.
    static constexpr double snap_fraction = 1e-13;

  private:
    /// Angular distance below which two breakpoints are one [rad].
    double
    snap_tolerance() const;
    void
    update_2d(const double theta);
    void
    update_3d(const double theta);
    void
    add_mortar(const unsigned int      i_stator,
               const unsigned int      i_rotor,
               const ParameterPolygon &piece);

    /// A mortar face made in the axis frame, moved to the case's frame.
    void
    to_world(MortarFace<dim> &m) const;

    double                       R;
    RotationAxis<dim>            axis;
    std::vector<InterfaceFace>   stator, rotor;
    std::vector<MortarFace<dim>> mortars;

    /// A uniform grid of bins over the stator polygons of one surface
    /// (fixed, since the stator does not move).
    struct BinGrid
    {
      bool                                   periodic = false; // in the first coordinate, 2π
      double                                 x0 = 0, dx = 1, y0 = 0, dy = 1;
      int                                    nx = 1, ny = 1;
      std::vector<std::vector<unsigned int>> bins;
      void
      build(const std::vector<InterfaceFace> &faces,
            const std::vector<unsigned int>  &members,
            const bool                        periodic);
      template <typename F>
      void
      for_each_candidate(const ParameterPolygon &p, F &&f) const;
    };
    struct Surface
    {
      InterfaceSurface          kind;
      double                    z = 0;
      std::vector<unsigned int> stator_faces, rotor_faces;
      BinGrid                   grid;
    };
    std::vector<Surface>      surfaces; // 3D: the cylinder and each disc
    std::vector<double>       measure[2]; // of each stator / rotor face
    std::vector<unsigned int> stamp;
    unsigned int              current_stamp = 0;
  };

  /// Intersection of two convex counter-clockwise polygons (Sutherland–Hodgman).
  ParameterPolygon
  clip_polygon(const ParameterPolygon &subject, const ParameterPolygon &clip);
} // namespace gyre

#endif
