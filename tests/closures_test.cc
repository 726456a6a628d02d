// Each closure against values computed here by hand from its formula
// (reference paper Appendix A, design.md §6), at three or more states.
#include <gtest/gtest.h>

#include <gyre/physics/drag.h>
#include <gyre/physics/dual_number.h>
#include <gyre/physics/friction.h>
#include <gyre/physics/kinetic_theory.h>
#include <gyre/physics/particle_parameters.h>
#include <gyre/physics/radial_distribution.h>
#include <gyre/physics/wall_condition.h>

#include <cmath>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

using namespace gyre;

namespace
{
  // Glass beads in air (drum case).
  DragInputs
  state(const double alpha_p, const double v)
  {
    return {alpha_p, 1.2, 2500., 3e-3, 1.85e-5, v};
  }
  double
  reynolds(const DragInputs &s)
  {
    return (1 - s.alpha_p) * s.rho_g * s.relative_speed * s.d_p / s.mu_g;
  }
  double
  inverse_tau(const DragInputs &s, const double cd)
  {
    return 0.75 * s.rho_g / s.rho_p * s.relative_speed * cd / s.d_p;
  }
  double
  wen_yu(const double re, const double ap)
  {
    return re < 1000 ? 24 / re * (1 + 0.15 * std::pow(re, 0.687)) * std::pow(1 - ap, -1.7) :
                       0.44 * std::pow(1 - ap, -1.7);
  }
  double
  ergun(const double re, const double ap)
  {
    return 200 * ap / re + 7. / 3.;
  }
} // namespace

TEST(Drag, wen_yu_on_both_sides_of_re_1000)
{
  const auto law = DragLaw::create("wen-yu");
  // Re = 0.9·1.2·v·3e-3/1.85e-5: v = 0.01 → 0.175, v = 1 → 175, v = 6 → 1051.
  for (const double v : {0.01, 1., 6.})
    {
      const DragInputs s  = state(0.1, v);
      const auto       out = law->evaluate(s);
      const double     re  = reynolds(s);
      EXPECT_NEAR(out.reynolds, re, 1e-12 * re);
      EXPECT_NEAR(out.drag_coefficient, wen_yu(re, 0.1), 1e-12 * wen_yu(re, 0.1));
      EXPECT_NEAR(out.inverse_tau, inverse_tau(s, wen_yu(re, 0.1)), 1e-12 * out.inverse_tau);
    }
  EXPECT_GT(reynolds(state(0.1, 6.)), 1000.);
  // Just below and above Re = 1000 the branch switches.
  EXPECT_NEAR(law->drag_coefficient(999.999, 0.2),
              24 / 999.999 * (1 + 0.15 * std::pow(999.999, 0.687)) * std::pow(0.8, -1.7), 1e-12);
  EXPECT_NEAR(law->drag_coefficient(1000., 0.2), 0.44 * std::pow(0.8, -1.7), 1e-14);
}

TEST(Drag, gobin_switches_at_alpha_p_0_3)
{
  const auto law = DragLaw::create("gobin");
  for (const double ap : {0.1, 0.29, 0.31, 0.44, 0.6})
    for (const double v : {0.01, 0.3, 3.})
      {
        const DragInputs s   = state(ap, v);
        const double     re  = reynolds(s);
        const double expected = ap > 0.3 ? std::min(ergun(re, ap), wen_yu(re, ap)) : wen_yu(re, ap);
        EXPECT_NEAR(law->evaluate(s).drag_coefficient, expected, 1e-12 * expected)
          << "alpha_p " << ap << ", v " << v;
      }
  // Dense and slow: Ergun is the smaller; dilute: always Wen–Yu even if
  // Ergun were smaller.
  const double re = reynolds(state(0.55, 0.05));
  EXPECT_LT(ergun(re, 0.55), wen_yu(re, 0.55));
  EXPECT_NEAR(law->drag_coefficient(re, 0.55), ergun(re, 0.55), 1e-12);
  EXPECT_NEAR(law->drag_coefficient(5., 0.29), wen_yu(5., 0.29), 1e-12);
}

TEST(Drag, ergun_and_gidaspow)
{
  const auto e = DragLaw::create("ergun"), g = DragLaw::create("gidaspow");
  for (const double ap : {0.05, 0.19, 0.21, 0.5})
    {
      const double re = 12.5;
      EXPECT_NEAR(e->drag_coefficient(re, ap), 200 * ap / re + 7. / 3., 1e-13);
      EXPECT_NEAR(g->drag_coefficient(re, ap), ap > 0.2 ? ergun(re, ap) : wen_yu(re, ap), 1e-12);
    }
  EXPECT_THROW(DragLaw::create("stokes"), std::exception);
}

TEST(RadialDistribution, lun_savage_and_carnahan_starling_with_derivatives)
{
  const auto ls = RadialDistribution::create("lun-savage", 0.64);
  const auto cs = RadialDistribution::create("carnahan-starling", 0.64);
  for (const double a : {0.1, 0.44, 0.6, 0.639})
    {
      const double g = std::pow(1 - a / 0.64, -2.5 * 0.64);
      EXPECT_NEAR(ls->evaluate(a).g0, g, 1e-12 * g);
      // Derivative against a centred difference.
      const double h  = 1e-7 * (0.64 - a);
      const double fd = (ls->evaluate(a + h).g0 - ls->evaluate(a - h).g0) / (2 * h);
      EXPECT_NEAR(ls->evaluate(a).dg0_dalpha, fd, 1e-5 * std::abs(fd));
      const double gc = (2 - a) / (2 * std::pow(1 - a, 3));
      EXPECT_NEAR(cs->evaluate(a).g0, gc, 1e-12 * gc);
      const double fdc = (cs->evaluate(a + 1e-7).g0 - cs->evaluate(a - 1e-7).g0) / 2e-7;
      EXPECT_NEAR(cs->evaluate(a).dg0_dalpha, fdc, 1e-6 * fdc);
    }
  // Near α_max g0 grows without bound: at 0.639, (1/640)^−1.6 ≈ 3.1e4.
  EXPECT_NEAR(ls->evaluate(0.639).g0, std::pow(1. / 640., -1.6), 1e-8 * std::pow(1. / 640., -1.6));
  EXPECT_GT(ls->evaluate(0.639).g0, 3e4);
  EXPECT_THROW(ls->evaluate(0.64), std::exception);
}

TEST(Friction, srivastava_sundaresan_table_1)
{
  const SrivastavaSundaresanFriction f; // F 0.05 Pa, r 2, s 5, 0.5, 0.64, 25°
  const double sin_phi = std::sin(25 * M_PI / 180);
  for (const double a : {0.4, 0.5, 0.55, 0.6, 0.63})
    {
      const FrictionInputs in{a, 4.0, 1e-3, 3e-3};
      const auto           out = f.evaluate(in);
      const double         p   = a > 0.5 ? 0.05 * std::pow(a - 0.5, 2) / std::pow(0.64 - a, 5) : 0;
      EXPECT_NEAR(out.pressure, p, 1e-12 * std::max(p, 1e-300));
      const double mu = std::sqrt(2.) * sin_phi * p / std::sqrt(4.0 + 8 * 1e-3 / (3 * 9e-6));
      EXPECT_NEAR(out.viscosity, mu, 1e-12 * std::max(mu, 1e-300));
      if (a > 0.5)
        {
          const double h  = 1e-7;
          const double fd = (f.evaluate(FrictionInputs{a + h, 4., 1e-3, 3e-3}).pressure -
                             f.evaluate(FrictionInputs{a - h, 4., 1e-3, 3e-3}).pressure) / (2 * h);
          EXPECT_NEAR(out.dpressure_dalpha, fd, 1e-5 * fd);
        }
    }
  // (α_max − α)^−5: at 0.63, 0.05 · 0.13² / 0.01⁵ = 8.45e6 Pa.
  EXPECT_NEAR(f.evaluate(FrictionInputs{0.63, 0., 0., 3e-3}).pressure, 8.45e6, 1e-9 * 8.45e6);
  EXPECT_THROW(f.evaluate(FrictionInputs{0.64, 0., 0., 3e-3}), std::exception);
  EXPECT_THROW(SrivastavaSundaresanFriction(0.05, 2, 5, 0.64, 0.64), std::exception);
}

TEST(Friction, schaeffer_and_none)
{
  const SchaefferFriction f;
  const double            sin_phi = std::sin(25 * M_PI / 180);
  for (const double a : {0.45, 0.52, 0.58})
    {
      const auto   out = f.evaluate(FrictionInputs{a, 2.0, 0., 3e-3});
      const double p   = a > 0.5 ? 1e25 * std::pow(a - 0.5, 10) : 0;
      EXPECT_NEAR(out.pressure, p, 1e-12 * std::max(p, 1e-300));
      const double mu = a > 0.5 ? std::min(1e3, p * sin_phi / (2 * std::sqrt(1.0))) : 0;
      EXPECT_NEAR(out.viscosity, mu, 1e-12 * std::max(mu, 1e-300));
    }
  const NoFriction none;
  EXPECT_EQ(none.evaluate(FrictionInputs{0.6, 1., 1., 3e-3}).pressure, 0.);
}

// Johnson & Jackson's wall at α_p = 0.5 (g0 = 0.21875^−1.6 = 11.3784...),
// q2p = 0.015 m²/s² (Θ = 0.01), ρ_p 2500, α_max 0.64, φ' = 0.2, e_w = 0.8,
// δ_w = 20°, p_c = 10 Pa; the values computed by hand from the formulas of
// Johnson & Jackson (1987) with Θ = 2 q2p/3.
TEST(WallCondition, johnson_jackson_by_hand)
{
  const JohnsonJacksonWall  wall(0.2, 0.8, 20, 2500, 0.64);
  const ParticleWallState   s{0.5, 11.378449891175341, 0.015, 10.};
  // C_s = (π√3/6) φ' (α_p/α_max) ρ_p g0 √Θ.
  EXPECT_NEAR(wall.slip_coefficient(s), 403.0903355192332, 1e-10);
  // (√3π/4)(1 − e_w²)(α_p/α_max) ρ_p g0 Θ^{3/2}.
  EXPECT_NEAR(wall.dissipation(s), 10.883439059019292, 1e-11);
  EXPECT_NEAR(wall.dissipation_factor(s) * std::pow(0.015, 1.5), 10.883439059019292, 1e-11);

  // Sliding: G = 50 kg/(m² s), |w| = 0.2 m/s; u_s = (G |w| − p_c tan δ_w)/(G + C_s).
  const WallTraction slide = wall.traction(s, 50, 0.2);
  EXPECT_NEAR(slide.slip, 0.014037592856729538, 1e-14);
  EXPECT_NEAR(slide.traction, 9.298120357163524, 1e-11);
  // The wall's law and the half cell's pull agree: τ = C_s u_s + p_c tan δ_w = G (|w| − u_s).
  EXPECT_NEAR(slide.traction,
              403.0903355192332 * slide.slip + 10 * std::tan(20 * M_PI / 180), 1e-11);
  EXPECT_NEAR(slide.slip_fraction, slide.slip / 0.2, 1e-15);
  EXPECT_NEAR(slide.production, 0.079430568300756, 1e-13);

  // Stuck: G |w| = 2 Pa below p_c tan δ_w = 3.64 Pa.
  const WallTraction stuck = wall.traction(s, 50, 0.04);
  EXPECT_EQ(stuck.slip, 0.);
  EXPECT_NEAR(stuck.traction, 2., 1e-14);
  EXPECT_EQ(stuck.slip_fraction, 0.);
  EXPECT_EQ(stuck.production, 0.);
  EXPECT_EQ(wall.traction(s, 50, 0.).slip_fraction, 0.);

  // A smooth wall without friction lets the particles slide freely; a
  // wall of φ' = 1 at a hot cell holds them nearly to no slip.
  const JohnsonJacksonWall smooth(0., 1., 0, 2500, 0.64);
  EXPECT_EQ(smooth.traction(s, 50, 0.2).traction, 0.);
  EXPECT_EQ(smooth.traction(s, 50, 0.2).slip_fraction, 1.);
  // At rest a wall without friction still lets the particles slip: the
  // limit of w → 0, G/(G + C_s), not the stuck 0.
  EXPECT_EQ(smooth.traction(s, 50, 0.).slip_fraction, 1.);
  const JohnsonJacksonWall collisional(0.2, 0.8, 0, 2500, 0.64);
  EXPECT_NEAR(collisional.traction(s, 50, 0.).slip_fraction, 50 / (50 + 403.0903355192332), 1e-15);
  EXPECT_EQ(smooth.dissipation(s), 0.);
  const JohnsonJacksonWall rough(1., 0.9, 0, 2500, 0.64);
  const ParticleWallState  hot{0.5, 11.378449891175341, 1.5, 0.};
  EXPECT_LT(rough.traction(hot, 50, 0.2).slip_fraction, 0.01);
}

TEST(KineticTheory, simonin_closures_at_three_states)
{
  const double pi = M_PI;
  for (const auto &[a, q, inv_tf] :
       {std::make_tuple(0.1, 0.015, 50.), std::make_tuple(0.44, 0.015, 0.),
        std::make_tuple(0.58, 2e-4, 1e3)})
    {
      const double e = 0.9, rho = 2500, d = 3e-3;
      const double g0 = std::pow(1 - a / 0.64, -1.6);
      const auto   out = simonin_kinetic_theory({a, rho, d, e, q, g0, inv_tf});
      const double P   = 2. / 3. * a * rho * q * (1 + 2 * a * g0 * (1 + e));
      EXPECT_NEAR(out.pressure, P, 1e-12 * P);
      // ∂P_p/∂α_p at fixed q2p against a central difference, g0 with it.
      {
        const double h = 1e-6 * a, gp = std::pow(1 - (a + h) / 0.64, -1.6),
                     gm = std::pow(1 - (a - h) / 0.64, -1.6);
        const double dg0 = 1.6 / 0.64 * std::pow(1 - a / 0.64, -2.6);
        KineticTheoryInputs in{a, rho, d, e, q, g0, inv_tf};
        in.dg0_dalpha     = dg0;
        const double Pp   = simonin_kinetic_theory({a + h, rho, d, e, q, gp, inv_tf}).pressure;
        const double Pm   = simonin_kinetic_theory({a - h, rho, d, e, q, gm, inv_tf}).pressure;
        const double dPdA = simonin_kinetic_theory(in).dpressure_dalpha;
        EXPECT_NEAR(dPdA, (Pp - Pm) / (2 * h), 1e-7 * dPdA);
      }
      const double lambda = 4. / 3. * a * a * rho * d * g0 * (1 + e) * std::sqrt(2 * q / (3 * pi));
      EXPECT_NEAR(out.bulk_viscosity, lambda, 1e-12 * lambda);
      const double n_p = 6 * a / (pi * d * d * d);
      const double itc = 4 * g0 * n_p * d * d * std::sqrt(2 * pi / 3 * q);
      EXPECT_NEAR(out.inverse_tau_c, itc, 1e-12 * itc);
      // ν_kin in the paper's form, τ^F = 1/inv_tf (the no-drag state as
      // its limit τ^F → ∞).
      const double sigma = (1 + e) * (3 - e) / 5, Phi = 2 * (1 + e) * (3 * e - 1) / 5;
      const double nu_kin = inv_tf > 0 ?
                              (0.5 / inv_tf * 2. / 3. * q * (1 + a * g0 * Phi)) /
                                (1 + sigma / 2 / inv_tf * itc) :
                              (1. / 3. * q * (1 + a * g0 * Phi)) / (sigma / 2 * itc);
      EXPECT_NEAR(out.nu_kinetic, nu_kin, 1e-12 * nu_kin);
      const double nu_col = 4. / 5. * a * g0 * (1 + e) * (nu_kin + d * std::sqrt(2 * q / (3 * pi)));
      EXPECT_NEAR(out.nu_collisional, nu_col, 1e-12 * nu_col);
      EXPECT_NEAR(out.viscosity, a * rho * (nu_kin + nu_col), 1e-12 * out.viscosity);
      const double phi = 3. / 5. * (1 + e) * (1 + e) * (2 * e - 1), xi = (1 + e) * (49 - 33 * e) / 100;
      const double K_kin = inv_tf > 0 ? (5. / 9. / inv_tf * 2. / 3. * q * (1 + a * g0 * phi)) /
                                          (1 + 5. / 9. / inv_tf * itc * xi) :
                                        (5. / 9. * 2. / 3. * q * (1 + a * g0 * phi)) / (5. / 9. * itc * xi);
      EXPECT_NEAR(out.K_kinetic, K_kin, 1e-12 * K_kin);
      const double K_col = a * g0 * (1 + e) * (6. / 5. * K_kin + 4. / 3. * d * std::sqrt(2 * q / (3 * pi)));
      EXPECT_NEAR(out.K_collisional, K_col, 1e-12 * K_col);
      EXPECT_NEAR(out.dissipation, a * rho * (1 - e * e) * q / 3 * itc, 1e-12 * out.dissipation);
    }
}

// The anisotropy factor β of ν_kin (Particles/Kinetic stress anisotropy):
// the root in (0, 1] of β (β ν⁰ γ² + σ_c q/τ_c) = σ_c q/τ_c at three
// states; 1 without shear; → 1 in a dense bed under a slow shear and → 0
// where the particles are nearly absent.
TEST(KineticTheory, anisotropy_factor_solves_the_cross_stream_balance)
{
  const double e = 0.9, rho = 2500, d = 3e-3, sigma = (1 + e) * (3 - e) / 5;
  for (const auto &[a, q, inv_tf, gamma] :
       {std::make_tuple(0.1, 0.015, 50., 30.), std::make_tuple(0.44, 1e-4, 0., 5.),
        std::make_tuple(0.58, 2e-4, 1e3, 1.)})
    {
      const double g0    = std::pow(1 - a / 0.64, -1.6);
      const auto   plain = simonin_kinetic_theory({a, rho, d, e, q, g0, inv_tf});
      EXPECT_EQ(plain.anisotropy, 1.);
      const auto sheared = simonin_kinetic_theory({a, rho, d, e, q, g0, inv_tf, gamma * gamma});
      const double nu0 = plain.nu_kinetic, r = sigma * plain.inverse_tau_c;
      const double beta = sheared.anisotropy;
      // β solves the balance of the cross-stream agitation, and lies in (0, 1).
      EXPECT_NEAR(beta * (beta * nu0 * gamma * gamma + r * q), r * q, 1e-12 * r * q);
      EXPECT_GT(beta, 0.);
      EXPECT_LT(beta, 1.);
      EXPECT_NEAR(sheared.nu_kinetic, beta * nu0, 1e-12 * nu0);
      // What does not depend on the kinetic stress stays as it was.
      EXPECT_EQ(sheared.pressure, plain.pressure);
      EXPECT_EQ(sheared.K_kinetic, plain.K_kinetic);
      EXPECT_EQ(sheared.dissipation, plain.dissipation);
    }
  // A packed bed sheared slowly: the collisions keep the stress isotropic.
  const double g0_dense = std::pow(1 - 0.55 / 0.64, -1.6);
  EXPECT_GT(simonin_kinetic_theory({0.55, rho, d, e, 1e-3, g0_dense, 10., 1.}).anisotropy, 0.99);
  // The freeboard of a settled drum (α_p 1e-9, τ_F 60 s, a shear of 5/s):
  // the collisions restore almost none of it.
  EXPECT_LT(simonin_kinetic_theory({1e-9, rho, d, e, 0.05, 1., 1. / 60, 25.}).anisotropy, 1e-3);
  // No collisions at all: no shear production through ν_kin.
  EXPECT_EQ(simonin_kinetic_theory({0., rho, d, e, 0.05, 1., 1. / 60, 25.}).nu_kinetic, 0.);
}

TEST(KineticTheory, haff_time_of_the_v3_case)
{
  // V3: α_p 0.44, e_c 0.9, d_p 3 mm, Θ0 = 2 q2p/3 = 0.01: the dissipation
  // (1 − e²) q2p / (3 τ_c) gives q2p(t) = q2p(0)/(1 + t/τ_H)² with
  // τ_H = d_p √π / (4 (1 − e²) α_p g0 √Θ0) ≈ 0.0247 s (issue 4).
  const double a = 0.44, e = 0.9, d = 3e-3, theta = 0.01, q = 1.5 * theta;
  const double g0  = std::pow(1 - a / 0.64, -1.6);
  const auto   out = simonin_kinetic_theory({a, 2500., d, e, q, g0, 0.});
  // dq/dt = −(1 − e²) q / (3 τ_c) = −2 q / (τ_H (1 + t/τ_H)) at t = 0.
  const double tau_H = d * std::sqrt(M_PI) / (4 * (1 - e * e) * a * g0 * std::sqrt(theta));
  const double rate  = (1 - e * e) / 3 * out.inverse_tau_c;
  EXPECT_NEAR(rate, 2 / tau_H, 1e-12 * rate);
  EXPECT_NEAR(tau_H, 0.0247, 0.0005);
}

// The dual number's derivatives of compound expressions against the
// derivatives worked out by hand, at x = 1.5, y = −0.7.
TEST(DualNumber, derivatives_of_compound_expressions)
{
  using D         = Dual<double, 2>;
  const double x0 = 1.5, y0 = -0.7;
  const D      x = D::variable(x0, 0), y = D::variable(y0, 1);
  EXPECT_EQ(x.value, x0);
  EXPECT_EQ(x.d[0], 1.);
  EXPECT_EQ(x.d[1], 0.);
  const D c = 2.5; // a constant
  EXPECT_EQ(c.d[0], 0.);
  EXPECT_EQ(c.d[1], 0.);

  auto expect = [](const D &f, const double value, const double fx, const double fy,
                   const char *what) {
    EXPECT_NEAR(f.value, value, 1e-15 * std::abs(value)) << what;
    EXPECT_NEAR(f.d[0], fx, 1e-14 * std::abs(fx)) << what << ", d/dx";
    EXPECT_NEAR(f.d[1], fy, 1e-14 * std::abs(fy)) << what << ", d/dy";
  };
  // f = (x y + 3)/(x − y): f_x = (y v − u)/v², f_y = (x v + u)/v².
  {
    const double u = x0 * y0 + 3, v = x0 - y0;
    expect((x * y + 3.) / (x - y), u / v, (y0 * v - u) / (v * v), (x0 * v + u) / (v * v),
           "(x y + 3)/(x - y)");
  }
  // f = √(x² + y²) e^(−x): f_x = (x/r − r) e^(−x), f_y = (y/r) e^(−x).
  {
    const double r = std::sqrt(x0 * x0 + y0 * y0), e = std::exp(-x0);
    expect(sqrt(x * x + y * y) * exp(-x), r * e, (x0 / r - r) * e, y0 / r * e, "sqrt * exp");
  }
  // f = x^2.5 ln x + x^y: f_x = 2.5 x^1.5 ln x + x^1.5 + y x^(y−1), f_y = x^y ln x.
  {
    const double l = std::log(x0);
    expect(pow(x, 2.5) * log(x) + pow(x, y), std::pow(x0, 2.5) * l + std::pow(x0, y0),
           2.5 * std::pow(x0, 1.5) * l + std::pow(x0, 1.5) + y0 * std::pow(x0, y0 - 1),
           std::pow(x0, y0) * l, "pow * log + pow");
  }
  // f = 2 − x/4 + 1/y − 3 x: f_x = −1/4 − 3, f_y = −1/y².
  expect(2. - x / 4. + 1. / y - 3. * x, 2 - x0 / 4 + 1 / y0 - 3 * x0, -3.25, -1 / (y0 * y0),
         "2 - x/4 + 1/y - 3x");
  // f = sin(x y) + cos(x)·x: f_x = y cos(xy) − sin(x) x + cos(x), f_y = x cos(xy).
  expect(sin(x * y) + cos(x) * x, std::sin(x0 * y0) + std::cos(x0) * x0,
         y0 * std::cos(x0 * y0) - std::sin(x0) * x0 + std::cos(x0), x0 * std::cos(x0 * y0),
         "sin + cos");
  // Compound assignments: g = ((x + y) x − 1)/y − 0.5 (y + 2)·... written
  // step by step: g_x = (2x + y)/y, g_y = (1 − x²)/y².
  {
    D g = x;
    g += y;
    g *= x;
    g -= 1.;
    g /= y;
    g += 0.5;
    expect(g, ((x0 + y0) * x0 - 1) / y0 + 0.5, (2 * x0 + y0) / y0, (1 - x0 * x0) / (y0 * y0),
           "compound assignments");
    D h = 3.;
    h *= 2.;
    h -= x;
    h /= 4.;
    expect(h, (6 - x0) / 4, -0.25, 0., "compound assignments with doubles");
  }
  // −y, |y| = −y here, |x| = x.
  expect(-y, -y0, 0., -1., "-y");
  expect(abs(y), -y0, 0., -1., "abs(y)");
  expect(abs(x), x0, 1., 0., "abs(x)");
  // min and max give the chosen operand, the first on a tie.
  expect(min(x, y), y0, 0., 1., "min(x, y)");
  expect(max(x, y), x0, 1., 0., "max(x, y)");
  expect(max(x, 2.), 2., 0., 0., "max(x, 2)");
  expect(max(2., y), 2., 0., 0., "max(2, y)");
  expect(min(x, 2.), x0, 1., 0., "min(x, 2)");
  expect(min(-1., y), -1., 0., 0., "min(-1, y)");
  const D x_too = D::variable(x0, 1); // the value of x, another derivative
  EXPECT_EQ(min(x, x_too).d[0], 1.);
  EXPECT_EQ(max(x, x_too).d[0], 1.);
  EXPECT_EQ(min(x_too, x).d[1], 1.);
  EXPECT_EQ(max(x_too, x).d[1], 1.);
  EXPECT_EQ(min(x, x0).d[0], 1.);
  EXPECT_EQ(min(x0, x).d[0], 0.);
  // Comparisons compare the values.
  EXPECT_TRUE(y < x);
  EXPECT_TRUE(x > y);
  EXPECT_TRUE(x <= x_too);
  EXPECT_TRUE(x >= x_too);
  EXPECT_TRUE(x == x_too);
  EXPECT_FALSE(x != x_too);
  EXPECT_TRUE(x < 2.);
  EXPECT_TRUE(2. > x);
  EXPECT_TRUE(x == 1.5);
  EXPECT_TRUE(1.5 <= x);
  EXPECT_TRUE(y <= 0);
  EXPECT_FALSE(y >= 0);
  EXPECT_EQ(value_of(x * y), x0 * y0);
  EXPECT_EQ(value_of(2.5), 2.5);
}

// Two nested dual numbers carry the second derivatives: f = x² y³ at
// (2, −1.5) exactly, and e^x sin y to rounding.
TEST(DualNumber, nested_dual_gives_second_derivatives)
{
  using D1        = Dual<double, 2>;
  using D2        = Dual<D1, 2>;
  const double x0 = 2, y0 = -1.5;
  const D2     x = D2::variable(D1::variable(x0, 0), 0), y = D2::variable(D1::variable(y0, 1), 1);
  const D2     f = x * x * y * y * y;
  EXPECT_EQ(f.value.value, x0 * x0 * y0 * y0 * y0); // −13.5
  // First derivatives, in both levels.
  EXPECT_EQ(f.value.d[0], 2 * x0 * y0 * y0 * y0);    // f_x = 2 x y³ = −13.5
  EXPECT_EQ(f.d[0].value, 2 * x0 * y0 * y0 * y0);
  EXPECT_EQ(f.value.d[1], 3 * x0 * x0 * y0 * y0);    // f_y = 3 x² y² = 27
  EXPECT_EQ(f.d[1].value, 3 * x0 * x0 * y0 * y0);
  // Second derivatives.
  EXPECT_EQ(f.d[0].d[0], 2 * y0 * y0 * y0);          // f_xx = 2 y³ = −6.75
  EXPECT_EQ(f.d[0].d[1], 6 * x0 * y0 * y0);          // f_xy = 6 x y² = 27
  EXPECT_EQ(f.d[1].d[0], 6 * x0 * y0 * y0);
  EXPECT_EQ(f.d[1].d[1], 6 * x0 * x0 * y0);          // f_yy = 6 x² y = −36
  EXPECT_EQ(value_of(f), -13.5);
  // The same through pow.
  const D2 p = pow(x, 2.) * pow(y, 3.);
  EXPECT_DOUBLE_EQ(p.d[0].d[1], 27.);
  EXPECT_DOUBLE_EQ(p.d[1].d[1], -36.);
  EXPECT_DOUBLE_EQ(p.d[0].d[0], -6.75);
  // g = e^x sin y: g_xy = e^x cos y, g_yy = −e^x sin y.
  const D2 g = exp(x) * sin(y);
  EXPECT_NEAR(g.d[0].d[1], std::exp(x0) * std::cos(y0), 1e-14 * std::exp(x0));
  EXPECT_NEAR(g.d[1].d[0], std::exp(x0) * std::cos(y0), 1e-14 * std::exp(x0));
  EXPECT_NEAR(g.d[1].d[1], -std::exp(x0) * std::sin(y0), 1e-14 * std::exp(x0));
  // Comparisons reach the innermost double.
  EXPECT_TRUE(y < 0.);
  EXPECT_TRUE(x > y);
  EXPECT_TRUE(min(x, y) == y0);
}

namespace
{
  // A closure written for any number type, f(x) with x and f vectors:
  // evaluated with ADNumber, each input seeded alone, its value equals the
  // double evaluation bit for bit and its derivatives equal central
  // differences with the step `step` |x_k| to `tolerance` of the
  // difference (zero where the output does not depend on the input).
  template <typename Closure>
  void
  expect_dual_matches_double(const Closure             &f,
                             const std::vector<double> &x,
                             const std::string         &what,
                             const double               step      = 1e-6,
                             const double               tolerance = 1e-6)
  {
    const std::vector<double> f0 = f(x);
    for (unsigned int k = 0; k < x.size(); ++k)
      {
        ASSERT_NE(x[k], 0.) << what << ": a relative step needs x_" << k << " != 0";
        std::vector<ADNumber> xa(x.begin(), x.end());
        xa[k]                           = ADNumber::variable(x[k], 0);
        const std::vector<ADNumber> fa  = f(xa);
        std::vector<double>         xp  = x, xm = x;
        xp[k]                          += step * std::abs(x[k]);
        xm[k]                          -= step * std::abs(x[k]);
        const std::vector<double> fp = f(xp), fm = f(xm);
        ASSERT_EQ(fa.size(), f0.size());
        for (unsigned int j = 0; j < f0.size(); ++j)
          {
            EXPECT_EQ(fa[j].value, f0[j]) << what << ": output " << j;
            const double fd = (fp[j] - fm[j]) / (xp[k] - xm[k]);
            EXPECT_NEAR(fa[j].d[0], fd, tolerance * std::abs(fd))
              << what << ": d output " << j << " / d input " << k;
            for (unsigned int i = 1; i < 4; ++i)
              EXPECT_EQ(fa[j].d[i], 0.) << what << ": output " << j << ", unseeded " << i;
          }
      }
  }

  template <typename Vector>
  using NumberOf = std::decay_t<decltype(std::declval<Vector>()[0])>;
} // namespace

TEST(Closures, kinetic_theory_with_dual_numbers)
{
  // Inputs α_p, ρ_p, d_p, e_c, q2p, g0, 1/τ^F, γ², dg0/dα_p; every output.
  auto closure = [](const auto &x) {
    using Number = NumberOf<decltype(x)>;
    BasicKineticTheoryInputs<Number> in{x[0], x[1], x[2], x[3], x[4], x[5], x[6], x[7], x[8]};
    const auto                       o = simonin_kinetic_theory(in);
    return std::vector<Number>{o.pressure,       o.dpressure_dalpha, o.bulk_viscosity,
                               o.inverse_tau_c,  o.nu_kinetic,       o.anisotropy,
                               o.nu_collisional, o.viscosity,        o.K_kinetic,
                               o.K_collisional,  o.dissipation};
  };
  const auto ls = RadialDistribution::create("lun-savage", 0.64);
  for (const auto &[a, q, inv_tf, gamma2] :
       {std::make_tuple(0.1, 0.015, 50., 900.), std::make_tuple(0.44, 1e-4, 2., 900.),
        std::make_tuple(0.58, 2e-4, 1e3, 1e5)})
    {
      // γ² such that x = ν⁰ γ² τ_c/(σ_c q) is 0.1, 0.4, 0.7: β = 1 − O(x)
      // and its derivatives well above the differences' rounding.
      const auto g = ls->evaluate(a);
      expect_dual_matches_double(closure,
                                 {a, 2500., 3e-3, 0.9, q, g.g0, inv_tf, gamma2, g.dg0_dalpha},
                                 "kinetic theory at alpha_p " + std::to_string(a));
    }
  // The shear-free branch (β = 1) and the plain function for doubles.
  const KineticTheoryInputs in{0.3, 2500., 3e-3, 0.9, 0.01, 2., 10.};
  BasicKineticTheoryInputs<ADNumber> ad{0.3, 2500., 3e-3, 0.9, 0.01, 2., 10.};
  ad.q2p = ADNumber::variable(0.01, 2);
  const auto o = simonin_kinetic_theory(ad);
  EXPECT_EQ(o.anisotropy.value, 1.);
  EXPECT_EQ(o.anisotropy.d[2], 0.);
  EXPECT_EQ(o.viscosity.value, simonin_kinetic_theory(in).viscosity);
  EXPECT_NEAR(o.pressure.d[2], simonin_kinetic_theory(in).pressure / 0.01, 1e-14 * o.pressure.d[2]);
}

TEST(Closures, drag_laws_with_dual_numbers)
{
  // Inputs α_p, ρ_g, ρ_p, d_p, μ_g, ⟨|v_r|⟩; outputs Re_p, C_d, 1/τ^F.
  auto with = [](const DragLaw &law) {
    return [&law](const auto &x) {
      using Number = NumberOf<decltype(x)>;
      const BasicDragInputs<Number> in{x[0], x[1], x[2], x[3], x[4], x[5]};
      const auto                    o = law.evaluate(in);
      return std::vector<Number>{o.reynolds, o.drag_coefficient, o.inverse_tau};
    };
  };
  auto at = [](const double alpha_p, const double v) {
    const DragInputs s = state(alpha_p, v);
    return std::vector<double>{s.alpha_p, s.rho_g, s.rho_p, s.d_p, s.mu_g, s.relative_speed};
  };
  const auto wen_yu_law = DragLaw::create("wen-yu"), gobin = DragLaw::create("gobin"),
             ergun_law = DragLaw::create("ergun"), gidaspow = DragLaw::create("gidaspow");
  // Wen–Yu on both sides of Re = 1000 (Re 175 and 1051).
  expect_dual_matches_double(with(*wen_yu_law), at(0.1, 1.), "wen-yu, Re 175");
  expect_dual_matches_double(with(*wen_yu_law), at(0.1, 6.), "wen-yu, Re 1051");
  EXPECT_LT(wen_yu_law->evaluate(state(0.1, 1.)).reynolds, 1000.);
  EXPECT_GT(wen_yu_law->evaluate(state(0.1, 6.)).reynolds, 1000.);
  // Gobin below α_p = 0.3 (Wen–Yu), above it where Wen–Yu is the smaller
  // and where Ergun is.
  expect_dual_matches_double(with(*gobin), at(0.25, 0.3), "gobin, alpha_p 0.25");
  expect_dual_matches_double(with(*gobin), at(0.44, 3.), "gobin, alpha_p 0.44, Wen-Yu");
  expect_dual_matches_double(with(*gobin), at(0.55, 0.05), "gobin, alpha_p 0.55, Ergun");
  {
    const double re_fast = reynolds(state(0.44, 3.)), re_slow = reynolds(state(0.55, 0.05));
    EXPECT_LT(wen_yu(re_fast, 0.44), 0.99 * ergun(re_fast, 0.44));
    EXPECT_LT(ergun(re_slow, 0.55), 0.99 * wen_yu(re_slow, 0.55));
  }
  expect_dual_matches_double(with(*ergun_law), at(0.4, 0.5), "ergun");
  // Gidaspow on both sides of α_g = 0.8.
  expect_dual_matches_double(with(*gidaspow), at(0.1, 1.), "gidaspow, alpha_p 0.1");
  expect_dual_matches_double(with(*gidaspow), at(0.4, 0.5), "gidaspow, alpha_p 0.4");
  // drag_coefficient() itself, Re and α_p seeded together.
  const ADNumber re = ADNumber::variable(12.5, 0), ap = ADNumber::variable(0.4, 1);
  const ADNumber cd = ergun_law->drag_coefficient(re, ap);
  EXPECT_EQ(cd.value, ergun_law->drag_coefficient(12.5, 0.4));
  EXPECT_NEAR(cd.d[0], -200 * 0.4 / (12.5 * 12.5), 1e-15);
  EXPECT_NEAR(cd.d[1], 200 / 12.5, 1e-14);
}

TEST(Closures, radial_distributions_with_dual_numbers)
{
  for (const std::string name : {"lun-savage", "carnahan-starling"})
    {
      const auto g0      = RadialDistribution::create(name, 0.64);
      auto       closure = [&g0](const auto &x) {
        using Number = NumberOf<decltype(x)>;
        const auto o = g0->evaluate(x[0]);
        return std::vector<Number>{o.g0, o.dg0_dalpha};
      };
      for (const double a : {0.1, 0.44, 0.6})
        expect_dual_matches_double(closure, {a}, name + " at alpha_p " + std::to_string(a));
      // The derivative of g0 is the closure's own dg0/dα_p.
      const auto o = g0->evaluate(ADNumber::variable(0.44, 3));
      EXPECT_NEAR(o.g0.d[3], o.dg0_dalpha.value, 1e-14 * o.dg0_dalpha.value) << name;
    }
  const auto ls = RadialDistribution::create("lun-savage", 0.64);
  EXPECT_THROW(ls->evaluate(ADNumber(0.64)), std::exception);
}

TEST(Closures, friction_with_dual_numbers)
{
  // Inputs α_p, S_p:S_p, q2p, d_p; outputs p_c, ∂p_c/∂α_p, μ_f.
  auto with = [](const FrictionModel &model) {
    return [&model](const auto &x) {
      using Number = NumberOf<decltype(x)>;
      const auto o = model.evaluate(BasicFrictionInputs<Number>{x[0], x[1], x[2], x[3]});
      return std::vector<Number>{o.pressure, o.dpressure_dalpha, o.viscosity};
    };
  };
  const SrivastavaSundaresanFriction ss;
  for (const double a : {0.55, 0.6, 0.63})
    expect_dual_matches_double(with(ss), {a, 4., 1e-3, 3e-3},
                               "srivastava-sundaresan at alpha_p " + std::to_string(a));
  // The derivative of p_c is the closure's own ∂p_c/∂α_p.
  {
    const BasicFrictionInputs<ADNumber> in{ADNumber::variable(0.58, 0), 4., 1e-3, 3e-3};
    const auto                          o = ss.evaluate(in);
    EXPECT_NEAR(o.pressure.d[0], o.dpressure_dalpha.value, 1e-13 * o.dpressure_dalpha.value);
  }
  // Schaeffer where μ_f = p_c sin φ/(2 √(S:S/2)) and where it is the
  // largest viscosity (1e3 Pa s, derivative 0).
  const SchaefferFriction schaeffer;
  expect_dual_matches_double(with(schaeffer), {0.505, 2., 1e-3, 3e-3}, "schaeffer at 0.505");
  expect_dual_matches_double(with(schaeffer), {0.58, 2., 1e-3, 3e-3}, "schaeffer at 0.58");
  EXPECT_LT(schaeffer.evaluate(FrictionInputs{0.505, 2., 1e-3, 3e-3}).viscosity, 1e3);
  EXPECT_EQ(schaeffer.evaluate(FrictionInputs{0.58, 2., 1e-3, 3e-3}).viscosity, 1e3);
  // Below α_min, and without friction: zero, with zero derivatives.
  const NoFriction none;
  for (const FrictionModel *model : {static_cast<const FrictionModel *>(&ss),
                                     static_cast<const FrictionModel *>(&schaeffer),
                                     static_cast<const FrictionModel *>(&none)})
    {
      const BasicFrictionInputs<ADNumber> in{ADNumber::variable(0.45, 0), 4., 1e-3, 3e-3};
      const auto                          o = model->evaluate(in);
      EXPECT_EQ(o.pressure.value, 0.);
      EXPECT_EQ(o.pressure.d[0], 0.);
      EXPECT_EQ(o.viscosity.d[0], 0.);
    }
  // The guards of the double evaluation throw alike.
  EXPECT_THROW(ss.evaluate(BasicFrictionInputs<ADNumber>{0.64, 0., 0., 3e-3}), std::exception);
}

// ParticleParameters::kinetic_inputs() with dual numbers, through the
// kinetic theory: the floors of α_p and q2p are constants there.
TEST(Closures, particle_kinetic_inputs_with_dual_numbers)
{
  ParticleParameters pp;
  pp.kinetic_anisotropy = true;
  const auto g0         = pp.make_radial_distribution();
  auto       closure    = [&](const auto &x) {
    using Number  = NumberOf<decltype(x)>;
    const auto in = pp.kinetic_inputs(x[0], x[1], *g0, x[2], x[3]);
    const auto o  = simonin_kinetic_theory(in);
    return std::vector<Number>{in.alpha_p, in.q2p, in.g0, o.pressure, o.viscosity, o.dissipation};
  };
  expect_dual_matches_double(closure, {0.3, 0.01, 20., 1e4}, "kinetic inputs at alpha_p 0.3");
  // Below the residual volume fraction and the agitation floor.
  const auto in = pp.kinetic_inputs(ADNumber::variable(1e-9, 0), ADNumber::variable(1e-14, 1), *g0,
                                    ADNumber(20.), ADNumber(4.));
  EXPECT_EQ(in.alpha_p.value, pp.residual_alpha);
  EXPECT_EQ(in.alpha_p.d[0], 0.);
  EXPECT_EQ(in.q2p.value, pp.agitation_floor);
  EXPECT_EQ(in.q2p.d[1], 0.);
  EXPECT_EQ(pp.closure_alpha(ADNumber::variable(0.7, 0)).d[0], 0.);
  EXPECT_EQ(pp.closure_alpha(ADNumber::variable(0.3, 0)).d[0], 1.);
  EXPECT_EQ(pp.closure_alpha(0.7), pp.alpha_max * (1 - 1e-10));
}
