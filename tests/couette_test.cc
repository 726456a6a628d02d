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

TEST(Couette, sliding_wall_converges_at_second_order_with_exact_torque)
{
  std::vector<FlowSummary> runs;
  for (unsigned int level = 0; level < 3; ++level)
    {
      IncompressibleFlowProblem<2> problem(annulus(level), couette("sliding-wall", 1.), MPI_COMM_WORLD);
      runs.push_back(problem.run());
    }
  std::cout << "\n  cells  steps  u_theta L2 error  order  torque error inner  outer\n";
  for (unsigned int k = 0; k < runs.size(); ++k)
    {
      std::cout << std::setw(7) << runs[k].n_cells << std::setw(7) << runs[k].n_steps
                << std::setw(18) << std::setprecision(4) << runs[k].u_theta_error << std::setw(7);
      if (k > 0)
        std::cout << std::setprecision(3) << std::log2(runs[k - 1].u_theta_error / runs[k].u_theta_error);
      else
        std::cout << "-";
      std::cout << std::setw(20) << std::setprecision(3) << torque_error(runs[k], BoundaryIds::inner_wall)
                << std::setw(10) << torque_error(runs[k], BoundaryIds::outer_wall) << "\n";
    }
  for (unsigned int k = 1; k < runs.size(); ++k)
    EXPECT_GE(std::log2(runs[k - 1].u_theta_error / runs[k].u_theta_error), 1.8);
  EXPECT_LE(torque_error(runs.back(), BoundaryIds::inner_wall), 0.01);
  EXPECT_LE(torque_error(runs.back(), BoundaryIds::outer_wall), 0.01);
  for (const auto &s : runs)
    EXPECT_LE(s.max_divergence, 1e-12);
}

TEST(Couette, rotor_stator_is_divergence_free_and_matches_the_exact_torque_at_small_steps)
{
  // The rotor (inner half of the gap) turns with the inner wall. At CFL 1/8
  // the coupling through the moving interface reproduces the exact torque
  // on both walls; every cell, those next to mortar faces included, is
  // divergence-free to the pressure tolerance and the interface passes no
  // net volume.
  IncompressibleFlowProblem<2> problem(annulus(0), couette("rotor-stator", 0.125), MPI_COMM_WORLD);
  const FlowSummary            s = problem.run();
  std::cout << "rotor/stator, 448 cells, CFL 1/8: u_theta error " << s.u_theta_error
            << ", torque errors " << torque_error(s, BoundaryIds::inner_wall) << " (inner) "
            << torque_error(s, BoundaryIds::outer_wall) << " (outer), divergence "
            << s.max_divergence << ", net interface flux " << s.interface_net_flux << std::endl;
  EXPECT_LE(torque_error(s, BoundaryIds::inner_wall), 0.01);
  EXPECT_LE(torque_error(s, BoundaryIds::outer_wall), 0.01);
  EXPECT_LE(s.u_theta_error, 0.005);
  EXPECT_LE(s.max_divergence, 1e-12);
  EXPECT_LE(s.interface_net_flux, 1e-11);
}
