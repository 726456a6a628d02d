#include <deal.II/base/timer.h>
#include <deal.II/base/utilities.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_solver.h>
#include <deal.II/lac/trilinos_vector.h>
#include <deal.II/numerics/data_out.h>

#include <gyre/fv/linear_solve.h>
#include <gyre/io/composite_output.h>
#include <gyre/io/csv_monitor.h>
#include <gyre/io/run_directory.h>
#include <gyre/solver/incompressible_flow.h>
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
    FlowBoundary
    boundary_from_name(const std::string &name)
    {
      if (name == "wall")
        return FlowBoundary::wall;
      if (name == "moving-wall")
        return FlowBoundary::moving_wall;
      if (name == "symmetry")
        return FlowBoundary::symmetry;
      if (name == "outlet")
        return FlowBoundary::outlet;
      AssertThrow(false,
                  ExcMessage("unknown boundary type '" + name +
                             "' in Flow/Boundary conditions: use wall, moving-wall, "
                             "symmetry or outlet"));
      return FlowBoundary::wall;
    }

  } // namespace

  void
  FlowParameters::declare(ParameterHandler &prm)
  {
    prm.enter_subsection("Flow");
    prm.declare_entry("Rotation method",
                      "rotor-stator",
                      Patterns::Selection("rotor-stator|sliding-wall"),
                      "rotor-stator: the rotor mesh turns at the rotor's angular "
                      "velocity and its walls with it. sliding-wall: no mesh "
                      "moves; boundaries of type moving-wall have the tangential "
                      "velocity ω e_z × x. (The rotating frame comes later.)");
    prm.declare_entry("Density", "1.2", Patterns::Double(0), "ρ [kg/m³].");
    prm.declare_entry("Viscosity", "1.85e-5", Patterns::Double(0), "μ [Pa s].");
    prm.declare_entry("Boundary conditions",
                      "0: wall, 1: wall, 2: wall, 3: wall",
                      Patterns::Map(Patterns::Integer(0, 255),
                                    Patterns::Selection("wall|moving-wall|symmetry|outlet")),
                      "Type of each boundary id: wall (no slip relative to the part "
                      "it belongs to), moving-wall (tangential velocity ω e_z × x "
                      "with the rotor's ω: the sliding wall), symmetry, outlet "
                      "(pressure 0). Built-in meshes: 0 outer wall, 1 inner wall, "
                      "2 bottom, 3 top.");
    prm.declare_entry("Wall velocities",
                      "",
                      Patterns::Map(Patterns::Integer(0, 255),
                                    Patterns::List(Patterns::Double(), 2, 3, " ")),
                      "A translation velocity added to the walls of these boundary "
                      "ids, as 'id: ux uy[ uz]' pairs separated by commas, e.g. "
                      "'2: -0.1 0, 3: 0.1 0' (bottom and top of a box moving in "
                      "opposite directions: plane shear). Only for wall and "
                      "moving-wall ids, and tangential to every face of the id.");
    prm.declare_entry("Wall angular velocities",
                      "",
                      Patterns::Map(Patterns::Integer(0, 255), Patterns::Double()),
                      "ω [rad/s] of the moving-wall ids listed, as 'id: ω' pairs, "
                      "e.g. '1: -0.1, 0: 0.1' (the walls of an annulus turning in "
                      "opposite directions); a moving-wall id not listed turns "
                      "with the rotor's Angular velocity.");
    prm.declare_entry("Reconstruction",
                      "solu",
                      Patterns::Selection("first-order|solu|solu-limited"),
                      "Face values of the velocity in the convective flux.");
    prm.declare_entry("Pressure tolerance",
                      "1e-12",
                      Patterns::Double(0),
                      "Relative residual of the pressure solve (CG + AMG): the "
                      "discrete divergence of every cell is below it.");
    prm.declare_entry("Profile times",
                      "",
                      Patterns::List(Patterns::Double(0)),
                      "Times [s] at which angle-averaged radial profiles (u_θ, u_r, "
                      "pressure) are written to profile-t<time>.csv; the time step "
                      "is shortened to land on them.");
    prm.declare_entry("Profile bins",
                      "40",
                      Patterns::Integer(1),
                      "Rings of equal width between the smallest and largest radius "
                      "over which the profiles average.");
    prm.declare_entry("Exact solution",
                      "none",
                      Patterns::Selection("none|couette"),
                      "couette: report the error of u_θ against A r + B/r between "
                      "the annulus walls, and the exact wall torque 4πμB.");
    prm.leave_subsection();
  }

  void
  FlowParameters::parse(ParameterHandler &prm)
  {
    RunParameters::parse(prm);
    prm.enter_subsection("Flow");
    method         = prm.get("Rotation method");
    density        = prm.get_double("Density");
    viscosity      = prm.get_double("Viscosity");
    reconstruction = prm.get("Reconstruction");
    pressure_tolerance = prm.get_double("Pressure tolerance");
    exact_solution     = prm.get("Exact solution");
    profile_times      = Utilities::string_to_double(
      Utilities::split_string_list(prm.get("Profile times"), ','));
    profile_bins = prm.get_integer("Profile bins");
    boundaries.clear();
    for (const std::string &pair : Utilities::split_string_list(prm.get("Boundary conditions"), ','))
      {
        const auto parts = Utilities::split_string_list(pair, ':');
        boundaries[Utilities::string_to_int(parts[0])] = boundary_from_name(parts[1]);
      }
    wall_angular_velocities.clear();
    for (const std::string &pair :
         Utilities::split_string_list(prm.get("Wall angular velocities"), ','))
      {
        const auto parts = Utilities::split_string_list(pair, ':');
        const int  id    = Utilities::string_to_int(parts[0]);
        const auto it    = boundaries.find(id);
        AssertThrow(it != boundaries.end() && it->second == FlowBoundary::moving_wall,
                    ExcMessage("Flow/Wall angular velocities gives an angular velocity to "
                               "boundary id " + std::to_string(id) +
                               ", which is not a moving-wall in Flow/Boundary conditions"));
        wall_angular_velocities[id] = Utilities::string_to_double(parts[1]);
      }
    wall_velocities.clear();
    for (const std::string &pair : Utilities::split_string_list(prm.get("Wall velocities"), ','))
      {
        const auto parts = Utilities::split_string_list(pair, ':');
        const int  id    = Utilities::string_to_int(parts[0]);
        const auto it    = boundaries.find(id);
        AssertThrow(it != boundaries.end() &&
                      (it->second == FlowBoundary::wall || it->second == FlowBoundary::moving_wall),
                    ExcMessage("Flow/Wall velocities gives a velocity to boundary id " +
                               std::to_string(id) +
                               ", which is not a wall or moving-wall in Flow/Boundary conditions"));
        wall_velocities[id] = Utilities::string_to_double(Utilities::split_string_list(parts[1], ' '));
      }
    prm.leave_subsection();
    AssertThrow(density > 0 && viscosity > 0,
                ExcMessage("Flow/Density and Flow/Viscosity must be positive"));
  }

  template <int dim>
  IncompressibleFlowProblem<dim>::IncompressibleFlowProblem(const MeshParameters &mp,
                                                            const FlowParameters &p,
                                                            const MPI_Comm        comm)
    : mesh_parameters(mp)
    , parameters(p)
    , comm(comm)
    , pcout(std::cout, Utilities::MPI::this_mpi_process(comm) == 0)
    , mesh(comm)
    , space(mesh, comm)
    , pressure_operators(space)
    , motion(p.rotor_omega)
    , walls(p.boundaries, p.wall_velocities, p.wall_angular_velocities, p.method == "rotor-stator", motion)
  {
    reconstruction = reconstruction_from_name(p.reconstruction);
    velocity_operators.reserve(dim);
    for (unsigned int d = 0; d < dim; ++d)
      velocity_operators.emplace_back(space);
  }

  template <int dim>
  double
  IncompressibleFlowProblem<dim>::mesh_omega(const double t) const
  {
    return walls.mesh_omega(t);
  }

  template <int dim>
  FlowBoundary
  IncompressibleFlowProblem<dim>::boundary_type(const types::boundary_id id) const
  {
    return walls.type(id);
  }

  template <int dim>
  double
  IncompressibleFlowProblem<dim>::wall_omega(const FvFace<dim> &face, const double t) const
  {
    return walls.wall_omega(face, t);
  }

  template <int dim>
  void
  IncompressibleFlowProblem<dim>::relative_fluxes(const double t, FaceFluxes &out) const
  {
    walls.relative_fluxes(space, flux, t, out);
  }

  template <int dim>
  double
  IncompressibleFlowProblem<dim>::choose_time_step(const double t, std::string &binding) const
  {
    FaceFluxes rel;
    relative_fluxes(t, rel);
    std::vector<double> out;
    cell_flux_sums(space, rel, nullptr, nullptr, &out);
    walls.add_wall_sliding(space, t, out);
    double rate = 0;
    for (unsigned int i = 0; i < space.n_owned(); ++i)
      rate = std::max(rate, out[i] / space.volume[i]);
    rate = Utilities::MPI::max(rate, comm);

    double dt = parameters.max_dt;
    binding   = "maximum";
    if (rate > 0 && parameters.cfl / rate < dt)
      {
        dt      = parameters.cfl / rate;
        binding = "cfl";
      }
    const double dt_rot = walls.rotation_time_step(space, t, std::min(dt, parameters.end_time),
                                                   parameters.rotation_limit);
    if (dt_rot < dt)
      {
        dt      = dt_rot;
        binding = "rotation";
      }
    for (const double tp : parameters.profile_times)
      if (tp > t * (1 + 1e-12) && t + dt > tp * (1 - 1e-12))
        {
          dt      = tp - t;
          binding = "profile";
          break;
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
  IncompressibleFlowProblem<dim>::write_profile(const double t)
  {
    // Volume-weighted averages over rings of equal width between the
    // smallest and largest radius of the domain.
    const unsigned int n = parameters.profile_bins;
    const double r0 = mesh_parameters.type == "annulus" ? mesh_parameters.inner_radius : 0.;
    const double r1 = mesh_parameters.outer_radius;
    std::vector<double> volume(n, 0.), rm(n, 0.), ut(n, 0.), ur(n, 0.), p(n, 0.);
    for (unsigned int i = 0; i < space.n_owned(); ++i)
      {
        const Point<dim> &x = space.centroid[i];
        const double      r = std::hypot(x[0], x[1]);
        const unsigned int k =
          std::min<unsigned int>(n - 1, static_cast<unsigned int>((r - r0) / (r1 - r0) * n));
        const double ux = velocity[0].local_element(i), uy = velocity[1].local_element(i);
        const double v  = space.volume[i];
        volume[k] += v;
        rm[k] += v * r;
        ut[k] += v * (-x[1] * ux + x[0] * uy) / std::max(r, 1e-300);
        ur[k] += v * (x[0] * ux + x[1] * uy) / std::max(r, 1e-300);
        p[k] += v * parameters.density * pressure.local_element(i);
      }
    for (auto *a : {&volume, &rm, &ut, &ur, &p})
      Utilities::MPI::sum(*a, comm, *a);
    std::vector<double> mean(n, 0.);
    for (unsigned int k = 0; k < n; ++k)
      mean[k] = volume[k] > 0 ? ut[k] / volume[k] : 0.;
    profiles.emplace_back(t, mean);
    if (Utilities::MPI::this_mpi_process(comm) != 0)
      return;
    std::ostringstream name;
    name << parameters.output_directory << "/profile-t" << std::fixed << std::setprecision(3) << t
         << ".csv";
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
  IncompressibleFlowProblem<dim>::refresh_moving_fluxes(const double rotation)
  {
    // φ = Û_f·S − Δt_p [α (P_r − P_l) + ∇P_f·k], Û = U + Δt_p ∇P: the
    // projected flux of the current fields on the faces' new positions.
    // A rotor cell's velocity is taken turned with the cell by the step's
    // rotation: in a flow that is steady in either frame (axisymmetric, or
    // steady relative to the rotor) that is its velocity at the new place;
    // left unturned it would show a steady swirl as a spurious radial flux
    // of O(ω Δt).
    const double dtp = projection_dt;
    pressure_operators.compute_gradients(pressure, false);
    const auto &g = pressure_operators.gradients();
    std::vector<Tensor<1, dim>> u_carried(space.n_local());
    for (unsigned int i = 0; i < space.n_local(); ++i)
      {
        for (unsigned int d = 0; d < dim; ++d)
          u_carried[i][d] = velocity[d].local_element(i);
        if (space.on_rotor[i])
          u_carried[i] = RotorMotion::rotate<dim>(u_carried[i], rotation);
      }
    auto flux_of = [&](const FvFace<dim> &face) {
      const unsigned int l = face.cell[0], r = face.cell[1];
      const double       dl = (face.centroid - space.centroid[l]).norm();
      const double       dr = (face.centroid - space.centroid[r]).norm();
      const double       wl = dr / (dl + dr);
      Tensor<1, dim>     u;
      for (unsigned int d = 0; d < dim; ++d)
        u[d] = wl * (u_carried[l][d] + dtp * g[l][d]) + (1 - wl) * (u_carried[r][d] + dtp * g[r][d]);
      const Tensor<1, dim> dd    = space.centroid[r] - space.centroid[l];
      const double         alpha = face.area_vector.norm_square() / (face.area_vector * dd);
      const Tensor<1, dim> k     = face.area_vector - alpha * dd;
      return u * face.area_vector -
             dtp * (alpha * (pressure.local_element(r) - pressure.local_element(l)) +
                    0.5 * (g[l] + g[r]) * k);
    };
    for (unsigned int f = 0; f < space.interior_faces.size(); ++f)
      if (space.interior_faces[f].on_rotor)
        flux.interior[f] = flux_of(space.interior_faces[f]);
    flux.mortar.resize(space.mortar_faces.size());
    for (unsigned int f = 0; f < space.mortar_faces.size(); ++f)
      flux.mortar[f] = flux_of(space.mortar_faces[f]);
  }

  template <int dim>
  void
  IncompressibleFlowProblem<dim>::predict_velocity(const double t, const double dt)
  {
    // ∂U/∂t + ∇·((U − W) ⊗ U) − ν ∇²U = −∇P with the mesh at t_n;
    // BDF2 in time along each cell's (rigid) path, backward Euler on the
    // first step; first-order upwind and two-point diffusion in the matrix,
    // SOLU and the non-orthogonal part deferred. Second order in time
    // matters on the rotor: there a steady flow is not steady in the cells,
    // whose velocity turns at ω, and backward Euler would leave an O(ω Δt)
    // error in the steady state.
    const double r  = previous_dt > 0 ? dt / previous_dt : 0.;
    const double a0 = (1 + 2 * r) / (1 + r), a1 = -(1 + r), a2 = r * r / (1 + r);
    projection_dt   = dt / a0;
    const double nu    = parameters.viscosity / parameters.density;
    const unsigned int n_owned = space.n_owned();
    FaceFluxes   rel;
    relative_fluxes(t, rel);

    TrilinosWrappers::SparseMatrix &matrix = momentum_matrix;
    velocity_operators[0].assemble_implicit_matrix(rel, projection_dt, nu, matrix);
    const auto &part = *space.get_partitioner();
    // Walls: the two-point diffusive flux to the wall (implicit part).
    std::vector<double> wall_coefficient(space.boundary_faces.size(), 0.);
    for (unsigned int f = 0; f < space.boundary_faces.size(); ++f)
      {
        const FvFace<dim> &face = space.boundary_faces[f];
        const FlowBoundary type = boundary_type(face.boundary_id);
        const Tensor<1, dim> d  = face.centroid - space.centroid[face.cell[0]];
        const double alpha = nu * face.area_vector.norm_square() / (face.area_vector * d);
        if (type == FlowBoundary::wall || type == FlowBoundary::moving_wall)
          {
            wall_coefficient[f] = alpha;
            matrix.add(part.local_to_global(face.cell[0]), part.local_to_global(face.cell[0]), alpha);
          }
        else if (type == FlowBoundary::outlet)
          matrix.add(part.local_to_global(face.cell[0]), part.local_to_global(face.cell[0]),
                     std::min(rel.boundary[f], 0.)); // inflow of the cell's own value
      }
    // Convect with Σ_f φ_f (u_f − u_c): the fluxes that moved were
    // re-evaluated and are divergence-free only to O(Δt); without the
    // −u_c Σ_f φ_f part that residual would act as a source of momentum.
    {
      std::vector<double> net;
      cell_flux_sums(space, rel, &net);
      for (unsigned int i = 0; i < n_owned; ++i)
        matrix.add(part.local_to_global(i), part.local_to_global(i), -net[i]);
    }
    matrix.compress(VectorOperation::add);
    TrilinosWrappers::PreconditionILU ilu;
    ilu.initialize(matrix);

    pressure_operators.compute_gradients(pressure, false);
    const auto &grad_p = pressure_operators.gradients();
    for (unsigned int d = 0; d < dim; ++d)
      velocity_operators[d].compute_gradients(velocity[d],
                                              reconstruction == Reconstruction::solu_limited);

    std::vector<Tensor<1, dim>> guess(n_owned);
    for (unsigned int i = 0; i < n_owned; ++i)
      {
        for (unsigned int d = 0; d < dim; ++d)
          guess[i][d] = velocity[d].local_element(i);
        if (space.on_rotor[i])
          guess[i] = RotorMotion::rotate<dim>(guess[i], step_rotation);
      }
    std::array<DistributedVector, dim> predicted;
    for (unsigned int d = 0; d < dim; ++d)
      {
        const unsigned int c = d;
        // Ghost state on the boundary: the wall's velocity, else the cell's.
        auto boundary_value = [&, c](types::boundary_id id, const Point<dim> &x, double u_in) {
          const FlowBoundary type = boundary_type(id);
          if (type == FlowBoundary::outlet || type == FlowBoundary::symmetry)
            return u_in;
          return 0. * x[0] + u_in; // walls carry no flux; the value is not used
        };
        std::vector<double> high(n_owned, 0.), low(n_owned, 0.);
        if (reconstruction != Reconstruction::first_order)
          {
            velocity_operators[d].add_convective_outflow(velocity[d], rel, reconstruction,
                                                         boundary_value, high);
            velocity_operators[d].add_convective_outflow(velocity[d], rel,
                                                         Reconstruction::first_order,
                                                         boundary_value, low);
          }
        velocity_operators[d].add_diffusive_outflow(velocity[d], nu, false, high);

        DistributedVector rhs(space.get_partitioner());
        for (unsigned int i = 0; i < n_owned; ++i)
          rhs.local_element(i) = -space.volume[i] / dt *
                                   (a1 * velocity[d].local_element(i) +
                                    a2 * velocity_old[d].local_element(i)) -
                                 (high[i] - low[i]) - space.volume[i] * grad_p[i][d];
        for (unsigned int f = 0; f < space.boundary_faces.size(); ++f)
          {
            const FvFace<dim> &face = space.boundary_faces[f];
            const unsigned int i    = face.cell[0];
            const FlowBoundary type = boundary_type(face.boundary_id);
            if (type == FlowBoundary::wall || type == FlowBoundary::moving_wall)
              rhs.local_element(i) +=
                wall_coefficient[f] * walls.wall_velocity(face, t, face.centroid)[d];
            else if (type == FlowBoundary::symmetry)
              {
                // Face value: the cell's velocity without its normal part.
                const Tensor<1, dim> n = face.area_vector / face.area_vector.norm();
                Tensor<1, dim>       u;
                for (unsigned int e = 0; e < dim; ++e)
                  u[e] = velocity[e].local_element(i);
                const Tensor<1, dim> dd = face.centroid - space.centroid[i];
                const double alpha = nu * face.area_vector.norm_square() / (face.area_vector * dd);
                rhs.local_element(i) -= alpha * (u * n) * n[d];
              }
          }
        // Initial guess: U^n, turned with the cell on the rotor (see
        // refresh_moving_fluxes()).
        predicted[d].reinit(space.get_partitioner());
        for (unsigned int i = 0; i < n_owned; ++i)
          predicted[d].local_element(i) = guess[i][d];
        krylov_solve<TrilinosWrappers::SolverBicgstab>("momentum", t, matrix, rhs, predicted[d], ilu,
                                             parameters.solver_tolerance,
                                             parameters.solver_max_iterations);
      }
    // Keep U^n for the next step; remove the old pressure gradient:
    // Û = U* + (Δt/a0) ∇P^n.
    for (unsigned int d = 0; d < dim; ++d)
      {
        for (unsigned int i = 0; i < n_owned; ++i)
          {
            velocity_old[d].local_element(i) = velocity[d].local_element(i);
            velocity[d].local_element(i) =
              predicted[d].local_element(i) + projection_dt * grad_p[i][d];
          }
        velocity[d].update_ghost_values();
        velocity_old[d].update_ghost_values();
      }
    previous_dt = dt;
  }

  template <int dim>
  void
  IncompressibleFlowProblem<dim>::correct(const double t_new, const double)
  {
    // Face fluxes of Û, with the compact pressure difference of P^{n+1}
    // along d and the interpolated gradient of P^n along k = S − αd
    // (Rhie–Chow): φ = Û_f·S − Δt [α (P_r − P_l) + ∇P^n_f·k].
    const unsigned int n_owned = space.n_owned();
    const double       dt      = projection_dt; // Δt/a0 of the time scheme
    const auto        &grad_p  = pressure_operators.gradients(); // of P^n, ghosts included
    auto               face_velocity = [&](const FvFace<dim> &face) {
      const unsigned int l = face.cell[0], r = face.cell[1];
      const double       dl = (face.centroid - space.centroid[l]).norm();
      const double       dr = (face.centroid - space.centroid[r]).norm();
      const double       wl = dr / (dl + dr);
      Tensor<1, dim>     u;
      for (unsigned int d = 0; d < dim; ++d)
        u[d] = wl * velocity[d].local_element(l) + (1 - wl) * velocity[d].local_element(r);
      return u;
    };
    auto alpha_of = [&](const FvFace<dim> &face, const Point<dim> &xl, const Point<dim> &xr) {
      return face.area_vector.norm_square() / (face.area_vector * (xr - xl));
    };

    FaceFluxes predicted = flux;
    std::vector<double> divergence(n_owned, 0.);
    auto inner = [&](const std::vector<FvFace<dim>> &faces, std::vector<double> &phi) {
      phi.resize(faces.size());
      for (unsigned int f = 0; f < faces.size(); ++f)
        {
          const FvFace<dim> &face = faces[f];
          const unsigned int l = face.cell[0], r = face.cell[1];
          const double alpha = alpha_of(face, space.centroid[l], space.centroid[r]);
          const Tensor<1, dim> k = face.area_vector - alpha * (space.centroid[r] - space.centroid[l]);
          phi[f] = face_velocity(face) * face.area_vector - dt * (0.5 * (grad_p[l] + grad_p[r]) * k);
          if (l < n_owned)
            divergence[l] += phi[f];
          if (r < n_owned)
            divergence[r] -= phi[f];
        }
    };
    inner(space.interior_faces, predicted.interior);
    inner(space.mortar_faces, predicted.mortar);
    predicted.boundary.resize(space.boundary_faces.size());
    for (unsigned int f = 0; f < space.boundary_faces.size(); ++f)
      {
        const FvFace<dim> &face = space.boundary_faces[f];
        const unsigned int i    = face.cell[0];
        switch (boundary_type(face.boundary_id))
          {
            case FlowBoundary::wall:
            case FlowBoundary::moving_wall:
              predicted.boundary[f] = wall_omega(face, t_new) * face.axial_moment;
              break;
            case FlowBoundary::symmetry:
              predicted.boundary[f] = 0;
              break;
            case FlowBoundary::outlet:
              {
                Tensor<1, dim> u;
                for (unsigned int d = 0; d < dim; ++d)
                  u[d] = velocity[d].local_element(i);
                predicted.boundary[f] = u * face.area_vector;
              }
          }
        divergence[i] += predicted.boundary[f];
      }

    // Pressure: Δt L P = −div φ̂ with L the two-point Laplacian; the
    // outlets hold P = 0; without an outlet one cell is pinned by a large
    // diagonal, which leaves every other equation exact. L is geometry
    // alone: it and its AMG hierarchy are built when the mortar couplings
    // change, so never with a sliding wall. (Keeping the hierarchy of an
    // earlier rotor position was tried: at 5 000 cells CG then needs over
    // 25 % more iterations, which costs more than the set-up saves, and the
    // residual it leaves gathers on the interface rows.) The matrix is kept
    // as Δt L, rescaled when Δt changes: solving L (Δt P) = −div φ̂ instead,
    // which is the same system, left cell divergences 100× larger (6e-14
    // against 8e-16 of the gross flux at 448 cells) with ML's hierarchy
    // built from the unscaled L.
    const auto &part = *space.get_partitioner();
    if (pressure_matrix_version != space.connectivity_version())
      {
        TrilinosWrappers::SparseMatrix &matrix = pressure_matrix;
        pressure_operators.assemble_laplacian(1., matrix);
        bool has_outlet = false;
        for (const auto &face : space.boundary_faces)
          has_outlet |= boundary_type(face.boundary_id) == FlowBoundary::outlet;
        has_outlet = Utilities::MPI::logical_or(has_outlet, comm);
        const double pin = !has_outlet && part.in_local_range(0) ? matrix.diag_element(0) : 0.;
        if (pin != 0)
          matrix.add(0, 0, pin);
        for (const auto &face : space.boundary_faces)
          if (boundary_type(face.boundary_id) == FlowBoundary::outlet)
            matrix.add(part.local_to_global(face.cell[0]), part.local_to_global(face.cell[0]),
                       alpha_of(face, space.centroid[face.cell[0]], face.centroid));
        matrix.compress(VectorOperation::add);
        pressure_matrix_version = space.connectivity_version();
        pressure_matrix_scale   = 1;
      }
    if (pressure_matrix_scale != dt)
      {
        pressure_matrix *= dt / pressure_matrix_scale;
        pressure_matrix_scale = dt;
      }

    DistributedVector rhs(space.get_partitioner()), p_new(space.get_partitioner());
    for (unsigned int i = 0; i < n_owned; ++i)
      {
        rhs.local_element(i)   = -divergence[i];
        p_new.local_element(i) = pressure.local_element(i);
      }
    const bool fresh = amg_version != pressure_matrix_version;
    if (fresh)
      {
        TrilinosWrappers::PreconditionAMG::AdditionalData amg_data;
        amg_data.elliptic = true;
        amg.initialize(pressure_matrix, amg_data); // rebuilt with every change of the matrix
        amg_version = pressure_matrix_version;
        ++amg_builds;
      }
    pressure_last_iterations =
      krylov_solve<TrilinosWrappers::SolverCG>("pressure", t_new, pressure_matrix, rhs, p_new, amg,
                                        parameters.pressure_tolerance,
                                        parameters.solver_max_iterations);
    pressure_iterations_sum += pressure_last_iterations;

    // Corrected fluxes, then the velocity.
    auto correct_inner = [&](const std::vector<FvFace<dim>> &faces, const std::vector<double> &phi,
                             std::vector<double> &out) {
      out.resize(faces.size());
      for (unsigned int f = 0; f < faces.size(); ++f)
        {
          const FvFace<dim> &face = faces[f];
          const unsigned int l = face.cell[0], r = face.cell[1];
          out[f] = phi[f] - dt * alpha_of(face, space.centroid[l], space.centroid[r]) *
                              (p_new.local_element(r) - p_new.local_element(l));
        }
    };
    correct_inner(space.interior_faces, predicted.interior, flux.interior);
    correct_inner(space.mortar_faces, predicted.mortar, flux.mortar);
    flux.boundary = predicted.boundary;
    for (unsigned int f = 0; f < space.boundary_faces.size(); ++f)
      {
        const FvFace<dim> &face = space.boundary_faces[f];
        if (boundary_type(face.boundary_id) == FlowBoundary::outlet)
          flux.boundary[f] += dt * alpha_of(face, space.centroid[face.cell[0]], face.centroid) *
                              p_new.local_element(face.cell[0]);
      }

    // Divergence after the correction, relative to the largest gross flux.
    std::vector<double> net, gross;
    cell_flux_sums(space, flux, &net, &gross);
    double worst = 0, scale = 0;
    for (unsigned int i = 0; i < n_owned; ++i)
      {
        worst = std::max(worst, std::abs(net[i]));
        scale = std::max(scale, gross[i]);
      }
    worst = Utilities::MPI::max(worst, comm);
    scale = Utilities::MPI::max(scale, comm);
    last_max_divergence = scale > 0 ? worst / scale : 0;

    pressure = p_new;
    pressure.update_ghost_values();
    pressure_operators.compute_gradients(pressure, false);
    const auto &grad_new = pressure_operators.gradients();
    for (unsigned int d = 0; d < dim; ++d)
      {
        for (unsigned int i = 0; i < n_owned; ++i)
          velocity[d].local_element(i) -= dt * grad_new[i][d];
        velocity[d].update_ghost_values();
      }
  }

  template <int dim>
  FlowSummary
  IncompressibleFlowProblem<dim>::measure(const double               t,
                                          const double               dt,
                                          const std::vector<double> &u_previous) const
  {
    FlowSummary  s;
    const double mu = parameters.viscosity;
    // Wall torques: force on the wall ρν α_w (U_c − U_w) at the face centroid.
    for (const auto &[id, type] : parameters.boundaries)
      if (type == FlowBoundary::wall || type == FlowBoundary::moving_wall)
        s.torque[id] = 0;
    for (const FvFace<dim> &face : space.boundary_faces)
      {
        const FlowBoundary type = boundary_type(face.boundary_id);
        if (type != FlowBoundary::wall && type != FlowBoundary::moving_wall)
          continue;
        const unsigned int   i = face.cell[0];
        const Tensor<1, dim> d = face.centroid - space.centroid[i];
        const double alpha = mu * face.area_vector.norm_square() / (face.area_vector * d);
        // Rigid rotation carries no stress, so the traction is that of the
        // velocity relative to the wall's rigid rotation, which vanishes on
        // the wall: take that rotation at the cell's centroid.
        const Tensor<1, dim> w = walls.wall_velocity(face, t, space.centroid[i]);
        Tensor<1, dim>       force;
        for (unsigned int e = 0; e < dim; ++e)
          force[e] = alpha * (velocity[e].local_element(i) - w[e]);
        s.torque[face.boundary_id] += face.centroid[0] * force[1] - face.centroid[1] * force[0];
      }
    for (auto &[id, torque] : s.torque)
      torque = Utilities::MPI::sum(torque, comm);

    // Couette: u_θ = A r + B/r between the walls r = R1 (id 1) and R2 (id 0).
    double       reference_speed = 0;
    const double R1 = mesh_parameters.inner_radius, R2 = mesh_parameters.outer_radius;
    if (parameters.exact_solution == "couette")
      {
        auto omega_of_wall = [&](const types::boundary_id id, const bool on_rotor) {
          const FlowBoundary type = boundary_type(id);
          if (type == FlowBoundary::moving_wall)
            return walls.moving_wall_omega(id, t);
          if (type == FlowBoundary::wall && on_rotor)
            return mesh_omega(t);
          return 0.;
        };
        const bool   rotor_out = mesh_parameters.rotor_outside;
        const double w1 = omega_of_wall(BoundaryIds::inner_wall, !rotor_out);
        const double w2 = omega_of_wall(BoundaryIds::outer_wall, rotor_out);
        double A = (w2 * R2 * R2 - w1 * R1 * R1) / (R2 * R2 - R1 * R1);
        double B = (w1 - w2) * R1 * R1 * R2 * R2 / (R2 * R2 - R1 * R1);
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
            const Point<dim> &x = space.centroid[i];
            const double      r = std::hypot(x[0], x[1]);
            const double u_theta = (-x[1] * velocity[0].local_element(i) +
                                    x[0] * velocity[1].local_element(i)) / r;
            e += space.volume[i] * std::pow(u_theta - (A * r + B / r), 2);
            v += space.volume[i];
          }
        e = Utilities::MPI::sum(e, comm);
        v = Utilities::MPI::sum(v, comm);
        s.u_theta_error = std::sqrt(e / v) / std::max(reference_speed, 1e-300);
        s.exact_torque  = 4 * numbers::PI * mu * std::abs(B) * (dim == 3 ? mesh_parameters.height : 1.);
      }
    if (reference_speed == 0)
      reference_speed = std::max(std::abs(motion.omega(t)) * mesh_parameters.outer_radius, 1e-300);
    // Steadiness in polar components (u_r, u_θ, rest): a rotor cell moving
    // through a steady field sees its Cartesian components turn.
    double change = 0;
    auto   polar  = [&](const unsigned int i, const auto &component) {
      const Point<dim> &x = space.centroid[i];
      const double      r = std::max(std::hypot(x[0], x[1]), 1e-300);
      Tensor<1, dim>    p;
      p[0] = (x[0] * component(0) + x[1] * component(1)) / r;
      p[1] = (-x[1] * component(0) + x[0] * component(1)) / r;
      for (unsigned int d = 2; d < dim; ++d)
        p[d] = component(d);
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
    net   = Utilities::MPI::sum(net, comm);
    gross = Utilities::MPI::sum(gross, comm);
    s.interface_net_flux = gross > 0 ? std::abs(net) / gross : 0;
    s.max_divergence     = last_max_divergence;
    return s;
  }

  template <int dim>
  void
  IncompressibleFlowProblem<dim>::write_output(const double t)
  {
    for (unsigned int d = 0; d < 2; ++d)
      velocity_operators[d].compute_gradients(velocity[d], false);
    const auto u_theta = [this](const unsigned int i) {
      const Point<dim> &x = space.centroid[i];
      return (-x[1] * velocity[0].local_element(i) + x[0] * velocity[1].local_element(i)) /
             std::max(std::hypot(x[0], x[1]), 1e-300);
    };
    std::vector<CellField> fields;
    const char            *names[] = {"u_x", "u_y", "u_z"};
    for (unsigned int d = 0; d < dim; ++d)
      fields.emplace_back(names[d], [this, d](const unsigned int i) {
        return velocity[d].local_element(i);
      });
    fields.emplace_back("pressure", [this](const unsigned int i) {
      return parameters.density * pressure.local_element(i);
    });
    fields.emplace_back("u_theta", u_theta);
    fields.emplace_back("vorticity_z", [this](const unsigned int i) {
      return velocity_operators[1].gradients()[i][0] - velocity_operators[0].gradients()[i][1];
    });
    const std::string dir   = parameters.output_directory + "/";
    const auto        files = write_composite_vtu(space, fields, dir, output_count, t);
    on_root_collectively(comm, [&]() { pvd.add(t, files, dir + "solution.pvd"); });
    ++output_count;
  }

  template <int dim>
  FlowSummary
  IncompressibleFlowProblem<dim>::run(const ParameterHandler *echo)
  {
    TimerOutput timer(comm, pcout, TimerOutput::summary, TimerOutput::wall_times);
    {
      TimerOutput::Scope scope(timer, "setup");
      build_composite_mesh(mesh_parameters, mesh);
      space.setup();
      for (auto &ops : velocity_operators)
        ops.reinit();
      pressure_operators.reinit();
    }
    for (const auto &face : space.boundary_faces)
      boundary_type(face.boundary_id); // every boundary id must have a type
    walls.check_translations(space, comm);
    for (auto &v : velocity)
      space.initialize_vector(v);
    for (auto &v : velocity_old)
      space.initialize_vector(v);
    space.initialize_vector(pressure);
    flux.interior.assign(space.interior_faces.size(), 0.);
    flux.boundary.assign(space.boundary_faces.size(), 0.);
    flux.mortar.assign(space.mortar_faces.size(), 0.);

    CsvMonitor monitor;
    std::vector<std::string> columns = {"step", "time", "dt", "binding", "max_divergence",
                                        "interface_net_flux", "steadiness"};
    for (const auto &[id, type] : parameters.boundaries)
      if (type == FlowBoundary::wall || type == FlowBoundary::moving_wall)
        columns.push_back("torque_" + std::to_string(id));
    if (parameters.exact_solution == "couette")
      columns.push_back("u_theta_error");
    open_run_directory(comm, parameters.output_directory, echo, columns, monitor);
    pcout << "Gyre incompressible flow (" << parameters.method << "), " << dim
          << "D: " << mesh.stator.n_global_active_cells() << " stator + "
          << mesh.rotor.n_global_active_cells() << " rotor cells, "
          << Utilities::MPI::n_mpi_processes(comm) << " rank(s)\n";
    if (parameters.write_vtu)
      write_output(0.);

    double       t = 0, dt_sum = 0;
    unsigned int step = 0;
    RunSchedule  schedule(parameters);
    FlowSummary  summary;
    double       reference_speed = 0;
    for (const FvFace<dim> &face : space.boundary_faces)
      reference_speed = std::max(reference_speed,
                                 std::abs(motion.max_abs_omega(0, parameters.end_time)) *
                                   std::hypot(face.centroid[0], face.centroid[1]));
    reference_speed = Utilities::MPI::max(reference_speed, comm);
    double max_rotation_ratio = 0;
    std::vector<double> previous(dim * space.n_owned());
    while (!schedule.finished(t, step))
      {
        std::string binding;
        const double dt = choose_time_step(t, binding);
        AssertThrow(dt > 0 && std::isfinite(dt),
                    ExcMessage("no positive time step at t = " + std::to_string(t) + " s"));
        if (parameters.method == "rotor-stator")
          max_rotation_ratio =
            std::max(max_rotation_ratio, motion.max_abs_omega(t, t + dt) * space.interface_radius() *
                                           dt / space.min_interface_tangential_size());
        // Polar components at the cells' positions before the step.
        for (unsigned int i = 0; i < space.n_owned(); ++i)
          {
            const Point<dim> &x = space.centroid[i];
            const double      r = std::max(std::hypot(x[0], x[1]), 1e-300);
            const double ux = velocity[0].local_element(i), uy = velocity[1].local_element(i);
            previous[i]                  = (x[0] * ux + x[1] * uy) / r;
            previous[space.n_owned() + i] = (-x[1] * ux + x[0] * uy) / r;
            for (unsigned int d = 2; d < dim; ++d)
              previous[d * space.n_owned() + i] = velocity[d].local_element(i);
          }
        // The rotor is turned first, so that the whole step — prediction and
        // correction — sees the geometry of t_{n+1}, the time level of its
        // unknowns; the fluxes through the faces that moved are then
        // re-evaluated there. (Predicting on the geometry of t_n leaves an
        // O(ω Δt) lag in the steady state of a rotor.)
        {
          TimerOutput::Scope scope(timer, "rotation + interface rebuild");
          const double theta_old = motion.angle();
          const double theta     = motion.advance_to(t + dt);
          if (parameters.method == "rotor-stator")
            {
              space.set_rotor_angle(theta);
              step_rotation = theta - theta_old;
              refresh_moving_fluxes(step_rotation);
            }
        }
        {
          TimerOutput::Scope scope(timer, "prediction");
          predict_velocity(t + dt, dt);
        }
        {
          TimerOutput::Scope scope(timer, "pressure + correction");
          correct(t + dt, dt);
        }
        t = motion.time();
        ++step;
        dt_sum += dt;
        summary = measure(t, dt, previous);
        {
          // A speed far beyond every wall's (or not finite) means the run
          // is diverging: say which field, where and when, and stop before
          // anything of this step is written.
          const double speed_scale =
            std::max({std::abs(motion.omega(t)) * mesh_parameters.outer_radius,
                      reference_speed, 1e-300});
          double       worst = 0;
          unsigned int where = 0;
          std::string  field = "velocity";
          for (unsigned int i = 0; i < space.n_owned(); ++i)
            {
              double u2 = 0;
              for (unsigned int d = 0; d < dim; ++d)
                u2 += std::pow(velocity[d].local_element(i), 2);
              const double bad = std::isfinite(u2) && std::isfinite(pressure.local_element(i)) ?
                                   std::sqrt(u2) / speed_scale :
                                   std::numeric_limits<double>::max();
              if (bad > worst)
                {
                  worst = bad;
                  where = i;
                  field = std::isfinite(u2) ? (std::isfinite(pressure.local_element(i)) ?
                                                 "velocity" : "pressure") :
                                              "velocity";
                }
            }
          const double global_worst = Utilities::MPI::max(worst, comm);
          if (global_worst > 1e3)
            {
              std::ostringstream what;
              if (worst == global_worst)
                what << "the " << field << " diverges at step " << step << ", t = " << t
                     << " s, in the cell at (" << space.centroid[where] << ") m of the "
                     << (space.on_rotor[where] ? "rotor" : "stator") << " (|U| = "
                     << worst * speed_scale << " m/s); the last good output is in "
                     << parameters.output_directory;
              std::string message = what.str();
              // The rank that saw it tells the others.
              const unsigned int owner = Utilities::MPI::max(
                worst == global_worst ? Utilities::MPI::this_mpi_process(comm) : 0u, comm);
              message = Utilities::MPI::broadcast(comm, message, owner);
              AssertThrow(false, ExcMessage(message));
            }
        }
        // The limit that set Δt, as a number: 0 maximum, 1 CFL, 2 rotation,
        // 3 profile time, 4 end time.
        const double binding_code = binding == "maximum" ? 0 : binding == "cfl" ? 1 :
                                    binding == "rotation" ? 2 : binding == "profile" ? 3 : 4;
        std::vector<double> row = {double(step), t, dt, binding_code, summary.max_divergence,
                                   summary.interface_net_flux, summary.steadiness};
        for (const auto &[id, torque] : summary.torque)
          row.push_back(torque);
        if (parameters.exact_solution == "couette")
          row.push_back(summary.u_theta_error);
        monitor.row(row);
        for (const double tp : parameters.profile_times)
          if (std::abs(t - tp) <= 1e-9 * std::max(1., tp))
            write_profile(t);

        if (schedule.output_due(t, step))
          {
            TimerOutput::Scope scope(timer, "output");
            write_output(t);
          }
        if (schedule.progress_due(t, step))
          {
            pcout << schedule.progress_line(step, t, dt, binding) << std::setprecision(3)
                  << "  div " << summary.max_divergence << "  steady " << summary.steadiness;
            if (summary.u_theta_error >= 0)
              pcout << "  u_theta error " << summary.u_theta_error;
            pcout << std::setprecision(6) << std::endl;
          }
      }
    summary.max_rotation_ratio = max_rotation_ratio;
    summary.amg_builds         = amg_builds;
    pcout << "pressure: AMG hierarchy built " << amg_builds << " time(s) in " << step
          << " steps (the mortar couplings changed " << space.connectivity_version()
          << " times), " << std::setprecision(3)
          << (step ? double(pressure_iterations_sum) / step : 0.) << std::setprecision(6)
          << " CG iterations per step\n";
    summary.n_steps  = step;
    summary.time     = t;
    summary.profiles = profiles;
    summary.mean_dt = step ? dt_sum / step : 0;
    summary.n_cells = space.n_global();
    for (const auto &[id, torque] : summary.torque)
      pcout << "torque on boundary " << id << ": " << torque << " N m"
            << (dim == 2 ? "/m" : "")
            << (summary.exact_torque > 0 ?
                  " (exact " + std::to_string(summary.exact_torque) + ", relative error " +
                    std::to_string(std::abs(std::abs(torque) - summary.exact_torque) /
                                   summary.exact_torque) + ")" :
                  std::string())
            << "\n";
    return summary;
  }

  template class IncompressibleFlowProblem<2>;
  template class IncompressibleFlowProblem<3>;
} // namespace gyre
