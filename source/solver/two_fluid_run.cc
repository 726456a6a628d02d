// TwoFluidProblem: the time loop, the time step and stopping a run (the
// files and their instantiation: two_fluid.cc).

#include <deal.II/base/timer.h>
#include <deal.II/base/utilities.h>

#include <gyre/base/csv_monitor.h>
#include <gyre/base/interruption.h>
#include <gyre/base/run_directory.h>
#include <gyre/base/timed_run.h>
#include <gyre/solver/run_schedule.h>
#include <gyre/solver/two_fluid.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <tuple>

namespace gyre
{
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
    const double a = gravity.norm() * std::max(0., 1. - density[gas] / density[solid]);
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

    CsvMonitor               monitor;
    std::vector<std::string> columns = {
        "step",          "time",        "dt",      "binding", "particle_mass", "gas_mass",
        "min_alpha_p",   "max_alpha_p", "max_q2p", "max_u_g", "max_u_p",       "max_u_p_packed",
        "max_u_g_packed"};
    if (!particles)
      {
        columns = {"step",      "time", "dt", "binding", "max_divergence", "interface_net_flux",
                   "steadiness"};
        for (const auto &[id, type] : parameters.gas.boundaries)
          if (type == FlowBoundary::wall || type == FlowBoundary::moving_wall)
            columns.push_back("torque_" + std::to_string(id));
        if (parameters.gas.exact_solution == "couette")
          columns.push_back("u_theta_error");
      }
    // A restart: the state of the checkpoint in the output directory.
    TwoFluidSummary   summary;
    double            t = 0, mp0 = 0, mg0 = 0, max_rotation_ratio = 0, dt_sum = 0;
    unsigned int      step                 = 0;
    unsigned long     agitation_iterations = 0, agitation_linear = 0;
    const std::string checkpoint_dir = parameters.gas.output_directory + "/checkpoint";
    const std::string checkpoint_file =
        checkpoint_dir + "/rank-" +
        Utilities::int_to_string(Utilities::MPI::this_mpi_process(comm), 4) + ".bin";
    auto loop_state = [&](CheckpointArchive &archive) {
      checkpoint_state(archive);
      archive.io("time", t);
      archive.io("step", step);
      archive.io("initial_particle_mass", mp0);
      archive.io("initial_gas_mass", mg0);
      archive.io("max_rotation_ratio", max_rotation_ratio);
      archive.io("dt_sum", dt_sum);
      archive.io("agitation_iterations", agitation_iterations);
      archive.io("agitation_linear", agitation_linear);
      archive.io("particle_mass_change", summary.particle_mass_change);
      archive.io("gas_mass_change", summary.gas_mass_change);
      archive.io("min_alpha", summary.min_alpha);
      archive.io("max_alpha", summary.max_alpha);
    };
    const bool restart = parameters.gas.restart;
    if (restart)
      {
        // Restoring exchanges ghost values: every rank must have found its
        // file whole before any rank starts.
        CheckpointArchive archive;
        on_all_ranks_collectively(comm, [&]() {
          archive.read(checkpoint_file);
          check_checkpoint(archive);
        });
        on_all_ranks_collectively(comm, [&]() { loop_state(archive); });
        last_checkpoint_step = step;
        last_checkpoint_time = t;
        // Every rank's file must be of the same step.
        AssertThrow(Utilities::MPI::min(step, comm) == Utilities::MPI::max(step, comm),
                    ExcMessage("the checkpoint files in " + checkpoint_dir +
                               " are of different steps (a run stopped while writing them?)"));
        std::ostringstream when;
        when << "t = " << t << " s; Time/End time = " << parameters.gas.end_time << " s";
        AssertThrow(
            !RunSchedule(parameters.gas).finished(t, step),
            ExcMessage("Output/Restart: the checkpoint in " + checkpoint_dir + " is of step " +
                       std::to_string(step) + ", " + when.str() +
                       (parameters.gas.max_steps > 0
                            ? " or Time/Maximum steps = " + std::to_string(parameters.gas.max_steps)
                            : std::string()) +
                       " leaves nothing to run: set a later End time"));
      }
    // Anything in the way of the checkpoints is found before the folder
    // is touched, not at the first output instant.
    std::vector<std::string> subdirectories;
    if (parameters.gas.checkpoint)
      subdirectories.push_back("checkpoint");
    open_run_directory(comm, parameters.gas.output_directory, echo, columns, monitor,
                       restart ? double(step) : -1., subdirectories);
    if (restart)
      on_root_collectively(
          comm, [&]() { pvd.resume(parameters.gas.output_directory + "/solution.pvd", t); });
    if (particles)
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
    flow = FlowSummary();
    // The speed that says a flow run diverges, and the polar components of
    // the gas velocity before each step (its steadiness).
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
            std::max(reference_speed, omega_max * std::hypot(face.centroid[0], face.centroid[1]) +
                                          std::sqrt(translation));
      }
    reference_speed = Utilities::MPI::max(reference_speed, comm);
    std::vector<double> previous(dim * space.n_owned());
    if (parameters.gas.write_vtu && !restart)
      write_output(0.);
    if (restart)
      pcout << "restarted from " << checkpoint_dir << " at step " << step << ", t = " << t
            << " s\n";
    // A checkpoint with every VTU output: each rank writes its file, then
    // rank 0 the info file that names the step. The preconditioners are
    // rebuilt at the next step, as a run restarted from here does.
    auto write_checkpoint = [&]() {
      if (!parameters.gas.checkpoint)
        return;
      on_root_collectively(comm, [&]() { std::filesystem::create_directories(checkpoint_dir); });
      on_all_ranks_collectively(comm, [&]() {
        CheckpointArchive archive;
        loop_state(archive);
        archive.write(checkpoint_file);
      });
      on_root_collectively(comm, [&]() {
        std::ofstream info(checkpoint_dir + "/info.new");
        info << std::setprecision(17) << "step " << step << "\ntime " << t << "\nranks "
             << Utilities::MPI::n_mpi_processes(comm) << "\ncells " << space.n_global()
             << "\n(gyre --restart case.prm goes on from here)\n";
        info.close();
        if (!info || std::rename((checkpoint_dir + "/info.new").c_str(),
                                 (checkpoint_dir + "/info").c_str()) != 0)
          throw std::runtime_error("cannot write " + checkpoint_dir + "/info");
      });
      reset_preconditioners();
      last_checkpoint_step = step;
      last_checkpoint_time = t;
    };

    auto masses = [&]() {
      double mp = 0, mg = 0;
      for (unsigned int i = 0; i < space.n_owned(); ++i)
        {
          mp += space.volume[i] * alpha_p.local_element(i);
          mg += space.volume[i] * (1 - alpha_p.local_element(i));
        }
      return std::make_pair(Utilities::MPI::sum(mp, comm) * density[solid],
                            Utilities::MPI::sum(mg, comm) * density[gas]);
    };
    if (!restart)
      std::tie(mp0, mg0) = masses();
    RunSchedule schedule(parameters.gas);
    if (restart)
      schedule.resume(t);
    while (!schedule.finished(t, step))
      {
        int          binding = 0;
        const double dt      = choose_time_step(t, binding);
        AssertThrow(dt > 0 && std::isfinite(dt),
                    ExcMessage("no positive time step at t = " + std::to_string(t) + " s"));
        if (parameters.gas.method == RotationMethod::rotor_stator)
          max_rotation_ratio = std::max(max_rotation_ratio,
                                        motion.max_abs_omega(t, t + dt) * space.interface_radius() *
                                            dt / space.min_interface_tangential_size());
        if (!particles)
          for (unsigned int i = 0; i < space.n_owned(); ++i)
            {
              const Point<dim> &x           = space.centroid[i];
              const double      r           = std::max(std::hypot(x[0], x[1]), 1e-300);
              const double      ux          = velocity[gas][0].local_element(i),
                           uy               = velocity[gas][1].local_element(i);
              previous[i]                   = (x[0] * ux + x[1] * uy) / r;
              previous[space.n_owned() + i] = (-x[1] * ux + x[0] * uy) / r;
              for (unsigned int d = 2; d < dim; ++d)
                previous[d * space.n_owned() + i] = velocity[gas][d].local_element(i);
            }
        {
          TimerOutput::Scope scope(timer, "rotation + interface rebuild");
          const double       theta_old = motion.angle();
          const double       theta     = motion.advance_to(t + dt);
          if (parameters.gas.method == RotationMethod::rotor_stator)
            {
              space.set_rotor_angle(theta);
              step_rotation = theta - theta_old;
              refresh_moved_fluxes();
            }
        }
        {
          TimerOutput::Scope scope(timer, "closures");
          evaluate_closures();
          compute_force_gradients();
        }
        {
          TimerOutput::Scope scope(timer, "momentum prediction");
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
        // α_p must be in [0, α_max) before the closures see it again.
        if (particles)
          {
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
                stop_run(
                    head.str(), lo, hi, global_hi, where,
                    "lower 'Maximum time step' or the CFL number. The last good output is in " +
                        parameters.gas.output_directory + checkpoint_note());
              }
          }
        {
          TimerOutput::Scope scope(timer, "velocity correction");
          correct_velocities();
        }
        if (particles)
          {
            TimerOutput::Scope scope(timer, "agitation q2p");
            FaceFluxes         rel;
            relative_fluxes(solid, t + dt, rel);
            ParticleState<dim> state;
            state.alpha            = &alpha_p;
            state.velocity         = &velocity[solid];
            state.flux             = &rel;
            state.inverse_tau_drag = &inverse_tau;
            state.time             = t + dt;
            const auto report      = temperature.advance(state, dt, previous_dt, q2p, q2p_old,
                                                         parameters.gas.solver_tolerance);
            agitation_iterations += report.picard_iterations;
            agitation_linear += report.linear_iterations;
          }
        t                 = motion.time();
        previous_dt       = dt;
        previous_rotation = step_rotation;
        ++step;
        dt_sum += dt;
        // Asked once per step: the question restarts the wall-clock interval.
        const bool         report_progress = schedule.progress_due(t, step);
        std::ostringstream progress; // the progress line's tail
        if (!particles)
          {
            measure_flow(t, dt, previous);
            check_flow(step, t, reference_speed);
            summary.dt_history.push_back({{t, dt, double(binding)}});
            std::vector<double> row = {double(step),
                                       t,
                                       dt,
                                       double(binding),
                                       flow.max_divergence,
                                       flow.interface_net_flux,
                                       flow.steadiness};
            for (const auto &[id, torque] : flow.torque)
              row.push_back(torque);
            if (parameters.gas.exact_solution == "couette")
              row.push_back(flow.u_theta_error);
            monitor.row(row);
            if (report_progress)
              {
                progress << std::setprecision(3) << "  div " << flow.max_divergence << "  steady "
                         << flow.steadiness;
                if (flow.u_theta_error >= 0)
                  progress << "  u_theta error " << flow.u_theta_error;
              }
          }
        else
          {
            // Monitor; stop on a field that is not finite or an α_p out of
            // [0, α_max).
            const auto [mp, mg] = masses();
            double lo = 1e300, hi = -1e300, qmax = 0, qmin = 1e300, umax[2] = {0, 0},
                   upacked[2]   = {0, 0};
            unsigned int where  = 0;
            bool         finite = true;
            for (unsigned int i = 0; i < space.n_owned(); ++i)
              {
                const double a = alpha_p.local_element(i);
                if (a > hi)
                  where = i;
                lo   = std::min(lo, a);
                hi   = std::max(hi, a);
                qmax = std::max(qmax, q2p.local_element(i));
                qmin = std::min(qmin, q2p.local_element(i));
                for (unsigned int k = 0; k < 2; ++k)
                  {
                    double u2 = 0;
                    for (unsigned int d = 0; d < dim; ++d)
                      u2 += std::pow(velocity[k][d].local_element(i), 2);
                    finite &= std::isfinite(u2);
                    umax[k] = std::max(umax[k], std::sqrt(u2));
                    if (a >= parameters.particles.alpha_min)
                      upacked[k] = std::max(upacked[k], std::sqrt(u2));
                  }
                finite &= std::isfinite(a) && std::isfinite(q2p.local_element(i)) &&
                          std::isfinite(pressure.local_element(i));
              }
            const double global_hi = Utilities::MPI::max(hi, comm);
            lo                     = Utilities::MPI::min(lo, comm);
            qmax                   = Utilities::MPI::max(qmax, comm);
            qmin                   = Utilities::MPI::min(qmin, comm);
            umax[0]                = Utilities::MPI::max(umax[0], comm);
            umax[1]                = Utilities::MPI::max(umax[1], comm);
            upacked[0]             = Utilities::MPI::max(upacked[0], comm);
            upacked[1]             = Utilities::MPI::max(upacked[1], comm);
            finite                 = !Utilities::MPI::logical_or(!finite, comm);
            summary.particle_mass_change =
                std::max(summary.particle_mass_change, std::abs(mp - mp0) / mp0);
            summary.gas_mass_change = std::max(summary.gas_mass_change, std::abs(mg - mg0) / mg0);
            summary.min_alpha       = std::min(summary.min_alpha, lo);
            summary.max_alpha       = std::max(summary.max_alpha, global_hi);
            summary.dt_history.push_back({{t, dt, double(binding)}});
            monitor.row({double(step), t, dt, double(binding), mp, mg, lo, global_hi, qmax, umax[0],
                         umax[1], upacked[1], upacked[0]});
            if (!finite || global_hi >= parameters.particles.alpha_max || lo < -1e-10)
              {
                std::ostringstream head;
                head << (finite ? "the particle volume fraction left [0, α_max)"
                                : "a field is not finite")
                     << " at step " << step << ", t = " << t << " s";
                stop_run(head.str(), lo, hi, global_hi, where,
                         "the last good output is in " + parameters.gas.output_directory +
                             checkpoint_note());
              }
            {
              // A runaway (of q2p in nearly empty cells, say) is stopped
              // where it shows, with the phase and the speeds.
              double g2 = 0;
              for (unsigned int d = 0; d < dim; ++d)
                g2 += parameters.gravity[d] * parameters.gravity[d];
              // The speeds the run is given: the rotor's and the walls'
              // (ω R, translations), the fall across the domain √(|g| L),
              // the initial agitation √q2p(0).
              double scale = std::max({std::abs(motion.omega(t)) * mesh_parameters.outer_radius,
                                       std::sqrt(std::sqrt(g2) * domain_size),
                                       std::sqrt(1.5 * parameters.particles.initial_temperature)});
              for (const auto &[id, w] : parameters.gas.wall_angular_velocities)
                scale = std::max(scale, std::abs(w) * mesh_parameters.outer_radius);
              for (const auto &[id, v] : parameters.gas.wall_velocities)
                {
                  double v2 = 0;
                  for (const double c : v)
                    v2 += c * c;
                  scale = std::max(scale, std::sqrt(v2));
                }
              const double agitation = std::sqrt(std::max(qmax, 0.));
              const double worst     = std::max({umax[0], umax[1], agitation});
              if (scale > 0 && worst > parameters.diverging_speed_factor * scale)
                {
                  std::ostringstream what;
                  what << "the two-fluid run diverges at step " << step << ", t = " << t << " s: "
                       << (worst == umax[1]   ? "|U_p|"
                           : worst == umax[0] ? "|U_g|"
                                              : "√q2p")
                       << " = " << worst << " m/s, over " << parameters.diverging_speed_factor
                       << " times the run's speed scale " << scale << " m/s (largest |U_g| "
                       << umax[0] << ", |U_p| " << umax[1] << ", √q2p " << agitation
                       << " m/s; Two-fluid/Diverging speed factor); "
                       << "the last good output is in " << parameters.gas.output_directory
                       << checkpoint_note();
                  AssertThrow(false, ExcMessage(what.str()));
                }
            }
            summary.max_speed            = std::max(umax[0], umax[1]);
            summary.max_packed_speed     = upacked[1];
            summary.max_packed_gas_speed = upacked[0];
            summary.max_q2p              = qmax;
            summary.min_q2p              = qmin;
            if (report_progress)
              progress << std::setprecision(4) << "  alpha_p [" << lo << ", " << global_hi
                       << "]  max q2p " << qmax << "  max |U_p| " << umax[1];
          }
        for (const double tp : parameters.gas.profile_times)
          if (std::abs(t - tp) <= 1e-9 * std::max(1., tp))
            {
              if (particles)
                write_profile(t);
              else
                write_flow_profile(t);
            }
        if (schedule.interval_due(t, step))
          {
            TimerOutput::Scope scope(timer, "output");
            if (parameters.gas.write_vtu)
              write_output(t);
            write_checkpoint();
          }
        if (report_progress)
          pcout << schedule.progress_line(step, t, dt,
                                          binding == 0   ? "maximum"
                                          : binding == 1 ? "cfl"
                                          : binding == 2 ? "rotation"
                                          : binding == 3 ? "profile"
                                                         : "end")
                << progress.str() << std::endl;
        if (const int signal = interrupt_signal(comm); signal != 0)
          {
            if (last_checkpoint_step != int(step))
              write_checkpoint();
            AssertThrow(
                false,
                ExcMessage("stopped by " + signal_name(signal) + " after step " +
                           std::to_string(step) + ", t = " + std::to_string(t) + " s: " +
                           (parameters.gas.checkpoint
                                ? "its checkpoint is in " + checkpoint_dir +
                                      " (gyre --restart goes on from it)"
                                : std::string("no checkpoint (Output/Checkpoint = false)"))));
          }
      }
    summary.n_steps = step;
    summary.time    = t;
    if (!particles)
      {
        flow.n_steps            = step;
        flow.time               = t;
        flow.mean_dt            = step ? dt_sum / step : 0;
        flow.n_cells            = space.n_global();
        flow.max_rotation_ratio = max_rotation_ratio;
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
    pcout << "q2p: " << std::setprecision(3) << (step ? double(agitation_iterations) / step : 0.)
          << " Newton iterations per step, "
          << (agitation_iterations ? double(agitation_linear) / agitation_iterations : 0.)
          << std::setprecision(6) << " BiCGStab iterations per Newton iteration\n";
    pcout << "alpha_p: " << std::setprecision(3) << (step ? double(alpha_iterations) / step : 0.)
          << std::setprecision(6) << " Newton iterations per step\n";
    pcout << "momentum: " << std::setprecision(3)
          << (step ? double(momentum_iterations[gas]) / (dim * step) : 0.) << " (gas), "
          << (step ? double(momentum_iterations[solid]) / (dim * step) : 0.) << std::setprecision(6)
          << " (particles) GMRES iterations per component and step\n";
    pcout << "pressure: " << std::setprecision(3)
          << (step ? double(pressure_iterations) / step : 0.) << " CG iterations per step, "
          << pressure_amg.builds() << " AMG builds; ILU builds: " << momentum_ilu[gas].builds()
          << " (gas momentum), " << momentum_ilu[solid].builds() << " (particle momentum), "
          << alpha_ilu.builds() << " (alpha_p), " << temperature.preconditioner_builds() << " (q2p)"
          << std::setprecision(6) << '\n';
    pcout << "particle mass change " << summary.particle_mass_change << ", gas mass change "
          << summary.gas_mass_change << " (relative)\n";
    return summary;
  }

  // The members defined here, for each dimension (two_fluid.cc instantiates
  // the class itself).
  template double
  TwoFluidProblem<2>::choose_time_step(double, int &) const;
  template void
  TwoFluidProblem<2>::stop_run(const std::string &, double, double, double, unsigned int,
                               const std::string &) const;
  template TwoFluidSummary
  TwoFluidProblem<2>::run(const ParameterHandler *);
  template TwoFluidSummary
  TwoFluidProblem<2>::run_steps(TimerOutput &, const ParameterHandler *);
  template double
  TwoFluidProblem<3>::choose_time_step(double, int &) const;
  template void
  TwoFluidProblem<3>::stop_run(const std::string &, double, double, double, unsigned int,
                               const std::string &) const;
  template TwoFluidSummary
  TwoFluidProblem<3>::run(const ParameterHandler *);
  template TwoFluidSummary
  TwoFluidProblem<3>::run_steps(TimerOutput &, const ParameterHandler *);
} // namespace gyre
