// TwoFluidProblem: what a step is measured by (the monitor and the checks
// after a step, the flow measures), profiles and VTU output (the files and
// their instantiation: two_fluid.cc).

#include <deal.II/base/utilities.h>

#include <gyre/base/composite_output.h>
#include <gyre/base/run_directory.h>
#include <gyre/solver/two_fluid.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <ostream>
#include <sstream>
#include <string>

namespace gyre
{
  template <int dim>
  void
  TwoFluidProblem<dim>::measure_wall_torques(const double t)
  {
    // The force of the fluid on each wall face: the pressures at the wall
    // cell (the gas's p, and with particles Π = P_p + p_c) on its area
    // vector, and each phase's shear μ_k (U_k − w)|S|/d, w the wall's
    // rigid rotation at the cell's centroid (a rigid rotation carries no
    // stress, so that is the traction of the velocity relative to it).
    flow.torque.clear();
    for (const auto &[id, type] : parameters.gas.boundaries)
      if (type == FlowBoundary::wall || type == FlowBoundary::moving_wall)
        flow.torque[id] = 0;
    const bool particles = parameters.with_particles;
    for (const FvFace<dim> &face : space.boundary_faces)
      {
        const FlowBoundary type = boundary_type(face.boundary_id);
        if (type != FlowBoundary::wall && type != FlowBoundary::moving_wall)
          continue;
        const unsigned int   i = face.cell[0];
        const double         a = two_point_coefficient(face.area_vector, face.centroid - space.centroid[i]);
        const Tensor<1, dim> w = walls.wall_velocity(face, t, space.centroid[i]);
        const double         alpha_p_i = particles ? alpha_p.local_element(i) : 0.;
        const std::array<double, 2> mu = {
            {(1 - alpha_p_i) * parameters.gas.viscosity, particles ? particle_viscosity[i] : 0.}};
        Tensor<1, dim> force;
        if (particles)
          force = (pressure.local_element(i) + particle_pressure[i]) * face.area_vector;
        for (unsigned int k = 0; k < (particles ? 2u : 1u); ++k)
          for (unsigned int e = 0; e < dim; ++e)
            force[e] += mu[k] * a * (velocity[k][e].local_element(i) - w[e]);
        flow.torque[face.boundary_id] += space.axis().moment(face.centroid, force);
      }
    for (auto &[id, torque] : flow.torque)
      torque = Utilities::MPI::sum(torque, comm);
  }

  template <int dim>
  void
  TwoFluidProblem<dim>::measure_flow(const double t, const double dt,
                                     const std::vector<double> &u_previous)
  {
    FlowSummary &s = flow;
    measure_wall_torques(t);
    const double mu       = parameters.gas.viscosity;
    const auto &velocity = this->velocity[gas];
    const auto &flux     = this->flux[gas];

    // Couette: u_θ = A r + B/r between the walls r = R1 (id 1) and R2 (id 0).
    double       reference_speed = 0;
    const double R1 = mesh_parameters.inner_radius, R2 = mesh_parameters.outer_radius;
    if (parameters.gas.exact_solution == "couette")
      {
        const bool   rotor_out = mesh_parameters.rotor_outside;
        const double w1        = walls.absolute_wall_omega(BoundaryIds::inner_wall, !rotor_out, t);
        const double w2        = walls.absolute_wall_omega(BoundaryIds::outer_wall, rotor_out, t);
        double       A         = (w2 * R2 * R2 - w1 * R1 * R1) / (R2 * R2 - R1 * R1);
        double       B         = (w1 - w2) * R1 * R1 * R2 * R2 / (R2 * R2 - R1 * R1);
        // An outlet as the outer boundary: zero normal gradient of the
        // velocity, u_θ'(R2) = A − B/R2² = 0.
        if (boundary_type(BoundaryIds::outer_wall) == FlowBoundary::outlet)
          {
            B = w1 * R1 * R1 * R2 * R2 / (R1 * R1 + R2 * R2);
            A = B / (R2 * R2);
          }
        reference_speed = std::max(std::abs(w1) * R1, std::abs(w2) * R2);
        double e = 0, v = 0;
        for (unsigned int i = 0; i < space.n_owned(); ++i)
          {
            const Point<dim> &x       = space.centroid[i];
            const double      r       = space.axis().radius(x);
            const double      u_theta = space.axis().azimuthal(x, absolute_velocity(gas, i));
            e += space.volume[i] * std::pow(u_theta - (A * r + B / r), 2);
            v += space.volume[i];
          }
        e               = Utilities::MPI::sum(e, comm);
        v               = Utilities::MPI::sum(v, comm);
        s.u_theta_error = std::sqrt(e / v) / std::max(reference_speed, 1e-300);
        s.exact_torque =
            4 * numbers::PI * mu * std::abs(B) * (dim == 3 ? mesh_parameters.height : 1.);
      }
    if (reference_speed == 0)
      reference_speed = std::max(std::abs(motion.omega(t)) * mesh_parameters.outer_radius, 1e-300);
    // Steadiness in polar components (u_r, u_θ, rest): a rotor cell moving
    // through a steady field sees its Cartesian components turn.
    double change = 0;
    auto   polar  = [&](const unsigned int i, const auto &component) {
      const Point<dim> x = space.axis().to_axis(space.centroid[i]);
      const double     r = std::max(std::hypot(x[0], x[1]), 1e-300);
      Tensor<1, dim>   c;
      for (unsigned int d = 0; d < dim; ++d)
        c[d] = component(d);
      c = space.axis().vector_to_axis(c);
      Tensor<1, dim> p;
      p[0] = (x[0] * c[0] + x[1] * c[1]) / r;
      p[1] = (-x[1] * c[0] + x[0] * c[1]) / r;
      for (unsigned int d = 2; d < dim; ++d)
        p[d] = c[d];
      return p;
    };
    for (unsigned int i = 0; i < space.n_owned(); ++i)
      {
        const Tensor<1, dim> now =
            polar(i, [&](const unsigned int d) { return velocity[d].local_element(i); });
        Tensor<1, dim> before;
        for (unsigned int d = 0; d < dim; ++d)
          before[d] = u_previous[d * space.n_owned() + i];
        change = std::max(change, (now - before).norm());
      }
    s.steadiness = dt > 0 ? Utilities::MPI::max(change, comm) / (dt * reference_speed) : 0;

    double net = 0, gross = 0;
    for (unsigned int f = 0; f < space.mortar_faces.size(); ++f)
      if (space.mortar_faces[f].cell[0] < space.n_owned())
        {
          net += flux.mortar[f];
          gross += std::abs(flux.mortar[f]);
        }
    net                  = Utilities::MPI::sum(net, comm);
    gross                = Utilities::MPI::sum(gross, comm);
    s.interface_net_flux = gross > 0 ? std::abs(net) / gross : 0;
    s.max_divergence     = last_max_divergence;
  }

  template <int dim>
  void
  TwoFluidProblem<dim>::check_flow(const unsigned int step, const double t,
                                   const double reference_speed) const
  {
    // A speed far beyond every wall's (or a field that is not finite) means
    // the run is diverging: say which field, where and when, and stop
    // before anything of this step is written.
    const double speed_scale = std::max(
        {std::abs(motion.omega(t)) * mesh_parameters.outer_radius, reference_speed, 1e-300});
    double       worst = 0;
    unsigned int where = 0;
    std::string  field = "velocity";
    for (unsigned int i = 0; i < space.n_owned(); ++i)
      {
        double u2 = 0;
        for (unsigned int d = 0; d < dim; ++d)
          u2 += std::pow(velocity[gas][d].local_element(i), 2);
        const bool   finite_p = std::isfinite(pressure.local_element(i));
        const double bad      = std::isfinite(u2) && finite_p ? std::sqrt(u2) / speed_scale
                                                              : std::numeric_limits<double>::max();
        if (bad > worst)
          {
            worst = bad;
            where = i;
            field = std::isfinite(u2) && !finite_p ? "pressure" : "velocity";
          }
      }
    const double global_worst = Utilities::MPI::max(worst, comm);
    if (global_worst <= parameters.gas.diverging_speed_factor)
      return;
    std::ostringstream what;
    if (worst == global_worst)
      what << "the " << field << " diverges at step " << step << ", t = " << t
           << " s, in the cell at (" << space.centroid[where] << ") m of the "
           << (space.on_rotor[where] ? "rotor" : "stator") << " (|U| = " << worst * speed_scale
           << " m/s); the last good output is in " << parameters.gas.output_directory
           << checkpoint_note();
    // The rank that saw it tells the others.
    const unsigned int owner = Utilities::MPI::max(
        worst == global_worst ? Utilities::MPI::this_mpi_process(comm) : 0u, comm);
    AssertThrow(false, ExcMessage(Utilities::MPI::broadcast(comm, what.str(), owner)));
  }

  template <int dim>
  void
  TwoFluidProblem<dim>::write_flow_profile(const double t)
  {
    // Volume-weighted averages over rings of equal width between the
    // smallest and largest radius of the domain.
    const unsigned int  n  = parameters.gas.profile_bins;
    const double        r0 = mesh_parameters.type == "annulus" ? mesh_parameters.inner_radius : 0.;
    const double        r1 = mesh_parameters.outer_radius;
    std::vector<double> volume(n, 0.), rm(n, 0.), ut(n, 0.), ur(n, 0.), p(n, 0.);
    for (unsigned int i = 0; i < space.n_owned(); ++i)
      {
        const Point<dim>  &x = space.centroid[i];
        const double       r = space.axis().radius(x);
        const unsigned int k =
            std::min<unsigned int>(n - 1, static_cast<unsigned int>((r - r0) / (r1 - r0) * n));
        const Tensor<1, dim> u = absolute_velocity(gas, i);
        const double         v = space.volume[i];
        volume[k] += v;
        rm[k] += v * r;
        ut[k] += v * space.axis().azimuthal(x, u);
        ur[k] += v * space.axis().radial(x, u);
        p[k] += v * pressure.local_element(i);
      }
    for (auto *a : {&volume, &rm, &ut, &ur, &p})
      Utilities::MPI::sum(*a, comm, *a);
    std::vector<double> mean(n, 0.);
    for (unsigned int k = 0; k < n; ++k)
      mean[k] = volume[k] > 0 ? ut[k] / volume[k] : 0.;
    flow.profiles.emplace_back(t, mean);
    if (Utilities::MPI::this_mpi_process(comm) != 0)
      return;
    std::ostringstream name;
    name << parameters.gas.output_directory << "/profile-t" << std::fixed << std::setprecision(3)
         << t << ".csv";
    std::ofstream out(name.str());
    // r: the volume-weighted mean radius of the cells in the ring (cells
    // may be larger than a ring, so its mid-radius would misplace them).
    out << "r,u_theta,u_r,pressure,volume,ring_mid_radius\n" << std::setprecision(12);
    for (unsigned int k = 0; k < n; ++k)
      if (volume[k] > 0)
        out << rm[k] / volume[k] << ',' << ut[k] / volume[k] << ',' << ur[k] / volume[k] << ','
            << p[k] / volume[k] << ',' << volume[k] << ',' << r0 + (k + 0.5) * (r1 - r0) / n
            << '\n';
  }

  template <int dim>
  void
  TwoFluidProblem<dim>::write_profile(const double t)
  {
    // Drum, annulus: rings of equal width from the axis (or inner wall) to
    // the outer radius, with u_θ of each phase. Box: layers of equal height
    // 0 < y < H, with the vertical velocities and the gas pressure.
    if (mesh_parameters.type == "box")
      {
        write_binned_profile(
            t, {{"y", "u_y", "u_y_gas"}}, 0., mesh_parameters.box_height,
            [this](const unsigned int i) { return space.centroid[i][1]; },
            [this](const unsigned int phase, const unsigned int i) {
              return velocity[phase][1].local_element(i);
            },
            true);
        return;
      }
    auto radius = [this](const unsigned int i) { return space.axis().radius(space.centroid[i]); };
    write_binned_profile(
        t, {{"r", "u_theta", "u_theta_gas"}},
        mesh_parameters.type == "annulus" ? mesh_parameters.inner_radius : 0.,
        mesh_parameters.outer_radius, radius,
        [this](const unsigned int phase, const unsigned int i) {
          return space.axis().azimuthal(space.centroid[i], absolute_velocity(phase, i));
        },
        false);
  }

  template <int dim>
  void
  TwoFluidProblem<dim>::write_binned_profile(
      const double t, const std::array<std::string, 3> &names, const double s0, const double s1,
      const std::function<double(unsigned int)>               &coordinate,
      const std::function<double(unsigned int, unsigned int)> &velocity_of,
      const bool                                               with_pressure)
  {
    // Bins of equal width in s0 < s < s1; each value is the volume average
    // over the bin, a phase's velocity weighted by its volume fraction (the
    // phase's mean velocity there).
    const unsigned int  n = parameters.gas.profile_bins;
    std::vector<double> volume(n, 0.), sm(n, 0.), alpha(n, 0.), up(n, 0.), ug(n, 0.), q(n, 0.),
        p(n, 0.);
    for (unsigned int i = 0; i < space.n_owned(); ++i)
      {
        const double       c = coordinate(i);
        const unsigned int k =
            std::min<unsigned int>(n - 1, static_cast<unsigned int>((c - s0) / (s1 - s0) * n));
        const double v = space.volume[i], a = alpha_p.local_element(i);
        volume[k] += v;
        sm[k] += v * c;
        alpha[k] += v * a;
        up[k] += v * a * velocity_of(solid, i);
        ug[k] += v * (1 - a) * velocity_of(gas, i);
        q[k] += v * q2p.local_element(i);
        p[k] += v * pressure.local_element(i);
      }
    for (auto *a : {&volume, &sm, &alpha, &up, &ug, &q, &p})
      Utilities::MPI::sum(*a, comm, *a);
    if (Utilities::MPI::this_mpi_process(comm) != 0)
      return;
    std::ostringstream name;
    name << parameters.gas.output_directory << "/profile-t" << std::fixed << std::setprecision(3)
         << t << ".csv";
    std::ofstream out(name.str());
    out << names[0] << ",alpha_p," << names[1] << ',' << names[2] << ",q2p,"
        << (with_pressure ? "pressure," : "") << "volume\n"
        << std::setprecision(12);
    for (unsigned int k = 0; k < n; ++k)
      if (volume[k] > 0)
        {
          out << sm[k] / volume[k] << ',' << alpha[k] / volume[k] << ','
              << (alpha[k] > 0 ? up[k] / alpha[k] : 0.) << ','
              << (volume[k] > alpha[k] ? ug[k] / (volume[k] - alpha[k]) : 0.) << ','
              << q[k] / volume[k] << ',';
          if (with_pressure)
            out << p[k] / volume[k] << ',';
          out << volume[k] << '\n';
        }
  }

  template <int dim>
  void
  TwoFluidProblem<dim>::write_output(const double t)
  {
    std::vector<CellField> fields;
    if (!parameters.with_particles)
      {
        // The gas alone: velocity, pressure, u_θ and the vorticity.
        std::array<std::vector<Tensor<1, dim>>, 2> grad;
        for (unsigned int d = 0; d < 2; ++d)
          {
            operators.compute_gradients(velocity[gas][d], false);
            grad[d] = operators.gradients();
          }
        const char *names[] = {"u_x", "u_y", "u_z"};
        for (unsigned int d = 0; d < dim; ++d)
          fields.emplace_back(names[d], [this, d](const unsigned int i) {
            return velocity[gas][d].local_element(i);
          });
        fields.emplace_back("pressure",
                            [this](const unsigned int i) { return pressure.local_element(i); });
        // (u_θ in the absolute frame; with the rotating frame u_x… are
        // relative to it, and u_abs_x… are added.)
        if (rotating_frame)
          for (unsigned int d = 0; d < dim; ++d)
            fields.emplace_back(std::string("u_abs_") + "xyz"[d], [this, d](const unsigned int i) {
              return absolute_velocity(gas, i)[d];
            });
        fields.emplace_back("u_theta", [this](const unsigned int i) {
          return space.axis().azimuthal(space.centroid[i], absolute_velocity(gas, i));
        });
        fields.emplace_back("vorticity_z",
                            [grad](const unsigned int i) { return grad[1][i][0] - grad[0][i][1]; });
        const std::string dir   = parameters.gas.output_directory + "/";
        const auto        files = write_composite_vtu(space, fields, dir, output_count, t);
        on_root_collectively(comm, [&]() { pvd.add(t, files, dir + "solution.pvd"); });
        ++output_count;
        return;
      }
    fields.emplace_back("alpha_p",
                        [this](const unsigned int i) { return alpha_p.local_element(i); });
    fields.emplace_back("pressure",
                        [this](const unsigned int i) { return pressure.local_element(i); });
    fields.emplace_back("q2p", [this](const unsigned int i) { return q2p.local_element(i); });
    fields.emplace_back("theta",
                        [this](const unsigned int i) { return 2. / 3. * q2p.local_element(i); });
    const char *names[2][3] = {{"u_g_x", "u_g_y", "u_g_z"}, {"u_p_x", "u_p_y", "u_p_z"}};
    for (unsigned int k = 0; k < 2; ++k)
      for (unsigned int d = 0; d < dim; ++d)
        fields.emplace_back(names[k][d], [this, k, d](const unsigned int i) {
          return velocity[k][d].local_element(i);
        });
    if (rotating_frame)
      {
        const char *absolute[2][3] = {{"u_g_abs_x", "u_g_abs_y", "u_g_abs_z"},
                                      {"u_p_abs_x", "u_p_abs_y", "u_p_abs_z"}};
        for (unsigned int k = 0; k < 2; ++k)
          for (unsigned int d = 0; d < dim; ++d)
            fields.emplace_back(absolute[k][d], [this, k, d](const unsigned int i) {
              return absolute_velocity(k, i)[d];
            });
      }
    const std::string dir   = parameters.gas.output_directory + "/";
    const auto        files = write_composite_vtu(space, fields, dir, output_count, t);
    on_root_collectively(comm, [&]() { pvd.add(t, files, dir + "solution.pvd"); });
    ++output_count;
  }

  template <int dim>
  std::vector<std::string>
  TwoFluidProblem<dim>::monitor_columns() const
  {
    std::vector<std::string> columns = {
        "step",          "time",        "dt",      "binding", "particle_mass", "gas_mass",
        "min_alpha_p",   "max_alpha_p", "max_q2p", "max_u_g", "max_u_p",       "max_u_p_packed",
        "max_u_g_packed"};
    if (parameters.with_particles)
      for (const auto &[id, type] : parameters.gas.boundaries)
        if (type == FlowBoundary::wall || type == FlowBoundary::moving_wall)
          columns.push_back("torque_" + std::to_string(id));
    if (!parameters.with_particles)
      {
        columns = {"step",      "time", "dt", "binding", "max_divergence", "interface_net_flux",
                   "steadiness"};
        for (const auto &[id, type] : parameters.gas.boundaries)
          if (type == FlowBoundary::wall || type == FlowBoundary::moving_wall)
            columns.push_back("torque_" + std::to_string(id));
        if (parameters.gas.exact_solution == "couette")
          columns.push_back("u_theta_error");
      }
    return columns;
  }

  template <int dim>
  void
  TwoFluidProblem<dim>::store_polar_velocity(std::vector<double> &previous) const
  {
    for (unsigned int i = 0; i < space.n_owned(); ++i)
      {
        const Point<dim> x = space.axis().to_axis(space.centroid[i]);
        const double     r = std::max(std::hypot(x[0], x[1]), 1e-300);
        Tensor<1, dim>   u;
        for (unsigned int d = 0; d < dim; ++d)
          u[d] = velocity[gas][d].local_element(i);
        u                             = space.axis().vector_to_axis(u);
        previous[i]                   = (x[0] * u[0] + x[1] * u[1]) / r;
        previous[space.n_owned() + i] = (-x[1] * u[0] + x[0] * u[1]) / r;
        for (unsigned int d = 2; d < dim; ++d)
          previous[d * space.n_owned() + i] = u[d];
      }
  }

  template <int dim>
  void
  TwoFluidProblem<dim>::monitor_flow(LoopState &loop, const double dt, const int binding,
                                     CsvMonitor &monitor, const bool report_progress,
                                     std::ostream &progress)
  {
    const double       t    = loop.t;
    const unsigned int step = loop.step;
    measure_flow(t, dt, loop.previous);
    check_flow(step, t, loop.reference_speed);
    loop.summary.dt_history.push_back({{t, dt, double(binding)}});
    std::vector<double> row = {
        double(step),   t, dt, double(binding), flow.max_divergence, flow.interface_net_flux,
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

  template <int dim>
  void
  TwoFluidProblem<dim>::monitor_particles(LoopState &loop, const double dt, const int binding,
                                          CsvMonitor &monitor, const bool report_progress,
                                          std::ostream &progress)
  {
    const double       t       = loop.t;
    const unsigned int step    = loop.step;
    TwoFluidSummary   &summary = loop.summary;
    // Monitor; stop on a field that is not finite or an α_p out of
    // [0, α_max).
    const auto [mp, mg] = masses();
    double lo = 1e300, hi = -1e300, qmax = 0, qmin = 1e300, umax[2] = {0, 0}, upacked[2] = {0, 0};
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
        std::max(summary.particle_mass_change, std::abs(mp - loop.mp0) / loop.mp0);
    summary.gas_mass_change = std::max(summary.gas_mass_change, std::abs(mg - loop.mg0) / loop.mg0);
    summary.min_alpha       = std::min(summary.min_alpha, lo);
    summary.max_alpha       = std::max(summary.max_alpha, global_hi);
    summary.dt_history.push_back({{t, dt, double(binding)}});
    measure_wall_torques(t);
    std::vector<double> row = {double(step), t,       dt,      double(binding), mp,        mg,
                               lo,           global_hi, qmax, umax[0],         umax[1],
                               upacked[1],   upacked[0]};
    for (const auto &[id, torque] : flow.torque)
      row.push_back(torque);
    monitor.row(row);
    if (!finite || global_hi >= parameters.particles.alpha_max || lo < -1e-10)
      {
        std::ostringstream head;
        head << (finite ? "the particle volume fraction left [0, α_max)" : "a field is not finite")
             << " at step " << step << ", t = " << t << " s";
        stop_run(head.str(), lo, hi, global_hi, where,
                 "the last good output is in " + parameters.gas.output_directory +
                     checkpoint_note());
      }
    check_particle_speeds(step, t, umax, qmax);
    summary.max_speed            = std::max(umax[0], umax[1]);
    summary.largest_speed        = std::max(summary.largest_speed, summary.max_speed);
    summary.max_packed_speed     = upacked[1];
    summary.max_packed_gas_speed = upacked[0];
    summary.max_q2p              = qmax;
    summary.min_q2p              = qmin;
    if (report_progress)
      progress << std::setprecision(4) << "  alpha_p [" << lo << ", " << global_hi << "]  max q2p "
               << qmax << "  max |U_p| " << umax[1];
  }

  template <int dim>
  void
  TwoFluidProblem<dim>::check_particle_speeds(const unsigned int step, const double t,
                                              const double (&umax)[2], const double qmax) const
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
             << " times the run's speed scale " << scale << " m/s (largest |U_g| " << umax[0]
             << ", |U_p| " << umax[1] << ", √q2p " << agitation
             << " m/s; Two-fluid/Diverging speed factor); "
             << "the last good output is in " << parameters.gas.output_directory
             << checkpoint_note();
        AssertThrow(false, ExcMessage(what.str()));
      }
  }

  // The members defined here, for each dimension (two_fluid.cc instantiates
  // the class itself).
#define GYRE_INSTANTIATE(DIM)                                                                      \
  template void TwoFluidProblem<DIM>::measure_flow(double, double, const std::vector<double> &);   \
  template void TwoFluidProblem<DIM>::check_flow(unsigned int, double, double) const;              \
  template void TwoFluidProblem<DIM>::write_flow_profile(double);                                  \
  template void TwoFluidProblem<DIM>::write_profile(double);                                       \
  template void TwoFluidProblem<DIM>::write_binned_profile(                                        \
      double, const std::array<std::string, 3> &, double, double,                                  \
      const std::function<double(unsigned int)> &,                                                 \
      const std::function<double(unsigned int, unsigned int)> &, bool);                            \
  template void                     TwoFluidProblem<DIM>::write_output(double);                    \
  template std::vector<std::string> TwoFluidProblem<DIM>::monitor_columns() const;                 \
  template void TwoFluidProblem<DIM>::store_polar_velocity(std::vector<double> &) const;           \
  template void TwoFluidProblem<DIM>::monitor_flow(LoopState &, double, int, CsvMonitor &, bool,   \
                                                   std::ostream &);                                \
  template void TwoFluidProblem<DIM>::monitor_particles(LoopState &, double, int, CsvMonitor &,    \
                                                        bool, std::ostream &);                     \
  template void TwoFluidProblem<DIM>::check_particle_speeds(unsigned int, double,                  \
                                                            const double(&)[2], double) const;

  GYRE_INSTANTIATE(2)
  GYRE_INSTANTIATE(3)
#undef GYRE_INSTANTIATE
} // namespace gyre
