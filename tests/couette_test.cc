// Circular Couette flow between r = 0.05 and 0.1 m, inner wall at 1 rad/s,
// μ = 1e-3 Pa s, ρ = 1.2 kg/m³, run to steady state (5 viscous times).
#include <gtest/gtest.h>

#include <gyre/solver/incompressible_flow.h>

#include <cmath>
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
    p.method             = method;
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
