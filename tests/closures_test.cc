// Each closure against values computed here by hand from its formula
// (reference paper Appendix A, design.md §6), at three or more states.
#include <gtest/gtest.h>

#include <gyre/physics/drag.h>
#include <gyre/physics/friction.h>
#include <gyre/physics/kinetic_theory.h>
#include <gyre/physics/radial_distribution.h>

#include <cmath>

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
          const double fd = (f.evaluate({a + h, 4., 1e-3, 3e-3}).pressure -
                             f.evaluate({a - h, 4., 1e-3, 3e-3}).pressure) / (2 * h);
          EXPECT_NEAR(out.dpressure_dalpha, fd, 1e-5 * fd);
        }
    }
  // (α_max − α)^−5: at 0.63, 0.05 · 0.13² / 0.01⁵ = 8.45e6 Pa.
  EXPECT_NEAR(f.evaluate({0.63, 0., 0., 3e-3}).pressure, 8.45e6, 1e-9 * 8.45e6);
  EXPECT_THROW(f.evaluate({0.64, 0., 0., 3e-3}), std::exception);
  EXPECT_THROW(SrivastavaSundaresanFriction(0.05, 2, 5, 0.64, 0.64), std::exception);
}

TEST(Friction, schaeffer_and_none)
{
  const SchaefferFriction f;
  const double            sin_phi = std::sin(25 * M_PI / 180);
  for (const double a : {0.45, 0.52, 0.58})
    {
      const auto   out = f.evaluate({a, 2.0, 0., 3e-3});
      const double p   = a > 0.5 ? 1e25 * std::pow(a - 0.5, 10) : 0;
      EXPECT_NEAR(out.pressure, p, 1e-12 * std::max(p, 1e-300));
      const double mu = a > 0.5 ? std::min(1e3, p * sin_phi / (2 * std::sqrt(1.0))) : 0;
      EXPECT_NEAR(out.viscosity, mu, 1e-12 * std::max(mu, 1e-300));
    }
  const NoFriction none;
  EXPECT_EQ(none.evaluate({0.6, 1., 1., 3e-3}).pressure, 0.);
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
