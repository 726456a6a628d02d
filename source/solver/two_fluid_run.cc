// TwoFluidProblem: the time loop and its stages, the time step and stopping
// a run (the files and their instantiation: two_fluid.cc).

#include <deal.II/base/timer.h>
#include <deal.II/base/utilities.h>

#include <gyre/base/csv_monitor.h>
#include <gyre/base/interruption.h>
#include <gyre/base/run_directory.h>
#include <gyre/base/timed_run.h>
#include <gyre/solver/run_schedule.h>
#include <gyre/solver/two_fluid.h>
#include <gyre/solver/two_fluid_internal.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>

namespace gyre
{
  using two_fluid_internal::particle_wall_face;

  template <int dim>
  double
  TwoFluidProblem<dim>::choose_time_step(const double t, int &binding) const
  {
    // Each cell's largest outflow rate Σ_f max(φ_f, 0)/V of either phase.
    std::vector<double> flux_rate(space.n_owned(), 0.);
    for (unsigned int k = 0; k < 2; ++k)
      {
        FaceFluxes rel;
        relative_fluxes(k, t, rel);
        std::vector<double> out;
        cell_flux_sums(space, rel, nullptr, nullptr, &out);
        for (unsigned int i = 0; i < space.n_owned(); ++i)
          flux_rate[i] = std::max(flux_rate[i], out[i] / space.volume[i]);
      }
    // The particles may gain up to a Δt of buoyant gravity in the step:
    // Δt (rate + a Δt / h) ≤ CFL with a = |g| (1 − ρ_g/ρ_p) and 1/h the
    // largest Σ_f |S_f| / (2V) (for any direction of the gain). A bed at
    // rest then takes √(CFL h / a), and the first step from rest no longer
    // overfills the cells the beads land in.
    // (In the rotating frame the centrifugal ω² R adds to it.)
    const double w = walls.frame_omega(t);
    const double a = (gravity.norm() + w * w * mesh_parameters.outer_radius) *
                     std::max(0., 1. - density[gas] / density[solid]);
    const double b = a * inverse_cell_size;
    // The CFL step when the walls slide at their fastest over [t, t_end]
    // (a moving wall drags its cells along at its own speed).
    auto cfl_step = [&](const double t_end) {
      std::vector<double> sliding(space.n_owned(), 0.);
      walls.add_wall_sliding(space, t, sliding, t_end);
      double rate = 0;
      for (unsigned int i = 0; i < space.n_owned(); ++i)
        rate = std::max(rate, std::max(flux_rate[i], sliding[i] / space.volume[i]));
      rate = Utilities::MPI::max(rate, comm);
      if (b > 0)
        return 2 * parameters.gas.cfl /
               (rate + std::sqrt(rate * rate + 4 * b * parameters.gas.cfl));
      return rate > 0 ? parameters.gas.cfl / rate : std::numeric_limits<double>::max();
    };
    // A wall speeding up must not be outrun: a step c is admissible when
    // the walls' fastest sliding over [t, t + c] allows it. The step the
    // present speeds allow is the longest candidate; if it is not
    // admissible, the step its window allows is (that window lies inside),
    // and a few bisections (in log Δt) between the two find a longer one.
    const double remaining = parameters.gas.end_time - t;
    auto   admissible = [&](const double c) { return cfl_step(t + std::min(c, remaining)) >= c; };
    double hi         = std::min(cfl_step(t), parameters.gas.max_dt);
    double cfl_dt     = hi;
    if (!admissible(hi))
      {
        cfl_dt = cfl_step(t + std::min(hi, remaining));
        for (unsigned int k = 0; k < 6; ++k)
          {
            const double c = std::sqrt(cfl_dt * std::min(hi, 1e3 * cfl_dt));
            if (admissible(c))
              cfl_dt = c;
            else
              hi = c;
          }
      }
    double dt = parameters.gas.max_dt;
    binding   = 0;
    if (cfl_dt < dt)
      {
        dt      = cfl_dt;
        binding = 1;
      }
    const double dt_rot = walls.rotation_time_step(space, t, std::min(dt, parameters.gas.end_time),
                                                   parameters.gas.rotation_limit);
    if (dt_rot < dt)
      {
        dt      = dt_rot;
        binding = 2;
      }
    // The start's ramp: the first step at most Time/Initial time step, each
    // later one at most 1.2 times the one before.
    if (parameters.gas.initial_dt > 0)
      {
        const double ramp = previous_dt > 0 ? 1.2 * previous_dt : parameters.gas.initial_dt;
        if (ramp < dt)
          {
            dt      = ramp;
            binding = 5;
          }
      }
    // The next time the run must land on: a profile time or the end.
    double land         = parameters.gas.end_time;
    int    land_binding = 4;
    for (const double tp : parameters.gas.profile_times)
      if (tp > t * (1 + 1e-12) && tp < land)
        {
          land         = tp;
          land_binding = 3;
        }
    const double left = land - t;
    if (t + dt > land * (1 - 1e-12))
      {
        dt      = left;
        binding = land_binding;
      }
    else if (left < 12 * dt)
      // Land in equal steps, none longer than the limits allow, rather than
      // with one short step: a step a fraction of the one before is a jump
      // in Δt that BDF2 and the momentum interpolation feel (a settled bed's
      // largest speed rose from 9e-5 to 3e-3 m/s in a last step of a
      // quarter of the others).
      dt = left / std::ceil(left / dt * (1 - 1e-12));
    return dt;
  }

  template <int dim>
  void
  TwoFluidProblem<dim>::stop_run(const std::string &head, const double lo, const double hi,
                                 const double global_hi, const unsigned int where,
                                 const std::string &tail) const
  {
    // "<head> (α_p in [lo, hi], largest in the cell at (x) m); <tail>", the
    // cell named by the rank that holds the largest α_p, thrown on all ranks.
    std::ostringstream what;
    what << head << " (α_p in [" << lo << ", " << global_hi << "]";
    if (hi == global_hi)
      what << ", largest in the cell at (" << space.centroid[where] << ") m";
    what << "); " << tail;
    const unsigned int owner =
        Utilities::MPI::max(hi == global_hi ? Utilities::MPI::this_mpi_process(comm) : 0u, comm);
    AssertThrow(false, ExcMessage(Utilities::MPI::broadcast(comm, what.str(), owner)));
  }

  template <int dim>
  TwoFluidSummary
  TwoFluidProblem<dim>::run(const ParameterHandler *echo)
  {
    return timed_run(comm, pcout, [&](TimerOutput &timer) { return run_steps(timer, echo); });
  }

  template <int dim>
  TwoFluidSummary
  TwoFluidProblem<dim>::run_steps(TimerOutput &timer, const ParameterHandler *echo)
  {
    {
      TimerOutput::Scope scope(timer, "setup");
      setup_system();
    }
    const bool particles = parameters.with_particles;

    CsvMonitor                     monitor;
    const std::vector<std::string> columns = monitor_columns();
    // A restart: the state of the checkpoint in the output directory.
    LoopState loop;
    loop.checkpoint_dir  = parameters.gas.output_directory + "/checkpoint";
    loop.checkpoint_file = loop.checkpoint_dir + "/rank-" +
                           Utilities::int_to_string(Utilities::MPI::this_mpi_process(comm), 4) +
                           ".bin";
    const bool restart = parameters.gas.restart;
    if (restart)
      restore_run(loop);
    open_output(loop, echo, columns, monitor);
    flow = FlowSummary();
    // The speed that says a flow run diverges, and the polar components of
    // the gas velocity before each step (its steadiness).
    loop.reference_speed = reference_wall_speed();
    loop.previous.assign(dim * space.n_owned(), 0.);
    if (parameters.gas.write_vtu && !restart)
      write_output(0.);
    if (restart)
      pcout << "restarted from " << loop.checkpoint_dir << " at step " << loop.step
            << ", t = " << loop.t << " s\n";
    if (!restart)
      std::tie(loop.mp0, loop.mg0) = masses();
    RunSchedule schedule(parameters.gas);
    if (restart)
      schedule.resume(loop.t);
    while (!schedule.finished(loop.t, loop.step))
      {
        const double t       = loop.t; // the step's start, t_n
        int          binding = 0;
        const double dt      = choose_time_step(t, binding);
        AssertThrow(dt > 0 && std::isfinite(dt),
                    ExcMessage("no positive time step at t = " + std::to_string(t) + " s"));
        if (parameters.gas.method == RotationMethod::rotor_stator)
          loop.max_rotation_ratio = std::max(
              loop.max_rotation_ratio, motion.max_abs_omega(t, t + dt) * space.interface_radius() *
                                           dt / space.min_interface_tangential_size());
        if (!particles)
          store_polar_velocity(loop.previous);
        {
          TimerOutput::Scope scope(timer, "rotation + interface rebuild");
          const double theta_n = motion.angle();
          turn_rotor(t + dt);
          update_body_forces(t, theta_n, t + dt);
          update_manufactured_sources(t + dt);
        }
        {
          TimerOutput::Scope scope(timer, "closures");
          evaluate_closures();
          compute_force_gradients();
        }
        {
          TimerOutput::Scope scope(timer, "momentum prediction");
          coriolis_first = loop.step % 2;
          predict(gas, t + dt, dt);
          if (particles)
            predict(solid, t + dt, dt);
          eliminate_drag();
        }
        {
          TimerOutput::Scope scope(timer, "pressure");
          solve_pressure(t + dt, dt);
        }
        if (particles)
          {
            TimerOutput::Scope scope(timer, "volume fraction");
            transport_alpha(t + dt, dt);
          }
        if (particles)
          check_transported_alpha(loop.step, t, dt);
        {
          TimerOutput::Scope scope(timer, "velocity correction");
          correct_velocities();
        }
        if (particles)
          {
            TimerOutput::Scope scope(timer, "agitation q2p");
            advance_agitation(t + dt, dt, loop);
          }
        // After the step: from here on loop.t is t_n+1.
        loop.t            = motion.time();
        previous_dt       = dt;
        previous_rotation = step_rotation;
        ++loop.step;
        loop.dt_sum += dt;
        // Asked once per step: the question restarts the wall-clock interval.
        const bool         report_progress = schedule.progress_due(loop.t, loop.step);
        std::ostringstream progress; // the progress line's tail
        if (!particles)
          monitor_flow(loop, dt, binding, monitor, report_progress, progress);
        else
          monitor_particles(loop, dt, binding, monitor, report_progress, progress);
        for (const double tp : parameters.gas.profile_times)
          if (std::abs(loop.t - tp) <= 1e-9 * std::max(1., tp))
            {
              if (particles)
                write_profile(loop.t);
              else
                write_flow_profile(loop.t);
            }
        if (schedule.interval_due(loop.t, loop.step))
          {
            TimerOutput::Scope scope(timer, "output");
            if (parameters.gas.write_vtu)
              write_output(loop.t);
            write_checkpoint(loop);
          }
        if (report_progress)
          pcout << schedule.progress_line(loop.step, loop.t, dt,
                                          binding == 0   ? "maximum"
                                          : binding == 1 ? "cfl"
                                          : binding == 2 ? "rotation"
                                          : binding == 3 ? "profile"
                                          : binding == 5 ? "ramp"
                                                         : "end")
                << progress.str() << std::endl;
        stop_if_interrupted(loop);
      }
    end_steps = loop.step;
    if (manufactured)
      {
        const ManufacturedErrors e     = manufactured_errors();
        const auto               names = ManufacturedErrors::names();
        pcout << "manufactured solution, errors at t = " << loop.t << " s:";
        for (unsigned int f = 0; f < ManufacturedErrors::n_fields; ++f)
          pcout << "  " << names[f] << " " << e.l1[f] << " (L1) " << e.l2[f] << " (L2)";
        pcout << "\n";
      }
    return finish_run(loop);
  }

  template <int dim>
  void
  TwoFluidProblem<dim>::open_output(const LoopState &loop, const ParameterHandler *echo,
                                    const std::vector<std::string> &columns, CsvMonitor &monitor)
  {
    const bool         restart        = parameters.gas.restart;
    const std::string &checkpoint_dir = loop.checkpoint_dir;
    // Anything in the way of the checkpoints is found before the folder
    // is touched, not at the first output instant.
    std::vector<std::string> subdirectories;
    if (parameters.gas.checkpoint)
      subdirectories.push_back("checkpoint");
    open_run_directory(comm, parameters.gas.output_directory, echo, columns, monitor,
                       restart ? double(loop.step) : -1., subdirectories);
    if (restart)
      on_root_collectively(
          comm, [&]() { pvd.resume(parameters.gas.output_directory + "/solution.pvd", loop.t); });
    if (parameters.with_particles)
      pcout << "Gyre two-fluid (" << name_of(parameters.gas.method) << "), " << dim
            << "D: " << space.n_global() << " cells, " << Utilities::MPI::n_mpi_processes(comm)
            << " rank(s)\n";
    else
      pcout << "Gyre incompressible flow (" << name_of(parameters.gas.method) << "), " << dim
            << "D: " << mesh.stator.n_global_active_cells() << " stator + "
            << mesh.rotor.n_global_active_cells() << " rotor cells, "
            << Utilities::MPI::n_mpi_processes(comm) << " rank(s)\n";
    if (!restart && parameters.gas.checkpoint)
      {
        std::string replaced;
        if (Utilities::MPI::this_mpi_process(comm) == 0)
          {
            std::ifstream info(checkpoint_dir + "/info");
            std::string   word, value, what;
            while (info >> word >> value && (word == "step" || word == "time"))
              what += (what.empty() ? "" : ", ") +
                      (word == "time" ? "t = " + value + " s" : word + " " + value);
            if (info.is_open())
              replaced = what.empty() ? checkpoint_dir : checkpoint_dir + " (" + what + ")";
          }
        if (!replaced.empty())
          pcout << "note: a fresh run (no --restart): its first output instant replaces the "
                   "checkpoint in "
                << replaced << "\n";
      }
  }

  template <int dim>
  double
  TwoFluidProblem<dim>::reference_wall_speed() const
  {
    // The largest wall speed of the run: ω r with the fastest angular
    // velocity, plus a wall's own translation.
    double reference_speed = 0;
    double omega_max       = std::abs(motion.max_abs_omega(0, parameters.gas.end_time));
    for (const auto &[id, w] : parameters.gas.wall_angular_velocities)
      omega_max = std::max(omega_max, std::abs(w));
    for (const FvFace<dim> &face : space.boundary_faces)
      {
        double translation = 0;
        if (const auto it = parameters.gas.wall_velocities.find(face.boundary_id);
            it != parameters.gas.wall_velocities.end())
          for (const double v : it->second)
            translation += v * v;
        reference_speed =
            std::max(reference_speed, omega_max * space.axis().radius(face.centroid) +
                                          std::sqrt(translation));
      }
    return Utilities::MPI::max(reference_speed, comm);
  }

  template <int dim>
  std::pair<double, double>
  TwoFluidProblem<dim>::masses() const
  {
    double mp = 0, mg = 0;
    for (unsigned int i = 0; i < space.n_owned(); ++i)
      {
        mp += space.volume[i] * alpha_p.local_element(i);
        mg += space.volume[i] * (1 - alpha_p.local_element(i));
      }
    return std::make_pair(Utilities::MPI::sum(mp, comm) * density[solid],
                          Utilities::MPI::sum(mg, comm) * density[gas]);
  }

  template <int dim>
  void
  TwoFluidProblem<dim>::turn_rotor(const double t)
  {
    const double theta_old = motion.angle();
    const double theta     = motion.advance_to(t);
    if (parameters.gas.method == RotationMethod::rotor_stator)
      {
        // The pressure is not carried by the turning cells, as the
        // transported fields are: it is the field at the points where the
        // cells now are. Carried, a hydrostatic p turned with the rotor, and
        // a mixture at rest under gravity in a turning rotor moved at 2 % of
        // its wall speed. p at a rotor cell's new centroid, to first order
        // from the gradient before the turn (exact for a linear p).
        const bool turning = theta != theta_old;
        if (turning)
          operators.compute_gradients(pressure, false);
        space.set_rotor_angle(theta);
        step_rotation = theta - theta_old;
        if (turning)
          {
            // (The gradients are still those of the mesh before the turn.)
            const std::vector<Tensor<1, dim>> &before = operators.gradients();
            for (unsigned int i = 0; i < space.n_owned(); ++i)
              if (space.on_rotor[i])
                {
                  const Point<dim> &x = space.centroid[i];
                  pressure.local_element(i) +=
                      before[i] * (x - space.axis().rotate_point(x, -step_rotation));
                }
            pressure.update_ghost_values();
          }
        refresh_moved_fluxes();
      }
  }

  template <int dim>
  void
  TwoFluidProblem<dim>::check_transported_alpha(const unsigned int step, const double t,
                                                const double dt) const
  {
    // α_p must be in [0, α_max) before the closures see it again.
    double       lo = 1e300, hi = -1e300;
    unsigned int where = 0;
    for (unsigned int i = 0; i < space.n_owned(); ++i)
      {
        const double a = alpha_p.local_element(i);
        if (!(a <= hi))
          where = i;
        hi = std::isfinite(a) ? std::max(hi, a) : std::numeric_limits<double>::infinity();
        lo = std::min(lo, a);
      }
    const double global_hi = Utilities::MPI::max(hi, comm);
    lo                     = Utilities::MPI::min(lo, comm);
    if (!(global_hi < parameters.particles.alpha_max) || lo < -1e-10)
      {
        std::ostringstream head;
        head << "the particle volume fraction left [0, α_max) in step " << step + 1
             << ", from t = " << t << " s with Δt = " << dt << " s";
        stop_run(head.str(), lo, hi, global_hi, where,
                 "lower 'Maximum time step' or the CFL number. The last good output is in " +
                     parameters.gas.output_directory + checkpoint_note());
      }
  }

  template <int dim>
  void
  TwoFluidProblem<dim>::advance_agitation(const double t, const double dt, LoopState &loop)
  {
    FaceFluxes rel;
    relative_fluxes(solid, t, rel);
    ParticleState<dim> state;
    state.alpha            = &alpha_p;
    state.velocity         = &velocity[solid];
    state.flux             = &rel;
    state.inverse_tau_drag = &inverse_tau;
    state.time             = t;
    if (manufactured)
      state.source = &manufactured_agitation_source;
    // The Johnson–Jackson walls at the corrected U_p^{n+1}.
    std::vector<ParticleWallFace> wall_faces;
    if (parameters.particles.johnson_jackson_wall)
      {
        const auto gradient = two_fluid_internal::component_gradients(
            space, operators, [&](const unsigned int d, const unsigned int i) {
              return velocity[solid][d].local_element(i);
            });
        for (const FvFace<dim> &face : space.boundary_faces)
          {
            const FlowBoundary type = boundary_type(face.boundary_id);
            if (type != FlowBoundary::wall && type != FlowBoundary::moving_wall)
              continue;
            const unsigned int i = face.cell[0];
            wall_faces.push_back(particle_wall_face<dim>(face, space.centroid[i], velocity[solid],
                                                    gradient,
                                                    walls.wall_velocity(face, t, face.centroid),
                                                    particle_viscosity[i], friction_pressure[i])
                                     .face);
          }
        state.walls = &wall_faces;
      }
    const auto report =
        temperature.advance(state, dt, previous_dt, q2p, q2p_old, parameters.gas.solver_tolerance);
    loop.agitation_iterations += report.picard_iterations;
    loop.agitation_linear += report.linear_iterations;
    if (!report.converged && loop.agitation_capped++ == 0)
      pcout << "warning: the q2p iterations stopped at their cap of 50 before the tolerance "
               "(Particles/Agitation iteration tolerance) at t = "
            << t << " s; the step goes on with the last iterate (such steps are counted at the "
               "end)\n";
  }

  template <int dim>
  void
  TwoFluidProblem<dim>::stop_if_interrupted(LoopState &loop)
  {
    if (const int signal = interrupt_signal(comm); signal != 0)
      {
        if (last_checkpoint_step != int(loop.step))
          write_checkpoint(loop);
        AssertThrow(false,
                    ExcMessage("stopped by " + signal_name(signal) + " after step " +
                               std::to_string(loop.step) + ", t = " + std::to_string(loop.t) +
                               " s: " +
                               (parameters.gas.checkpoint
                                    ? "its checkpoint is in " + loop.checkpoint_dir +
                                          " (gyre --restart goes on from it)"
                                    : std::string("no checkpoint (Output/Checkpoint = false)"))));
      }
  }

  template <int dim>
  TwoFluidSummary
  TwoFluidProblem<dim>::finish_run(LoopState &loop)
  {
    TwoFluidSummary   &summary = loop.summary;
    const unsigned int step    = loop.step;
    summary.n_steps            = step;
    summary.time               = loop.t;
    if (!parameters.with_particles)
      {
        flow.n_steps            = step;
        flow.time               = loop.t;
        flow.mean_dt            = step ? loop.dt_sum / step : 0;
        flow.n_cells            = space.n_global();
        flow.max_rotation_ratio = loop.max_rotation_ratio;
        flow.amg_builds         = pressure_amg.builds();
        pcout << "pressure: " << std::setprecision(3)
              << (step ? double(pressure_iterations) / step : 0.) << " CG iterations per step, "
              << pressure_amg.builds() << " AMG builds; momentum: "
              << (step ? double(momentum_iterations[gas]) / (dim * step) : 0.)
              << std::setprecision(6) << " GMRES iterations per component and step\n";
        for (const auto &[id, torque] : flow.torque)
          {
            pcout << "torque on boundary " << id << ": " << torque << " N m"
                  << (dim == 2 ? "/m" : "");
            if (flow.exact_torque > 0)
              pcout << " (exact " << flow.exact_torque << ", relative error "
                    << std::abs(std::abs(torque) - flow.exact_torque) / flow.exact_torque << ")";
            pcout << "\n";
          }
        return summary;
      }
    const unsigned long agitation_iterations = loop.agitation_iterations;
    pcout << "q2p: " << std::setprecision(3) << (step ? double(agitation_iterations) / step : 0.)
          << " Newton iterations per step, "
          << (agitation_iterations ? double(loop.agitation_linear) / agitation_iterations : 0.)
          << std::setprecision(6) << " BiCGStab iterations per Newton iteration";
    if (loop.agitation_capped > 0)
      pcout << "; " << loop.agitation_capped
            << " step(s) of this run stopped at the cap of 50 before the tolerance";
    pcout << "\n";
    pcout << "alpha_p: " << std::setprecision(3) << (step ? double(alpha_iterations) / step : 0.)
          << std::setprecision(6) << " Newton iterations per step";
    if (parameters.alpha_bdf2)
      pcout << ", " << alpha_first_order_steps << " step(s) by backward Euler instead of BDF2";
    pcout << "\n";
    pcout << "momentum: " << std::setprecision(3)
          << (step ? double(momentum_iterations[gas]) / (dim * step) : 0.) << " (gas), "
          << (step ? double(momentum_iterations[solid]) / (dim * step) : 0.) << std::setprecision(6)
          << " (particles) GMRES iterations per component and step\n";
    pcout << "pressure: " << std::setprecision(3)
          << (step ? double(pressure_iterations) / step : 0.) << " CG iterations per step, "
          << pressure_amg.builds() << " AMG builds; ILU builds: " << momentum_ilu[gas].builds()
          << " (gas momentum), ";
    if (!parameters.particle_momentum_amg)
      pcout << momentum_ilu[solid].builds() << " (particle momentum), ";
    pcout << alpha_ilu.builds() << " (alpha_p), " << temperature.preconditioner_builds() << " (q2p)";
    if (parameters.particle_momentum_amg)
      pcout << "; particle momentum: " << particle_momentum_amg.builds() << " AMG builds";
    pcout << std::setprecision(6) << '\n';
    pcout << "particle mass change " << summary.particle_mass_change << ", gas mass change "
          << summary.gas_mass_change << " (relative)\n";
    return summary;
  }

  // The members defined here, for each dimension (two_fluid.cc instantiates
  // the class itself).
#define GYRE_INSTANTIATE(DIM)                                                                        \
  template double TwoFluidProblem<DIM>::choose_time_step(double, int &) const;                       \
  template void   TwoFluidProblem<DIM>::stop_run(const std::string &, double, double, double,        \
                                                 unsigned int, const std::string &) const;           \
  template TwoFluidSummary TwoFluidProblem<DIM>::run(const ParameterHandler *);                      \
  template TwoFluidSummary TwoFluidProblem<DIM>::run_steps(TimerOutput &,                            \
                                                           const ParameterHandler *);                \
  template void   TwoFluidProblem<DIM>::open_output(const LoopState &, const ParameterHandler *,     \
                                                    const std::vector<std::string> &, CsvMonitor &); \
  template double TwoFluidProblem<DIM>::reference_wall_speed() const;                                \
  template std::pair<double, double> TwoFluidProblem<DIM>::masses() const;                           \
  template void                      TwoFluidProblem<DIM>::turn_rotor(double);                       \
  template void TwoFluidProblem<DIM>::check_transported_alpha(unsigned int, double, double) const;   \
  template void TwoFluidProblem<DIM>::advance_agitation(double, double, LoopState &);                \
  template void TwoFluidProblem<DIM>::stop_if_interrupted(LoopState &);                              \
  template TwoFluidSummary TwoFluidProblem<DIM>::finish_run(LoopState &);

  GYRE_INSTANTIATE(2)
  GYRE_INSTANTIATE(3)
#undef GYRE_INSTANTIATE
} // namespace gyre
