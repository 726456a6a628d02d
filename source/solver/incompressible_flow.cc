#include <gyre/solver/incompressible_flow.h>

#include <string>
#include <utility>
#include <algorithm>
#include <vector>

namespace gyre
{
  namespace
  {
    /// The gas alone: no particle equations; BDF2 along each cell's path,
    /// which a rotor needs (a flow steady in the fixed frame turns in a
    /// rotor cell, and backward Euler would leave an O(ω Δt) error in its
    /// steady state).
    TwoFluidParameters
    gas_alone(const FlowParameters &p, const GasAloneSettings &s)
    {
      TwoFluidParameters t;
      t.gas                  = p;
      t.with_particles       = false;
      t.bdf2                 = s.bdf2;
      t.preconditioner_reuse = s.preconditioner_reuse;
      t.momentum_ilu_fill    = s.momentum_ilu_fill;
      return t;
    }
  } // namespace

  void
  GasAloneSettings::parse(ParameterHandler &prm)
  {
    prm.enter_subsection("Two-fluid");
    preconditioner_reuse = prm.get_integer("Preconditioner reuse");
    momentum_ilu_fill    = prm.get_integer("Momentum ILU fill");
    bdf2                 = prm.get("Momentum time scheme") == "bdf2";
    const std::vector<double> g =
      Utilities::string_to_double(Utilities::split_string_list(prm.get("Gravity")));
    const bool no_gravity = std::all_of(g.begin(), g.end(), [](double x) { return x == 0; });
    // The particles' options, each at its default (as TwoFluidParameters
    // declares it) or refused.
    ParameterHandler defaults;
    TwoFluidParameters::declare(defaults);
    defaults.enter_subsection("Two-fluid");
    const char *particle_options[] = {"Particle pressure force",    "Packed bed prediction",
                                      "Volume fraction reconstruction",
                                      "Volume fraction time scheme", "Particle face coefficient",
                                      "Particle prediction sweeps", "Cell velocity", "Face velocity",
                                      "Manufactured solution"};
    std::string not_applying;
    for (const char *name : particle_options)
      if (not_applying.empty() && prm.get(name) != defaults.get(name))
        not_applying = name;
    prm.leave_subsection();
    AssertThrow(no_gravity,
                ExcMessage("Two-fluid/Gravity does not apply to Case = incompressible-flow: one "
                           "phase of constant density, on which gravity only adds a hydrostatic "
                           "pressure; set it to 0, 0, 0 or use Case = two-fluid"));
    AssertThrow(not_applying.empty(),
                ExcMessage("Two-fluid/" + not_applying +
                           " does not apply to Case = incompressible-flow, which has no "
                           "particles"));
  }

  template <int dim>
  IncompressibleFlowProblem<dim>::IncompressibleFlowProblem(const MeshParameters   &mp,
                                                            const FlowParameters   &p,
                                                            const MPI_Comm          comm,
                                                            const GasAloneSettings &s)
    : problem(mp, gas_alone(p, s), comm)
  {}

  template <int dim>
  FlowSummary
  IncompressibleFlowProblem<dim>::run(const ParameterHandler *echo)
  {
    problem.run(echo);
    return problem.flow_summary();
  }

  template class IncompressibleFlowProblem<2>;
  template class IncompressibleFlowProblem<3>;
} // namespace gyre
