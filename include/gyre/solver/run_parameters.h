/**
 * @file
 * Run control shared by every case: rotor speed, time stepping, linear
 * solver, output.
 */
#ifndef gyre_solver_run_parameters_h
#define gyre_solver_run_parameters_h

#include <deal.II/base/parameter_handler.h>

#include <string>

namespace gyre
{
  using namespace dealii;

  /// Subsections Rotor, Time, Linear solver and Output.
  struct RunParameters
  {
    std::string  rotor_omega           = "0";
    std::string  integrator            = "explicit";
    double       end_time              = 1;
    unsigned int max_steps             = 0;
    double       cfl                   = 0.5;
    double       rotation_limit        = 1;
    double       max_dt                = 1e100;
    /// Time/Initial time step: the first step's longest, and from then on
    /// each step at most 1.2 times the one before (0: neither) [s].
    double       initial_dt            = 0;
    double       solver_tolerance      = 1e-14;
    unsigned int solver_max_iterations = 1000;
    std::string  output_directory      = "output";
    double       output_interval       = 0;
    bool         write_vtu             = true;
    double       progress_interval     = 5;
    bool         checkpoint            = true;
    bool         restart               = false;

    static void
    declare(ParameterHandler &prm);
    void
    parse(ParameterHandler &prm);
  };
} // namespace gyre

#endif
