// The manufactured solution's sources (solver/manufactured_solution.h)
// against a recomputation of its own: the continuous equations of the
// header's comment written out here in doubles, the closures of physics/
// fed as the solver feeds them, and every derivative a fourth-order
// central difference of the exact fields (nested for the divergences of
// the stresses and of the q2p flux, whose ∇U and ∇q2p are themselves
// differences). The solution computes its sources by automatic
// differentiation; the two share the fields and the closures, nothing of
// the differentiation.
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>

#include <gtest/gtest.h>
#include <gyre/mesh/composite_mesh.h>
#include <gyre/physics/drag.h>
#include <gyre/physics/friction.h>
#include <gyre/physics/kinetic_theory.h>
#include <gyre/physics/particle_parameters.h>
#include <gyre/physics/radial_distribution.h>
#include <gyre/solver/manufactured_solution.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

using namespace gyre;

namespace
{
  constexpr int dim = 2;
  using Vec         = std::array<double, dim>;

  /// The drum's glass beads (prm/mms/box.prm), read as a case file is.
  ParticleParameters
  glass_beads(const bool kinetic_anisotropy = false)
  {
    ParameterHandler prm;
    ParticleParameters::declare(prm);
    prm.parse_input_from_string(std::string("subsection Particles\n"
                                            "  set Density                            = 2500\n"
                                            "  set Diameter                           = 3e-3\n"
                                            "  set Restitution coefficient            = 0.9\n"
                                            "  set Maximum volume fraction            = 0.64\n"
                                            "  set Minimum frictional volume fraction = 0.5\n"
                                            "  set Friction coefficient F             = 0.05\n"
                                            "  set Friction exponent r                = 2\n"
                                            "  set Friction exponent s                = 5\n"
                                            "  set Angle of internal friction         = 25\n"
                                            "  set Drag                               = gobin\n"
                                            "  set Kinetic stress anisotropy          = ") +
                                  (kinetic_anisotropy ? "true" : "false") + "\nend\n");
    ParticleParameters p;
    p.parse(prm);
    return p;
  }

  ManufacturedModel
  glass_beads_in_air(const std::string &kind, const bool kinetic_anisotropy = false)
  {
    ManufacturedModel model;
    model.density       = {{1.2, 2500}};
    model.gas_viscosity = 1.85e-5;
    model.gravity       = Tensor<1, 3>({0, -9.81, 0});
    model.particles     = glass_beads(kinetic_anisotropy);
    model.kind          = kind;
    return model;
  }

  MeshParameters
  box()
  {
    MeshParameters mp;
    mp.type       = "box";
    mp.box_width  = 0.1;
    mp.box_height = 0.1;
    return mp;
  }

  MeshParameters
  drum()
  {
    MeshParameters mp;
    mp.type         = "drum";
    mp.outer_radius = 0.12;
    return mp;
  }

  /// f'(0) of s ↦ f(s), fourth order: (8 (f(h) − f(−h)) − (f(2h) − f(−2h)))/(12 h).
  template <typename F>
  double
  derivative(const F &f, const double h)
  {
    return (8 * (f(h) - f(-h)) - (f(2 * h) - f(-2 * h))) / (12 * h);
  }

  Vec
  shifted(const Vec &x, const unsigned int j, const double s)
  {
    Vec y = x;
    y[j] += s;
    return y;
  }

  /// One equation's recomputed source, the sum of its terms, and the
  /// largest of those terms (the scale of the comparison).
  struct Equation
  {
    double value = 0, scale = 0;
    void
    add(const double term)
    {
      value += term;
      scale = std::max(scale, std::abs(term));
    }
  };

  struct Recomputed
  {
    std::array<Equation, 2>                    volume;
    std::array<std::array<Equation, dim>, 2>   momentum;
    Equation                                   agitation;
    Equation                                   mixture; ///< ∇·(α_g U_g + α_p U_p)
  };

  /// The sources of the header's equations by finite differences.
  class FiniteDifferenceSources
  {
  public:
    /// `length` is the domain's size; the steps are 1e-4 of it in space
    /// and 1e-3 s in time, times `step_factor`.
    FiniteDifferenceSources(const ManufacturedSolution<dim> &solution,
                            const ManufacturedModel         &model,
                            const double                     length,
                            const double                     step_factor = 1)
      : m(solution)
      , model(model)
      , h(1e-4 * length * step_factor)
      , h_inner(1e-4 * length * step_factor)
      , h_time(1e-3 * step_factor)
      , drag(model.particles.make_drag())
      , g0(model.particles.make_radial_distribution())
      , friction(model.particles.make_friction())
    {}

    double
    alpha(const unsigned int k, const Vec &x, const double t) const
    {
      const double a = m.alpha_p(point(x), t);
      return k == 1 ? a : 1 - a;
    }
    double
    velocity(const unsigned int k, const unsigned int e, const Vec &x, const double t) const
    {
      return m.velocity(k, point(x), t)[e];
    }
    double
    pressure(const Vec &x, const double t) const
    {
      return m.pressure(point(x), t);
    }
    double
    q2p(const Vec &x, const double t) const
    {
      return m.q2p(point(x), t);
    }

    /// What the equations need of one point: the fields, their gradients
    /// (inner differences), the closures, the stresses and the q2p flux.
    struct Local
    {
      double                                        alpha[2], q, inverse_tau, K, Pi;
      double                                        U[2][dim], G[2][dim][dim]; // G[k][e][j] = ∂_j U_e
      double                                        div[2], SS, grad_q[dim];
      KineticTheoryOutputs                          kt;
      FrictionOutputs                               fr;
      double                                        mu[2], bulk[2];
      double                                        tau[2][dim][dim];
      double                                        q_flux[dim];
    };

    Local
    local(const Vec &x, const double t) const
    {
      const auto &pp = model.particles;
      Local       l;
      l.alpha[1] = alpha(1, x, t);
      l.alpha[0] = 1 - l.alpha[1];
      l.q        = q2p(x, t);
      for (unsigned int k = 0; k < 2; ++k)
        for (unsigned int e = 0; e < dim; ++e)
          {
            l.U[k][e] = velocity(k, e, x, t);
            for (unsigned int j = 0; j < dim; ++j)
              l.G[k][e][j] = derivative(
                [&](const double s) { return velocity(k, e, shifted(x, j, s), t); }, h_inner);
          }
      for (unsigned int j = 0; j < dim; ++j)
        l.grad_q[j] =
          derivative([&](const double s) { return q2p(shifted(x, j, s), t); }, h_inner);
      for (unsigned int k = 0; k < 2; ++k)
        {
          l.div[k] = 0;
          for (unsigned int e = 0; e < dim; ++e)
            l.div[k] += l.G[k][e][e];
        }
      // S = ∇U_p + ∇U_pᵀ − (2/3)(∇·U_p) I.
      l.SS = 0;
      for (unsigned int e = 0; e < dim; ++e)
        for (unsigned int j = 0; j < dim; ++j)
          {
            const double s = l.G[1][e][j] + l.G[1][j][e] - (e == j ? 2. / 3. * l.div[1] : 0.);
            l.SS += s * s;
          }

      // Drag with the relative speed √(|U_p − U_g|² + 2 q2p), K = α_p ρ_p/τ^F.
      double relative2 = 2 * l.q;
      for (unsigned int e = 0; e < dim; ++e)
        relative2 += (l.U[1][e] - l.U[0][e]) * (l.U[1][e] - l.U[0][e]);
      DragInputs din;
      din.alpha_p        = l.alpha[1];
      din.rho_g          = model.density[0];
      din.rho_p          = model.density[1];
      din.d_p            = pp.diameter;
      din.mu_g           = model.gas_viscosity;
      din.relative_speed = std::sqrt(relative2);
      l.inverse_tau      = drag->evaluate(din).inverse_tau;
      l.K                = l.alpha[1] * model.density[1] * l.inverse_tau;

      const RadialDistributionOutputs rd = g0->evaluate(l.alpha[1]);
      KineticTheoryInputs             kin;
      kin.alpha_p            = l.alpha[1];
      kin.rho_p              = pp.density;
      kin.d_p                = pp.diameter;
      kin.e_c                = pp.restitution;
      kin.q2p                = l.q;
      kin.g0                 = rd.g0;
      kin.inverse_tau        = l.inverse_tau;
      kin.shear_rate_squared = pp.kinetic_anisotropy ? 0.5 * l.SS : 0.;
      kin.dg0_dalpha         = rd.dg0_dalpha;
      l.kt                   = simonin_kinetic_theory(kin);
      l.fr = friction->evaluate(FrictionInputs{l.alpha[1], l.SS, l.q, pp.diameter});

      l.mu[0]   = l.alpha[0] * model.gas_viscosity;
      l.mu[1]   = l.kt.viscosity + l.fr.viscosity;
      l.bulk[0] = -2. / 3. * l.mu[0];
      l.bulk[1] = l.kt.bulk_viscosity - 2. / 3. * l.mu[1];
      l.Pi      = l.kt.pressure + l.fr.pressure;
      for (unsigned int k = 0; k < 2; ++k)
        for (unsigned int e = 0; e < dim; ++e)
          for (unsigned int j = 0; j < dim; ++j)
            l.tau[k][e][j] =
              l.mu[k] * (l.G[k][e][j] + l.G[k][j][e]) + (e == j ? l.bulk[k] * l.div[k] : 0.);
      for (unsigned int j = 0; j < dim; ++j)
        l.q_flux[j] =
          l.alpha[1] * pp.density * (l.kt.K_kinetic + l.kt.K_collisional) * l.grad_q[j];
      return l;
    }

    /// Each source as the left side minus the right side of its equation.
    Recomputed
    sources(const Vec &x, const double t) const
    {
      const auto  &pp  = model.particles;
      const double rho[2] = {model.density[0], model.density[1]};
      const Local  c      = local(x, t);
      // The neighbours of the outer differences: near[j][i] at x + s_i h e_j.
      const double offsets[4] = {-2, -1, 1, 2};
      Local        near[dim][4];
      for (unsigned int j = 0; j < dim; ++j)
        for (unsigned int i = 0; i < 4; ++i)
          near[j][i] = local(shifted(x, j, offsets[i] * h), t);
      // ∂_j of a quantity of the neighbours.
      auto outer = [&](const unsigned int j, const auto &of) {
        return (8 * (of(near[j][2]) - of(near[j][1])) - (of(near[j][3]) - of(near[j][0]))) /
               (12 * h);
      };
      auto time_derivative = [&](const auto &f) {
        return derivative([&](const double s) { return f(t + s); }, h_time);
      };

      Recomputed r;
      // ∂α_k/∂t + ∇·(α_k U_k).
      for (unsigned int k = 0; k < 2; ++k)
        {
          r.volume[k].add(time_derivative([&](const double s) { return alpha(k, x, s); }));
          for (unsigned int j = 0; j < dim; ++j)
            r.volume[k].add(derivative(
              [&](const double s) {
                const Vec y = shifted(x, j, s);
                return alpha(k, y, t) * velocity(k, j, y, t);
              },
              h));
        }
      for (unsigned int j = 0; j < dim; ++j)
        r.mixture.add(derivative(
          [&](const double s) {
            const Vec y   = shifted(x, j, s);
            double    sum = 0;
            for (unsigned int k = 0; k < 2; ++k)
              sum += alpha(k, y, t) * velocity(k, j, y, t);
            return sum;
          },
          h));

      // α_k ρ_k (∂U/∂t + U·∇U) + α_k ∇p [+ ∇Π] − α_k ρ_k g − ∇·τ_k
      // + K (U_k − U_other).
      for (unsigned int k = 0; k < 2; ++k)
        for (unsigned int e = 0; e < dim; ++e)
          {
            Equation    &eq   = r.momentum[k][e];
            const double mass = c.alpha[k] * rho[k];
            eq.add(mass * time_derivative([&](const double s) { return velocity(k, e, x, s); }));
            double convection = 0;
            for (unsigned int j = 0; j < dim; ++j)
              convection += c.U[k][j] * c.G[k][e][j];
            eq.add(mass * convection);
            eq.add(c.alpha[k] *
                   derivative([&](const double s) { return pressure(shifted(x, e, s), t); }, h));
            if (k == 1)
              eq.add(outer(e, [](const Local &l) { return l.Pi; }));
            eq.add(-mass * model.gravity[e]);
            double stress = 0;
            for (unsigned int j = 0; j < dim; ++j)
              stress += outer(j, [&](const Local &l) { return l.tau[k][e][j]; });
            eq.add(-stress);
            eq.add(c.K * (c.U[k][e] - c.U[1 - k][e]));
          }

      // α_p ρ_p (∂q/∂t + U_p·∇q) − ∇·(α_p ρ_p (K_kin + K_col) ∇q) − λ_p (∇·U_p)²
      // − μ_p,kt S:S/2 + P_p ∇·U_p + 2 α_p ρ_p q/τ^F + dissipation.
      Equation    &eq   = r.agitation;
      const double mass = c.alpha[1] * pp.density;
      eq.add(mass * time_derivative([&](const double s) { return q2p(x, s); }));
      double convection = 0;
      for (unsigned int j = 0; j < dim; ++j)
        convection += c.U[1][j] * c.grad_q[j];
      eq.add(mass * convection);
      double conduction = 0;
      for (unsigned int j = 0; j < dim; ++j)
        conduction += outer(j, [&](const Local &l) { return l.q_flux[j]; });
      eq.add(-conduction);
      eq.add(-c.kt.bulk_viscosity * c.div[1] * c.div[1]);
      eq.add(-0.5 * c.kt.viscosity * c.SS);
      eq.add(c.kt.pressure * c.div[1]);
      eq.add(2 * mass * c.q * c.inverse_tau);
      eq.add(c.kt.dissipation);
      return r;
    }

  private:
    static Point<dim>
    point(const Vec &x)
    {
      return Point<dim>(x[0], x[1]);
    }

    const ManufacturedSolution<dim>     &m;
    const ManufacturedModel             &model;
    const double                         h, h_inner, h_time;
    std::unique_ptr<DragLaw>             drag;
    std::unique_ptr<RadialDistribution>  g0;
    std::unique_ptr<FrictionModel>       friction;
  };

  /// The comparison of one equation: |AD − FD| within `relative` of its
  /// largest term (the particles' weight α_p ρ_p g, 2.5–14 kN/m³ with the
  /// gradient of Π, in their momentum). The differences' own error,
  /// estimated as the change of the recomputation when every step is
  /// doubled, is below 5e-10 of it (the steepest field is p_c near α_p =
  /// 0.55, whose scale (α_max − α_p)/|∇α_p| is about 6e-3 m on the box):
  /// that must stay within a tenth of the tolerance. The tolerance then
  /// resolves the small terms too: to about 1e-3 N/m³ the particles' drag
  /// (0.1–7 N/m³ at these points), to about 4e-6 N/m³ the gas's ∇·τ_g
  /// (1e-3 N/m³ beside a 40 N/m³ pressure gradient).
  constexpr double relative = 1e-7;

  struct Worst
  {
    double difference = 0, fd_error = 0;
  };

  void
  compare(const std::string &what,
          const double       ad,
          const Equation    &fd,
          const Equation    &fd_coarse,
          Worst             &worst)
  {
    const double tolerance  = relative * fd.scale;
    const double difference = std::abs(ad - fd.value) / fd.scale;
    const double fd_error   = std::abs(fd_coarse.value - fd.value) / fd.scale;
    worst.difference        = std::max(worst.difference, difference);
    worst.fd_error          = std::max(worst.fd_error, fd_error);
    EXPECT_NEAR(ad, fd.value, tolerance)
      << what << ": largest term " << fd.scale << ", relative difference " << difference;
    EXPECT_LT(std::abs(fd_coarse.value - fd.value), 0.1 * tolerance)
      << what << ": the finite differences are not converged";
  }

  /// Check every source of the solution at the points (a, b) (about the
  /// domain's centre, in units of its size) of one case at t = 0.13 s.
  void
  check_case(const std::string         &name,
             const MeshParameters      &mesh,
             const ManufacturedModel   &model,
             const std::vector<Vec>    &points,
             const std::vector<double> &expected_alpha)
  {
    const ManufacturedSolution<dim> solution(mesh, model);
    const bool                      disk   = mesh.type == "drum";
    const double                    length = disk ? 2 * mesh.outer_radius :
                                                    std::max(mesh.box_width, mesh.box_height);
    const Vec                       center = disk ? Vec{{0, 0}} :
                                                    Vec{{0.5 * mesh.box_width, 0.5 * mesh.box_height}};
    const FiniteDifferenceSources fd(solution, model, length), coarse(solution, model, length, 2);
    const double                  t = 0.13;
    const auto                    ergun = DragLaw::create("ergun"), wen_yu = DragLaw::create("wen-yu");

    std::array<Worst, 5> worst; // volume, gas momentum, particle momentum, agitation, mixture
    ASSERT_EQ(points.size(), expected_alpha.size());
    for (unsigned int i = 0; i < points.size(); ++i)
      {
        const Vec x{{center[0] + length * points[i][0], center[1] + length * points[i][1]}};
        const std::string where =
          name + " at (" + std::to_string(x[0]) + ", " + std::to_string(x[1]) + ")";
        if (disk)
          {
            ASSERT_LT(std::hypot(x[0], x[1]), mesh.outer_radius) << where;
          }
        else
          {
            ASSERT_TRUE(x[0] > 0 && x[0] < mesh.box_width && x[1] > 0 &&
                        x[1] < mesh.box_height)
              << where;
          }

        // The regime is the one intended, and no switch of a closure lies
        // within reach of the stencils: Gobin's α_p = 0.3 and its min of
        // Ergun and Wen–Yu, the friction's onset α_min.
        const auto   c     = fd.local(x, t);
        const double alpha = c.alpha[1];
        EXPECT_NEAR(alpha, expected_alpha[i], 0.005) << where;
        ASSERT_GT(std::abs(alpha - 0.3), 1e-3) << where;
        ASSERT_GT(std::abs(alpha - model.particles.alpha_min), 1e-3) << where;
        {
          double relative2 = 2 * c.q;
          for (unsigned int e = 0; e < dim; ++e)
            relative2 += std::pow(c.U[1][e] - c.U[0][e], 2);
          const DragInputs din{alpha,
                               model.density[0],
                               model.density[1],
                               model.particles.diameter,
                               model.gas_viscosity,
                               std::sqrt(relative2)};
          const double     ce = ergun->evaluate(din).drag_coefficient,
                       cw = wen_yu->evaluate(din).drag_coefficient;
          if (alpha > 0.3)
            {
              ASSERT_GT(std::abs(ce - cw), 1e-3 * cw) << where;
            }
        }
        EXPECT_EQ(c.fr.pressure > 0, alpha > model.particles.alpha_min) << where;

        const ManufacturedSources<dim> ad = solution.sources(Point<dim>(x[0], x[1]), t);
        const Recomputed               r  = fd.sources(x, t);
        const Recomputed               r2 = coarse.sources(x, t);
        for (unsigned int k = 0; k < 2; ++k)
          {
            compare(where + ", volume[" + std::to_string(k) + "]", ad.volume[k], r.volume[k],
                    r2.volume[k], worst[0]);
            for (unsigned int e = 0; e < dim; ++e)
              compare(where + ", momentum[" + std::to_string(k) + "][" + std::to_string(e) + "]",
                      ad.momentum[k][e], r.momentum[k][e], r2.momentum[k][e], worst[1 + k]);
          }
        compare(where + ", agitation", ad.agitation, r.agitation, r2.agitation, worst[3]);
        // s_g + s_p is the divergence of the mixture's volume flux.
        Equation mixture = r.mixture;
        mixture.scale    = std::max({r.volume[0].scale, r.volume[1].scale, mixture.scale});
        Equation mixture_coarse = r2.mixture;
        compare(where + ", volume[0] + volume[1]", ad.volume[0] + ad.volume[1], mixture,
                mixture_coarse, worst[4]);
      }
    std::ostringstream out;
    out << std::scientific << std::setprecision(1) << name
        << ": largest |AD − FD| / largest term (FD error estimate):";
    const char *labels[5] = {"volume", "gas momentum", "particle momentum", "agitation",
                             "mixture"};
    for (unsigned int n = 0; n < 5; ++n)
      out << ' ' << labels[n] << ' ' << worst[n].difference << " (" << worst[n].fd_error << ')';
    std::cout << out.str() << std::endl;
  }

  // (a, b) points: α_p about 0.55 and 0.53 (friction), 0.43 and 0.37
  // (Gobin's min of Ergun and Wen–Yu), 0.27, 0.10 and 0.17 (Wen–Yu only);
  // the box's last point is 1 cm from a corner.
  const std::vector<Vec> box_points{{{0.22, 0.06}},  {{0.30, -0.10}}, {{0.10, -0.20}},
                                    {{0.40, 0.35}},  {{-0.05, 0.30}}, {{-0.20, 0.15}},
                                    {{-0.42, -0.40}}};
  const std::vector<Vec> drum_points{{{0.22, 0.06}},  {{0.30, -0.10}}, {{0.10, -0.20}},
                                     {{-0.05, 0.30}}, {{-0.20, 0.15}}, {{-0.30, -0.30}}};
} // namespace

TEST(ManufacturedSolution, box_steady_sources_match_finite_differences)
{
  check_case("box, steady", box(), glass_beads_in_air("steady"), box_points,
             {0.551, 0.536, 0.429, 0.377, 0.265, 0.098, 0.273});
}

TEST(ManufacturedSolution, box_unsteady_sources_match_finite_differences)
{
  check_case("box, unsteady", box(), glass_beads_in_air("unsteady"), box_points,
             {0.555, 0.527, 0.445, 0.367, 0.279, 0.106, 0.266});
}

TEST(ManufacturedSolution, drum_steady_sources_match_finite_differences)
{
  check_case("drum, steady", drum(), glass_beads_in_air("steady"), drum_points,
             {0.551, 0.536, 0.429, 0.265, 0.098, 0.170});
}

TEST(ManufacturedSolution, drum_unsteady_sources_match_finite_differences)
{
  check_case("drum, unsteady", drum(), glass_beads_in_air("unsteady"), drum_points,
             {0.555, 0.527, 0.445, 0.279, 0.106, 0.166});
}

// The kinetic viscosity's anisotropy factor (fed S:S/2), and a gas viscous
// enough that ∇·τ_g is not lost beside the drag in the gas's momentum.
TEST(ManufacturedSolution, anisotropic_kinetic_stress_and_viscous_gas)
{
  ManufacturedModel model = glass_beads_in_air("unsteady", true);
  model.gas_viscosity     = 0.05;
  check_case("box, unsteady, anisotropic, viscous gas", box(), model, box_points,
             {0.555, 0.527, 0.445, 0.367, 0.279, 0.106, 0.266});
}
