/**
 * @file
 * Pressure-based incompressible flow on the composite mesh (one phase of
 * volume fraction 1): the fractional step of design §3 — implicit momentum
 * prediction, rotation of the rotor and rebuild of the interface, pressure
 * equation from volumetric continuity of the mesh-relative fluxes, flux and
 * velocity correction.
 */
#ifndef gyre_solver_incompressible_flow_h
#define gyre_solver_incompressible_flow_h

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>

#include <gyre/fv/scalar_operators.h>
#include <gyre/io/pvd_writer.h>
#include <gyre/mesh/composite_mesh.h>
#include <gyre/mesh/rotor_motion.h>
#include <gyre/solver/rotating_walls.h>
#include <gyre/solver/run_parameters.h>

#include <map>
#include <string>

namespace gyre
{
  using namespace dealii;

  /// Parameters of subsection Flow, on top of the run control.
  struct FlowParameters : RunParameters
  {
    std::string                                  method    = "rotor-stator";
    double                                       density   = 1.2;
    double                                       viscosity = 1.85e-5;
    std::map<types::boundary_id, FlowBoundary>   boundaries;
    /// Translation velocity added to the walls of these ids (components).
    std::map<types::boundary_id, std::vector<double>> wall_velocities;
    /// Angular velocity of the moving-wall ids listed (else the rotor's).
    std::map<types::boundary_id, double> wall_angular_velocities;
    std::string                                  reconstruction = "solu";
    double                                       pressure_tolerance = 1e-12;
    std::string                                  exact_solution = "none";
    std::vector<double>                          profile_times;
    unsigned int                                 profile_bins = 40;

    /// Declares subsection Flow only.
    static void
    declare(ParameterHandler &prm);
    void
    parse(ParameterHandler &prm);
  };

  /// What a flow run measured.
  struct FlowSummary
  {
    unsigned int n_steps = 0;
    unsigned int n_cells = 0;
    double       time    = 0;
    double       mean_dt = 0;
    /// L2 error of u_θ against the exact solution, relative to ωR of the
    /// moving wall (< 0: no exact solution).
    double u_theta_error = -1;
    /// Largest |Σ_f φ_f| of a cell after the correction, relative to the
    /// largest Σ_f |φ_f| of a cell.
    double max_divergence = 0;
    /// |Σ φ| over the mortar faces relative to Σ |φ| (last step).
    double interface_net_flux = 0;
    /// Torque on each wall boundary id about the axis [N m (per m in 2D)].
    std::map<types::boundary_id, double> torque;
    /// The exact torque on the inner and outer cylinder, if known.
    double exact_torque = 0;
    /// max |U^{n+1} − U^n| / (Δt ωR) at the end: how steady the run got.
    double steadiness = 0;
    /// How often the pressure AMG hierarchy was built.
    unsigned int amg_builds = 0;
    /// Largest ω R_j Δt / s_j of the run (rotor/stator).
    double max_rotation_ratio = 0;
    /// Angle-averaged u_θ in the profile rings at each profile time.
    std::vector<std::pair<double, std::vector<double>>> profiles;
  };

  template <int dim>
  class IncompressibleFlowProblem
  {
  public:
    IncompressibleFlowProblem(const MeshParameters &mesh_parameters,
                              const FlowParameters &parameters,
                              const MPI_Comm        comm);

    FlowSummary
    run(const ParameterHandler *echo = nullptr);

  private:
    double
    mesh_omega(const double t) const;
    double
    wall_omega(const FvFace<dim> &face, const double t) const;
    FlowBoundary
    boundary_type(const types::boundary_id id) const;
    double
    choose_time_step(const double t, std::string &binding) const;
    void
    relative_fluxes(const double t, FaceFluxes &out) const;
    void
    refresh_moving_fluxes(const double rotation);
    void
    predict_velocity(const double t, const double dt);
    void
    correct(const double t_new, const double dt);
    void
    write_output(const double t);
    void
    write_profile(const double t);
    FlowSummary
    measure(const double t, const double dt, const std::vector<double> &u_previous) const;

    MeshParameters     mesh_parameters;
    FlowParameters     parameters;
    MPI_Comm           comm;
    ConditionalOStream pcout;

    CompositeMesh<dim>                mesh;
    FiniteVolumeSpace<dim>            space;
    std::vector<ScalarOperators<dim>> velocity_operators; // one per component
    ScalarOperators<dim>              pressure_operators;
    RotorMotion                       motion;
    RotatingWalls                     walls;
    Reconstruction                    reconstruction;

    std::array<DistributedVector, dim> velocity;
    std::array<DistributedVector, dim> velocity_old; ///< U^{n−1} (BDF2)
    DistributedVector                  pressure; ///< kinematic: p / ρ
    double                             previous_dt   = 0;
    double                             projection_dt = 0; ///< Δt / a0
    double                             step_rotation = 0; ///< θ_{n+1} − θ_n
    FaceFluxes                         flux;     ///< absolute volume fluxes U·S
    TrilinosWrappers::SparseMatrix     momentum_matrix;
    /// Two-point Laplacian (pin or outlets included) of the current
    /// connectivity, and its AMG hierarchy.
    TrilinosWrappers::SparseMatrix     pressure_matrix;
    TrilinosWrappers::PreconditionAMG  amg;
    unsigned int pressure_matrix_version   = numbers::invalid_unsigned_int;
    unsigned int amg_version               = numbers::invalid_unsigned_int;
    unsigned int  pressure_last_iterations = 0;
    double        pressure_matrix_scale    = 1; ///< pressure_matrix = scale × L
    unsigned int amg_builds                = 0;
    unsigned long pressure_iterations_sum  = 0;
    double                             last_max_divergence = 0;
    unsigned int                       output_count        = 0;
    std::vector<std::pair<double, std::vector<double>>> profiles;
    PvdWriter                          pvd;
  };
} // namespace gyre

#endif
