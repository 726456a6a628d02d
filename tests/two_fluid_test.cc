// The two-fluid solver: at rest stays at rest on the drum's O-grid, Haff
// cooling through the whole step, and settling under gravity in a closed
// drum with the sliding interface (bounded α_p, both masses conserved).
#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>
#include <gyre/io/application.h>
#include <gyre/solver/two_fluid.h>

#include <cmath>
#include <iostream>

using namespace gyre;

namespace
{
  bool
  root()
  {
    return Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
  }

  TwoFluidSummary
  run_case(const std::string &text, const std::string &file = "")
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
    return problem.run();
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

// Gas and particles at rest, α_p = 0.44, no gravity, on the body-fitted
// O-grid of the drum (core square, ring, crown across the interface).
TEST(TwoFluid, at_rest_stays_at_rest_on_the_drum_o_grid)
{
  const auto s = run_case(drum + R"(
subsection Particles
  set Initial volume fraction = 0.44
end
subsection Time
  set End time = 1e9
  set Maximum steps = 1000
  set Maximum time step = 0.01
end
)");
  if (root())
    std::cout << "1000 steps at rest: largest |U| " << s.max_speed << " m/s" << std::endl;
  EXPECT_EQ(s.n_steps, 1000u);
  EXPECT_LE(s.max_speed, 1e-10);
  EXPECT_LE(s.particle_mass_change, 1e-14);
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
