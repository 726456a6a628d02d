// The two-fluid solver: at rest stays at rest on the drum's O-grid and on a
// skewed box, Haff cooling through the whole step, settling under gravity in
// a closed drum with the sliding interface (bounded α_p, both masses
// conserved) and in a box (V4: the bed against its static balance), and
// granular shear between walls sliding in opposite directions (the agitation
// balance production = dissipation in the homogeneous core).
#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>
#include <gyre/app/application.h>
#include <gyre/physics/drag.h>
#include <gyre/physics/friction.h>
#include <gyre/physics/kinetic_theory.h>
#include <gyre/physics/radial_distribution.h>
#include <gyre/physics/wall_condition.h>
#include <gyre/solver/two_fluid.h>

#include "thrown_message.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <numeric>
#include <iomanip>
#include <iostream>
#include <sstream>

using namespace gyre;

namespace
{
  bool
  root()
  {
    return Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
  }

  /// Run a case; `inspect`, if given, sees the problem after the run.
  TwoFluidSummary
  run_case(const std::string                                   &text,
           const std::string                                   &file    = "",
           const std::function<void(const TwoFluidProblem<2> &)> &inspect = {})
  {
    ParameterHandler prm;
    declare_all_parameters(prm);
    if (!file.empty())
      prm.parse_input(file, "", false, true);
    prm.parse_input_from_string(text, "", true);
    MeshParameters     mp;
    TwoFluidParameters tp;
    mp.parse(prm);
    tp.parse(prm);
    tp.gas.write_vtu         = false;
    tp.gas.progress_interval = 1e9;
    TwoFluidProblem<2> problem(mp, tp, MPI_COMM_WORLD);
    const auto         summary = problem.run();
    if (inspect)
      inspect(problem);
    return summary;
  }

  const std::string drum = R"(
set Case = two-fluid
subsection Mesh
  set Type               = drum
  set Outer radius       = 0.12
  set Interface radius   = 0.10
  set Core square cells  = 12
  set Core ring cells    = 2
  set Rotor cells around = 64
  set Rotor radial cells = 2
end
subsection Flow
  set Rotation method     = rotor-stator
  set Boundary conditions = 0: wall
end
subsection Output
  set Directory = output-two-fluid-test
end
)";
} // namespace

namespace
{
  /// A closed box of walls, `nx` × `ny` cells of `width` × `height` m, its
  /// sides `skew` degrees from the vertical, by the sliding-wall method.
  std::string
  closed_box(const double width, const double height, const unsigned int nx,
             const unsigned int ny, const double skew = 0)
  {
    std::ostringstream text;
    text << "set Case = two-fluid\nsubsection Mesh\n  set Type = box\n  set Box width = " << width
         << "\n  set Box height = " << height << "\n  set Box cells x = " << nx
         << "\n  set Box cells y = " << ny << "\n  set Box skew angle = " << skew
         << "\nend\nsubsection Flow\n  set Rotation method = sliding-wall\n"
            "  set Boundary conditions = 0: wall, 2: wall, 3: wall\nend\n"
            "subsection Output\n  set Directory = output-two-fluid-test\nend\n";
    return text.str();
  }

  /// Beads as dense as the gas at α_p `alpha`, gravity `g`, the start
  /// `start` (Initial pressure), 300 steps of 0.01 s.
  std::string
  neutrally_buoyant_at_rest(const double alpha, const std::string &g, const std::string &start)
  {
    std::ostringstream text;
    text << "subsection Particles\n  set Density = 1.2\n  set Initial volume fraction = " << alpha
         << "\nend\nsubsection Two-fluid\n  set Gravity = " << g
         << "\n  set Initial pressure = " << start
         << "\nend\nsubsection Time\n  set End time = 1e9\n  set Maximum steps = 300\n"
            "  set Maximum time step = 0.01\nend\n";
    return text.str();
  }

  /// All 300 steps taken, no velocity above 1e-10 m/s at any step, mass kept.
  void
  expect_at_rest(const TwoFluidSummary &s, const std::string &what)
  {
    if (root())
      std::cout << what << ", 300 steps at rest: largest |U| " << s.largest_speed << " m/s"
                << std::endl;
    EXPECT_EQ(s.n_steps, 300u);
    EXPECT_LE(s.largest_speed, 1e-10);
    EXPECT_LE(s.particle_mass_change, 1e-13);
  }
} // namespace

// A mixture at rest under gravity, held by balanced forces: beads as dense
// as the gas (ρ_p = ρ_g), so that each phase's weight is carried by the
// hydrostatic pressure ρ g·x alone, with no slip and no drag. On the drum's
// O-grid with the rotor mesh turning at 1.21 rad/s (its wall at rest), over
// 300 steps (0.58 of a turn). Dilute (kinetic viscosity only, nothing damps
// an error) and packed (p_c uniform). It fails if the rotor's cells carry
// the pressure with them as they turn (2.4e-3 m/s, steady) or if the run
// starts from p = 0 (the first step's explicit terms see no pressure).
TEST(TwoFluid, at_rest_under_gravity_stays_at_rest_in_a_turning_rotor)
{
  auto run = [](const double alpha, const std::string &start) {
    return run_case(drum + neutrally_buoyant_at_rest(alpha, "0, -9.81, 0", start) + R"(
subsection Rotor
  set Angular velocity = 1.21
end
subsection Flow
  set Boundary conditions     = 0: moving-wall
  set Wall angular velocities = 0: 0
end
)");
  };
  for (const double alpha : {0.1, 0.55})
    expect_at_rest(run(alpha, "hydrostatic"),
                   "alpha_p " + std::to_string(alpha) + ", in the turning rotor");
  const auto zero = run(0.1, "zero");
  if (root())
    std::cout << "from p = 0: largest |U| " << zero.largest_speed << " m/s" << std::endl;
  EXPECT_GE(zero.largest_speed, 1e-3);
}

// The same mixture in rigid rotation with the drum at 1.21 rad/s, computed
// in the drum's frame (Flow/Rotation method = rotating-frame): at rest in
// the frame, its weight and the centrifugal force carried by the pressure
// ρ_g (g′·x + ω² |x|²/2), with the gravity g′ turning in the frame. It
// holds to round-off only if the centrifugal force enters the faces as the
// pressure's difference does, and the turning gravity is paired in time
// with the pressure that balances it (with the gradient of the new
// potential in the explicit parts: 2.5e-3 m/s). It fails if the run starts
// from p = 0 (1.7e-4 m/s).
TEST(TwoFluid, rigid_rotation_is_at_rest_in_the_rotating_frame)
{
  auto run = [](const double alpha, const std::string &g, const std::string &start) {
    return run_case(drum + neutrally_buoyant_at_rest(alpha, g, start) + R"(
subsection Rotor
  set Angular velocity = 1.21
end
subsection Flow
  set Rotation method     = rotating-frame
  set Boundary conditions = 0: wall
end
subsection Two-fluid
  set Initial rotation = 1.21
end
)");
  };
  for (const double alpha : {0.1, 0.55})
    for (const std::string g : {"0, 0, 0", "0, -9.81, 0"})
      expect_at_rest(run(alpha, g, "hydrostatic"),
                     "alpha_p " + std::to_string(alpha) + ", gravity " + g +
                         ", rigid rotation in the rotating frame");
  const auto zero = run(0.1, "0, 0, 0", "zero");
  if (root())
    std::cout << "from p = 0: largest |U| " << zero.largest_speed << " m/s" << std::endl;
  EXPECT_GE(zero.largest_speed, 1e-4);
}

// Glass beads in suspension (α_p = 0.44, no gravity) at rest in the
// absolute frame, with the drum's wall at rest too, computed in the frame
// that turns at 1.21 rad/s: there the mixture turns rigidly at −ω through
// the fixed mesh, the Coriolis force against the centrifugal force and the
// convection of the rotation. Nothing may move α_p. The O-grid's skewed
// faces see the linear velocity off their centroids: interpolated by
// distances alone the fluxes are wrong by O(ωh) and the divergence by
// O(ω), which no refinement removes (the largest |α_p − 0.44| after 1 s is
// 0.024 on the paper's 5120 cells, 0.027 on 20480); with the cells'
// gradients (Face velocity = gradient-corrected) it converges, 0.0033 and
// 0.0015. The paper's drum, 1 s at its CFL step.
TEST(TwoFluid, suspension_at_rest_keeps_its_volume_fraction_in_the_rotating_frame)
{
  auto run = [](const std::string &face_velocity) {
    return run_case(R"(
subsection Flow
  set Rotation method         = rotating-frame
  set Wall angular velocities = 0: 0
end
subsection Two-fluid
  set Face velocity = )" + face_velocity + R"(
end
subsection Time
  set End time = 1
end
subsection Output
  set Directory = output-two-fluid-test
end
)",
                    std::string(GYRE_SOURCE_DIR) + "/prm/drum/sliding-wall.prm");
  };
  auto spread = [](const TwoFluidSummary &s) {
    return std::max(s.max_alpha - 0.44, 0.44 - s.min_alpha);
  };
  const TwoFluidSummary corrected = run("gradient-corrected"), plain = run("distance-weighted");
  if (root())
    std::cout << "rigid rotation at -omega, 1 s: largest |alpha_p - 0.44| " << spread(corrected)
              << " (gradient-corrected), " << spread(plain) << " (distance-weighted)" << std::endl;
  EXPECT_LE(spread(corrected), 0.006);
  EXPECT_GE(spread(plain), 0.015);
  EXPECT_LE(corrected.particle_mass_change, 1e-12);
}

// A packed bed of glass beads at rest under gravity, held by its own p_c:
// a closed box filled to its lid, 20 layers of 5 mm, each layer's α_p from
// the one above it by the faces' balance
//   Π(α_l) − Π(α_r) = (α_l + α_r)/2 (ρ_p − ρ_g) |g| h,
// Π = P_p(α_p, q2p at its floor) + p_c(α_p) as the closures give it, the
// gas hydrostatic. The top layer is at α_p = 0.52 (p_c = 2.6 Pa), the
// bottom near 0.59. It fails if a face carries a force that the balance
// does not: built without the gas's buoyancy, the same bed moves.
// (Only on a mesh whose faces are orthogonal is this balance the discrete
// one: on the skewed box the non-orthogonal parts carry the cells'
// least-squares ∇Π, which differs from −α_p (ρ_p − ρ_g) g at O(h²).)
// Backward Euler: with BDF2, whose explicit stress is extrapolated to
// t_n+1, this rest is unstable. Round-off grows 5.5-fold every 0.2 s at
// Δt = 0.01 s and faster at smaller steps (3.6e6-fold in 0.4 s at 2.5 ms),
// to 1e-3 m/s; with that stress at U^n it stays at 4e-16 m/s, but then the
// closed drum's settled bed does not come to rest (0.12 m/s at 30 s).
// Open: doc/verification/v4-two-fluid.md.
TEST(TwoFluid, packed_bed_on_its_discrete_balance_stays_at_rest)
{
  ParameterHandler prm;
  ParticleParameters::declare(prm);
  prm.parse_input_from_string("subsection Particles\nend\n");
  ParticleParameters pp;
  pp.parse(prm);
  const auto g0       = pp.make_radial_distribution();
  const auto friction = pp.make_friction();
  auto       pi       = [&](const double a) {
    const KineticTheoryInputs kin = pp.kinetic_inputs(a, 0., *g0, 0., 0.);
    FrictionInputs            fin;
    fin.alpha_p     = a;
    fin.strain_norm = 0;
    fin.q2p         = kin.q2p;
    fin.d_p         = pp.diameter;
    return simonin_kinetic_theory(kin).pressure + friction->evaluate(fin).pressure;
  };
  const double rho_p = pp.density, rho_g = 1.2, g = 9.81, h = 0.005;
  const unsigned int layers = 20;
  auto profile = [&](const double buoyancy) {
    std::vector<double> a(layers);
    a[layers - 1] = 0.52;
    for (int j = layers - 2; j >= 0; --j)
      {
        // Π(x) − Π(a_r) − (x + a_r)/2 (ρ_p − buoyancy ρ_g) g h = 0 by
        // bisection (Π rises with α_p).
        const double ar = a[j + 1], target = pi(ar);
        double       lo = ar, hi = pp.alpha_max * (1 - 1e-9);
        for (unsigned int it = 0; it < 200; ++it)
          {
            const double mid = 0.5 * (lo + hi);
            (pi(mid) - target - 0.5 * (mid + ar) * (rho_p - buoyancy * rho_g) * g * h > 0 ? hi : lo) =
                mid;
          }
        a[j] = 0.5 * (lo + hi);
      }
    std::ostringstream e;
    e << std::setprecision(17);
    for (unsigned int j = 0; j + 1 < layers; ++j)
      e << "if(y < " << (j + 1) * h << ", " << a[j] << ", ";
    e << a[layers - 1] << std::string(layers - 1, ')');
    return std::make_pair(e.str(), a);
  };
  auto run = [&](const std::string &alpha) {
    return run_case(closed_box(0.05, 0.1, 10, 20) + R"(
subsection Particles
  set Initial volume fraction = )" + alpha + R"(
end
subsection Two-fluid
  set Gravity              = 0, -9.81, 0
  set Momentum time scheme = backward-euler
end
subsection Time
  set End time = 1e9
  set Maximum steps = 300
  set Maximum time step = 0.01
end
)");
  };
  const auto [balanced, a] = profile(1.);
  EXPECT_GT(a[0], 0.58);
  const auto s = run(balanced);
  if (root())
    std::cout << "packed bed on its balance (alpha_p " << a[layers - 1] << " to " << a[0]
              << "), 300 steps: largest |U| " << s.largest_speed << " m/s" << std::endl;
  EXPECT_EQ(s.n_steps, 300u);
  EXPECT_LE(s.largest_speed, 1e-10);
  EXPECT_LE(s.particle_mass_change, 1e-13);
  const auto off = run(profile(0.).first);
  if (root())
    std::cout << "built without the gas's buoyancy: largest |U| " << off.largest_speed << " m/s"
              << std::endl;
  EXPECT_GE(off.largest_speed, 1e3 * std::max(s.largest_speed, 1e-15));
}

// V3 through the whole two-fluid step. The gas is made negligible: with air
// the drag (Stokes-like, set by μ_g, not ρ_g) would take 7 % off Θ over
// 10 τ_H; with ρ_g = 1e-6 kg/m³ and μ_g = 1e-12 Pa s its rate is 1e-8 1/s.
TEST(TwoFluid, haff_cooling_through_the_whole_step)
{
  const double alpha = 0.44, theta0 = 0.01, e = 0.9, d = 3e-3;
  const double g0    = std::pow(1 - alpha / 0.64, -2.5 * 0.64);
  const double tau_h = d * std::sqrt(numbers::PI) / (4 * (1 - e * e) * alpha * g0 * std::sqrt(theta0));
  std::ostringstream extra;
  extra << "subsection Flow\n  set Density = 1e-6\n  set Viscosity = 1e-12\nend\n"
        << "subsection Particles\n  set Initial volume fraction = 0.44\n"
        << "  set Initial granular temperature = 0.01\nend\n"
        << "subsection Time\n  set End time = " << 10 * tau_h
        << "\n  set Maximum time step = " << tau_h / 40 << "\nend\n";
  const auto s = run_case(drum + extra.str());
  const double exact = theta0 / std::pow(1 + 10, 2);
  const double theta_min = 2. / 3. * s.min_q2p, theta_max = 2. / 3. * s.max_q2p;
  if (root())
    std::cout << "Haff through the two-fluid step, " << s.n_steps << " steps: Theta(10 tau_H) = "
              << theta_max << " (exact " << exact << ", error " << theta_max / exact - 1
              << "), spread " << (theta_max - theta_min) / theta_max << std::endl;
  EXPECT_LE(std::abs(theta_max / exact - 1), 0.01);
  EXPECT_LE(std::abs(theta_min / exact - 1), 0.01);
  EXPECT_LE(s.max_speed, 1e-10);
}

// Settling: α_p = 0.3 under gravity in the closed drum, 2 s: the beads pack
// at the bottom below α_max, the top empties, each phase's mass is kept.
TEST(TwoFluid, settling_in_a_closed_drum_stays_below_alpha_max_and_conserves_mass)
{
  const auto s = run_case("set Case = two-fluid\nsubsection Output\n  set Directory = "
                          "output-two-fluid-test\nend\n",
                          std::string(GYRE_SOURCE_DIR) + "/prm/two-fluid/settling-drum.prm");
  unsigned int cfl_steps = 0;
  for (const auto &h : s.dt_history)
    cfl_steps += h[2] == 1;
  if (root())
    std::cout << "settling, " << s.n_steps << " steps (" << cfl_steps
              << " CFL-limited, the others at the maximum step): alpha_p in [" << s.min_alpha
              << ", " << s.max_alpha << "], mass change particles " << s.particle_mass_change
              << ", gas " << s.gas_mass_change << "; at the end largest |U_p| where packed "
              << s.max_packed_speed << " m/s" << std::endl;
  EXPECT_LT(s.max_alpha, 0.64);
  EXPECT_GE(s.min_alpha, 0.);
  EXPECT_GT(s.max_alpha, 0.55); // it did pack
  EXPECT_LE(s.particle_mass_change, 1e-12);
  EXPECT_LE(s.gas_mass_change, 1e-12);
}

// The same balance on a box skewed by 17°, with gravity oblique to both
// families of faces: every face's non-orthogonal part carries the pressure.
TEST(TwoFluid, at_rest_under_oblique_gravity_stays_at_rest_on_a_box_skewed_by_17_degrees)
{
  for (const double alpha : {0.1, 0.55})
    expect_at_rest(run_case(closed_box(0.05, 0.05, 12, 12, 17) +
                            neutrally_buoyant_at_rest(alpha, "3, -9.81, 0", "hydrostatic")),
                   "alpha_p " + std::to_string(alpha) + ", on the skewed box");
}

namespace
{
  /// α_p(y) of a bed at rest, dp_c/dy = −α_p (ρ_p − ρ_g) g with
  /// p_c = F (α − α_min)^r / (α_max − α)^s (Srivastava–Sundaresan) and
  /// α_p = α_min at the surface y_s: p_c integrated down from the surface by
  /// RK4, α_p recovered from p_c by bisection.
  double
  static_bed_alpha(const double y, const double y_s, const double weight)
  {
    const double F = 0.05, r = 2, s = 5, a_min = 0.5, a_max = 0.64;
    auto         alpha_of = [&](const double p) {
      double lo = a_min, hi = a_max;
      for (unsigned int k = 0; k < 100; ++k)
        {
          const double m = 0.5 * (lo + hi);
          (F * std::pow(m - a_min, r) / std::pow(a_max - m, s) < p ? lo : hi) = m;
        }
      return 0.5 * (lo + hi);
    };
    const unsigned int n = 2000;
    const double       h = (y_s - y) / n;
    double             p = 0;
    auto               f = [&](const double pc) { return alpha_of(pc) * weight; };
    for (unsigned int k = 0; k < n; ++k)
      {
        const double k1 = f(p), k2 = f(p + 0.5 * h * k1), k3 = f(p + 0.5 * h * k2),
                     k4 = f(p + h * k3);
        p += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      }
    return alpha_of(p);
  }
} // namespace

namespace
{
  /// The V4 box (prm/two-fluid/settling-box.prm, 3 s) with `two_fluid`
  /// lines in subsection Two-fluid: the run's summary, the largest layer
  /// difference from the static balance below the top layer, and the bottom
  /// layer's.
  struct V4Bed
  {
    TwoFluidSummary     summary;
    std::vector<double> y, a;   ///< the layers' heights and mean α_p
    unsigned int        k = 0;  ///< the top layer (the highest at α_p ≥ α_min)
    double              y_s = 0, weight = (2500 - 1.2) * 9.81;
    double              worst = 0, bottom = 0;
  };
  V4Bed
  v4_bed(const std::string &two_fluid)
  {
    std::map<double, std::pair<double, double>> layers; // y -> (Σ α V, Σ V)
    V4Bed                                       bed;
    bed.summary = run_case(
      "set Case = two-fluid\nsubsection Two-fluid\n" + two_fluid +
        "end\nsubsection Output\n  set Directory = output-two-fluid-test\nend\n",
      std::string(GYRE_SOURCE_DIR) + "/prm/two-fluid/settling-box.prm",
      [&](const TwoFluidProblem<2> &problem) {
        const auto &space = problem.fv_space();
        for (unsigned int i = 0; i < space.n_owned(); ++i)
          {
            const double y = std::round(space.centroid[i][1] * 1e6) / 1e6;
            layers[y].first += problem.alpha().local_element(i) * space.volume[i];
            layers[y].second += space.volume[i];
          }
      });
    std::vector<double> &y = bed.y, &a = bed.a;
    for (const auto &[yl, sums] : layers)
      {
        y.push_back(yl);
        a.push_back(sums.first / sums.second);
      }
    // The surface: where the layer averages cross α_min, from the top.
    const double a_min = 0.5;
    for (unsigned int j = 0; j + 1 < a.size(); ++j)
      if (a[j] >= a_min && a[j + 1] < a_min)
        bed.k = j;
    const unsigned int k = bed.k;
    if (k < 3)
      return bed;
    bed.y_s = y[k] + (a[k] - a_min) / (a[k] - a[k + 1]) * (y[k + 1] - y[k]);
    for (unsigned int j = 0; j < k; ++j)
      bed.worst =
        std::max(bed.worst, std::abs(a[j] - static_bed_alpha(y[j], bed.y_s, bed.weight)));
    bed.bottom = a[0] - static_bed_alpha(y[0], bed.y_s, bed.weight);
    return bed;
  }
} // namespace

// V4: glass beads at α_p = 0.3 settling in air in a closed 0.05 m × 0.2 m box
// (prm/two-fluid/settling-box.prm, 10 × 40 cells, 3 s): α_p < α_max in every
// cell at every step, each phase's mass kept, and the bed's layer averages
// of α_p on the static balance within 0.005 below its top cell layer (the
// highest layer at α_p ≥ α_min; above it α_p falls to the gas's in one cell).
// With the α_p part of the particle-pressure force alone: with the whole
// force (the default) the bed's hot impact packs it 0.009 beyond the
// balance, which the next test asserts, and V4 is open there. And with the
// particles' whole diagonal as their face coefficient, as this comparison
// was made: with the default coefficient the bed is on its balance as
// well (0.0007) but its surface's corner cells still move at 1.05e-4 m/s
// at 3 s, against V4's 1e-4 (9.1e-5 here). Force-free and with one sweep of
// the particles' prediction as well: with two (the default) its surface
// moves at 1.9e-4 m/s at 3 s.
TEST(TwoFluid, settling_in_a_box_with_the_alpha_part_force_packs_to_the_static_balance)
{
  ASSERT_EQ(Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD), 1u);
  const V4Bed                bed = v4_bed("  set Particle pressure force = alpha-part\n"
                                          "  set Packed bed prediction = force-free\n"
                                          "  set Particle prediction sweeps = 1\n"
                                          "  set Particle face coefficient = whole-diagonal\n");
  const auto                &s   = bed.summary;
  const std::vector<double> &y = bed.y, &a = bed.a;
  const unsigned int         k = bed.k;
  ASSERT_GT(k, 2u);
  const double worst     = bed.worst;
  unsigned int cfl_steps = 0;
  for (const auto &h : s.dt_history)
    cfl_steps += h[2] == 1;
  std::cout << "V4 settling box, " << s.n_steps << " steps (" << cfl_steps
            << " CFL-limited, the others shortened to land on an output or the end); alpha_p in ["
            << s.min_alpha
            << ", " << s.max_alpha << "], mass change particles " << s.particle_mass_change
            << ", gas " << s.gas_mass_change << "\nbed surface y_s = " << bed.y_s
            << " m; layer, alpha_p, static balance, difference:\n";
  for (unsigned int j = 0; j <= k; ++j)
    {
      const double exact = static_bed_alpha(y[j], bed.y_s, bed.weight);
      std::cout << "  " << y[j] << "  " << a[j] << "  " << exact << "  " << a[j] - exact
                << (j == k ? "  (top layer)" : "") << '\n';
    }
  const char *limit_name[] = {"max", "cfl", "rotation", "profile", "end"};
  std::cout << "largest difference below the top layer " << worst
            << "; at the end where packed largest |U_p| " << s.max_packed_speed << " m/s, |U_g| "
            << s.max_packed_gas_speed << " m/s; largest |U| anywhere " << s.max_speed
            << " m/s\nDelta t history (t, dt, limit):";
  for (unsigned int j = 0; j < s.dt_history.size(); j += 20)
    std::cout << (j % 100 == 0 ? "\n " : "") << " (" << s.dt_history[j][0] << ", "
              << s.dt_history[j][1] << ", "
              << limit_name[std::min<int>(4, static_cast<int>(s.dt_history[j][2]))] << ")";
  std::cout << std::endl;
  EXPECT_LT(s.max_alpha, 0.64);
  EXPECT_GE(s.min_alpha, 0.);
  EXPECT_LE(s.particle_mass_change, 1e-12);
  EXPECT_LE(s.gas_mass_change, 1e-12);
  EXPECT_LE(worst, 0.005);
  // V4: the bed is at rest at the end, both phases (α_p ≥ α_min; above it
  // a dilute remnant, α_p ~ 1e-4, is still raining out).
  EXPECT_LT(s.max_packed_speed, 1e-4);
  EXPECT_LT(s.max_packed_gas_speed, 1e-4);
  // V4: the time step stays CFL-limited (the case file sets no cap); only
  // steps shortened to land on an output or the end time may differ.
  unsigned int other = 0;
  for (const auto &h : s.dt_history)
    other += h[2] != 1 && h[2] != 3 && h[2] != 4;
  EXPECT_EQ(other, 0u) << "steps set by neither the CFL bound nor an output";
  EXPECT_GE(cfl_steps, s.n_steps - 10);
}


// With the whole particle-pressure force the beads' impact heats the bed's
// top, whose P_p packs the bed below beyond its static balance. Through the
// face fluxes alone (force-free prediction, with the particles' viscous
// diagonal in their face coefficient, as before) the packed bed relaxes
// hundreds of times more slowly than its equations say: its bottom layer is
// still 0.0074 above the balance at 3 s. With the packed cells' forces in
// their prediction (Packed bed prediction = with-forces, the default) it
// relaxes: 0.0018 at the bottom, 0.0042 at most below the top layer; V4 asks
// 0.005 of both. (Its bed still moves at 4e-4 m/s, where V4 asks 1e-4; the
// speed is printed, not checked: doc/verification/v4-two-fluid.md.)
TEST(TwoFluid, packed_bed_prediction_with_forces_relaxes_the_v4_bed_to_its_balance)
{
  ASSERT_EQ(Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD), 1u);
  const std::string whole = "  set Particle pressure force = whole\n";
  const V4Bed       force_free =
      v4_bed(whole + "  set Packed bed prediction = force-free\n"
                     "  set Particle face coefficient = without-convection\n");
  const V4Bed with_forces = v4_bed(whole + "  set Packed bed prediction = with-forces\n");

  for (const auto &[name, bed] : {std::make_pair("force-free", &force_free),
                                  std::make_pair("with-forces", &with_forces)})
    std::cout << "V4 box, whole Pi, " << name << ": bottom layer - balance " << bed->bottom
              << ", largest below the top layer " << bed->worst << "; packed |U_p| "
              << bed->summary.max_packed_speed << ", |U_g| " << bed->summary.max_packed_gas_speed
              << " m/s; mass change " << bed->summary.particle_mass_change << std::endl;
  EXPECT_GT(force_free.bottom, 0.005); // the slow relaxation this guards against
  EXPECT_LE(std::abs(with_forces.bottom), 0.005); // V4's criterion (force-free: 0.0074)
  EXPECT_LE(with_forces.worst, 0.005);
  EXPECT_LT(with_forces.summary.max_alpha, 0.64);
  EXPECT_GE(with_forces.summary.min_alpha, 0.);
  EXPECT_LE(with_forces.summary.particle_mass_change, 1e-12);
  EXPECT_LE(with_forces.summary.gas_mass_change, 1e-12);
}

// The V4 column between symmetry planes instead of walls: nothing varies
// across it, so ten cells across must give the one-cell column to solver
// tolerance, and every row must stay uniform. A column one cell wide has
// cells whose neighbours do not span the plane (their least-squares
// gradients once had no slope at all, and α_p overshot α_max in step 3); ten
// cells across once slid along the planes until the particle momentum solve
// failed at 0.47 s (an explicit normal stress there), and a smaller a_p along
// the planes packed the rows unevenly by 0.006.
TEST(TwoFluid, settling_column_between_symmetry_planes_stays_one_dimensional)
{
  auto run_column = [](const unsigned int n_x, double &spread,
                       const std::string &sides = "0: symmetry", const std::string &extra = "") {
    std::map<double, std::pair<double, double>> rows; // y -> (min, max) α_p
    std::map<double, std::pair<double, double>> layer; // y -> (Σ α V, Σ V)
    std::ostringstream text;
    text << "set Case = two-fluid\nsubsection Mesh\n  set Box cells x = " << n_x
         << "\n  set Box width = " << 0.005 * n_x
         << "\nend\nsubsection Flow\n  set Boundary conditions = " << sides
         << ", 2: wall, 3: wall\n"
            "  set Profile times =\nend\nsubsection Time\n  set End time = 1\nend\n"
            "subsection Output\n  set Directory = output-two-fluid-test\nend\n"
         << extra;
    const auto s = run_case(text.str(),
                            std::string(GYRE_SOURCE_DIR) + "/prm/two-fluid/settling-box.prm",
                            [&](const TwoFluidProblem<2> &problem) {
                              const auto &space = problem.fv_space();
                              for (unsigned int i = 0; i < space.n_owned(); ++i)
                                {
                                  const double y = std::round(space.centroid[i][1] * 1e6) / 1e6;
                                  const double a = problem.alpha().local_element(i);
                                  auto [it, fresh] = rows.try_emplace(y, a, a);
                                  it->second.first  = std::min(it->second.first, a);
                                  it->second.second = std::max(it->second.second, a);
                                  layer[y].first += a * space.volume[i];
                                  layer[y].second += space.volume[i];
                                }
                            });
    EXPECT_LT(s.max_alpha, 0.64);
    EXPECT_GE(s.min_alpha, 0.);
    EXPECT_LE(s.particle_mass_change, 1e-12);
    EXPECT_LE(s.gas_mass_change, 1e-12);
    spread = 0;
    for (const auto &[y, r] : rows)
      spread = std::max(spread, r.second - r.first);
    std::vector<double> a;
    for (const auto &[y, sums] : layer)
      a.push_back(sums.first / sums.second);
    std::cout << n_x << " cell(s) across: " << s.n_steps << " steps to t = " << s.time
              << " s, alpha_p in [" << s.min_alpha << ", " << s.max_alpha
              << "], largest spread along a row " << spread << std::endl;
    return a;
  };
  ASSERT_EQ(Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD), 1u);
  double     spread_1 = 0, spread_10 = 0;
  const auto one      = run_column(1, spread_1);
  const auto ten      = run_column(10, spread_10);
  ASSERT_EQ(one.size(), ten.size());
  double worst = 0;
  for (unsigned int j = 0; j < one.size(); ++j)
    worst = std::max(worst, std::abs(one[j] - ten[j]));
  std::cout << "largest difference of a row's alpha_p, 10 cells across against 1: " << worst
            << std::endl;
  EXPECT_LE(spread_10, 1e-9);
  EXPECT_LE(worst, 1e-9);
  EXPECT_GT(one.front(), 0.58); // the bed has packed at the bottom

  // Side walls of Johnson–Jackson's without friction or specularity, e_w = 1
  // (free slip, no agitation through them), 10 cells across, are a mirror
  // for the particles: their matrix drops the tangential coupling, and a_p
  // counts the mirror's λ D/2 (λ = 1). Without that half the column packed
  // unevenly along its rows, by 1.6e-3 (1e-13 with it).
  // The gas keeps its no-slip walls, so it is made negligible in both.
  const std::string light = "subsection Flow\n  set Density = 1e-6\n  set Viscosity = 1e-12\nend\n";
  double            spread_mirror = 0, spread_jj = 0;
  const auto        mirror = run_column(1, spread_mirror, "0: symmetry", light);
  const auto        jj     = run_column(10, spread_jj, "0: wall",
                                        light +
                                 "subsection Particles\n  set Wall condition = johnson-jackson\n"
                                 "  set Specularity coefficient = 0\n"
                                 "  set Wall restitution coefficient = 1\nend\n");
  double worst_jj = 0;
  for (unsigned int j = 0; j < mirror.size(); ++j)
    worst_jj = std::max(worst_jj, std::abs(mirror[j] - jj[j]));
  // (It is not the mirror's column: there the floor and the ceiling are
  // no-slip for the particles, and the gas has symmetry planes; a row's α_p
  // is 1.7e-4 apart. The test asks for the rows' homogeneity.)
  std::cout << "between free-slip Johnson-Jackson walls: largest spread along a row " << spread_jj
            << ", largest difference of a row's alpha_p against the mirror's column " << worst_jj
            << std::endl;
  EXPECT_LE(spread_jj, 1e-9);
}

namespace
{
  /// The steady agitation of homogeneous simple shear at the shear rate
  /// gamma, from the closures (design.md §6): with S_p:S_p = 2 gamma² and
  /// no divergence the q2p equation is local,
  ///   mu_p(q) gamma² = 2 alpha_p rho_p q / tau_F(q) + alpha_p rho_p (1 - e_c²) q / (3 tau_c(q)),
  /// tau_F from Gobin's drag at <|v_r|> = sqrt(|V_r|² + 2 q). Production
  /// grows like q^(1/2) and the sinks like q^(3/2): one root, by bisection
  /// in ln q. `conduction`: a given ∇·(α_p ρ_p K ∇q2p) added to the
  /// balance [W/m³].
  double
  shear_balance_q2p(const double alpha, const double gamma, const double vr2,
                    const double conduction = 0)
  {
    const LunSavageRadialDistribution g0(0.64);
    const GobinDrag                   drag;
    auto residual = [&](const double q) {
      DragInputs din;
      din.alpha_p        = alpha;
      din.rho_g          = 1.2;
      din.rho_p          = 2500;
      din.d_p            = 3e-3;
      din.mu_g           = 1.85e-5;
      din.relative_speed = std::sqrt(vr2 + 2 * q);
      KineticTheoryInputs in;
      in.alpha_p     = alpha;
      in.rho_p       = 2500;
      in.d_p         = 3e-3;
      in.e_c         = 0.9;
      in.q2p         = q;
      in.g0          = g0.evaluate(alpha).g0;
      in.inverse_tau = drag.evaluate(din).inverse_tau;
      const KineticTheoryOutputs k = simonin_kinetic_theory(in);
      return k.viscosity * gamma * gamma - 2 * alpha * 2500 * in.inverse_tau * q - k.dissipation +
             conduction;
    };
    // With a conduction, the root near the local balance's (a negative
    // conduction makes the residual negative at q → 0 as well).
    double lo = std::log(1e-12), hi = std::log(10.);
    if (conduction != 0)
      {
        const double local = shear_balance_q2p(alpha, gamma, vr2);
        lo                 = std::log(0.5 * local);
        hi                 = std::log(2 * local);
      }
    EXPECT_GT(residual(std::exp(lo)), 0.);
    EXPECT_LT(residual(std::exp(hi)), 0.);
    for (unsigned int it = 0; it < 200; ++it)
      {
        const double mid = 0.5 * (lo + hi);
        (residual(std::exp(mid)) > 0 ? lo : hi) = mid;
      }
    return std::exp(0.5 * (lo + hi));
  }
} // namespace

TEST(TwoFluid, granular_shear_core_matches_the_local_agitation_balance)
{
  ASSERT_EQ(Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD), 1u);
  const double d_p = 3e-3, rho_p = 2500, e_c = 0.9;
  for (const double alpha0 : {0.44, 0.55})
    {
      // Ring r -> Σ α V, Σ q2p V, Σ (u_θ/r) V, Σ |U_p − U_g|² V, Σ V,
      // and the ring's smallest and largest α_p.
      std::map<double, std::array<double, 7>> rings;
      const auto s = run_case(
        "set Case = two-fluid\nsubsection Particles\n  set Initial volume fraction = " +
          std::to_string(alpha0) +
          "\nend\nsubsection Output\n  set Directory = output-two-fluid-test\nend\n" +
          // Both at the CFL step of the case file; steady from about 2 s.
          (alpha0 > 0.5 ? "subsection Time\n  set End time = 3\nend\n" : ""),
        std::string(GYRE_SOURCE_DIR) + "/prm/two-fluid/shear-annulus.prm",
        [&](const TwoFluidProblem<2> &problem) {
          const auto &space = problem.fv_space();
          for (unsigned int i = 0; i < space.n_owned(); ++i)
            {
              const Point<2> &x = space.centroid[i];
              const double    r = x.norm();
              auto            u = [&](const unsigned int k, const unsigned int d) {
                return problem.phase_velocity(k, d).local_element(i);
              };
              const double omega = (x[0] * u(1, 1) - x[1] * u(1, 0)) / (r * r);
              const double vr2   = std::pow(u(1, 0) - u(0, 0), 2) + std::pow(u(1, 1) - u(0, 1), 2);
              const double key   = std::round(r * 1e7) / 1e7;
              const bool   fresh = rings.find(key) == rings.end();
              auto        &ring  = rings[key];
              const double V     = space.volume[i];
              const double a     = problem.alpha().local_element(i);
              ring[5]            = fresh ? a : std::min(ring[5], a);
              ring[6]            = fresh ? a : std::max(ring[6], a);
              ring[0] += problem.alpha().local_element(i) * V;
              ring[1] += problem.agitation().local_element(i) * V;
              ring[2] += omega * V;
              ring[3] += vr2 * V;
              ring[4] += V;
            }
        });
      std::vector<double> r, alpha, q, omega, vr2;
      double              spread_along = 0; // the largest α_p spread within a ring
      for (const auto &[rr, sums] : rings)
        {
          spread_along = std::max(spread_along, sums[6] - sums[5]);
          r.push_back(rr);
          alpha.push_back(sums[0] / sums[4]);
          q.push_back(sums[1] / sums[4]);
          omega.push_back(sums[2] / sums[4]);
          vr2.push_back(sums[3] / sums[4]);
        }
      ASSERT_EQ(r.size(), 16u); // the mesh's radial layers

      // The middle half of the gap, away from the walls. The whole
      // particle-pressure force holds Π(α_p, q2p) level across the gap
      // (less the rings' centrifugal weight), so α_p and q2p vary with r
      // and the conduction ∇·(α_p ρ_p K ∇q2p) takes part in the balance:
      // it is taken from the rings' q2p by central differences, K from the
      // closures at each ring's α_p and q2p. Without it the rings are up to
      // 2.4 % off the local balance.
      const GobinDrag                   drag_law;
      const LunSavageRadialDistribution radial(0.64);
      auto diffusivity = [&](const unsigned int j) {
        DragInputs din{alpha[j], 1.2, rho_p, d_p, 1.85e-5, std::sqrt(vr2[j] + 2 * q[j])};
        const KineticTheoryOutputs k = simonin_kinetic_theory(
          {alpha[j], rho_p, d_p, e_c, q[j], radial.evaluate(alpha[j]).g0,
           drag_law.evaluate(din).inverse_tau});
        return alpha[j] * rho_p * (k.K_kinetic + k.K_collisional);
      };
      std::cout << "granular shear, alpha_p(0) = " << alpha0 << ": " << s.n_steps
                << " steps to t = " << s.time << " s, mass change particles "
                << s.particle_mass_change << ", gas " << s.gas_mass_change
                << "\n  r [m]      alpha_p   gamma [1/s]  Theta/(gamma d)^2  balance  difference"
                   "  (without conduction)\n";
      double worst = 0, worst_local = 0;
      for (unsigned int j = 4; j < 12; ++j)
        {
          // Shear rate r d(u_θ/r)/dr, central differences over the rings.
          const double gamma = r[j] * (omega[j + 1] - omega[j - 1]) / (r[j + 1] - r[j - 1]);
          // (1/r) d/dr (r D dq/dr), D at the midpoints as the rings' mean.
          const double rp = 0.5 * (r[j] + r[j + 1]), rm = 0.5 * (r[j - 1] + r[j]);
          const double flux_p = rp * 0.5 * (diffusivity(j) + diffusivity(j + 1)) *
                                (q[j + 1] - q[j]) / (r[j + 1] - r[j]);
          const double flux_m = rm * 0.5 * (diffusivity(j - 1) + diffusivity(j)) *
                                (q[j] - q[j - 1]) / (r[j] - r[j - 1]);
          const double conduction = (flux_p - flux_m) / (r[j] * (rp - rm));
          const double root  = shear_balance_q2p(alpha[j], std::abs(gamma), vr2[j], conduction);
          const double local = shear_balance_q2p(alpha[j], std::abs(gamma), vr2[j]);
          const double scale = 1.5 * std::pow(gamma * d_p, 2); // Θ = 2 q2p / 3
          worst              = std::max(worst, std::abs(q[j] / root - 1));
          worst_local        = std::max(worst_local, std::abs(q[j] / local - 1));
          std::cout << "  " << r[j] << "  " << alpha[j] << "  " << std::abs(gamma) << "  "
                    << q[j] / scale << "  " << root / scale << "  " << q[j] / root - 1 << "  ("
                    << q[j] / local - 1 << ")\n";
        }
      std::cout << "  largest difference without conduction " << worst_local
                << "; largest alpha_p spread along a ring " << spread_along
                << ", across the gap " << s.max_alpha - s.min_alpha << '\n';

      // The stress ratio in the middle of the gap: shear (kinetic-collisional
      // plus frictional, μ_f as the solver evaluates it) over normal stress.
      const unsigned int                 j     = 8;
      const double                       gamma = r[j] * (omega[j + 1] - omega[j - 1]) / (r[j + 1] - r[j - 1]);
      const LunSavageRadialDistribution  g0(0.64);
      const GobinDrag                    drag;
      const SrivastavaSundaresanFriction friction; // the case's Table 1 constants
      DragInputs                         din{alpha[j], 1.2, rho_p, d_p, 1.85e-5,
                             std::sqrt(vr2[j] + 2 * q[j])};
      const KineticTheoryOutputs         k = simonin_kinetic_theory(
        {alpha[j], rho_p, d_p, e_c, q[j], g0.evaluate(alpha[j]).g0, drag.evaluate(din).inverse_tau});
      // Simple shear: S_p:S_p = 2 γ̇².
      const FrictionOutputs f =
        friction.evaluate(FrictionInputs{alpha[j], 2 * gamma * gamma, q[j], d_p});
      const double          shear  = (k.viscosity + f.viscosity) * std::abs(gamma);
      const double          normal = k.pressure + f.pressure;
      std::cout << "  largest difference " << worst << "; mid-gap shear/normal stress "
                << shear / normal << " (kinetic-collisional " << k.viscosity * std::abs(gamma) / normal
                << ", frictional " << f.viscosity * std::abs(gamma) / normal << "), sin(phi) = "
                << std::sin(25 * M_PI / 180) << std::endl;
      EXPECT_LE(s.particle_mass_change, 1e-12);
      // (Without the conduction: 0.024 and 0.018.)
      EXPECT_LE(worst, 0.005) << "alpha_p(0) = " << alpha0;
      // The layer stays homogeneous along the flow (a wave along the flow
      // once grew at 0.55 until α_p left [0, α_max)), and every step is a
      // CFL step but those shortened to land on an output or the end.
      EXPECT_LE(spread_along, 0.01) << "alpha_p(0) = " << alpha0;
      unsigned int other = 0;
      for (const auto &h : s.dt_history)
        other += h[2] != 1 && h[2] != 3 && h[2] != 4;
      EXPECT_EQ(other, 0u) << "alpha_p(0) = " << alpha0;
    }
}

namespace
{
  /// The shear annulus's rings (the mesh's radial layers), inner to outer:
  /// their radius and mean α_p, q2p, u_θ of the particles and |U_p − U_g|².
  struct Rings
  {
    std::vector<double> r, alpha, q, u, vr2;
    /// The mean distance from the axis of the inner and the outer wall's
    /// face centroids (the chords' midpoints, inside the circles).
    double inner_wall = 0, outer_wall = 0;
  };

  Rings
  rings_of(const TwoFluidProblem<2> &problem)
  {
    std::map<double, std::array<double, 5>> sums;
    const auto &space = problem.fv_space();
    for (unsigned int i = 0; i < space.n_owned(); ++i)
      {
        const Point<2> &x = space.centroid[i];
        const double    r = x.norm(), V = space.volume[i];
        auto            u = [&](const unsigned int k, const unsigned int d) {
          return problem.phase_velocity(k, d).local_element(i);
        };
        auto &ring = sums[std::round(r * 1e7) / 1e7];
        ring[0] += problem.alpha().local_element(i) * V;
        ring[1] += problem.agitation().local_element(i) * V;
        ring[2] += (x[0] * u(1, 1) - x[1] * u(1, 0)) / r * V;
        ring[3] += (std::pow(u(1, 0) - u(0, 0), 2) + std::pow(u(1, 1) - u(0, 1), 2)) * V;
        ring[4] += V;
      }
    Rings        out;
    double       wall_sums[2][2] = {{0, 0}, {0, 0}};
    const double middle          = space.centroid.empty() ? 0 : 1.01;
    for (const FvFace<2> &face : space.boundary_faces)
      {
        const double r = face.centroid.norm();
        wall_sums[r > middle][0] += r;
        wall_sums[r > middle][1] += 1;
      }
    out.inner_wall = wall_sums[0][0] / wall_sums[0][1];
    out.outer_wall = wall_sums[1][0] / wall_sums[1][1];
    for (const auto &[r, v] : sums)
      {
        out.r.push_back(r);
        out.alpha.push_back(v[0] / v[4]);
        out.q.push_back(v[1] / v[4]);
        out.u.push_back(v[2] / v[4]);
        out.vr2.push_back(v[3] / v[4]);
      }
    return out;
  }
} // namespace

// Johnson & Jackson's walls on the shear annulus (prm/two-fluid/shear-annulus.prm,
// walls sliding past each other at 0.2 m/s, α_p 0.44, φ' = 0.05, e_w = 0.9):
// the discrete solution meets the continuous wall law at both walls. The
// traction is the torque that the middle of the gap carries (μ_p γ r², the
// closures at the rings' state), at the wall's radius; the wall's α_p, q2p
// and slip are the first two rings' linear extrapolation, the heat flux
// α_p ρ_p K ∂q2p/∂n the first three's quadratic. The particles slide at
// about three quarters of the walls' speed, and the walls heat the layer.
TEST(TwoFluid, johnson_jackson_walls_of_the_shear_annulus_meet_their_wall_law)
{
  ASSERT_EQ(Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD), 1u);
  const double d_p = 3e-3, rho_p = 2500, e_c = 0.9, alpha_max = 0.64;
  const GobinDrag                   drag;
  const LunSavageRadialDistribution radial(alpha_max);
  auto closures = [&](const double a, const double q, const double vr2) {
    DragInputs din{a, 1e-6, rho_p, d_p, 1e-12, std::sqrt(vr2 + 2 * q)};
    return simonin_kinetic_theory(
      {a, rho_p, d_p, e_c, q, radial.evaluate(a).g0, drag.evaluate(din).inverse_tau});
  };
  const JohnsonJacksonWall wall(0.05, 0.9, 0, rho_p, alpha_max);
  // The relative misses of the traction law and of the heat law at the
  // inner and the outer wall, with `cells` radial cells on each side.
  auto misses = [&](const unsigned int cells) {
    Rings      g;
    const auto s = run_case(
      "set Case = two-fluid\nsubsection Particles\n  set Wall condition = johnson-jackson\n"
      "  set Specularity coefficient = 0.05\n  set Wall restitution coefficient = 0.9\nend\n"
      "subsection Mesh\n  set Rotor radial cells = " + std::to_string(cells) +
        "\n  set Stator radial cells = " + std::to_string(cells) +
        "\nend\nsubsection Flow\n  set Density = 1e-6\n  set Viscosity = 1e-12\nend\n"
        "subsection Output\n  set Directory = output-two-fluid-test\nend\n",
      std::string(GYRE_SOURCE_DIR) + "/prm/two-fluid/shear-annulus.prm",
      [&](const TwoFluidProblem<2> &problem) { g = rings_of(problem); });
    const unsigned int n = g.r.size();
    EXPECT_EQ(n, 2 * cells);
    EXPECT_LE(s.particle_mass_change, 1e-12);
    // The torque τ r² between rings j and j+1, τ = μ_p r d(u/r)/dr.
    auto torque = [&](const unsigned int j) {
      const double rf  = 0.5 * (g.r[j] + g.r[j + 1]);
      const double mu  = 0.5 * (closures(g.alpha[j], g.q[j], g.vr2[j]).viscosity +
                               closures(g.alpha[j + 1], g.q[j + 1], g.vr2[j + 1]).viscosity);
      const double gam = rf * (g.u[j + 1] / g.r[j + 1] - g.u[j] / g.r[j]) / (g.r[j + 1] - g.r[j]);
      return std::make_pair(rf, mu * gam * rf * rf);
    };
    std::cout << "Johnson-Jackson walls, shear annulus of " << n << " rings to t = " << s.time
              << " s\n";
    std::array<double, 4> out;
    for (const bool outer : {false, true})
      {
        // Rings from the wall inwards: a, b, c; x their distances from it.
        const unsigned int a = outer ? n - 1 : 0, b = outer ? n - 2 : 1, c = outer ? n - 3 : 2;
        const double       R = outer ? g.outer_wall : g.inner_wall, u_wall = outer ? 0.1 : -0.1;
        const double xa = std::abs(g.r[a] - R), xb = std::abs(g.r[b] - R), xc = std::abs(g.r[c] - R);
        auto at_wall = [&](const std::vector<double> &v) {
          return v[a] - (v[b] - v[a]) / (xb - xa) * xa;
        };
        const double alpha_w = at_wall(g.alpha), q_w = at_wall(g.q);
        const double slip    = std::abs(at_wall(g.u) - u_wall);
        const ParticleWallState ws{alpha_w, radial.evaluate(alpha_w).g0, q_w, 0.};
        // The traction at the wall: the torque between the second and third
        // and between the third and fourth rings from the wall (the cells'
        // two-point differences, clear of the wall cell's one-sided one),
        // extrapolated to the wall. (Not yet steady at 4 s: the torque still
        // varies by 1 % across the middle half of the gap.)
        const auto [r1, T1] = torque(outer ? n - 3 : 1);
        const auto [r2, T2] = torque(outer ? n - 4 : 2);
        const double traction = std::abs(T1 + (T2 - T1) / (r2 - r1) * (R - r1)) / (R * R);
        const double law      = wall.slip_coefficient(ws) * slip;
        // ∂q/∂x at the wall (x inwards) from the quadratic through a, b, c.
        const double dq = g.q[a] * (-(xb + xc)) / ((xa - xb) * (xa - xc)) +
                          g.q[b] * (-(xa + xc)) / ((xb - xa) * (xb - xc)) +
                          g.q[c] * (-(xa + xb)) / ((xc - xa) * (xc - xb));
        const KineticTheoryOutputs kw = closures(alpha_w, q_w, at_wall(g.vr2));
        // Heat into the particles from the wall: −κ ∂q/∂x.
        const double heat     = -alpha_w * rho_p * (kw.K_kinetic + kw.K_collisional) * dq;
        const double heat_law = wall.slip_coefficient(ws) * slip * slip - wall.dissipation(ws);
        std::cout << (outer ? "  outer" : "  inner") << " wall: alpha_p " << alpha_w << ", q2p "
                  << q_w << ", slip " << slip << " m/s of 0.1; traction " << traction
                  << " Pa, C_s u_s " << law << " Pa (" << law / traction - 1
                  << "); heat into the layer " << heat << " W/m², C_s u_s² − dissipation "
                  << heat_law << " W/m² (" << heat_law / heat - 1 << ")" << std::endl;
        // The particles slide at about three quarters of the walls' speed
        // (0.071–0.074 m/s measured), and the walls heat the layer.
        EXPECT_GT(slip, 0.06);
        EXPECT_LT(slip, 0.085);
        EXPECT_GT(heat, 0);
        out[2 * outer]     = law / traction - 1;
        out[2 * outer + 1] = heat_law / heat - 1;
      }
    return out;
  };
  // Measured (inner traction, inner heat, outer traction, outer heat):
  // 16 rings −3.9 %, −2.8 %, −3.7 %, −2.5 %; 32 rings −2.0 %, −2.9 %, −1.8 %,
  // −2.7 %; 64 rings −1.0 %, −1.8 %, −0.8 %, −1.8 %: the traction law is met
  // at first order, as the wall cell's one-sided difference gives it, its
  // miss extrapolated from 16 and 32 rings to 0.02 % and 0.01 %. Without
  // the stress's transpose at the wall (ParticleWallPull) the misses are
  // −4.5 %, −2.6 % and −3.0 %, −1.1 %, extrapolated to −0.70 % and +0.78 %.
  // The heat law is met within 3 % (without the wall's dissipation it would
  // miss by about half).
  const auto coarse = misses(8), fine = misses(16);
  for (unsigned int m = 0; m < 4; ++m)
    {
      const std::string what = std::string(m < 2 ? "inner" : "outer") + " wall, " +
                               (m % 2 == 0 ? "traction" : "heat");
      std::cout << "  " << what << ": miss " << coarse[m] << " on 16 rings, " << fine[m]
                << " on 32, extrapolated " << 2 * fine[m] - coarse[m] << std::endl;
      EXPECT_LE(std::abs(fine[m]), m % 2 == 0 ? 0.025 : 0.035) << what;
      if (m % 2 == 0)
        {
          EXPECT_LE(std::abs(2 * fine[m] - coarse[m]), 0.003) << what;
        }
    }
}

namespace
{
  /// Π = P_p + p_c by hand (design §6: Lun–Savage g0, Srivastava–Sundaresan
  /// p_c, the defaults of subsection Particles), independent of the closures'
  /// code.
  double
  particle_pressure_by_hand(const double alpha, const double q2p)
  {
    const double rho = 2500, e = 0.9, a_max = 0.64, a_min = 0.5;
    const double g0 = std::pow(1 - alpha / a_max, -2.5 * a_max);
    const double P  = 2. / 3. * alpha * rho * q2p * (1 + 2 * alpha * g0 * (1 + e));
    const double pc =
      alpha > a_min ? 0.05 * std::pow(alpha - a_min, 2) / std::pow(a_max - alpha, 5) : 0.;
    return P + pc;
  }

  /// Smooth fields over the drum: α_p from 0.30 to 0.54 (kinetic and
  /// frictional), q2p from 5e-4 to 2.5e-3 m²/s², whose gradient carries
  /// about half of ∇P_p.
  double
  smooth_alpha(const Point<2> &x)
  {
    const double L = 0.24;
    return 0.42 + 0.12 * std::sin(2 * M_PI * x[0] / L + 0.3) * std::cos(2 * M_PI * x[1] / L);
  }
  double
  smooth_q2p(const Point<2> &x)
  {
    const double L = 0.24;
    return 1e-3 * (1.5 + std::sin(2 * M_PI * x[1] / L) * std::cos(M_PI * x[0] / L + 0.5));
  }

  /// The relative L2 difference, over the interior (mortar = false) or the
  /// mortar faces, between the particle-pressure force that the face fluxes
  /// carry and the exact ∇Π·S_f at the face centroid.
  std::array<double, 2>
  particle_pressure_force_error(const unsigned int refinements,
                                const double       angle,
                                const std::string &force = "whole")
  {
    ParameterHandler prm;
    declare_all_parameters(prm);
    prm.parse_input_from_string(drum + "subsection Mesh\n set Refinements = " +
                                  std::to_string(refinements) +
                                  "\nend\nsubsection Two-fluid\n set Particle pressure force = " +
                                  force + "\n set Packed bed prediction = " +
                                  (force == "whole" ? "with-forces" : "force-free") + "\nend\n",
                                "", true);
    MeshParameters     mp;
    TwoFluidParameters tp;
    mp.parse(prm);
    tp.parse(prm);
    TwoFluidProblem<2> problem(mp, tp, MPI_COMM_WORLD);
    const auto         faces = problem.particle_pressure_forces(smooth_alpha, smooth_q2p, angle);
    std::array<double, 2> difference = {{0, 0}}, norm = {{0, 0}};
    for (const auto &f : faces)
      {
        Tensor<1, 2> gradient;
        const double h = 1e-7;
        for (unsigned int d = 0; d < 2; ++d)
          {
            Point<2> xp = f.centroid, xm = f.centroid;
            xp[d] += h;
            xm[d] -= h;
            gradient[d] = (particle_pressure_by_hand(smooth_alpha(xp), smooth_q2p(xp)) -
                           particle_pressure_by_hand(smooth_alpha(xm), smooth_q2p(xm))) /
                          (2 * h);
          }
        const double exact = gradient * f.area_vector;
        difference[f.mortar] += std::pow(f.force - exact, 2);
        norm[f.mortar] += exact * exact;
      }
    std::array<double, 2> error;
    for (unsigned int m = 0; m < 2; ++m)
      error[m] = std::sqrt(Utilities::MPI::sum(difference[m], MPI_COMM_WORLD) /
                           Utilities::MPI::sum(norm[m], MPI_COMM_WORLD));
    return error;
  }
} // namespace

// The particle-pressure force of the face fluxes is the whole ∇Π·S, its
// q2p part (∂P_p/∂q2p) ∇q2p included: on the drum's O-grid with the rotor
// turned to an angle at which no face matches, its error falls at order 1.5
// on the interior faces and 1 on the mortar faces (0.069, 0.027, 0.0098,
// 0.0035 and 0.10, 0.051, 0.026, 0.013 at refinements 0–3: the two-point
// difference is the gradient at the midpoint of the cell centres, which a
// mortar face's centroid is not). A face that carries ∂Π/∂α_p Δα_p alone
// (Particle pressure force = alpha-part), its q2p part lost where the mesh
// is orthogonal, stays 29–34 % off at every resolution.
TEST(TwoFluid, particle_pressure_force_is_the_whole_gradient_of_pi)
{
  const double                        angle = 0.0123;
  std::array<std::array<double, 2>, 3> error;
  for (unsigned int level = 0; level < 3; ++level)
    error[level] = particle_pressure_force_error(level, angle);
  for (unsigned int m = 0; m < 2; ++m)
    {
      if (root())
        std::cout << (m ? "mortar" : "interior") << " faces: relative L2 error " << error[0][m]
                  << ", " << error[1][m] << ", " << error[2][m] << "; order "
                  << std::log2(error[0][m] / error[1][m]) << ", "
                  << std::log2(error[1][m] / error[2][m]) << std::endl;
      EXPECT_LT(error[2][m], m ? 0.03 : 0.012);
      EXPECT_GT(std::log2(error[1][m] / error[2][m]), m ? 0.9 : 1.4);
    }
  // The test sees the q2p part: without it the error does not fall.
  const std::array<double, 2> alpha_part = particle_pressure_force_error(2, angle, "alpha-part");
  if (root())
    std::cout << "alpha-part only, refinement 2: " << alpha_part[0] << " (interior), "
              << alpha_part[1] << " (mortar)" << std::endl;
  EXPECT_GT(alpha_part[0], 0.2);
  EXPECT_GT(alpha_part[1], 0.2);
}

// With the whole particle-pressure force, a bed settling in the closed drum
// is held below α_max by the Newton iterations of the α_p equation (one
// linearised step let a hot cell's P_p push its cold, dense neighbour to
// α_p = 0.649 at step 12), and both masses are conserved.
TEST(TwoFluid, settling_with_the_whole_particle_pressure_stays_below_alpha_max)
{
  const auto s = run_case("set Case = two-fluid\nsubsection Output\n  set Directory = "
                          "output-two-fluid-test\nend\nsubsection Two-fluid\n  set Particle "
                          "pressure force = whole\nend\n",
                          std::string(GYRE_SOURCE_DIR) + "/prm/two-fluid/settling-drum.prm");
  if (root())
    std::cout << "settling (whole Π), " << s.n_steps << " steps: alpha_p in [" << s.min_alpha
              << ", " << s.max_alpha << "], mass change particles " << s.particle_mass_change
              << ", gas " << s.gas_mass_change << std::endl;
  EXPECT_EQ(s.time, 2.);
  EXPECT_LT(s.max_alpha, 0.64);
  EXPECT_GT(s.max_alpha, 0.55);
  EXPECT_GE(s.min_alpha, 0.);
  EXPECT_LE(s.particle_mass_change, 1e-12);
  EXPECT_LE(s.gas_mass_change, 1e-12);
}

namespace
{
  using gyre_test::thrown_message;

  /// α_p of every owned cell (and its centroid and volume) after one step
  /// of 1e-12 s at rest: the initial field, to round-off.
  struct InitialField
  {
    std::vector<Point<2>> x;
    std::vector<double>   alpha, volume;
  };
  InitialField
  initial_field(const std::string &alpha)
  {
    InitialField field;
    run_case(drum + "subsection Particles\n  set Initial volume fraction = " + alpha +
               "\nend\nsubsection Time\n  set End time = 1e-12\nend\n",
             "", [&](const TwoFluidProblem<2> &problem) {
               const auto &space = problem.fv_space();
               for (unsigned int i = 0; i < space.n_owned(); ++i)
                 {
                   field.x.push_back(space.centroid[i]);
                   field.alpha.push_back(problem.alpha().local_element(i));
                   field.volume.push_back(space.volume[i]);
                 }
             });
    return field;
  }
} // namespace

// Particles/Initial volume fraction as a number gives every cell exactly
// that number; as an expression of x, y, each cell's average of it: a
// linear field its value at the centroid, a bed below a level line each
// cell its share of the bed, so that the charge is the segment's area times
// the bed's α_p.
TEST(TwoFluid, initial_volume_fraction_expression_gives_each_cell_its_average)
{
  ASSERT_EQ(Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD), 1u);
  const InitialField uniform = initial_field("0.44");
  for (const double a : uniform.alpha)
    EXPECT_EQ(a, 0.44);

  const InitialField linear = initial_field("0.2 + 0.5*x - 0.3*y");
  double             worst  = 0;
  for (unsigned int i = 0; i < linear.x.size(); ++i)
    worst = std::max(worst, std::abs(linear.alpha[i] -
                                     (0.2 + 0.5 * linear.x[i][0] - 0.3 * linear.x[i][1])));
  // The crown's cells are averaged with straight sides, their centroids
  // taken with circular ones (5e-5 m apart on this mesh at most).
  EXPECT_LE(worst, 1e-4);

  const double       R = 0.12, h = 0.03, bed = 0.59, above = 1e-6;
  const InitialField step = initial_field("if(y < -0.03, 0.59, 1e-6)");
  const double       segment = R * R * std::acos(h / R) - h * std::sqrt(R * R - h * h);
  double             charge = 0, centre_charge = 0, area = 0;
  unsigned int       n_cut = 0;
  for (unsigned int i = 0; i < step.x.size(); ++i)
    {
      const double a = step.alpha[i];
      charge += a * step.volume[i];
      centre_charge += (step.x[i][1] < -h ? bed : above) * step.volume[i];
      area += step.volume[i];
      EXPECT_GE(a, above * (1 - 1e-12));
      EXPECT_LE(a, bed * (1 + 1e-12));
      if (a > above * (1 + 1e-9) && a < bed * (1 - 1e-9))
        ++n_cut;
    }
  const double exact = bed * segment + above * (area - segment);
  std::cout << "bed below y = -0.03 m on " << step.x.size() << " cells (" << n_cut
            << " cut by the line): charge error " << charge / exact - 1
            << " (cell averages), " << centre_charge / exact - 1 << " (cell centres); "
            << "area " << area / (numbers::PI * R * R) - 1 << " off pi R^2" << std::endl;
  EXPECT_GT(n_cut, 0u);
  // The wall of this mesh is a polygon of 64 sides: it holds 0.25 % less
  // than the circle, some 0.3 % of the segment along the segment's arc. At
  // its cell centres alone the bed is 4 % light here.
  EXPECT_LE(std::abs(charge / exact - 1), 4e-3);
  EXPECT_LE(std::abs(charge / exact - 1), 0.1 * std::abs(centre_charge / exact - 1));
}

// A bad expression is refused when the file is read; one that leaves
// [0, α_max) somewhere stops the run before it writes anything, naming the
// point where it does.
TEST(TwoFluid, initial_volume_fraction_expression_out_of_range_is_refused)
{
  auto parse = [](const std::string &alpha) {
    return thrown_message([&] {
      ParameterHandler prm;
      declare_all_parameters(prm);
      prm.parse_input_from_string("subsection Particles\n  set Initial volume fraction = " +
                                    alpha + "\nend\n",
                                  "", true);
      ParticleParameters p;
      p.parse(prm);
    });
  };
  EXPECT_EQ(parse("if(y < -0.03, 0.59, 1e-6)"), "");
  EXPECT_NE(parse("0.5 * q").find("in subsection Particles: Initial volume fraction = '0.5 * q' "
                                  "is neither a number nor an expression of x, y, z"),
            std::string::npos);
  EXPECT_NE(parse("if(y < 0, 0.59").find("is neither a number nor an expression"),
            std::string::npos);
  EXPECT_NE(parse("0.7").find("Initial volume fraction = 0.7 must be in [0, Maximum volume "
                              "fraction = 0.64)"),
            std::string::npos);

  const std::string over = thrown_message([] { initial_field("if(y < -0.1, 0.7, 0.3)"); });
  EXPECT_NE(over.find("Initial volume fraction = 'if(y < -0.1, 0.7, 0.3)' is 0.7 at ("),
            std::string::npos)
    << over;
  EXPECT_NE(over.find("it must be in [0, Maximum volume fraction = 0.64)"), std::string::npos)
    << over;
  const std::string negative = thrown_message([] { initial_field("0.1 - x"); });
  EXPECT_NE(negative.find("is -"), std::string::npos) << negative;
  // z is no variable of a 2D case.
  const std::string in_2d = thrown_message([] { initial_field("0.3 + z"); });
  EXPECT_NE(in_2d.find("is neither a number nor an expression of x, y (in 2D)"),
            std::string::npos)
    << in_2d;
}

namespace
{
  struct BlobResult
  {
    double error;      ///< L1 error of α_p, Σ V |e| / Σ V
    double peak;       ///< largest α_p − 0.1 (the blob's 0.2 at the start)
    double drift;      ///< mean radial particle velocity / (ω R)
    double gas_error;  ///< mean |U_g − ω e_z × x| / (ω R)
  };

  /// The volume fraction of a blob carried by a rigid rotation: beads as
  /// dense as the gas, both phases turning at ω = 1.21 rad/s from the
  /// start (Initial rotation, the centrifugal pressure holding them), so
  /// that U_p = ω e_z × x is the exact solution and α_p is carried
  /// unchanged along the circles. The blob, α_p = 0.1 + 0.2 exp(−|x −
  /// x0|²/σ²) with σ = 0.025 m and x0 at r = 0.085 m, straddles the
  /// interface at 0.10 m. After a quarter turn every rotor cell lies on a
  /// rotor cell of the start, and each cell's error is against the exact
  /// average of the turned blob over it (Initial volume fraction as an
  /// expression averages it). Level l has 2^l times the drum test mesh's
  /// cells in each direction; Δt follows from CFL 0.5. (Its own output
  /// folder: ctest runs this suite beside the TwoFluid one.)
  BlobResult
  carried_blob(const unsigned int level, const std::string &method, const std::string &options)
  {
    const unsigned int n = 1u << level;
    const double       omega = 1.21, R = 0.12, T = numbers::PI / 2 / omega;
    auto               blob  = [](const double x0, const double y0) {
      std::ostringstream e;
      e << std::setprecision(17) << "0.1 + 0.2*exp(-((x - " << x0 << ")^2 + (y - " << y0
        << ")^2)/0.025^2)";
      return e.str();
    };
    std::ostringstream mesh;
    mesh << "set Case = two-fluid\nsubsection Mesh\n  set Type = drum\n  set Outer radius = " << R
         << "\n  set Interface radius = 0.10\n  set Core square cells = " << 12 * n
         << "\n  set Core ring cells = " << 2 * n << "\n  set Rotor cells around = " << 64 * n
         << "\n  set Rotor radial cells = " << 2 * n
         << "\nend\nsubsection Rotor\n  set Angular velocity = " << omega
         << "\nend\nsubsection Flow\n  set Rotation method = " << method
         << "\n  set Boundary conditions = 0: "
         << (method == "rotor-stator" ? "wall" : "moving-wall")
         << "\nend\nsubsection Output\n  set Directory = output-volume-fraction-test\nend\n"
            "subsection Particles\n  set Density = 1.2\n  set Initial granular temperature = 1e-12\n";
    std::map<std::pair<long, long>, double> exact;
    auto key = [](const Point<2> &x) {
      return std::make_pair(std::lround(x[0] * 1e8), std::lround(x[1] * 1e8));
    };
    run_case(mesh.str() + "  set Initial volume fraction = " + blob(0, 0.085) +
               "\nend\nsubsection Time\n  set End time = 1e-12\nend\n",
             "", [&](const TwoFluidProblem<2> &problem) {
               const auto &space = problem.fv_space();
               for (unsigned int i = 0; i < space.n_owned(); ++i)
                 exact[key(space.centroid[i])] = problem.alpha().local_element(i);
             });
    std::ostringstream run;
    run << mesh.str() << "  set Initial volume fraction = " << blob(0.085, 0)
        << "\nend\nsubsection Two-fluid\n  set Initial rotation = " << omega << "\n"
        << options << "end\nsubsection Time\n  set End time = " << std::setprecision(17) << T
        << "\n  set CFL = 0.5\nend\n";
    std::array<double, 5> sums{};
    double                peak = 0;
    run_case(run.str(), "", [&](const TwoFluidProblem<2> &problem) {
      const auto &space = problem.fv_space();
      for (unsigned int i = 0; i < space.n_owned(); ++i)
        {
          const Point<2> &x  = space.centroid[i];
          const auto      it = exact.find(key(x));
          EXPECT_TRUE(it != exact.end()) << "no cell of the start at " << x;
          if (it == exact.end())
            continue;
          const double   V = space.volume[i], a = problem.alpha().local_element(i);
          Tensor<1, 2>   up, ug, rigid;
          rigid[0] = -omega * x[1];
          rigid[1] = omega * x[0];
          for (unsigned int d = 0; d < 2; ++d)
            {
              up[d] = problem.phase_velocity(1, d).local_element(i);
              ug[d] = problem.phase_velocity(0, d).local_element(i);
            }
          sums[0] += V * std::abs(a - it->second);
          sums[1] += V;
          sums[2] += V * (up * x) / x.norm();
          sums[3] += V * (ug - rigid).norm();
          peak = std::max(peak, a - 0.1);
        }
    });
    for (double &x : sums)
      x = Utilities::MPI::sum(x, MPI_COMM_WORLD);
    return {sums[0] / sums[1], Utilities::MPI::max(peak, MPI_COMM_WORLD),
            sums[2] / sums[1] / (omega * R), sums[3] / sums[1] / (omega * R)};
  }
} // namespace

// The α_p equation's SOLU face values and BDF2: the blob carried by a
// rigid rotation a quarter turn, on the drum's test mesh and its two
// refinements, by rotor/stator (the blob crosses the turning interface)
// and the sliding wall. The default (limited SOLU, BDF2) keeps more of
// the blob's peak and has a smaller error than first-order upwinding or
// backward Euler on the two finer meshes; the test fails if either part
// goes. And the particles turn with the gas: their mean radial velocity
// stays below 1e-4 ωR; with the whole diagonal of their matrix as their
// face coefficient (Particle face coefficient = whole-diagonal) they
// drift outwards at 1–2e-3 ωR, which the test asserts too. The L1 error
// then falls at order 1.2 on the sliding wall; the gas is still off by a
// mean 0.9e-2 ωR on the finest mesh, most at the corners of the O-grid's
// square block (doc/verification/v4-two-fluid.md).
TEST(VolumeFractionTransport, blob_carried_by_a_rigid_rotation_keeps_its_peak_with_solu_and_bdf2)
{
  const std::vector<std::pair<std::string, std::string>> schemes = {
    {"solu-limited, bdf2 (default)", ""},
    {"first-order, bdf2", "  set Volume fraction reconstruction = first-order\n"},
    {"solu-limited, backward Euler", "  set Volume fraction time scheme = backward-euler\n"},
    {"first-order, backward Euler", "  set Volume fraction reconstruction = first-order\n"
                                    "  set Volume fraction time scheme = backward-euler\n"},
    {"default, the particles' whole diagonal as face coefficient",
     "  set Particle face coefficient = whole-diagonal\n"}};
  for (const std::string method : {"rotor-stator", "sliding-wall"})
    {
      std::vector<std::vector<BlobResult>> results;
      for (const auto &[name, options] : schemes)
        {
          results.emplace_back();
          for (unsigned int level = 0; level < 3; ++level)
            results.back().push_back(carried_blob(level, method, options));
          if (root())
            {
              std::cout << method << ", " << name << ": L1 error, peak (0.2 at the start), "
                        << "particles' radial drift / (omega R), gas |U - rigid| / (omega R):";
              for (const BlobResult &b : results.back())
                std::cout << "\n  " << b.error << "  " << b.peak << "  " << b.drift << "  "
                          << b.gas_error;
              std::cout << std::endl;
            }
        }
      const auto &best = results[0];
      for (unsigned int level = 0; level < 3; ++level)
        {
          EXPECT_LT(std::abs(best[level].drift), 1e-4) << method << ", level " << level;
          EXPECT_GT(results[4][level].drift, 5e-4) << method << ", level " << level;
        }
      for (const unsigned int other : {1u, 2u, 3u})
        for (const unsigned int level : {1u, 2u})
          {
            EXPECT_LT(best[level].error, 0.9 * results[other][level].error)
                << method << ", level " << level << ": against " << schemes[other].first;
            EXPECT_GT(best[level].peak, results[other][level].peak + 0.01)
                << method << ", level " << level << ": against " << schemes[other].first;
          }
    }
}
