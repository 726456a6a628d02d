#include <deal.II/base/timer.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_solver.h>
#include <deal.II/lac/trilinos_vector.h>
#include <deal.II/numerics/data_out.h>

#include <gyre/base/composite_output.h>
#include <gyre/base/csv_monitor.h>
#include <gyre/base/interruption.h>
#include <gyre/base/run_directory.h>
#include <gyre/base/timed_run.h>
#include <gyre/solver/passive_scalar.h>
#include <gyre/solver/run_schedule.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <memory>
#include <sstream>

namespace gyre
{
  namespace
  {
    Point<3>
    parse_point(const std::string &text)
    {
      const auto v = Utilities::string_to_double(Utilities::split_string_list(text, ','));
      Point<3>   p;
      for (unsigned int d = 0; d < std::min<std::size_t>(3, v.size()); ++d)
        p[d] = v[d];
      return p;
    }


  } // namespace

  void
  PassiveScalarParameters::declare(ParameterHandler &prm)
  {
    prm.enter_subsection("Scalar transport");
    prm.declare_entry("Fluid angular velocity",
                      "1",
                      Patterns::Double(),
                      "Ω of the prescribed velocity u = Ω e_z × (x − c) [rad/s].");
    prm.declare_entry("Rotation centre",
                      "0, 0",
                      Patterns::List(Patterns::Double(), 2, 3),
                      "c of the prescribed velocity [m]; off the axis the flow "
                      "crosses the interface and the outer boundary.");
    prm.declare_entry("Initial condition",
                      "blob",
                      Patterns::Selection("blob|uniform"),
                      "blob: exp(−|x − x_b|²/(2σ²)) (in 3D σ applies in the "
                      "plane and the blob is a column along z); uniform: the "
                      "constant 'Uniform value'.");
    prm.declare_entry("Blob centre",
                      "0.1, 0",
                      Patterns::List(Patterns::Double(), 2, 3),
                      "x_b [m].");
    prm.declare_entry("Blob width", "0.02", Patterns::Double(0), "σ [m].");
    prm.declare_entry("Uniform value", "1", Patterns::Double(), "Value of the uniform field.");
    prm.declare_entry("Diffusivity",
                      "0",
                      Patterns::Double(0),
                      "κ [m²/s]. With κ = 0 and the blob the run reports its error "
                      "against the exact rotated blob.");
    prm.declare_entry("Reconstruction",
                      "solu",
                      Patterns::Selection("first-order|solu|solu-limited"),
                      "Face values: cell value; second-order linear upwind "
                      "(SOLU) from least-squares gradients; SOLU with the "
                      "Barth–Jespersen limiter.");
    prm.declare_entry("Inflow value",
                      "0",
                      Patterns::Double(),
                      "Value carried in where the flow enters through a boundary.");
    prm.leave_subsection();
  }

  void
  PassiveScalarParameters::parse(ParameterHandler &prm)
  {
    RunParameters::parse(prm);
    prm.enter_subsection("Scalar transport");
    fluid_omega       = prm.get_double("Fluid angular velocity");
    rotation_centre   = parse_point(prm.get("Rotation centre"));
    initial_condition = prm.get("Initial condition");
    blob_centre       = parse_point(prm.get("Blob centre"));
    blob_width        = prm.get_double("Blob width");
    uniform_value     = prm.get_double("Uniform value");
    diffusivity       = prm.get_double("Diffusivity");
    reconstruction    = prm.get("Reconstruction");
    inflow_value      = prm.get_double("Inflow value");
    prm.leave_subsection();
    AssertThrow(blob_width > 0, ExcMessage("'Blob width' must be positive"));
  }

  template <int dim>
  PassiveScalarProblem<dim>::PassiveScalarProblem(const MeshParameters          &mp,
                                                  const PassiveScalarParameters &p,
                                                  const MPI_Comm                 comm)
    : mesh_parameters(mp)
    , parameters(p)
    , comm(comm)
    , pcout(std::cout, Utilities::MPI::this_mpi_process(comm) == 0)
    , mesh(comm)
    , space(mesh, comm)
    , operators(space)
    , motion(p.rotor_omega)
  {
    reconstruction = reconstruction_from_name(p.reconstruction);
    AssertThrow(p.initial_dt == 0,
                ExcMessage("'Initial time step' in subsection Time is for the two-fluid and "
                           "gas cases; the passive scalar takes its steps without a ramp"));
  }

  template <int dim>
  double
  PassiveScalarProblem<dim>::initial_value(const Point<dim> &x) const
  {
    if (parameters.initial_condition == "uniform")
      return parameters.uniform_value;
    double r2 = 0;
    for (unsigned int d = 0; d < 2; ++d)
      r2 += (x[d] - parameters.blob_centre[d]) * (x[d] - parameters.blob_centre[d]);
    return std::exp(-r2 / (2. * parameters.blob_width * parameters.blob_width));
  }

  template <int dim>
  double
  PassiveScalarProblem<dim>::exact_solution(const Point<dim> &x, const double t) const
  {
    // Carry x back along the rotation about the axis direction through c
    // by −Ω t.
    Tensor<1, dim> c;
    for (unsigned int d = 0; d < 2; ++d)
      c[d] = parameters.rotation_centre[d];
    const Tensor<1, dim> back = space.axis().rotate_vector(x - c, -parameters.fluid_omega * t);
    return initial_value(Point<dim>(c + back));
  }

  template <int dim>
  void
  PassiveScalarProblem<dim>::compute_face_fluxes(const double t)
  {
    // u = Ω e × (x − c), e the axis direction: its flux through a face is
    // Ω (M_f − (e × (c − o))·S_f), M_f the face's moment about the axis
    // through o; the rotor subtracts the mesh flux ω M_f.
    Point<dim> c;
    for (unsigned int d = 0; d < 2; ++d)
      c[d] = parameters.rotation_centre[d];
    const Tensor<1, dim> ez_cross_c = space.axis().omega_cross(1., c - space.axis().origin());
    const double Omega  = parameters.fluid_omega;
    const double omega  = motion.omega(t);
    auto         flux   = [&](const FvFace<dim> &f) {
      return Omega * (f.axial_moment - ez_cross_c * f.area_vector) -
             (f.on_rotor ? omega * f.axial_moment : 0.);
    };
    fluxes.interior.resize(space.interior_faces.size());
    fluxes.boundary.resize(space.boundary_faces.size());
    fluxes.mortar.resize(space.mortar_faces.size());
    for (unsigned int f = 0; f < space.interior_faces.size(); ++f)
      fluxes.interior[f] = flux(space.interior_faces[f]);
    for (unsigned int f = 0; f < space.boundary_faces.size(); ++f)
      fluxes.boundary[f] = flux(space.boundary_faces[f]);
    for (unsigned int f = 0; f < space.mortar_faces.size(); ++f)
      fluxes.mortar[f] = flux(space.mortar_faces[f]);
  }

  template <int dim>
  double
  PassiveScalarProblem<dim>::choose_time_step(const double t, std::string &binding) const
  {
    std::vector<double> out;
    cell_flux_sums(space, fluxes, nullptr, nullptr, &out);
    // The explicit scheme is also bounded by diffusion: Δt Σ_f κ α_f / V
    // ≤ CFL/2, with α = |S|²/(S·d) the two-point coefficient.
    double diffusive_rate = 0;
    if (parameters.integrator == "explicit" && parameters.diffusivity > 0)
      {
        std::vector<double> d(space.n_owned(), 0.);
        for (const auto *faces : {&space.interior_faces, &space.mortar_faces})
          for (const auto &f : *faces)
            {
              const double alpha =
                parameters.diffusivity *
                two_point_coefficient(f.area_vector,
                                      space.centroid[f.cell[1]] - space.centroid[f.cell[0]]);
              for (const unsigned int c : f.cell)
                if (c < space.n_owned())
                  d[c] += alpha;
            }
        for (unsigned int i = 0; i < space.n_owned(); ++i)
          diffusive_rate = std::max(diffusive_rate, 2. * d[i] / space.volume[i]);
      }
    diffusive_rate = Utilities::MPI::max(diffusive_rate, comm);
    double rate = 0;
    for (unsigned int i = 0; i < space.n_owned(); ++i)
      rate = std::max(rate, out[i] / space.volume[i]);
    rate = Utilities::MPI::max(rate, comm);

    double       dt      = parameters.max_dt;
    binding              = "maximum";
    const double dt_cfl  = rate > 0 ? parameters.cfl / rate : 1e100;
    if (dt_cfl < dt)
      {
        dt      = dt_cfl;
        binding = "cfl";
      }
    if (diffusive_rate > 0 && parameters.cfl / diffusive_rate < dt)
      {
        dt      = parameters.cfl / diffusive_rate;
        binding = "diffusion";
      }
    const double omega_max = motion.max_abs_omega(t, t + dt);
    if (omega_max > 0)
      {
        const double dt_rot = parameters.rotation_limit * space.min_interface_tangential_size() /
                              (omega_max * space.interface_radius());
        if (dt_rot < dt)
          {
            dt      = dt_rot;
            binding = "rotation";
          }
      }
    if (t + dt > parameters.end_time * (1 - 1e-12))
      {
        dt      = parameters.end_time - t;
        binding = "end";
      }
    return dt;
  }

  template <int dim>
  void
  PassiveScalarProblem<dim>::net_outflow(const DistributedVector &v, std::vector<double> &out)
  {
    std::fill(out.begin(), out.end(), 0.);
    const bool need_gradients = reconstruction != Reconstruction::first_order ||
                                parameters.diffusivity != 0;
    if (need_gradients)
      operators.compute_gradients(v, reconstruction == Reconstruction::solu_limited);
    const double inflow = parameters.inflow_value;
    operators.add_convective_outflow(v, fluxes, reconstruction,
                                     [inflow](types::boundary_id, const Point<dim> &, double) {
                                       return inflow;
                                     },
                                     out);
    operators.add_diffusive_outflow(v, parameters.diffusivity, true, out);
  }

  template <int dim>
  void
  PassiveScalarProblem<dim>::explicit_step(const double t, const double dt)
  {
    // Heun: u* = u + Δt L(u; θ_n), u_n+1 = (u + u* + Δt L(u*; θ_n+1)) / 2.
    net_outflow(u, outflow);
    for (unsigned int i = 0; i < space.n_owned(); ++i)
      u_stage.local_element(i) = u.local_element(i) - dt / space.volume[i] * outflow[i];
    u_stage.update_ghost_values();

    space.set_rotor_angle(motion.advance_to(t + dt));
    compute_face_fluxes(t + dt);
    net_outflow(u_stage, outflow);
    for (unsigned int i = 0; i < space.n_owned(); ++i)
      u.local_element(i) = 0.5 * (u.local_element(i) + u_stage.local_element(i) -
                                  dt / space.volume[i] * outflow[i]);
    u.update_ghost_values();
  }

  template <int dim>
  void
  PassiveScalarProblem<dim>::implicit_step(const double t, const double dt)
  {
    space.set_rotor_angle(motion.advance_to(t + dt));
    compute_face_fluxes(t + dt);

    // Deferred correction: the matrix holds first-order upwind and two-point
    // diffusion; the difference to SOLU and the non-orthogonal part are
    // taken from u_n.
    std::vector<double> high(space.n_owned(), 0.), low(space.n_owned(), 0.);
    const double        inflow = parameters.inflow_value;
    auto                ghost  = [inflow](types::boundary_id, const Point<dim> &, double) {
      return inflow;
    };
    const bool need_gradients =
      reconstruction != Reconstruction::first_order || parameters.diffusivity != 0;
    if (need_gradients)
      operators.compute_gradients(u, reconstruction == Reconstruction::solu_limited);
    if (reconstruction != Reconstruction::first_order)
      {
        operators.add_convective_outflow(u, fluxes, reconstruction, ghost, high);
        operators.add_convective_outflow(u, fluxes, Reconstruction::first_order, ghost, low);
      }
    operators.add_diffusive_outflow(u, parameters.diffusivity, false, high);

    DistributedVector rhs(space.get_partitioner()), solution(space.get_partitioner());
    for (unsigned int i = 0; i < space.n_owned(); ++i)
      rhs.local_element(i) = space.volume[i] / dt * u.local_element(i) - (high[i] - low[i]);
    for (unsigned int f = 0; f < space.boundary_faces.size(); ++f)
      rhs.local_element(space.boundary_faces[f].cell[0]) -=
        std::min(fluxes.boundary[f], 0.) * inflow;

    TrilinosWrappers::SparseMatrix matrix;
    operators.assemble_implicit_matrix(fluxes, dt, parameters.diffusivity, matrix);
    for (unsigned int i = 0; i < space.n_owned(); ++i)
      solution.local_element(i) = u.local_element(i);
    SolverControl control(parameters.solver_max_iterations,
                          parameters.solver_tolerance * rhs.l2_norm());
    TrilinosWrappers::SolverGMRES         solver(control);
    TrilinosWrappers::PreconditionILU     ilu;
    ilu.initialize(matrix);
    TrilinosWrappers::MPI::Vector x(space.get_partitioner()->locally_owned_range(), comm),
      b(space.get_partitioner()->locally_owned_range(), comm);
    for (unsigned int i = 0; i < space.n_owned(); ++i)
      {
        const auto g = space.get_partitioner()->local_to_global(i);
        x[g]         = solution.local_element(i);
        b[g]         = rhs.local_element(i);
      }
    x.compress(VectorOperation::insert);
    b.compress(VectorOperation::insert);
    try
      {
        solver.solve(matrix, x, b, ilu);
      }
    catch (const SolverControl::NoConvergence &e)
      {
        AssertThrow(false,
                    ExcMessage("the implicit solve did not converge at t = " +
                               std::to_string(t + dt) + " s: residual " +
                               std::to_string(e.last_residual) + " after " +
                               std::to_string(e.last_step) +
                               " iterations (Linear solver/Tolerance, Maximum iterations)"));
      }
    for (unsigned int i = 0; i < space.n_owned(); ++i)
      u.local_element(i) = x[space.get_partitioner()->local_to_global(i)];
    u.update_ghost_values();
  }

  template <int dim>
  void
  PassiveScalarProblem<dim>::write_output(const double t)
  {
    const std::string dir   = parameters.output_directory + "/";
    const auto        files = write_composite_vtu(
      space, {{"scalar", [this](const unsigned int i) { return u.local_element(i); }}}, dir,
      output_count, t);
    on_root_collectively(comm, [&]() { pvd.add(t, files, dir + "solution.pvd"); });
    ++output_count;
  }

  template <int dim>
  PassiveScalarSummary
  PassiveScalarProblem<dim>::run(const ParameterHandler *echo)
  {
    return timed_run(comm, pcout, [&](TimerOutput &timer) { return run_steps(timer, echo); });
  }

  template <int dim>
  PassiveScalarSummary
  PassiveScalarProblem<dim>::run_steps(TimerOutput &timer, const ParameterHandler *echo)
  {
    PassiveScalarSummary summary;
    {
      TimerOutput::Scope scope(timer, "setup (mesh, numbering, geometry)");
      build_composite_mesh(mesh_parameters, mesh);
      space.setup();
      operators.reinit();
    }
    space.initialize_vector(u);
    space.initialize_vector(u_stage);
    outflow.assign(space.n_owned(), 0.);
    {
      std::vector<double> avg;
      space.cell_averages([this](const Point<dim> &x) { return initial_value(x); }, avg);
      for (unsigned int i = 0; i < space.n_owned(); ++i)
        u.local_element(i) = avg[i];
      u.update_ghost_values();
    }
    summary.n_cells = space.n_global();

    // Everything the input decides has been checked: now touch the disk.
    CsvMonitor monitor;
    open_run_directory(comm, parameters.output_directory, echo,
                       {"step", "time", "dt", "mass", "min", "max", "rotor_angle"}, monitor);

    auto mass_min_max = [&]() {
      double m = 0, lo = std::numeric_limits<double>::max(), hi = -lo;
      for (unsigned int i = 0; i < space.n_owned(); ++i)
        {
          const double v = u.local_element(i);
          m += space.volume[i] * v;
          lo = std::min(lo, v);
          hi = std::max(hi, v);
        }
      return std::array<double, 3>{{Utilities::MPI::sum(m, comm), Utilities::MPI::min(lo, comm),
                                    Utilities::MPI::max(hi, comm)}};
    };
    auto mmm             = mass_min_max();
    summary.initial_mass = mmm[0];
    const double data_range =
      std::max({std::abs(mmm[1]), std::abs(mmm[2]), std::abs(parameters.inflow_value), 1e-300});
    monitor.row({0., 0., 0., mmm[0], mmm[1], mmm[2], 0.});

    pcout << "Gyre passive scalar, " << dim << "D: " << mesh.stator.n_global_active_cells()
          << " stator + " << mesh.rotor.n_global_active_cells() << " rotor cells, "
          << space.sliding_interface().faces(Part::stator).size() << " / "
          << space.sliding_interface().faces(Part::rotor).size()
          << " interface faces, " << Utilities::MPI::n_mpi_processes(comm) << " rank(s)\n";

    if (parameters.write_vtu)
      {
        TimerOutput::Scope scope(timer, "output");
        write_output(0.);
      }

    double       t = 0, dt_sum = 0;
    unsigned int step = 0;
    RunSchedule  schedule(parameters);
    while (!schedule.finished(t, step))
      {
        std::string binding;
        double      dt;
        {
          TimerOutput::Scope scope(timer, "fluxes and time step");
          compute_face_fluxes(t);
          dt = choose_time_step(t, binding);
          AssertThrow(dt > 0 && std::isfinite(dt),
                      ExcMessage("no positive time step at t = " + std::to_string(t) + " s"));
        }
        {
          TimerOutput::Scope scope(timer, parameters.integrator == "explicit" ?
                                            "explicit step (incl. interface rebuild)" :
                                            "implicit step (incl. interface rebuild)");
          if (parameters.integrator == "explicit")
            explicit_step(t, dt);
          else
            implicit_step(t, dt);
        }
        t = motion.time();
        ++step;
        dt_sum += dt;

        mmm = mass_min_max();
        // Transport cannot create a range far beyond the data's: beyond
        // 1000 times it the run is diverging.
        const bool bounded = std::max(std::abs(mmm[1]), std::abs(mmm[2])) <= 1e3 * data_range;
        AssertThrow(std::isfinite(mmm[0]) && std::isfinite(mmm[1]) && std::isfinite(mmm[2]) &&
                      bounded,
                    ExcMessage("the scalar is diverging at step " + std::to_string(step) +
                               ", t = " + std::to_string(t) + " s (min " +
                               std::to_string(mmm[1]) + ", max " + std::to_string(mmm[2]) +
                               "); the last good output is in " + parameters.output_directory));
        summary.max_relative_mass_change =
          std::max(summary.max_relative_mass_change,
                   std::abs(mmm[0] - summary.initial_mass) /
                     std::max(std::abs(summary.initial_mass), 1e-300));
        monitor.row({double(step), t, dt, mmm[0], mmm[1], mmm[2], space.rotor_angle()});
        if (parameters.initial_condition == "uniform")
          summary.max_deviation_from_uniform =
            std::max({summary.max_deviation_from_uniform,
                      std::abs(mmm[1] - parameters.uniform_value),
                      std::abs(mmm[2] - parameters.uniform_value)});

        if (schedule.output_due(t, step))
          {
            TimerOutput::Scope scope(timer, "output");
            write_output(t);
          }
        if (schedule.progress_due(t, step))
          pcout << schedule.progress_line(step, t, dt, binding) << "  mass "
                << std::setprecision(15) << mmm[0] << std::setprecision(6) << std::endl;
        if (const int signal = interrupt_signal(comm); signal != 0)
          AssertThrow(false, ExcMessage("stopped by " + signal_name(signal) + " after step " +
                                        std::to_string(step) + ", t = " + std::to_string(t) +
                                        " s (the rotating-scalar case has no checkpoints; "
                                        "its output up to here is in " +
                                        parameters.output_directory + ")"));
      }

    summary.n_steps    = step;
    summary.time       = t;
    summary.final_mass = mmm[0];
    summary.min_value  = mmm[1];
    summary.max_value  = mmm[2];
    summary.mean_dt    = step > 0 ? dt_sum / step : 0;
    if (parameters.diffusivity == 0 && parameters.initial_condition == "blob")
      {
        std::vector<double> exact;
        space.cell_averages([&](const Point<dim> &x) { return exact_solution(x, t); }, exact);
        double e = 0, n = 0;
        for (unsigned int i = 0; i < space.n_owned(); ++i)
          {
            e += space.volume[i] * std::abs(u.local_element(i) - exact[i]);
            n += space.volume[i] * std::abs(exact[i]);
          }
        summary.l1_error      = Utilities::MPI::sum(e, comm);
        summary.l1_norm_exact = Utilities::MPI::sum(n, comm);
        pcout << "L1 error against the exact solution: " << summary.l1_error << " (relative "
              << summary.l1_error / summary.l1_norm_exact << ")\n";
      }
    pcout << "mass: initial " << std::setprecision(16) << summary.initial_mass << ", final "
          << summary.final_mass << ", largest relative change " << std::setprecision(3)
          << summary.max_relative_mass_change << std::setprecision(6) << "\n";
    return summary;
  }

  template class PassiveScalarProblem<2>;
  template class PassiveScalarProblem<3>;
} // namespace gyre
