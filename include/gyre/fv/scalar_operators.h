/**
 * @file
 * Finite-volume operators on one cell-centred scalar: least-squares
 * gradients (mortar neighbours included), SOLU face reconstruction with an
 * optional Barth–Jespersen limiter, upwind convection and two-point
 * diffusion with non-orthogonal correction. Interior, boundary and mortar
 * faces go through one flux path: a boundary face sees a ghost state.
 */
#ifndef gyre_fv_scalar_operators_h
#define gyre_fv_scalar_operators_h

#include <deal.II/lac/la_parallel_vector.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_sparsity_pattern.h>

#include <gyre/fv/finite_volume_space.h>

#include <algorithm>
#include <functional>
#include <memory>

namespace gyre
{
  using namespace dealii;

  using DistributedVector = LinearAlgebra::distributed::Vector<double>;

  /// Volume fluxes through every face, in the layout of the space's face
  /// arrays, relative to the mesh (U − W on rotor faces) [m³/s in 3D].
  struct FaceFluxes
  {
    std::vector<double> interior, boundary, mortar;
  };

  namespace fv
  {
    /// Upwind numerical flux of a scalar for the volume flux F (from the
    /// left state u_l to the right u_r): the one flux function of all faces.
    inline double
    upwind_flux(const double F, const double u_l, const double u_r)
    {
      return F >= 0 ? F * u_l : F * u_r;
    }
  } // namespace fv

  /// How the scalar is reconstructed on faces.
  enum class Reconstruction
  {
    first_order, ///< cell value
    solu,        ///< u_c + ∇u_c·(x_f − x_c), unlimited
    solu_limited ///< the same with the Barth–Jespersen limiter
  };

  /// "first-order", "solu" or "solu-limited" (the parameter values).
  inline Reconstruction
  reconstruction_from_name(const std::string &name)
  {
    return name == "first-order" ? Reconstruction::first_order :
           name == "solu"        ? Reconstruction::solu :
                                   Reconstruction::solu_limited;
  }

  /**
   * Per owned cell, from face fluxes (φ on each face from cell[0] to
   * cell[1]): the net outflow Σ ±φ, and optionally the gross Σ |φ| and the
   * outflow Σ max(±φ, 0) (the CFL rate times the volume).
   */
  template <int dim>
  void
  cell_flux_sums(const FiniteVolumeSpace<dim> &space,
                 const FaceFluxes             &fluxes,
                 std::vector<double>          *net,
                 std::vector<double>          *gross   = nullptr,
                 std::vector<double>          *outflow = nullptr)
  {
    for (auto *v : {net, gross, outflow})
      if (v)
        v->assign(space.n_owned(), 0.);
    for (const auto &[faces, phi] : {std::make_pair(&space.interior_faces, &fluxes.interior),
                                     std::make_pair(&space.mortar_faces, &fluxes.mortar),
                                     std::make_pair(&space.boundary_faces, &fluxes.boundary)})
      for (unsigned int f = 0; f < faces->size(); ++f)
        for (const int side : {0, 1})
          {
            const unsigned int c = (*faces)[f].cell[side];
            if (c == FiniteVolumeSpace<dim>::invalid || c >= space.n_owned())
              continue;
            const double out = side == 0 ? (*phi)[f] : -(*phi)[f];
            if (net)
              (*net)[c] += out;
            if (gross)
              (*gross)[c] += std::abs(out);
            if (outflow)
              (*outflow)[c] += std::max(out, 0.);
          }
  }

  template <int dim>
  class ScalarOperators
  {
  public:
    explicit ScalarOperators(const FiniteVolumeSpace<dim> &space);

    /// Size the scratch arrays (after FiniteVolumeSpace::setup()).
    void
    reinit();

    /**
     * Least-squares gradient of u (ghost values up to date) on every owned
     * cell, weights 1/|d|², then limited if asked and sent to the ghosts.
     *
     * A cell next to the sliding interface fits its gradient to the
     * neighbours of its own part, unless they do not span the space (then
     * the mortar neighbours are added), or unless set_mortar_gradients(true)
     * asks for those always. The neighbours across a non-matching interface
     * form a stencil that differs from cell to cell along it; the
     * gradient's O(h) error then varies irregularly along the interface,
     * does not cancel between a cell's faces in the SOLU convective flux,
     * and degraded the convective Couette flow (Re 162) to order 1.5.
     *
     * The own part alone is one-sided across the interface: an O(h) error
     * of its own (8.5 % on a quadratic field where the interior has 0.93 %),
     * smooth along the interface but moving with it. So (unless
     * set_mirror_neighbours(false)) a second pass completes that stencil:
     * each interface sub-face of the cell adds a virtual neighbour at the
     * cell's centroid mirrored across the sub-face, valued by the other
     * side's cell extrapolated with its first-pass gradient, and weighted
     * by the sub-face's share of the cell face it lies on. A cell face's
     * sub-faces share its plane and so one mirror point: the cell sees the
     * neighbour a matching face would give it, wherever the other side's
     * cells lie. The error next to the interface is then that of the
     * interior (0.93 %), and exact for linear fields. The limiter's bounds
     * always include every neighbour.
     */
    void
    compute_gradients(const DistributedVector &u, const bool limit);

    /// Whether every mortar neighbour enters the least-squares gradients
    /// (default false: only where a cell's own part does not span the space).
    void
    set_mortar_gradients(const bool always)
    {
      mortar_always = always;
    }

    /// Whether a cell next to the interface completes its own part's
    /// stencil with virtual neighbours mirrored across the interface
    /// (default true; see compute_gradients()).
    void
    set_mirror_neighbours(const bool on)
    {
      mirror_neighbours = on;
    }

    const std::vector<Tensor<1, dim>> &
    gradients() const
    {
      return gradient;
    }

    /**
     * Add to `net_outflow` (owned cells) the convective flux leaving each
     * cell, Σ_f F_f u_f, with u_f reconstructed as asked (compute_gradients()
     * first for SOLU). A boundary face uses the ghost state
     * boundary_value(id, x_f, u_inside).
     */
    void
    add_convective_outflow(const DistributedVector &u,
                           const FaceFluxes        &fluxes,
                           const Reconstruction     reconstruction,
                           const std::function<double(types::boundary_id, const Point<dim> &, double)>
                                               &boundary_value,
                           std::vector<double> &net_outflow) const;

    /**
     * Add to `correction` (owned cells) the deferred correction of an
     * implicit upwind convection: the outflow with u_f reconstructed as
     * asked less the first-order one (add_convective_outflow() twice;
     * compute_gradients() first).
     */
    void
    add_reconstruction_correction(
      const DistributedVector &u,
      const FaceFluxes        &fluxes,
      const Reconstruction     reconstruction,
      const std::function<double(types::boundary_id, const Point<dim> &, double)> &boundary_value,
      std::vector<double> &correction) const;

    /**
     * Add the diffusive flux −κ ∇u·S leaving each owned cell: two-point part
     * (u_r − u_l)|S|²/(S·d) plus the explicit non-orthogonal correction with
     * the mean gradient. Boundaries: zero flux. With two_point = false only
     * the correction is added (for the implicit solver, whose matrix holds
     * the two-point part).
     */
    void
    add_diffusive_outflow(const DistributedVector &u,
                          const double             kappa,
                          const bool               two_point,
                          std::vector<double>     &net_outflow) const;

    /// The same with a coefficient per face, kappa(l, r) between its cells.
    void
    add_diffusive_outflow(const DistributedVector                                    &u,
                          const std::function<double(unsigned int, unsigned int)> &kappa,
                          const bool                                                  two_point,
                          std::vector<double> &net_outflow) const;

    /**
     * Matrix of the implicit operator: diag(V/Δt) + first-order upwind
     * convection + two-point diffusion. Its sparsity follows the mortar
     * faces: it is built once per connectivity version of the space and
     * kept; a matrix that already has it (assembled here since the last
     * change) only has its values reset.
     */
    void
    assemble_implicit_matrix(const FaceFluxes                &fluxes,
                             const double                     dt,
                             const double                     kappa,
                             TrilinosWrappers::SparseMatrix &matrix) const;

    /// The four entries a face adds to its two cells' rows: row l gets
    /// ll u_l + lr u_r, row r gets rl u_l + rr u_r.
    struct FaceCoupling
    {
      double ll = 0, lr = 0, rl = 0, rr = 0;
    };

    /**
     * A matrix of the FV space's sparsity from a diagonal (owned cells) and
     * the couplings of every interior and mortar face, summed in the CSR
     * image and written a row at a time.
     */
    void
    assemble_matrix(const std::vector<double>       &diagonal,
                    const std::vector<FaceCoupling> &interior,
                    const std::vector<FaceCoupling> &mortar,
                    TrilinosWrappers::SparseMatrix  &matrix) const;

    /**
     * Matrix of the two-point Laplacian −∇·(c ∇u) over interior and mortar
     * faces (c α_f between the two cells, α = |S|²/(S·d)); zero flux
     * through the boundary. Symmetric positive semi-definite.
     */
    void
    assemble_laplacian(const double coefficient, TrilinosWrappers::SparseMatrix &matrix) const;

    /// The diagonal entry of owned row i as the last assembly wrote it
    /// (the same number as the matrix's, without a look-up in it).
    double
    assembled_diagonal(const unsigned int i) const
    {
      return entries[diagonal_position[i]];
    }

  private:
    /// Give `matrix` the sparsity of the current connectivity (its values
    /// are left for write_entries() to overwrite) and clear the CSR image.
    void
    prepare_structure(TrilinosWrappers::SparseMatrix &matrix) const;
    /// Write the CSR image into the owned rows of `matrix` (straight into
    /// its Epetra row storage).
    void
    write_entries(TrilinosWrappers::SparseMatrix &matrix) const;

    template <typename Visitor>
    void
    for_each_inner_face(Visitor &&visit) const;

    /// Copy the owned cells' gradients to the ghosts.
    void
    exchange_gradients();

    /// The least-squares fits' geometry (normal matrices and their
    /// inverses, which mortar neighbours enter, the mirrored neighbours),
    /// rebuilt only when the space's geometry or the fit's options changed.
    void
    update_fit_geometry();

    const FiniteVolumeSpace<dim>        &space;
    std::vector<Tensor<1, dim>>          gradient, first_fit;
    std::vector<SymmetricTensor<2, dim>> normal_matrix;
    std::vector<Tensor<1, dim>>          rhs;
    std::vector<double>                  u_min, u_max, limiter;
    bool                                 mortar_always = false;
    bool                                 mirror_neighbours = true;
    std::vector<char>                    own_part_spans;
    std::vector<std::pair<unsigned int, unsigned int>> interface_sides;
    /// The fit's geometry (update_fit_geometry()): per owned cell, whether
    /// its neighbours span the space, and then its normal matrix's inverse
    /// (else the matrix itself, for spanned_fit); per mortar face, whether
    /// it enters each side's fit; per mirrored neighbour (grouped by cell,
    /// in interface_sides' order), its offset and weight, and per cell of
    /// such a group the inverse of its completed normal matrix.
    struct MirroredNeighbour
    {
      unsigned int   cell, other;
      Point<dim>     position;
      Tensor<1, dim> offset;
      double         weight;
    };
    std::vector<char>                    fit_regular;
    std::vector<SymmetricTensor<2, dim>> fit_matrix;
    std::vector<std::array<char, 2>>     mortar_fits;
    std::vector<MirroredNeighbour>       mirrored;
    std::vector<std::pair<unsigned int, SymmetricTensor<2, dim>>> mirrored_inverse;
    unsigned int fit_version = numbers::invalid_unsigned_int;
    bool         fit_mortar_always = false, fit_mirror_neighbours = true;
    mutable std::array<DistributedVector, dim> exchange;

    /// The sparsity of the current connectivity, and the matrices that
    /// have it.
    mutable std::unique_ptr<TrilinosWrappers::SparsityPattern> pattern;
    mutable unsigned int pattern_version = numbers::invalid_unsigned_int;
    mutable std::vector<const TrilinosWrappers::SparseMatrix *> structured;
    /// CSR image of the owned rows of the pattern and the places of each
    /// cell's diagonal and each inner face's four entries in it.
    mutable std::vector<unsigned int>                        row_start;
    mutable std::vector<types::global_dof_index>             columns;
    mutable std::vector<unsigned int>                        diagonal_position;
    mutable std::vector<std::array<unsigned int, 4>>         face_position;
    mutable std::vector<double>                              entries;
    /// For each CSR entry, its place in the Epetra row storage of a matrix
    /// with this pattern (every such matrix stores its rows alike), so that
    /// write_entries() copies values instead of looking columns up.
    mutable std::vector<int> storage_position;
    /// Each CSR entry's place in Epetra's one array of values (a
    /// matrix with optimised storage), -1 if the first matrix written
    /// with this pattern had none.
    mutable std::vector<int> value_position;
    mutable bool             storage_known = false;
  };
} // namespace gyre

#endif
