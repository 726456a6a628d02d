#include <deal.II/base/timer.h>
#include <deal.II/base/utilities.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_solver.h>

#include <gyre/base/composite_output.h>
#include <gyre/base/csv_monitor.h>
#include <gyre/base/interruption.h>
#include <gyre/base/run_directory.h>
#include <gyre/base/timed_run.h>
#include <gyre/fv/bdf.h>
#include <gyre/fv/linear_solve.h>
#include <gyre/solver/run_schedule.h>
#include <gyre/solver/two_fluid.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <tuple>

namespace gyre
{
  namespace
  {
    template <int dim>
    using Coupling = typename ScalarOperators<dim>::FaceCoupling;

    /// Below this volume fraction a phase's momentum keeps this much mass
    /// and drag, so that its equation stays regular where it is absent.
    constexpr double alpha_floor = 1e-8;

    /// The two-point coefficient of a face between x_l and x_r.
    template <int dim>
    double
    two_point(const FvFace<dim> &face, const Point<dim> &xl, const Point<dim> &xr)
    {
      return two_point_coefficient(face.area_vector, xr - xl);
    }

    /// v minimising Σ_f (v·S_f − ψ_f)²/|S_f| over a cell's faces (M v = b)
    /// subject to v·S_b = ψ_b for each row (S_b, ψ_b): the KKT system by
    /// Gaussian elimination with partial pivoting. False if it is singular
    /// (constraints that are not independent).
    template <int dim>
    bool
    constrained_fit(const SymmetricTensor<2, dim>                        &M,
                    const Tensor<1, dim>                                 &b,
                    const std::vector<std::pair<Tensor<1, dim>, double>> &rows,
                    Tensor<1, dim>                                       &v)
    {
      const unsigned int  n = dim + rows.size();
      std::vector<double> A(n * n, 0.), x(n, 0.);
      double              scale = 0;
      for (unsigned int i = 0; i < dim; ++i)
        {
          for (unsigned int j = 0; j < dim; ++j)
            A[i * n + j] = M[i][j];
          x[i]  = b[i];
          scale = std::max(scale, std::abs(M[i][i]));
        }
      for (unsigned int c = 0; c < rows.size(); ++c)
        {
          // Rows of unit normals, scaled like M so that the pivots compare.
          const double area = rows[c].first.norm();
          for (unsigned int j = 0; j < dim; ++j)
            A[(dim + c) * n + j] = A[j * n + dim + c] = scale * rows[c].first[j] / area;
          x[dim + c] = scale * rows[c].second / area;
        }
      for (unsigned int col = 0; col < n; ++col)
        {
          unsigned int pivot = col;
          for (unsigned int r = col + 1; r < n; ++r)
            if (std::abs(A[r * n + col]) > std::abs(A[pivot * n + col]))
              pivot = r;
          if (!(std::abs(A[pivot * n + col]) > 1e-10 * scale))
            return false;
          if (pivot != col)
            {
              for (unsigned int j = 0; j < n; ++j)
                std::swap(A[col * n + j], A[pivot * n + j]);
              std::swap(x[col], x[pivot]);
            }
          for (unsigned int r = col + 1; r < n; ++r)
            {
              const double m = A[r * n + col] / A[col * n + col];
              for (unsigned int j = col; j < n; ++j)
                A[r * n + j] -= m * A[col * n + j];
              x[r] -= m * x[col];
            }
        }
      for (int r = n - 1; r >= 0; --r)
        {
          for (unsigned int j = r + 1; j < n; ++j)
            x[r] -= A[r * n + j] * x[j];
          x[r] /= A[r * n + r];
        }
      for (unsigned int j = 0; j < dim; ++j)
        v[j] = x[j];
      return true;
    }
  } // namespace

  void
  TwoFluidParameters::declare(ParameterHandler &prm)
  {
    prm.enter_subsection("Two-fluid");
    prm.declare_entry("Gravity",
                      "0, 0, 0",
                      Patterns::List(Patterns::Double(), 3, 3),
                      "g [m/s²] as x, y, z (in 2D the z component is ignored). The gas "
                      "is described by subsection Flow (density, viscosity, boundary "
                      "types, rotation method), the particles by subsection Particles.");
    prm.declare_entry("Momentum time scheme",
                      "bdf2",
                      Patterns::Selection("backward-euler|bdf2"),
                      "Time discretisation of both phases' momentum along each cell's "
                      "path: bdf2 (second order, backward Euler on the first step; the "
                      "explicit terms extrapolated to the new time), or backward-euler. "
                      "The volume fraction is always advanced by backward Euler.");
    prm.declare_entry("Momentum ILU fill",
                      "1",
                      Patterns::Integer(0, 5),
                      "Fill level of the ILU that preconditions each phase's momentum "
                      "(GMRES). Drum, first 30 s, sliding wall: 0 takes 18.4 GMRES "
                      "iterations per particle component and step and 24 s of momentum, "
                      "1 takes 12.6 and 19.5 s, 2 takes 10.3 and 18.6 s.");
    prm.declare_entry("Particle pressure force",
                      "alpha-part",
                      Patterns::Selection("alpha-part|whole"),
                      "What the particle-pressure force of each face carries. whole: "
                      "the whole difference of Π = P_p(α_p, q2p) + p_c(α_p), its q2p "
                      "part (∂P_p/∂q2p) ∇q2p included (design §3, the paper's "
                      "Appendix A), the α_p equation solved by Newton iterations. "
                      "alpha-part: ∂Π/∂α_p Δα_p alone, which loses the q2p part on "
                      "orthogonal faces (the version before; still the default "
                      "because with whole the V4 bed is packed 0.009 beyond its static "
                      "balance by its hot impact and still creeps at 9e-4 m/s at 3 s, "
                      "see doc/verification/v4-two-fluid.md).");
    prm.declare_entry("Diverging speed factor",
                      "50",
                      Patterns::Double(0),
                      "A two-fluid run stops as diverging, saying which field, where "
                      "and when, as soon as a speed of either phase or √q2p exceeds this "
                      "many times the run's speed scale max(ω R, √(|g| L)) (R the outer "
                      "radius, L the size of the domain). The settling drum's beads fall "
                      "at up to 1.4 m/s against a scale of 1.5 m/s; a runaway of q2p in "
                      "nearly empty cells reached 137 m/s and more.");
    prm.declare_entry("Preconditioner reuse",
                      "10",
                      Patterns::Integer(1),
                      "Steps over which one preconditioner of each system serves: the "
                      "algebraic multigrid of the pressure (CG), the ILUs of each "
                      "phase's momentum and of α_p (GMRES) and of q2p (BiCGStab). The "
                      "matrices change every step (α_p, Δt, and with rotor/stator the "
                      "mortar couplings), so an older preconditioner costs iterations, "
                      "never accuracy; each is rebuilt sooner when a solve takes more "
                      "than 1.5 times (+2) the iterations of the first solve after its "
                      "last build. "
                      "1: rebuild every step. (Drum, first 10 s, one core: 10 instead of 1 "
                      "takes rotor/stator from 20.4 to 15.4 s and the sliding wall from "
                      "17.7 to 11.5 s; the profiles agree to 6e-11.)");
    prm.leave_subsection();
  }

  void
  TwoFluidParameters::parse(ParameterHandler &prm)
  {
    gas.parse(prm);
    particles.parse(prm);
    prm.enter_subsection("Two-fluid");
    const auto g = Utilities::string_to_double(Utilities::split_string_list(prm.get("Gravity")));
    for (unsigned int d = 0; d < 3; ++d)
      gravity[d] = g[d];
    bdf2 = prm.get("Momentum time scheme") == "bdf2";
    preconditioner_reuse = prm.get_integer("Preconditioner reuse");
    momentum_ilu_fill    = prm.get_integer("Momentum ILU fill");
    whole_particle_pressure = prm.get("Particle pressure force") == "whole";
    diverging_speed_factor  = prm.get_double("Diverging speed factor");
    prm.leave_subsection();
    for (const auto &[id, type] : gas.boundaries)
      AssertThrow(type != FlowBoundary::outlet,
                  ExcMessage("boundary id " + std::to_string(id) +
                             ": the two-fluid solver has no outlet yet (walls, moving walls "
                             "and symmetry only)"));
  }

  template <int dim>
  TwoFluidProblem<dim>::TwoFluidProblem(const MeshParameters     &mp,
                                        const TwoFluidParameters &p,
                                        const MPI_Comm            comm)
    : mesh_parameters(mp)
    , parameters(p)
    , comm(comm)
    , pcout(std::cout, Utilities::MPI::this_mpi_process(comm) == 0)
    , mesh(comm)
    , space(mesh, comm)
    , operators(space)
    , motion(p.gas.rotor_omega)
    , walls(p.gas.boundaries, p.gas.wall_velocities, p.gas.wall_angular_velocities,
            p.gas.method == RotationMethod::rotor_stator, motion)
    , drag(p.particles.make_drag())
    , g0(p.particles.make_radial_distribution())
    , friction(p.particles.make_friction())
    , temperature(space, p.particles, &operators)
    , reconstruction(reconstruction_from_name(p.gas.reconstruction))
  {
    for (unsigned int d = 0; d < dim; ++d)
      gravity[d] = p.gravity[d];
    density = {{p.gas.density, p.particles.density}};
  }

  template <int dim>
  FlowBoundary
  TwoFluidProblem<dim>::boundary_type(const types::boundary_id id) const
  {
    return walls.type(id);
  }

  template <int dim>
  double
  TwoFluidProblem<dim>::mesh_omega(const double t) const
  {
    return walls.mesh_omega(t);
  }

  template <int dim>
  double
  TwoFluidProblem<dim>::wall_omega(const FvFace<dim> &face, const double t) const
  {
    return walls.wall_omega(face, t);
  }

  template <int dim>
  void
  TwoFluidProblem<dim>::relative_fluxes(const unsigned int k, const double t, FaceFluxes &out) const
  {
    walls.relative_fluxes(space, flux[k], t, out);
  }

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
        return 2 * parameters.gas.cfl / (rate + std::sqrt(rate * rate + 4 * b * parameters.gas.cfl));
      return rate > 0 ? parameters.gas.cfl / rate : std::numeric_limits<double>::max();
    };
    // A wall speeding up must not be outrun: a step c is admissible when
    // the walls' fastest sliding over [t, t + c] allows it. The step the
    // present speeds allow is the longest candidate; if it is not
    // admissible, the step its window allows is (that window lies inside),
    // and a few bisections (in log Δt) between the two find a longer one.
    const double remaining = parameters.gas.end_time - t;
    auto admissible = [&](const double c) { return cfl_step(t + std::min(c, remaining)) >= c; };
    double hi     = std::min(cfl_step(t), parameters.gas.max_dt);
    double cfl_dt = hi;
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
    double land = parameters.gas.end_time;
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
  TwoFluidProblem<dim>::evaluate_closures()
  {
    if (!parameters.with_particles)
      return; // K, μ_p, Π stay 0
    const auto  &pp = parameters.particles;
    const double cap = pp.alpha_max * (1 - 1e-10);
    // S_p:S_p of U_p^n for the friction viscosity, S_p = ∇U + ∇Uᵀ −
    // (2/3)(∇·U) I, from the cells' least-squares gradients of U^n turned
    // with the rotor (as the explicit stress sees it: unturned, a rigidly
    // turning packed ring would show a spurious strain). Without it μ_f
    // (with 8 q2p/(3 d_p²) alone under its root) grows without bound as
    // the agitation decays: a sheared layer at α_p = 0.55 then needed
    // Δt ≤ 0.004 s, a third of its CFL step, and a packed bed could hold
    // any compaction; with it the frictional shear stress is at most
    // sin φ p_c (times √2 |S|/√(S:S)), the Coulomb bound.
    // The kinetic viscosity's anisotropy factor sees the same S_p:S_p.
    std::vector<double> strain(space.n_local(), 0.);
    if (parameters.particles.friction != "none" || parameters.particles.kinetic_anisotropy)
      {
        const auto                  u = turned_velocity(solid);
        std::vector<Tensor<2, dim>> grad(space.n_local());
        for (unsigned int e = 0; e < dim; ++e)
          {
            operators.compute_gradients(u[e], false);
            for (unsigned int i = 0; i < space.n_local(); ++i)
              grad[i][e] = operators.gradients()[i]; // grad[i][e][d] = ∂U_e/∂x_d
          }
        for (unsigned int i = 0; i < space.n_local(); ++i)
          {
            Tensor<2, dim> S   = grad[i] + transpose(grad[i]);
            const double   div = trace(grad[i]);
            for (unsigned int d = 0; d < dim; ++d)
              S[d][d] -= 2. / 3. * div;
            strain[i] = scalar_product(S, S);
          }
      }
    for (unsigned int i = 0; i < space.n_local(); ++i)
      {
        const double a = std::clamp(alpha_p.local_element(i), 0., cap);
        const double q = std::max(q2p.local_element(i), pp.agitation_floor);
        Tensor<1, dim> vr;
        for (unsigned int d = 0; d < dim; ++d)
          vr[d] = velocity[solid][d].local_element(i) - velocity[gas][d].local_element(i);
        DragInputs din;
        din.alpha_p        = std::max(a, alpha_floor);
        din.rho_g          = density[gas];
        din.rho_p          = density[solid];
        din.d_p            = pp.diameter;
        din.mu_g           = parameters.gas.viscosity;
        din.relative_speed = std::max(std::sqrt(vr.norm_square() + 2 * q), 1e-10);
        inverse_tau[i]      = drag->evaluate(din).inverse_tau;
        drag_coefficient[i] = std::max(a, alpha_floor) * density[solid] * inverse_tau[i];

        const auto   rd = g0->evaluate(std::max(a, 1e-12));
        KineticTheoryInputs kin;
        kin.alpha_p     = std::max(a, alpha_floor);
        kin.rho_p       = density[solid];
        kin.d_p         = pp.diameter;
        kin.e_c         = pp.restitution;
        kin.q2p         = q;
        kin.g0          = rd.g0;
        kin.inverse_tau = inverse_tau[i];
        kin.shear_rate_squared = pp.kinetic_anisotropy ? strain[i] / 2 : 0.;
        const auto kt   = simonin_kinetic_theory(kin);
        FrictionInputs fin;
        fin.alpha_p     = a;
        fin.strain_norm = strain[i];
        fin.q2p         = q;
        fin.d_p         = pp.diameter;
        const auto fr   = friction->evaluate(fin);
        particle_viscosity[i] = kt.viscosity + fr.viscosity;
        particle_bulk_viscosity[i] = kt.bulk_viscosity;
        const ParticlePressure pi = particle_pressure_of(a, q);
        particle_pressure[i]  = pi.pressure;
        particle_stiffness[i] = pi.stiffness;
        kinetic_stiffness[i]  = pi.kinetic_stiffness;
        friction_pressure[i]  = pi.friction_pressure;
      }
  }

  template <int dim>
  typename TwoFluidProblem<dim>::ParticlePressure
  TwoFluidProblem<dim>::particle_pressure_of(const double alpha, const double agitation) const
  {
    const auto  &pp = parameters.particles;
    const double a  = std::clamp(alpha, 0., pp.alpha_max * (1 - 1e-10));
    const double q  = std::max(agitation, pp.agitation_floor);
    const double e  = pp.restitution;
    const auto   rd = g0->evaluate(std::max(a, 1e-12));
    // P_p = (2/3) α ρ q (1 + 2 α g0 (1 + e)) with the kinetic theory's α
    // floor (simonin_kinetic_theory() gives the same P_p), and its
    // derivative at fixed q2p.
    const double ak = std::max(a, alpha_floor);
    const double P  = 2. / 3. * ak * density[solid] * q * (1 + 2 * ak * rd.g0 * (1 + e));
    const double dP_kin =
      2. / 3. * density[solid] * q *
      (1 + 4 * a * rd.g0 * (1 + e) + 2 * a * a * rd.dg0_dalpha * (1 + e));
    FrictionInputs fin;
    fin.alpha_p     = a;
    fin.strain_norm = 0; // p_c depends on α_p alone
    fin.q2p         = q;
    fin.d_p         = pp.diameter;
    const auto fr   = friction->evaluate(fin);
    return {P + fr.pressure, dP_kin + fr.dpressure_dalpha, dP_kin, fr.pressure};
  }

  template <int dim>
  std::array<DistributedVector, dim>
  TwoFluidProblem<dim>::turned_velocity(const unsigned int k) const
  {
    return turned_velocity(k, velocity, step_rotation);
  }

  template <int dim>
  std::array<DistributedVector, dim>
  TwoFluidProblem<dim>::turned_velocity(
    const unsigned int                                        k,
    const std::array<std::array<DistributedVector, dim>, 2> &field,
    const double                                              angle) const
  {
    std::array<DistributedVector, dim> carried;
    for (unsigned int e = 0; e < dim; ++e)
      carried[e] = field[k][e];
    if (angle != 0)
      for (unsigned int i = 0; i < space.n_local(); ++i)
        if (space.on_rotor[i])
          {
            Tensor<1, dim> u;
            for (unsigned int e = 0; e < dim; ++e)
              u[e] = carried[e].local_element(i);
            u = RotorMotion::rotate<dim>(u, angle);
            for (unsigned int e = 0; e < dim; ++e)
              carried[e].local_element(i) = u[e];
          }
    return carried;
  }

  template <int dim>
  void
  TwoFluidProblem<dim>::predict(const unsigned int k, const double t, const double dt)
  {
    // ρ_k α_k (a0 Ũ + a1 U^n + a2 U^{n−1})/Δt + Σ_f M_f (Ũ_f − Ũ_c)
    //   − ∇·(μ_k ∇Ũ) + K Ũ = K U^n_other:
    // BDF2 along each cell's path (backward Euler on the first step: a0 = 1,
    // a1 = −1, a2 = 0); M_f = ρ_k α_k,upwind (U_k − W)·S, first-order upwind
    // in the matrix and the SOLU face value by deferred correction; two-point
    // viscous flux with the mean of the cells' viscosities. Second order in
    // time matters on the rotor: a rigid rotation is steady in the fixed
    // frame but turns in a rotor cell, where backward Euler would put an
    // O(ω Δt) tangential error on its centripetal acceleration.
    const double ratio = parameters.bdf2 && previous_dt > 0 ? dt / previous_dt : 0.;
    const BdfCoefficients bdf = bdf2_coefficients(ratio);
    const double          a0 = bdf.a0, a1 = bdf.a1, a2 = bdf.a2;
    const unsigned int n_owned = space.n_owned(), n_local = space.n_local();
    const unsigned int other   = 1 - k;
    std::vector<double> alpha(n_local), mu(n_local);
    for (unsigned int i = 0; i < n_local; ++i)
      {
        const double a = k == solid ? alpha_p.local_element(i) : 1 - alpha_p.local_element(i);
        alpha[i]       = std::max(a, alpha_floor);
        mu[i] = k == solid ? particle_viscosity[i] : alpha[i] * parameters.gas.viscosity;
      }
    FaceFluxes rel;
    relative_fluxes(k, t, rel);
    std::vector<double> diagonal(n_owned, 0.);
    std::array<std::vector<Coupling<dim>>, 2> coupling;
    for (unsigned int i = 0; i < n_owned; ++i)
      diagonal[i] = a0 * density[k] * alpha[i] * space.volume[i] / dt +
                    drag_coefficient[i] * space.volume[i];
    auto inner = [&](const std::vector<FvFace<dim>> &faces, const std::vector<double> &phi,
                     std::vector<Coupling<dim>> &out) {
      out.resize(faces.size());
      for (unsigned int f = 0; f < faces.size(); ++f)
        {
          const FvFace<dim> &face = faces[f];
          const unsigned int l = face.cell[0], r = face.cell[1];
          const double       M = density[k] * phi[f] * (phi[f] >= 0 ? alpha[l] : alpha[r]);
          const double       D = 0.5 * (mu[l] + mu[r]) *
                           two_point(face, space.centroid[l], space.centroid[r]);
          const double in_l = std::max(-M, 0.) + D, in_r = std::max(M, 0.) + D;
          out[f] = {in_l, -in_l, -in_r, in_r};
          if (l < n_owned)
            diagonal[l] += in_l;
          if (r < n_owned)
            diagonal[r] += in_r;
        }
    };
    inner(space.interior_faces, rel.interior, coupling[0]);
    inner(space.mortar_faces, rel.mortar, coupling[1]);
    std::vector<double> wall(space.boundary_faces.size(), 0.);
    for (unsigned int f = 0; f < space.boundary_faces.size(); ++f)
      {
        const FvFace<dim> &face = space.boundary_faces[f];
        const FlowBoundary type = boundary_type(face.boundary_id);
        const unsigned int i    = face.cell[0];
        const double D = mu[i] * two_point(face, space.centroid[i], face.centroid);
        if (type == FlowBoundary::wall || type == FlowBoundary::moving_wall)
          {
            wall[f] = D;
            diagonal[i] += D;
          }
      }
    // (The face couplings' diagonal parts are in `diagonal` already.)
    for (auto &faces : coupling)
      for (auto &c : faces)
        c.ll = c.rr = 0;
    operators.assemble_matrix(diagonal, coupling[0], coupling[1], matrix);
    // a_k of the pressure–velocity coupling: the time and drag parts of
    // the diagonal, a0 ρ_k α_k/Δt + K. With the forces of t_n in the
    // prediction (below) Ũ_k responds to them as A⁻¹ V f, which for a smooth
    // f is f/a_k with this a_k, not with the whole diagonal: taking the
    // whole diagonal would put back f/(a_k + convection + viscosity)
    // instead, and the pressure would amplify the difference every step.
    // The matrix's diagonal per volume less `minus` (none if empty), with
    // the ghost cells' values.
    auto ghosted_per_volume = [&](const std::vector<double> &minus, std::vector<double> &out) {
      DistributedVector r(space.get_partitioner());
      for (unsigned int i = 0; i < n_owned; ++i)
        r.local_element(i) = diagonal[i] / space.volume[i] - (minus.empty() ? 0. : minus[i]);
      r.update_ghost_values();
      out.resize(n_local);
      for (unsigned int i = 0; i < n_local; ++i)
        out[i] = r.local_element(i);
    };
    if (k == gas)
      {
        diagonal_per_volume[k].resize(n_local);
        for (unsigned int i = 0; i < n_local; ++i)
          diagonal_per_volume[k][i] = a0 * density[k] * alpha[i] / dt + drag_coefficient[i];
        if (steady_interpolation()) // convection and viscosity alone
          ghosted_per_volume(diagonal_per_volume[k], spatial_per_volume);
      }
    else
      {
        // A symmetry plane is a mirror: the particles' a_p counts the
        // coupling to the cell's mirror image, μ |S|/(2 d), as an interior
        // face of the same shape would. Without it the cells along the plane
        // have a smaller a_p than their neighbours, so a flow that should
        // not vary along the plane (a settling column) does: a column ten
        // cells wide between two such planes packed 0.006 unevenly across
        // its rows; with the mirror it equals the column one cell wide.
        std::vector<double> minus(n_owned, 0.);
        for (const FvFace<dim> &face : space.boundary_faces)
          if (boundary_type(face.boundary_id) == FlowBoundary::symmetry &&
              face.cell[0] < n_owned)
            minus[face.cell[0]] -= 0.5 * mu[face.cell[0]] *
                                   two_point(face, space.centroid[face.cell[0]], face.centroid) /
                                   space.volume[face.cell[0]];
        ghosted_per_volume(minus, diagonal_per_volume[k]);
      }
    const auto &ilu = momentum_ilu[k].get(
      matrix, TrilinosWrappers::PreconditionILU::AdditionalData(parameters.momentum_ilu_fill));
    // The stress is μ (∇U + ∇Uᵀ): the matrix holds ∇·(μ ∇U); the ∇·(μ ∇Uᵀ)
    // part is explicit, with the cells' least-squares gradients of U^n. It
    // matters where μ varies (a packed layer): without it a rigid rotation,
    // whose ∇U is antisymmetric, would be resisted by ∇μ·∇U.
    // Explicit terms see U^n on the mesh at t_{n+1}: on the rotor, U^n is
    // taken turned with its cell by the step's rotation (as for the moved
    // faces' fluxes). Unturned, a rigid rotation would show the rotor cells
    // a gradient with a symmetric part ω sin(ω Δt), a spurious strain that
    // the large frictional viscosity of a packed bed turns into a stress.
    //
    // With BDF2 the explicit terms take U extrapolated to t_n+1,
    // (1 + r) U^n − r U^{n−1} with r = Δt/Δt_prev (U^{n−1} turned by both
    // steps' rotations), so that they are second order too. Taken at U^n,
    // as backward Euler takes them, they left the surface of a bed settled
    // in the closed drum moving at 0.05-0.08 m/s at its 0.01 s step (0.003
    // m/s extrapolated).
    std::array<DistributedVector, dim> carried = turned_velocity(k);
    if (ratio > 0)
      {
        const std::array<DistributedVector, dim> before =
          turned_velocity(k, velocity_old, step_rotation + previous_rotation);
        for (unsigned int e = 0; e < dim; ++e)
          for (unsigned int i = 0; i < n_local; ++i)
            carried[e].local_element(i) = (1 + ratio) * carried[e].local_element(i) -
                                          ratio * before[e].local_element(i);
      }
    // The mass fluxes M_f, for the SOLU deferred correction.
    FaceFluxes mass_flux;
    if (reconstruction != Reconstruction::first_order)
      {
        auto mass = [&](const std::vector<FvFace<dim>> &faces, const std::vector<double> &phi,
                        std::vector<double> &out) {
          out.resize(faces.size());
          for (unsigned int f = 0; f < faces.size(); ++f)
            out[f] = density[k] * phi[f] *
                     (phi[f] >= 0 ? alpha[faces[f].cell[0]] : alpha[faces[f].cell[1]]);
        };
        mass(space.interior_faces, rel.interior, mass_flux.interior);
        mass(space.mortar_faces, rel.mortar, mass_flux.mortar);
        mass_flux.boundary.assign(space.boundary_faces.size(), 0.); // walls, symmetry
      }
    // SOLU minus upwind, Σ_f M_f (U_f,SOLU − U_f,upwind), explicit: from the
    // gradients just computed (the same unlimited ones as the stress's).
    std::array<std::vector<double>, dim> convective_correction;
    auto add_convective_correction = [&](const unsigned int e) {
      auto inside = [](types::boundary_id, const Point<dim> &, const double u) { return u; };
      std::vector<double> high(n_owned, 0.), low(n_owned, 0.);
      operators.add_convective_outflow(carried[e], mass_flux, reconstruction, inside, high);
      operators.add_convective_outflow(carried[e], mass_flux, Reconstruction::first_order, inside,
                                       low);
      convective_correction[e].resize(n_owned);
      for (unsigned int i = 0; i < n_owned; ++i)
        convective_correction[e][i] = high[i] - low[i];
    };
    std::vector<Tensor<2, dim>> grad_u(n_local);
    for (unsigned int e = 0; e < dim; ++e)
      {
        operators.compute_gradients(carried[e], false);
        for (unsigned int i = 0; i < n_local; ++i)
          grad_u[i][e] = operators.gradients()[i]; // grad_u[i][e][d] = ∂U_e/∂x_d
        if (reconstruction == Reconstruction::solu)
          add_convective_correction(e);
      }
    if (reconstruction == Reconstruction::solu_limited)
      for (unsigned int e = 0; e < dim; ++e)
        {
          operators.compute_gradients(carried[e], true);
          add_convective_correction(e);
        }
    // The rest of the stress, explicit too: the bulk part
    // (λ_k − (2/3) μ_k)(∇·U) I of Σ = μ (∇U + ∇Uᵀ) + (λ − (2/3) μ)(∇·U) I,
    // λ_p the collisional bulk viscosity, λ_g = 0.
    std::vector<double> bulk(n_local);
    for (unsigned int i = 0; i < n_local; ++i)
      bulk[i] = (k == solid ? particle_bulk_viscosity[i] : 0.) - 2. / 3. * mu[i];
    // The explicit rest of the stress, in a form that vanishes for a
    // uniform μ and a divergence-free phase flux (a single incompressible
    // phase), as its continuous counterpart does:
    //   ∇·(μ ∇Uᵀ) + ∇(b ∇·U) = ∇μ·∇Uᵀ + μ ∇(∇·U) + ∇(b ∇·U),
    // with ∇μ·∇Uᵀ from the faces' differences μ_f − μ_c and ∇·U the cell's
    // net volume flux Σ_f φ_k/V (mean over the face's two cells). Taking
    // ∇·(μ ∇Uᵀ) with the cells' least-squares gradients instead leaves an
    // O(1) residue wherever those are one-sided (walls, the interface): the
    // single-phase Couette flow then converged at order 1.6.
    // Plus the non-orthogonal part μ_f ∇U_f·k of the viscous flux, k = S − a d.
    std::vector<double> divergence_of(n_local, 0.);
    {
      std::vector<double> net;
      cell_flux_sums(space, flux[k], &net);
      DistributedVector dv(space.get_partitioner());
      for (unsigned int i = 0; i < n_owned; ++i)
        dv.local_element(i) = net[i] / space.volume[i];
      dv.update_ghost_values();
      for (unsigned int i = 0; i < n_local; ++i)
        divergence_of[i] = dv.local_element(i);
    }
    std::vector<Tensor<1, dim>> transpose_force(n_owned);
    for (const auto *faces : {&space.interior_faces, &space.mortar_faces})
      for (const FvFace<dim> &face : *faces)
        {
          const unsigned int l = face.cell[0], r = face.cell[1];
          const Tensor<2, dim> g    = 0.5 * (grad_u[l] + grad_u[r]);
          const double         mu_f = 0.5 * (mu[l] + mu[r]);
          const double D_f = 0.5 * (divergence_of[l] + divergence_of[r]);
          const double b_f = 0.5 * (bulk[l] * divergence_of[l] + bulk[r] * divergence_of[r]);
          const Tensor<1, dim> k_vec =
            face.area_vector -
            two_point(face, space.centroid[l], space.centroid[r]) *
              (space.centroid[r] - space.centroid[l]);
          // (μ ∇Uᵀ)·S, component d: μ Σ_e ∂U_e/∂x_d S_e.
          const Tensor<1, dim> transposed = face.area_vector * g;
          const Tensor<1, dim> common     = mu_f * (g * k_vec) + b_f * face.area_vector;
          if (l < n_owned)
            transpose_force[l] +=
              common + (mu_f - mu[l]) * transposed + mu[l] * D_f * face.area_vector;
          if (r < n_owned)
            transpose_force[r] -=
              common + (mu_f - mu[r]) * transposed + mu[r] * D_f * face.area_vector;
        }
    for (const FvFace<dim> &face : space.boundary_faces)
      {
        // Every boundary face closes the cell's Σ_f S_f of the gradient
        // terms with the cell's own values (μ_f = μ_c there).
        const unsigned int i = face.cell[0];
        transpose_force[i] += (mu[i] + bulk[i]) * divergence_of[i] * face.area_vector;
      }
    // Whether any rank has a symmetry plane (the matrix's compress() below
    // is collective, so all ranks must agree on calling it).
    bool any_symmetry = false;
    for (const FvFace<dim> &face : space.boundary_faces)
      any_symmetry |= boundary_type(face.boundary_id) == FlowBoundary::symmetry;
    any_symmetry = Utilities::MPI::logical_or(any_symmetry, comm);
    unsigned int most = 0; // GMRES iterations, the most over the components
    for (unsigned int d = 0; d < dim; ++d)
      {
        DistributedVector rhs(space.get_partitioner());
        // The symmetry planes' normal stress on component d: its own part,
        // D n_d² U_d, in the matrix (for this component only), the other
        // components' part explicit.
        std::vector<std::pair<unsigned int, double>> symmetry_diagonal;
        for (unsigned int i = 0; i < n_owned; ++i)
          rhs.local_element(i) =
            space.volume[i] *
              (-density[k] * alpha[i] / dt *
                 (a1 * velocity[k][d].local_element(i) + a2 * velocity_old[k][d].local_element(i)) +
               drag_coefficient[i] * velocity[other][d].local_element(i) +
               (k == gas ? cell_force(gas, i)[d] : 0.)) +
            transpose_force[i][d] -
            (convective_correction[d].empty() ? 0. : convective_correction[d][i]);
        for (unsigned int f = 0; f < space.boundary_faces.size(); ++f)
          {
            const FvFace<dim> &face = space.boundary_faces[f];
            const unsigned int i    = face.cell[0];
            if (wall[f] > 0)
              rhs.local_element(i) +=
                wall[f] * walls.wall_velocity(face, t, face.centroid)[d];
            else if (boundary_type(face.boundary_id) == FlowBoundary::symmetry)
              {
                // No normal velocity on the plane: the viscous flux
                // D (U·n) n, D = μ |S|/d. Explicit as a whole it is a
                // penalty of strength 2 D against a diagonal of about 3 D
                // where the viscosity dominates (a packed bed's friction):
                // a sliding of a bed along such a plane then grew tenfold
                // in 0.01 s. Implicit in U_d, it only damps.
                const Tensor<1, dim> n = face.area_vector / face.area_vector.norm();
                Tensor<1, dim>       u;
                for (unsigned int e = 0; e < dim; ++e)
                  u[e] = velocity[k][e].local_element(i);
                const double D = mu[i] * two_point(face, space.centroid[i], face.centroid);
                rhs.local_element(i) -= D * (u * n - u[d] * n[d]) * n[d];
                symmetry_diagonal.emplace_back(i, D * n[d] * n[d]);
              }
          }
        const auto add_symmetry_diagonal = [&](const double sign) {
          if (!any_symmetry)
            return;
          for (const auto &[i, D] : symmetry_diagonal)
            matrix.add(space.get_partitioner()->local_to_global(i),
                       space.get_partitioner()->local_to_global(i),
                       sign * D);
          matrix.compress(VectorOperation::add);
        };
        add_symmetry_diagonal(1.);
        predicted[k][d].reinit(space.get_partitioner());
        for (unsigned int i = 0; i < n_owned; ++i)
          predicted[k][d].local_element(i) = carried[d].local_element(i); // guess
        // The particles' target is relative to the larger of |b| and
        // |diag(A) U_guess|, the size of the terms that cancel where a dilute
        // phase's viscous couplings dominate its row: relative to |b| alone
        // it fell below round-off there, and GMRES stopped with "loss of
        // precision" (a settling column with symmetry sides, at 0.97 s).
        double scale = 0;
        if (k == solid)
          {
            for (unsigned int i = 0; i < n_owned; ++i)
              scale += std::pow(diagonal[i] * predicted[k][d].local_element(i), 2);
            scale = std::sqrt(Utilities::MPI::sum(scale, comm));
          }
        const unsigned int it =
          krylov_solve<TrilinosWrappers::SolverGMRES>(k == gas ? "gas momentum" :
                                                                 "particle momentum",
                                                      t, matrix, rhs, predicted[k][d], ilu,
                                                      parameters.gas.solver_tolerance,
                                                      parameters.gas.solver_max_iterations,
                                                      scale, [&]() {
                                                        momentum_ilu[k].rebuild(
                                                          matrix,
                                                          TrilinosWrappers::PreconditionILU::
                                                            AdditionalData(
                                                              parameters.momentum_ilu_fill));
                                                      });
        add_symmetry_diagonal(-1.);
        momentum_iterations[k] += it;
        most = std::max(most, it);
      }
    momentum_ilu[k].record(most);
  }

  namespace
  {
    /// ∂Π/∂α_p on a face: for the frictional p_c(α_p) the secant
    /// (p_c,r − p_c,l)/(α_r − α_l), so that its Δα term is the exact
    /// difference Δp_c that holds a packed bed up (the tangents' mean where
    /// Δα is too small to divide by); for the kinetic P_p, which depends on
    /// q2p too, the mean of the tangents at fixed q2p (a secant would divide
    /// a difference of q2p by one of α_p).
    double
    face_stiffness(const double dalpha,
                   const double pc_l,
                   const double pc_r,
                   const double friction_tangent_l,
                   const double friction_tangent_r,
                   const double kinetic_l,
                   const double kinetic_r)
    {
      const double friction_slope = std::abs(dalpha) > 1e-12 ?
                                      std::max((pc_r - pc_l) / dalpha, 0.) :
                                      0.5 * (friction_tangent_l + friction_tangent_r);
      return friction_slope + 0.5 * (kinetic_l + kinetic_r);
    }
  } // namespace

  template <int dim>
  typename TwoFluidProblem<dim>::FaceCoefficients
  TwoFluidProblem<dim>::face_coefficients(const unsigned int l, const unsigned int r) const
  {
    // The partial elimination of eliminate_drag() done with the face's own
    // a_k, K and α_k (means of the two cells): then G_k = c_k ρ_g + π_k α_p
    // (ρ_p − ρ_g) holds on the face itself, and a bed in discrete static
    // balance (Δp = ρ_g g·Δx, ΔΠ = α_p,f (ρ_p − ρ_g) g·Δx) has no flux of
    // either phase through it.
    FaceCoefficients c;
    const double ag = 0.5 * (diagonal_per_volume[gas][l] + diagonal_per_volume[gas][r]);
    const double ap = 0.5 * (diagonal_per_volume[solid][l] + diagonal_per_volume[solid][r]);
    const double K  = 0.5 * (drag_coefficient[l] + drag_coefficient[r]);
    const double as = 0.5 * (alpha_p.local_element(l) + alpha_p.local_element(r));
    const double a_g = 1 - as, det = ag * ap - K * K;
    c.alpha           = {{a_g, as}};
    c.pressure        = {{(ap * a_g + K * as) / det, (K * a_g + ag * as) / det}};
    c.gravity         = {{(ap * density[gas] * a_g + K * density[solid] * as) / det,
                          (K * density[gas] * a_g + ag * density[solid] * as) / det}};
    c.particle_pressure = {{K / det, ag / det}};
    c.stiffness = face_stiffness(alpha_p.local_element(r) - alpha_p.local_element(l),
                                 friction_pressure[l], friction_pressure[r],
                                 particle_stiffness[l] - kinetic_stiffness[l],
                                 particle_stiffness[r] - kinetic_stiffness[r],
                                 kinetic_stiffness[l], kinetic_stiffness[r]);
    return c;
  }

  template <int dim>
  double
  TwoFluidProblem<dim>::particle_pressure_force(const unsigned int                 l,
                                                const unsigned int                 r,
                                                const double                       a,
                                                const Tensor<1, dim>              &kvec,
                                                const std::vector<Tensor<1, dim>> &grad_pi) const
  {
    // The whole difference of Π = P_p(α_p, q2p) + p_c(α_p) between the
    // cells. Its α_p part, ∂Π/∂α_p (α_r − α_l), comes back implicit in
    // transport_alpha(); the rest, (∂P_p/∂q2p) Δq2p, is the force by which a
    // heated layer pushes particles away from itself. A face that carried
    // ∂Π/∂α_p Δα_p alone lost it wherever the mesh is orthogonal.
    // (The non-orthogonal part with the mean of the cells' least-squares
    // ∇Π: the settled drum's spurious circulation drops from 0.0050 to
    // 0.0040 m/s with it.)
    const double difference =
      parameters.whole_particle_pressure ?
        particle_pressure[r] - particle_pressure[l] :
        face_stiffness(alpha_p.local_element(r) - alpha_p.local_element(l), friction_pressure[l],
                       friction_pressure[r], particle_stiffness[l] - kinetic_stiffness[l],
                       particle_stiffness[r] - kinetic_stiffness[r], kinetic_stiffness[l],
                       kinetic_stiffness[r]) *
          (alpha_p.local_element(r) - alpha_p.local_element(l));
    return a * difference + 0.5 * (grad_pi[l] + grad_pi[r]) * kvec;
  }

  template <int dim>
  bool
  TwoFluidProblem<dim>::steady_interpolation() const
  {
    return !parameters.with_particles && parameters.gas.momentum_interpolation == "steady";
  }

  template <int dim>
  double
  TwoFluidProblem<dim>::interpolation_memory(const unsigned int l, const unsigned int r) const
  {
    // The face flux after the correction is φ = Ū_f·S − c_f (compact ∇p)·S,
    // so its difference from the interpolated cell velocities is
    // φ − U_f·S = c_f G with G the difference between the cells' and the
    // face's pressure gradients (O(h²) where p is smooth), c_f = 1/a_t. A
    // steady state then depends on Δt through c_f. Carrying β (φ^n − U^n_f·S)
    // into the next step's flux makes the steady difference c_f G/(1 − β);
    // β = 1 − a_s/a_t gives 1/a_s. The memory decays as β^n, so over
    // Δt/(1 − β) = a0 ρ/a_s, a time of the flow, not of the step. Where
    // a_s ≥ a_t (large steps) β = 0 and the coefficient stays 1/a_t; β is
    // at most 0.99 (a flow at rest without viscosity has a_s = 0).
    if (!steady_interpolation() || spatial_per_volume.empty())
      return 0;
    const double at = 0.5 * (diagonal_per_volume[gas][l] + diagonal_per_volume[gas][r]);
    const double as = 0.5 * (spatial_per_volume[l] + spatial_per_volume[r]);
    return std::clamp(1 - as / at, 0., 0.99);
  }

  template <int dim>
  void
  TwoFluidProblem<dim>::eliminate_drag()
  {
    // Partial elimination, per cell and component: with a_k the diagonal
    // of phase k's matrix per volume (drag K included), the corrected
    // velocities satisfy
    //   a_g U_g − K U_p = a_g Ũ_g − K U_p^n + f_g,
    //   a_p U_p − K U_g = a_p Ũ_p − K U_g^n + f_p,
    // so that the drag acts on the new velocities of both phases. Solved
    // for the forces f_k = ρ_k α_k g − α_k ∇p (− ∇Π for the particles):
    //   U_k = Ū_k + G_k g − c_k ∇p − π_k ∇Π,
    // with Ū_k the solution for f = 0.
    const unsigned int n_local = space.n_local();
    for (unsigned int i = 0; i < n_local; ++i)
      {
        const double ag = diagonal_per_volume[gas][i], ap = diagonal_per_volume[solid][i];
        const double K   = drag_coefficient[i];
        const double det = ag * ap - K * K;
        for (unsigned int d = 0; d < dim; ++d)
          {
            const double bg = ag * predicted[gas][d].local_element(i) -
                              K * velocity[solid][d].local_element(i);
            const double bp = ap * predicted[solid][d].local_element(i) -
                              K * velocity[gas][d].local_element(i);
            eliminated[gas][d][i]   = (ap * bg + K * bp) / det;
            eliminated[solid][d][i] = (K * bg + ag * bp) / det;
          }
        // The prediction saw the forces of t_n as cells see them; their
        // response (linear in them) comes off, so that Ū_k is force-free
        // and the faces put back the forces as they see them.
        const Tensor<1, dim> f = cell_force(gas, i);
        for (unsigned int d = 0; d < dim; ++d)
          {
            eliminated[gas][d][i] -= ap * f[d] / det;
            eliminated[solid][d][i] -= K * f[d] / det;
          }
      }
  }

  template <int dim>
  void
  TwoFluidProblem<dim>::refresh_moved_fluxes()
  {
    // The rotor turned by step_rotation. Its interior faces turned with
    // their cells, and so did the cells' velocities (a flow steady in
    // either frame carries its velocity with the turning cell): U·S is the
    // same through them, and their fluxes are kept as they are. The mortar
    // faces are new: their fluxes are those the correction would give them
    // with the current fields, the interpolated velocity (each rotor cell's
    // turned with it) with the momentum interpolation's pressure part
    //   φ_k = U_k,f·S + c_k,f [∇p_f·S − (a Δp + ∇p_f·k)]
    //             + π_k,f [∇Π_f·S − (a ΔΠ + ∇Π_f·k)],
    // with the coefficients and the Π of the last step (both of its terms
    // then measure the same field). (Plain interpolation, and
    // rotor faces re-evaluated by it, doubled the air Couette flow's error
    // by rotor/stator against the sliding wall.)
    const bool rhie_chow = !diagonal_per_volume[gas].empty();
    std::vector<Tensor<1, dim>> grad_p, grad_pi;
    if (rhie_chow)
      {
        operators.compute_gradients(pressure, false);
        grad_p = operators.gradients();
        if (parameters.with_particles)
          grad_pi = particle_pressure_gradient_now();
        else
          grad_pi.assign(space.n_local(), Tensor<1, dim>());
      }
    const unsigned int n_phases = parameters.with_particles ? 2 : 1;
    for (unsigned int k = 0; k < n_phases; ++k)
      {
        flux[k].mortar.resize(space.mortar_faces.size());
        for (unsigned int f = 0; f < space.mortar_faces.size(); ++f)
          {
            const FvFace<dim> &face = space.mortar_faces[f];
            const unsigned int l = face.cell[0], r = face.cell[1];
            const double       wl =
              interpolation_weight(face.centroid, space.centroid[l], space.centroid[r]);
            Tensor<1, dim>     u;
            for (const unsigned int c : {l, r})
              {
                Tensor<1, dim> uc;
                for (unsigned int d = 0; d < dim; ++d)
                  uc[d] = velocity[k][d].local_element(c);
                if (space.on_rotor[c])
                  uc = RotorMotion::rotate<dim>(uc, step_rotation);
                u += (c == l ? wl : 1 - wl) * uc;
              }
            double phi = u * face.area_vector;
            if (rhie_chow)
              {
                const FaceCoefficients fc = face_coefficients(l, r);
                const double           a  = two_point(face, space.centroid[l], space.centroid[r]);
                const Tensor<1, dim>   kvec =
                  face.area_vector - a * (space.centroid[r] - space.centroid[l]);
                // (The gas alone with the steady interpolation: the cells'
                // ∇p is that of their force, ρ g − f.)
                auto cell_gradient = [&](const unsigned int c) {
                  return k == gas && !fitted_force.empty() ?
                           Tensor<1, dim>(density[gas] * gravity - cell_force(gas, c)) :
                           grad_p[c];
                };
                const Tensor<1, dim> gp  = wl * cell_gradient(l) + (1 - wl) * cell_gradient(r);
                const Tensor<1, dim> gpi = wl * grad_pi[l] + (1 - wl) * grad_pi[r];
                // With the steady interpolation the coefficient is the
                // steady one, c_f/(1 − β), that solve_pressure() gives
                // these faces.
                const double c =
                  fc.pressure[k] / (k == gas && steady_interpolation() ? 1 - interpolation_memory(l, r) : 1.);
                phi += c *
                       (gp * face.area_vector -
                        (a * (pressure.local_element(r) - pressure.local_element(l)) +
                         0.5 * (grad_p[l] + grad_p[r]) * kvec));
                phi += fc.particle_pressure[k] *
                       (gpi * face.area_vector - particle_pressure_force(l, r, a, kvec, grad_pi));
              }
            flux[k].mortar[f] = phi;
          }
      }
  }

  template <int dim>
  Tensor<1, dim>
  TwoFluidProblem<dim>::cell_force(const unsigned int k, const unsigned int i) const
  {
    if (k == gas && !fitted_force.empty())
      return space.on_rotor[i] && step_rotation != 0 ?
               RotorMotion::rotate<dim>(fitted_force[i], step_rotation) :
               fitted_force[i];
    const double a  = alpha_p.local_element(i);
    const double ak = k == solid ? a : 1 - a;
    Tensor<1, dim> f = density[k] * ak * gravity - ak * pressure_gradient[i];
    if (k == solid)
      f -= particle_pressure_gradient[i];
    return f;
  }

  template <int dim>
  void
  TwoFluidProblem<dim>::compute_force_gradients()
  {
    // Least-squares cell gradients of p and Π at t_n.
    operators.compute_gradients(pressure, false);
    pressure_gradient = operators.gradients();
    if (!parameters.with_particles)
      {
        particle_pressure_gradient.assign(space.n_local(), Tensor<1, dim>());
        return;
      }
    particle_pressure_gradient = particle_pressure_gradient_now();
  }

  template <int dim>
  std::vector<Tensor<1, dim>>
  TwoFluidProblem<dim>::particle_pressure_gradient_now()
  {
    DistributedVector pi(space.get_partitioner());
    for (unsigned int i = 0; i < space.n_owned(); ++i)
      pi.local_element(i) = particle_pressure[i];
    pi.update_ghost_values();
    operators.compute_gradients(pi, false);
    return operators.gradients();
  }

  template <int dim>
  void
  TwoFluidProblem<dim>::solve_pressure(const double t, const double dt)
  {
    (void)dt;
    // φ̂_k = Ũ_k,f·S + r_k,f (ρ_k α_k,f g·S − α_k,f ∇p^n_f·k) − π_k,f (a_f ΔΠ^n + ∇Π^n_f·k),
    // φ_k = φ̂_k − r_k,f α_k,f a_f (p_r − p_l), Σ_k α_k,f φ_k = 0.
    const unsigned int n_owned = space.n_owned();
    const auto        &part    = *space.get_partitioner();
    const std::vector<Tensor<1, dim>> &grad_p  = pressure_gradient;
    const std::vector<Tensor<1, dim>> &grad_pi = particle_pressure_gradient;
    std::array<FaceFluxes, 2> hat;
    std::vector<double>       coefficient_interior(space.interior_faces.size()),
      coefficient_mortar(space.mortar_faces.size());
    std::vector<double> divergence(n_owned, 0.), gross(n_owned, 0.);
    // The gas's U^n as the cells carry it to t_n+1 (turned on the rotor),
    // for the memory of the momentum interpolation (interpolation_memory()).
    std::vector<Tensor<1, dim>> carried_gas;
    const bool with_memory = steady_interpolation() &&
                             flux[gas].interior.size() == space.interior_faces.size() &&
                             flux[gas].mortar.size() == space.mortar_faces.size();
    memory_flux.interior.assign(space.interior_faces.size(), 0.);
    memory_flux.mortar.assign(space.mortar_faces.size(), 0.);
    if (with_memory)
      {
        carried_gas.resize(space.n_local());
        for (unsigned int i = 0; i < space.n_local(); ++i)
          {
            for (unsigned int d = 0; d < dim; ++d)
              carried_gas[i][d] = velocity[gas][d].local_element(i);
            if (space.on_rotor[i] && step_rotation != 0)
              carried_gas[i] = RotorMotion::rotate<dim>(carried_gas[i], step_rotation);
          }
      }
    const bool moving_mortar = with_memory && parameters.gas.method == RotationMethod::rotor_stator;
    // The pressure coefficient of the flux's implicit compact part.
    auto implicit_coefficient = [&](const int kind, const unsigned int l, const unsigned int r,
                                    const unsigned int k) {
      const double c_f = face_coefficients(l, r).pressure[k];
      return kind == 1 && moving_mortar && k == gas ? c_f / (1 - interpolation_memory(l, r)) :
                                                      c_f;
    };
    auto inner = [&](const std::vector<FvFace<dim>> &faces, const int kind) {
      auto &c = kind == 0 ? coefficient_interior : coefficient_mortar;
      for (unsigned int k = 0; k < 2; ++k)
        (kind == 0 ? hat[k].interior : hat[k].mortar).assign(faces.size(), 0.);
      for (unsigned int f = 0; f < faces.size(); ++f)
        {
          const FvFace<dim> &face = faces[f];
          const unsigned int l = face.cell[0], r = face.cell[1];
          const double wl =
            interpolation_weight(face.centroid, space.centroid[l], space.centroid[r]);
          const double a  = two_point(face, space.centroid[l], space.centroid[r]);
          const Tensor<1, dim> kvec =
            face.area_vector - a * (space.centroid[r] - space.centroid[l]);
          c[f]          = 0;
          double volume = 0;
          const FaceCoefficients fc = face_coefficients(l, r);
          for (unsigned int k = 0; k < 2; ++k)
            {
              const double alpha_f = fc.alpha[k];
              const double c_f = fc.pressure[k], G_f = fc.gravity[k],
                           P_f = fc.particle_pressure[k];
              Tensor<1, dim> u;
              for (unsigned int d = 0; d < dim; ++d)
                u[d] = wl * eliminated[k][d][l] + (1 - wl) * eliminated[k][d][r];
              double phi = u * face.area_vector + G_f * (gravity * face.area_vector) -
                           c_f * (0.5 * (grad_p[l] + grad_p[r]) * kvec);
              // The particle pressure, the whole ΔΠ of t_n: explicit here;
              // its α_p part is made implicit in the α_p equation, its q2p
              // part stays explicit.
              phi -= P_f * particle_pressure_force(l, r, a, kvec, grad_pi);
              if (k == gas && with_memory)
                {
                  if (kind == 1 && moving_mortar)
                    {
                      // The mortar faces of a turning rotor are new every
                      // step and have no history. Their steady coefficient
                      // c_e = c_f/(1 − β) is taken implicitly instead (the
                      // Laplacian's below), with the explicit rest
                      // (c_e − c_f)(∇p^n_f·S − ∇p^n_f·k) that makes
                      // φ − U_f·S = c_e (∇p_f·S − a Δp − ∇p_f·k) when steady.
                      // (As memory, the compact part explicit with p^n
                      // outweighed the implicit c_f up to 9 times: the flux
                      // oscillated from step to step where the rotor turns
                      // by half a cell per step.)
                      const double extra = c_f / (1 - interpolation_memory(l, r)) - c_f;
                      const Tensor<1, dim> gp =
                        wl * (density[gas] * gravity - cell_force(gas, l)) +
                        (1 - wl) * (density[gas] * gravity - cell_force(gas, r));
                      const double m = extra * (gp * face.area_vector -
                                                0.5 * (grad_p[l] + grad_p[r]) * kvec);
                      memory_flux.mortar[f] = m;
                      phi += m;
                    }
                  else if (const double beta = interpolation_memory(l, r); beta != 0)
                    {
                      const Tensor<1, dim> u_old = wl * carried_gas[l] + (1 - wl) * carried_gas[r];
                      const double phi_old =
                        (kind == 0 ? flux[gas].interior : flux[gas].mortar)[f];
                      const double m = beta * (phi_old - u_old * face.area_vector);
                      (kind == 0 ? memory_flux.interior : memory_flux.mortar)[f] = m;
                      phi += m;
                    }
                }
              (kind == 0 ? hat[k].interior : hat[k].mortar)[f] = phi;
              volume += alpha_f * phi;
              c[f] += alpha_f * implicit_coefficient(kind, l, r, k) * a;
            }
          if (l < n_owned)
            {
              divergence[l] += volume;
              gross[l] += std::abs(volume);
            }
          if (r < n_owned)
            {
              divergence[r] -= volume;
              gross[r] += std::abs(volume);
            }
        }
    };
    inner(space.interior_faces, 0);
    inner(space.mortar_faces, 1);
    for (unsigned int k = 0; k < 2; ++k)
      hat[k].boundary.assign(space.boundary_faces.size(), 0.);
    // Outlets (p = 0 outside): φ_k = Ū_k·S + G_k g·S + c_k a_b p_c with the
    // cell's coefficients; walls and symmetry planes carry the wall's flux.
    std::vector<double> outlet_coefficient(space.boundary_faces.size(), 0.);
    bool                has_outlet = false;
    for (unsigned int f = 0; f < space.boundary_faces.size(); ++f)
      {
        const FvFace<dim> &face = space.boundary_faces[f];
        const FlowBoundary type = boundary_type(face.boundary_id);
        const unsigned int i    = face.cell[0];
        const double       w    = wall_omega(face, t) * face.axial_moment;
        double             volume = 0;
        const FaceCoefficients fc = face_coefficients(i, i);
        for (unsigned int k = 0; k < 2; ++k)
          {
            if (type == FlowBoundary::outlet)
              {
                Tensor<1, dim> u;
                for (unsigned int d = 0; d < dim; ++d)
                  u[d] = eliminated[k][d][i];
                hat[k].boundary[f] =
                  u * face.area_vector + fc.gravity[k] * (gravity * face.area_vector);
                outlet_coefficient[f] +=
                  fc.alpha[k] * fc.pressure[k] * two_point(face, space.centroid[i], face.centroid);
              }
            else
              hat[k].boundary[f] = type == FlowBoundary::symmetry ? 0. : w;
            volume += fc.alpha[k] * hat[k].boundary[f];
          }
        has_outlet |= type == FlowBoundary::outlet;
        divergence[i] += volume;
        gross[i] += std::abs(volume);
      }
    has_outlet = Utilities::MPI::logical_or(has_outlet, comm);

    // The Laplacian of the face coefficients (symmetric); without an outlet
    // one cell pinned.
    {
      std::array<std::vector<Coupling<dim>>, 2> coupling;
      std::vector<double>                       diagonal(n_owned, 0.);
      for (unsigned int f = 0; f < space.boundary_faces.size(); ++f)
        diagonal[space.boundary_faces[f].cell[0]] += outlet_coefficient[f];
      for (unsigned int kind = 0; kind < 2; ++kind)
        {
          const auto &faces = kind == 0 ? space.interior_faces : space.mortar_faces;
          const auto &c     = kind == 0 ? coefficient_interior : coefficient_mortar;
          coupling[kind].resize(faces.size());
          for (unsigned int f = 0; f < faces.size(); ++f)
            coupling[kind][f] = {c[f], -c[f], -c[f], c[f]};
        }
      operators.assemble_matrix(diagonal, coupling[0], coupling[1], matrix);
    }
    if (!has_outlet && part.in_local_range(0))
      matrix.add(0, 0, matrix.diag_element(0));
    matrix.compress(VectorOperation::add);

    DistributedVector rhs(space.get_partitioner()), p_new(space.get_partitioner());
    for (unsigned int i = 0; i < n_owned; ++i)
      {
        rhs.local_element(i)   = -divergence[i];
        p_new.local_element(i) = pressure.local_element(i);
      }
    TrilinosWrappers::PreconditionAMG::AdditionalData data;
    data.elliptic = true;
    const auto &amg = pressure_amg.get(matrix, data);
    // The divergence is made small against the largest gross volume flux
    // of a cell, max Σ_f |Σ_k α_k φ_k|: in a steady state the predicted
    // fluxes are nearly divergence-free already, and a target relative to
    // their tiny divergence alone would lie below round-off. The residual's
    // 2-norm bounds every cell's divergence, so then none exceeds the
    // tolerance times that flux (an L2 norm of the gross fluxes as the
    // scale let cells of a 7168-cell Couette flow keep 1e-11 of it).
    double gross_norm = 0;
    for (unsigned int i = 0; i < n_owned; ++i)
      gross_norm = std::max(gross_norm, gross[i]);
    gross_norm = Utilities::MPI::max(gross_norm, comm);
    const unsigned int iterations =
      krylov_solve<TrilinosWrappers::SolverCG>("pressure", t, matrix, rhs, p_new, amg,
                                               parameters.gas.pressure_tolerance,
                                               parameters.gas.solver_max_iterations, gross_norm,
                                               [&]() { pressure_amg.rebuild(matrix, data); });
    pressure_amg.record(iterations);
    pressure_iterations += iterations;
    // Corrected fluxes.
    auto correct = [&](const std::vector<FvFace<dim>> &faces, const int kind) {
      for (unsigned int k = 0; k < 2; ++k)
        {
          auto &out = kind == 0 ? flux[k].interior : flux[k].mortar;
          const auto &in = kind == 0 ? hat[k].interior : hat[k].mortar;
          out.resize(faces.size());
          for (unsigned int f = 0; f < faces.size(); ++f)
            {
              const FvFace<dim> &face = faces[f];
              const unsigned int l = face.cell[0], r = face.cell[1];
              const double c_f = face_coefficients(l, r).pressure[k];
              const double c_i = implicit_coefficient(kind, l, r, k);
              const double dp  = two_point(face, space.centroid[l], space.centroid[r]) *
                                (p_new.local_element(r) - p_new.local_element(l));
              out[f]           = in[f] - c_i * dp;
              if (c_i != c_f) // the memory flux: everything beyond c_f
                memory_flux.mortar[f] -= (c_i - c_f) * dp;
            }
        }
    };
    correct(space.interior_faces, 0);
    correct(space.mortar_faces, 1);
    for (unsigned int k = 0; k < 2; ++k)
      {
        flux[k].boundary = hat[k].boundary;
        for (unsigned int f = 0; f < space.boundary_faces.size(); ++f)
          if (outlet_coefficient[f] != 0)
            {
              const unsigned int i = space.boundary_faces[f].cell[0];
              flux[k].boundary[f] += face_coefficients(i, i).pressure[k] *
                                     two_point(space.boundary_faces[f], space.centroid[i],
                                               space.boundary_faces[f].centroid) *
                                     p_new.local_element(i);
            }
      }
    pressure = p_new;
    pressure.update_ghost_values();
    // The divergence left in the cells (the gas's, without particles; else
    // the volumetric one), relative to the largest gross flux of a cell.
    if (!parameters.with_particles)
      {
        std::vector<double> net, gross_flux;
        cell_flux_sums(space, flux[gas], &net, &gross_flux);
        double worst = 0, scale = 0;
        for (unsigned int i = 0; i < n_owned; ++i)
          {
            worst = std::max(worst, std::abs(net[i]));
            scale = std::max(scale, gross_flux[i]);
          }
        worst               = Utilities::MPI::max(worst, comm);
        scale               = Utilities::MPI::max(scale, comm);
        last_max_divergence = scale > 0 ? worst / scale : 0;
      }
  }

  template <int dim>
  void
  TwoFluidProblem<dim>::linearise_alpha(const DistributedVector &a, AlphaSystem &system) const
  {
    // The face flux at iterate m with its implicit part, F − D (α_r − α_l),
    // D = π_p,f a_f s_f with the face's ∂Π/∂α_p (face_stiffness(): the
    // secant of p_c, the mean tangent of P_p at fixed q2p). F carries the
    // rest, convected by the upwind α^{n+1}; the implicit part is weighted
    // by α^n of F's upwind cell. (Each cell's own tangent, D_r α_r − D_l α_l,
    // would be Newton's exact derivative, but it puts (D_r − D_l) α into F,
    // which is then convected as if it were a flux: the V4 box diverged in
    // its second step.)
    const bool whole = parameters.whole_particle_pressure;
    for (unsigned int kind = 0; kind < 2; ++kind)
      {
        const auto &faces = kind == 0 ? space.interior_faces : space.mortar_faces;
        for (auto *v : {&system.F[kind], &system.D[kind], &system.upwind[kind]})
          v->resize(faces.size());
        system.coupling[kind].resize(faces.size());
        for (unsigned int f = 0; f < faces.size(); ++f)
          {
            const unsigned int l = faces[f].cell[0], r = faces[f].cell[1];
            const double       al = a.local_element(l), ar = a.local_element(r);
            const double       d =
              system.pa[kind][f] *
              face_stiffness(ar - al, system.pc[l], system.pc[r],
                             system.stiffness[l] - system.kinetic[l],
                             system.stiffness[r] - system.kinetic[r], system.kinetic[l],
                             system.kinetic[r]);
            const double F =
              system.G[kind][f] -
              (whole ? system.pa[kind][f] * (system.pi[r] - system.pi[l]) : 0.) + d * (ar - al);
            // Out of l: F⁺ α_l + F⁻ α_r − α_F D (α_r − α_l), α_F the α^n that
            // carries F (its upwind cell; the mean where F = 0), so that a
            // steady flux is α_upwind φ_p: zero mass flux through a face
            // then means zero φ_p, and a bed at rest has face velocities at
            // rest. (With the face mean α there, zero mass flux meant a
            // velocity that moves nothing, 6e-4 m/s in the top row of the V4
            // bed.) The matrix is an M-matrix (columns diagonally dominant
            // by V/Δt): α_p stays non-negative.
            const double af = F > 0 ? alpha_p.local_element(l) :
                              F < 0 ? alpha_p.local_element(r) :
                                      0.5 * (alpha_p.local_element(l) + alpha_p.local_element(r));
            const double c = af * d;
            system.F[kind][f]        = F;
            system.D[kind][f]        = d;
            system.upwind[kind][f]   = af;
            system.coupling[kind][f] = {std::max(F, 0.) + c, std::min(F, 0.) - c,
                                        -std::max(F, 0.) - c, -std::min(F, 0.) + c};
          }
      }
  }

  template <int dim>
  double
  TwoFluidProblem<dim>::alpha_linearisation_error(const DistributedVector &a,
                                                  const AlphaSystem       &system,
                                                  const double             dt) const
  {
    // The cell residual of the nonlinear equation at `a` (system.pi is Π
    // of `a`) left by the last linearisation, in α_p units:
    // Δt/V Σ_f α_F [φ(a) − φ_linear(a)].
    const unsigned int  n_owned = space.n_owned();
    std::vector<double> error(n_owned, 0.);
    for (unsigned int kind = 0; kind < 2; ++kind)
      {
        const auto &faces = kind == 0 ? space.interior_faces : space.mortar_faces;
        for (unsigned int f = 0; f < faces.size(); ++f)
          {
            const unsigned int l = faces[f].cell[0], r = faces[f].cell[1];
            const double exact  = system.G[kind][f] - system.pa[kind][f] * (system.pi[r] - system.pi[l]);
            const double linear = system.linear_flux(kind, f, l, r, a);
            const double e      = system.upwind[kind][f] * (exact - linear);
            if (l < n_owned)
              error[l] += e;
            if (r < n_owned)
              error[r] -= e;
          }
      }
    double worst = 0;
    for (unsigned int i = 0; i < n_owned; ++i)
      worst = std::max(worst, std::abs(error[i]) * dt / space.volume[i]);
    return Utilities::MPI::max(worst, comm);
  }

  template <int dim>
  void
  TwoFluidProblem<dim>::transport_alpha(const double t, const double dt)
  {
    // V (α^{n+1} − α^n)/Δt + Σ_f α_upwind^{n+1} φ_p,rel(α^{n+1}) = 0, where
    // the particle flux carries the particle-pressure force at the new α_p
    // (q2p of t_n): φ_p,rel(α) = G_f − π_p,f a_f ΔΠ(α), G_f the flux
    // without it. Newton on ΔΠ: at iterate m, ΔΠ(α) ≈ ΔΠ^m + s_f^m (Δα −
    // Δα^m) with s_f the face's ∂Π/∂α_p, so each iteration is the linear
    // system of one implicit particle-pressure diffusion D_f = π_p,f s_f a_f
    // (linearise_alpha()). The first iteration (m = 0, α^n) is the
    // linearised step; the next ones take the convexity of p_c and the
    // explicit q2p part of ΔΠ into account: linearised, a hot cell's P_p
    // pushed its cold, dense neighbour past α_max in one step (a bed
    // settling in the closed drum, 12 steps in). The flux of each face is
    // antisymmetric at every iterate, so Σ α V is conserved to the solver
    // tolerance. With the α_p part of Π alone the force is linear in α_p:
    // one iteration.
    const unsigned int n_owned = space.n_owned();
    const double       cap     = parameters.particles.alpha_max * (1 - 1e-10);
    const bool         whole   = parameters.whole_particle_pressure;
    FaceFluxes         rel;
    relative_fluxes(solid, t, rel);
    DistributedVector   rhs(space.get_partitioner());
    std::vector<double> diagonal(n_owned);
    for (unsigned int i = 0; i < n_owned; ++i)
      {
        rhs.local_element(i) = space.volume[i] / dt * alpha_p.local_element(i);
        diagonal[i]          = space.volume[i] / dt;
      }
    // Per face: π_p,f a_f, and G_f = φ_p,rel + π_p,f a_f ΔΠ^n; per cell, Π
    // of the iterate (of α^n first).
    AlphaSystem system{{}, {}, {}, {}, {}, {},
                       particle_pressure, particle_stiffness, kinetic_stiffness, friction_pressure};
    for (unsigned int kind = 0; kind < 2; ++kind)
      {
        const auto &faces = kind == 0 ? space.interior_faces : space.mortar_faces;
        const auto &phi   = kind == 0 ? rel.interior : rel.mortar;
        system.pa[kind].resize(faces.size());
        system.G[kind].resize(faces.size());
        for (unsigned int f = 0; f < faces.size(); ++f)
          {
            const unsigned int l = faces[f].cell[0], r = faces[f].cell[1];
            system.pa[kind][f] = face_coefficients(l, r).particle_pressure[solid] *
                                 two_point(faces[f], space.centroid[l], space.centroid[r]);
            system.G[kind][f] =
              phi[f] +
              (whole ? system.pa[kind][f] * (particle_pressure[r] - particle_pressure[l]) : 0.);
          }
      }
    const unsigned int max_iterations = whole ? 30 : 1;
    constexpr double   tolerance      = 1e-7; // of α_p
    // (A copy of a distributed vector has its ghost values zeroed: the
    // faces between ranks need them.)
    DistributedVector iterate(alpha_p), a_new(alpha_p);
    iterate.update_ghost_values();
    unsigned int       m = 0;
    for (;; ++m)
      {
        linearise_alpha(iterate, system);
        operators.assemble_matrix(diagonal, system.coupling[0], system.coupling[1], matrix);
        // (Past the first iteration the matrix has changed with α_p's
        // stiffness, by orders of magnitude where a cell packs: its ILU is
        // built anew.)
        if (m > 0)
          alpha_ilu.reset();
        const auto &ilu = alpha_ilu.get(matrix);
        a_new           = iterate;
        // With the whole Π the residual is made small against |diag(A) α|
        // as well as |b|: where a cell packs, the implicit particle
        // pressure's couplings outweigh V/Δt by orders of magnitude, and a
        // target relative to |b| = |V α^n/Δt| alone lay below round-off.
        // (With the α_p part alone, the target as before.)
        double scale = 0;
        for (unsigned int i = 0; whole && i < n_owned; ++i)
          scale += std::pow(matrix.diag_element(space.get_partitioner()->local_to_global(i)) *
                              iterate.local_element(i),
                            2);
        scale = std::sqrt(Utilities::MPI::sum(scale, comm));
        alpha_ilu.record(
          krylov_solve<TrilinosWrappers::SolverGMRES>("volume fraction", t, matrix, rhs, a_new, ilu,
                                                      parameters.gas.solver_tolerance,
                                                      parameters.gas.solver_max_iterations, scale,
                                                      [&]() { alpha_ilu.rebuild(matrix); }));
        // A Newton step from below on the convex p_c overshoots its root:
        // no cell goes more than halfway to α_max in one iteration (one
        // factor for all cells: a combination of two conservative states is
        // conservative).
        double lambda = 1;
        for (unsigned int i = 0; whole && i < n_owned; ++i)
          {
            const double a0 = iterate.local_element(i), a1 = a_new.local_element(i);
            const double limit = a0 + 0.5 * (cap - a0);
            if (a1 > limit && a1 > a0)
              lambda = std::min(lambda, (limit - a0) / (a1 - a0));
          }
        if (whole)
          lambda = Utilities::MPI::min(lambda, comm);
        if (lambda < 1)
          for (unsigned int i = 0; i < n_owned; ++i)
            a_new.local_element(i) =
              iterate.local_element(i) + lambda * (a_new.local_element(i) - iterate.local_element(i));
        a_new.update_ghost_values();
        if (m + 1 == max_iterations)
          break;
        for (unsigned int i = 0; i < space.n_local(); ++i)
          {
            const ParticlePressure p =
              particle_pressure_of(a_new.local_element(i), q2p.local_element(i));
            system.pi[i]        = p.pressure;
            system.stiffness[i] = p.stiffness;
            system.kinetic[i]   = p.kinetic_stiffness;
            system.pc[i]        = p.friction_pressure;
          }
        if (lambda == 1 && alpha_linearisation_error(a_new, system, dt) <= tolerance)
          break;
        iterate = a_new;
      }
    alpha_iterations += m + 1;
    // The particle flux (absolute) with its particle-pressure force at the
    // new α_p, as the last linearisation gives it.
    for (unsigned int kind = 0; kind < 2; ++kind)
      {
        const auto &faces   = kind == 0 ? space.interior_faces : space.mortar_faces;
        auto       &phi     = kind == 0 ? flux[solid].interior : flux[solid].mortar;
        const auto &phi_rel = kind == 0 ? rel.interior : rel.mortar;
        for (unsigned int f = 0; f < phi.size(); ++f)
          phi[f] += system.linear_flux(kind, f, faces[f].cell[0], faces[f].cell[1], a_new) -
                    phi_rel[f];
      }
    alpha_p_old = alpha_p;
    alpha_p     = a_new;
    alpha_p.update_ghost_values();
  }

  template <int dim>
  void
  TwoFluidProblem<dim>::correct_velocities()
  {
    // U_k = Ū_k + v_k, with v_k reconstructed from the faces' force fluxes
    // ψ_f = φ_k,f − Ū_k,f·S (gravity, pressure, particle pressure as the
    // face fluxes carry them): v minimises Σ_f (v·S_f − ψ_f)²/|S_f|, exact
    // for a uniform field. Where the face fluxes balance (a bed at rest
    // under gravity), the cells see no force either; a cell gradient of p
    // and Π instead leaves a spurious circulation of 0.1 m/s in a settled
    // bed of the drum.
    //
    // With particles, both phases take the vector that best fits their
    // face fluxes themselves (Ū_k = 0 below): a cell velocity is then its
    // phase's volume flux, and faces at rest give cells at rest. Ū_k +
    // fit(φ − Ū_k,f) keeps whatever part of Ū_k the faces' interpolation
    // does not see (a cell-to-cell oscillation, the bend at a bed's
    // surface): 1e-3 m/s of both phases in a settled bed whose every face
    // flux is zero, and, through the frictional viscosity's strain rate, a
    // growing wave in a dense sheared layer at its CFL step. The gas alone
    // keeps Ū + fit(φ − Ū_f), whose Couette flow is verified (v2-couette.md).
    const unsigned int n_owned = space.n_owned();
    velocity_old = velocity; // U^n becomes U^{n−1} of the next step
    for (unsigned int k = 0; k < (parameters.with_particles ? 2u : 1u); ++k)
      {
        const bool fluxes_alone = parameters.with_particles;
        auto       base         = [&](const unsigned int d, const unsigned int i) {
          return fluxes_alone ? 0. : eliminated[k][d][i];
        };
        std::vector<SymmetricTensor<2, dim>> M(n_owned);
        std::vector<Tensor<1, dim>>          b(n_owned);
        auto add = [&](const unsigned int c, const Tensor<1, dim> &S, const double psi) {
          if (c >= n_owned)
            return;
          const double area = S.norm();
          M[c] += symmetrize(outer_product(S, S)) / area;
          b[c] += S * (psi / area);
        };
        auto face_velocity = [&](const FvFace<dim> &face) {
          const unsigned int l = face.cell[0], r = face.cell[1];
          const double wl =
            interpolation_weight(face.centroid, space.centroid[l], space.centroid[r]);
          Tensor<1, dim> u;
          for (unsigned int d = 0; d < dim; ++d)
            u[d] = wl * base(d, l) + (1 - wl) * base(d, r);
          return u;
        };
        for (const auto &[faces, phi] : {std::make_pair(&space.interior_faces, &flux[k].interior),
                                         std::make_pair(&space.mortar_faces, &flux[k].mortar)})
          for (unsigned int f = 0; f < faces->size(); ++f)
            {
              const FvFace<dim> &face = (*faces)[f];
              // (The gas's interpolation memory is no force: it stays out.)
              const auto  &memory = faces == &space.interior_faces ? memory_flux.interior :
                                                                     memory_flux.mortar;
              const double psi    = (*phi)[f] - face_velocity(face) * face.area_vector -
                                 (k == gas && f < memory.size() ? memory[f] : 0.);
              add(face.cell[0], face.area_vector, psi);
              add(face.cell[1], face.area_vector, psi);
            }
        // The gas alone with the steady interpolation: a wall's or symmetry
        // plane's flux is a constraint on the cell velocity, not a row of
        // its least squares. As a row it is a penalty a_t (U·S_b − w) on
        // the force the next prediction sees, which moves a steady state
        // with Δt; its limit Δt → 0 is the constraint.
        const bool kinematic_walls = k == gas && steady_interpolation();
        std::vector<std::vector<std::pair<Tensor<1, dim>, double>>> walls_of(
          kinematic_walls ? n_owned : 0);
        for (unsigned int f = 0; f < space.boundary_faces.size(); ++f)
          {
            const FvFace<dim> &face = space.boundary_faces[f];
            const unsigned int i    = face.cell[0];
            Tensor<1, dim>     u;
            for (unsigned int d = 0; d < dim; ++d)
              u[d] = base(d, i);
            const double psi = flux[k].boundary[f] - u * face.area_vector;
            if (kinematic_walls && i < n_owned &&
                boundary_type(face.boundary_id) != FlowBoundary::outlet)
              walls_of[i].emplace_back(face.area_vector, psi);
            else
              add(i, face.area_vector, psi);
          }
        std::array<DistributedVector, dim> force;
        const bool keep_force = k == gas && steady_interpolation();
        for (unsigned int d = 0; d < dim; ++d)
          if (keep_force)
            force[d].reinit(space.get_partitioner());
        for (unsigned int i = 0; i < n_owned; ++i)
          {
            Tensor<1, dim> v;
            if (walls_of.empty() || walls_of[i].empty())
              v = invert(M[i]) * b[i];
            else if (!constrained_fit(M[i], b[i], walls_of[i], v))
              {
                // Walls not independent (a cell between two parallel
                // walls): their rows in the least squares, as elsewhere.
                for (const auto &[S, psi] : walls_of[i])
                  add(i, S, psi);
                v = invert(M[i]) * b[i];
              }
            for (unsigned int d = 0; d < dim; ++d)
              {
                velocity[k][d].local_element(i) = base(d, i) + v[d];
                if (keep_force)
                  force[d].local_element(i) = diagonal_per_volume[gas][i] * v[d];
              }
          }
        for (unsigned int d = 0; d < dim; ++d)
          velocity[k][d].update_ghost_values();
        if (keep_force)
          {
            fitted_force.resize(space.n_local());
            for (unsigned int d = 0; d < dim; ++d)
              {
                force[d].update_ghost_values();
                for (unsigned int i = 0; i < space.n_local(); ++i)
                  fitted_force[i][d] = force[d].local_element(i);
              }
          }
      }
  }

  template <int dim>
  void
  TwoFluidProblem<dim>::stop_run(const std::string &head,
                                 const double       lo,
                                 const double       hi,
                                 const double       global_hi,
                                 const unsigned int where,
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
  void
  TwoFluidProblem<dim>::measure_flow(const double               t,
                                     const double               dt,
                                     const std::vector<double> &u_previous)
  {
    FlowSummary &s = flow;
    s.torque.clear();
    const double mu = parameters.gas.viscosity;
    const auto  &velocity = this->velocity[gas];
    const auto  &flux     = this->flux[gas];
    // Wall torques: force on the wall ρν α_w (U_c − U_w) at the face centroid.
    for (const auto &[id, type] : parameters.gas.boundaries)
      if (type == FlowBoundary::wall || type == FlowBoundary::moving_wall)
        s.torque[id] = 0;
    for (const FvFace<dim> &face : space.boundary_faces)
      {
        const FlowBoundary type = boundary_type(face.boundary_id);
        if (type != FlowBoundary::wall && type != FlowBoundary::moving_wall)
          continue;
        const unsigned int   i = face.cell[0];
        const Tensor<1, dim> d = face.centroid - space.centroid[i];
        const double alpha = mu * two_point_coefficient(face.area_vector, d);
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
    if (parameters.gas.exact_solution == "couette")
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
  }

  template <int dim>
  void
  TwoFluidProblem<dim>::check_flow(const unsigned int step,
                                   const double       t,
                                   const double       reference_speed) const
  {
    // A speed far beyond every wall's (or a field that is not finite) means
    // the run is diverging: say which field, where and when, and stop
    // before anything of this step is written.
    const double speed_scale =
      std::max({std::abs(motion.omega(t)) * mesh_parameters.outer_radius, reference_speed, 1e-300});
    double       worst = 0;
    unsigned int where = 0;
    std::string  field = "velocity";
    for (unsigned int i = 0; i < space.n_owned(); ++i)
      {
        double u2 = 0;
        for (unsigned int d = 0; d < dim; ++d)
          u2 += std::pow(velocity[gas][d].local_element(i), 2);
        const bool   finite_p = std::isfinite(pressure.local_element(i));
        const double bad      = std::isfinite(u2) && finite_p ? std::sqrt(u2) / speed_scale :
                                                                std::numeric_limits<double>::max();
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
    const unsigned int n        = parameters.gas.profile_bins;
    const auto        &velocity = this->velocity[gas];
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
    name << parameters.gas.output_directory << "/profile-t" << std::fixed << std::setprecision(3) << t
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
    auto radius = [this](const unsigned int i) {
      return std::hypot(space.centroid[i][0], space.centroid[i][1]);
    };
    write_binned_profile(
      t, {{"r", "u_theta", "u_theta_gas"}},
      mesh_parameters.type == "annulus" ? mesh_parameters.inner_radius : 0.,
      mesh_parameters.outer_radius, radius,
      [this, radius](const unsigned int phase, const unsigned int i) {
        const Point<dim> &x = space.centroid[i];
        return (-x[1] * velocity[phase][0].local_element(i) +
                x[0] * velocity[phase][1].local_element(i)) /
               std::max(radius(i), 1e-300);
      },
      false);
  }

  template <int dim>
  void
  TwoFluidProblem<dim>::write_binned_profile(
    const double                                                      t,
    const std::array<std::string, 3>                                 &names,
    const double                                                      s0,
    const double                                                      s1,
    const std::function<double(unsigned int)>                        &coordinate,
    const std::function<double(unsigned int, unsigned int)>          &velocity_of,
    const bool                                                        with_pressure)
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
        fields.emplace_back("u_theta", [this](const unsigned int i) {
          const Point<dim> &x = space.centroid[i];
          return (-x[1] * velocity[gas][0].local_element(i) +
                  x[0] * velocity[gas][1].local_element(i)) /
                 std::max(std::hypot(x[0], x[1]), 1e-300);
        });
        fields.emplace_back("vorticity_z", [grad](const unsigned int i) {
          return grad[1][i][0] - grad[0][i][1];
        });
        const std::string dir   = parameters.gas.output_directory + "/";
        const auto        files = write_composite_vtu(space, fields, dir, output_count, t);
        on_root_collectively(comm, [&]() { pvd.add(t, files, dir + "solution.pvd"); });
        ++output_count;
        return;
      }
    fields.emplace_back("alpha_p", [this](const unsigned int i) { return alpha_p.local_element(i); });
    fields.emplace_back("pressure", [this](const unsigned int i) { return pressure.local_element(i); });
    fields.emplace_back("q2p", [this](const unsigned int i) { return q2p.local_element(i); });
    fields.emplace_back("theta", [this](const unsigned int i) {
      return 2. / 3. * q2p.local_element(i);
    });
    const char *names[2][3] = {{"u_g_x", "u_g_y", "u_g_z"}, {"u_p_x", "u_p_y", "u_p_z"}};
    for (unsigned int k = 0; k < 2; ++k)
      for (unsigned int d = 0; d < dim; ++d)
        fields.emplace_back(names[k][d], [this, k, d](const unsigned int i) {
          return velocity[k][d].local_element(i);
        });
    const std::string dir   = parameters.gas.output_directory + "/";
    const auto        files = write_composite_vtu(space, fields, dir, output_count, t);
    on_root_collectively(comm, [&]() { pvd.add(t, files, dir + "solution.pvd"); });
    ++output_count;
  }

  template <int dim>
  std::string
  TwoFluidProblem<dim>::checkpoint_note() const
  {
    if (last_checkpoint_step < 0)
      return "";
    std::ostringstream o;
    o << ", and its checkpoint of step " << last_checkpoint_step << " (t = " << last_checkpoint_time
      << " s) for gyre --restart";
    return o.str();
  }

  template <int dim>
  void
  TwoFluidProblem<dim>::reset_preconditioners()
  {
    pressure_amg.reset();
    alpha_ilu.reset();
    for (auto &p : momentum_ilu)
      p.reset();
    temperature.reset_preconditioner();
  }

  template <int dim>
  std::vector<double>
  TwoFluidProblem<dim>::checkpoint_shape() const
  {
    return {double(Utilities::MPI::n_mpi_processes(comm)),
            double(dim),
            double(space.n_owned()),
            double(space.n_local()),
            double(space.n_global()),
            double(space.interior_faces.size()),
            double(space.boundary_faces.size()),
            double(parameters.with_particles)};
  }

  template <int dim>
  void
  TwoFluidProblem<dim>::check_checkpoint(const CheckpointArchive &archive) const
  {
    const std::vector<double> mine = checkpoint_shape(), &shape = archive.stored("shape");
    AssertThrow(shape == mine,
                ExcMessage("the checkpoint was written for another mesh, case or number of "
                           "ranks (" + std::to_string(int(shape.empty() ? 0 : shape[0])) +
                           " rank(s), " + std::to_string(long(shape.size() > 4 ? shape[4] : 0)) +
                           " cells; this run: " + std::to_string(int(mine[0])) + " rank(s), " +
                           std::to_string(long(mine[4])) + " cells)"));
    const unsigned int n_owned = space.n_owned();
    auto field = [&](const std::string &name) -> const std::vector<double> & {
      const std::vector<double> &v = archive.stored(name);
      AssertThrow(v.size() == n_owned,
                  ExcMessage("the checkpoint " + archive.file_name() + " holds " +
                             std::to_string(v.size()) + " values of '" + name +
                             "' where this run has " + std::to_string(n_owned)));
      return v;
    };
    // A restored field that is out of range would fail only steps later,
    // as a closure or solver error that does not point at the file. The
    // lower bound of α_p is the time loop's own (it lets round-off pass).
    auto check = [&](const std::string &name, const double lo, const double hi,
                     const std::string &range) {
      const std::vector<double> &v = field(name);
      for (unsigned int i = 0; i < v.size(); ++i)
        if (!(std::isfinite(v[i]) && v[i] >= lo && v[i] < hi))
          {
            std::ostringstream value;
            value << v[i];
            AssertThrow(false, ExcMessage("the checkpoint " + archive.file_name() +
                                          " is corrupted: '" + name + "' of its cell " +
                                          std::to_string(i) + " is " + value.str() + ", not " +
                                          range));
          }
    };
    const double inf = std::numeric_limits<double>::infinity();
    const double alpha_max = parameters.with_particles ? parameters.particles.alpha_max : inf;
    for (const std::string name : {"alpha_p", "alpha_p_old"})
      check(name, -1e-10, alpha_max, "in [0, α_max)");
    for (const std::string name : {"q2p", "q2p_old"})
      check(name, 0, inf, "≥ 0");
    check("pressure", -inf, inf, "finite");
    for (unsigned int k = 0; k < 2; ++k)
      for (unsigned int d = 0; d < dim; ++d)
        {
          const std::string tag = std::to_string(k) + "_" + std::to_string(d);
          check("velocity_" + tag, -inf, inf, "finite");
          check("velocity_old_" + tag, -inf, inf, "finite");
        }
    for (const std::string name : {"time", "rotor_time", "rotor_angle", "previous_dt"})
      {
        const std::vector<double> &v = archive.stored(name);
        AssertThrow(v.size() == 1 && std::isfinite(v[0]),
                    ExcMessage("the checkpoint " + archive.file_name() + " is corrupted: '" +
                               name + "' is not one finite number"));
      }
  }

  template <int dim>
  void
  TwoFluidProblem<dim>::checkpoint_state(CheckpointArchive &archive)
  {
    const unsigned int n_owned = space.n_owned();
    // The mesh: counts and a sum over the cells' reference geometry must
    // be those of the run that wrote the checkpoint.
    {
      std::vector<double>       shape = checkpoint_shape();
      const std::vector<double> mine  = shape;
      archive.io("shape", shape);
      double volume = 0;
      for (unsigned int i = 0; i < n_owned; ++i)
        volume += space.volume[i];
      double stored = volume;
      archive.io("owned_volume", stored);
      AssertThrow(shape == mine && std::abs(stored - volume) <= 1e-12 * std::abs(volume),
                  ExcMessage("the checkpoint was written for another mesh, case or number of "
                             "ranks (" + std::to_string(int(shape[0])) + " rank(s), " +
                             std::to_string(long(shape[4])) + " cells; this run: " +
                             std::to_string(int(mine[0])) + " rank(s), " +
                             std::to_string(long(mine[4])) + " cells)"));
    }
    // The rotor first: the mortar faces of the restored angle.
    double time = motion.time(), angle = motion.angle();
    archive.io("rotor_time", time);
    archive.io("rotor_angle", angle);
    if (archive.restoring())
      {
        motion.restore(time, angle);
        if (parameters.gas.method == RotationMethod::rotor_stator)
          space.set_rotor_angle(angle);
      }
    double mortar = space.mortar_faces.size();
    archive.io("mortar_faces", mortar);
    AssertThrow(std::size_t(mortar) == space.mortar_faces.size(),
                ExcMessage("the checkpoint's rotor position gives another interface (" +
                           std::to_string(long(mortar)) + " mortar faces, this run " +
                           std::to_string(space.mortar_faces.size()) + ")"));
    auto owned = [&](const std::string &name, DistributedVector &v) {
      std::vector<double> x(n_owned);
      for (unsigned int i = 0; i < n_owned; ++i)
        x[i] = v.local_element(i);
      archive.io(name, x);
      if (archive.restoring())
        {
          for (unsigned int i = 0; i < n_owned; ++i)
            v.local_element(i) = x[i];
          v.update_ghost_values();
        }
    };
    owned("alpha_p", alpha_p);
    owned("alpha_p_old", alpha_p_old);
    owned("pressure", pressure);
    owned("q2p", q2p);
    owned("q2p_old", q2p_old);
    for (unsigned int k = 0; k < 2; ++k)
      for (unsigned int d = 0; d < dim; ++d)
        {
          const std::string tag = std::to_string(k) + "_" + std::to_string(d);
          owned("velocity_" + tag, velocity[k][d]);
          owned("velocity_old_" + tag, velocity_old[k][d]);
          archive.io("eliminated_" + tag, eliminated[k][d], true);
        }
    // Face fluxes and the per-cell values that the next step uses before
    // it recomputes them (the mortar fluxes' coefficients, the memory).
    for (unsigned int k = 0; k < 2; ++k)
      {
        const std::string tag = "flux_" + std::to_string(k);
        archive.io(tag + "_interior", flux[k].interior, true);
        archive.io(tag + "_boundary", flux[k].boundary, true);
        archive.io(tag + "_mortar", flux[k].mortar, true);
        archive.io("diagonal_per_volume_" + std::to_string(k), diagonal_per_volume[k], true);
      }
    archive.io("memory_flux_interior", memory_flux.interior, true);
    archive.io("memory_flux_boundary", memory_flux.boundary, true);
    archive.io("memory_flux_mortar", memory_flux.mortar, true);
    archive.io("spatial_per_volume", spatial_per_volume, true);
    for (auto &[name, v] :
         std::vector<std::pair<std::string, std::vector<double> *>>{
           {"drag_coefficient", &drag_coefficient},
           {"inverse_tau", &inverse_tau},
           {"particle_viscosity", &particle_viscosity},
           {"particle_bulk_viscosity", &particle_bulk_viscosity},
           {"particle_pressure", &particle_pressure},
           {"particle_stiffness", &particle_stiffness},
           {"kinetic_stiffness", &kinetic_stiffness},
           {"friction_pressure", &friction_pressure}})
      archive.io(name, *v, true);
    std::vector<double> force;
    for (const Tensor<1, dim> &f : fitted_force)
      for (unsigned int d = 0; d < dim; ++d)
        force.push_back(f[d]);
    archive.io("fitted_force", force, true);
    if (archive.restoring())
      {
        fitted_force.assign(force.size() / dim, Tensor<1, dim>());
        for (unsigned int i = 0; i < fitted_force.size(); ++i)
          for (unsigned int d = 0; d < dim; ++d)
            fitted_force[i][d] = force[dim * i + d];
      }
    archive.io("step_rotation", step_rotation);
    archive.io("previous_rotation", previous_rotation);
    archive.io("previous_dt", previous_dt);
    archive.io("output_count", output_count);
    archive.io("pressure_iterations", pressure_iterations);
    archive.io("alpha_iterations", alpha_iterations);
    archive.io("momentum_iterations_0", momentum_iterations[0]);
    archive.io("momentum_iterations_1", momentum_iterations[1]);
  }

  template <int dim>
  void
  TwoFluidProblem<dim>::setup_system()
  {
    {
      build_composite_mesh(mesh_parameters, mesh);
      space.setup();
      operators.reinit();
      temperature.reinit();
      temperature.set_preconditioner_reuse(parameters.preconditioner_reuse);
      pressure_amg.set_max_age(parameters.preconditioner_reuse);
      alpha_ilu.set_max_age(parameters.preconditioner_reuse);
      for (auto &p : momentum_ilu)
        p.set_max_age(parameters.preconditioner_reuse);
      // 1/h of the time step's gravity bound: the largest Σ_f |S_f| / (2V).
      std::vector<double> surface(space.n_local(), 0.);
      for (const auto *faces : {&space.interior_faces, &space.mortar_faces, &space.boundary_faces})
        for (const auto &face : *faces)
          {
            surface[face.cell[0]] += face.area_vector.norm();
            if (faces != &space.boundary_faces)
              surface[face.cell[1]] += face.area_vector.norm();
          }
      inverse_cell_size = 0;
      for (unsigned int i = 0; i < space.n_owned(); ++i)
        inverse_cell_size = std::max(inverse_cell_size, surface[i] / (2 * space.volume[i]));
      inverse_cell_size = Utilities::MPI::max(inverse_cell_size, comm);
      Point<dim> lower, upper;
      for (unsigned int d = 0; d < dim; ++d)
        lower[d] = 1e300, upper[d] = -1e300;
      for (unsigned int i = 0; i < space.n_owned(); ++i)
        for (unsigned int d = 0; d < dim; ++d)
          {
            lower[d] = std::min(lower[d], space.centroid[i][d]);
            upper[d] = std::max(upper[d], space.centroid[i][d]);
          }
      double extent = 0;
      for (unsigned int d = 0; d < dim; ++d)
        extent += std::pow(Utilities::MPI::max(upper[d], comm) + Utilities::MPI::max(-lower[d], comm),
                           2);
      domain_size = std::sqrt(extent);
    }
    for (const auto &face : space.boundary_faces)
      boundary_type(face.boundary_id);
    walls.check_translations(space, comm);
    for (auto *v : {&alpha_p, &alpha_p_old, &pressure, &q2p, &q2p_old})
      space.initialize_vector(*v);
    for (auto &phase : velocity)
      for (auto &v : phase)
        space.initialize_vector(v);
    for (auto *phases : {&predicted, &velocity_old})
      for (auto &phase : *phases)
        for (auto &v : phase)
          space.initialize_vector(v);
    for (auto &phase : eliminated)
      for (auto &v : phase)
        v.assign(space.n_local(), 0.);
    if (parameters.with_particles)
      for (unsigned int i = 0; i < space.n_local(); ++i)
        {
          alpha_p.local_element(i) = parameters.particles.initial_alpha;
          q2p.local_element(i)     = 1.5 * parameters.particles.initial_temperature;
        }
    else // no particle phase: any positive a_p decouples it (K = 0)
      diagonal_per_volume[solid].assign(space.n_local(), 1.);
    alpha_p_old = alpha_p;
    q2p_old     = q2p;
    for (auto &f : flux)
      {
        f.interior.assign(space.interior_faces.size(), 0.);
        f.boundary.assign(space.boundary_faces.size(), 0.);
        f.mortar.assign(space.mortar_faces.size(), 0.);
      }
    const unsigned int n_local = space.n_local();
    for (auto *v : {&drag_coefficient, &inverse_tau, &particle_viscosity,
                    &particle_bulk_viscosity, &particle_pressure,
                    &particle_stiffness, &kinetic_stiffness, &friction_pressure})
      v->assign(n_local, 0.);
  }

  template <int dim>
  std::vector<typename TwoFluidProblem<dim>::FaceForce>
  TwoFluidProblem<dim>::particle_pressure_forces(
    const std::function<double(const Point<dim> &)> &alpha,
    const std::function<double(const Point<dim> &)> &agitation,
    const double                                     angle)
  {
    setup_system();
    if (parameters.gas.method == RotationMethod::rotor_stator)
      space.set_rotor_angle(angle);
    for (unsigned int i = 0; i < space.n_local(); ++i)
      {
        alpha_p.local_element(i) = alpha(space.centroid[i]);
        q2p.local_element(i)     = agitation(space.centroid[i]);
      }
    evaluate_closures();
    compute_force_gradients();
    std::vector<FaceForce> out;
    for (const auto *faces : {&space.interior_faces, &space.mortar_faces})
      for (const FvFace<dim> &face : *faces)
        {
          const unsigned int l = face.cell[0], r = face.cell[1];
          if (l >= space.n_owned())
            continue;
          const double         a = two_point(face, space.centroid[l], space.centroid[r]);
          const Tensor<1, dim> kvec =
            face.area_vector - a * (space.centroid[r] - space.centroid[l]);
          out.push_back({face.centroid, face.area_vector,
                         particle_pressure_force(l, r, a, kvec, particle_pressure_gradient),
                         faces == &space.mortar_faces});
        }
    return out;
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
    std::vector<std::string> columns = {"step", "time", "dt", "binding", "particle_mass",
                                        "gas_mass", "min_alpha_p", "max_alpha_p", "max_q2p",
                                        "max_u_g", "max_u_p", "max_u_p_packed",
                                        "max_u_g_packed"};
    if (!particles)
      {
        columns = {"step", "time", "dt", "binding", "max_divergence", "interface_net_flux",
                   "steadiness"};
        for (const auto &[id, type] : parameters.gas.boundaries)
          if (type == FlowBoundary::wall || type == FlowBoundary::moving_wall)
            columns.push_back("torque_" + std::to_string(id));
        if (parameters.gas.exact_solution == "couette")
          columns.push_back("u_theta_error");
      }
    // A restart: the state of the checkpoint in the output directory.
    TwoFluidSummary summary;
    double          t = 0, mp0 = 0, mg0 = 0, max_rotation_ratio = 0, dt_sum = 0;
    unsigned int    step = 0;
    unsigned long   agitation_iterations = 0, agitation_linear = 0;
    const std::string checkpoint_dir = parameters.gas.output_directory + "/checkpoint";
    const std::string checkpoint_file =
      checkpoint_dir + "/rank-" + Utilities::int_to_string(Utilities::MPI::this_mpi_process(comm), 4) +
      ".bin";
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
        AssertThrow(!RunSchedule(parameters.gas).finished(t, step),
                    ExcMessage("Output/Restart: the checkpoint in " + checkpoint_dir +
                               " is of step " + std::to_string(step) + ", " + when.str() +
                               (parameters.gas.max_steps > 0 ?
                                  " or Time/Maximum steps = " +
                                    std::to_string(parameters.gas.max_steps) :
                                  std::string()) +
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
      on_root_collectively(comm, [&]() {
        pvd.resume(parameters.gas.output_directory + "/solution.pvd", t);
      });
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
          std::max(reference_speed,
                   omega_max * std::hypot(face.centroid[0], face.centroid[1]) + std::sqrt(translation));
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
          max_rotation_ratio =
            std::max(max_rotation_ratio, motion.max_abs_omega(t, t + dt) * space.interface_radius() *
                                           dt / space.min_interface_tangential_size());
        if (!particles)
          for (unsigned int i = 0; i < space.n_owned(); ++i)
            {
              const Point<dim> &x  = space.centroid[i];
              const double      r  = std::max(std::hypot(x[0], x[1]), 1e-300);
              const double      ux = velocity[gas][0].local_element(i),
                           uy      = velocity[gas][1].local_element(i);
              previous[i]                   = (x[0] * ux + x[1] * uy) / r;
              previous[space.n_owned() + i] = (-x[1] * ux + x[0] * uy) / r;
              for (unsigned int d = 2; d < dim; ++d)
                previous[d * space.n_owned() + i] = velocity[gas][d].local_element(i);
            }
        {
          TimerOutput::Scope scope(timer, "rotation + interface rebuild");
          const double theta_old = motion.angle();
          const double theta     = motion.advance_to(t + dt);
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
              stop_run(head.str(), lo, hi, global_hi, where,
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
          FaceFluxes rel;
          relative_fluxes(solid, t + dt, rel);
          ParticleState<dim> state;
          state.alpha            = &alpha_p;
          state.velocity         = &velocity[solid];
          state.flux             = &rel;
          state.inverse_tau_drag = &inverse_tau;
          state.time             = t + dt;
          const auto report = temperature.advance(state, dt, previous_dt, q2p, q2p_old,
                                                  parameters.gas.solver_tolerance);
          agitation_iterations += report.picard_iterations;
          agitation_linear += report.linear_iterations;
        }
        t = motion.time();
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
            std::vector<double> row = {double(step), t, dt, double(binding), flow.max_divergence,
                                       flow.interface_net_flux, flow.steadiness};
            for (const auto &[id, torque] : flow.torque)
              row.push_back(torque);
            if (parameters.gas.exact_solution == "couette")
              row.push_back(flow.u_theta_error);
            monitor.row(row);
            if (report_progress)
              {
                progress << std::setprecision(3) << "  div " << flow.max_divergence
                         << "  steady " << flow.steadiness;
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
                   upacked[2] = {0, 0};
            unsigned int where = 0;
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
            lo      = Utilities::MPI::min(lo, comm);
            qmax    = Utilities::MPI::max(qmax, comm);
            qmin    = Utilities::MPI::min(qmin, comm);
            umax[0] = Utilities::MPI::max(umax[0], comm);
            umax[1] = Utilities::MPI::max(umax[1], comm);
            upacked[0] = Utilities::MPI::max(upacked[0], comm);
            upacked[1] = Utilities::MPI::max(upacked[1], comm);
            finite  = !Utilities::MPI::logical_or(!finite, comm);
            summary.particle_mass_change =
              std::max(summary.particle_mass_change, std::abs(mp - mp0) / mp0);
            summary.gas_mass_change = std::max(summary.gas_mass_change, std::abs(mg - mg0) / mg0);
            summary.min_alpha = std::min(summary.min_alpha, lo);
            summary.max_alpha = std::max(summary.max_alpha, global_hi);
            summary.dt_history.push_back({{t, dt, double(binding)}});
            monitor.row({double(step), t, dt, double(binding), mp, mg, lo, global_hi, qmax, umax[0],
                         umax[1], upacked[1], upacked[0]});
            if (!finite || global_hi >= parameters.particles.alpha_max || lo < -1e-10)
              {
                std::ostringstream head;
                head << (finite ? "the particle volume fraction left [0, α_max)" :
                                  "a field is not finite")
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
                  what << "the two-fluid run diverges at step " << step << ", t = " << t
                       << " s: " << (worst == umax[1] ? "|U_p|" : worst == umax[0] ? "|U_g|" : "√q2p")
                       << " = " << worst << " m/s, over " << parameters.diverging_speed_factor
                       << " times the run's speed scale " << scale
                       << " m/s (largest |U_g| " << umax[0] << ", |U_p| " << umax[1]
                       << ", √q2p " << agitation << " m/s; Two-fluid/Diverging speed factor); "
                       << "the last good output is in " << parameters.gas.output_directory
                       << checkpoint_note();
                  AssertThrow(false, ExcMessage(what.str()));
                }
            }
            summary.max_speed        = std::max(umax[0], umax[1]);
            summary.max_packed_speed     = upacked[1];
            summary.max_packed_gas_speed = upacked[0];
            summary.max_q2p   = qmax;
            summary.min_q2p   = qmin;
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
                                          binding == 0 ? "maximum" :
                                          binding == 1 ? "cfl" :
                                          binding == 2 ? "rotation" :
                                          binding == 3 ? "profile" : "end")
                << progress.str() << std::endl;
        if (const int signal = interrupt_signal(comm); signal != 0)
          {
            if (last_checkpoint_step != int(step))
              write_checkpoint();
            AssertThrow(false,
                        ExcMessage("stopped by " + signal_name(signal) + " after step " +
                                   std::to_string(step) + ", t = " + std::to_string(t) +
                                   " s: " +
                                   (parameters.gas.checkpoint ?
                                      "its checkpoint is in " + checkpoint_dir +
                                        " (gyre --restart goes on from it)" :
                                      std::string("no checkpoint (Output/Checkpoint = false)"))));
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
          << (step ? double(momentum_iterations[solid]) / (dim * step) : 0.)
          << std::setprecision(6) << " (particles) GMRES iterations per component and step\n";
    pcout << "pressure: " << std::setprecision(3) << (step ? double(pressure_iterations) / step : 0.)
          << " CG iterations per step, " << pressure_amg.builds() << " AMG builds; ILU builds: "
          << momentum_ilu[gas].builds() << " (gas momentum), " << momentum_ilu[solid].builds()
          << " (particle momentum), " << alpha_ilu.builds() << " (alpha_p), "
          << temperature.preconditioner_builds() << " (q2p)" << std::setprecision(6)
          << '\n';
    pcout << "particle mass change " << summary.particle_mass_change << ", gas mass change "
          << summary.gas_mass_change << " (relative)\n";
    return summary;
  }

  template class TwoFluidProblem<2>;
  template class TwoFluidProblem<3>;
} // namespace gyre
