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
#include <gyre/mesh/rotation_axis.h>
#include <gyre/mesh/rotor_motion.h>

#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace gyre
{
  /// What a boundary id is.
  enum class FlowBoundary
  {
    wall,        ///< no slip relative to its part (a rotor wall turns with the rotor)
    moving_wall, ///< tangential velocity ω e × (x − o), ω the rotor's: the sliding wall
    symmetry,    ///< no normal velocity, no shear
    outlet       ///< pressure 0, zero normal gradient of the velocity
  };

  /// The walls of a case and how they turn about its axis.
  template <int dim>
  class RotatingWalls
  {
  public:
    /// `translations`: a constant velocity added to the walls of some ids
    /// (Flow/Wall velocities), each with one component per dimension;
    /// `wall_omegas`: the angular velocity of some moving-wall ids (Flow/Wall
    /// angular velocities), the others turning at the rotor's.
    RotatingWalls(const std::map<types::boundary_id, FlowBoundary>        &boundaries,
                  const std::map<types::boundary_id, std::vector<double>> &translations,
                  const std::map<types::boundary_id, double>              &wall_omegas,
                  const bool                                               rotor_stator,
                  const RotorMotion                                       &motion,
                  const RotationAxis<dim>                                 &axis,
                  const bool                                               rotating_frame = false)
      : axis(axis)
      , boundaries(boundaries)
      , translations(translations)
      , wall_omegas(wall_omegas)
      , rotor_stator(rotor_stator)
      , rotating_frame(rotating_frame)
      , motion(motion)
    {}

    /// Angular velocity of the frame the velocities are computed in: the
    /// rotor's with the rotating frame, else 0 (the absolute frame).
    double
    frame_omega(const double t) const
    {
      return rotating_frame ? motion.omega(t) : 0.;
    }

    /// In the rotating frame a wall that does not turn with the frame moves
    /// through it at (ω_wall − ω) e × (x − o), which is a flow through the wall
    /// unless the wall is a surface of revolution about the axis: such
    /// walls (every wall of the stator, and every moving wall whose angular
    /// velocity is not the rotor's) are checked to be, as are the walls'
    /// translations to be absent. An error names the boundary id.
    void
    check_frame_walls(const FiniteVolumeSpace<dim> &space, const MPI_Comm comm) const
    {
      if (!rotating_frame || (motion.is_constant() && motion.omega(0) == 0))
        return; // (a frame at rest is the absolute one)
      AssertThrow(translations.empty(),
                  ExcMessage("Flow/Wall velocities: a translating wall does not move steadily in "
                             "the rotating frame (Flow/Rotation method = rotating-frame); use "
                             "rotor-stator or sliding-wall"));
      const auto [global, id] = largest_over_faces(space, comm, [&](const FvFace<dim> &face) {
        const FlowBoundary t = type(face.boundary_id);
        const bool         turns_with_frame =
            (t == FlowBoundary::wall && face.on_rotor) ||
            (t == FlowBoundary::moving_wall && wall_omegas.count(face.boundary_id) == 0);
        if (turns_with_frame || (t != FlowBoundary::wall && t != FlowBoundary::moving_wall))
          return -1.;
        const Tensor<1, dim> v = axis.rigid_velocity(1., face.centroid);
        return std::abs(v * face.area_vector) /
               std::max(v.norm() * face.area_vector.norm(), 1e-300);
      });
      AssertThrow(global <= 1e-8,
                  ExcMessage("Flow/Rotation method = rotating-frame: boundary id " +
                             std::to_string(id) +
                             " is a wall that does not turn with the rotor and is not a surface "
                             "of revolution about the axis (|(e x r).n|/(|e x r||n|) = " +
                             std::to_string(global) +
                             "), so it would sweep through the fluid in the rotor's frame; use "
                             "rotor-stator"));
    }

    /// Every wall translation has dim components and is tangential to every
    /// face of its id (a wall lets nothing through); an error names the id.
    void
    check_translations(const FiniteVolumeSpace<dim> &space, const MPI_Comm comm) const
    {
      for (const auto &[id, v] : translations)
        AssertThrow(v.size() == dim,
                    ExcMessage("Flow/Wall velocities: boundary id " + std::to_string(id) + " has " +
                               std::to_string(v.size()) + " components; this is a " +
                               std::to_string(dim) + "D run"));
      const auto [global, id] = largest_over_faces(space, comm, [&](const FvFace<dim> &face) {
        const auto it = translations.find(face.boundary_id);
        if (it == translations.end())
          return -1.;
        double vn = 0, vv = 0;
        for (unsigned int d = 0; d < dim; ++d)
          {
            vn += it->second[d] * face.area_vector[d];
            vv += it->second[d] * it->second[d];
          }
        return std::abs(vn) / (std::sqrt(vv) * face.area_vector.norm());
      });
      AssertThrow(global <= 1e-10,
                  ExcMessage("Flow/Wall velocities: the velocity of boundary id " + std::to_string(id) +
                             " is not tangential to its wall (|v.n|/|v| = " + std::to_string(global) +
                             "); a wall lets nothing through"));
    }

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

    /// Angular velocity of the moving-wall id `id`: its own if it has one,
    /// else the rotor's.
    double
    moving_wall_omega(const types::boundary_id id, const double t) const
    {
      const auto it = wall_omegas.find(id);
      return it != wall_omegas.end() ? it->second : motion.omega(t);
    }

    /// Angular velocity, in the absolute frame, of the wall with boundary
    /// id `id` on the rotor's side (`on_rotor`) or the stator's.
    double
    absolute_wall_omega(const types::boundary_id id, const bool on_rotor, const double t) const
    {
      switch (type(id))
        {
          case FlowBoundary::wall:
            return on_rotor && (rotor_stator || rotating_frame) ? motion.omega(t) : 0.;
          case FlowBoundary::moving_wall:
            return moving_wall_omega(id, t);
          default:
            return 0.;
        }
    }

    /// The same for the wall a boundary face belongs to.
    double
    absolute_wall_omega(const FvFace<dim> &face, const double t) const
    {
      return absolute_wall_omega(face.boundary_id, face.on_rotor, t);
    }

    /// Angular velocity of the wall a boundary face belongs to, relative
    /// to the frame the velocities are computed in (frame_omega()).
    double
    wall_omega(const FvFace<dim> &face, const double t) const
    {
      const FlowBoundary t_ = type(face.boundary_id);
      if (t_ != FlowBoundary::wall && t_ != FlowBoundary::moving_wall)
        return 0.;
      return absolute_wall_omega(face, t) - frame_omega(t);
    }

    /// Velocity of the wall a boundary face belongs to, at the point x, in
    /// the frame of the velocities: ω_wall e × (x − o) (ω_wall relative to the
    /// frame) plus the id's translation, if any.
    Tensor<1, dim>
    wall_velocity(const FvFace<dim> &face, const double t, const Point<dim> &x) const
    {
      Tensor<1, dim> w  = axis.rigid_velocity(wall_omega(face, t), x);
      const auto     it = translations.find(face.boundary_id);
      if (it != translations.end())
        for (unsigned int d = 0; d < dim; ++d)
          w[d] += it->second[d];
      return w;
    }

    /// (U − W)·S from the absolute fluxes U·S: W·S = ω M_f on the rotor's
    /// faces, 0 on the mortar faces (a surface of revolution).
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
    void
    add_wall_sliding(const FiniteVolumeSpace<dim> &space,
                     const double                  t,
                     std::vector<double>          &outflow,
                     const double                  t_end = -1) const
    {
      // The sliding over [t, t_end] is its largest at 9 instants (the wall
      // speeds may change with time).
      const unsigned int n_samples = t_end > t ? 9 : 1;
      for (const FvFace<dim> &face : space.boundary_faces)
        {
          const FlowBoundary type = this->type(face.boundary_id);
          if (type != FlowBoundary::wall && type != FlowBoundary::moving_wall)
            continue;
          double speed = 0;
          for (unsigned int k = 0; k < n_samples; ++k)
            {
              const double   tk = n_samples > 1 ? t + (t_end - t) * k / (n_samples - 1.) : t;
              const Tensor<1, dim> w =
                wall_velocity(face, tk, face.centroid) -
                axis.rigid_velocity(face.on_rotor ? mesh_omega(tk) : 0., face.centroid);
              speed = std::max(speed, w.norm());
            }
          if (speed != 0)
            outflow[face.cell[0]] =
              std::max(outflow[face.cell[0]], speed * face.area_vector.norm());
        }
    }

    /// The largest Δt from t that keeps ω R_j Δt ≤ limit · s_j at the
    /// interface (+∞ when no mesh turns); `guess` bounds the window over
    /// which the largest |ω(t)| is sought.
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
    /// The largest ratio(face) over the boundary faces of all ranks (a
    /// negative ratio: the face is not checked) and the boundary id of a
    /// face that has it (−1 if none).
    template <typename Ratio>
    static std::pair<double, int>
    largest_over_faces(const FiniteVolumeSpace<dim> &space, const MPI_Comm comm, const Ratio &ratio)
    {
      double worst    = 0;
      int    worst_id = -1;
      for (const FvFace<dim> &face : space.boundary_faces)
        if (const double r = ratio(face); r > worst)
          {
            worst    = r;
            worst_id = face.boundary_id;
          }
      const double global = Utilities::MPI::max(worst, comm);
      return {global, Utilities::MPI::max(global == worst ? worst_id : -1, comm)};
    }

  public:
    /// The axis every wall turns about: the mesh's (CompositeMesh::axis),
    /// referred to, so that it is the one the mesh was built with.
    const RotationAxis<dim> &axis;

  private:
    std::map<types::boundary_id, FlowBoundary>        boundaries;
    std::map<types::boundary_id, std::vector<double>> translations;
    std::map<types::boundary_id, double>              wall_omegas;
    bool                                       rotor_stator;
    bool                                       rotating_frame;
    const RotorMotion                         &motion;
  };
} // namespace gyre

#endif
