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

#include <limits>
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

    /// A wall sliding past its cells (relative to the mesh) drags them
    /// along at its speed: count |ω_wall − ω_mesh| r |S| in the cell's
    /// outflow rate too, so that a flow starting from rest does not take
    /// one huge step.
    template <int dim>
    void
    add_wall_sliding(const FiniteVolumeSpace<dim> &space,
                     const double                  t,
                     std::vector<double>          &outflow) const
    {
      for (const FvFace<dim> &face : space.boundary_faces)
        {
          const double w = wall_omega(face, t) - (face.on_rotor ? mesh_omega(t) : 0.);
          if (w != 0)
            outflow[face.cell[0]] =
              std::max(outflow[face.cell[0]], std::abs(w) *
                                                std::hypot(face.centroid[0], face.centroid[1]) *
                                                face.area_vector.norm());
        }
    }

    /// The largest Δt from t that keeps ω R_j Δt ≤ limit · s_j at the
    /// interface (+∞ when no mesh turns); `guess` bounds the window over
    /// which the largest |ω(t)| is sought.
    template <int dim>
    double
    rotation_time_step(const FiniteVolumeSpace<dim> &space,
                       const double                  t,
                       const double                  guess,
                       const double                  limit) const
    {
      const double w = rotor_stator ? motion.max_abs_omega(t, t + guess) : 0.;
      return w > 0 ? limit * space.min_interface_tangential_size() / (w * space.interface_radius()) :
                     std::numeric_limits<double>::infinity();
    }

  private:
    std::map<types::boundary_id, FlowBoundary> boundaries;
    bool                                       rotor_stator;
    const RotorMotion                         &motion;
  };
} // namespace gyre

#endif
