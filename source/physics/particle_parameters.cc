#include <deal.II/base/function_parser.h>

#include <gyre/physics/particle_parameters.h>

#include <cmath>
#include <iostream>
#include <sstream>

namespace gyre
{
  void
  ParticleParameters::declare(ParameterHandler &prm)
  {
    prm.enter_subsection("Particles");
    prm.declare_entry("Density", "2500", Patterns::Double(), "ρ_p [kg/m³], positive.");
    prm.declare_entry("Diameter", "3e-3", Patterns::Double(), "d_p [m], positive.");
    prm.declare_entry("Restitution coefficient",
                      "0.9",
                      Patterns::Double(),
                      "e_c of particle–particle collisions, in (0, 1].");
    prm.declare_entry("Maximum volume fraction",
                      "0.64",
                      Patterns::Double(),
                      "α_max, the packing limit: g0 and the frictional pressure "
                      "diverge there. In (0, 1).");
    prm.declare_entry("Minimum frictional volume fraction",
                      "0.5",
                      Patterns::Double(),
                      "α_min: friction acts above it; below α_max.");
    prm.declare_entry("Drag", "gobin", Patterns::Selection(DragLaw::names()),
                      "Drag law (design §6): gobin (Wen–Yu, or the smaller of "
                      "Ergun and Wen–Yu above α_p = 0.3), wen-yu, ergun, gidaspow.");
    prm.declare_entry("Radial distribution",
                      "lun-savage",
                      Patterns::Selection(RadialDistribution::names()),
                      "g0 at contact: lun-savage (1 − α_p/α_max)^(−2.5 α_max), "
                      "carnahan-starling.");
    prm.declare_entry("Friction",
                      "srivastava-sundaresan",
                      Patterns::Selection(FrictionModel::names()),
                      "Frictional stress of the packed regime.");
    prm.declare_entry("Friction coefficient F", "0.05", Patterns::Double(0),
                      "Srivastava–Sundaresan p_c = F (α_p − α_min)^r / (α_max − α_p)^s [Pa].");
    prm.declare_entry("Friction exponent r", "2", Patterns::Double(0), "");
    prm.declare_entry("Friction exponent s", "5", Patterns::Double(0), "");
    prm.declare_entry("Angle of internal friction", "25", Patterns::Double(0, 90),
                      "φ [degrees].");
    prm.declare_entry("Initial volume fraction",
                      "0.44",
                      Patterns::Anything(),
                      "α_p at t = 0, in [0, α_max): a number (uniform), or an expression "
                      "of the position x, y (and z in 3D) [m] in deal.II's FunctionParser "
                      "syntax (muparser: +, -, *, /, ^, sin, exp, sqrt, min, max, pi, "
                      "comparisons, and `if(cond, a, b)`), e.g. a bed below y = -0.03 m: "
                      "`if(y < -0.03, 0.55, 1e-3)`. A number gives every cell exactly "
                      "that value. An expression is averaged over each cell (32 × 32 Gauss "
                      "points in 2D, 8³ in 3D, at the cells' positions at t = 0), so a "
                      "step such as a bed surface gives each cell it cuts its share of "
                      "the bed, to about 2 % of the cell in 2D, rather than all or nothing; every "
                      "point where it is evaluated, each cell's centre included, must give "
                      "a value in [0, α_max), else the run stops naming the point. Rotor "
                      "cells are placed at the rotor's angle at t = 0 (zero).");
    prm.declare_entry("Initial granular temperature",
                      "0",
                      Patterns::Double(),
                      "Uniform Θ0 = 2 q2p(0)/3 at t = 0 [m²/s²], not negative.");
    prm.declare_entry("Kinetic stress anisotropy",
                      "false",
                      Patterns::Bool(),
                      "false: Simonin's kinetic viscosity ν_kin, as in the reference paper "
                      "(the kinetic stress taken as nearly isotropic). true: ν_kin times "
                      "β = 2/(1 + √(1 + 4x)), x = ν_kin γ² τ_c/(σ_c q2p), the share of the "
                      "anisotropy produced by the shear that the collisions restore "
                      "(γ² = S_p:S_p/2). β → 1 where collisions dominate; β → 0 where the "
                      "particles are nearly absent, where the isotropic ν_kin = q2p τ_F/3 "
                      "lets any shear above √6/τ_F feed q2p without bound. "
                      "doc/verification/v4-two-fluid.md has the derivation and its effect.");
    prm.declare_entry("Residual volume fraction",
                      "1e-6",
                      Patterns::Double(),
                      "Below this volume fraction a phase's momentum keeps this much mass and "
                      "drag (its velocity relaxes to the other phase's at the drag's rate), and "
                      "the closures and the q2p equation see this much: the equations of a "
                      "phase that is nearly absent stay regular. Mass is conserved all the same "
                      "(α_p itself is not floored). In (0, 1e-3]. With 1e-8, the nearly empty "
                      "freeboard of a settled drum (α_p down to 1e-35) ran away at CFL 1.");
    prm.declare_entry("Agitation iteration tolerance",
                      "1e-4",
                      Patterns::Double(0),
                      "The Newton iterations of each q2p step stop when the last change "
                      "is below this fraction of the step's change of q2p (or at 50).");
    prm.declare_entry("Agitation conductivity at faces",
                      "harmonic",
                      Patterns::Selection("harmonic|mass-harmonic"),
                      "The conductivity of q2p between two cells. harmonic: the harmonic mean "
                      "of the cells' α_p ρ_p K. mass-harmonic: the harmonic mean of their "
                      "α_p ρ_p times the mean of their K. Both are small next to a nearly "
                      "empty cell. The harmonic mean is set by the colder cell, where the "
                      "dilute K ≈ 0.37 τ_F q2p is small, so a hot front probably enters cold "
                      "cells about one per iteration: on the 3D bed of prm/bench/ (220 160 "
                      "cells) q2p stopped at its cap of 50 iterations in 6 of 10 steps, and "
                      "took 10.6 iterations per step with mass-harmonic (doc/performance.md).");
    prm.declare_entry("Agitation reconstruction",
                      "first-order",
                      Patterns::Selection("first-order|solu|solu-limited"),
                      "The face value of q2p in its convection, and with it the order of "
                      "its conduction. first-order: the upwind cell's value, and the "
                      "conduction's two-point part alone. solu: the upwind cell's value "
                      "extrapolated to the face with its least-squares gradient, and the "
                      "conduction's non-orthogonal part too (second order on any mesh). "
                      "solu-limited: the same, the face values limited by Barth–Jespersen "
                      "to the neighbours' range. The second-order parts are taken from the "
                      "latest Newton iterate, a net outflow as a sink proportional to q2p "
                      "and a net inflow as a source, so that q2p stays positive.");
    prm.declare_entry("Wall condition",
                      "no-slip",
                      Patterns::Selection("no-slip|johnson-jackson"),
                      "The particles' condition on every wall (the gas keeps no slip). "
                      "no-slip: the particles' velocity is the wall's, and no agitation "
                      "crosses the wall. johnson-jackson: Johnson & Jackson (1987) partial "
                      "slip, the wall traction τ_w = C_s u_s + p_c tan δ_w u_s/|u_s| with "
                      "C_s = (π√3/6) φ' (α_p/α_max) ρ_p g0 √Θ (Θ = 2 q2p/3): the particles "
                      "stick where the cell's pull is below the Coulomb friction p_c tan δ_w "
                      "and slide otherwise; and the agitation's flux into the particles "
                      "C_s u_s² − (√3π/4)(1 − e_w²)(α_p/α_max) ρ_p g0 Θ^{3/2}. The wall "
                      "cell's values stand for the wall's. No normal velocity either way.");
    prm.declare_entry("Specularity coefficient",
                      "0.05",
                      Patterns::Double(0, 1),
                      "φ' of the johnson-jackson wall, in [0, 1]: the share of collisions "
                      "that transfer the particles' tangential momentum to the wall (0: a "
                      "smooth wall, which the particles slide along freely but for δ_w).");
    prm.declare_entry("Wall restitution coefficient",
                      "0.9",
                      Patterns::Double(0, 1),
                      "e_w of particle–wall collisions for the johnson-jackson wall, in "
                      "[0, 1] (1: the wall dissipates no agitation).");
    prm.declare_entry("Wall friction angle",
                      "0",
                      Patterns::Double(0, 89),
                      "δ_w [degrees] of the johnson-jackson wall: the frictional part "
                      "p_c tan δ_w of the wall traction, p_c the wall cell's frictional "
                      "pressure (0: Johnson & Jackson's collisional part alone; nothing "
                      "with Friction = none, whose p_c is 0). A packed bed's q2p is nearly "
                      "zero, and so is its C_s: without this part a wall does not carry a "
                      "bed (the drum with gravity's bed then turns at 5 % of the drum's "
                      "speed, doc/validation/drum-gravity.md).");
    prm.leave_subsection();
  }

  void
  ParticleParameters::parse(ParameterHandler &prm)
  {
    prm.enter_subsection("Particles");
    density             = prm.get_double("Density");
    diameter            = prm.get_double("Diameter");
    restitution         = prm.get_double("Restitution coefficient");
    alpha_max           = prm.get_double("Maximum volume fraction");
    alpha_min           = prm.get_double("Minimum frictional volume fraction");
    drag                = prm.get("Drag");
    radial_distribution = prm.get("Radial distribution");
    friction            = prm.get("Friction");
    friction_F          = prm.get_double("Friction coefficient F");
    friction_r          = prm.get_double("Friction exponent r");
    friction_s          = prm.get_double("Friction exponent s");
    friction_angle      = prm.get_double("Angle of internal friction");
    initial_alpha_expression = prm.get("Initial volume fraction");
    initial_temperature = prm.get_double("Initial granular temperature");
    agitation_tolerance = prm.get_double("Agitation iteration tolerance");
    conductivity_mass_harmonic = prm.get("Agitation conductivity at faces") == "mass-harmonic";
    agitation_reconstruction   = prm.get("Agitation reconstruction");
    kinetic_anisotropy  = prm.get_bool("Kinetic stress anisotropy");
    residual_alpha      = prm.get_double("Residual volume fraction");
    johnson_jackson_wall = prm.get("Wall condition") == "johnson-jackson";
    specularity          = prm.get_double("Specularity coefficient");
    wall_restitution     = prm.get_double("Wall restitution coefficient");
    wall_friction_angle  = prm.get_double("Wall friction angle");
    prm.leave_subsection();

    auto check = [](const bool ok, const std::string &what) {
      AssertThrow(ok, ExcMessage("in subsection Particles: " + what));
    };
    auto str = [](const double x) {
      std::ostringstream s;
      s << x;
      return s.str();
    };
    check(density > 0, "Density = " + str(density) + " must be positive");
    check(diameter > 0, "Diameter = " + str(diameter) + " must be positive");
    check(restitution > 0 && restitution <= 1,
          "Restitution coefficient = " + str(restitution) + " must be in (0, 1]");
    check(alpha_max > 0 && alpha_max < 1,
          "Maximum volume fraction = " + str(alpha_max) + " must be in (0, 1)");
    check(alpha_min >= 0 && alpha_min < alpha_max,
          "Minimum frictional volume fraction = " + str(alpha_min) +
            " must be below Maximum volume fraction = " + str(alpha_max));
    // A number is checked here, an expression where it is evaluated (each
    // cell, when the mesh is built), after a test that it parses.
    {
      const std::string &e    = initial_alpha_expression;
      std::size_t        used = 0;
      try
        {
          initial_alpha = std::stod(e, &used);
        }
      catch (const std::exception &)
        {
          used = 0;
        }
      while (used < e.size() && std::isspace(static_cast<unsigned char>(e[used])))
        ++used;
      initial_alpha_uniform = used > 0 && used == e.size();
      if (initial_alpha_uniform)
        check(initial_alpha >= 0 && initial_alpha < alpha_max,
              "Initial volume fraction = " + str(initial_alpha) +
                " must be in [0, Maximum volume fraction = " + str(alpha_max) + ")");
      else
        (void)initial_alpha_function<3>();
    }
    check(residual_alpha > 0 && residual_alpha <= 1e-3,
          "Residual volume fraction = " + str(residual_alpha) + " must be in (0, 1e-3]");
    check(initial_temperature >= 0,
          "Initial granular temperature = " + str(initial_temperature) + " must not be negative");
  }

  template <int dim>
  std::function<double(const Point<dim> &)>
  ParticleParameters::initial_alpha_function() const
  {
    if (initial_alpha_uniform)
      {
        const double a = initial_alpha;
        return [a](const Point<dim> &) { return a; };
      }
    const std::string variables = dim == 2 ? "x,y" : "x,y,z";
    auto              f         = std::make_shared<FunctionParser<dim>>(1);
    // muparser's own account of a bad expression goes to std::cerr before
    // deal.II throws; the message below says it once, as every input error.
    std::ostringstream muted;
    std::streambuf    *cerr_buffer = std::cerr.rdbuf(muted.rdbuf());
    try
      {
        f->initialize(variables, initial_alpha_expression, {{"pi", numbers::PI}}, false);
        f->value(Point<dim>());
        std::cerr.rdbuf(cerr_buffer);
      }
    catch (const std::exception &)
      {
        std::cerr.rdbuf(cerr_buffer);
        AssertThrow(false,
                    ExcMessage("in subsection Particles: Initial volume fraction = '" +
                               initial_alpha_expression + "' is neither a number nor an "
                               "expression of " + (dim == 2 ? "x, y (in 2D)" : "x, y, z")));
      }
    return [f](const Point<dim> &x) { return f->value(x); };
  }

  template std::function<double(const Point<2> &)>
  ParticleParameters::initial_alpha_function<2>() const;
  template std::function<double(const Point<3> &)>
  ParticleParameters::initial_alpha_function<3>() const;

  std::unique_ptr<DragLaw>
  ParticleParameters::make_drag() const
  {
    return DragLaw::create(drag);
  }

  std::unique_ptr<RadialDistribution>
  ParticleParameters::make_radial_distribution() const
  {
    return RadialDistribution::create(radial_distribution, alpha_max);
  }

  std::unique_ptr<FrictionModel>
  ParticleParameters::make_friction() const
  {
    if (friction == "srivastava-sundaresan")
      return std::make_unique<SrivastavaSundaresanFriction>(
        friction_F, friction_r, friction_s, alpha_min, alpha_max, friction_angle);
    if (friction == "schaeffer")
      return std::make_unique<SchaefferFriction>(1e25, 10, alpha_min, friction_angle);
    return std::make_unique<NoFriction>();
  }

  JohnsonJacksonWall
  ParticleParameters::make_wall_condition() const
  {
    return {specularity, wall_restitution, wall_friction_angle, density, alpha_max};
  }
} // namespace gyre
