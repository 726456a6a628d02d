/**
 * @file
 * Gas–particle two-fluid flow on the composite mesh (design §3, §6):
 * α_g + α_p = 1, one shared gas pressure, a momentum equation per phase
 * with drag, gravity and the particle stress, the particle pressure
 * implicit in the α_p equation, and the particle agitation q2p.
 *
 * One step:
 *  1. Δt from the CFL limit on both phases and the rotation limit; the
 *     rotor is turned: its own faces keep their fluxes, the new mortar
 *     faces get the interpolated velocity with the momentum
 *     interpolation's pressure part (refresh_moved_fluxes()).
 *  2. Closures at t_n: drag K = α_p ρ_p/τ^F, μ_p, the particle pressure
 *     Π = P_p + p_c and its stiffness ∂Π/∂α_p, the friction viscosity.
 *  3. Prediction of each phase's velocity Ũ_k (implicit convection of the
 *     mesh-relative mass flux, viscous stress, drag on the own velocity;
 *     the other phase's velocity of t_n in the drag). The gas predicts with
 *     its forces of t_n (ρ_g α_g g − α_g ∇p, cell gradients), the particles
 *     without forces. The drag's partial elimination then gives force-free
 *     velocities Ū_k (the gas's response to its forces taken off again).
 *  4. Face fluxes φ_k = Ū_k,f·S + r_k,f (ρ_k α_k g·S − α_k ∇p·S
 *     [− ∇Π·S for the particles, the whole difference of Π(α_p, q2p)
 *     across the face]), r_k = 1/a_k with a_k = a0 ρ_g
 *     α_g/Δt + K for the gas and the whole diagonal of its matrix per
 *     volume for the particles; the pressure equation is volumetric
 *     continuity Σ_k α_k,f φ_k = 0 (CG + AMG).
 *  5. α_p transport with the corrected particle flux, the α_p part of its particle-pressure force
 *     (∂Π/∂α_p Δα_p) made implicit, the q2p part explicit: as α_p → α_max its stiffness grows
 *     without bound, and so does the implicit diffusion that holds the bed below α_max. Both parts
 *     are carried by one face value of α_p: the rest's upwind cell's α^{n+1} plus, explicit, its
 *     limited SOLU extrapolation of α^n to the face (positivity-limited; upwind next to cells below
 *     1e-3), so that a steady mass flux is α_f φ_p; BDF2 in time (backward Euler in a step where
 *     BDF2 would lose positivity). The particle mass fluxes are antisymmetric per face: particle
 *     mass is conserved to solver tolerance, and α_g = 1 − α_p conserves the gas in a closed domain.
 *  6. Cell velocities: with particles, each phase's U_k is the vector that
 *     best fits its face fluxes φ_k; the gas alone takes Ū plus the fit of
 *     φ − Ū_f·S. Then q2p (GranularTemperature).
 *
 * The friction viscosity sees the strain rate of U_p^n (S_p:S_p); the
 * closures of step 2 are those of t_n.
 *
 * Without particles (TwoFluidParameters::with_particles = false) the same
 * step runs for the gas alone at volume fraction 1: the incompressible
 * flow of IncompressibleFlowProblem.
 */
#ifndef gyre_solver_two_fluid_h
#define gyre_solver_two_fluid_h

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/timer.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>

#include <gyre/base/checkpoint.h>
#include <gyre/base/csv_monitor.h>
#include <gyre/base/pvd_writer.h>
#include <gyre/fv/linear_solve.h>
#include <gyre/fv/scalar_operators.h>
#include <gyre/mesh/composite_mesh.h>
#include <gyre/mesh/rotor_motion.h>
#include <gyre/physics/particle_parameters.h>
#include <gyre/solver/flow_parameters.h>
#include <gyre/solver/granular_temperature.h>
#include <gyre/solver/manufactured_solution.h>

#include <array>
#include <functional>
#include <memory>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace gyre
{
  /// The gas (subsection Flow: density, viscosity, boundaries, rotation
  /// method), the particles (subsection Particles) and gravity.
  struct TwoFluidParameters
  {
    FlowParameters     gas;
    ParticleParameters particles;
    Tensor<1, 3>       gravity;
    bool               bdf2 = true; ///< momentum time scheme
    /// Steps over which one preconditioner of each system serves
    /// (Two-fluid/Preconditioner reuse); 1 rebuilds them every step.
    unsigned int preconditioner_reuse = 10;
    unsigned int momentum_ilu_fill = 1; ///< Two-fluid/Momentum ILU fill
    /// Two-fluid/Particle momentum preconditioner = amg: an algebraic
    /// multigrid (ILU smoother) built once per step serves the particles'
    /// momentum solves of the step; ilu: the kept ILU of the gas's kind.
    bool particle_momentum_amg = false;
    /// Two-fluid/Particle pressure force = whole: the faces carry the whole
    /// ΔΠ (its q2p part too); alpha-part: ∂Π/∂α_p Δα_p alone.
    bool whole_particle_pressure = true;
    /// Two-fluid/Packed bed prediction = with-forces: packed cells carry
    /// the particles' forces in their momentum prediction (needs the whole
    /// particle-pressure force); force-free: none do.
    bool packed_prediction_forces = false;
    /// Two-fluid/Volume fraction reconstruction: the face value of α_p that
    /// carries the particles' volume flux ("first-order", "solu",
    /// "solu-limited").
    std::string alpha_reconstruction = "solu-limited";
    /// Two-fluid/Volume fraction time scheme = bdf2 (else backward Euler).
    bool alpha_bdf2 = true;
    /// Two-fluid/Particle face coefficient, the particles' a_p:
    /// without-convection (their momentum matrix's diagonal per volume
    /// without its convective part), whole-diagonal, or time-and-drag
    /// (a0 ρ_p α_p/Δt + K, as the gas's).
    enum class ParticleCoefficient
    {
      without_convection,
      whole_diagonal,
      time_and_drag
    };
    ParticleCoefficient particle_coefficient = ParticleCoefficient::without_convection;
    /// How many times the particles' prediction is solved per step (Particle prediction sweeps).
    unsigned int particle_prediction_sweeps = 2;
    /// Two-fluid/Cell velocity = prediction-plus-fit: with particles too,
    /// U_k = Ū_k + the fit of φ_k − Ū_k,f·S (else the fit of φ_k alone).
    bool cell_velocity_with_prediction = false;
    /// Two-fluid/Face velocity = gradient-corrected: the interpolation of
    /// Ū_k to a face, and the cell velocities' fit to the face fluxes, use
    /// the cells' gradients of Ū_k (see skew_correction()).
    bool face_velocity_gradients = false;
    /// Initial pressure = hydrostatic: p(t = 0) = ρ_g (g·x + ω₀² |x_⊥|²/2).
    bool hydrostatic_start = true;
    /// Initial rotation: ω₀ of the rigid rotation both phases start in, in
    /// the absolute frame [rad/s] (0: at rest).
    double initial_rotation = 0;
    /// A two-fluid run stops as diverging when a speed of either phase, or
    /// √q2p, exceeds this many times max(ω R, √(|g| L)), L the domain's size.
    double diverging_speed_factor = 50;
    /// Two-fluid/Manufactured solution: none, steady or unsteady.
    std::string manufactured = "none";
    /// false: the gas alone (volume fraction 1, no particle equations):
    /// the incompressible flow of Case = incompressible-flow, with its
    /// measures (FlowSummary) and outlets.
    bool with_particles = true;

    /// Declares subsection Two-fluid only.
    static void
    declare(ParameterHandler &prm);
    void
    parse(ParameterHandler &prm);
  };

  /// What a two-fluid run measured.
  struct TwoFluidSummary
  {
    unsigned int n_steps = 0;
    double       time    = 0;
    /// Largest |M(t) − M(0)| / M(0) of each phase over the run.
    double particle_mass_change = 0, gas_mass_change = 0;
    double min_alpha = 1, max_alpha = 0; ///< over all cells and steps
    double max_speed = 0;                ///< largest |U_k| at the end [m/s]
    double largest_speed = 0;            ///< largest |U_k| over all steps [m/s]
    /// Largest |U_p| at the end where α_p ≥ α_min (the packed bed) [m/s].
    double max_packed_speed = 0;
    /// Largest |U_g| at the end where α_p ≥ α_min [m/s].
    double max_packed_gas_speed = 0;
    double max_q2p              = 0; ///< at the end
    double min_q2p              = 0; ///< at the end
    /// (t, Δt, binding limit) of every step.
    std::vector<std::array<double, 3>> dt_history;
  };

  template <int dim> class TwoFluidProblem
  {
  public:
    TwoFluidProblem(const MeshParameters &mesh_parameters, const TwoFluidParameters &parameters,
                    const MPI_Comm comm);

    TwoFluidSummary
    run(const ParameterHandler *echo = nullptr);

    /// The flow measures of the last step (without particles: valid after
    /// run()).
    const FlowSummary &
    flow_summary() const
    {
      return flow;
    }

    /// The fields, for tests (valid after run()).
    const DistributedVector &
    alpha() const
    {
      return alpha_p;
    }
    const FiniteVolumeSpace<dim> &
    fv_space() const
    {
      return space;
    }
    const DistributedVector &
    agitation() const
    {
      return q2p;
    }
    /// Component d of phase k's velocity (k = 0 gas, 1 particles).
    const DistributedVector &
    phase_velocity(const unsigned int k, const unsigned int d) const
    {
      return velocity[k][d];
    }

    /// With Two-fluid/Manufactured solution: each field's error against
    /// the exact one at the run's end (volume-weighted over the domain:
    /// L1 = Σ V |e| / Σ V, L2 = √(Σ V e² / Σ V); velocities by |U − U_exact|,
    /// the pressure with both means taken off). Valid after run().
    struct ManufacturedErrors
    {
      static constexpr unsigned int n_fields = 5;
      /// "alpha_p", "U_g", "U_p", "p", "q2p".
      static std::array<std::string, n_fields>
      names();
      std::array<double, n_fields> l1{}, l2{};
      unsigned int                 n_cells = 0, n_steps = 0;
      double                       mean_dt = 0;
    };
    ManufacturedErrors
    manufactured_errors() const;

    /// One face's particle-pressure force (particle_pressure_forces()).
    struct FaceForce
    {
      Point<dim>     centroid;
      Tensor<1, dim> area_vector;
      double         force; ///< the discrete ∇Π·S_f
      bool           mortar;
    };
    /// For tests: the particle-pressure force that every interior and
    /// mortar face of the locally owned cells carries into the face fluxes
    /// (particle_pressure_force()), with the rotor turned to `angle`
    /// (rotor/stator), α_p and q2p set in every cell from the functions of
    /// the cell centroid, and the closures evaluated. Sets the problem up;
    /// use a fresh problem.
    std::vector<FaceForce>
    particle_pressure_forces(const std::function<double(const Point<dim> &)> &alpha,
                             const std::function<double(const Point<dim> &)> &q2p,
                             const double                                     angle);

  private:
    static constexpr unsigned int gas = 0, solid = 1;

    /// With a manufactured solution: the fields and face fluxes of t = 0.
    void
    initialize_manufactured();
    /// With a manufactured solution: the sources of every owned cell at t.
    void
    update_manufactured_sources(const double t);

    /// The time loop: its start, then one step after the other as named
    /// stages (the step's outline), then the run's totals.
    TwoFluidSummary
    run_steps(TimerOutput &timer, const ParameterHandler *echo);
    /// What the time loop carries from step to step besides the fields; a
    /// checkpoint stores it with them (checkpoint_loop()).
    struct LoopState
    {
      TwoFluidSummary summary;
      double          t = 0, mp0 = 0, mg0 = 0, max_rotation_ratio = 0, dt_sum = 0;
      unsigned int    step                 = 0;
      unsigned long   agitation_iterations = 0, agitation_linear = 0;
      /// Steps of this run (since its start or restart) whose q2p iterations hit their cap.
      unsigned int agitation_capped = 0;
      /// The checkpoints' folder and this rank's file in it.
      std::string checkpoint_dir, checkpoint_file;
      /// The gas alone: the largest wall speed, which says a flow diverges.
      double reference_speed = 0;
      /// The gas alone: the polar components of U_g before the step.
      std::vector<double> previous;
    };
    /// The monitor's header: one column per measure the loop writes a row of.
    std::vector<std::string>
    monitor_columns() const;
    /// A restart goes on from the loop state and fields of its checkpoint, checked on all ranks.
    void
    restore_run(LoopState &loop);
    /// The run directory and monitor open (resumed on a restart) before the first step writes.
    void
    open_output(const LoopState &loop, const ParameterHandler *echo,
                const std::vector<std::string> &columns, CsvMonitor &monitor);
    /// The largest wall speed of the run, the speed scale of check_flow().
    double
    reference_wall_speed() const;
    /// The mass of each phase (particles, gas), whose change the monitor follows.
    std::pair<double, double>
    masses() const;
    /// The gas alone: U_g in polar components before the step, for measure_flow()'s steadiness.
    void
    store_polar_velocity(std::vector<double> &previous) const;
    /// The rotor turned to its angle at t before the prediction, which sees the new interface.
    void
    turn_rotor(const double t);
    /// Stops the run when α_p left [0, α_max), before the closures see it again.
    void
    check_transported_alpha(const unsigned int step, const double t, const double dt) const;
    /// The q2p step with the new α_p, U_p and 1/τ (GranularTemperature); `t` is the new time.
    void
    advance_agitation(const double t, const double dt, LoopState &loop);
    /// The gas alone after a step: its measures checked, in the monitor and the progress line.
    void
    monitor_flow(LoopState &loop, const double dt, const int binding, CsvMonitor &monitor,
                 const bool report_progress, std::ostream &progress);
    /// With particles after a step: the monitor row, the summary, and a stop on a bad field.
    void
    monitor_particles(LoopState &loop, const double dt, const int binding, CsvMonitor &monitor,
                      const bool report_progress, std::ostream &progress);
    /// Stops a two-fluid run whose speeds run away, before the runaway reaches the output.
    void
    check_particle_speeds(const unsigned int step, const double t, const double (&umax)[2],
                          const double qmax) const;
    /// A checkpoint at an output instant, from which gyre --restart goes on exactly.
    void
    write_checkpoint(LoopState &loop);
    /// The fields (checkpoint_state()) and the loop's state, stored in or fetched from `archive`.
    void
    checkpoint_loop(CheckpointArchive &archive, LoopState &loop);
    /// On SIGINT/SIGTERM: a checkpoint of this step and a stop that says where it is.
    void
    stop_if_interrupted(LoopState &loop);
    /// The run's totals, in its summary and printed with the solvers' iteration counts.
    TwoFluidSummary
    finish_run(LoopState &loop);

    FlowBoundary
    boundary_type(const types::boundary_id id) const;
    double
    mesh_omega(const double t) const;
    double
    wall_omega(const FvFace<dim> &face, const double t) const;
    double
    choose_time_step(const double t, int &binding) const;
    /// Phase k's U^n on every local cell, the rotor cells' turned with
    /// them by the step's rotation (what explicit terms of t_n see).
    std::array<DistributedVector, dim>
    turned_velocity(const unsigned int k) const;
    /// The same for a field of an earlier step, turned by `angle`.
    std::array<DistributedVector, dim>
    turned_velocity(const unsigned int                                       k,
                    const std::array<std::array<DistributedVector, dim>, 2> &field,
                    const double                                             angle) const;
    /// The mesh, the space, the operators and every field at its initial
    /// state (run() and the test entries start with it).
    void
    setup_system();
    /// α_p at t = 0 from Particles/Initial volume fraction's expression:
    /// each owned cell's average of it (ghosts updated), every value it
    /// takes checked to be in [0, α_max).
    void
    initialize_alpha_p();
    /// Π = P_p + p_c of one cell and its derivatives at fixed q2p.
    struct ParticlePressure
    {
      double pressure, stiffness, kinetic_stiffness, friction_pressure;
    };
    /// The particle pressure at α_p = alpha and q2p = agitation (clamped and
    /// floored as every closure sees them).
    ParticlePressure
    particle_pressure_of(const double alpha, const double agitation) const;
    /// The same from the kinetic theory's closures of the cell
    /// (simonin_kinetic_theory() at the closures' α_p and the floored
    /// q2p = agitation) and the friction at α_p = alpha.
    ParticlePressure
    particle_pressure_from(const double                alpha,
                           const double                agitation,
                           const KineticTheoryOutputs &kinetic) const;
    void
    evaluate_closures();
    /// Phase k's velocity Ũ_k of the step, in the stages below.
    void
    predict(const unsigned int k, const double t, const double dt);
    /// Phase k's momentum equation of one step, as predict()'s stages build it.
    struct MomentumSystem
    {
      unsigned int k = 0;
      /// Δt/Δt_prev (0: backward Euler) and the BDF coefficients of the step.
      double ratio = 0, a0 = 0, a1 = 0, a2 = 0;
      /// Per local cell: the floored volume fraction and the viscosity μ_k.
      std::vector<double> alpha, mu;
      /// The mesh-relative fluxes (U_k − W)·S that convect the momentum.
      FaceFluxes rel;
      /// The matrix's diagonal (owned cells); a wall face's coupling, its normal
      /// rest and explicit force (Johnson–Jackson). Then the convection's part
      /// of `diagonal` (its inflow couplings).
      std::vector<double> diagonal, wall, wall_normal, convection;
      std::vector<Tensor<1, dim>> wall_force;
      /// The explicit terms: SOLU minus upwind per component (empty: none),
      /// the cells' ∇U^n, and the rest of the stress per owned cell.
      std::array<std::vector<double>, dim> convective_correction;
      std::vector<Tensor<2, dim>>          grad_u;
      std::vector<Tensor<1, dim>>          transpose_force;
    };
    /// The implicit operator (time, drag, upwind convection, viscosity, walls) into `matrix`.
    void
    assemble_momentum(const double t, const double dt, MomentumSystem &system);
    /// a_k of the pressure–velocity coupling, taken from the matrix's diagonal before the solve.
    void
    store_coupling_coefficients(const MomentumSystem &system, const double dt);
    /// With Packed bed prediction = with-forces: prediction_force_weight,
    /// and the particles' mobility 1/a_p blended with it towards that of
    /// their time and drag parts; else the weights cleared.
    void
    weigh_packed_prediction(const MomentumSystem &system, const double dt);
    /// U^n as explicit terms see it on the mesh of t_n+1: turned, extrapolated with BDF2.
    std::array<DistributedVector, dim>
    extrapolated_velocity(const unsigned int k, const double ratio) const;
    /// The SOLU convection's deferred correction and ∇U^n, explicit with the carried U^n.
    void
    explicit_convection(const std::array<DistributedVector, dim> &carried, MomentumSystem &system);
    /// The stress the matrix leaves out (∇μ·∇Uᵀ, bulk, non-orthogonal part), explicit.
    void
    explicit_stress(MomentumSystem &system) const;
    /// Whether phase k's momentum takes the particles' multigrid (amg) instead of its ILU.
    bool
    multigrid_momentum(const unsigned int k) const
    {
      return k == solid && parameters.particle_momentum_amg;
    }
    /// Ũ_k component by component (GMRES), with the symmetry planes' own part implicit.
    void
    solve_momentum(const MomentumSystem &system, const std::array<DistributedVector, dim> &carried,
                   const TrilinosWrappers::PreconditionBase &preconditioner, const double t,
                   const double dt);
    /// The coefficients of phase k's face flux after partial elimination:
    /// φ_k = Ū_k,f·S + gravity_k g·S − pressure_k ∇p·S − particle_pressure_k ∇Π·S.
    struct FaceCoefficients
    {
      std::array<double, 2> alpha, pressure, gravity, particle_pressure;
      double                stiffness; ///< ∂Π/∂α_p on the face
    };
    FaceCoefficients
    face_coefficients(const unsigned int l, const unsigned int r) const;
    /// a_f (Π_r − Π_l) + ∇Π_f·k_f: the particle-pressure force through the
    /// face between cells l and r (two-point coefficient a_f, non-orthogonal
    /// vector k_f = S_f − a_f (x_r − x_l)), the discrete ∇Π·S_f of the face
    /// fluxes. grad_pi: least-squares cell gradients of Π.
    double
    particle_pressure_force(const unsigned int l, const unsigned int r, const double a,
                            const Tensor<1, dim>              &kvec,
                            const std::vector<Tensor<1, dim>> &grad_pi) const;
    /// β_f of the gas's face flux with Flow/Momentum interpolation = steady
    /// (0 otherwise): the solve adds β_f (φ^n − U^n_f·S), the last step's
    /// difference between face flux and interpolated velocity, so that a
    /// steady state has φ − U_f·S = c_f/(1 − β_f) × (pressure difference)
    /// with c_f/(1 − β_f) = 1/a_s,f, a_s the momentum operator's
    /// convective and viscous diagonal per volume: independent of Δt
    /// where a_s < a_t = a0 ρ/Δt, and a_t/a_s at most 100.
    double
    interpolation_memory(const unsigned int l, const unsigned int r) const;
    void
    eliminate_drag();
    /// The fluxes of the mortar faces after the rotor turned (its
    /// interior faces keep theirs).
    void
    refresh_moved_fluxes();
    /// The least-squares cell gradient of the current Π (particle_pressure).
    std::vector<Tensor<1, dim>>
    particle_pressure_gradient_now();
    /// Cell gradients of p and Π at t_n (pressure_gradient, …).
    void
    compute_force_gradients();
    /// The frame's body forces of a step from t_old (the frame's angle then
    /// theta_old) to t, the rotor's motion advanced to t (rotating frame;
    /// else nothing): body_potential of t, the gradient of that of t_old,
    /// dω/dt at t.
    void
    update_body_forces(const double t_old, const double theta_old, const double t);
    /// Gravity as the rotating frame sees it when it has turned by theta.
    Tensor<1, dim>
    frame_gravity(const double theta) const;
    /// The body acceleration of cell i: g, or in the rotating frame
    /// −∇Φ_i − (dω/dt) e_z × x_i (the centrifugal part through the
    /// pressure's gradient operator, so that p = −ρ Φ balances it exactly).
    Tensor<1, dim>
    body_acceleration(const unsigned int i) const;
    /// The body acceleration through the face between cells l and r, as
    /// the pressure's force through it is formed: g·S, or in the rotating
    /// frame −(a_f (Φ_r − Φ_l) + ∇Φ_f·k_f) − (dω/dt)(e_z × x_f)·S (a
    /// boundary face, l = r: the exact acceleration at its centroid).
    /// With `of_old_time`, the two-point part takes the potential of t_n,
    /// which the pressure of t_n balances.
    double
    body_flux(const FvFace<dim> &face, const unsigned int l, const unsigned int r,
              const bool of_old_time = false) const;
    /// Phase k's velocity in the absolute frame in cell i (the rotating
    /// frame adds ω e_z × x).
    Tensor<1, dim>
    absolute_velocity(const unsigned int k, const unsigned int i) const;
    /// Phase k's force per volume in cell i as cells see it at t_n:
    /// ρ_k α_k g − α_k ∇p [− ∇Π for the particles].
    Tensor<1, dim>
    cell_force(const unsigned int k, const unsigned int i) const;
    /// The part of cell_force() that phase k's prediction carries: the
    /// gas's whole, the particles' times prediction_force_weight.
    Tensor<1, dim>
    prediction_force(const unsigned int k, const unsigned int i) const;
    /// The face fluxes and the pressure of the step, in the stages below.
    void
    solve_pressure(const double t, const double dt);
    /// The pressure equation of one step, as solve_pressure()'s stages build it.
    struct PressureSystem
    {
      /// Per phase: the face fluxes before the pressure correction, φ̂_k.
      std::array<FaceFluxes, 2> hat;
      /// The Laplacian's face coefficients Σ_k α_k,f c_k,f a_f.
      std::vector<double> coefficient_interior, coefficient_mortar;
      /// Per owned cell: Σ_f Σ_k α_k,f φ̂_k and its gross volume flux.
      std::vector<double> divergence, gross;
      /// Per boundary face: an outlet's coefficient (0 elsewhere).
      std::vector<double> outlet_coefficient;
      bool                has_outlet = false; ///< on any rank
      /// The memory of the steady interpolation: the gas's U^n carried to
      /// t_n+1 (turned on the rotor); whether it is used, and on moving mortars.
      std::vector<Tensor<1, dim>> carried_gas;
      bool                        with_memory = false, moving_mortar = false;
    };
    /// The system's sizes and the memory's U^n, before any face is visited.
    void
    prepare_pressure_system(PressureSystem &system);
    /// The pressure coefficient of a flux's implicit part (steady on a turning rotor's mortars).
    double
    implicit_pressure_coefficient(const PressureSystem &system, const int kind,
                                  const unsigned int l, const unsigned int r,
                                  const unsigned int k) const;
    /// φ̂_k of interior (kind 0) or mortar (1) faces: the momentum interpolation's explicit part.
    void
    predict_face_fluxes(const std::vector<FvFace<dim>> &faces, const int kind,
                        PressureSystem &system);
    /// φ̂_k of the boundary faces: a wall's own flux, an outlet's with its pressure coefficient.
    void
    predict_boundary_fluxes(const double t, PressureSystem &system) const;
    /// The pressure Laplacian into `matrix`, one cell pinned where no outlet fixes p.
    void
    assemble_pressure_matrix(const PressureSystem &system);
    /// p of the step by CG with the kept AMG, to a target above round-off.
    void
    solve_pressure_equation(const double t, const PressureSystem &system, DistributedVector &p_new);
    /// The face fluxes corrected with the new pressure, which the cells then fit.
    void
    correct_face_fluxes(const PressureSystem &system, const DistributedVector &p_new);
    /// The gas alone: the divergence the step leaves, which the monitor reports.
    void
    measure_remaining_divergence();
    /// The α_p equation at one Newton iterate (transport_alpha()): per face
    /// π_p,f a_f, the flux G without its particle-pressure force, the
    /// linearised flux F − D (α_r − α_l), the upwind α^n that carries it
    /// and the matrix couplings; per local cell Π, ∂Π/∂α_p, its kinetic
    /// part and p_c at the iterate.
    struct AlphaSystem
    {
      std::array<std::vector<double>, 2>                                      pa, G, F, D, upwind;
      std::array<std::vector<typename ScalarOperators<dim>::FaceCoupling>, 2> coupling;
      std::vector<double> pi, stiffness, kinetic, pc;
      /// Per face, the SOLU face value of α^n minus the upwind cell's, from
      /// the left (l) and from the right (r) cell, and the one that F's
      /// upwind side picks (delta): the explicit part of the face's α.
      std::array<std::vector<double>, 2> high_l, high_r, delta;
      /// Per owned cell: b of the time term a0 V/Δt (α^{n+1} − b).
      std::vector<double> base;
      double              time_weight = 1; ///< a0
      double              dt          = 0; ///< Δt of the step
      double
      linear_flux(const unsigned int kind, const unsigned int f, const unsigned int l,
                  const unsigned int r, const DistributedVector &a) const
      {
        return F[kind][f] - D[kind][f] * (a.local_element(r) - a.local_element(l));
      }
    };
    /// The faces' linearised flux and couplings about the iterate `a`.
    void
    linearise_alpha(const DistributedVector &a, AlphaSystem &system) const;
    /// The largest cell residual, in α_p units over Δt, that the last
    /// linearisation leaves at `a` (system.pi of `a`).
    double
    alpha_linearisation_error(const DistributedVector &a, const AlphaSystem &system,
                              const double dt) const;
    /// The solution `a_new` of the last linearisation scaled by one factor
    /// so that Σ V α_p is conserved to round-off, not only to the solve's
    /// tolerance.
    void
    conserve_alpha_mass(const AlphaSystem &system, DistributedVector &a_new) const;
    void
    transport_alpha(const double t, const double dt);
    /// The explicit SOLU parts of the faces' α_p (system.high_l, high_r).
    void
    alpha_solu_parts(const bool limited, const double upwind_below, AlphaSystem &system);
    /// Per owned cell, the net mass flux Σ_f of the last linearisation at
    /// `a` (its explicit SOLU part included), from each face's difference
    /// α_r − α_l: zero to round-off for a uniform `a` at rest.
    std::vector<double>
    alpha_net_flux(const AlphaSystem &system, const DistributedVector &a) const;
    /// One linearised α_p system solved for a_new = iterate + δ (GMRES with
    /// the kept ILU).
    void
    solve_alpha_linear(const double t, const AlphaSystem &system, const DistributedVector &iterate,
                       DistributedVector &a_new);
    /// A Newton step from below on the convex p_c overshoots its root: no
    /// cell of a_new goes more than halfway from `iterate` to `cap`; returns
    /// the factor applied (one for all cells).
    double
    limit_newton_step(const DistributedVector &iterate, const double cap,
                      DistributedVector &a_new) const;
    void
    correct_velocities();

    void
    write_output(const double t);
    /// Without particles: torques, the Couette error, steadiness, the
    /// interface's net flux (u_previous: polar components before the step).
    void
    measure_flow(const double t, const double dt, const std::vector<double> &u_previous);
    /// The torque about the axis on each wall id [N m; per m in 2D] at t: gas shear, and with
    /// particles both phases' pressure and shear (no-slip form), into flow.torque.
    void
    measure_wall_torques(const double t);
    /// Without particles: stop on a speed far beyond every wall's or a
    /// field that is not finite, naming the field, the cell and the time.
    void
    check_flow(const unsigned int step, const double t, const double reference_speed) const;
    /// Without particles: ring averages of u_θ, u_r and p.
    void
    write_flow_profile(const double t);
    /// Stop the run with a message naming the step's α_p range and the
    /// cell of its largest value (lo, global_hi over all ranks; hi, where
    /// this rank's own).
    [[noreturn]] void
    stop_run(const std::string &head, const double lo, const double hi, const double global_hi,
             const unsigned int where, const std::string &tail) const;
    /// Angle-averaged radial profiles of α_p, u_θ of both phases and q2p
    /// (on a box: horizontal averages along y, with the pressure).
    void
    write_profile(const double t);
    /// The averages over bins s0 < coordinate < s1 that write_profile()
    /// writes: names = {coordinate, particle velocity, gas velocity}.
    void
    write_binned_profile(const double t, const std::array<std::string, 3> &names, const double s0,
                         const double s1, const std::function<double(unsigned int)> &coordinate,
                         const std::function<double(unsigned int, unsigned int)> &velocity_of,
                         const bool                                               with_pressure);
    /// Store in (or, restoring, fetch from) `archive` the fields and step
    /// history a run needs to go on, with the rotor's time and angle; a
    /// restored rotor is turned to its angle. Checks that the mesh is the
    /// one of the run that wrote it.
    void
    checkpoint_state(CheckpointArchive &archive);
    /// The counts that tie a checkpoint to its mesh, case and ranks.
    std::vector<double>
    checkpoint_shape() const;
    /// Before anything is restored (a restore exchanges ghost values, so
    /// every rank must know that every file is usable): the mesh, case and
    /// ranks match, and the stored fields are finite with
    /// 0 ≤ α_p < α_max and q2p ≥ 0. Throws naming the file and the field.
    void
    check_checkpoint(const CheckpointArchive &archive) const;
    /// ", and its checkpoint of step N (t = … s) for gyre --restart", or
    /// nothing before the first checkpoint: the tail of a stop's message.
    std::string
    checkpoint_note() const;

    int    last_checkpoint_step = -1;
    double last_checkpoint_time = 0;
    /// Rebuild every kept preconditioner at the next step (at a checkpoint).
    void
    reset_preconditioners();
    /// Relative (U − W)·S of phase k on every face.
    void
    relative_fluxes(const unsigned int k, const double t, FaceFluxes &out) const;

    MeshParameters     mesh_parameters;
    TwoFluidParameters parameters;
    MPI_Comm           comm;
    ConditionalOStream pcout;

    CompositeMesh<dim>                  mesh;
    FiniteVolumeSpace<dim>              space;
    ScalarOperators<dim>                operators; ///< gradients, matrix structure
    RotorMotion                         motion;
    RotatingWalls<dim>                  walls;
    std::unique_ptr<DragLaw>            drag;
    std::unique_ptr<RadialDistribution> g0;
    std::unique_ptr<FrictionModel>      friction;
    GranularTemperature<dim>            temperature;
    Tensor<1, dim>                      gravity;
    std::array<double, 2>               density;
    /// Flow/Rotation method = rotating-frame: the velocities are relative
    /// to the frame turning with the rotor at ω(t) about the z axis.
    bool rotating_frame = false;
    /// In the rotating frame, per local cell: the potential of the frame's
    /// body acceleration, Φ = −g′·x − ω² |x_⊥|²/2 (g′ the gravity as the
    /// frame sees it, turned by −θ(t)), and its least-squares gradient, the
    /// same operator as the pressure's, that of t_n (update_body_forces()).
    std::vector<double>         body_potential, body_potential_old;
    std::vector<Tensor<1, dim>> body_potential_gradient;
    /// dω/dt of the frame at the step's time (its Euler force −(dω/dt) e_z × x).
    double frame_angular_acceleration = 0;
    /// Which component the Coriolis force's Gauss–Seidel sweep takes first
    /// (x on even steps, y on odd ones; solve_momentum()).
    unsigned int coriolis_first = 0;
    /// Largest Σ_f |S_f| / (2V) of a cell (the time step's gravity bound).
    double inverse_cell_size = 0;
    /// The diagonal of the cell centroids' bounding box (all ranks).
    double domain_size = 0;
    /// Two-fluid/Manufactured solution (null without), its sources of the
    /// step per owned cell, and the run's step count.
    std::unique_ptr<const ManufacturedSolution<dim>> manufactured;
    std::vector<ManufacturedSources<dim>>            manufactured_sources;
    /// The same step's pressure volume source s_g + s_p less its mean, and
    /// the q2p source, per owned cell (what the pressure step and
    /// GranularTemperature take).
    std::vector<double> manufactured_volume_source, manufactured_agitation_source;
    unsigned int end_steps = 0;

    DistributedVector                                 alpha_p, alpha_p_old, pressure, q2p, q2p_old;
    std::array<std::array<DistributedVector, dim>, 2> velocity;     ///< U_k
    std::array<std::array<DistributedVector, dim>, 2> velocity_old; ///< U_k^{n−1} (BDF2)
    std::array<std::array<DistributedVector, dim>, 2> predicted;    ///< Ũ_k
    std::array<FaceFluxes, 2>                         flux;         ///< absolute U_k·S
    /// Per local cell: a_k of the pressure–velocity coupling (the gas: time
    /// and drag parts of its diagonal; the particles: as Particle face
    /// coefficient says, its mobility blended towards that of the time and
    /// drag parts by prediction_force_weight);
    /// the partially eliminated velocities Ū_k (see eliminate_drag());
    /// drag K, particle viscosity, Π, ∂Π/∂α_p.
    std::array<std::vector<double>, 2> diagonal_per_volume;
    /// Per local cell, with Packed bed prediction = with-forces: how much of
    /// the particles' forces of t_n their prediction carries, from 0 (none:
    /// a dilute cell, or one next to it) to 1 (a packed cell among packed
    /// ones); see weigh_packed_prediction(). Empty when force-free.
    std::vector<double> prediction_force_weight;
    /// Per local cell: the gas matrix's diagonal per volume less its time
    /// and drag parts (convection and viscosity), for interpolation_memory().
    std::vector<double> spatial_per_volume;
    /// The gas's memory flux β_f (φ^n − U^n_f·S) of this step (not a force:
    /// the cell velocities' reconstruction leaves it out).
    FaceFluxes memory_flux;
    /// The gas alone with Flow/Momentum interpolation = steady: the force
    /// per volume that the last velocity correction applied, a_t v (local
    /// cells, as they lay then), the next prediction's force of t_n.
    std::vector<Tensor<1, dim>> fitted_force;
    /// Whether the gas alone runs with the steady interpolation.
    bool
    steady_interpolation() const;
    /// Least-squares cell gradients of p and Π at t_n (local cells).
    std::vector<Tensor<1, dim>> pressure_gradient, particle_pressure_gradient;
    /// Per local cell, with Packed bed prediction = with-forces: the
    /// particles' force of t_n as their faces carry it, fitted to the cell
    /// (compute_force_gradients()); what prediction_force() gives a packed
    /// cell.
    std::vector<Tensor<1, dim>> fitted_particle_force;
    std::array<std::array<std::vector<double>, dim>, 2> eliminated;
    /// Per local cell, with Packed bed prediction = with-forces: the part of
    /// the particles' Ū_p that eliminate_drag() took off as the response to
    /// the prediction's forces of t_n (empty when force-free).
    std::array<std::vector<double>, dim> prediction_response;
    /// Per phase and component, with Face velocity = gradient-corrected:
    /// the least-squares cell gradients of Ū_k (local cells), which the
    /// face interpolation and the cell velocities' fit take for its linear
    /// part (see eliminated_velocity_gradients()). Empty otherwise.
    std::array<std::array<std::vector<Tensor<1, dim>>, dim>, 2> eliminated_gradient;
    /// Fills eliminated_gradient (or leaves it empty).
    void
    eliminated_velocity_gradients();
    /// What the cells' gradients of Ū_k add to its interpolation by
    /// distances at a face: 0 unless Face velocity = gradient-corrected.
    Tensor<1, dim>
    skew_correction(const unsigned int k, const FvFace<dim> &face, const double wl) const;
    std::vector<double> drag_coefficient, inverse_tau, particle_viscosity, particle_bulk_viscosity,
        particle_pressure, particle_stiffness, kinetic_stiffness, friction_pressure;
    TrilinosWrappers::SparseMatrix matrix;
    double                         step_rotation       = 0;
    double                         previous_rotation   = 0;        ///< the last step's (BDF2)
    double                         previous_dt         = 0;        ///< Δt of the last step (BDF2)
    std::array<unsigned long, 2>   momentum_iterations = {{0, 0}}; ///< GMRES, whole run
    /// The preconditioners kept over steps (each with its own copy of the
    /// matrix it was built from: `matrix` serves every system, and a rotor
    /// step changes its pattern).
    ReusedPreconditioner<TrilinosWrappers::PreconditionAMG>                pressure_amg;
    std::array<ReusedPreconditioner<TrilinosWrappers::PreconditionILU>, 2> momentum_ilu;
    /// The particles' momentum multigrid (Particle momentum preconditioner
    /// = amg), built anew every step.
    ReusedPreconditioner<TrilinosWrappers::PreconditionAMG> particle_momentum_amg{1};
    ReusedPreconditioner<TrilinosWrappers::PreconditionILU>                alpha_ilu;
    unsigned long  pressure_iterations = 0; ///< CG, whole run
    unsigned long  alpha_iterations    = 0; ///< Newton iterations of α_p, whole run
    /// Steps of the α_p equation that BDF2 gave to backward Euler, whole run.
    unsigned long alpha_first_order_steps = 0;
    Reconstruction reconstruction;
    unsigned int   output_count = 0;
    PvdWriter      pvd;
    FlowSummary    flow;
    /// Largest |Σ_f φ_f| of a cell after the correction over the largest Σ_f |φ_f|.
    double last_max_divergence = 0;
  };
} // namespace gyre

#endif
