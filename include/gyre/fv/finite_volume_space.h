/**
 * @file
 * Cell-centred finite-volume view of a composite mesh: a global numbering of
 * the cells of both parts, and flat arrays of cell and face geometry
 * (interior, boundary and mortar faces) over which all hot loops run.
 */
#ifndef gyre_fv_finite_volume_space_h
#define gyre_fv_finite_volume_space_h

#include <deal.II/base/index_set.h>
#include <deal.II/base/partitioner.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_dgq.h>
#include <deal.II/lac/la_parallel_vector.h>

#include <gyre/interface/sliding_interface.h>
#include <gyre/mesh/composite_mesh.h>

#include <array>
#include <functional>
#include <memory>
#include <utility>
#include <vector>

namespace gyre
{
  using namespace dealii;

  /// A face of the finite-volume mesh between cell[0] and cell[1] (local
  /// indices; cell[1] is invalid on a boundary face).
  template <int dim>
  struct FvFace
  {
    std::array<unsigned int, 2> cell;
    /// ∫ n dA, pointing from cell[0] to cell[1] (out of cell[0] on a boundary).
    Tensor<1, dim> area_vector;
    /// Area-weighted centroid.
    Point<dim> centroid;
    /// ∫ ((x − o) × n)·e dA: the volume flux of the rotation field
    /// e × (x − o) about the case's axis (RotationAxis) through the face.
    /// Invariant under rotations about the axis.
    double axial_moment = 0;
    /// Boundary id (boundary faces only).
    types::boundary_id boundary_id = numbers::invalid_boundary_id;
    /// True when the face belongs to the rotor (so it moves with it).
    bool on_rotor = false;
  };

  /// The two-point coefficient |S|²/(S·d) of a face with area vector S,
  /// d the vector between the two points whose values it couples (the
  /// centroids of its cells; a cell's and the face's on a boundary). The
  /// diffusive flux is κ × it × (u_r − u_l), exact for the part of S
  /// along d (over-relaxed split S = coefficient d + k).
  template <int dim>
  inline double
  two_point_coefficient(const Tensor<1, dim> &S, const Tensor<1, dim> &d)
  {
    return S.norm_square() / (S * d);
  }

  /// The weight of the value at x_l in the linear interpolation to a face
  /// centroid between x_l and x_r, by distances: d_r/(d_l + d_r).
  template <int dim>
  inline double
  interpolation_weight(const Point<dim> &face_centroid, const Point<dim> &xl, const Point<dim> &xr)
  {
    const double dl = (face_centroid - xl).norm(), dr = (face_centroid - xr).norm();
    return dr / (dl + dr);
  }

  /**
   * The unknowns are cell averages, one per active cell of each part, i.e.
   * the degrees of freedom of an FE_DGQ(0) space on each triangulation.
   * They are numbered so that each rank owns one contiguous range: the
   * stator cells it owns, then its rotor cells. Ghosts are the off-rank face
   * neighbours and every cell that touches the sliding interface (those are
   * few, and any of them may become a mortar neighbour as the rotor turns).
   *
   * Geometry of rotor cells and faces is kept in the rotor's reference
   * frame and rotated exactly to the current angle by set_rotor_angle(); the
   * mortar faces are rebuilt there too. Nothing else changes with the angle.
   */
  template <int dim>
  class FiniteVolumeSpace
  {
  public:
    static constexpr unsigned int invalid = numbers::invalid_unsigned_int;

    FiniteVolumeSpace(CompositeMesh<dim> &mesh, const MPI_Comm comm);

    /// Number the cells, compute the geometry, gather the interface faces.
    void
    setup();

    /// Rotate the rotor's geometry to angle theta and rebuild the mortar
    /// faces.
    void
    set_rotor_angle(const double theta);

    double
    rotor_angle() const
    {
      return theta;
    }

    /// Changes whenever the cell pairs of the mortar faces change (the
    /// matrices' sparsity): a sliding wall keeps it for the whole run, a
    /// rotor changes it when a rotor face passes a stator vertex.
    unsigned int
    connectivity_version() const
    {
      return version;
    }

    /// Changes whenever any cell's or face's geometry may have changed
    /// (every set_rotor_angle(), setup() included): what is derived from
    /// centroids and area vectors alone can be kept while it stays.
    unsigned int
    geometry_version() const
    {
      return geometry_counter;
    }

    /// A vector over all cells (owned + ghost), to be used with
    /// update_ghost_values().
    void
    initialize_vector(LinearAlgebra::distributed::Vector<double> &v) const;

    unsigned int
    n_owned() const
    {
      return n_owned_cells;
    }
    unsigned int
    n_local() const
    {
      return n_owned_cells + n_ghost_cells;
    }
    types::global_dof_index
    n_global() const
    {
      return partitioner->size();
    }
    const std::shared_ptr<const Utilities::MPI::Partitioner> &
    get_partitioner() const
    {
      return partitioner;
    }

    /// Cell geometry by local index (owned cells first, then ghosts).
    std::vector<double>     volume;
    std::vector<Point<dim>> centroid; ///< current (absolute) position
    std::vector<bool>       on_rotor;

    std::vector<FvFace<dim>> interior_faces; ///< inside one part
    std::vector<FvFace<dim>> boundary_faces; ///< walls etc. (not the interface)
    std::vector<FvFace<dim>> mortar_faces;   ///< cell[0] stator, cell[1] rotor

    const SlidingInterface<dim> &
    sliding_interface() const
    {
      return interface;
    }

    /// The FE_DGQ(0) DoF handler of a part (output, transfer).
    const DoFHandler<dim> &
    dof_handler(const Part p) const
    {
      return p == Part::stator ? dof_stator : dof_rotor;
    }

    /// Local index of a locally owned or ghost cell of a part.
    unsigned int
    local_index(const Part p, const typename DoFHandler<dim>::active_cell_iterator &cell) const;

    /// Averages over each owned cell of f(x) at the cell's current position
    /// (Gauss quadrature of the given order per direction).
    void
    cell_averages(const std::function<double(const Point<dim> &)> &f,
                  std::vector<double>                             &averages,
                  const unsigned int                               n_points = 4) const;

    /// Smallest tangential extent of an interface face [m].
    double
    min_interface_tangential_size() const
    {
      return interface.min_tangential_size();
    }

    double
    interface_radius() const
    {
      return mesh.interface_radius;
    }

    /// The axis the rotor turns about.
    const RotationAxis<dim> &
    axis() const
    {
      return mesh.axis;
    }

    /// Move the rotor triangulation's vertices to the current angle (for
    /// output) or back to the reference configuration.
    void
    place_rotor_vertices(const bool at_current_angle);

    MPI_Comm
    get_communicator() const
    {
      return comm;
    }

    const CompositeMesh<dim> &
    get_mesh() const
    {
      return mesh;
    }

  private:
    CompositeMesh<dim> &mesh;
    MPI_Comm            comm;
    FE_DGQ<dim>         fe;
    DoFHandler<dim>     dof_stator, dof_rotor;

    unsigned int                                       n_owned_cells = 0, n_ghost_cells = 0;
    std::shared_ptr<const Utilities::MPI::Partitioner> partitioner;

    // Global number of a part's DoF (DG0: one per cell), whichever rank owns it.
    std::vector<types::global_dof_index> first_stator_dof, first_rotor_dof; // per rank
    types::global_dof_index
    global_index(const Part p, const types::global_dof_index dof) const;

    std::vector<Point<dim>>  centroid_reference;
    std::vector<FvFace<dim>> interior_reference, boundary_reference;
    std::vector<Point<dim>>  rotor_vertices_reference;

    SlidingInterface<dim>     interface;
    std::vector<unsigned int> local_of_interface_face[2];
    /// True when it added a segment.
    bool
    add_rim_segments(const typename Triangulation<dim>::face_iterator &face,
                     FvFace<dim>                                      &ff) const;

    // setup() in stages, in the order it runs them, and what they share.
    struct SetupScratch;

    /// Global number of a cell of a part (setup() numbers before it has a
    /// partitioner, so it cannot use local_index()).
    types::global_dof_index
    global_cell_index(SetupScratch                                  &scratch,
                      const Part                                     p,
                      const typename DoFHandler<dim>::cell_iterator &cell) const;

    /// Volume and centroid of a cell, its side on the interface cylinder
    /// taken circular; for interface records and the cell arrays alike.
    std::pair<double, Point<dim>>
    cell_geometry(SetupScratch                                         &scratch,
                  const typename DoFHandler<dim>::active_cell_iterator &cell) const;

    /// Distribute the unknowns of both parts and number them so that each
    /// rank owns one contiguous range; returns that range.
    IndexSet
    number_cells();

    /// Ghost the off-rank cells and record this rank's interface faces
    /// (cell, its geometry, the face's polygon) for all ranks to gather.
    void
    record_interface_faces(SetupScratch                       &scratch,
                           IndexSet                           &ghosts,
                           std::array<std::vector<double>, 2> &records) const;

    /// Gather every rank's interface faces, since the rotor may bring any of
    /// them next to a cell of this rank, and ghost their cells.
    void
    gather_interface_faces(const std::array<std::vector<double>, 2>  &records,
                           const IndexSet                            &owned,
                           IndexSet                                  &ghosts,
                           std::array<std::vector<InterfaceFace>, 2> &faces,
                           std::array<std::vector<double>, 2>        &face_volume) const;

    /// The cell arrays over owned and ghost cells, and the interior and
    /// boundary faces of the owned cells, in the rotor's reference frame.
    void
    compute_geometry(SetupScratch                                    &scratch,
                     const std::array<std::vector<InterfaceFace>, 2> &faces,
                     const std::array<std::vector<double>, 2>        &face_volume);

    /// Integrate face f of an owned cell (local index l) and append it to the
    /// interior or boundary faces, unless it is on the interface or its other
    /// cell counts it.
    void
    add_face(SetupScratch                                         &scratch,
             const Part                                            p,
             const typename DoFHandler<dim>::active_cell_iterator &cell,
             const unsigned int                                    f,
             const unsigned int                                    l);

    /// Hand the gathered interface faces to the sliding interface, with the
    /// local index of each face's cell for building the mortar faces.
    void
    install_interface(std::array<std::vector<InterfaceFace>, 2> &faces);

    double                    theta   = 0;
    unsigned int              version          = 0;
    unsigned int              geometry_counter = 0;
  };
} // namespace gyre

#endif
