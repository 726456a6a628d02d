// TwoFluidProblem: a manufactured solution's start, sources and errors
// (the files and their instantiation: two_fluid.cc).

#include <deal.II/base/mpi.h>

#include <gyre/solver/two_fluid.h>

#include <cmath>

namespace gyre
{
  template <int dim>
  void
  TwoFluidProblem<dim>::initialize_manufactured()
  {
    // The exact fields of t = 0 at the cell centroids (second order for
    // cell averages), and the faces' fluxes as the exact velocities at the
    // face centroids times S (walls carry none: the velocities vanish
    // there).
    const ManufacturedSolution<dim> &m = *manufactured;
    const double                     t = motion.time();
    // The fields vanish on the walls: every wall must be at rest there.
    bool moving = false;
    for (const FvFace<dim> &face : space.boundary_faces)
      for (const double tk : {t, parameters.gas.end_time})
        moving |= walls.wall_velocity(face, tk, face.centroid).norm() > 0;
    AssertThrow(!Utilities::MPI::logical_or(moving, comm),
                ExcMessage("Two-fluid/Manufactured solution: the manufactured solution needs "
                           "every wall at rest (its velocities vanish there); with a turning "
                           "rotor give its walls as moving-wall of angular velocity 0 "
                           "(Flow/Wall angular velocities)"));
    for (unsigned int i = 0; i < space.n_owned(); ++i)
      {
        const Point<dim> &x       = space.centroid[i];
        alpha_p.local_element(i)  = m.alpha_p(x, t);
        q2p.local_element(i)      = m.q2p(x, t);
        pressure.local_element(i) = m.pressure(x, t);
        for (unsigned int k = 0; k < 2; ++k)
          {
            const Tensor<1, dim> u = m.velocity(k, x, t);
            for (unsigned int d = 0; d < dim; ++d)
              velocity[k][d].local_element(i) = velocity_old[k][d].local_element(i) = u[d];
          }
      }
    for (auto *v : {&alpha_p, &q2p, &pressure})
      v->update_ghost_values();
    for (auto *phases : {&velocity, &velocity_old})
      for (auto &phase : *phases)
        for (auto &v : phase)
          v.update_ghost_values();
    alpha_p_old = alpha_p;
    q2p_old     = q2p;
    for (unsigned int k = 0; k < 2; ++k)
      {
        for (unsigned int j = 0; j < space.interior_faces.size(); ++j)
          flux[k].interior[j] = m.velocity(k, space.interior_faces[j].centroid, t) *
                                space.interior_faces[j].area_vector;
        for (unsigned int j = 0; j < space.mortar_faces.size(); ++j)
          flux[k].mortar[j] =
              m.velocity(k, space.mortar_faces[j].centroid, t) * space.mortar_faces[j].area_vector;
      }
  }

  template <int dim>
  void
  TwoFluidProblem<dim>::update_manufactured_sources(const double t)
  {
    if (!manufactured)
      return;
    // At the cells' centroids of t (the rotor turned already): each
    // implicit equation of the step is an equation at t_n+1.
    const unsigned int n_owned = space.n_owned();
    manufactured_sources.resize(n_owned);
    manufactured_volume_source.resize(n_owned);
    manufactured_agitation_source.resize(n_owned);
    double sum = 0, volume = 0;
    for (unsigned int i = 0; i < n_owned; ++i)
      {
        const ManufacturedSources<dim> s = manufactured->sources(space.centroid[i], t);
        manufactured_sources[i]          = s;
        manufactured_volume_source[i]    = s.volume[0] + s.volume[1];
        manufactured_agitation_source[i] = s.agitation;
        sum += space.volume[i] * manufactured_volume_source[i];
        volume += space.volume[i];
      }
    // The pressure equation's volume source s_g + s_p less its discrete
    // mean: a closed domain's continuity has a solution only for a source
    // of zero sum (the exact one integrates to zero).
    const double mean = Utilities::MPI::sum(sum, comm) / Utilities::MPI::sum(volume, comm);
    for (double &s : manufactured_volume_source)
      s -= mean;
  }

  template <int dim>
  std::array<std::string, TwoFluidProblem<dim>::ManufacturedErrors::n_fields>
  TwoFluidProblem<dim>::ManufacturedErrors::names()
  {
    return {{"alpha_p", "U_g", "U_p", "p", "q2p"}};
  }

  template <int dim>
  typename TwoFluidProblem<dim>::ManufacturedErrors
  TwoFluidProblem<dim>::manufactured_errors() const
  {
    AssertThrow(manufactured, ExcMessage("no manufactured solution in this run"));
    const ManufacturedSolution<dim> &m       = *manufactured;
    const double                     t       = motion.time();
    const unsigned int               n_owned = space.n_owned();
    // The pressure is fixed up to a constant: both means are taken off.
    double p_sum = 0, exact_sum = 0, volume = 0;
    for (unsigned int i = 0; i < n_owned; ++i)
      {
        p_sum += space.volume[i] * pressure.local_element(i);
        exact_sum += space.volume[i] * m.pressure(space.centroid[i], t);
        volume += space.volume[i];
      }
    volume             = Utilities::MPI::sum(volume, comm);
    const double shift = (Utilities::MPI::sum(p_sum, comm) - Utilities::MPI::sum(exact_sum, comm)) /
                         volume;
    ManufacturedErrors e;
    for (unsigned int i = 0; i < n_owned; ++i)
      {
        const Point<dim> &x = space.centroid[i];
        std::array<double, ManufacturedErrors::n_fields> err;
        err[0] = alpha_p.local_element(i) - m.alpha_p(x, t);
        for (unsigned int k = 0; k < 2; ++k)
          {
            Tensor<1, dim> u = m.velocity(k, x, t);
            for (unsigned int d = 0; d < dim; ++d)
              u[d] -= velocity[k][d].local_element(i);
            err[1 + k] = u.norm();
          }
        err[3] = pressure.local_element(i) - shift - m.pressure(x, t);
        err[4] = q2p.local_element(i) - m.q2p(x, t);
        for (unsigned int f = 0; f < ManufacturedErrors::n_fields; ++f)
          {
            e.l1[f] += space.volume[i] * std::abs(err[f]);
            e.l2[f] += space.volume[i] * err[f] * err[f];
          }
      }
    for (unsigned int f = 0; f < ManufacturedErrors::n_fields; ++f)
      {
        e.l1[f] = Utilities::MPI::sum(e.l1[f], comm) / volume;
        e.l2[f] = std::sqrt(Utilities::MPI::sum(e.l2[f], comm) / volume);
      }
    e.n_cells = Utilities::MPI::sum(n_owned, comm);
    e.n_steps = end_steps;
    e.mean_dt = end_steps > 0 ? t / end_steps : 0.;
    return e;
  }

  // The members defined here, for each dimension (two_fluid.cc instantiates
  // the class itself).
#define GYRE_INSTANTIATE(DIM)                                                                      \
  template void TwoFluidProblem<DIM>::initialize_manufactured();                                   \
  template void TwoFluidProblem<DIM>::update_manufactured_sources(double);                         \
  template std::array<std::string, TwoFluidProblem<DIM>::ManufacturedErrors::n_fields>             \
  TwoFluidProblem<DIM>::ManufacturedErrors::names();                                               \
  template TwoFluidProblem<DIM>::ManufacturedErrors TwoFluidProblem<DIM>::manufactured_errors()    \
      const;

  GYRE_INSTANTIATE(2)
  GYRE_INSTANTIATE(3)
#undef GYRE_INSTANTIATE
} // namespace gyre
