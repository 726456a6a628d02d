// Circular Couette flow between r = 0.05 and 0.1 m, inner wall at 1 rad/s,
// μ = 1e-3 Pa s, ρ = 1.2 kg/m³, run to steady state (5 viscous times).
#include <gtest/gtest.h>

#include <gyre/solver/incompressible_flow.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <regex>
#include <sstream>
#include <iomanip>
#include <iostream>

using namespace gyre;

namespace
{
  MeshParameters
  annulus(const unsigned int refinements, const bool rotor_outside = false)
  {
    MeshParameters m;
    m.type                = "annulus";
    m.inner_radius        = 0.05;
    m.outer_radius        = 0.1;
    m.interface_radius    = 0.075;
    m.rotor_outside       = rotor_outside;
    m.rotor_cells_around  = 64;
    m.rotor_radial_cells  = 4;
    m.stator_cells_around = 48;
    m.stator_radial_cells = 4;
    m.refinements         = refinements;
    return m;
  }

  FlowParameters
  couette(const std::string &method, const double cfl, const bool outer_turns = false)
  {
    FlowParameters p;
    p.method             = rotation_method_from_name(method);
    p.rotor_omega        = "1";
    p.viscosity          = 1e-3;
    p.density            = 1.2;
    p.end_time           = 15;
    p.cfl                = cfl;
    p.solver_tolerance   = 1e-12;
    p.pressure_tolerance = 1e-13;
    p.exact_solution     = "couette";
    p.write_vtu          = false;
    p.progress_interval  = 1e9;
    p.output_directory   = "output-couette-" + method;
    // The turning wall: moving-wall for the sliding wall, a wall of the
    // rotor (which turns with it) for rotor/stator.
    const FlowBoundary turning = method == "sliding-wall" ? FlowBoundary::moving_wall :
                                                            FlowBoundary::wall;
    p.boundaries = {{BoundaryIds::outer_wall, outer_turns ? turning : FlowBoundary::wall},
                    {BoundaryIds::inner_wall, outer_turns ? FlowBoundary::wall : turning}};
    return p;
  }

  double
  torque_error(const FlowSummary &s, const types::boundary_id id)
  {
    return std::abs(std::abs(s.torque.at(id)) - s.exact_torque) / s.exact_torque;
  }
} // namespace

void
expect_second_order_with_exact_torque(const std::string &method,
                                      const bool         outer_turns = false,
                                      const unsigned int n_levels    = 3)
{
  std::vector<FlowSummary> runs;
  for (unsigned int level = 0; level < n_levels; ++level)
    {
      IncompressibleFlowProblem<2> problem(annulus(level, outer_turns),
                                           couette(method, 1., outer_turns), MPI_COMM_WORLD);
      runs.push_back(problem.run());
    }
  std::cout << "\n" << method << (outer_turns ? ", outer wall turning" : ", inner wall turning")
            << ", CFL 1:\n"
            << "  cells  steps  u_theta L2 error  order  torque error inner     outer"
               "  divergence  net interface flux\n";
  for (unsigned int k = 0; k < runs.size(); ++k)
    {
      std::cout << std::setw(7) << runs[k].n_cells << std::setw(7) << runs[k].n_steps
                << std::setw(18) << std::setprecision(4) << runs[k].u_theta_error << std::setw(7);
      if (k > 0)
        std::cout << std::setprecision(3)
                  << std::log2(runs[k - 1].u_theta_error / runs[k].u_theta_error);
      else
        std::cout << "-";
      std::cout << std::setw(20) << std::setprecision(3)
                << torque_error(runs[k], BoundaryIds::inner_wall) << std::setw(10)
                << torque_error(runs[k], BoundaryIds::outer_wall) << std::setw(12)
                << runs[k].max_divergence << std::setw(20) << runs[k].interface_net_flux << "\n";
    }
  for (unsigned int k = 1; k < runs.size(); ++k)
    EXPECT_GE(std::log2(runs[k - 1].u_theta_error / runs[k].u_theta_error), 1.8) << method;
  EXPECT_LE(torque_error(runs.back(), BoundaryIds::inner_wall), 0.01) << method;
  EXPECT_LE(torque_error(runs.back(), BoundaryIds::outer_wall), 0.01) << method;
  for (const auto &s : runs)
    {
      // Every cell, those next to mortar faces included, is divergence-free
      // to the pressure tolerance; the interface passes no net volume.
      EXPECT_LE(s.max_divergence, 1e-12) << method;
      EXPECT_LE(s.interface_net_flux, 1e-12) << method;
      // No step turned the rotor by more than the rotation limit allows.
      EXPECT_LE(s.max_rotation_ratio, 1. + 1e-12) << method;
    }
}

TEST(Couette, sliding_wall_converges_at_second_order_with_exact_torque)
{
  expect_second_order_with_exact_torque("sliding-wall");
}

TEST(Couette, rotor_stator_converges_at_second_order_with_exact_torque)
{
  expect_second_order_with_exact_torque("rotor-stator");
}

// In the frame of the inner wall (Flow/Rotation method = rotating-frame):
// the inner wall at rest, the outer one turning at −ω, the Coriolis and
// centrifugal forces in the equations, u_θ compared in the absolute frame.
TEST(Couette, rotating_frame_converges_at_second_order_with_exact_torque)
{
  expect_second_order_with_exact_torque("rotating-frame");
}

TEST(Couette, outer_wall_turning_converges_at_second_order_both_methods)
{
  // The other way round: the rotor is the outer half, next to the turning
  // outer wall.
  expect_second_order_with_exact_torque("sliding-wall", true, 2);
  expect_second_order_with_exact_torque("rotor-stator", true, 2);
}

TEST(Couette, counter_rotating_walls_converge_at_second_order_with_exact_torque)
{
  // Both walls sliding (Flow/Wall angular velocities), in opposite
  // directions: the exact A r + B/r and torque 4πμB take both ω's.
  std::vector<FlowSummary> runs;
  for (unsigned int level = 0; level < 2; ++level)
    {
      FlowParameters p = couette("sliding-wall", 1.);
      p.boundaries     = {{BoundaryIds::outer_wall, FlowBoundary::moving_wall},
                          {BoundaryIds::inner_wall, FlowBoundary::moving_wall}};
      p.wall_angular_velocities = {{BoundaryIds::outer_wall, -0.5}, {BoundaryIds::inner_wall, 1.}};
      IncompressibleFlowProblem<2> problem(annulus(level), p, MPI_COMM_WORLD);
      runs.push_back(problem.run());
    }
  std::cout << "counter-rotating walls (inner 1 rad/s, outer -0.5 rad/s), sliding wall, CFL 1:\n"
            << "  cells  u_theta L2 error  order  torque error inner  outer\n";
  for (unsigned int k = 0; k < runs.size(); ++k)
    std::cout << std::setw(7) << runs[k].n_cells << std::setw(18) << std::setprecision(4)
              << runs[k].u_theta_error << std::setw(7) << std::setprecision(3)
              << (k > 0 ? std::log2(runs[k - 1].u_theta_error / runs[k].u_theta_error) : 0.)
              << std::setw(19) << torque_error(runs[k], BoundaryIds::inner_wall) << std::setw(10)
              << torque_error(runs[k], BoundaryIds::outer_wall) << '\n';
  EXPECT_GE(std::log2(runs[0].u_theta_error / runs[1].u_theta_error), 1.8);
  EXPECT_LE(torque_error(runs[1], BoundaryIds::inner_wall), 0.01);
  EXPECT_LE(torque_error(runs[1], BoundaryIds::outer_wall), 0.01);
  EXPECT_LE(runs[1].max_divergence, 1e-12);
}

TEST(Couette, rotor_stator_error_does_not_depend_on_the_interface_radius)
{
  // The same radial spacing (16 cells over the gap at this level), the
  // interface at three radii.
  std::vector<double> errors;
  for (const auto &[radius, n_rotor, n_stator] :
       {std::make_tuple(0.0625, 2u, 6u), std::make_tuple(0.075, 4u, 4u),
        std::make_tuple(0.0875, 6u, 2u)})
    {
      MeshParameters m      = annulus(1);
      m.interface_radius    = radius;
      m.rotor_radial_cells  = n_rotor;
      m.stator_radial_cells = n_stator;
      IncompressibleFlowProblem<2> problem(m, couette("rotor-stator", 1.), MPI_COMM_WORLD);
      errors.push_back(problem.run().u_theta_error);
      std::cout << "interface at r = " << radius << " m: u_theta L2 error " << errors.back() << "\n";
    }
  for (const double e : errors)
    EXPECT_NEAR(e / errors[1], 1., 0.1);
}

TEST(SpinUp, rotor_stator_matches_sliding_wall_within_one_percent)
{
  // Fluid at rest in a drum R = 0.12 m whose wall starts turning at 1 rad/s;
  // profiles at 0.1, 0.3 and 1 viscous time R²ρ/μ = 17.28 s.
  MeshParameters m;
  m.core_square_cells  = 24;
  m.core_ring_cells    = 4;
  m.rotor_cells_around = 128;
  m.rotor_radial_cells = 3;
  std::vector<FlowSummary> runs;
  for (const std::string method : {"rotor-stator", "sliding-wall"})
    {
      FlowParameters p = couette(method, 1.);
      p.exact_solution = "none";
      p.end_time       = 17.28;
      p.profile_times  = {1.728, 5.184, 17.28};
      p.profile_bins   = 24;
      p.boundaries     = {{BoundaryIds::outer_wall, method == "sliding-wall" ?
                                                      FlowBoundary::moving_wall :
                                                      FlowBoundary::wall}};
      IncompressibleFlowProblem<2> problem(m, p, MPI_COMM_WORLD);
      runs.push_back(problem.run());
    }
  ASSERT_EQ(runs[0].profiles.size(), 3u);
  ASSERT_EQ(runs[1].profiles.size(), 3u);
  const double omega_R = 0.12;
  for (unsigned int k = 0; k < 3; ++k)
    {
      double worst = 0, largest = 0;
      for (unsigned int b = 0; b < runs[0].profiles[k].second.size(); ++b)
        {
          worst = std::max(worst, std::abs(runs[0].profiles[k].second[b] -
                                           runs[1].profiles[k].second[b]));
          largest = std::max(largest, std::abs(runs[1].profiles[k].second[b]));
        }
      std::cout << "t = " << runs[0].profiles[k].first << " s: largest u_theta difference "
                << worst / omega_R << " of omega R (largest u_theta " << largest / omega_R
                << " of omega R)" << std::endl;
      EXPECT_DOUBLE_EQ(runs[0].profiles[k].first, runs[1].profiles[k].first);
      EXPECT_LE(worst, 0.01 * omega_R);
      EXPECT_GT(largest, 0.5 * omega_R); // the wall region has spun up
    }
}

TEST(Couette, extruded_with_symmetry_planes_equals_the_2d_flow)
{
  // The 2D case extruded over 2 cells in z with symmetry planes at both
  // ends: the 3D solver must reproduce the 2D error and torque.
  const FlowParameters         p2 = couette("sliding-wall", 1.);
  IncompressibleFlowProblem<2> problem2(annulus(0), p2, MPI_COMM_WORLD);
  const FlowSummary            s2 = problem2.run();
  MeshParameters               m  = annulus(0);
  m.height                        = 0.01;
  m.stator_axial_cells            = 2;
  m.rotor_axial_cells             = 2;
  FlowParameters p3               = p2;
  p3.boundaries[BoundaryIds::bottom] = FlowBoundary::symmetry;
  p3.boundaries[BoundaryIds::top]    = FlowBoundary::symmetry;
  IncompressibleFlowProblem<3> problem3(m, p3, MPI_COMM_WORLD);
  const FlowSummary            s3 = problem3.run();
  std::cout << "u_theta error 2D " << s2.u_theta_error << ", 3D " << s3.u_theta_error
            << "; inner torque error 2D " << torque_error(s2, BoundaryIds::inner_wall) << ", 3D "
            << torque_error(s3, BoundaryIds::inner_wall) << std::endl;
  EXPECT_NEAR(s3.u_theta_error / s2.u_theta_error, 1., 0.01);
  EXPECT_NEAR(torque_error(s3, BoundaryIds::inner_wall), torque_error(s2, BoundaryIds::inner_wall),
              1e-3);
  EXPECT_LE(s3.max_divergence, 1e-12);
}

TEST(Couette, outlet_as_outer_boundary_gives_the_zero_gradient_solution)
{
  // Inner wall turning, the outer boundary an outlet (p = 0, zero normal
  // gradient of the velocity): u_θ = A r + B/r with u_θ'(R2) = 0.
  std::vector<FlowSummary> runs;
  for (unsigned int level = 0; level < 2; ++level)
    {
      FlowParameters p = couette("rotor-stator", 1.);
      p.boundaries[BoundaryIds::outer_wall] = FlowBoundary::outlet;
      IncompressibleFlowProblem<2> problem(annulus(level), p, MPI_COMM_WORLD);
      runs.push_back(problem.run());
      std::cout << "outlet, " << runs.back().n_cells << " cells: u_theta error "
                << runs.back().u_theta_error << ", inner torque error "
                << torque_error(runs.back(), BoundaryIds::inner_wall) << std::endl;
    }
  EXPECT_GE(std::log2(runs[0].u_theta_error / runs[1].u_theta_error), 1.8);
  EXPECT_LE(torque_error(runs[1], BoundaryIds::inner_wall), 0.01);
}

TEST(Couette, a_diverging_run_stops_with_where_and_when_and_keeps_its_last_good_output)
{
  // A run whose gas speed passes the divergence bound must stop, naming the
  // field, step, time and cell, and leave the output as of its last good
  // step. The inner wall's angular velocity ramps up, ω = t rad/s, so the
  // largest wall speed of the run is ω(5 s) R2 = 0.5 m/s; the bound is 0.2
  // of it, 0.1 m/s, which the fluid next to the inner wall (about 0.046 ω
  // m/s) passes near t = 2.2 s.
  FlowParameters p         = couette("sliding-wall", 1.);
  p.rotor_omega            = "t";
  p.exact_solution         = "none";
  p.end_time               = 5;
  p.write_vtu              = true;
  p.output_interval        = 0.25;
  p.output_directory       = "output-couette-diverging";
  p.diverging_speed_factor = 0.2;
  IncompressibleFlowProblem<2> problem(annulus(0), p, MPI_COMM_WORLD);
  std::string message;
  try
    {
      problem.run();
    }
  catch (const std::exception &e)
    {
      message = e.what();
    }
  message = std::regex_replace(message, std::regex("\\s+"), " "); // unwrap the lines
  const std::regex head("the velocity diverges at step ([0-9]+), t = ([0-9.e+-]+) s, in the cell "
                        "at \\(([-0-9.e+]+) ([-0-9.e+]+)\\) m of the (rotor|stator) \\(\\|U\\| = ([0-9.e+-]+) "
                        "m/s\\); the last good output is in output-couette-diverging");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(message, m, head)) << message;
  std::cout << m[0] << std::endl;
  const double t_fail = std::stod(m[2]);
  const double r      = std::hypot(std::stod(m[3]), std::stod(m[4]));
  EXPECT_GT(std::stod(m[6]), 0.1);
  EXPECT_LT(std::stod(m[6]), 0.11); // passed within the step
  EXPECT_GT(r, 0.05);               // the fastest fluid is next to the turning wall
  EXPECT_LT(r, 0.0563);
  EXPECT_GT(t_fail, 1.5);
  EXPECT_LT(t_fail, 3.);

  // The PVD lists only outputs from before the failing step, each present.
  std::ifstream      pvd("output-couette-diverging/solution.pvd");
  ASSERT_TRUE(pvd.good());
  const std::string  text((std::istreambuf_iterator<char>(pvd)), std::istreambuf_iterator<char>());
  const std::regex   entry("timestep=\"([0-9.e+-]+)\"[^>]*file=\"([^\"]+)\"");
  unsigned int       n_entries = 0;
  double             last      = -1;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), entry); it != std::sregex_iterator();
       ++it)
    {
      ++n_entries;
      last = std::max(last, std::stod((*it)[1]));
      EXPECT_TRUE(std::ifstream("output-couette-diverging/" + (*it)[2].str()).good())
        << (*it)[2].str();
    }
  EXPECT_GE(n_entries, 3u);
  EXPECT_LT(last, t_fail);
  EXPECT_GT(last, t_fail - 0.25 - 1e-9); // the last output due before the failure

  // The monitor's last row is the last good step.
  std::ifstream monitor("output-couette-diverging/monitor.csv");
  ASSERT_TRUE(monitor.good());
  std::string line, last_line;
  while (std::getline(monitor, line))
    if (!line.empty())
      last_line = line;
  const double t_last = std::stod(last_line.substr(last_line.find(',') + 1));
  EXPECT_LT(t_last, t_fail);
  EXPECT_EQ(std::stoul(last_line.substr(0, last_line.find(','))) + 1, std::stoul(m[1]));

  // The checkpoint is the last good output's: the message names it, and a
  // run restarted from it with a bound that the flow does not reach goes on
  // to its end (the user's remedy: change a parameter and restart).
  std::smatch c;
  ASSERT_TRUE(std::regex_search(message, c,
                                std::regex(", and its checkpoint of step ([0-9]+) \\(t = "
                                           "([0-9.e+-]+) s\\) for gyre --restart")))
    << message;
  EXPECT_NEAR(std::stod(c[2]), last, 1e-6 * last);
  FlowParameters q         = p;
  q.restart                = true;
  q.diverging_speed_factor = 1000;
  q.end_time               = 3;
  IncompressibleFlowProblem<2> again(annulus(0), q, MPI_COMM_WORLD);
  const FlowSummary            s = again.run();
  EXPECT_NEAR(s.time, 3., 1e-9);
  EXPECT_GT(s.n_steps, std::stoul(c[1]));
}

TEST(Couette, a_wall_speeding_up_is_not_outrun_by_the_time_step)
{
  // Sliding wall, inner wall at ω = 5t rad/s from rest. The CFL bound must
  // hold with the wall's speed at the end of each step, not at its start
  // (where it is 0 in the first step, which would then span the run). The
  // cells next to the inner wall are trapezoids between r = R1 and
  // r1 = R1 + (R_j − R1)/4 over 2π/64: the sliding rate ω r_f |S|/V has
  // r_f = R1 cos(π/64) (the face centroid) and V/|S| = (1 + r1/R1)/2 ·
  // (r1 − R1) cos(π/64).
  FlowParameters p   = couette("sliding-wall", 1.);
  p.rotor_omega      = "5 * t";
  p.exact_solution   = "none";
  p.end_time         = 1;
  p.output_directory = "output-couette-ramp";
  IncompressibleFlowProblem<2> problem(annulus(0), p, MPI_COMM_WORLD);
  problem.run();
  std::ifstream monitor("output-couette-ramp/monitor.csv");
  ASSERT_TRUE(monitor.good());
  std::string line;
  std::getline(monitor, line); // header
  double       worst = 0, first_dt = 0;
  unsigned int steps = 0;
  while (std::getline(monitor, line))
    {
      std::stringstream row(line);
      std::string       cell;
      std::vector<double> v;
      while (std::getline(row, cell, ','))
        v.push_back(std::stod(cell));
      const double t = v[1], dt = v[2];
      if (steps++ == 0)
        first_dt = dt;
      const double c = std::cos(M_PI / 64), r1 = 0.05 + 0.025 / 4;
      worst = std::max(worst, dt * 5 * t * 0.05 * c / (0.5 * (1 + r1 / 0.05) * (r1 - 0.05) * c));
    }
  std::cout << steps << " steps; first step " << first_dt
            << " s; largest dt omega(t + dt) r_f |S| / V " << worst << std::endl;
  EXPECT_LE(worst, 1.0 + 1e-6);
  EXPECT_GT(worst, 0.5); // the sliding wall, not something else, binds
  EXPECT_GT(steps, 10u);
}

TEST(Couette, steady_state_does_not_depend_on_the_time_step)
{
  // The air variant (μ = 1.85e-5 Pa s, Re = 162), 448 cells, run to a
  // steady state at CFL 1 and 0.5. With Flow/Momentum interpolation =
  // steady the u_θ error is the same at both steps; with time-step, whose
  // face-flux coefficient is Δt/(a0 ρ), it is not (the check that this
  // test sees the difference).
  auto error_at = [](const double cfl, const std::string &interpolation) {
    FlowParameters p         = couette("sliding-wall", cfl);
    p.viscosity              = 1.85e-5;
    p.end_time               = 300;
    p.momentum_interpolation = interpolation;
    IncompressibleFlowProblem<2> problem(annulus(0), p, MPI_COMM_WORLD);
    return problem.run().u_theta_error;
  };
  const double steady_1 = error_at(1., "steady"), steady_05 = error_at(0.5, "steady");
  const double step_1 = error_at(1., "time-step"), step_05 = error_at(0.5, "time-step");
  std::cout << "u_theta L2 error at CFL 1 / 0.5: steady " << steady_1 << " / " << steady_05
            << ", time-step " << step_1 << " / " << step_05 << "\n";
  EXPECT_NEAR(steady_05 / steady_1, 1., 0.005);
  EXPECT_GT(std::abs(step_05 / step_1 - 1.), 0.05);
}
