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
  annulus(const unsigned int refinements)
  {
    MeshParameters m;
    m.type                = "annulus";
    m.inner_radius        = 0.05;
    m.outer_radius        = 0.1;
    m.interface_radius    = 0.075;
    m.rotor_outside       = false;
    m.rotor_cells_around  = 64;
    m.rotor_radial_cells  = 4;
    m.stator_cells_around = 48;
    m.stator_radial_cells = 4;
    m.refinements         = refinements;
    return m;
  }

  FlowParameters
  couette(const std::string &method, const double cfl)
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
    p.boundaries         = {{BoundaryIds::outer_wall, FlowBoundary::wall},
                            {BoundaryIds::inner_wall,
                             method == "sliding-wall" ? FlowBoundary::moving_wall :
                                                        FlowBoundary::wall}};
    return p;
  }

  double
  torque_error(const FlowSummary &s, const types::boundary_id id)
  {
    return std::abs(std::abs(s.torque.at(id)) - s.exact_torque) / s.exact_torque;
  }
} // namespace

void
expect_second_order_with_exact_torque(const std::string &method)
{
  std::vector<FlowSummary> runs;
  for (unsigned int level = 0; level < 3; ++level)
    {
      IncompressibleFlowProblem<2> problem(annulus(level), couette(method, 1.), MPI_COMM_WORLD);
      runs.push_back(problem.run());
    }
  std::cout << "\n" << method << ", CFL 1:\n"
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
