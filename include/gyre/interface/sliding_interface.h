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
   * A convex polygon in the interface's parameter space (θ, z) [rad, m],
   * counter-clockwise. In 2D it degenerates to the interval [v[0][0],
   * v[1][0]] of angles (n == 2, z unused).
   */
  struct ParameterPolygon
  {
    unsigned int                         n = 0;
    std::array<std::array<double, 2>, 8> v{};

    /// Smallest and largest θ.
    double
    theta_min() const;
    double
    theta_max() const;
    /// Area in (θ, z), or the angular length in 2D.
    double
    parameter_measure(const int dim) const;
  };

  /// One face of the stator or the rotor on the interface, in its part's
  /// reference frame.
  struct InterfaceFace
  {
    types::global_dof_index cell = 0;        ///< global cell number
    std::array<double, 3>   cell_centroid{}; ///< reference-frame centroid of the cell
    ParameterPolygon        polygon;         ///< θ_min in [0, 2π)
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
   * The sliding interface r = R about the z axis. Faces of both sides are
   * mapped to the parameter space — angle θ in 2D, (θ, z) on a cylinder in
   * 3D — and, after every rotation of the rotor by θ_r, intersected into
   * mortar faces: in 2D by a sorted sweep of the two angular partitions
   * (O(N log N)); in 3D by clipping each rotor polygon against the stator
   * polygons found in a uniform bin grid (O(N)). 2π-periodicity is handled
   * in both.
   */
  template <int dim>
  class SlidingInterface
  {
  public:
    explicit SlidingInterface(const double radius = 1.);

    /// Map a face, given by its vertices in deal.II order, to parameter
    /// space.
    static ParameterPolygon
    parameter_polygon(const std::vector<Point<dim>> &face_vertices);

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

    double                       R;
    std::vector<InterfaceFace>   stator, rotor;
    std::vector<MortarFace<dim>> mortars;

    // 3D search structure over the stator faces (fixed).
    unsigned int                           n_bins_theta = 1, n_bins_z = 1;
    double                                 z_min = 0, bin_dz = 1;
    std::vector<std::vector<unsigned int>> bins;
    std::vector<unsigned int>              stamp;
    unsigned int                           current_stamp = 0;
  };

  /// Intersection of two convex counter-clockwise polygons (Sutherland–Hodgman).
  ParameterPolygon
  clip_polygon(const ParameterPolygon &subject, const ParameterPolygon &clip);
} // namespace gyre

#endif
