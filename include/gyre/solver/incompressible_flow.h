/**
 * @file
 * Pressure-based incompressible flow on the composite mesh: the gas of the
 * two-fluid solver (TwoFluidProblem) alone, at volume fraction 1 — one code
 * for one phase and for two. Its fractional step (design §3): rotation of
 * the rotor and rebuild of the interface, implicit momentum prediction with
 * the forces of t_n, pressure equation from volumetric continuity of the
 * mesh-relative fluxes, flux and velocity correction.
 */
#ifndef gyre_solver_incompressible_flow_h
#define gyre_solver_incompressible_flow_h

#include <gyre/solver/flow_parameters.h>
#include <gyre/solver/two_fluid.h>

namespace gyre
{
  /**
   * What of subsection Two-fluid applies to one phase alone: the
   * preconditioner reuse, the momentum ILU fill and the momentum time
   * scheme are read; Gravity and Particle pressure force do not apply (one
   * phase of constant density: gravity would only add a hydrostatic
   * pressure) and are refused unless left at their defaults.
   */
  struct GasAloneSettings
  {
    unsigned int preconditioner_reuse = 10;
    unsigned int momentum_ilu_fill    = 1;
    bool         bdf2                 = true;

    void
    parse(ParameterHandler &prm);
  };

  template <int dim>
  class IncompressibleFlowProblem
  {
  public:
    IncompressibleFlowProblem(const MeshParameters   &mesh_parameters,
                              const FlowParameters   &parameters,
                              const MPI_Comm          comm,
                              const GasAloneSettings &settings = {});

    FlowSummary
    run(const ParameterHandler *echo = nullptr);

  private:
    TwoFluidProblem<dim> problem;
  };
} // namespace gyre

#endif
