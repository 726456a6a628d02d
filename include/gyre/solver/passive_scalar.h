/**
 * @file
 * Case V1: a passive scalar carried by a prescribed solid-body rotation
 * through a composite mesh whose rotor spins.
 */
#ifndef gyre_solver_passive_scalar_h
#define gyre_solver_passive_scalar_h

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/timer.h>
#include <deal.II/base/point.h>

#include <gyre/base/pvd_writer.h>
#include <gyre/fv/scalar_operators.h>
#include <gyre/mesh/composite_mesh.h>
#include <gyre/mesh/rotor_motion.h>
#include <gyre/solver/run_parameters.h>

#include <string>

namespace gyre
{
  using namespace dealii;

  /// Parameters of the passive-scalar case (subsection Scalar transport),
  /// on top of the run control.
  struct PassiveScalarParameters : RunParameters
  {
    double      fluid_omega = 1;
    Point<3>    rotation_centre;
    std::string initial_condition = "blob";
    Point<3>    blob_centre;
    double      blob_width     = 0.02;
    double      uniform_value  = 1;
    double      diffusivity    = 0;
    std::string reconstruction = "solu";
    double      inflow_value   = 0;

    /// Declares subsection Scalar transport only (RunParameters::declare()
    /// the rest).
    static void
    declare(ParameterHandler &prm);
    void
    parse(ParameterHandler &prm);
  };

  /// What a run measured.
  struct PassiveScalarSummary
  {
    unsigned int n_steps            = 0;
    double       time               = 0;
    double       initial_mass       = 0;
    double       final_mass         = 0;
    double       max_relative_mass_change = 0; ///< over all steps
    double       min_value = 0, max_value = 0;
    double       max_deviation_from_uniform = 0; ///< uniform initial data: largest |u − c| over all steps
    double       l1_error        = -1;           ///< < 0: no exact solution
    double       l1_norm_exact   = 0;
    double       mean_dt         = 0;
    unsigned int n_cells         = 0;
  };

  template <int dim>
  class PassiveScalarProblem
  {
  public:
    PassiveScalarProblem(const MeshParameters          &mesh_parameters,
                         const PassiveScalarParameters &parameters,
                         const MPI_Comm                 comm);

    /// Run to the end time (or step limit). `echo` (may be null) is written
    /// into the output directory as the parameters actually used.
    PassiveScalarSummary
    run(const ParameterHandler *echo = nullptr);

  private:
    PassiveScalarSummary
    run_steps(TimerOutput &timer, const ParameterHandler *echo);
    void
    compute_face_fluxes(const double t);
    double
    choose_time_step(const double t, std::string &binding) const;
    void
    explicit_step(const double t, const double dt);
    void
    implicit_step(const double t, const double dt);
    void
    net_outflow(const DistributedVector &u, std::vector<double> &out);
    void
    write_output(const double t);
    double
    exact_solution(const Point<dim> &x, const double t) const;
    double
    initial_value(const Point<dim> &x) const;

    MeshParameters          mesh_parameters;
    PassiveScalarParameters parameters;
    MPI_Comm                comm;
    ConditionalOStream      pcout;

    CompositeMesh<dim>      mesh;
    FiniteVolumeSpace<dim>  space;
    ScalarOperators<dim>    operators;
    RotorMotion             motion;
    Reconstruction          reconstruction;
    FaceFluxes              fluxes;
    DistributedVector       u, u_stage;
    std::vector<double>     outflow;
    unsigned int            output_count = 0;
    PvdWriter               pvd;
  };
} // namespace gyre

#endif
