#include <deal.II/base/exceptions.h>
#include <deal.II/base/numbers.h>

#include <gyre/physics/dual_number.h>
#include <gyre/physics/kinetic_theory.h>
#include <gyre/solver/manufactured_solution.h>

#include <cmath>

namespace gyre
{
  template <int dim>
  ManufacturedSolution<dim>::ManufacturedSolution(const MeshParameters    &mesh,
                                                  const ManufacturedModel &model)
    : model(model)
    , drag(model.particles.make_drag())
    , g0(model.particles.make_radial_distribution())
    , friction(model.particles.make_friction())
  {
    AssertThrow(model.kind == "steady" || model.kind == "unsteady",
                ExcMessage("manufactured solution '" + model.kind + "': steady or unsteady"));
    AssertThrow(dim == 2 || mesh.type == "cylinder",
                ExcMessage("the manufactured solution needs Mesh/Type = cylinder in 3D, not " +
                           mesh.type));
    AssertThrow(dim == 3 || mesh.type != "cylinder",
                ExcMessage("Mesh/Type = cylinder is 3D only"));
    if (mesh.type == "box")
      {
        width  = mesh.box_width;
        height = mesh.box_height;
        skew   = std::tan(mesh.box_skew_degrees * numbers::PI / 180);
        center[0] = 0.5 * (width + height * skew);
        center[1] = 0.5 * height;
        length    = std::max(width, height);
      }
    else if (mesh.type == "drum" || mesh.type == "cylinder")
      {
        disk   = true;
        radius = mesh.outer_radius;
        length = 2 * radius;
        if (dim == 3)
          {
            height         = mesh.height;
            center[dim - 1] = 0.5 * height;
            length         = std::max(length, height);
          }
      }
    else
      AssertThrow(false, ExcMessage("the manufactured solution needs Mesh/Type = box or drum "
                                    "(2D) or cylinder (3D), not " + mesh.type));
  }

  template <int dim>
  template <typename Number>
  Number
  ManufacturedSolution<dim>::envelope(const std::array<Number, dim> &x) const
  {
    using std::sin;
    if (disk)
      {
        // The cylinder's walls: r = R, z = 0 and z = H.
        const Number radial = 1. - (x[0] * x[0] + x[1] * x[1]) / (radius * radius);
        return dim == 3 ? radial * sin(numbers::PI * x[dim - 1] / height) : radial;
      }
    // The parallelogram's coordinates: ξ = (x − y tan θ)/W, η = y/H.
    const Number xi = (x[0] - x[1] * skew) / width, eta = x[1] / height;
    return sin(numbers::PI * xi) * sin(numbers::PI * eta);
  }

  template <int dim>
  template <typename Number>
  typename ManufacturedSolution<dim>::template Fields<Number>
  ManufacturedSolution<dim>::fields(const std::array<Number, dim> &x, const Number &t) const
  {
    using std::cos;
    using std::sin;
    const double pi = numbers::PI;
    // Coordinates about the domain's centre in units of its size, about
    // [−1/2, 1/2] each.
    const Number a = (x[0] - center[0]) / length, b = (x[1] - center[1]) / length;
    // The axial coordinate in 3D (0 in 2D, where every field is as it was).
    const Number c = dim == 3 ? (x[dim - 1] - center[dim - 1]) / length : Number(0.);
    const Number wt = model.kind == "unsteady" ? model.frequency * t : Number(0.);
    const Number w  = envelope(x);
    // Amplitudes: U₀ 0.05 m/s, q₀ 2e-3 m²/s², p₀ 10 Pa (above the gas's
    // hydrostatic part ρ_g g·x); α_p from 0.06 to 0.56, where p_c is 55 Pa
    // (at 0.60 it would be 4.9 kPa, a gradient too steep for the coarse
    // meshes of a study).
    constexpr double U0 = 0.05, q0 = 2e-3, p0 = 10;
    Fields<Number> f;
    for (auto &phase : f.velocity)
      for (auto &u : phase)
        u = Number(0.);
    f.alpha = 0.31 + 0.25 * sin(2 * pi * a + 0.4 * sin(wt)) * cos(pi * b) * cos(0.5 * pi * c);
    f.q2p   = q0 * (1. + 0.6 * w * w * sin(pi * (a - b + c) + wt));
    f.pressure = p0 * cos(pi * a) * sin(pi * b + wt) * cos(0.5 * pi * c);
    for (unsigned int d = 0; d < dim; ++d)
      f.pressure = f.pressure + model.density[0] * model.gravity[d] * x[d];
    f.velocity[0][0] = U0 * w * sin(pi * (a + b + c) + wt);
    f.velocity[0][1] = U0 * w * cos(pi * (a - 2 * b) + wt);
    f.velocity[1][0] = U0 * w * cos(pi * (2 * a - b) - wt);
    f.velocity[1][1] = U0 * w * sin(pi * (a + b) + 0.5 + wt);
    if (dim == 3)
      {
        f.velocity[0][dim - 1] = U0 * w * sin(pi * (b - a + 2 * c) + wt);
        f.velocity[1][dim - 1] = U0 * w * cos(pi * (a + c) - 0.3 + wt);
      }
    return f;
  }

  template <int dim>
  typename ManufacturedSolution<dim>::template Fields<double>
  ManufacturedSolution<dim>::at(const Point<dim> &x, const double t) const
  {
    std::array<double, dim> p;
    for (unsigned int d = 0; d < dim; ++d)
      p[d] = x[d];
    return fields(p, t);
  }

  template <int dim>
  double
  ManufacturedSolution<dim>::alpha_p(const Point<dim> &x, const double t) const
  {
    return at(x, t).alpha;
  }

  template <int dim>
  Tensor<1, dim>
  ManufacturedSolution<dim>::velocity(const unsigned int k, const Point<dim> &x,
                                      const double t) const
  {
    const auto     f = at(x, t);
    Tensor<1, dim> u;
    for (unsigned int d = 0; d < dim; ++d)
      u[d] = f.velocity[k][d];
    return u;
  }

  template <int dim>
  double
  ManufacturedSolution<dim>::pressure(const Point<dim> &x, const double t) const
  {
    return at(x, t).pressure;
  }

  template <int dim>
  double
  ManufacturedSolution<dim>::q2p(const Point<dim> &x, const double t) const
  {
    return at(x, t).q2p;
  }

  template <int dim>
  ManufacturedSources<dim>
  ManufacturedSolution<dim>::sources(const Point<dim> &x, const double t) const
  {
    // Two nested dual numbers: the outer one (D1, the closures' ADNumber)
    // carries ∂/∂x_j (j < dim) and ∂/∂t (index 3) of everything; the inner
    // one (D2) carries ∂/∂x_j once more, so that a field evaluated in D2
    // gives its gradient as D1 numbers, whose own derivatives are the
    // second derivatives. A stress or a flux built from those gradients is
    // then a D1 number, and its divergence is Σ_j of its d[j].
    using D1                   = ADNumber;
    using D2                   = Dual<D1, dim>;
    constexpr unsigned int T   = 3; // the time's index in D1
    const auto            &pp  = model.particles;
    const double           rho[2] = {model.density[0], model.density[1]};
    std::array<D2, dim>    xi;
    for (unsigned int j = 0; j < dim; ++j)
      xi[j] = D2::variable(D1::variable(x[j], j), j);
    const D2 ti(D1::variable(t, T));
    const Fields<D2> F = fields(xi, ti);

    // The fields and their gradients, as D1 numbers.
    const D1 alpha_p = F.alpha.value, q = F.q2p.value, p = F.pressure.value;
    std::array<std::array<D1, dim>, 2>                       U;
    std::array<std::array<std::array<D1, dim>, dim>, 2>      G; // G[k][e][j] = ∂U_e/∂x_j
    std::array<D1, dim>                                      grad_q;
    for (unsigned int k = 0; k < 2; ++k)
      for (unsigned int e = 0; e < dim; ++e)
        {
          U[k][e] = F.velocity[k][e].value;
          for (unsigned int j = 0; j < dim; ++j)
            G[k][e][j] = F.velocity[k][e].d[j];
        }
    for (unsigned int j = 0; j < dim; ++j)
      grad_q[j] = F.q2p.d[j];
    const D1 alpha[2] = {1. - alpha_p, alpha_p};

    // The particles' strain S = ∇U + ∇Uᵀ − (2/3)(∇·U) I, S:S and ∇·U.
    D1 div[2] = {D1(0.), D1(0.)};
    for (unsigned int k = 0; k < 2; ++k)
      for (unsigned int e = 0; e < dim; ++e)
        div[k] = div[k] + G[k][e][e];
    D1 SS(0.);
    for (unsigned int e = 0; e < dim; ++e)
      for (unsigned int j = 0; j < dim; ++j)
        {
          const D1 s = G[1][e][j] + G[1][j][e] - (e == j ? 2. / 3. * div[1] : D1(0.));
          SS         = SS + s * s;
        }

    // The closures, as the solver evaluates them (evaluate_closures()).
    D1 relative2 = 2. * q;
    for (unsigned int e = 0; e < dim; ++e)
      relative2 = relative2 + (U[1][e] - U[0][e]) * (U[1][e] - U[0][e]);
    BasicDragInputs<D1> din;
    din.alpha_p        = pp.closure_alpha(alpha_p);
    din.rho_g          = rho[0];
    din.rho_p          = rho[1];
    din.d_p            = pp.diameter;
    din.mu_g           = model.gas_viscosity;
    din.relative_speed = sqrt(relative2);
    const D1 inverse_tau = drag->evaluate(din).inverse_tau;
    const D1 K           = alpha_p * rho[1] * inverse_tau;
    // The kinetic theory's inputs as every cell's (α_p clamped, q2p
    // floored: neither binds for these fields).
    const BasicKineticTheoryInputs<D1> kin =
        pp.kinetic_inputs(alpha_p, q, *g0, inverse_tau, D1(0.5 * SS));
    const auto kt = simonin_kinetic_theory(kin);
    BasicFrictionInputs<D1> fin;
    fin.alpha_p     = alpha_p;
    fin.strain_norm = SS;
    fin.q2p         = q;
    fin.d_p         = pp.diameter;
    const auto fr   = friction->evaluate(fin);
    const D1   mu[2]   = {alpha[0] * model.gas_viscosity, kt.viscosity + fr.viscosity};
    const D1   bulk[2] = {-2. / 3. * mu[0], kt.bulk_viscosity - 2. / 3. * mu[1]};
    const D1   Pi      = kt.pressure + fr.pressure;

    ManufacturedSources<dim> s;
    for (unsigned int k = 0; k < 2; ++k)
      {
        // s_k = ∂α_k/∂t + ∇·(α_k U_k).
        double volume = value_of(alpha[k].d[T]);
        for (unsigned int j = 0; j < dim; ++j)
          volume += (alpha[k] * U[k][j]).d[j];
        s.volume[k] = volume;
        for (unsigned int e = 0; e < dim; ++e)
          {
            double inertia = U[k][e].d[T];
            double stress  = 0;
            for (unsigned int j = 0; j < dim; ++j)
              {
                inertia += U[k][j].value * G[k][e][j].value;
                // τ_ej = μ (∂_j U_e + ∂_e U_j) + b (∇·U) δ_ej
                const D1 tau = mu[k] * (G[k][e][j] + G[k][j][e]) + (e == j ? bulk[k] * div[k] : D1(0.));
                stress += tau.d[j];
              }
            double force = -alpha[k].value * p.d[e] + alpha[k].value * rho[k] * model.gravity[e] +
                           stress - K.value * (U[k][e].value - U[1 - k][e].value);
            if (k == 1)
              force -= Pi.d[e];
            s.momentum[k][e] = alpha[k].value * rho[k] * inertia - force;
          }
      }
    // The q2p equation.
    double convection = q.d[T], conduction = 0;
    for (unsigned int j = 0; j < dim; ++j)
      {
        convection += U[1][j].value * q.d[j];
        conduction += (alpha_p * pp.density * (kt.K_kinetic + kt.K_collisional) * grad_q[j]).d[j];
      }
    const double production = value_of(kt.bulk_viscosity * div[1] * div[1] +
                                       0.5 * kt.viscosity * SS - kt.pressure * div[1]);
    const double sinks = value_of(2. * alpha_p * pp.density * inverse_tau * q + kt.dissipation);
    s.agitation = value_of(alpha_p) * pp.density * convection - conduction - production + sinks;
    return s;
  }

  template class ManufacturedSolution<2>;
  template class ManufacturedSolution<3>;
} // namespace gyre
