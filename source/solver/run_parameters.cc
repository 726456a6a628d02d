#include <gyre/solver/run_parameters.h>

#include <gyre/mesh/rotor_motion.h>

namespace gyre
{
  void
  RunParameters::declare(ParameterHandler &prm)
  {
    prm.enter_subsection("Rotor");
    prm.declare_entry("Angular velocity",
                      "0",
                      Patterns::Anything(),
                      "Angular velocity ω of the rotor about the axis (Mesh/Axis origin, Mesh/Axis direction; right-handed) [rad/s]: a "
                      "number, or an expression of t such as '1.21*(1-exp(-t))'. "
                      "0 keeps the rotor still.");
    prm.leave_subsection();

    prm.enter_subsection("Time");
    prm.declare_entry("Integrator",
                      "explicit",
                      Patterns::Selection("explicit|implicit"),
                      "explicit: two-stage SSP Runge–Kutta (Heun), the mesh at "
                      "t_n for the first stage and at t_n+1 for the second. "
                      "implicit: backward Euler, first-order upwind and two-point "
                      "diffusion in the matrix, the SOLU and non-orthogonal "
                      "corrections deferred (Trilinos GMRES + ILU).");
    prm.declare_entry("End time", "1", Patterns::Double(0), "[s]");
    prm.declare_entry("Maximum steps",
                      "0",
                      Patterns::Integer(0),
                      "Stop after this many steps (0: no limit).");
    prm.declare_entry("CFL",
                      "0.5",
                      Patterns::Double(0),
                      "Largest Courant number Δt Σ_out F/V on the mesh-relative fluxes. "
                      "The two-fluid case also counts the velocity the particles may gain "
                      "from buoyant gravity within the step: Δt (Σ_out F/V + a Δt/h) ≤ CFL, "
                      "a = |g| (1 − ρ_g/ρ_p), 1/h the largest Σ|S|/(2V) of a cell.");
    prm.declare_entry("Rotation limit",
                      "1",
                      Patterns::Double(0),
                      "Largest ω R_j Δt / s_j: the rotor turns by at most this "
                      "fraction of the smallest interface face per step.");
    prm.declare_entry("Maximum time step", "1e100", Patterns::Double(0), "[s]");
    prm.declare_entry("Initial time step",
                      "0",
                      Patterns::Double(0),
                      "The first step's longest [s], and from then on each step at most "
                      "1.2 times the one before, until the other limits bind (0: neither; "
                      "two-fluid and gas cases). A case at rest binds no CFL limit, so its "
                      "first step is the maximum time step: on 20480 cells the drum with "
                      "gravity (prm/drum-gravity/) did not start at 4 ms with the default "
                      "q2p conductivity, and starts at 1 ms with the ramp "
                      "(doc/validation/drum-gravity.md).");
    prm.leave_subsection();

    prm.enter_subsection("Linear solver");
    prm.declare_entry("Tolerance",
                      "1e-14",
                      Patterns::Double(0),
                      "Relative residual of the implicit solve. The mass balance "
                      "of the implicit scheme is exact only to this tolerance.");
    prm.declare_entry("Maximum iterations", "1000", Patterns::Integer(1), "");
    prm.leave_subsection();

    prm.enter_subsection("Output");
    prm.declare_entry("Directory",
                      "output",
                      Patterns::Anything(),
                      "Folder of the results: solution.pvd (stator and rotor VTU "
                      "series, each drawn at its position), monitor.csv, "
                      "parameters.prm.");
    prm.declare_entry("Interval",
                      "0",
                      Patterns::Double(0),
                      "Time between VTU outputs [s]; 0: the first and last only.");
    prm.declare_entry("Write VTU", "true", Patterns::Bool(), "");
    prm.declare_entry("Progress interval",
                      "5",
                      Patterns::Double(0),
                      "Wall-clock seconds between progress lines.");
    prm.declare_entry("Checkpoint",
                      "true",
                      Patterns::Bool(),
                      "Flow and two-fluid cases: at every output instant (Interval, and "
                      "the end; also with Write VTU = false), write the state a run "
                      "needs to go on (checkpoint/rank-N.bin and checkpoint/info in "
                      "Directory), replacing the previous one only once the new one is "
                      "whole. A run stopped as diverging keeps the last one.");
    prm.declare_entry("Restart",
                      "false",
                      Patterns::Bool(),
                      "Flow and two-fluid cases: go on from the checkpoint in Directory "
                      "(same mesh, case and number of ranks; End time may be later) "
                      "instead of from the initial state. The monitor and solution.pvd "
                      "keep what they held up to the checkpoint. Also: gyre --restart "
                      "case.prm.");
    prm.leave_subsection();
  }

  void
  RunParameters::parse(ParameterHandler &prm)
  {
    prm.enter_subsection("Rotor");
    rotor_omega = prm.get("Angular velocity");
    prm.leave_subsection();
    prm.enter_subsection("Time");
    integrator     = prm.get("Integrator");
    end_time       = prm.get_double("End time");
    max_steps      = prm.get_integer("Maximum steps");
    cfl            = prm.get_double("CFL");
    rotation_limit = prm.get_double("Rotation limit");
    max_dt         = prm.get_double("Maximum time step");
    initial_dt     = prm.get_double("Initial time step");
    prm.leave_subsection();
    prm.enter_subsection("Linear solver");
    solver_tolerance      = prm.get_double("Tolerance");
    solver_max_iterations = prm.get_integer("Maximum iterations");
    prm.leave_subsection();
    prm.enter_subsection("Output");
    output_directory  = prm.get("Directory");
    output_interval   = prm.get_double("Interval");
    write_vtu         = prm.get_bool("Write VTU");
    progress_interval = prm.get_double("Progress interval");
    checkpoint        = prm.get_bool("Checkpoint");
    restart           = prm.get_bool("Restart");
    prm.leave_subsection();
    AssertThrow(end_time > 0,
                ExcMessage("'End time' in subsection Time must be positive: a run of 0 s "
                           "does nothing"));
    // An expression that is not finite somewhere in the run (1/0, sqrt(-1),
    // log(t)) is found here, before the output folder is touched, rather
    // than at the step that meets it.
    {
      const RotorMotion motion(rotor_omega);
      for (unsigned int k = 0; k <= 64; ++k)
        motion.omega(end_time * k / 64);
    }
    AssertThrow(cfl > 0, ExcMessage("'CFL' in subsection Time must be positive"));
    AssertThrow(rotation_limit > 0,
                ExcMessage("'Rotation limit' in subsection Time must be positive"));
    AssertThrow(max_dt > 0, ExcMessage("'Maximum time step' in subsection Time must be positive"));
  }
} // namespace gyre
