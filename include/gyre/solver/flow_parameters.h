/**
 * @file
 * The gas's parameters (subsection Flow, on top of the run control) and what
 * a run of the gas alone measured.
 */
#ifndef gyre_solver_flow_parameters_h
#define gyre_solver_flow_parameters_h

#include <deal.II/base/parameter_handler.h>

#include <gyre/solver/rotating_walls.h>
#include <gyre/solver/run_parameters.h>

#include <map>
#include <string>
#include <vector>

namespace gyre
{
  using namespace dealii;

  /// How the rotor's rotation enters the flow (Flow/Rotation method).
  enum class RotationMethod
  {
    rotor_stator,  ///< the rotor mesh turns; mortar faces couple it
    sliding_wall,  ///< no mesh moves; moving walls have ω e × (x − o) about the axis
    rotating_frame ///< no mesh moves; the equations are written in the rotor's frame
  };

  /// The parameter's name of a method ("rotor-stator", "sliding-wall",
  /// "rotating-frame").
  std::string
  name_of(RotationMethod method);

  /// The method of a name; an unknown name is an error naming it.
  RotationMethod
  rotation_method_from_name(const std::string &name);

  /// Parameters of subsection Flow, on top of the run control.
  struct FlowParameters : RunParameters
  {
    RotationMethod                               method    = RotationMethod::rotor_stator;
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
    /// A run stops as diverging once a gas speed exceeds this many times
    /// the largest wall speed (or a field is not finite).
    double diverging_speed_factor = 1e3;
    /// "time-step": the momentum interpolation's pressure coefficient is
    /// Δt/(a0 ρ) (the projection's), so a steady state depends on Δt.
    /// "steady": its steady part is that of the momentum operator without
    /// the time term, whatever Δt (see TwoFluidProblem::interpolation_memory).
    std::string momentum_interpolation = "time-step";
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

} // namespace gyre

#endif
