#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_solver.h>

#include <gyre/fv/bdf.h>
#include <gyre/fv/linear_solve.h>
#include <gyre/solver/granular_temperature.h>

#include <cmath>

namespace gyre
{
  template <int dim>
  using FaceCoupling = typename ScalarOperators<dim>::FaceCoupling;

  template <int dim>
  GranularTemperature<dim>::GranularTemperature(const FiniteVolumeSpace<dim> &space,
                                                const ParticleParameters     &particles,
                                                const ScalarOperators<dim>   *shared_structure)
    : space(space)
    , particles(particles)
    , g0(particles.make_radial_distribution())
    , wall_condition(particles.make_wall_condition())
    , agitation_operators(space)
    , reconstruction(reconstruction_from_name(particles.agitation_reconstruction))
    , structure(space)
    , shared_structure(shared_structure)
  {
    velocity_operators.reserve(dim);
    for (unsigned int d = 0; d < dim; ++d)
      velocity_operators.emplace_back(space);
  }

  template <int dim>
  void
  GranularTemperature<dim>::reinit()
  {
    for (auto &ops : velocity_operators)
      ops.reinit();
    if (reconstruction != Reconstruction::first_order)
      agitation_operators.reinit();
    if (!shared_structure)
      structure.reinit();
  }

  template <int dim>
  KineticTheoryOutputs
  GranularTemperature<dim>::closures(const double alpha_p,
                                     const double q2p,
                                     const double inverse_tau_drag,
                                     const double shear_rate_squared) const
  {
    return simonin_kinetic_theory(
      particles.kinetic_inputs(alpha_p, q2p, *g0, inverse_tau_drag, shear_rate_squared));
  }

  template <int dim>
  double
  GranularTemperature<dim>::face_conductivity(const unsigned int         l,
                                              const unsigned int         r,
                                              const std::vector<double> &mass,
                                              const std::vector<double> &conductivity) const
  {
    const double ml = mass[l], mr = mass[r];
    if (particles.conductivity_mass_harmonic)
      return 2 * ml * mr / (ml + mr) * 0.5 * (conductivity[l] + conductivity[r]);
    const double kl = ml * conductivity[l], kr = mr * conductivity[r];
    return kl + kr > 0 ? 2 * kl * kr / (kl + kr) : 0.;
  }

  template <int dim>
  std::vector<double>
  GranularTemperature<dim>::second_order_correction(const ParticleState<dim>  &state,
                                                    const std::vector<double> &mass,
                                                    const std::vector<double> &conductivity,
                                                    const DistributedVector   &q_iterate)
  {
    if (reconstruction == Reconstruction::first_order)
      return {};
    // The mass fluxes m = α_p,upwind ρ_p φ of the matrix's convection;
    // walls and symmetry planes carry none.
    FaceFluxes mass_flux;
    auto       carried = [&](const std::vector<FvFace<dim>> &faces, const std::vector<double> &phi,
                       std::vector<double> &out) {
      out.resize(faces.size());
      for (unsigned int f = 0; f < faces.size(); ++f)
        out[f] = phi[f] * (phi[f] >= 0 ? mass[faces[f].cell[0]] : mass[faces[f].cell[1]]);
    };
    carried(space.interior_faces, state.flux->interior, mass_flux.interior);
    carried(space.mortar_faces, state.flux->mortar, mass_flux.mortar);
    mass_flux.boundary.assign(space.boundary_faces.size(), 0.);
    agitation_operators.compute_gradients(q_iterate,
                                          reconstruction == Reconstruction::solu_limited);
    auto inside = [](types::boundary_id, const Point<dim> &, const double q) { return q; };
    // Σ_f m_f q_f differs between the conservative and the non-conservative
    // form by q_c Σ_f m_f, which both reconstructions share.
    std::vector<double> correction(space.n_owned(), 0.);
    agitation_operators.add_reconstruction_correction(q_iterate, mass_flux, reconstruction, inside,
                                                      correction);
    // The conduction's non-orthogonal part, −(α_p ρ_p K)_f ∇q_f·k with
    // k = S − a d and ∇q_f the mean of the cells' unlimited gradients (the
    // matrix holds the two-point part a (q_r − q_l)). Without it the
    // drum's q2p converged at order 1.0 in L2 between its two finest levels
    // (doc/verification/v5-mms.md).
    if (reconstruction == Reconstruction::solu_limited)
      agitation_operators.compute_gradients(q_iterate, false);
    agitation_operators.add_diffusive_outflow(
      q_iterate,
      [&](const unsigned int l, const unsigned int r) {
        return face_conductivity(l, r, mass, conductivity);
      },
      false,
      correction);
    return correction;
  }

  template <int dim>
  void
  GranularTemperature<dim>::face_couplings(const std::vector<FvFace<dim>> &faces,
                                           const std::vector<double>      &phi,
                                           const std::vector<double>      &mass,
                                           const std::vector<double>      &conductivity,
                                           std::vector<FaceCoupling<dim>> &out) const
  {
    // Convection Σ_f m_f (q_f − q_c), upwind: only inflow faces count,
    // m = α_p,upwind ρ_p φ; diffusion with the harmonic mean of α_p ρ_p K,
    // or that of α_p ρ_p times the mean of K (Agitation conductivity at
    // faces).
    out.resize(faces.size());
    for (unsigned int f = 0; f < faces.size(); ++f)
      {
        const FvFace<dim> &face = faces[f];
        const unsigned int l = face.cell[0], r = face.cell[1];
        const double       F = phi[f];
        const double       m = F * (F >= 0 ? mass[l] : mass[r]);
        const Tensor<1, dim> d = space.centroid[r] - space.centroid[l];
        const double D = two_point_coefficient(face.area_vector, d) *
                         face_conductivity(l, r, mass, conductivity);
        // Cell l: inflow when m < 0, from r. Cell r: inflow when m > 0.
        const double cl = std::max(-m, 0.) + D, cr = std::max(m, 0.) + D;
        out[f] = {cl, -cl, -cr, cr};
      }
  }

  template <int dim>
  void
  GranularTemperature<dim>::add_wall_terms(const ParticleState<dim> &state,
                                           const DistributedVector  &q_iterate,
                                           std::vector<double>      &diagonal,
                                           DistributedVector        &rhs) const
  {
    // Johnson–Jackson walls: the slip's production C_s u_s² a source, the
    // dissipation b q^{3/2} by Newton about the iterate as the collisions'
    // (b √q* (3/2 q − q*/2)), both at the iterate's C_s and g0.
    for (const ParticleWallFace &w : *state.walls)
      {
        const unsigned int i = w.cell;
        const double       a = particles.closure_alpha((*state.alpha).local_element(i));
        const double q = std::max(q_iterate.local_element(i), particles.agitation_floor);
        const ParticleWallState s{a, g0->evaluate(a).g0, q, w.frictional_pressure};
        const double b = wall_condition.dissipation_factor(s) * std::sqrt(q);
        rhs.local_element(i) +=
          w.area * (wall_condition.traction(s, w.conductance, w.tangential_speed).production +
                    0.5 * b * q);
        diagonal[i] += w.area * 1.5 * b;
      }
  }

  template <int dim>
  unsigned int
  GranularTemperature<dim>::solve_linearised(const ParticleState<dim> &state,
                                             const double              a0,
                                             const double              a1,
                                             const double              a2,
                                             const double              dt,
                                             const DistributedVector  &q_n,
                                             const DistributedVector  &q_nm1,
                                             const DistributedVector  &q_iterate,
                                             DistributedVector        &q_new,
                                             const double              tolerance,
                                             bool                     &positive_rhs,
                                             const PreconditionerUse   use)
  {
    const unsigned int n_owned = space.n_owned();
    const unsigned int n_local = space.n_local();
    const double       rho     = particles.density;

    std::vector<double> diagonal(n_owned);
    std::array<std::vector<FaceCoupling<dim>>, 2> coupling;

    // Cell coefficients on every local cell (ghosts too, for the faces).
    // (The closures floor q2p themselves; the owned cells keep theirs for
    // the sources below.)
    std::vector<double>               mass(n_local), conductivity(n_local);
    std::vector<KineticTheoryOutputs> owned_closures(n_owned);
    auto inverse_tau = [&](const unsigned int i) {
      return state.inverse_tau_drag && !state.inverse_tau_drag->empty() ?
               (*state.inverse_tau_drag)[i] : 0.;
    };
    for (unsigned int i = 0; i < n_local; ++i)
      {
        // α_p as the closures see it (floored at the residual volume
        // fraction): the rows of nearly empty cells (α_p down to 1e-35 in
        // a settled drum's freeboard) stay well scaled, q2p being intensive.
        const double a = particles.closure_alpha((*state.alpha).local_element(i));
        // Ghost cells serve the faces' conductivity alone, which the
        // strain does not change.
        const KineticTheoryOutputs k = closures(a, q_iterate.local_element(i), inverse_tau(i),
                                                i < n_owned ? strain[i] / 2 : 0.);
        mass[i]        = a * rho;
        conductivity[i] = k.K_kinetic + k.K_collisional;
        if (i < n_owned)
          owned_closures[i] = k;
      }

    // The second-order parts' net outflow enters as a sink proportional to
    // q2p, a net inflow as a source: equal to the correction once the
    // iterate converges, and the matrix and the right-hand side keep their
    // signs.
    const std::vector<double> correction =
      second_order_correction(state, mass, conductivity, q_iterate);

    DistributedVector rhs(space.get_partitioner());
    positive_rhs = true;
    for (unsigned int i = 0; i < n_owned; ++i)
      {
        const double a   = particles.closure_alpha((*state.alpha).local_element(i));
        const double                itf = inverse_tau(i);
        const double                q = std::max(q_iterate.local_element(i), particles.agitation_floor);
        const KineticTheoryOutputs &k = owned_closures[i];
        const double V = space.volume[i];

        const double div = divergence[i], SS = strain[i];

        // Positive sources on the right; every sink proportional to q2p
        // on the diagonal (P_p is linear in q2p).
        // λ (∇·U)² + μ S:S/2, and −P_p ∇·U where the flow compresses.
        auto production_of = [&](const KineticTheoryOutputs &c) {
          return c.bulk_viscosity * div * div + 0.5 * c.viscosity * SS +
                 std::max(-c.pressure * div, 0.);
        };
        const double production = production_of(k);
        // The dissipation c(q) q, c ∝ √q, linearised by Newton about the
        // iterate q*: c* q* + (3/2) c* (q − q*) = (3/2) c* q − c* q*/2 —
        // the diagonal stays positive and the rest is a positive source.
        const double c_star = a * rho * (1 - std::pow(particles.restitution, 2)) / 3. *
                              k.inverse_tau_c;
        const double sink =
          (k.pressure / q) * std::max(div, 0.) + 2 * a * rho * itf + 1.5 * c_star;
        const double history = -mass[i] * V / dt *
                               (a1 * q_n.local_element(i) + a2 * q_nm1.local_element(i));
        positive_rhs &= history >= 0;
        rhs.local_element(i) = history + V * (production + 0.5 * c_star * q);
        if (state.source)
          rhs.local_element(i) += V * (*state.source)[i];
        diagonal[i] = mass[i] * V * a0 / dt + V * sink;
        if (!correction.empty())
          {
            diagonal[i] += std::max(correction[i], 0.) / q;
            rhs.local_element(i) += std::max(-correction[i], 0.);
          }

        // The production by Newton as well, P(q*) + P'(q*) (q − q*), P' a
        // difference at the step's α_p and strain. P is concave in q2p with
        // P(0) = 0, so P' ≤ P(q*)/q*; that bound keeps the right-hand side
        // positive in any case. Without it, a cell whose production rivals
        // its time and sink terms (a dilute, sheared cell with slow drag)
        // converges as slowly as their ratio nears 1, or climbs to its root
        // a few-fold per iteration. At most 0.9 of the diagonal's time and
        // sink part is taken off (an M-matrix still). Where P(q*)/q* is
        // below a quarter of that part the fixed point converges fast: with
        // Newton in every cell the drum took 4.69 iterations per step
        // against 4.31. Below the agitation floor P does not change with
        // q2p (the closures see the floor), and an expansion about the
        // floor would change the equation, not only its iteration.
        if (q_iterate.local_element(i) < particles.agitation_floor ||
            production < 0.25 * q * diagonal[i] / V)
          continue;
        const double q_plus = q * (1 + 1e-6);
        const double slope =
          (production_of(closures(a, q_plus, itf, SS / 2)) - production) / (q_plus - q);
        const double newton = std::clamp(slope, 0., std::min(production / q, 0.9 * diagonal[i] / V));
        diagonal[i] -= V * newton;
        rhs.local_element(i) -= V * newton * q;
      }

    if (state.walls)
      add_wall_terms(state, q_iterate, diagonal, rhs);

    face_couplings(space.interior_faces, state.flux->interior, mass, conductivity, coupling[0]);
    face_couplings(space.mortar_faces, state.flux->mortar, mass, conductivity, coupling[1]);
    // Boundaries: zero diffusive flux but for the Johnson–Jackson walls'
    // (above); inflow would carry q2p from outside, of which there is none
    // yet (walls and symmetry carry no mass).
    const ScalarOperators<dim> &assembler = shared_structure ? *shared_structure : structure;
    assembler.assemble_matrix(diagonal, coupling[0], coupling[1], matrix);

    // The residual's scale: the larger of |b| and the size of the terms
    // that balance in each row, |diag(A) q| (q at least the agitation
    // floor, below which q2p does not reach the closures). A target
    // relative to |b| alone fell below round-off twice in a bed settled
    // in the closed drum: once q2p decayed (b → 0; 9 s), and once the
    // conduction between packed cells outweighed b (20 s).
    double scale = 0;
    for (unsigned int i = 0; i < space.n_owned(); ++i)
      scale += std::pow(assembler.assembled_diagonal(i) *
                          std::max(std::abs(q_iterate.local_element(i)), particles.agitation_floor),
                        2);
    scale = std::sqrt(Utilities::MPI::sum(scale, space.get_communicator()));

    if (use == PreconditionerUse::rebuilt)
      ilu.rebuild(matrix);
    const auto &P = use == PreconditionerUse::step_start ? ilu.get(matrix) : ilu.current();
    q_new = q_iterate;
    const unsigned int iterations = krylov_solve<TrilinosWrappers::SolverBicgstab>(
      "agitation (q2p)", state.time, matrix, rhs, q_new, P, tolerance, 1000, scale,
      [&]() { ilu.rebuild(matrix); });
    if (use == PreconditionerUse::step_start)
      ilu.record(iterations);
    return iterations;
  }

  template <int dim>
  AgitationStepReport
  GranularTemperature<dim>::advance(const ParticleState<dim> &state,
                                    const double              dt,
                                    const double              previous_dt,
                                    DistributedVector        &q2p,
                                    DistributedVector        &q2p_old,
                                    const double              tolerance)
  {
    AgitationStepReport report;
    for (unsigned int d = 0; d < dim; ++d)
      velocity_operators[d].compute_gradients((*state.velocity)[d], false);
    // The particles' strain S = ∇U + ∇Uᵀ − (2/3)(∇·U) I and ∇·U of the
    // owned cells, once for all Newton iterations of the step: the
    // production, and the kinetic viscosity's anisotropy.
    strain.resize(space.n_owned());
    divergence.resize(space.n_owned());
    for (unsigned int i = 0; i < space.n_owned(); ++i)
      {
        Tensor<2, dim> grad_u;
        for (unsigned int d = 0; d < dim; ++d)
          grad_u[d] = velocity_operators[d].gradients()[i];
        const double   div = trace(grad_u);
        Tensor<2, dim> S   = grad_u + transpose(grad_u);
        for (unsigned int d = 0; d < dim; ++d)
          S[d][d] -= 2. / 3. * div;
        strain[i]     = scalar_product(S, S);
        divergence[i] = div;
      }

    auto run = [&](const bool bdf2) {
      const BdfCoefficients bdf = bdf2_coefficients(bdf2 ? dt / previous_dt : 0.);
      const double          a0 = bdf.a0, a1 = bdf.a1, a2 = bdf.a2;
      DistributedVector iterate(q2p), next(space.get_partitioner());
      bool              positive = true;
      report.picard_iterations = 0;
      report.linear_iterations = 0;
      report.converged         = false;
      // The ILU of the step's first matrix serves its later iterations
      // until a solve takes clearly more iterations than the first after
      // the ILU's build did: the Newton part of the production moves the
      // diagonal between iterations where q2p changes most.
      unsigned int fresh = 0, last = 0;
      for (unsigned int k = 0; k < 50; ++k)
        {
          const PreconditionerUse use = k == 0                  ? PreconditionerUse::step_start :
                                        ilu.slowed(last, fresh) ? PreconditionerUse::rebuilt :
                                                                  PreconditionerUse::kept;
          last = solve_linearised(state, a0, a1, a2, dt, q2p, q2p_old, iterate, next, tolerance,
                                  positive, use);
          if (use != PreconditionerUse::kept)
            fresh = last;
          report.linear_iterations += last;
          ++report.picard_iterations;
          // Converged when the last change is below a fraction
          // (particles.agitation_tolerance) of what the step changed, or at
          // round-off of q2p itself.
          double change = 0, size = 0, increment = 0;
          for (unsigned int i = 0; i < space.n_owned(); ++i)
            {
              change = std::max(change, std::abs(next.local_element(i) - iterate.local_element(i)));
              size   = std::max(size, std::abs(next.local_element(i)));
              increment = std::max(increment, std::abs(next.local_element(i) - q2p.local_element(i)));
            }
          change    = Utilities::MPI::max(change, space.get_communicator());
          size      = Utilities::MPI::max(size, space.get_communicator());
          increment = Utilities::MPI::max(increment, space.get_communicator());
          iterate   = next;
          if (change <= std::max({particles.agitation_tolerance * increment, 1e-12 * size,
                                  particles.agitation_tolerance * particles.agitation_floor}))
            {
              report.converged = true;
              break;
            }
        }
      double smallest = std::numeric_limits<double>::max();
      for (unsigned int i = 0; i < space.n_owned(); ++i)
        smallest = std::min(smallest, iterate.local_element(i));
      smallest = Utilities::MPI::min(smallest, space.get_communicator());
      return std::make_pair(iterate, smallest > 0 || (smallest >= 0 && positive));
    };
    auto [result, ok] = run(previous_dt > 0);
    if (!ok && previous_dt > 0)
      {
        report.backward_euler = true;
        result                = run(false).first;
      }
    q2p_old = q2p;
    q2p     = result;
    q2p.update_ghost_values();
    q2p_old.update_ghost_values();
    return report;
  }

  template class GranularTemperature<2>;
  template class GranularTemperature<3>;
} // namespace gyre
