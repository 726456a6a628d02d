#include <deal.II/base/utilities.h>

#include <gyre/solver/flow_parameters.h>

namespace gyre
{
  namespace
  {
    FlowBoundary
    boundary_from_name(const std::string &name)
    {
      if (name == "wall")
        return FlowBoundary::wall;
      if (name == "moving-wall")
        return FlowBoundary::moving_wall;
      if (name == "symmetry")
        return FlowBoundary::symmetry;
      if (name == "outlet")
        return FlowBoundary::outlet;
      AssertThrow(false,
                  ExcMessage("unknown boundary type '" + name +
                             "' in Flow/Boundary conditions: use wall, moving-wall, "
                             "symmetry or outlet"));
      return FlowBoundary::wall;
    }

  } // namespace

  std::string
  name_of(const RotationMethod method)
  {
    switch (method)
      {
        case RotationMethod::rotor_stator:
          return "rotor-stator";
        case RotationMethod::sliding_wall:
          return "sliding-wall";
        default:
          return "rotating-frame";
      }
  }

  RotationMethod
  rotation_method_from_name(const std::string &name)
  {
    if (name == "rotor-stator")
      return RotationMethod::rotor_stator;
    if (name == "rotating-frame")
      return RotationMethod::rotating_frame;
    AssertThrow(name == "sliding-wall",
                ExcMessage("unknown Flow/Rotation method '" + name +
                           "': use rotor-stator, sliding-wall or rotating-frame"));
    return RotationMethod::sliding_wall;
  }

  void
  FlowParameters::declare(ParameterHandler &prm)
  {
    prm.enter_subsection("Flow");
    prm.declare_entry("Rotation method",
                      "rotor-stator",
                      Patterns::Selection("rotor-stator|sliding-wall|rotating-frame"),
                      "rotor-stator: the rotor mesh turns at the rotor's angular "
                      "velocity and its walls with it. sliding-wall: no mesh "
                      "moves; boundaries of type moving-wall have the tangential "
                      "velocity ω e × (x − o) (Mesh/Axis origin o, Mesh/Axis direction e). rotating-frame: no mesh moves; both "
                      "phases' equations are written in the frame turning with the "
                      "rotor at ω(t) about the axis, with the Coriolis force "
                      "−2ρα ω×U (a Gauss–Seidel sweep over the components, its order alternating from step to step: neutral about an axis along x, y or z; about any other axis it grows by up to 5e-7 per step at 2ωΔt = 0.05), the centrifugal force −ρα ω×(ω×x) (in the face fluxes "
                      "as gravity, which turns in the frame), and −ρα (dω/dt)×x. The "
                      "rotor's walls are at rest in the frame; every other wall, and "
                      "every moving wall whose angular velocity is not the rotor's, "
                      "must be a surface of revolution about the axis (it moves at its "
                      "own ω less the frame's). Velocities are computed relative to the "
                      "frame; profiles, u_θ and the exact-solution errors are reported "
                      "in the absolute frame, and the output has both.");
    prm.declare_entry("Density", "1.2", Patterns::Double(0), "ρ [kg/m³].");
    prm.declare_entry("Viscosity", "1.85e-5", Patterns::Double(0), "μ [Pa s].");
    prm.declare_entry("Boundary conditions",
                      "0: wall, 1: wall, 2: wall, 3: wall",
                      Patterns::Map(Patterns::Integer(0, 255),
                                    Patterns::Selection("wall|moving-wall|symmetry|outlet")),
                      "Type of each boundary id: wall (no slip relative to the part "
                      "it belongs to), moving-wall (tangential velocity ω e × (x − o) "
                      "with the rotor's ω: the sliding wall), symmetry, outlet "
                      "(pressure 0). Built-in meshes: 0 outer wall, 1 inner wall, "
                      "2 bottom, 3 top.");
    prm.declare_entry("Wall velocities",
                      "",
                      Patterns::Map(Patterns::Integer(0, 255),
                                    Patterns::List(Patterns::Double(), 2, 3, " ")),
                      "A translation velocity added to the walls of these boundary "
                      "ids, as 'id: ux uy[ uz]' pairs separated by commas, e.g. "
                      "'2: -0.1 0, 3: 0.1 0' (bottom and top of a box moving in "
                      "opposite directions: plane shear). Only for wall and "
                      "moving-wall ids, and tangential to every face of the id.");
    prm.declare_entry("Wall angular velocities",
                      "",
                      Patterns::Map(Patterns::Integer(0, 255), Patterns::Double()),
                      "ω [rad/s] of the moving-wall ids listed, as 'id: ω' pairs, "
                      "e.g. '1: -0.1, 0: 0.1' (the walls of an annulus turning in "
                      "opposite directions); a moving-wall id not listed turns "
                      "with the rotor's Angular velocity.");
    prm.declare_entry("Reconstruction",
                      "solu",
                      Patterns::Selection("first-order|solu|solu-limited"),
                      "Face values of the velocity in the convective flux.");
    prm.declare_entry("Pressure tolerance",
                      "1e-12",
                      Patterns::Double(0),
                      "Relative residual of the pressure solve (CG + AMG): the "
                      "discrete divergence of every cell is below it.");
    prm.declare_entry("Profile times",
                      "",
                      Patterns::List(Patterns::Double(0)),
                      "Times [s] at which angle-averaged radial profiles (u_θ, u_r, "
                      "pressure) are written to profile-t<time>.csv; the time step "
                      "is shortened to land on them.");
    prm.declare_entry("Profile bins",
                      "40",
                      Patterns::Integer(1),
                      "Rings of equal width between the smallest and largest radius "
                      "over which the profiles average.");
    prm.declare_entry("Exact solution",
                      "none",
                      Patterns::Selection("none|couette"),
                      "couette: report the error of u_θ against A r + B/r between "
                      "the annulus walls, and the exact wall torque 4πμB.");
    prm.declare_entry("Diverging speed factor",
                      "1000",
                      Patterns::Double(0),
                      "A flow run stops as diverging, saying which cell, step and "
                      "time, as soon as a gas speed exceeds this many times the "
                      "largest wall speed ω r of the run (or a field is not "
                      "finite). Nothing of the failing step is written, so the "
                      "last output is the last good one.");
    prm.declare_entry("Momentum interpolation",
                      "time-step",
                      Patterns::Selection("steady|time-step"),
                      "The pressure coefficient of the face fluxes' momentum "
                      "interpolation (Rhie–Chow). time-step: Δt/(a0 ρ), that of the "
                      "projection, so that a steady state moves with Δt. steady: the "
                      "inverse of the momentum operator's convective and viscous "
                      "diagonal (per volume, where that is below a0 ρ/Δt; at most 100 "
                      "times Δt/(a0 ρ)), reached by carrying part of the last step's "
                      "face-flux difference over, so that a steady state does not "
                      "depend on Δt; walls then constrain the cell velocities' fit. "
                      "Only for the gas alone; the two-fluid case keeps time-step. "
                      "See doc/method/incompressible-flow.md for what each gives.");
    prm.leave_subsection();
  }

  void
  FlowParameters::parse(ParameterHandler &prm)
  {
    RunParameters::parse(prm);
    prm.enter_subsection("Flow");
    method         = rotation_method_from_name(prm.get("Rotation method"));
    density        = prm.get_double("Density");
    viscosity      = prm.get_double("Viscosity");
    reconstruction = prm.get("Reconstruction");
    pressure_tolerance = prm.get_double("Pressure tolerance");
    exact_solution     = prm.get("Exact solution");
    diverging_speed_factor = prm.get_double("Diverging speed factor");
    momentum_interpolation = prm.get("Momentum interpolation");
    profile_times      = Utilities::string_to_double(
      Utilities::split_string_list(prm.get("Profile times"), ','));
    profile_bins = prm.get_integer("Profile bins");
    boundaries.clear();
    for (const std::string &pair : Utilities::split_string_list(prm.get("Boundary conditions"), ','))
      {
        const auto parts = Utilities::split_string_list(pair, ':');
        boundaries[Utilities::string_to_int(parts[0])] = boundary_from_name(parts[1]);
      }
    wall_angular_velocities.clear();
    for (const std::string &pair :
         Utilities::split_string_list(prm.get("Wall angular velocities"), ','))
      {
        const auto parts = Utilities::split_string_list(pair, ':');
        const int  id    = Utilities::string_to_int(parts[0]);
        const auto it    = boundaries.find(id);
        AssertThrow(it != boundaries.end() && it->second == FlowBoundary::moving_wall,
                    ExcMessage("Flow/Wall angular velocities gives an angular velocity to "
                               "boundary id " + std::to_string(id) +
                               ", which is not a moving-wall in Flow/Boundary conditions"));
        wall_angular_velocities[id] = Utilities::string_to_double(parts[1]);
      }
    wall_velocities.clear();
    for (const std::string &pair : Utilities::split_string_list(prm.get("Wall velocities"), ','))
      {
        const auto parts = Utilities::split_string_list(pair, ':');
        const int  id    = Utilities::string_to_int(parts[0]);
        const auto it    = boundaries.find(id);
        AssertThrow(it != boundaries.end() &&
                      (it->second == FlowBoundary::wall || it->second == FlowBoundary::moving_wall),
                    ExcMessage("Flow/Wall velocities gives a velocity to boundary id " +
                               std::to_string(id) +
                               ", which is not a wall or moving-wall in Flow/Boundary conditions"));
        wall_velocities[id] = Utilities::string_to_double(Utilities::split_string_list(parts[1], ' '));
      }
    prm.leave_subsection();
    AssertThrow(density > 0 && viscosity > 0,
                ExcMessage("Flow/Density and Flow/Viscosity must be positive"));
    AssertThrow(diverging_speed_factor > 0,
                ExcMessage("Flow/Diverging speed factor must be positive"));
  }

} // namespace gyre
