// Transport of the particle agitation q2p: Haff's homogeneous cooling (V3)
// on a drum whose rotor spins, and the homogeneous shear balance
// production = dissipation; the Particles parameters' checks.
#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>
#include <gyre/solver/granular_temperature.h>

#include "thrown_message.h"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>

using namespace gyre;

namespace
{
  bool
  root()
  {
    return Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
  }

  MeshParameters
  small_drum()
  {
    MeshParameters m;
    m.type               = "drum";
    m.outer_radius       = 0.12;
    m.interface_radius   = 0.10;
    m.core_square_cells  = 12;
    m.core_ring_cells    = 2;
    m.rotor_cells_around = 64;
    m.rotor_radial_cells = 2;
    return m;
  }

  struct Fields
  {
    DistributedVector                alpha, q, q_old;
    std::array<DistributedVector, 2> u;
    FaceFluxes                       flux;
  };

  void
  initialise(const FiniteVolumeSpace<2> &space, Fields &f, const double alpha, const double q)
  {
    for (auto *v : {&f.alpha, &f.q, &f.q_old, &f.u[0], &f.u[1]})
      space.initialize_vector(*v);
    for (unsigned int i = 0; i < space.n_local(); ++i)
      {
        f.alpha.local_element(i) = alpha;
        f.q.local_element(i)     = q;
        f.q_old.local_element(i) = q;
      }
    f.flux.interior.assign(space.interior_faces.size(), 0.);
    f.flux.boundary.assign(space.boundary_faces.size(), 0.);
    f.flux.mortar.assign(space.mortar_faces.size(), 0.);
  }

  /// The simple shear U_p = (γ̇ y, 0) in the cells and its volume fluxes
  /// through the faces (exact for a linear field at the face centroid).
  void
  impose_simple_shear(const FiniteVolumeSpace<2> &space, Fields &f, const double gamma)
  {
    for (unsigned int i = 0; i < space.n_local(); ++i)
      f.u[0].local_element(i) = gamma * space.centroid[i][1];
    for (unsigned int k = 0; k < space.interior_faces.size(); ++k)
      f.flux.interior[k] =
        gamma * space.interior_faces[k].centroid[1] * space.interior_faces[k].area_vector[0];
    for (unsigned int k = 0; k < space.mortar_faces.size(); ++k)
      f.flux.mortar[k] =
        gamma * space.mortar_faces[k].centroid[1] * space.mortar_faces[k].area_vector[0];
  }

  /// `steps` steps of Δt of the q2p equation on the fields f (held
  /// fixed but q2p), with the drag's 1/τ_F per cell if given.
  void
  advance_steps(GranularTemperature<2> &agitation, Fields &f, const double dt,
                const unsigned int steps, const std::vector<double> *inverse_tau = nullptr)
  {
    ParticleState<2> state;
    state.alpha    = &f.alpha;
    state.velocity = &f.u;
    state.flux             = &f.flux;
    state.inverse_tau_drag = inverse_tau;
    double previous_dt     = 0;
    for (unsigned int step = 0; step < steps; ++step)
      {
        agitation.advance(state, dt, previous_dt, f.q, f.q_old);
        previous_dt = dt;
      }
  }
} // namespace

// V3: uniform α_p = 0.44, e_c = 0.9, d_p = 3 mm, Θ0 = 0.01 m²/s², at rest,
// no gas: Θ(t) = Θ0 / (1 + t/τ_H)², τ_H = d_p √π / (4 (1 − e_c²) α_p g0 √Θ0).
// The rotor spins at 1 rad/s all along: the particles at rest move through
// its cells, and the uniform field must not notice.
TEST(Agitation, haff_cooling_within_one_percent_on_a_spinning_rotor)
{
  CompositeMesh<2> mesh(MPI_COMM_WORLD);
  build_composite_mesh(small_drum(), mesh);
  FiniteVolumeSpace<2> space(mesh, MPI_COMM_WORLD);
  space.setup();

  ParticleParameters particles; // glass beads of the drum case
  const double       alpha = 0.44, theta0 = 0.01, e = particles.restitution;
  const double       g0 = std::pow(1 - alpha / particles.alpha_max, -2.5 * particles.alpha_max);
  const double       tau_h = particles.diameter * std::sqrt(numbers::PI) /
                       (4 * (1 - e * e) * alpha * g0 * std::sqrt(theta0));
  EXPECT_NEAR(tau_h, 0.0247, 0.0001); // the figure

  GranularTemperature<2> agitation(space, particles);
  agitation.reinit();

  const double omega = 1;
  std::vector<double> errors;
  for (const unsigned int per_tau : {20u, 40u})
    {
      const double dt = tau_h / per_tau;
      Fields       f;
      initialise(space, f, alpha, 1.5 * theta0);
      space.set_rotor_angle(0);
      double       t = 0, previous_dt = 0, worst = 0, spread = 0;
      unsigned int backward_euler_steps = 0;
      // The history, for scripts/plot-haff.py.
      std::ofstream csv;
      if (root())
        {
          csv.open("haff-cooling-dt" + std::to_string(per_tau) + ".csv");
          csv << "t_over_tau_H,theta,theta_exact\n0," << theta0 << ',' << theta0 << '\n';
        }
      for (unsigned int step = 0; step < 10 * per_tau; ++step)
        {
          t += dt;
          space.set_rotor_angle(omega * t);
          // Mesh-relative flux of particles at rest: −W·S on the rotor's faces.
          for (unsigned int k = 0; k < space.interior_faces.size(); ++k)
            f.flux.interior[k] = space.interior_faces[k].on_rotor ?
                                   -omega * space.interior_faces[k].axial_moment : 0.;
          f.flux.mortar.assign(space.mortar_faces.size(), 0.);
          ParticleState<2> state;
          state.alpha    = &f.alpha;
          state.velocity = &f.u;
          state.flux     = &f.flux;
          const auto report = agitation.advance(state, dt, previous_dt, f.q, f.q_old);
          backward_euler_steps += report.backward_euler;
          EXPECT_TRUE(report.converged) << "step " << step;
          previous_dt = dt;
          const double exact = theta0 / std::pow(1 + t / tau_h, 2);
          double       lo = 1e300, hi = -1e300;
          for (unsigned int i = 0; i < space.n_owned(); ++i)
            {
              lo = std::min(lo, f.q.local_element(i));
              hi = std::max(hi, f.q.local_element(i));
            }
          lo     = Utilities::MPI::min(lo, MPI_COMM_WORLD);
          hi     = Utilities::MPI::max(hi, MPI_COMM_WORLD);
          worst  = std::max({worst, std::abs(2. / 3. * hi / exact - 1),
                             std::abs(2. / 3. * lo / exact - 1)});
          spread = std::max(spread, (hi - lo) / hi);
          if (root())
            csv << std::setprecision(10) << t / tau_h << ',' << 2. / 3. * hi << ',' << exact
                << '\n';
          if (root() && per_tau == 40 && (step + 1) % 80 == 0)
            std::cout << "t/tau_H = " << std::setw(5) << t / tau_h << "  Theta = " << std::setw(12)
                      << 2. / 3. * hi << "  exact " << std::setw(12) << exact << "  error "
                      << std::setw(10) << 2. / 3. * hi / exact - 1 << std::endl;
        }
      if (root())
        std::cout << "Haff, " << space.n_global() << " cells, dt = tau_H/" << per_tau
                  << ", 10 tau_H: largest relative error "
                  << worst << ", spread over the cells " << spread << ", backward-Euler steps "
                  << backward_euler_steps << std::endl;
      EXPECT_LE(worst, 0.01);
      EXPECT_LE(spread, 1e-10);
      errors.push_back(worst);
    }
  // Most of the error is made in the first step (backward Euler, local
  // error O(Δt²)); halving Δt must do clearly better than first order.
  if (root())
    std::cout << "observed order " << std::log2(errors[0] / errors[1]) << std::endl;
  EXPECT_GE(errors[0] / errors[1], 3.);
}

// Homogeneous simple shear U_p = (γ̇ y, 0), no gas: the steady q2p is the
// root of μ_p(q) S:S / 2 = α_p ρ_p (1 − e_c²) q / (3 τ_c(q)), with
// S:S = 2 γ̇² — solved here by bisection on the closures.
TEST(Agitation, homogeneous_shear_balances_production_and_dissipation)
{
  CompositeMesh<2> mesh(MPI_COMM_WORLD);
  build_composite_mesh(small_drum(), mesh);
  FiniteVolumeSpace<2> space(mesh, MPI_COMM_WORLD);
  space.setup();
  const double gamma = 10; // 1/s
  for (const bool anisotropic : {false, true})
    for (const double alpha : {0.44, 0.55})
    {
      ParticleParameters particles;
      particles.kinetic_anisotropy = anisotropic;
      GranularTemperature<2> agitation(space, particles);
      agitation.reinit();
      Fields f;
      initialise(space, f, alpha, 1e-3);
      impose_simple_shear(space, f, gamma);

      auto balance = [&](const double q) {
        const auto k = agitation.closures(alpha, q, 0., gamma * gamma);
        return k.viscosity * gamma * gamma - k.dissipation;
      };
      double lo = 1e-12, hi = 10;
      for (unsigned int k = 0; k < 200; ++k)
        {
          const double mid = std::sqrt(lo * hi);
          (balance(mid) > 0 ? lo : hi) = mid;
        }
      const double q_root = std::sqrt(lo * hi);

      advance_steps(agitation, f, 1.0, 60);
      double worst = 0;
      for (unsigned int i = 0; i < space.n_owned(); ++i)
        worst = std::max(worst, std::abs(f.q.local_element(i) / q_root - 1));
      worst = Utilities::MPI::max(worst, MPI_COMM_WORLD);
      const auto k = agitation.closures(alpha, q_root, 0., gamma * gamma);
      if (root())
        std::cout << (anisotropic ? "anisotropic " : "") << "alpha_p = " << alpha
                  << ": Theta/(gamma d_p)^2 = "
                  << 2. / 3. * q_root / std::pow(gamma * particles.diameter, 2)
                  << " (balance root), largest cell deviation " << worst
                  << "; kinetic-collisional shear/normal stress mu_p gamma / P_p = "
                  << k.viscosity * gamma / k.pressure << " (sin phi = "
                  << std::sin(particles.friction_angle * numbers::PI / 180) << "), beta "
                  << k.anisotropy << std::endl;
      EXPECT_LE(worst, 1e-6) << "alpha_p = " << alpha << (anisotropic ? ", anisotropic" : "");
    }
}

// Nearly absent particles (α_p = 1e-7) in a simple shear of 0.5/s with a
// laminar gas's drag, τ_F = 60 s, as in the freeboard of a settled drum.
// The isotropic ν_kin = q2p τ_F/3 makes the shear feed q2p at
// τ_F γ²/3 − 2/τ_F ≈ 5/s: q2p grows about 150-fold in 1 s. With the
// anisotropy factor the collisions (1/τ_c ~ 1e-5/s) restore almost no
// cross-stream agitation, and the drag wins: q2p decays.
TEST(Agitation, dilute_shear_cannot_feed_agitation_that_the_drag_removes)
{
  CompositeMesh<2> mesh(MPI_COMM_WORLD);
  build_composite_mesh(small_drum(), mesh);
  FiniteVolumeSpace<2> space(mesh, MPI_COMM_WORLD);
  space.setup();
  const double gamma = 0.5, q0 = 1e-3;
  for (const bool anisotropic : {false, true})
    {
      ParticleParameters particles;
      particles.kinetic_anisotropy = anisotropic;
      particles.residual_alpha     = 1e-9; // below the α_p of the test
      GranularTemperature<2> agitation(space, particles);
      agitation.reinit();
      Fields f;
      initialise(space, f, 1e-7, q0);
      impose_simple_shear(space, f, gamma);
      const std::vector<double> inverse_tau(space.n_local(), 1. / 60);
      advance_steps(agitation, f, 0.01, 100, &inverse_tau);
      double largest = 0;
      for (unsigned int i = 0; i < space.n_owned(); ++i)
        largest = std::max(largest, f.q.local_element(i));
      largest = Utilities::MPI::max(largest, MPI_COMM_WORLD);
      if (root())
        std::cout << (anisotropic ? "anisotropic" : "isotropic")
                  << " nu_kin: largest q2p(1 s)/q2p(0) = " << largest / q0 << std::endl;
      if (anisotropic)
        EXPECT_LT(largest, q0);
      else
        EXPECT_GT(largest, 50 * q0);
    }
}

// One backward-Euler step of a dilute, strongly sheared suspension whose
// drag is slow (α_p = 1e-3, τ_F = 34 s, γ̇ = 5/s, Δt = 0.02 s), as in the
// freeboard above a stirred bed: Simonin's isotropic ν_kin = q2p τ_F/3 makes
// the shear feed q2p at about 280/s, so the step's production outgrows
// Δt⁻¹ and a fixed-point iteration on the production can only climb to the
// step's q2p a few-fold per iteration. The uniform state's step is the root
// of α_p ρ_p (q − q₀)/Δt = μ_p(q) γ̇² − 2 α_p ρ_p q/τ_F − α_p ρ_p (1 − e²) q/(3 τ_c(q)),
// found here by bisection on the closures: the step must converge to it,
// within a few iterations.
TEST(Agitation, a_step_whose_production_outgrows_its_sinks_converges_to_its_root)
{
  CompositeMesh<2> mesh(MPI_COMM_WORLD);
  build_composite_mesh(small_drum(), mesh);
  FiniteVolumeSpace<2> space(mesh, MPI_COMM_WORLD);
  space.setup();
  const double       gamma = 5, alpha = 1e-3, itf = 1. / 34, dt = 0.02, q0 = 1e-8;
  ParticleParameters particles;
  GranularTemperature<2> agitation(space, particles);
  agitation.reinit();
  Fields f;
  initialise(space, f, alpha, q0);
  impose_simple_shear(space, f, gamma);
  const std::vector<double> inverse_tau(space.n_local(), itf);

  const double rho = particles.density, e = particles.restitution;
  auto residual = [&](const double q) {
    const auto k = agitation.closures(alpha, q, itf, gamma * gamma);
    return alpha * rho * (q - q0) / dt - k.viscosity * gamma * gamma +
           2 * alpha * rho * itf * q + alpha * rho * (1 - e * e) / 3 * k.inverse_tau_c * q;
  };
  double lo = q0, hi = 1e3;
  ASSERT_LT(residual(lo), 0);
  ASSERT_GT(residual(hi), 0);
  for (unsigned int k = 0; k < 200; ++k)
    {
      const double mid = std::sqrt(lo * hi);
      (residual(mid) < 0 ? lo : hi) = mid;
    }
  const double q_root = std::sqrt(lo * hi);

  ParticleState<2> state;
  state.alpha            = &f.alpha;
  state.velocity         = &f.u;
  state.flux             = &f.flux;
  state.inverse_tau_drag = &inverse_tau;
  const auto report = agitation.advance(state, dt, 0., f.q, f.q_old);
  double     worst  = 0;
  for (unsigned int i = 0; i < space.n_owned(); ++i)
    worst = std::max(worst, std::abs(f.q.local_element(i) / q_root - 1));
  worst = Utilities::MPI::max(worst, MPI_COMM_WORLD);
  if (root())
    std::cout << "q2p(dt)/q2p(0) = " << q_root / q0 << " (root), largest cell deviation "
              << worst << ", " << report.picard_iterations << " iterations" << std::endl;
  EXPECT_TRUE(report.converged);
  EXPECT_LE(report.picard_iterations, 10u);
  EXPECT_LE(worst, 1e-6);
}

namespace
{
  std::string
  parse_error(const std::string &text)
  {
    ParameterHandler prm;
    ParticleParameters::declare(prm);
    prm.parse_input_from_string("subsection Particles\n" + text + "\nend\n");
    ParticleParameters p;
    return gyre_test::thrown_message([&]() { p.parse(prm); });
  }
} // namespace

TEST(ParticleParameters, bad_values_are_refused_with_the_key_named)
{
  EXPECT_EQ(parse_error(""), "");
  EXPECT_NE(parse_error("set Initial volume fraction = 0.64").find(
              "Initial volume fraction = 0.64 must be in [0, Maximum volume fraction = 0.64)"),
            std::string::npos);
  EXPECT_NE(parse_error("set Minimum frictional volume fraction = 0.7").find("must be below"),
            std::string::npos);
  EXPECT_NE(parse_error("set Restitution coefficient = 0").find("(0, 1]"), std::string::npos);
  EXPECT_NE(parse_error("set Restitution coefficient = 1.1").find("(0, 1]"), std::string::npos);
  EXPECT_EQ(parse_error("set Restitution coefficient = 1"), "");
  EXPECT_NE(parse_error("set Density = -2500").find("Density = -2500 must be positive"),
            std::string::npos);
  EXPECT_NE(parse_error("set Diameter = 0").find("Diameter = 0 must be positive"),
            std::string::npos);
}
