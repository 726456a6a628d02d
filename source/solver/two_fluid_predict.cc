// TwoFluidProblem: each phase's momentum prediction (the files and their
// instantiation: two_fluid.cc).

#include <deal.II/base/utilities.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_solver.h>

#include <gyre/fv/bdf.h>
#include <gyre/fv/linear_solve.h>
#include <gyre/solver/two_fluid.h>
#include <gyre/solver/two_fluid_internal.h>

#include <algorithm>
#include <cmath>

namespace gyre
{
  using two_fluid_internal::Coupling;
  using two_fluid_internal::FluxFit;
  using two_fluid_internal::particle_wall_face;
  using two_fluid_internal::two_point;

  namespace
  {
    /// The particles' momentum multigrid (Particle momentum
    /// preconditioner = amg): smoothed aggregation on the matrix's
    /// diffusion-like rows, an ILU smoother for its convection.
    TrilinosWrappers::PreconditionAMG::AdditionalData
    particle_amg_data()
    {
      TrilinosWrappers::PreconditionAMG::AdditionalData data;
      data.elliptic      = true;
      data.smoother_type = "ILU";
      return data;
    }

    /**
     * The rotating frame's Coriolis force on the momentum component d,
     * (−2ω e × U)_d with coriolis = 2ω, times the cell's V ρ α, added to
     * rhs; latest(c) is component c's latest velocity.
     *
     * It couples the components normal to the axis e (u_x and u_y for the z
     * axis) and is taken by a Gauss–Seidel sweep: a component sees the new
     * values of those solved before it and the extrapolated U^n of the
     * others. The sweep's order alternates from step to step. For the
     * rotation about z alone the two steps' map is then neutral (spectral
     * radius 1 to round-off for 2ωΔt up to 0.3 with BDF2), where either
     * fixed order grows by 2e-7 per step at 2ωΔt = 0.03 and 1.6e-6 at 0.05,
     * and the force explicit in both by 6e-7 and 4.7e-6. About the z axis
     * the sweep is x, y or y, x (z, uncoupled, last), and about x or y it
     * takes the two coupled components in the same alternation, neutral as
     * well. About any other axis it is x, y, z or z, y, x; in a model of
     * the sweep it grows by up to 5.4e-7 per step at 2ωΔt = 0.05 and 7e-4
     * at 0.3 (eight directions).
     */
    template <int dim, typename Latest>
    void
    add_coriolis(DistributedVector &rhs, const RotationAxis<dim> &axis, const unsigned int d,
                 const double coriolis, const std::vector<double> &volume, const double density,
                 const std::vector<double> &alpha, const Latest &latest)
    {
      const unsigned int n_owned = rhs.locally_owned_size();
      if (!axis.along_z())
        {
          // (−2ω e × U)_d = −2ω (e_{d+1} u_{d+2} − e_{d+2} u_{d+1}).
          const Tensor<1, dim> e = axis.direction();
          for (const unsigned int j : {1u, 2u})
            {
              const DistributedVector &other_u = latest((d + j) % dim);
              const double             e_other = e[(d + 3 - j) % dim];
              const double             sign    = j == 2 ? -1. : 1.;
              for (unsigned int i = 0; i < n_owned; ++i)
                rhs.local_element(i) += sign * coriolis * e_other * volume[i] * density *
                                        alpha[i] * other_u.local_element(i);
            }
        }
      else if (d < 2)
        {
          // About z: (−2ω e_z × U)_x = 2ω u_y, (−2ω e_z × U)_y = −2ω u_x.
          const DistributedVector &other_u = latest(1 - d);
          const double             sign    = d == 0 ? 1. : -1.;
          for (unsigned int i = 0; i < n_owned; ++i)
            rhs.local_element(i) +=
              sign * coriolis * volume[i] * density * alpha[i] * other_u.local_element(i);
        }
    }
  } // namespace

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
    MomentumSystem system;
    system.k = k;
    assemble_momentum(t, dt, system);
    store_coupling_coefficients(system, dt);
    // One preconditioner serves both components and every sweep of the
    // step: their matrix is the same.
    const TrilinosWrappers::PreconditionBase &preconditioner =
        multigrid_momentum(k) ?
            static_cast<const TrilinosWrappers::PreconditionBase &>(
                particle_momentum_amg.get(matrix, particle_amg_data())) :
            momentum_ilu[k].get(matrix, TrilinosWrappers::PreconditionILU::AdditionalData(
                                            parameters.momentum_ilu_fill));
    const std::array<DistributedVector, dim> carried = extrapolated_velocity(k, system.ratio);
    explicit_convection(carried, system);
    explicit_stress(system);
    solve_momentum(system, carried, preconditioner, t, dt);
    // Further sweeps of the particles' prediction take the explicit terms
    // (the stress's transpose, bulk and non-orthogonal parts, the SOLU
    // correction) from the sweep before instead of from U^n extrapolated.
    const unsigned int sweeps = k == solid ? parameters.particle_prediction_sweeps : 1;
    for (unsigned int s = 1; s < sweeps; ++s)
      {
        std::array<DistributedVector, dim> latest;
        for (unsigned int e = 0; e < dim; ++e)
          {
            latest[e] = predicted[k][e];
            latest[e].update_ghost_values();
          }
        explicit_convection(latest, system);
        explicit_stress(system);
        solve_momentum(system, latest, preconditioner, t, dt);
      }
  }

  template <int dim>
  void
  TwoFluidProblem<dim>::assemble_momentum(const double t, const double dt, MomentumSystem &system)
  {
    const unsigned int    k     = system.k;
    const double          ratio = parameters.bdf2 && previous_dt > 0 ? dt / previous_dt : 0.;
    const BdfCoefficients bdf   = bdf2_coefficients(ratio);
    const double          a0 = bdf.a0, a1 = bdf.a1, a2 = bdf.a2;
    const unsigned int    n_owned = space.n_owned(), n_local = space.n_local();
    system.ratio               = ratio;
    system.a0                  = a0;
    system.a1                  = a1;
    system.a2                  = a2;
    std::vector<double> &alpha = system.alpha, &mu = system.mu;
    alpha.resize(n_local);
    mu.resize(n_local);
    for (unsigned int i = 0; i < n_local; ++i)
      {
        const double a = k == solid ? alpha_p.local_element(i) : 1 - alpha_p.local_element(i);
        alpha[i]       = std::max(a, parameters.particles.residual_alpha);
        mu[i]          = k == solid ? particle_viscosity[i] : alpha[i] * parameters.gas.viscosity;
      }
    FaceFluxes &rel = system.rel;
    relative_fluxes(k, t, rel);
    std::vector<double> &diagonal = system.diagonal, &convection = system.convection;
    diagonal.assign(n_owned, 0.);
    convection.assign(n_owned, 0.);
    std::array<std::vector<Coupling<dim>>, 2> coupling;
    for (unsigned int i = 0; i < n_owned; ++i)
      diagonal[i] =
          a0 * density[k] * alpha[i] * space.volume[i] / dt + drag_coefficient[i] * space.volume[i];
    auto inner = [&](const std::vector<FvFace<dim>> &faces, const std::vector<double> &phi,
                     std::vector<Coupling<dim>> &out) {
      out.resize(faces.size());
      for (unsigned int f = 0; f < faces.size(); ++f)
        {
          const FvFace<dim> &face = faces[f];
          const unsigned int l = face.cell[0], r = face.cell[1];
          const double       M = density[k] * phi[f] * (phi[f] >= 0 ? alpha[l] : alpha[r]);
          const double       D =
              0.5 * (mu[l] + mu[r]) * two_point(face, space.centroid[l], space.centroid[r]);
          const double in_l = std::max(-M, 0.) + D, in_r = std::max(M, 0.) + D;
          out[f] = {in_l, -in_l, -in_r, in_r};
          if (l < n_owned)
            {
              diagonal[l] += in_l;
              convection[l] += std::max(-M, 0.);
            }
          if (r < n_owned)
            {
              diagonal[r] += in_r;
              convection[r] += std::max(M, 0.);
            }
        }
    };
    inner(space.interior_faces, rel.interior, coupling[0]);
    inner(space.mortar_faces, rel.mortar, coupling[1]);
    // Walls: no slip, D (U − U_w) with D = μ |S|/d. A Johnson–Jackson
    // particle wall slips by u_s = λ w (λ the slip fraction, w the pull of
    // particle_wall_face()), so its force on the cell, −G (v − u_s) |S|, is
    // −G (1 − λ) |S| v (the matrix, every component) less λ μ |S| [(∇U)ᵀ
    // n]_t (explicit, `wall_force`), both at the latest velocity; the
    // normal part keeps D: the rest, (D − G (1 − λ) |S|)((U − U_w)·n) n,
    // is added per component in solve_momentum (`wall_normal`).
    const bool slip_wall = k == solid && parameters.particles.johnson_jackson_wall;
    const JohnsonJacksonWall jj = parameters.particles.make_wall_condition();
    std::vector<double> &wall = system.wall, &wall_normal = system.wall_normal;
    wall.assign(space.boundary_faces.size(), 0.);
    wall_normal.assign(slip_wall ? space.boundary_faces.size() : 0, 0.);
    system.wall_force.assign(slip_wall ? space.boundary_faces.size() : 0, Tensor<1, dim>());
    std::array<std::vector<Tensor<1, dim>>, dim> gradient;
    if (slip_wall)
      gradient = two_fluid_internal::component_gradients(
          space, operators,
          [&](const unsigned int d, const unsigned int i) { return velocity[k][d].local_element(i); });
    for (unsigned int f = 0; f < space.boundary_faces.size(); ++f)
      {
        const FvFace<dim> &face = space.boundary_faces[f];
        const FlowBoundary type = boundary_type(face.boundary_id);
        const unsigned int i    = face.cell[0];
        const double       D    = mu[i] * two_point(face, space.centroid[i], face.centroid);
        if (type != FlowBoundary::wall && type != FlowBoundary::moving_wall)
          continue;
        wall[f] = D;
        if (slip_wall)
          {
            const auto pull = particle_wall_face<dim>(face, space.centroid[i], velocity[k], gradient,
                                                 walls.wall_velocity(face, t, face.centroid),
                                                 mu[i], friction_pressure[i]);
            const ParticleWallFace &w = pull.face;
            const double a = parameters.particles.closure_alpha(alpha_p.local_element(i));
            const ParticleWallState state{
                a, g0->evaluate(a).g0,
                std::max(q2p.local_element(i), parameters.particles.agitation_floor),
                w.frictional_pressure};
            const double lambda =
                jj.traction(state, w.conductance, w.tangential_speed).slip_fraction;
            wall[f]               = (1 - lambda) * D;
            wall_normal[f]        = lambda * D;
            system.wall_force[f]  = -lambda * mu[i] * w.area * pull.transpose;
          }
        diagonal[i] += wall[f];
      }
    // (The face couplings' diagonal parts are in `diagonal` already.)
    for (auto &faces : coupling)
      for (auto &c : faces)
        c.ll = c.rr = 0;
    operators.assemble_matrix(diagonal, coupling[0], coupling[1], matrix);
  }

  template <int dim>
  void
  TwoFluidProblem<dim>::store_coupling_coefficients(const MomentumSystem &system, const double dt)
  {
    const unsigned int         k       = system.k;
    const double               a0      = system.a0;
    const unsigned int         n_owned = space.n_owned(), n_local = space.n_local();
    const std::vector<double> &alpha = system.alpha, &mu = system.mu, &diagonal = system.diagonal;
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
    using Coefficient = TwoFluidParameters::ParticleCoefficient;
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
        // The particles' a_p: the matrix's diagonal per volume less `minus`.
        // A symmetry plane is a mirror: the particles' a_p counts the
        // coupling to the cell's mirror image, μ |S|/(2 d), as an interior
        // face of the same shape would. Without it the cells along the plane
        // have a smaller a_p than their neighbours, so a flow that should
        // not vary along the plane (a settling column) does: a column ten
        // cells wide between two such planes packed 0.006 unevenly across
        // its rows; with the mirror it equals the column one cell wide.
        // A Johnson–Jackson wall that lets the particles slip by λ is that
        // far a mirror: its matrix holds (1 − λ) D, a_p counts λ D/2 more.
        std::vector<double> minus(n_owned, 0.);
        for (unsigned int f = 0; f < space.boundary_faces.size(); ++f)
          {
            const FvFace<dim> &face = space.boundary_faces[f];
            const unsigned int i    = face.cell[0];
            if (boundary_type(face.boundary_id) == FlowBoundary::symmetry && i < n_owned)
              minus[i] -=
                  0.5 * mu[i] * two_point(face, space.centroid[i], face.centroid) / space.volume[i];
            else if (!system.wall_normal.empty())
              minus[i] -= 0.5 * system.wall_normal[f] / space.volume[i];
          }
        // Nor does a_p count the convection's part of the diagonal (its
        // inflow couplings): the convective operator, in the form
        // Σ_f M_f (u_f − u_c), has zero row sums, so a smooth force — the
        // inertia of a rotation, turned into a push by the prediction —
        // meets a_time + K + viscosity there, not the whole diagonal. With
        // it, the gas pressure at the faces fell short of the particles'
        // centripetal need: in a rigid rotation of beads as dense as the
        // gas the particles drifted outwards at 1–2e-3 ωR, held only by
        // the drag, and more so on finer meshes (6e-6 ωR without it).
        // With time-and-drag a_p is a0 ρ_p α_p/Δt + K, as the gas's
        // (doc/verification/v5-mms.md). Nearly empty cells (α_p < 1e-3)
        // keep their whole diagonal with either, their a_p then mostly
        // convection: without it the settling drum's emptied freeboard
        // heated to q2p 0.11 m²/s² (against 0.014 with it), and with time
        // and drag alone there it ran away (|U_p| 166 m/s at 2.2 s).
        constexpr double nearly_empty = 1e-3;
        for (unsigned int i = 0; i < n_owned; ++i)
          if (alpha[i] >= nearly_empty)
            switch (parameters.particle_coefficient)
              {
                case Coefficient::time_and_drag:
                  minus[i] = diagonal[i] / space.volume[i] -
                             (a0 * density[k] * alpha[i] / dt + drag_coefficient[i]);
                  break;
                case Coefficient::without_convection:
                  minus[i] += system.convection[i] / space.volume[i];
                  break;
                case Coefficient::whole_diagonal:
                  break;
              }
        ghosted_per_volume(minus, diagonal_per_volume[k]);
        weigh_packed_prediction(system, dt);
      }
  }

  template <int dim>
  void
  TwoFluidProblem<dim>::weigh_packed_prediction(const MomentumSystem &system, const double dt)
  {
    if (!parameters.packed_prediction_forces)
      {
        prediction_force_weight.clear();
        return;
      }
    const unsigned int         n_owned = space.n_owned(), n_local = space.n_local();
    const double               a0    = system.a0;
    const std::vector<double> &alpha = system.alpha;
    // A packed bed carries its forces in the prediction, as the gas
    // does. Its frictional viscosity makes the whole diagonal some
    // 5e4 times its time and drag parts, and a long-wave force such
    // as an excess of p_c meets a resistance μ k² far below the
    // diagonal's μ/h². Through the faces alone, with the whole
    // diagonal, such a force moved the bed hundreds of times more
    // slowly than its equations say: the V4 bed, compacted by the
    // impact, was still 0.009 above its static balance at 3 s and
    // the drum's packed ring stayed at 0.576 against 0.5433. With
    // the forces in the matrix's prediction the bed answers them
    // with its whole operator, and the faces carry only what
    // changes in the step, with a_p = a0 ρ_p α_p/Δt + K.
    //
    // Not in dilute cells nor next to them: with the cells'
    // least-squares ∇Π, whose value at a bed's surface is far from
    // its faces' ΔΠ, the difference over a small a_p made the V4
    // box diverge at 0.7 s when every cell carried its forces. The
    // weight rises linearly from 0 at α_p = 0 to 1 at α_min + 0.05
    // and a cell takes the least of its own and its neighbours'.
    // (With those gradients, a step at α_min left the bed's surface
    // moving at 8e-4 m/s after 3 s, the ramp 1.1e-4. With the
    // faces' forces, fitted (compute_force_gradients()), every cell
    // carrying them diverged at 4.7 s and the cell's own weight
    // alone gave the ramp's 1.5e-4 m/s.)
    const double full = parameters.particles.alpha_min + 0.05;
    std::vector<double> own(n_local);
    for (unsigned int i = 0; i < n_local; ++i)
      own[i] = std::clamp(alpha_p.local_element(i) / full, 0., 1.);
    DistributedVector least(space.get_partitioner());
    for (unsigned int i = 0; i < n_owned; ++i)
      least.local_element(i) = own[i];
    for (const auto *faces : {&space.interior_faces, &space.mortar_faces})
      for (const FvFace<dim> &face : *faces)
        for (const unsigned int side : {0u, 1u})
          if (const unsigned int i = face.cell[side]; i < n_owned)
            least.local_element(i) =
                std::min(least.local_element(i), own[face.cell[1 - side]]);
    least.update_ghost_values();
    prediction_force_weight.resize(n_local);
    for (unsigned int i = 0; i < n_local; ++i)
      {
        const double w             = least.local_element(i);
        prediction_force_weight[i] = w;
        // The mobility 1/a_p is blended, not a_p: the viscous part makes the
        // coefficient's own a_p some 5e4 times its time and drag parts in a
        // packed bed, so that a linear blend of a_p is that viscous a_p even
        // at w = 0.95, and the drum's packed ring (α_p 0.52-0.54, where w is
        // 0.94-0.98) stayed at 0.549 at the wall against its balance's
        // 0.5433 (0.5411 with the mobility blended).
        const double time_and_drag = a0 * density[solid] * alpha[i] / dt + drag_coefficient[i];
        diagonal_per_volume[solid][i] =
            1. / (w / time_and_drag + (1 - w) / diagonal_per_volume[solid][i]);
      }
  }

  template <int dim>
  std::array<DistributedVector, dim>
  TwoFluidProblem<dim>::extrapolated_velocity(const unsigned int k, const double ratio) const
  {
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
    const unsigned int                 n_local = space.n_local();
    std::array<DistributedVector, dim> carried = turned_velocity(k);
    if (ratio > 0)
      {
        const std::array<DistributedVector, dim> before =
            turned_velocity(k, velocity_old, step_rotation + previous_rotation);
        for (unsigned int e = 0; e < dim; ++e)
          for (unsigned int i = 0; i < n_local; ++i)
            carried[e].local_element(i) =
                (1 + ratio) * carried[e].local_element(i) - ratio * before[e].local_element(i);
      }
    return carried;
  }

  template <int dim>
  void
  TwoFluidProblem<dim>::explicit_convection(const std::array<DistributedVector, dim> &carried,
                                            MomentumSystem                           &system)
  {
    const unsigned int         k       = system.k;
    const unsigned int         n_owned = space.n_owned(), n_local = space.n_local();
    const std::vector<double> &alpha = system.alpha;
    const FaceFluxes          &rel   = system.rel;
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
    std::array<std::vector<double>, dim> &convective_correction     = system.convective_correction;
    auto                                  add_convective_correction = [&](const unsigned int e) {
      auto inside = [](types::boundary_id, const Point<dim> &, const double u) { return u; };
      convective_correction[e].assign(n_owned, 0.);
      operators.add_reconstruction_correction(carried[e], mass_flux, reconstruction, inside,
                                              convective_correction[e]);
    };
    std::vector<Tensor<2, dim>> &grad_u = system.grad_u;
    grad_u.resize(n_local);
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
  }

  template <int dim>
  void
  TwoFluidProblem<dim>::explicit_stress(MomentumSystem &system) const
  {
    const unsigned int                 k       = system.k;
    const unsigned int                 n_owned = space.n_owned(), n_local = space.n_local();
    const std::vector<double>         &mu     = system.mu;
    const std::vector<Tensor<2, dim>> &grad_u = system.grad_u;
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
    std::vector<Tensor<1, dim>> &transpose_force = system.transpose_force;
    transpose_force.assign(n_owned, Tensor<1, dim>());
    for (const auto *faces : {&space.interior_faces, &space.mortar_faces})
      for (const FvFace<dim> &face : *faces)
        {
          const unsigned int   l = face.cell[0], r = face.cell[1];
          const Tensor<2, dim> g    = 0.5 * (grad_u[l] + grad_u[r]);
          const double         mu_f = 0.5 * (mu[l] + mu[r]);
          const double         D_f  = 0.5 * (divergence_of[l] + divergence_of[r]);
          const double b_f = 0.5 * (bulk[l] * divergence_of[l] + bulk[r] * divergence_of[r]);
          const Tensor<1, dim> k_vec =
              face.area_vector - two_point(face, space.centroid[l], space.centroid[r]) *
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
  }

  template <int dim>
  void
  TwoFluidProblem<dim>::solve_momentum(const MomentumSystem                     &system,
                                       const std::array<DistributedVector, dim> &carried,
                                       const TrilinosWrappers::PreconditionBase &preconditioner,
                                       const double                              t,
                                       const double dt)
  {
    const unsigned int                          k     = system.k;
    const unsigned int                          other = 1 - k;
    const double                                a1 = system.a1, a2 = system.a2;
    const unsigned int                          n_owned = space.n_owned();
    const std::vector<double>                  &alpha = system.alpha, &mu = system.mu;
    const std::vector<double> &diagonal = system.diagonal, &wall = system.wall,
                              &wall_normal = system.wall_normal;
    const std::array<std::vector<double>, dim> &convective_correction =
        system.convective_correction;
    const std::vector<Tensor<1, dim>> &transpose_force = system.transpose_force;
    // Whether any rank has a symmetry plane (the matrix's compress() below
    // is collective, so all ranks must agree on calling it).
    bool any_symmetry = false;
    for (const FvFace<dim> &face : space.boundary_faces)
      any_symmetry |= boundary_type(face.boundary_id) == FlowBoundary::symmetry;
    any_symmetry |= !wall_normal.empty();
    any_symmetry      = Utilities::MPI::logical_or(any_symmetry, comm);
    unsigned int most = 0; // GMRES iterations, the most over the components
    // The rotating frame's Coriolis force by a sweep over the components
    // (add_coriolis()).
    const double         coriolis = rotating_frame ? 2 * walls.frame_omega(t) : 0.;
    const bool           along_z  = walls.axis.along_z();
    std::array<bool, dim> solved{};
    for (unsigned int n = 0; n < dim; ++n)
      {
        const unsigned int d = coriolis == 0 || coriolis_first == 0 ? n :
                               along_z                             ? (n < 2 ? 1 - n : n) :
                                                                     dim - 1 - n;
        DistributedVector rhs(space.get_partitioner());
        // The symmetry planes' normal stress on component d: its own part,
        // D n_d² U_d, in the matrix (for this component only), the other
        // components' part explicit.
        std::vector<std::pair<unsigned int, double>> symmetry_diagonal;
        for (unsigned int i = 0; i < n_owned; ++i)
          rhs.local_element(i) =
              space.volume[i] * (-density[k] * alpha[i] / dt *
                                     (a1 * velocity[k][d].local_element(i) +
                                      a2 * velocity_old[k][d].local_element(i)) +
                                 drag_coefficient[i] * velocity[other][d].local_element(i) +
                                 prediction_force(k, i)[d]) +
              transpose_force[i][d] -
              (convective_correction[d].empty() ? 0. : convective_correction[d][i]) +
              (manufactured ? space.volume[i] * manufactured_sources[i].momentum[k][d] : 0.);
        if (coriolis != 0)
          add_coriolis(rhs, walls.axis, d, coriolis, space.volume, density[k], alpha,
                       [&](const unsigned int c) -> const DistributedVector & {
                         return solved[c] ? predicted[k][c] : carried[c];
                       });
        for (unsigned int f = 0; f < space.boundary_faces.size(); ++f)
          {
            const FvFace<dim> &face = space.boundary_faces[f];
            const unsigned int i    = face.cell[0];
            const FlowBoundary type = boundary_type(face.boundary_id);
            if (type == FlowBoundary::wall || type == FlowBoundary::moving_wall)
              {
                const Tensor<1, dim> w = walls.wall_velocity(face, t, face.centroid);
                rhs.local_element(i) += wall[f] * w[d];
                if (wall_normal.empty() || wall_normal[f] == 0)
                  continue;
                rhs.local_element(i) += system.wall_force[f][d];
                // A Johnson–Jackson wall's normal part E ((U − U_w)·n) n,
                // E = λ D: its own component implicit, as a symmetry
                // plane's, the others from the latest velocity.
                const double         E = wall_normal[f];
                const Tensor<1, dim> n = face.area_vector / face.area_vector.norm();
                double               others = 0;
                for (unsigned int e = 0; e < dim; ++e)
                  if (e != d)
                    others += (velocity[k][e].local_element(i) - w[e]) * n[e];
                rhs.local_element(i) += E * (n[d] * n[d] * w[d] - others * n[d]);
                symmetry_diagonal.emplace_back(i, E * n[d] * n[d]);
              }
            else if (type == FlowBoundary::symmetry)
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
                       space.get_partitioner()->local_to_global(i), sign * D);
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
        const unsigned int it = krylov_solve<TrilinosWrappers::SolverGMRES>(
            k == gas ? "gas momentum" : "particle momentum", t, matrix, rhs, predicted[k][d],
            preconditioner, parameters.gas.solver_tolerance, parameters.gas.solver_max_iterations,
            scale, [&]() {
              if (multigrid_momentum(k))
                particle_momentum_amg.rebuild(matrix, particle_amg_data());
              else
                momentum_ilu[k].rebuild(matrix, TrilinosWrappers::PreconditionILU::AdditionalData(
                                                    parameters.momentum_ilu_fill));
            });
        add_symmetry_diagonal(-1.);
        solved[d] = true;
        momentum_iterations[k] += it;
        most = std::max(most, it);
      }
    if (multigrid_momentum(k))
      particle_momentum_amg.record(most);
    else
      momentum_ilu[k].record(most);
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
    if (!parameters.packed_prediction_forces)
      {
        fitted_particle_force.clear();
        return;
      }
    // The particles' force as the faces carry it, F_f = α_p,f ρ_p g·S −
    // α_p,f (a Δp + ∇p_f·k) − (a ΔΠ + ∇Π_f·k), fitted per cell as the
    // velocities are (v minimising Σ_f (v·S_f − F_f)²/|S_f|) over its
    // interior and mortar faces. Where the faces balance (a bed at rest) the
    // cell has no force either. The cells' least-squares gradients instead
    // differ from the faces' differences at first order next to a curved
    // wall, and through the small a_p of a packed cell that drove a
    // circulation of 0.03 m/s in the closed drum's settled bed. A wall's
    // force is whatever the wall's reaction makes it, so a boundary face is
    // no row of the fit. (As a row without force, it gave the wall cells a
    // force that the faces do not carry: the manufactured solution's U_g
    // then stalled at L2 order 0.08 between the box's levels 1 and 2.) A
    // direction that a cell's faces do not see (across a column one cell
    // wide) gets no force.
    const unsigned int n_owned = space.n_owned();
    FluxFit<dim>       fit(n_owned);
    for (const auto *faces : {&space.interior_faces, &space.mortar_faces})
      for (const FvFace<dim> &face : *faces)
        {
          const unsigned int   l = face.cell[0], r = face.cell[1];
          const double         a = two_point(face, space.centroid[l], space.centroid[r]);
          const Tensor<1, dim> kvec =
              face.area_vector - a * (space.centroid[r] - space.centroid[l]);
          const double alpha_f = 0.5 * (alpha_p.local_element(l) + alpha_p.local_element(r));
          const double F =
              alpha_f * density[solid] * body_flux(face, l, r, true) -
              alpha_f * (a * (pressure.local_element(r) - pressure.local_element(l)) +
                         0.5 * (pressure_gradient[l] + pressure_gradient[r]) * kvec) -
              particle_pressure_force(l, r, a, kvec, particle_pressure_gradient);
          fit.add(l, face.area_vector, F);
          fit.add(r, face.area_vector, F);
        }
    for (unsigned int i = 0; i < n_owned; ++i)
      {
        const double largest = trace(fit.M[i]);
        for (const auto &[lambda, e] : eigenvectors(fit.M[i]))
          if (lambda < 1e-6 * largest)
            fit.M[i] += largest * symmetrize(outer_product(e, e));
      }
    std::array<DistributedVector, dim> fitted;
    for (unsigned int d = 0; d < dim; ++d)
      fitted[d].reinit(space.get_partitioner());
    for (unsigned int i = 0; i < n_owned; ++i)
      {
        const Tensor<1, dim> v = fit.solve(i);
        for (unsigned int d = 0; d < dim; ++d)
          fitted[d].local_element(i) = v[d];
      }
    fitted_particle_force = two_fluid_internal::ghosted_vectors<dim>(space, fitted);
  }

  // The members defined here, for each dimension (two_fluid.cc instantiates
  // the class itself).
#define GYRE_INSTANTIATE(DIM)                                                                      \
  template void TwoFluidProblem<DIM>::predict(unsigned int, double, double);                       \
  template void TwoFluidProblem<DIM>::compute_force_gradients();                                   \
  template void TwoFluidProblem<DIM>::assemble_momentum(double, double, MomentumSystem &);         \
  template void TwoFluidProblem<DIM>::store_coupling_coefficients(const MomentumSystem &, double); \
  template void TwoFluidProblem<DIM>::weigh_packed_prediction(const MomentumSystem &, double);      \
  template std::array<DistributedVector, DIM> TwoFluidProblem<DIM>::extrapolated_velocity(         \
      unsigned int, double) const;                                                                 \
  template void TwoFluidProblem<DIM>::explicit_convection(                                         \
      const std::array<DistributedVector, DIM> &, MomentumSystem &);                               \
  template void TwoFluidProblem<DIM>::explicit_stress(MomentumSystem &) const;                     \
  template void TwoFluidProblem<DIM>::solve_momentum(                                              \
      const MomentumSystem &, const std::array<DistributedVector, DIM> &,                          \
      const TrilinosWrappers::PreconditionBase &, double, double);

  GYRE_INSTANTIATE(2)
  GYRE_INSTANTIATE(3)
#undef GYRE_INSTANTIATE
} // namespace gyre
