// TwoFluidProblem: the drag's partial elimination, the face fluxes and the
// pressure equation (the files and their instantiation: two_fluid.cc).

#include <deal.II/base/utilities.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_solver.h>

#include <gyre/fv/linear_solve.h>
#include <gyre/solver/two_fluid.h>
#include <gyre/solver/two_fluid_internal.h>

#include <algorithm>
#include <cmath>

namespace gyre
{
  using two_fluid_internal::Coupling;
  using two_fluid_internal::face_stiffness;
  using two_fluid_internal::FluxFit;
  using two_fluid_internal::two_point;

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
    const double     ag  = 0.5 * (diagonal_per_volume[gas][l] + diagonal_per_volume[gas][r]);
    const double     ap  = 0.5 * (diagonal_per_volume[solid][l] + diagonal_per_volume[solid][r]);
    const double     K   = 0.5 * (drag_coefficient[l] + drag_coefficient[r]);
    const double     as  = 0.5 * (alpha_p.local_element(l) + alpha_p.local_element(r));
    const double     a_g = 1 - as, det = ag * ap - K * K;
    c.alpha             = {{a_g, as}};
    c.pressure          = {{(ap * a_g + K * as) / det, (K * a_g + ag * as) / det}};
    c.gravity           = {{(ap * density[gas] * a_g + K * density[solid] * as) / det,
                            (K * density[gas] * a_g + ag * density[solid] * as) / det}};
    c.particle_pressure = {{K / det, ag / det}};
    c.stiffness         = face_stiffness(
                alpha_p.local_element(r) - alpha_p.local_element(l), friction_pressure[l],
                friction_pressure[r], particle_stiffness[l] - kinetic_stiffness[l],
                particle_stiffness[r] - kinetic_stiffness[r], kinetic_stiffness[l], kinetic_stiffness[r]);
    return c;
  }

  template <int dim>
  double
  TwoFluidProblem<dim>::particle_pressure_force(const unsigned int l, const unsigned int r,
                                                const double a, const Tensor<1, dim> &kvec,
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
        parameters.whole_particle_pressure
            ? particle_pressure[r] - particle_pressure[l]
            : face_stiffness(alpha_p.local_element(r) - alpha_p.local_element(l),
                             friction_pressure[l], friction_pressure[r],
                             particle_stiffness[l] - kinetic_stiffness[l],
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
    const unsigned int n_local     = space.n_local();
    const bool         with_forces = !prediction_force_weight.empty();
    for (auto &v : prediction_response)
      v.assign(with_forces ? n_local : 0, 0.);
    for (unsigned int i = 0; i < n_local; ++i)
      {
        const double ag = diagonal_per_volume[gas][i], ap = diagonal_per_volume[solid][i];
        const double K   = drag_coefficient[i];
        const double det = ag * ap - K * K;
        for (unsigned int d = 0; d < dim; ++d)
          {
            const double bg =
                ag * predicted[gas][d].local_element(i) - K * velocity[solid][d].local_element(i);
            const double bp =
                ap * predicted[solid][d].local_element(i) - K * velocity[gas][d].local_element(i);
            eliminated[gas][d][i]   = (ap * bg + K * bp) / det;
            eliminated[solid][d][i] = (K * bg + ag * bp) / det;
          }
        // The prediction saw the forces of t_n as cells see them; their
        // response (linear in them) comes off, so that Ū_k is force-free
        // and the faces put back the forces as they see them.
        const Tensor<1, dim> f = prediction_force(gas, i), fp = prediction_force(solid, i);
        for (unsigned int d = 0; d < dim; ++d)
          {
            eliminated[gas][d][i] -= (ap * f[d] + K * fp[d]) / det;
            eliminated[solid][d][i] -= (K * f[d] + ag * fp[d]) / det;
            if (with_forces)
              prediction_response[d][i] = (K * f[d] + ag * fp[d]) / det;
          }
      }
  }

  template <int dim>
  void
  TwoFluidProblem<dim>::eliminated_velocity_gradients()
  {
    for (auto &phase : eliminated_gradient)
      for (auto &g : phase)
        g.clear();
    if (!parameters.with_particles || !parameters.face_velocity_gradients)
      return;
    for (unsigned int k = 0; k < 2; ++k)
      {
        auto g = two_fluid_internal::component_gradients(
            space, operators, [&](const unsigned int d, const unsigned int i) {
              return eliminated[k][d][i];
            });
        for (unsigned int d = 0; d < dim; ++d)
          eliminated_gradient[k][d] = std::move(g[d]);
      }
  }

  template <int dim>
  Tensor<1, dim>
  TwoFluidProblem<dim>::skew_correction(const unsigned int k, const FvFace<dim> &face,
                                        const double wl) const
  {
    // The interpolation by distances, w Ū_l + (1 − w) Ū_r, stands for the
    // value at x_w = w x_l + (1 − w) x_r, which on the drum's O-grid is off
    // the face centroid x_f by a fixed fraction of the cell. For a rigid
    // rotation Ū varies normal to that offset: the face's normal velocity
    // is then wrong by O(ωh) and the cell's divergence by O(ω), at any
    // resolution. The cells' mean least-squares gradient (exact for a
    // linear field) carries the value to x_f: + Ḡ (x_f − x_w).
    //
    // Not the default, for what it does on a polar ring: its faces are off
    // by their sagitta, r Δθ²/8, a second-order offset. Corrected alone it
    // trades the interpolation's error of −u_θ Δθ²/8 (a damping) for one
    // of −(u_θ − r ∂u_θ/∂r) Δθ²/8, and the cell velocities' fit to the
    // fluxes takes that up again every step: it drove the sheared annulus
    // of the granular shear test (cells 25 times as long as they are thick)
    // azimuthally at 0.017 m/s. Carrying each cell's value to x_f by its
    // own gradient instead, w (Ū_l + G_l (x_f − x_l)) + (1 − w)(Ū_r +
    // G_r (x_f − x_r)), which adds w (1 − w)(G_l − G_r)·(x_r − x_l), left the
    // annulus as it was, but at the bed surfaces' sharp bends that term
    // heated the settling drum's freeboard to q2p 0.073 m²/s² (bound 0.05)
    // and took the manufactured box's L2 order of q2p to 1.13, and the
    // suspension at rest of doc/validation/drum.md moved α_p by 0.0091
    // in 1 s, against 0.0033 with the mean gradient.
    Tensor<1, dim> u;
    if (eliminated_gradient[k][0].empty())
      return u;
    const unsigned int   l = face.cell[0], r = face.cell[1];
    const Tensor<1, dim> offset =
        face.centroid - (wl * space.centroid[l] + (1 - wl) * space.centroid[r]);
    for (unsigned int e = 0; e < dim; ++e)
      u[e] = (wl * eliminated_gradient[k][e][l] + (1 - wl) * eliminated_gradient[k][e][r]) * offset;
    return u;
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
    const bool                  rhie_chow = !diagonal_per_volume[gas].empty();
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
            Tensor<1, dim> u;
            for (const unsigned int c : {l, r})
              {
                Tensor<1, dim> uc;
                for (unsigned int d = 0; d < dim; ++d)
                  uc[d] = velocity[k][d].local_element(c);
                if (space.on_rotor[c])
                  uc = space.axis().rotate_vector(uc, step_rotation);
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
                  return k == gas && !fitted_force.empty()
                             ? Tensor<1, dim>(density[gas] * body_acceleration(c) -
                                              cell_force(gas, c))
                             : grad_p[c];
                };
                const Tensor<1, dim> gp  = wl * cell_gradient(l) + (1 - wl) * cell_gradient(r);
                const Tensor<1, dim> gpi = wl * grad_pi[l] + (1 - wl) * grad_pi[r];
                // With the steady interpolation the coefficient is the
                // steady one, c_f/(1 − β), that solve_pressure() gives
                // these faces.
                const double c =
                    fc.pressure[k] /
                    (k == gas && steady_interpolation() ? 1 - interpolation_memory(l, r) : 1.);
                phi += c * (gp * face.area_vector -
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
      return space.on_rotor[i] && step_rotation != 0
                 ? space.axis().rotate_vector(fitted_force[i], step_rotation)
                 : fitted_force[i];
    const double   a  = alpha_p.local_element(i);
    const double   ak = k == solid ? a : 1 - a;
    Tensor<1, dim> f  = density[k] * ak * body_acceleration(i) - ak * pressure_gradient[i];
    if (k == solid)
      f -= particle_pressure_gradient[i];
    return f;
  }

  template <int dim>
  Tensor<1, dim>
  TwoFluidProblem<dim>::frame_gravity(const double theta) const
  {
    // The frame turns by θ(t) about the axis: a fixed gravity turns by −θ
    // in it.
    return theta != 0 ? space.axis().rotate_vector(gravity, -theta) : gravity;
  }

  template <int dim>
  void
  TwoFluidProblem<dim>::update_body_forces(const double t_old, const double theta_old,
                                           const double t)
  {
    if (!rotating_frame)
      return;
    auto potential = [&](const double time, const double theta, const Point<dim> &x) {
      const double     omega = motion.omega(time);
      const Point<dim> y     = space.axis().to_axis(x);
      return -(frame_gravity(theta) * x) - 0.5 * omega * omega * (y[0] * y[0] + y[1] * y[1]);
    };
    const double h = 1e-6 * std::max(1., std::abs(t));
    frame_angular_acceleration =
        motion.is_constant() ? 0. : (motion.omega(t + h) - motion.omega(std::max(t - h, 0.))) /
                                        (t + h - std::max(t - h, 0.));
    // Φ of t_n+1 for the faces' two-point part, which the new pressure
    // balances; the gradient of Φ^n for the cells and the faces'
    // non-orthogonal part, which the pressure of t_n balances (they see
    // its gradient). With Φ^n+1 there too, a mixture in rigid rotation
    // under gravity (turning in the frame) moved at 2.5e-3 m/s.
    DistributedVector phi(space.get_partitioner());
    for (unsigned int i = 0; i < space.n_owned(); ++i)
      phi.local_element(i) = potential(t_old, theta_old, space.centroid[i]);
    phi.update_ghost_values();
    operators.compute_gradients(phi, false);
    body_potential_gradient = operators.gradients();
    body_potential_old.resize(space.n_local());
    for (unsigned int i = 0; i < space.n_local(); ++i)
      body_potential_old[i] = phi.local_element(i);
    for (unsigned int i = 0; i < space.n_owned(); ++i)
      phi.local_element(i) = potential(t, motion.angle(), space.centroid[i]);
    phi.update_ghost_values();
    body_potential.resize(space.n_local());
    for (unsigned int i = 0; i < space.n_local(); ++i)
      body_potential[i] = phi.local_element(i);
  }

  template <int dim>
  Tensor<1, dim>
  TwoFluidProblem<dim>::body_acceleration(const unsigned int i) const
  {
    if (!rotating_frame)
      return gravity;
    return -body_potential_gradient[i] -
           space.axis().rigid_velocity(frame_angular_acceleration, space.centroid[i]);
  }

  template <int dim>
  double
  TwoFluidProblem<dim>::body_flux(const FvFace<dim> &face, const unsigned int l,
                                  const unsigned int r, const bool of_old_time) const
  {
    if (!rotating_frame)
      return gravity * face.area_vector;
    const double euler =
        space.axis().rigid_velocity(frame_angular_acceleration, face.centroid) * face.area_vector;
    if (l == r)
      {
        // A boundary face: the exact acceleration at its centroid.
        const Tensor<1, dim> centrifugal =
            space.axis().centrifugal(motion.omega(motion.time()), face.centroid);
        return (frame_gravity(motion.angle()) + centrifugal) * face.area_vector - euler;
      }
    const double         a    = two_point(face, space.centroid[l], space.centroid[r]);
    const Tensor<1, dim> kvec = face.area_vector - a * (space.centroid[r] - space.centroid[l]);
    const std::vector<double> &phi = of_old_time ? body_potential_old : body_potential;
    return -(a * (phi[r] - phi[l]) +
             0.5 * (body_potential_gradient[l] + body_potential_gradient[r]) * kvec) -
           euler;
  }

  template <int dim>
  Tensor<1, dim>
  TwoFluidProblem<dim>::absolute_velocity(const unsigned int k, const unsigned int i) const
  {
    Tensor<1, dim> u;
    for (unsigned int d = 0; d < dim; ++d)
      u[d] = velocity[k][d].local_element(i);
    if (rotating_frame)
      u += space.axis().rigid_velocity(motion.omega(motion.time()), space.centroid[i]);
    return u;
  }

  template <int dim>
  Tensor<1, dim>
  TwoFluidProblem<dim>::prediction_force(const unsigned int k, const unsigned int i) const
  {
    if (k == gas)
      return cell_force(gas, i);
    if (prediction_force_weight.empty() || prediction_force_weight[i] == 0)
      return Tensor<1, dim>();
    return prediction_force_weight[i] * fitted_particle_force[i];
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
    PressureSystem system;
    prepare_pressure_system(system);
    eliminated_velocity_gradients();
    predict_face_fluxes(space.interior_faces, 0, system);
    predict_face_fluxes(space.mortar_faces, 1, system);
    predict_boundary_fluxes(t, system);
    assemble_pressure_matrix(system);
    DistributedVector p_new(space.get_partitioner());
    solve_pressure_equation(t, system, p_new);
    correct_face_fluxes(system, p_new);
    pressure = p_new;
    pressure.update_ghost_values();
    // The divergence left in the cells (the gas's, without particles; else
    // the volumetric one), relative to the largest gross flux of a cell.
    if (!parameters.with_particles)
      measure_remaining_divergence();
  }

  template <int dim>
  void
  TwoFluidProblem<dim>::prepare_pressure_system(PressureSystem &system)
  {
    const unsigned int n_owned = space.n_owned();
    system.coefficient_interior.resize(space.interior_faces.size());
    system.coefficient_mortar.resize(space.mortar_faces.size());
    system.divergence.assign(n_owned, 0.);
    system.gross.assign(n_owned, 0.);
    // The gas's U^n as the cells carry it to t_n+1 (turned on the rotor),
    // for the memory of the momentum interpolation (interpolation_memory()).
    std::vector<Tensor<1, dim>> &carried_gas = system.carried_gas;
    const bool                   with_memory = steady_interpolation() &&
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
              carried_gas[i] = space.axis().rotate_vector(carried_gas[i], step_rotation);
          }
      }
    system.with_memory   = with_memory;
    system.moving_mortar = with_memory && parameters.gas.method == RotationMethod::rotor_stator;
  }

  template <int dim>
  double
  TwoFluidProblem<dim>::implicit_pressure_coefficient(const PressureSystem &system, const int kind,
                                                      const unsigned int l, const unsigned int r,
                                                      const unsigned int k) const
  {
    const double c_f = face_coefficients(l, r).pressure[k];
    return kind == 1 && system.moving_mortar && k == gas ? c_f / (1 - interpolation_memory(l, r))
                                                         : c_f;
  }

  template <int dim>
  void
  TwoFluidProblem<dim>::predict_face_fluxes(const std::vector<FvFace<dim>> &faces, const int kind,
                                            PressureSystem &system)
  {
    const unsigned int                 n_owned    = space.n_owned();
    const std::vector<Tensor<1, dim>> &grad_p     = pressure_gradient;
    const std::vector<Tensor<1, dim>> &grad_pi    = particle_pressure_gradient;
    std::array<FaceFluxes, 2>         &hat        = system.hat;
    std::vector<double>               &divergence = system.divergence, &gross = system.gross;
    const std::vector<Tensor<1, dim>> &carried_gas          = system.carried_gas;
    const bool                         with_memory          = system.with_memory;
    const bool                         moving_mortar        = system.moving_mortar;
    std::vector<double>               &coefficient_interior = system.coefficient_interior,
                        &coefficient_mortar                 = system.coefficient_mortar;
    auto &c = kind == 0 ? coefficient_interior : coefficient_mortar;
    for (unsigned int k = 0; k < 2; ++k)
      (kind == 0 ? hat[k].interior : hat[k].mortar).assign(faces.size(), 0.);
    for (unsigned int f = 0; f < faces.size(); ++f)
      {
        const FvFace<dim> &face = faces[f];
        const unsigned int l = face.cell[0], r = face.cell[1];
        const double wl = interpolation_weight(face.centroid, space.centroid[l], space.centroid[r]);
        const double a  = two_point(face, space.centroid[l], space.centroid[r]);
        const Tensor<1, dim> kvec = face.area_vector - a * (space.centroid[r] - space.centroid[l]);
        c[f]                      = 0;
        double                 volume = 0;
        const FaceCoefficients fc     = face_coefficients(l, r);
        const double           body   = body_flux(face, l, r);
        for (unsigned int k = 0; k < 2; ++k)
          {
            const double   alpha_f = fc.alpha[k];
            const double   c_f = fc.pressure[k], G_f = fc.gravity[k], P_f = fc.particle_pressure[k];
            Tensor<1, dim> u;
            for (unsigned int d = 0; d < dim; ++d)
              u[d] = wl * eliminated[k][d][l] + (1 - wl) * eliminated[k][d][r];
            u += skew_correction(k, face, wl);
            double phi = u * face.area_vector + G_f * body -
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
                    const double         extra = c_f / (1 - interpolation_memory(l, r)) - c_f;
                    const Tensor<1, dim> gp =
                        wl * (density[gas] * body_acceleration(l) - cell_force(gas, l)) +
                        (1 - wl) * (density[gas] * body_acceleration(r) - cell_force(gas, r));
                    const double m =
                        extra * (gp * face.area_vector - 0.5 * (grad_p[l] + grad_p[r]) * kvec);
                    memory_flux.mortar[f] = m;
                    phi += m;
                  }
                else if (const double beta = interpolation_memory(l, r); beta != 0)
                  {
                    const Tensor<1, dim> u_old = wl * carried_gas[l] + (1 - wl) * carried_gas[r];
                    const double phi_old = (kind == 0 ? flux[gas].interior : flux[gas].mortar)[f];
                    const double m       = beta * (phi_old - u_old * face.area_vector);
                    (kind == 0 ? memory_flux.interior : memory_flux.mortar)[f] = m;
                    phi += m;
                  }
              }
            (kind == 0 ? hat[k].interior : hat[k].mortar)[f] = phi;
            volume += alpha_f * phi;
            c[f] += alpha_f * implicit_pressure_coefficient(system, kind, l, r, k) * a;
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
  }

  template <int dim>
  void
  TwoFluidProblem<dim>::predict_boundary_fluxes(const double t, PressureSystem &system) const
  {
    std::array<FaceFluxes, 2> &hat        = system.hat;
    std::vector<double>       &divergence = system.divergence, &gross = system.gross;
    for (unsigned int k = 0; k < 2; ++k)
      hat[k].boundary.assign(space.boundary_faces.size(), 0.);
    // Outlets (p = 0 outside): φ_k = Ū_k·S + G_k g·S + c_k a_b p_c with the
    // cell's coefficients; walls and symmetry planes carry the wall's flux.
    std::vector<double> &outlet_coefficient = system.outlet_coefficient;
    outlet_coefficient.assign(space.boundary_faces.size(), 0.);
    bool has_outlet = false;
    for (unsigned int f = 0; f < space.boundary_faces.size(); ++f)
      {
        const FvFace<dim>     &face   = space.boundary_faces[f];
        const FlowBoundary     type   = boundary_type(face.boundary_id);
        const unsigned int     i      = face.cell[0];
        const double           w      = wall_omega(face, t) * face.axial_moment;
        double                 volume = 0;
        const FaceCoefficients fc     = face_coefficients(i, i);
        for (unsigned int k = 0; k < 2; ++k)
          {
            if (type == FlowBoundary::outlet)
              {
                Tensor<1, dim> u;
                for (unsigned int d = 0; d < dim; ++d)
                  u[d] = eliminated[k][d][i];
                hat[k].boundary[f] =
                    u * face.area_vector + fc.gravity[k] * body_flux(face, i, i);
                outlet_coefficient[f] += fc.alpha[k] * fc.pressure[k] *
                                         two_point(face, space.centroid[i], face.centroid);
              }
            else
              hat[k].boundary[f] = type == FlowBoundary::symmetry ? 0. : w;
            volume += fc.alpha[k] * hat[k].boundary[f];
          }
        has_outlet |= type == FlowBoundary::outlet;
        divergence[i] += volume;
        gross[i] += std::abs(volume);
      }
    system.has_outlet = Utilities::MPI::logical_or(has_outlet, comm);
  }

  template <int dim>
  void
  TwoFluidProblem<dim>::assemble_pressure_matrix(const PressureSystem &system)
  {
    const unsigned int         n_owned              = space.n_owned();
    const auto                &part                 = *space.get_partitioner();
    const std::vector<double> &outlet_coefficient   = system.outlet_coefficient;
    const std::vector<double> &coefficient_interior = system.coefficient_interior,
                              &coefficient_mortar   = system.coefficient_mortar;
    const bool has_outlet                           = system.has_outlet;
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
  }

  template <int dim>
  void
  TwoFluidProblem<dim>::solve_pressure_equation(const double t, const PressureSystem &system,
                                                DistributedVector &p_new)
  {
    const unsigned int         n_owned    = space.n_owned();
    const std::vector<double> &divergence = system.divergence, &gross = system.gross;
    DistributedVector          rhs(space.get_partitioner());
    for (unsigned int i = 0; i < n_owned; ++i)
      {
        rhs.local_element(i)   = -divergence[i];
        p_new.local_element(i) = pressure.local_element(i);
      }
    if (manufactured) // its volume source (update_manufactured_sources())
      for (unsigned int i = 0; i < n_owned; ++i)
        rhs.local_element(i) += space.volume[i] * manufactured_volume_source[i];
    TrilinosWrappers::PreconditionAMG::AdditionalData data;
    data.elliptic   = true;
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
    gross_norm                    = Utilities::MPI::max(gross_norm, comm);
    const unsigned int iterations = krylov_solve<TrilinosWrappers::SolverCG>(
        "pressure", t, matrix, rhs, p_new, amg, parameters.gas.pressure_tolerance,
        parameters.gas.solver_max_iterations, gross_norm,
        [&]() { pressure_amg.rebuild(matrix, data); });
    pressure_amg.record(iterations);
    pressure_iterations += iterations;
  }

  template <int dim>
  void
  TwoFluidProblem<dim>::correct_face_fluxes(const PressureSystem    &system,
                                            const DistributedVector &p_new)
  {
    const std::array<FaceFluxes, 2> &hat                = system.hat;
    const std::vector<double>       &outlet_coefficient = system.outlet_coefficient;
    // Corrected fluxes.
    auto correct = [&](const std::vector<FvFace<dim>> &faces, const int kind) {
      for (unsigned int k = 0; k < 2; ++k)
        {
          auto       &out = kind == 0 ? flux[k].interior : flux[k].mortar;
          const auto &in  = kind == 0 ? hat[k].interior : hat[k].mortar;
          out.resize(faces.size());
          for (unsigned int f = 0; f < faces.size(); ++f)
            {
              const FvFace<dim> &face = faces[f];
              const unsigned int l = face.cell[0], r = face.cell[1];
              const double       c_f = face_coefficients(l, r).pressure[k];
              const double       c_i = implicit_pressure_coefficient(system, kind, l, r, k);
              const double       dp  = two_point(face, space.centroid[l], space.centroid[r]) *
                                (p_new.local_element(r) - p_new.local_element(l));
              out[f] = in[f] - c_i * dp;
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
  }

  template <int dim>
  void
  TwoFluidProblem<dim>::measure_remaining_divergence()
  {
    const unsigned int  n_owned = space.n_owned();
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

  // The members defined here, for each dimension (two_fluid.cc instantiates
  // the class itself).
#define GYRE_INSTANTIATE(DIM)                                                                      \
  template TwoFluidProblem<DIM>::FaceCoefficients TwoFluidProblem<DIM>::face_coefficients(         \
      unsigned int, unsigned int) const;                                                           \
  template double TwoFluidProblem<DIM>::particle_pressure_force(                                   \
      unsigned int, unsigned int, double, const Tensor<1, DIM> &,                                  \
      const std::vector<Tensor<1, DIM>> &) const;                                                  \
  template bool   TwoFluidProblem<DIM>::steady_interpolation() const;                              \
  template double TwoFluidProblem<DIM>::interpolation_memory(unsigned int, unsigned int) const;    \
  template void   TwoFluidProblem<DIM>::eliminate_drag();                                          \
  template void   TwoFluidProblem<DIM>::eliminated_velocity_gradients();                           \
  template Tensor<1, DIM> TwoFluidProblem<DIM>::skew_correction(unsigned int, const FvFace<DIM> &, \
                                                                double) const;                     \
  template void   TwoFluidProblem<DIM>::refresh_moved_fluxes();                                    \
  template Tensor<1, DIM> TwoFluidProblem<DIM>::cell_force(unsigned int, unsigned int) const;      \
  template Tensor<1, DIM> TwoFluidProblem<DIM>::frame_gravity(double) const;                       \
  template void TwoFluidProblem<DIM>::update_body_forces(double, double, double);                  \
  template Tensor<1, DIM> TwoFluidProblem<DIM>::body_acceleration(unsigned int) const;             \
  template double TwoFluidProblem<DIM>::body_flux(const FvFace<DIM> &, unsigned int, unsigned int, bool) \
      const;                                                                                       \
  template Tensor<1, DIM> TwoFluidProblem<DIM>::absolute_velocity(unsigned int, unsigned int)     \
      const;                                                                                       \
  template Tensor<1, DIM> TwoFluidProblem<DIM>::prediction_force(unsigned int, unsigned int) const;\
  template std::vector<Tensor<1, DIM>> TwoFluidProblem<DIM>::particle_pressure_gradient_now();     \
  template void                        TwoFluidProblem<DIM>::solve_pressure(double, double);       \
  template void   TwoFluidProblem<DIM>::prepare_pressure_system(PressureSystem &);                 \
  template double TwoFluidProblem<DIM>::implicit_pressure_coefficient(                             \
      const PressureSystem &, int, unsigned int, unsigned int, unsigned int) const;                \
  template void TwoFluidProblem<DIM>::predict_face_fluxes(const std::vector<FvFace<DIM>> &, int,   \
                                                          PressureSystem &);                       \
  template void TwoFluidProblem<DIM>::predict_boundary_fluxes(double, PressureSystem &) const;     \
  template void TwoFluidProblem<DIM>::assemble_pressure_matrix(const PressureSystem &);            \
  template void TwoFluidProblem<DIM>::solve_pressure_equation(double, const PressureSystem &,      \
                                                              DistributedVector &);                \
  template void TwoFluidProblem<DIM>::correct_face_fluxes(const PressureSystem &,                  \
                                                          const DistributedVector &);              \
  template void TwoFluidProblem<DIM>::measure_remaining_divergence();

  GYRE_INSTANTIATE(2)
  GYRE_INSTANTIATE(3)
#undef GYRE_INSTANTIATE
} // namespace gyre
