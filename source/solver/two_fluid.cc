// TwoFluidProblem (include/gyre/solver/two_fluid.h), one file per concern:
//   two_fluid.cc             parameters, construction, setup, the closures
//   two_fluid_run.cc         the time loop and its stages, the time step, stopping a run
//   two_fluid_predict.cc     each phase's momentum prediction
//   two_fluid_pressure.cc    the drag's partial elimination, face fluxes, pressure
//   two_fluid_alpha.cc       the α_p transport
//   two_fluid_correction.cc  the cell velocities from the face fluxes
//   two_fluid_output.cc      the monitor and checks after a step, flow measures,
//                            profiles, VTU output
//   two_fluid_checkpoint.cc  checkpoints and restarts
//   two_fluid_manufactured.cc  a manufactured solution's start, sources, errors
//
// Instantiation: `template class TwoFluidProblem<dim>;` stands here alone,
// once in the program for each dimension. An explicit instantiation of a
// class instantiates only the members defined in its own file, so each of
// the other files ends with explicit instantiations of the member functions
// it defines, for dim = 2 and 3: every member is explicitly instantiated once.
// A member defined in another file needs its two lines there (without them
// the link fails with an undefined reference).

#include <deal.II/base/utilities.h>

#include <gyre/mesh/composite_mesh.h>
#include <gyre/solver/two_fluid.h>
#include <gyre/solver/two_fluid_internal.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

namespace gyre
{
  using two_fluid_internal::two_point;

  namespace
  {
    /// The particles' pressure–velocity coupling (entries of subsection
    /// Two-fluid).
    void
    declare_particle_scheme(ParameterHandler &prm)
    {
      prm.declare_entry("Particle face coefficient", "without-convection",
                        Patterns::Selection("without-convection|whole-diagonal|time-and-drag"),
                        "The particles' a_p, whose inverse carries the forces of the faces "
                        "(gas pressure, gravity, particle pressure) into their fluxes; with "
                        "Packed bed prediction = with-forces, packed cells take a0 ρ_p "
                        "α_p/Δt + K whatever this says (its mobility blended by their "
                        "weight). without-convection: the diagonal of "
                        "their momentum matrix per volume without its convection; its "
                        "viscous part makes a face force act (a_t + K)/a_p times as strongly "
                        "as a cell force, a factor that falls as the mesh is refined, so that "
                        "the manufactured solution's errors grow under refinement "
                        "(doc/verification/v5-mms.md). time-and-drag: a0 ρ_p α_p/Δt + K "
                        "everywhere, as the gas's (nearly empty cells, α_p < 1e-3, keep "
                        "their whole diagonal): consistent, but a sharp bed surface at its "
                        "start (the drum with gravity) ran away in 18 steps, its hot surface "
                        "cells' explicit ∇q2p force meeting a large mobility; the manufactured "
                        "solution's option. whole-diagonal (older): with the convection too; "
                        "in a rigid rotation of beads as dense as the gas the particles then "
                        "drift outwards at 1-2e-3 of the wall speed "
                        "(doc/verification/v4-two-fluid.md).");
      prm.declare_entry("Particle prediction sweeps", "2", Patterns::Integer(1, 5),
                        "How many times each step solves the particles' momentum "
                        "prediction. The first sweep takes the explicit parts of the "
                        "particles' stress (transpose, bulk and non-orthogonal parts) and the "
                        "SOLU correction from U^n extrapolated to the new time; each further "
                        "sweep takes them from the sweep before. Where packed cells take "
                        "time and drag alone as their face coefficient (Packed bed prediction "
                        "= with-forces), one sweep is unstable on a skewed mesh: the "
                        "17-degree box at rest ran away to 0.43 m/s (two: 8e-16 m/s), and the "
                        "settling drum's freeboard heated to q2p 0.094 m²/s² (two: 0.047). "
                        "Two cost the drum a fifth more time: 214 / 181 s to 100 s against 176 / "
                        "145 s (rotor/stator / sliding wall, side by side).");
      prm.declare_entry("Cell velocity", "face-fit",
                        Patterns::Selection("face-fit|prediction-plus-fit"),
                        "The cell velocities after the pressure step, with particles. "
                        "face-fit: each phase's U_k is the vector that best fits its face "
                        "fluxes, so that faces at rest give cells at rest; the round trip "
                        "cell-face-cell smooths U by O(h²) every step, so that the "
                        "manufactured solution's error grows as Δt falls (∝ h²/Δt) "
                        "(doc/verification/v5-mms.md). prediction-plus-fit: U_k = Ū_k plus "
                        "the fit of φ_k − Ū_k,f·S (with the packed cells' forces in the "
                        "prediction, the particles' Ū_p with its response to them), as the "
                        "gas alone has it: second order in the manufactured solution, but it "
                        "keeps what the faces do not see, and settled beds keep moving (with "
                        "the time-and-drag coefficient the V4 box's bed at 7e-3 m/s at 10 s "
                        "and the closed drum's at 1.4e-2 m/s at 30 s, against 6e-4 and 4e-3 "
                        "with face-fit): the manufactured solution's option, not the "
                        "default.");
      prm.declare_entry("Face velocity", "distance-weighted",
                        Patterns::Selection("distance-weighted|gradient-corrected"),
                        "How the pressure step carries both phases' force-free velocity Ū_k "
                        "to a face, and how the cell velocities are fitted to the face "
                        "fluxes, with particles. distance-weighted: the two cells' values "
                        "weighted by distances, a constant fitted per cell. "
                        "gradient-corrected: plus the cells' mean least-squares gradient "
                        "times the face centroid's offset from the centroids' line, and the "
                        "fit takes each face's flux less that gradient's part between cell "
                        "and face centroids, both exact for a linear field on a skewed cell. "
                        "Use it with Flow/Rotation method = rotating-frame on an O-grid: "
                        "interpolated by distances, a rigid rotation through the mesh has "
                        "fluxes wrong by O(ωh) and a divergence wrong by O(ω), which no "
                        "refinement removes (a suspension at rest, computed in the drum's "
                        "frame: the largest |α_p − 0.44| after 1 s is 0.024 on 5120 cells and "
                        "0.027 on 20480, against 0.0033 and 0.0015). Not the default: on a "
                        "coarse polar ring with strong shear its sagitta correction drives the "
                        "flow (the granular shear annulus at 0.017 m/s; doc/validation/"
                        "drum.md).");
    }
  } // namespace

  void
  TwoFluidParameters::declare(ParameterHandler &prm)
  {
    prm.enter_subsection("Two-fluid");
    prm.declare_entry("Gravity", "0, 0, 0", Patterns::List(Patterns::Double(), 3, 3),
                      "g [m/s²] as x, y, z (in 2D the z component is ignored). The gas "
                      "is described by subsection Flow (density, viscosity, boundary "
                      "types, rotation method), the particles by subsection Particles.");
    prm.declare_entry("Initial pressure", "hydrostatic", Patterns::Selection("hydrostatic|zero"),
                      "The gas pressure at t = 0. hydrostatic: the gas's own, ρ_g g·x, so "
                      "that a mixture at rest whose forces balance (a packed bed, or a "
                      "neutrally buoyant suspension) starts in balance. zero: p = 0, and "
                      "the first step finds the pressure; its explicit terms then see "
                      "none, and under gravity on the settling drum's O-grid the first "
                      "step gave a fluid at rest 0.023 m/s.");
    prm.declare_entry("Initial rotation", "0", Patterns::Double(),
                      "ω₀ [rad/s]: both phases start in rigid rotation about the axis, "
                      "U = ω₀ e × (x − o) in the absolute frame (with Flow/Rotation method = "
                      "rotating-frame, (ω₀ − ω(0)) e × (x − o) relative to the frame), with "
                      "their face fluxes, and with Initial pressure = hydrostatic the "
                      "gas's centrifugal pressure ρ_g ω₀² |x_⊥|²/2 added. 0: at rest in "
                      "the absolute frame, whatever the rotation method, so that the "
                      "three methods start from the same state.");
    prm.declare_entry("Momentum time scheme", "bdf2", Patterns::Selection("backward-euler|bdf2"),
                      "Time discretisation of both phases' momentum along each cell's "
                      "path: bdf2 (second order, backward Euler on the first step; the "
                      "explicit terms extrapolated to the new time), or backward-euler. "
                      "The volume fraction has its own: Volume fraction time scheme.");
    prm.declare_entry("Momentum ILU fill", "1", Patterns::Integer(0, 5),
                      "Fill level of the ILU that preconditions each phase's momentum "
                      "(GMRES). Drum, first 30 s, sliding wall: 0 takes 18.4 GMRES "
                      "iterations per particle component and step and 24 s of momentum, "
                      "1 takes 12.6 and 19.5 s, 2 takes 10.3 and 18.6 s.");
    prm.declare_entry("Particle momentum preconditioner", "ilu", Patterns::Selection("ilu|amg"),
                      "What preconditions the particles' momentum solves (GMRES). ilu: "
                      "the ILU of Momentum ILU fill, kept over steps (Preconditioner reuse). "
                      "amg: an algebraic multigrid with an ILU smoother, built once per step "
                      "for all of the step's particle solves. A packed bed's frictional "
                      "viscosity makes those rows a diffusion, for which the ILU's "
                      "iterations grow with the mesh: on the 3D stirred bed of "
                      "prm/bench/cylinder-bed.prm, 223 GMRES iterations per component and "
                      "step with ilu against 16.5 with amg on 220 160 cells (momentum 34.3 "
                      "against 23.3 s over its first 4 steps), the same time on 27 264 cells; "
                      "on the 2D drum, see doc/performance.md.");
    prm.declare_entry("Particle pressure force", "whole",
                      Patterns::Selection("alpha-part|whole"),
                      "What the particle-pressure force of each face carries. whole: "
                      "the whole difference of Π = P_p(α_p, q2p) + p_c(α_p), its q2p "
                      "part (∂P_p/∂q2p) ∇q2p included (design §3, the paper's "
                      "Appendix A), the α_p equation solved by Newton iterations. "
                      "alpha-part: ∂Π/∂α_p Δα_p alone, which loses the q2p part on "
                      "orthogonal faces: the heated shear layer at a wall no longer "
                      "pushes beads away from itself. It is kept to compare with "
                      "(doc/validation/drum.md); its V4 bed settles closer to its "
                      "balance (doc/verification/v4-two-fluid.md), but it is not the "
                      "model's equation.");
    prm.declare_entry("Packed bed prediction", "with-forces",
                      Patterns::Selection("force-free|with-forces"),
                      "Whether packed cells carry the particles' forces (gravity, the gas "
                      "pressure and Π, as their interior faces carry them, fitted to the "
                      "cell) in the particles' momentum prediction, as the gas does; the "
                      "faces then carry only the forces' change in the step, and a packed "
                      "cell's face coefficient is its time and drag parts, a0 ρ_p α_p/Δt + "
                      "K (the prediction's response to a smooth force). A cell takes the "
                      "least of its own and its neighbours' weight, which rises from 0 at "
                      "α_p = 0 to 1 at α_min + 0.05; the face coefficient's mobility 1/a_p "
                      "is blended with it. with-forces (needs Particle pressure force = "
                      "whole): the drum's packed ring comes to 0.5411 at the wall at 100 s "
                      "against its static balance's 0.5433, its surface at 0.422 R against "
                      "0.42 R (doc/validation/drum.md). force-free: the forces reach the "
                      "particles through the face fluxes alone, and with the "
                      "without-convection coefficient the ring stays at 0.580.");
    prm.declare_entry("Volume fraction reconstruction", "solu-limited",
                      Patterns::Selection("first-order|solu|solu-limited"),
                      "The face value of α_p that carries the particles' volume flux in "
                      "the α_p equation: the upwind cell's α^n+1 plus, explicit, the "
                      "SOLU extrapolation of α^n from that cell to the face, ∇α_p·(x_f − "
                      "x_c) with the least-squares gradient (solu), limited by "
                      "Barth–Jespersen to the neighbours' range (solu-limited), the part that would take more out "
                      "of a cell than it holds scaled down so that α_p stays non-negative; "
                      "faces next to a cell below α_p = 1e-3 stay upwind. first-order: "
                      "the upwind cell's value alone, first order in space. A face whose "
                      "flux is nil carries no mass either way.");
    prm.declare_entry("Volume fraction time scheme", "bdf2",
                      Patterns::Selection("backward-euler|bdf2"),
                      "Time discretisation of the α_p equation along each cell's path: "
                      "bdf2 (second order; a step where BDF2's negative weight of "
                      "α^n−1 would leave a cell's right-hand side negative, a cell "
                      "emptying by more than a factor 4 in one step, is taken with "
                      "backward Euler everywhere, and counted in the run's summary), or "
                      "backward-euler (first order: its numerical diffusion U² Δt/2 is "
                      "as large as first-order upwinding's at CFL 1).");
    declare_particle_scheme(prm);
    prm.declare_entry("Diverging speed factor", "50", Patterns::Double(0),
                      "A two-fluid run stops as diverging, saying which field, where "
                      "and when, as soon as a speed of either phase or √q2p exceeds this "
                      "many times the run's speed scale max(ω R, √(|g| L)) (R the outer "
                      "radius, L the size of the domain). The settling drum's beads fall "
                      "at up to 1.4 m/s against a scale of 1.5 m/s; a runaway of q2p in "
                      "nearly empty cells reached 137 m/s and more.");
    prm.declare_entry("Manufactured solution", "none",
                      Patterns::Selection("none|steady|unsteady"),
                      "Verification only: the run starts from smooth fields of α_p (0.06 "
                      "to 0.60), both velocities, p and q2p chosen in advance, and every "
                      "equation carries the source that makes them its exact solution "
                      "(computed from the continuous equations with the solver's own "
                      "closures, by automatic differentiation); at the end the run "
                      "reports each field's L1 and L2 error, and gyre --convergence N "
                      "tabulates them with their orders. steady: the fields do not "
                      "change; unsteady: they oscillate at 2 rad/s. The walls must be at "
                      "rest (Mesh/Type = box, or drum with its outer wall a moving-wall "
                      "of angular velocity 0 when the rotor turns); "
                      "doc/verification/v5-mms.md.");
    prm.declare_entry("Preconditioner reuse", "10", Patterns::Integer(1),
                      "Steps over which one preconditioner of each system serves: the "
                      "algebraic multigrid of the pressure (CG), the ILUs of each "
                      "phase's momentum and of α_p (GMRES) and of q2p (BiCGStab). The "
                      "matrices change every step (α_p, Δt, and with rotor/stator the "
                      "mortar couplings), so an older preconditioner costs iterations, "
                      "never accuracy; each is rebuilt sooner when a solve takes more "
                      "than 1.5 times (+2) the iterations of the first solve after its "
                      "last build. "
                      "1: rebuild every step. (Drum, first 10 s, one core: 10 instead of 1 "
                      "takes rotor/stator from 20.4 to 15.4 s and the sliding wall from "
                      "17.7 to 11.5 s; the profiles agree to 6e-11.)");
    prm.leave_subsection();
  }

  void
  TwoFluidParameters::parse(ParameterHandler &prm)
  {
    gas.parse(prm);
    particles.parse(prm);
    prm.enter_subsection("Two-fluid");
    const auto g = Utilities::string_to_double(Utilities::split_string_list(prm.get("Gravity")));
    for (unsigned int d = 0; d < 3; ++d)
      gravity[d] = g[d];
    bdf2                    = prm.get("Momentum time scheme") == "bdf2";
    hydrostatic_start       = prm.get("Initial pressure") == "hydrostatic";
    initial_rotation        = prm.get_double("Initial rotation");
    preconditioner_reuse    = prm.get_integer("Preconditioner reuse");
    momentum_ilu_fill       = prm.get_integer("Momentum ILU fill");
    particle_momentum_amg   = prm.get("Particle momentum preconditioner") == "amg";
    whole_particle_pressure = prm.get("Particle pressure force") == "whole";
    packed_prediction_forces = prm.get("Packed bed prediction") == "with-forces";
    AssertThrow(!packed_prediction_forces || whole_particle_pressure,
                ExcMessage("Two-fluid/Packed bed prediction = with-forces needs Two-fluid/"
                           "Particle pressure force = whole: with the α_p part alone the "
                           "faces carry a force that is not the cells' (the V4 box's α_p solve "
                           "failed at 0.2 s)"));
    alpha_reconstruction    = prm.get("Volume fraction reconstruction");
    alpha_bdf2              = prm.get("Volume fraction time scheme") == "bdf2";
    cell_velocity_with_prediction = prm.get("Cell velocity") == "prediction-plus-fit";
    face_velocity_gradients       = prm.get("Face velocity") == "gradient-corrected";
    const std::string coefficient = prm.get("Particle face coefficient");
    particle_coefficient = coefficient == "time-and-drag"  ? ParticleCoefficient::time_and_drag :
                           coefficient == "whole-diagonal" ? ParticleCoefficient::whole_diagonal :
                                                             ParticleCoefficient::without_convection;
    particle_prediction_sweeps = prm.get_integer("Particle prediction sweeps");
    diverging_speed_factor  = prm.get_double("Diverging speed factor");
    manufactured            = prm.get("Manufactured solution");
    prm.leave_subsection();
    for (const auto &[id, type] : gas.boundaries)
      AssertThrow(type != FlowBoundary::outlet,
                  ExcMessage("boundary id " + std::to_string(id) +
                             ": the two-fluid solver has no outlet yet (walls, moving walls "
                             "and symmetry only)"));
  }

  template <int dim>
  TwoFluidProblem<dim>::TwoFluidProblem(const MeshParameters &mp, const TwoFluidParameters &p,
                                        const MPI_Comm comm)
      : mesh_parameters(mp), parameters(p), comm(comm),
        pcout(std::cout, Utilities::MPI::this_mpi_process(comm) == 0), mesh(comm),
        space(mesh, comm), operators(space), motion(p.gas.rotor_omega),
        walls(p.gas.boundaries, p.gas.wall_velocities, p.gas.wall_angular_velocities,
              p.gas.method == RotationMethod::rotor_stator, motion,
              mesh.axis,
              p.gas.method == RotationMethod::rotating_frame),
        drag(p.particles.make_drag()), g0(p.particles.make_radial_distribution()),
        friction(p.particles.make_friction()), temperature(space, p.particles, &operators),
        reconstruction(reconstruction_from_name(p.gas.reconstruction))
  {
    for (unsigned int d = 0; d < dim; ++d)
      gravity[d] = p.gravity[d];
    density        = {{p.gas.density, p.particles.density}};
    rotating_frame = p.gas.method == RotationMethod::rotating_frame;
    if (p.manufactured != "none")
      {
        AssertThrow(p.with_particles && !rotating_frame,
                    ExcMessage("Two-fluid/Manufactured solution needs the two-fluid case by "
                               "rotor-stator or sliding-wall"));
        ManufacturedModel model;
        model.density       = density;
        model.gas_viscosity = p.gas.viscosity;
        model.gravity       = p.gravity;
        model.particles     = p.particles;
        model.kind          = p.manufactured;
        manufactured = std::make_unique<ManufacturedSolution<dim>>(mp, model);
      }
  }

  template <int dim>
  FlowBoundary
  TwoFluidProblem<dim>::boundary_type(const types::boundary_id id) const
  {
    return walls.type(id);
  }

  template <int dim>
  double
  TwoFluidProblem<dim>::mesh_omega(const double t) const
  {
    return walls.mesh_omega(t);
  }

  template <int dim>
  double
  TwoFluidProblem<dim>::wall_omega(const FvFace<dim> &face, const double t) const
  {
    return walls.wall_omega(face, t);
  }

  template <int dim>
  void
  TwoFluidProblem<dim>::relative_fluxes(const unsigned int k, const double t, FaceFluxes &out) const
  {
    walls.relative_fluxes(space, flux[k], t, out);
  }

  template <int dim>
  void
  TwoFluidProblem<dim>::evaluate_closures()
  {
    if (!parameters.with_particles)
      return; // K, μ_p, Π stay 0
    const auto  &pp = parameters.particles;
    const double cap = pp.alpha_max * (1 - 1e-10);
    // S_p:S_p of U_p^n for the friction viscosity, S_p = ∇U + ∇Uᵀ −
    // (2/3)(∇·U) I, from the cells' least-squares gradients of U^n turned
    // with the rotor (as the explicit stress sees it: unturned, a rigidly
    // turning packed ring would show a spurious strain). Without it μ_f
    // (with 8 q2p/(3 d_p²) alone under its root) grows without bound as
    // the agitation decays: a sheared layer at α_p = 0.55 then needed
    // Δt ≤ 0.004 s, a third of its CFL step, and a packed bed could hold
    // any compaction; with it the frictional shear stress is at most
    // sin φ p_c (times √2 |S|/√(S:S)), the Coulomb bound.
    // The kinetic viscosity's anisotropy factor sees the same S_p:S_p.
    std::vector<double> strain(space.n_local(), 0.);
    if (parameters.particles.friction != "none" || parameters.particles.kinetic_anisotropy)
      {
        const auto                  u = turned_velocity(solid);
        std::vector<Tensor<2, dim>> grad(space.n_local());
        for (unsigned int e = 0; e < dim; ++e)
          {
            operators.compute_gradients(u[e], false);
            for (unsigned int i = 0; i < space.n_local(); ++i)
              grad[i][e] = operators.gradients()[i]; // grad[i][e][d] = ∂U_e/∂x_d
          }
        for (unsigned int i = 0; i < space.n_local(); ++i)
          {
            Tensor<2, dim> S   = grad[i] + transpose(grad[i]);
            const double   div = trace(grad[i]);
            for (unsigned int d = 0; d < dim; ++d)
              S[d][d] -= 2. / 3. * div;
            strain[i] = scalar_product(S, S);
          }
      }
    for (unsigned int i = 0; i < space.n_local(); ++i)
      {
        const double a = std::clamp(alpha_p.local_element(i), 0., cap);
        // The α_p of the drag and the kinetic theory, floored at the
        // residual volume fraction as GranularTemperature sees it too.
        const double ac = pp.closure_alpha(alpha_p.local_element(i));
        const double q  = std::max(q2p.local_element(i), pp.agitation_floor);
        Tensor<1, dim> vr;
        for (unsigned int d = 0; d < dim; ++d)
          vr[d] = velocity[solid][d].local_element(i) - velocity[gas][d].local_element(i);
        DragInputs din;
        din.alpha_p        = ac;
        din.rho_g          = density[gas];
        din.rho_p          = density[solid];
        din.d_p            = pp.diameter;
        din.mu_g           = parameters.gas.viscosity;
        din.relative_speed = std::max(std::sqrt(vr.norm_square() + 2 * q), 1e-10);
        inverse_tau[i]      = drag->evaluate(din).inverse_tau;
        drag_coefficient[i] = ac * density[solid] * inverse_tau[i];

        const auto kt = simonin_kinetic_theory(
          pp.kinetic_inputs(alpha_p.local_element(i), q, *g0, inverse_tau[i], strain[i] / 2));
        FrictionInputs fin;
        fin.alpha_p     = a;
        fin.strain_norm = strain[i];
        fin.q2p         = q;
        fin.d_p         = pp.diameter;
        const auto fr   = friction->evaluate(fin);
        particle_viscosity[i] = kt.viscosity + fr.viscosity;
        particle_bulk_viscosity[i] = kt.bulk_viscosity;
        const ParticlePressure pi = particle_pressure_from(a, q, kt);
        particle_pressure[i]  = pi.pressure;
        particle_stiffness[i] = pi.stiffness;
        kinetic_stiffness[i]  = pi.kinetic_stiffness;
        friction_pressure[i]  = pi.friction_pressure;
      }
  }

  template <int dim>
  typename TwoFluidProblem<dim>::ParticlePressure
  TwoFluidProblem<dim>::particle_pressure_of(const double alpha, const double agitation) const
  {
    // P_p and its slope depend on neither the drag nor the strain.
    const KineticTheoryInputs kin =
      parameters.particles.kinetic_inputs(alpha, agitation, *g0, 0., 0.);
    return particle_pressure_from(alpha, kin.q2p, simonin_kinetic_theory(kin));
  }

  template <int dim>
  typename TwoFluidProblem<dim>::ParticlePressure
  TwoFluidProblem<dim>::particle_pressure_from(const double                alpha,
                                               const double                agitation,
                                               const KineticTheoryOutputs &kinetic) const
  {
    // P_p and ∂P_p/∂α_p at fixed q2p from the kinetic theory (at the
    // closures' α_p, floored at the residual volume fraction), the
    // frictional p_c and its slope at α_p itself.
    const auto  &pp = parameters.particles;
    FrictionInputs fin;
    fin.alpha_p     = std::clamp(alpha, 0., pp.alpha_max * (1 - 1e-10));
    fin.strain_norm = 0; // p_c depends on α_p alone
    fin.q2p         = agitation;
    fin.d_p         = pp.diameter;
    const auto fr   = friction->evaluate(fin);
    return {kinetic.pressure + fr.pressure,
            kinetic.dpressure_dalpha + fr.dpressure_dalpha,
            kinetic.dpressure_dalpha,
            fr.pressure};
  }

  template <int dim>
  std::array<DistributedVector, dim>
  TwoFluidProblem<dim>::turned_velocity(const unsigned int k) const
  {
    return turned_velocity(k, velocity, step_rotation);
  }

  template <int dim>
  std::array<DistributedVector, dim>
  TwoFluidProblem<dim>::turned_velocity(
      const unsigned int k, const std::array<std::array<DistributedVector, dim>, 2> &field,
      const double angle) const
  {
    std::array<DistributedVector, dim> carried;
    for (unsigned int e = 0; e < dim; ++e)
      carried[e] = field[k][e];
    if (angle != 0)
      for (unsigned int i = 0; i < space.n_local(); ++i)
        if (space.on_rotor[i])
          {
            Tensor<1, dim> u;
            for (unsigned int e = 0; e < dim; ++e)
              u[e] = carried[e].local_element(i);
            u = space.axis().rotate_vector(u, angle);
            for (unsigned int e = 0; e < dim; ++e)
              carried[e].local_element(i) = u[e];
          }
    return carried;
  }

  template <int dim>
  void
  TwoFluidProblem<dim>::setup_system()
  {
    {
      build_composite_mesh(mesh_parameters, mesh);
      space.setup();
      operators.reinit();
      temperature.reinit();
      temperature.set_preconditioner_reuse(parameters.preconditioner_reuse);
      pressure_amg.set_max_age(parameters.preconditioner_reuse);
      alpha_ilu.set_max_age(parameters.preconditioner_reuse);
      for (auto &p : momentum_ilu)
        p.set_max_age(parameters.preconditioner_reuse);
      // 1/h of the time step's gravity bound: the largest Σ_f |S_f| / (2V).
      std::vector<double> surface(space.n_local(), 0.);
      for (const auto *faces : {&space.interior_faces, &space.mortar_faces, &space.boundary_faces})
        for (const auto &face : *faces)
          {
            surface[face.cell[0]] += face.area_vector.norm();
            if (faces != &space.boundary_faces)
              surface[face.cell[1]] += face.area_vector.norm();
          }
      inverse_cell_size = 0;
      for (unsigned int i = 0; i < space.n_owned(); ++i)
        inverse_cell_size = std::max(inverse_cell_size, surface[i] / (2 * space.volume[i]));
      inverse_cell_size = Utilities::MPI::max(inverse_cell_size, comm);
      Point<dim> lower, upper;
      for (unsigned int d = 0; d < dim; ++d)
        lower[d] = 1e300, upper[d] = -1e300;
      for (unsigned int i = 0; i < space.n_owned(); ++i)
        for (unsigned int d = 0; d < dim; ++d)
          {
            lower[d] = std::min(lower[d], space.centroid[i][d]);
            upper[d] = std::max(upper[d], space.centroid[i][d]);
          }
      double extent = 0;
      for (unsigned int d = 0; d < dim; ++d)
        extent +=
            std::pow(Utilities::MPI::max(upper[d], comm) + Utilities::MPI::max(-lower[d], comm), 2);
      domain_size = std::sqrt(extent);
    }
    for (const auto &face : space.boundary_faces)
      boundary_type(face.boundary_id);
    walls.check_translations(space, comm);
    walls.check_frame_walls(space, comm);
    for (auto *v : {&alpha_p, &alpha_p_old, &pressure, &q2p, &q2p_old})
      space.initialize_vector(*v);
    for (auto &phase : velocity)
      for (auto &v : phase)
        space.initialize_vector(v);
    for (auto *phases : {&predicted, &velocity_old})
      for (auto &phase : *phases)
        for (auto &v : phase)
          space.initialize_vector(v);
    for (auto &phase : eliminated)
      for (auto &v : phase)
        v.assign(space.n_local(), 0.);
    if (parameters.with_particles)
      {
        for (unsigned int i = 0; i < space.n_local(); ++i)
          {
            alpha_p.local_element(i) = parameters.particles.initial_alpha;
            q2p.local_element(i)     = 1.5 * parameters.particles.initial_temperature;
          }
        if (!parameters.particles.initial_alpha_uniform)
          initialize_alpha_p();
      }
    else // no particle phase: any positive a_p decouples it (K = 0)
      diagonal_per_volume[solid].assign(space.n_local(), 1.);
    update_body_forces(motion.time(), motion.angle(), motion.time());
    // The initial state: a rigid rotation at ω₀ (Initial rotation; 0: at
    // rest) in the absolute frame, relative to the frame it is computed in;
    // its pressure hydrostatic, with the centrifugal part of ω₀.
    const double omega0   = parameters.initial_rotation;
    const double relative = omega0 - walls.frame_omega(motion.time());
    if (parameters.hydrostatic_start)
      for (unsigned int i = 0; i < space.n_local(); ++i)
        {
          const Point<dim> &x = space.centroid[i];
          const Point<dim>  y = space.axis().to_axis(x);
          pressure.local_element(i) =
              density[gas] * (gravity * x + 0.5 * omega0 * omega0 * (y[0] * y[0] + y[1] * y[1]));
        }
    if (relative != 0)
      for (unsigned int k = 0; k < 2; ++k)
        for (unsigned int d = 0; d < dim; ++d)
          {
            for (unsigned int i = 0; i < space.n_owned(); ++i)
              velocity[k][d].local_element(i) = velocity_old[k][d].local_element(i) =
                  space.axis().rigid_velocity(relative, space.centroid[i])[d];
            velocity[k][d].update_ghost_values();
            velocity_old[k][d].update_ghost_values();
          }
    alpha_p_old = alpha_p;
    q2p_old     = q2p;
    for (auto &f : flux)
      {
        // A rigid rotation's flux through a plane face is its value at the
        // centroid times S; the walls (surfaces of revolution, or at rest
        // with the rotor) and symmetry planes carry none.
        f.interior.resize(space.interior_faces.size());
        for (unsigned int j = 0; j < space.interior_faces.size(); ++j)
          f.interior[j] = space.axis().rigid_velocity(relative, space.interior_faces[j].centroid) *
                          space.interior_faces[j].area_vector;
        f.mortar.resize(space.mortar_faces.size());
        for (unsigned int j = 0; j < space.mortar_faces.size(); ++j)
          f.mortar[j] = space.axis().rigid_velocity(relative, space.mortar_faces[j].centroid) *
                        space.mortar_faces[j].area_vector;
        f.boundary.assign(space.boundary_faces.size(), 0.);
      }
    const unsigned int n_local = space.n_local();
    for (auto *v :
         {&drag_coefficient, &inverse_tau, &particle_viscosity, &particle_bulk_viscosity,
          &particle_pressure, &particle_stiffness, &kinetic_stiffness, &friction_pressure})
      v->assign(n_local, 0.);
    if (manufactured)
      initialize_manufactured();
  }

  template <int dim>
  void
  TwoFluidProblem<dim>::initialize_alpha_p()
  {
    const ParticleParameters &pp    = parameters.particles;
    const auto                alpha = pp.initial_alpha_function<dim>();
    // Each cell's average, so that a cell cut by a bed surface holds its
    // share of the bed: sampled at the cell centres alone, the bed of
    // prm/drum-gravity (5120 cells) came out 0.35 % too heavy, averaged
    // 0.022 % too light (most of it the polygonal wall's missing area).
    // Every value the expression takes is checked, the first bad one named
    // (on every rank).
    std::ostringstream bad;
    const double       alpha_max = pp.alpha_max;
    const auto         checked   = [&](const Point<dim> &x) {
      const double a = alpha(x);
      if (bad.tellp() == 0 && !(a >= 0 && a < alpha_max))
        bad << "in subsection Particles: Initial volume fraction = '"
            << pp.initial_alpha_expression << "' is " << a << " at (" << x
            << ") m; it must be in [0, Maximum volume fraction = " << alpha_max << ")";
      return a;
    };
    for (unsigned int i = 0; i < space.n_owned(); ++i)
      checked(space.centroid[i]);
    std::vector<double> average;
    space.cell_averages(checked, average, dim == 2 ? 32 : 8);
    const unsigned int rank  = Utilities::MPI::this_mpi_process(comm);
    const unsigned int owner = Utilities::MPI::min(
        bad.tellp() == 0 ? numbers::invalid_unsigned_int : rank, comm);
    AssertThrow(owner == numbers::invalid_unsigned_int,
                ExcMessage(Utilities::MPI::broadcast(comm, bad.str(), owner)));
    for (unsigned int i = 0; i < space.n_owned(); ++i)
      alpha_p.local_element(i) = average[i];
    alpha_p.update_ghost_values();
  }

  template <int dim>
  std::vector<typename TwoFluidProblem<dim>::FaceForce>
  TwoFluidProblem<dim>::particle_pressure_forces(
      const std::function<double(const Point<dim> &)> &alpha,
      const std::function<double(const Point<dim> &)> &agitation, const double angle)
  {
    setup_system();
    if (parameters.gas.method == RotationMethod::rotor_stator)
      space.set_rotor_angle(angle);
    for (unsigned int i = 0; i < space.n_local(); ++i)
      {
        alpha_p.local_element(i) = alpha(space.centroid[i]);
        q2p.local_element(i)     = agitation(space.centroid[i]);
      }
    evaluate_closures();
    compute_force_gradients();
    std::vector<FaceForce> out;
    for (const auto *faces : {&space.interior_faces, &space.mortar_faces})
      for (const FvFace<dim> &face : *faces)
        {
          const unsigned int l = face.cell[0], r = face.cell[1];
          if (l >= space.n_owned())
            continue;
          const double         a = two_point(face, space.centroid[l], space.centroid[r]);
          const Tensor<1, dim> kvec =
              face.area_vector - a * (space.centroid[r] - space.centroid[l]);
          out.push_back({face.centroid, face.area_vector,
                         particle_pressure_force(l, r, a, kvec, particle_pressure_gradient),
                         faces == &space.mortar_faces});
        }
    return out;
  }

  template class TwoFluidProblem<2>;
  template class TwoFluidProblem<3>;
} // namespace gyre
