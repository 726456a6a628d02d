/**
 * @file
 * Transport of the particle agitation q2p (design §6, reference paper
 * eq. A.30 with laminar gas, q_gp = 0):
 *
 *   α_p ρ_p (∂_t + (U_p − W)·∇) q2p = ∇·(α_p ρ_p (K_kin + K_col) ∇q2p)
 *       − Σ_p:∇U_p − (α_p ρ_p/τ^F) 2 q2p − α_p ρ_p (1 − e_c²) q2p/(3 τ_c),
 *
 * with the kinetic-collisional stress in the production,
 * −Σ_p:∇U_p = −P_p ∇·U_p + λ_p (∇·U_p)² + μ_p S_p:S_p / 2.
 *
 * Discretisation: BDF2 in time (backward Euler on the first step),
 * convection in the non-conservative form Σ_f m_f (q_f − q_c) (a uniform
 * q2p is not changed by any flux field, a spinning rotor's included),
 * upwind in the matrix and, with ParticleParameters::agitation_reconstruction
 * solu or solu-limited, SOLU's difference from upwind and the conduction's
 * non-orthogonal part taken from the latest iterate
 * (second_order_correction()), two-point diffusion with the harmonic mean
 * of the cells' α_p ρ_p K (or of their α_p ρ_p times the mean of their K:
 * ParticleParameters::conductivity_mass_harmonic), zero flux through every
 * boundary. Every term that is not a positive source is implicit and
 * proportional to q2p; the dissipation c(q) q (c ∝ √q) is linearised by
 * Newton about the latest iterate q', as (3/2) c(q') q − c(q') q' / 2,
 * and, in cells where
 * P(q')/q' is at least a quarter of the row's time and sink part, so is
 * the production, P(q) ≈ P(q') + P'(q') (q − q'), with P' bounded so that
 * the diagonal keeps a tenth of that part and the right-hand side stays
 * positive; iterated (the closures of the other terms with it) until the
 * last change is below 1e-4 of the step's change of q2p: the matrix is an
 * M-matrix, the sources are positive, and q2p stays positive. BDF2's
 * negative weight of q^{n−1} could break that; where it would, the step is
 * taken with backward Euler instead.
 */
#ifndef gyre_solver_granular_temperature_h
#define gyre_solver_granular_temperature_h

#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>

#include <gyre/fv/linear_solve.h>
#include <gyre/fv/scalar_operators.h>
#include <gyre/physics/kinetic_theory.h>
#include <gyre/physics/particle_parameters.h>

#include <array>
#include <memory>
#include <vector>

namespace gyre
{
  /// A wall face of a Johnson–Jackson particle wall, as the agitation's
  /// wall flux sees it (JohnsonJacksonWall::traction()).
  struct ParticleWallFace
  {
    unsigned int cell = 0;          ///< the owned cell it bounds
    double       area = 0;          ///< |S| [m²]
    double       conductance = 0;   ///< the cell's μ_p/d [kg/(m² s)]
    double       tangential_speed = 0; ///< |U_p − U_wall| along the wall [m/s]
    double       frictional_pressure = 0; ///< the cell's p_c [Pa]
  };

  /// The particle state q2p is advanced in (ghost values up to date).
  template <int dim>
  struct ParticleState
  {
    const DistributedVector                  *alpha = nullptr; ///< α_p at t_{n+1}
    const std::array<DistributedVector, dim> *velocity = nullptr; ///< U_p
    /// Mesh-relative volume fluxes (U_p − W)·S on every face.
    const FaceFluxes *flux = nullptr;
    /// 1/τ^F_gp per local cell [1/s] (empty: no gas).
    const std::vector<double> *inverse_tau_drag = nullptr;
    /// t_{n+1} [s], for messages.
    double time = 0;
    /// A source per volume of each owned cell [W/m³] (a manufactured
    /// solution's; null: none).
    const std::vector<double> *source = nullptr;
    /// The Johnson–Jackson wall faces (null: every wall adiabatic).
    const std::vector<ParticleWallFace> *walls = nullptr;
  };

  /// What one step of q2p did.
  struct AgitationStepReport
  {
    unsigned int picard_iterations = 0;
    unsigned int linear_iterations = 0;
    bool         backward_euler    = false; ///< BDF2 would have lost positivity
    /// False when the iterations stopped at their cap (50) before the
    /// tolerance: the step then goes on with the last iterate.
    bool converged = true;
  };

  template <int dim>
  class GranularTemperature
  {
  public:
    /// `shared_structure`, if given, lends its sparsity pattern (the same
    /// cells and faces): a rotor step then builds one pattern, not two.
    GranularTemperature(const FiniteVolumeSpace<dim> &space,
                        const ParticleParameters     &particles,
                        const ScalarOperators<dim>   *shared_structure = nullptr);

    /// Size the work arrays (after FiniteVolumeSpace::setup()).
    void
    reinit();

    /// Keep the ILU over up to n steps (see ReusedPreconditioner).
    void
    set_preconditioner_reuse(const unsigned int n)
    {
      ilu.set_max_age(n);
    }
    /// Rebuild the ILU at the next step (see ReusedPreconditioner::reset()).
    void
    reset_preconditioner()
    {
      ilu.reset();
    }
    unsigned long
    preconditioner_builds() const
    {
      return ilu.builds();
    }

    /// The closures of one cell at (α_p, q2p).
    KineticTheoryOutputs
    closures(const double alpha_p,
             const double q2p,
             const double inverse_tau_drag,
             const double shear_rate_squared = 0) const;

    /**
     * Advance q2p (ghosted) over dt; q2p_old holds q^{n−1} on entry and
     * q^n on exit. previous_dt = 0 selects backward Euler.
     */
    AgitationStepReport
    advance(const ParticleState<dim> &state,
            const double              dt,
            const double              previous_dt,
            DistributedVector        &q2p,
            DistributedVector        &q2p_old,
            const double              tolerance = 1e-13);

  private:
    /// Which ILU a linear solve of a step uses: the step's (kept over
    /// steps or built now, see ReusedPreconditioner::get()), the same
    /// again, or one rebuilt on this iteration's matrix.
    enum class PreconditionerUse
    {
      step_start,
      kept,
      rebuilt
    };

    /// The Johnson–Jackson walls' production and dissipation of agitation
    /// (ParticleState::walls) into the matrix's diagonal and the right-hand side.
    void
    add_wall_terms(const ParticleState<dim> &state,
                   const DistributedVector  &q_iterate,
                   std::vector<double>      &diagonal,
                   DistributedVector        &rhs) const;

    /// One linear solve of the step, its closures and linearisations
    /// about q_iterate.
    unsigned int
    solve_linearised(const ParticleState<dim> &state,
                     const double              a0,
                     const double              a1,
                     const double              a2,
                     const double              dt,
                     const DistributedVector  &q_n,
                     const DistributedVector  &q_nm1,
                     const DistributedVector  &q_iterate,
                     DistributedVector        &q_new,
                     const double              tolerance,
                     bool                     &positive_rhs,
                     const PreconditionerUse   use);

    /**
     * Per owned cell, what the second-order scheme takes out of the cell
     * beyond the matrix's: Σ_f m_f (q_f,SOLU − q_f,upwind) over its faces
     * (m_f the outward mass flux, q_f,SOLU from the least-squares
     * gradients of q_iterate, limited if asked), and the conduction's
     * non-orthogonal part. Empty with first-order reconstruction.
     */
    std::vector<double>
    second_order_correction(const ParticleState<dim>  &state,
                            const std::vector<double> &mass,
                            const std::vector<double> &conductivity,
                            const DistributedVector   &q_iterate);
    /// The conductivity (α_p ρ_p K)_f between cells l and r (harmonic, or
    /// mass-harmonic: ParticleParameters::conductivity_mass_harmonic).
    double
    face_conductivity(const unsigned int         l,
                      const unsigned int         r,
                      const std::vector<double> &mass,
                      const std::vector<double> &conductivity) const;

    /// The four matrix entries of each face (upwind convection with the
    /// mass flux m = α_p,upwind ρ_p φ, two-point conduction), from the
    /// cells' α_p ρ_p and K.
    void
    face_couplings(const std::vector<FvFace<dim>>                         &faces,
                   const std::vector<double>                              &phi,
                   const std::vector<double>                              &mass,
                   const std::vector<double>                              &conductivity,
                   std::vector<typename ScalarOperators<dim>::FaceCoupling> &out) const;

    const FiniteVolumeSpace<dim>       &space;
    ParticleParameters                  particles;
    std::unique_ptr<RadialDistribution> g0;
    JohnsonJacksonWall                  wall_condition;
    std::vector<ScalarOperators<dim>>   velocity_operators; ///< one per component of U_p
    ScalarOperators<dim> agitation_operators; ///< q2p's gradients (SOLU reconstruction)
    Reconstruction       reconstruction;      ///< of q2p's face values
    /// S_p:S_p and ∇·U_p of the owned cells at the step's U_p (advance()).
    std::vector<double> strain, divergence;
    ScalarOperators<dim>                structure; ///< holds the sparsity pattern
    const ScalarOperators<dim>         *shared_structure; ///< or lends it (may be null)
    TrilinosWrappers::SparseMatrix      matrix;
    /// ILU of the first Newton iteration of a step, kept for the others
    /// until one needs clearly more iterations (advance()) and over steps
    /// (set_preconditioner_reuse()).
    ReusedPreconditioner<TrilinosWrappers::PreconditionILU> ilu;
  };
} // namespace gyre

#endif
