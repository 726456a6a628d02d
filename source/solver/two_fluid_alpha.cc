// TwoFluidProblem: the α_p transport with the implicit particle pressure
// (the files and their instantiation: two_fluid.cc).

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
  using two_fluid_internal::face_stiffness;
  using two_fluid_internal::two_point;

  namespace
  {
    /// Per owned cell, the sum of `value(kind, f, l, r)` over its interior
    /// (kind 0) and mortar (kind 1) faces, counted out of cell[0] and into
    /// cell[1].
    template <int dim, typename Value>
    std::vector<double>
    net_over_faces(const FiniteVolumeSpace<dim> &space, const Value &value)
    {
      FaceFluxes per_face;
      per_face.boundary.assign(space.boundary_faces.size(), 0.);
      for (unsigned int kind = 0; kind < 2; ++kind)
        {
          const auto &faces = kind == 0 ? space.interior_faces : space.mortar_faces;
          auto       &out   = kind == 0 ? per_face.interior : per_face.mortar;
          out.resize(faces.size());
          for (unsigned int f = 0; f < faces.size(); ++f)
            out[f] = value(kind, f, faces[f].cell[0], faces[f].cell[1]);
        }
      std::vector<double> net;
      cell_flux_sums(space, per_face, &net);
      return net;
    }

    /// Per owned cell, what its faces' `value(kind, f)` take out of it: a
    /// positive value counts against cell[0], a negative one against cell[1].
    template <int dim, typename Value>
    std::vector<double>
    outgoing_over_faces(const FiniteVolumeSpace<dim> &space, const Value &value)
    {
      std::vector<double> out(space.n_owned(), 0.);
      for (unsigned int kind = 0; kind < 2; ++kind)
        {
          const auto &faces = kind == 0 ? space.interior_faces : space.mortar_faces;
          for (unsigned int f = 0; f < faces.size(); ++f)
            {
              const double       v = value(kind, f);
              const unsigned int i = faces[f].cell[v > 0 ? 0 : 1];
              if (i < space.n_owned())
                out[i] += std::abs(v);
            }
        }
      return out;
    }
  } // namespace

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
    const bool high  = !system.high_l[0].empty();
    for (unsigned int kind = 0; kind < 2; ++kind)
      {
        const auto &faces = kind == 0 ? space.interior_faces : space.mortar_faces;
        for (auto *v : {&system.F[kind], &system.D[kind], &system.upwind[kind],
                        &system.delta[kind]})
          v->resize(faces.size());
        for (unsigned int f = 0; f < faces.size(); ++f)
          {
            const unsigned int l = faces[f].cell[0], r = faces[f].cell[1];
            const double       al = a.local_element(l), ar = a.local_element(r);
            const double       d =
                system.pa[kind][f] * face_stiffness(ar - al, system.pc[l], system.pc[r],
                                                    system.stiffness[l] - system.kinetic[l],
                                                    system.stiffness[r] - system.kinetic[r],
                                                    system.kinetic[l], system.kinetic[r]);
            const double F = system.G[kind][f] -
                             (whole ? system.pa[kind][f] * (system.pi[r] - system.pi[l]) : 0.) +
                             d * (ar - al);
            // Out of l: F⁺ α_l + F⁻ α_r − α_F D (α_r − α_l), α_F the α^n that
            // carries F (its upwind cell; the mean where F = 0), so that a
            // steady flux is α_upwind φ_p: zero mass flux through a face
            // then means zero φ_p, and a bed at rest has face velocities at
            // rest. (With the face mean α there, zero mass flux meant a
            // velocity that moves nothing, 6e-4 m/s in the top row of the V4
            // bed.) With SOLU, α_F + δ, δ the explicit extrapolation of α^n
            // from F's upwind cell to the face, in both parts: zero mass
            // flux still means zero φ_p.
            system.F[kind][f]      = F;
            system.D[kind][f]      = d;
            system.upwind[kind][f] = F > 0   ? alpha_p.local_element(l)
                                     : F < 0 ? alpha_p.local_element(r)
                                             : 0.5 * (alpha_p.local_element(l) + alpha_p.local_element(r));
            system.delta[kind][f] = !high ? 0. :
                                    F > 0 ? system.high_l[kind][f] :
                                    F < 0 ? system.high_r[kind][f] : 0.;
          }
      }
    if (high)
      {
        // The explicit part F δ may not take out of a cell more than the
        // time term leaves it (a0 V/Δt b, b = α^n or BDF2's combination): then the right-hand side stays non-negative and,
        // the matrix being an M-matrix, so does α^{n+1}. Each face's δ is
        // scaled by the factor of the cell it takes from (the
        // flux-corrected transport's positivity limit), which keeps the
        // faces antisymmetric and Σ V α conserved. (Unlimited, an emptying
        // cell of the drum's core went to α_p = −4e-6 at 50 s.)
        const std::vector<double> taken = outgoing_over_faces(
            space, [&](const unsigned int kind, const unsigned int f) {
              return system.F[kind][f] * system.delta[kind][f];
            });
        DistributedVector factor(space.get_partitioner());
        for (unsigned int i = 0; i < space.n_owned(); ++i)
          {
            const double allowance =
                system.time_weight * space.volume[i] / system.dt * system.base[i];
            factor.local_element(i) = taken[i] > allowance ? allowance / taken[i] : 1.;
          }
        factor.update_ghost_values();
        for (unsigned int kind = 0; kind < 2; ++kind)
          {
            const auto &faces = kind == 0 ? space.interior_faces : space.mortar_faces;
            for (unsigned int f = 0; f < faces.size(); ++f)
              {
                const double c = system.F[kind][f] * system.delta[kind][f];
                if (c != 0)
                  system.delta[kind][f] *= factor.local_element(faces[f].cell[c > 0 ? 0 : 1]);
              }
          }
      }
    for (unsigned int kind = 0; kind < 2; ++kind)
      {
        const auto &faces = kind == 0 ? space.interior_faces : space.mortar_faces;
        system.coupling[kind].resize(faces.size());
        for (unsigned int f = 0; f < faces.size(); ++f)
          {
            // The M-matrix: columns diagonally dominant by V/Δt, and the
            // implicit part a symmetric diffusion with α_F + δ ≥ 0.
            const double F = system.F[kind][f];
            system.upwind[kind][f] += system.delta[kind][f];
            const double c           = system.upwind[kind][f] * system.D[kind][f];
            system.coupling[kind][f] = {std::max(F, 0.) + c, std::min(F, 0.) - c,
                                        -std::max(F, 0.) - c, -std::min(F, 0.) + c};
          }
      }
  }

  template <int dim>
  double
  TwoFluidProblem<dim>::alpha_linearisation_error(const DistributedVector &a,
                                                  const AlphaSystem &system, const double dt) const
  {
    // The cell residual of the nonlinear equation at `a` (system.pi is Π
    // of `a`) left by the last linearisation, in α_p units:
    // Δt/V Σ_f α_F [φ(a) − φ_linear(a)].
    const unsigned int        n_owned = space.n_owned();
    const std::vector<double> error   = net_over_faces(
        space, [&](const unsigned int kind, const unsigned int f, const unsigned int l,
                   const unsigned int r) {
          const double exact =
              system.G[kind][f] - system.pa[kind][f] * (system.pi[r] - system.pi[l]);
          return system.upwind[kind][f] * (exact - system.linear_flux(kind, f, l, r, a));
        });
    double worst = 0;
    for (unsigned int i = 0; i < n_owned; ++i)
      worst = std::max(worst, std::abs(error[i]) * dt / (system.time_weight * space.volume[i]));
    return Utilities::MPI::max(worst, comm);
  }

  template <int dim>
  void
  TwoFluidProblem<dim>::conserve_alpha_mass(const AlphaSystem &system, DistributedVector &a_new) const
  {
    // The faces are antisymmetric and walls carry no particles, so the
    // exact step keeps Σ V α = Σ V b; the solution of the last
    // linearisation keeps it to the solve's tolerance, and is scaled by one
    // factor to keep it to round-off. Scaling keeps every cell's sign and
    // relative differences: a bed at rest stays uniform. (α from each
    // cell's net face flux at the solution, as before, conserves too, but
    // puts the round-off of the faces' α_r − α_l, times the implicit
    // particle pressure's couplings, into α: with a0 V/Δt some 5000 times
    // below them in a packed bed, 8e-13 in α_p, and a neutrally buoyant bed
    // at rest moved at 2e-9 m/s through its particle pressure.)
    // Both sums compensated (Neumaier): a plain sum over a few thousand
    // cells is good to about 1e-14 only, and the scaled mass drifted by
    // 5e-15 per step (1.2e-12 in the granular shear's 243 steps).
    // One pass and one reduction for both: [mass, its carry, target, its
    // carry].
    double     parts[4] = {0, 0, 0, 0};
    const auto add      = [](double &sum, double &carry, const double x) {
      const double t = sum + x;
      carry += std::abs(sum) >= std::abs(x) ? (sum - t) + x : (x - t) + sum;
      sum = t;
    };
    for (unsigned int i = 0; i < space.n_owned(); ++i)
      {
        add(parts[0], parts[1], space.volume[i] * a_new.local_element(i));
        add(parts[2], parts[3], space.volume[i] * system.base[i]);
      }
    double total[4];
    Utilities::MPI::sum(ArrayView<const double>(parts, 4), comm, ArrayView<double>(total, 4));
    const double mass = total[0] + total[1], target = total[2] + total[3];
    if (mass > 0)
      a_new *= target / mass;
    a_new.update_ghost_values();
  }

  template <int dim>
  std::vector<double>
  TwoFluidProblem<dim>::alpha_net_flux(const AlphaSystem &system, const DistributedVector &a) const
  {
    return net_over_faces(space, [&](const unsigned int kind, const unsigned int f,
                                     const unsigned int l, const unsigned int r) {
      const double al = a.local_element(l), ar = a.local_element(r);
      const double F  = system.F[kind][f];
      return std::max(F, 0.) * al + std::min(F, 0.) * ar + F * system.delta[kind][f] -
             system.upwind[kind][f] * system.D[kind][f] * (ar - al);
    });
  }

  template <int dim>
  void
  TwoFluidProblem<dim>::alpha_solu_parts(const bool limited, const double upwind_below,
                                         AlphaSystem &system)
  {
    // What each side's extrapolation of α^n to the face adds to its cell
    // value (least-squares gradients, Barth–Jespersen limited if asked);
    // none on a face next to a cell below upwind_below.
    operators.compute_gradients(alpha_p, limited);
    const std::vector<Tensor<1, dim>> &grad = operators.gradients();
    for (unsigned int kind = 0; kind < 2; ++kind)
      {
        const auto &faces = kind == 0 ? space.interior_faces : space.mortar_faces;
        system.high_l[kind].resize(faces.size());
        system.high_r[kind].resize(faces.size());
        for (unsigned int f = 0; f < faces.size(); ++f)
          {
            const unsigned int l = faces[f].cell[0], r = faces[f].cell[1];
            const bool dilute =
                std::min(alpha_p.local_element(l), alpha_p.local_element(r)) < upwind_below;
            system.high_l[kind][f] = dilute ? 0. : grad[l] * (faces[f].centroid - space.centroid[l]);
            system.high_r[kind][f] = dilute ? 0. : grad[r] * (faces[f].centroid - space.centroid[r]);
          }
      }
  }

  template <int dim>
  void
  TwoFluidProblem<dim>::solve_alpha_linear(const double t, const AlphaSystem &system,
                                           const DistributedVector &iterate,
                                           DistributedVector       &a_new)
  {
    const unsigned int n_owned = space.n_owned();
    // One ILU serves the step's iterations, and the steps after, as the
    // other systems' do: the matrix changes with α_p's stiffness, by
    // orders of magnitude where a cell packs, but a solve that takes
    // 1.5 times (+2) the iterations of the first one after a build, or
    // fails, builds it anew. (Built anew at every iteration, the drum's
    // α_p took 43 % of its first 10 s, 5.8 s; kept, 3.4 s, the profiles
    // the same to 1e-13.)
    const auto &ilu = alpha_ilu.get(matrix);
    // The solve is for the iteration's change δ, A δ = r, with the residual
    // r = a0 V/Δt (b − α) − Σ_f of the iterate formed from the faces'
    // differences α_r − α_l, and r made small against the larger of |r|
    // and |a0 V b/Δt|: the error of α_p is then relative to α_p. Where a
    // cell packs, the implicit particle pressure's couplings outweigh V/Δt
    // by orders of magnitude. Solved for α itself, the residual's round-off
    // (and a target above it, relative to |diag(A) α|) scales with those
    // couplings, and the stiff face mobility of a packed bed turned it into
    // speed: a neutrally buoyant bed at rest (α_p 0.55, the particles' face
    // coefficient time-and-drag, no gravity) moved at 1.4e-8 m/s in its
    // first step, and at 4.5e-7 m/s with the target relative to |diag(A) α|.
    const std::vector<double> net = alpha_net_flux(system, iterate);
    DistributedVector residual(space.get_partitioner()), delta(space.get_partitioner());
    double            reference = 0;
    for (unsigned int i = 0; i < n_owned; ++i)
      {
        const double w            = system.time_weight * space.volume[i] / system.dt;
        residual.local_element(i) = w * (system.base[i] - iterate.local_element(i)) - net[i];
        reference += std::pow(w * system.base[i], 2);
      }
    reference = std::sqrt(Utilities::MPI::sum(reference, comm));
    alpha_ilu.record(krylov_solve<TrilinosWrappers::SolverGMRES>(
        "volume fraction", t, matrix, residual, delta, ilu, parameters.gas.solver_tolerance,
        parameters.gas.solver_max_iterations, reference, [&]() { alpha_ilu.rebuild(matrix); }));
    for (unsigned int i = 0; i < n_owned; ++i)
      a_new.local_element(i) = iterate.local_element(i) + delta.local_element(i);
  }

  template <int dim>
  double
  TwoFluidProblem<dim>::limit_newton_step(const DistributedVector &iterate, const double cap,
                                          DistributedVector &a_new) const
  {
    const unsigned int n_owned = space.n_owned();
    // A Newton step from below on the convex p_c overshoots its root:
    // no cell goes more than halfway to α_max in one iteration (one
    // factor for all cells: a combination of two conservative states is
    // conservative).
    double lambda = 1;
    for (unsigned int i = 0; i < n_owned; ++i)
      {
        const double a0 = iterate.local_element(i), a1 = a_new.local_element(i);
        const double limit = a0 + 0.5 * (cap - a0);
        if (a1 > limit && a1 > a0)
          lambda = std::min(lambda, (limit - a0) / (a1 - a0));
      }
    lambda = Utilities::MPI::min(lambda, comm);
    if (lambda < 1)
      for (unsigned int i = 0; i < n_owned; ++i)
        a_new.local_element(i) = iterate.local_element(i) +
                                 lambda * (a_new.local_element(i) - iterate.local_element(i));
    return lambda;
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
    // tolerance, and to round-off by conserve_alpha_mass(). With the α_p
    // part of Π alone the force is linear in α_p: one iteration.
    const unsigned int n_owned = space.n_owned();
    const double       cap     = parameters.particles.alpha_max * (1 - 1e-10);
    const bool         whole   = parameters.whole_particle_pressure;
    FaceFluxes         rel;
    relative_fluxes(solid, t, rel);
    // The time term a0 V/Δt (α^{n+1} − b), b = α^n with backward Euler,
    // −(a1 α^n + a2 α^{n−1})/a0 with BDF2. BDF2's negative weight of
    // α^{n−1} makes b negative where a cell empties by more than a factor
    // (1 + r)²/r² in a step (4 at a constant step); then this step is
    // taken with backward Euler, everywhere, so that Σ V α stays conserved.
    BdfCoefficients bdf = bdf2_coefficients(0.);
    std::vector<double> base(n_owned);
    for (const bool second_order : {parameters.alpha_bdf2 && previous_dt > 0, false})
      {
        bdf            = bdf2_coefficients(second_order ? dt / previous_dt : 0.);
        bool positive  = true;
        for (unsigned int i = 0; i < n_owned; ++i)
          {
            base[i] = -(bdf.a1 * alpha_p.local_element(i) + bdf.a2 * alpha_p_old.local_element(i)) /
                      bdf.a0;
            positive = positive && base[i] >= 0;
          }
        if (!second_order || Utilities::MPI::min(positive ? 1 : 0, comm) == 1)
          break;
        ++alpha_first_order_steps;
      }
    // A manufactured solution's source s_p, at t_n+1: a0 V/Δt (α − b) + Σ_f
    // = V s_p is the same equation with b + Δt s_p/a0.
    if (manufactured)
      for (unsigned int i = 0; i < n_owned; ++i)
        base[i] += dt / bdf.a0 * manufactured_sources[i].volume[solid];
    std::vector<double> diagonal(n_owned);
    for (unsigned int i = 0; i < n_owned; ++i)
      diagonal[i] = bdf.a0 * space.volume[i] / dt;
    // Per face: π_p,f a_f, and G_f = φ_p,rel + π_p,f a_f ΔΠ^n; per cell, Π
    // of the iterate (of α^n first).
    AlphaSystem system;
    system.pi        = particle_pressure;
    system.stiffness = particle_stiffness;
    system.kinetic   = kinetic_stiffness;
    system.pc        = friction_pressure;
    system.base      = base;
    system.time_weight = bdf.a0;
    system.dt          = dt;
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
    // The SOLU part of the faces' α_p (explicit, from α^n): what each
    // side's extrapolation to the face adds to its cell value.
    const Reconstruction alpha_reconstruction =
        reconstruction_from_name(parameters.alpha_reconstruction);
    // Faces next to a nearly empty cell stay upwind: with SOLU there and
    // BDF2, the settling drum's emptied freeboard (α_p down to 1e-35) ran
    // away to 38 m/s and q2p 1.6e3 m²/s² (upwind below 1e-6: 21 m/s; below
    // 1e-3: at rest, as with first-order upwinding).
    constexpr double upwind_below = 1e-3;
    if (alpha_reconstruction != Reconstruction::first_order)
      alpha_solu_parts(alpha_reconstruction == Reconstruction::solu_limited, upwind_below, system);
    const unsigned int max_iterations = whole ? 30 : 1;
    constexpr double   tolerance      = 1e-7; // of α_p
    // (A copy of a distributed vector has its ghost values zeroed: the
    // faces between ranks need them.)
    DistributedVector iterate(alpha_p), a_new(alpha_p);
    iterate.update_ghost_values();
    unsigned int m = 0;
    for (;; ++m)
      {
        linearise_alpha(iterate, system);
        operators.assemble_matrix(diagonal, system.coupling[0], system.coupling[1], matrix);
        solve_alpha_linear(t, system, iterate, a_new);
        const double lambda = whole ? limit_newton_step(iterate, cap, a_new) : 1.;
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
    conserve_alpha_mass(system, a_new);
    // The particle flux (absolute) with its particle-pressure force at the
    // new α_p, as the last linearisation gives it.
    for (unsigned int kind = 0; kind < 2; ++kind)
      {
        const auto &faces   = kind == 0 ? space.interior_faces : space.mortar_faces;
        auto       &phi     = kind == 0 ? flux[solid].interior : flux[solid].mortar;
        const auto &phi_rel = kind == 0 ? rel.interior : rel.mortar;
        for (unsigned int f = 0; f < phi.size(); ++f)
          phi[f] +=
              system.linear_flux(kind, f, faces[f].cell[0], faces[f].cell[1], a_new) - phi_rel[f];
      }
    alpha_p_old = alpha_p;
    alpha_p     = a_new;
    alpha_p.update_ghost_values();
  }

  // The members defined here, for each dimension (two_fluid.cc instantiates
  // the class itself).
#define GYRE_INSTANTIATE(DIM)                                                                      \
  template void TwoFluidProblem<DIM>::linearise_alpha(const DistributedVector &, AlphaSystem &)    \
      const;                                                                                       \
  template void TwoFluidProblem<DIM>::conserve_alpha_mass(const AlphaSystem &, DistributedVector &) \
      const;                                                                                       \
  template double TwoFluidProblem<DIM>::alpha_linearisation_error(                                 \
      const DistributedVector &, const AlphaSystem &, double) const;                               \
  template void TwoFluidProblem<DIM>::transport_alpha(double, double);                           \
  template void TwoFluidProblem<DIM>::alpha_solu_parts(bool, double, AlphaSystem &);               \
  template std::vector<double> TwoFluidProblem<DIM>::alpha_net_flux(const AlphaSystem &,           \
                                                                   const DistributedVector &)     \
      const;                                                                                       \
  template void TwoFluidProblem<DIM>::solve_alpha_linear(double, const AlphaSystem &,              \
                                                         const DistributedVector &,                \
                                                         DistributedVector &);                     \
  template double TwoFluidProblem<DIM>::limit_newton_step(const DistributedVector &, double,       \
                                                          DistributedVector &) const;

  GYRE_INSTANTIATE(2)
  GYRE_INSTANTIATE(3)
#undef GYRE_INSTANTIATE
} // namespace gyre
