/**
 * @file
 * How the rotation enters a flow solver, shared by the incompressible and
 * the two-fluid solvers: the type of each boundary id, the angular velocity
 * of the mesh (the rotor's, with rotor/stator; none with a sliding wall),
 * that of each wall, and the mesh-relative face fluxes (U − W)·S.
 */
#ifndef gyre_solver_rotating_walls_h
#define gyre_solver_rotating_walls_h

#include <gyre/fv/scalar_operators.h>
#include <gyre/mesh/rotor_motion.h>

#include <map>
#include <string>

namespace gyre
{
  /// What a boundary id is.
  enum class FlowBoundary
  {
    wall,        ///< no slip relative to its part (a rotor wall turns with the rotor)
    moving_wall, ///< tangential velocity ω e_z × x, ω the rotor's: the sliding wall
    symmetry,    ///< no normal velocity, no shear
    outlet       ///< pressure 0, zero normal gradient of the velocity
  };

  /// Tangential velocity ω e_z × x.
  template <int dim>
  Tensor<1, dim>
  rotation_velocity(const double omega, const Point<dim> &x)
  {
    Tensor<1, dim> w;
    w[0] = -omega * x[1];
    w[1] = omega * x[0];
    return w;
  }

  class RotatingWalls
  {
  public:
    RotatingWalls(const std::map<types::boundary_id, FlowBoundary> &boundaries,
                  const bool                                        rotor_stator,
                  const RotorMotion                                &motion)
      : boundaries(boundaries)
      , rotor_stator(rotor_stator)
      , motion(motion)
    {}

    /// The type given to boundary id `id` (an error names an id without one).
    FlowBoundary
    type(const types::boundary_id id) const
    {
      const auto it = boundaries.find(id);
      AssertThrow(it != boundaries.end(),
                  ExcMessage("boundary id " + std::to_string(id) +
                             " of the mesh has no type in Flow/Boundary conditions"));
      return it->second;
    }

    /// Angular velocity of the rotor mesh (0 when no mesh moves).
    double
    mesh_omega(const double t) const
    {
      return rotor_stator ? motion.omega(t) : 0.;
    }

    /// Angular velocity of the wall a boundary face belongs to.
    template <int dim>
    double
    wall_omega(const FvFace<dim> &face, const double t) const
    {
      switch (type(face.boundary_id))
        {
          case FlowBoundary::wall:
            return face.on_rotor ? mesh_omega(t) : 0.;
          case FlowBoundary::moving_wall:
            return motion.omega(t);
          default:
            return 0.;
        }
    }

    /// (U − W)·S from the absolute fluxes U·S: W·S = ω M_f on the rotor's
    /// faces, 0 on the mortar faces (a surface of revolution).
    template <int dim>
    void
    relative_fluxes(const FiniteVolumeSpace<dim> &space,
                    const FaceFluxes             &absolute,
                    const double                  t,
                    FaceFluxes                   &out) const
    {
      const double w = mesh_omega(t);
      out            = absolute;
      for (unsigned int f = 0; f < space.interior_faces.size(); ++f)
        if (space.interior_faces[f].on_rotor)
          out.interior[f] -= w * space.interior_faces[f].axial_moment;
      for (unsigned int f = 0; f < space.boundary_faces.size(); ++f)
        if (space.boundary_faces[f].on_rotor)
          out.boundary[f] -= w * space.boundary_faces[f].axial_moment;
    }

  private:
    std::map<types::boundary_id, FlowBoundary> boundaries;
    bool                                       rotor_stator;
    const RotorMotion                         &motion;
  };
} // namespace gyre

#endif
