// TwoFluidProblem: checkpoints and restarts (the files and their
// instantiation: two_fluid.cc).

#include <deal.II/base/utilities.h>

#include <gyre/base/run_directory.h>
#include <gyre/solver/run_schedule.h>
#include <gyre/solver/two_fluid.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace gyre
{
  template <int dim>
  std::string
  TwoFluidProblem<dim>::checkpoint_note() const
  {
    if (last_checkpoint_step < 0)
      return "";
    std::ostringstream o;
    o << ", and its checkpoint of step " << last_checkpoint_step << " (t = " << last_checkpoint_time
      << " s) for gyre --restart";
    return o.str();
  }

  template <int dim>
  void
  TwoFluidProblem<dim>::reset_preconditioners()
  {
    pressure_amg.reset();
    alpha_ilu.reset();
    for (auto &p : momentum_ilu)
      p.reset();
    particle_momentum_amg.reset();
    temperature.reset_preconditioner();
  }

  template <int dim>
  std::vector<double>
  TwoFluidProblem<dim>::checkpoint_shape() const
  {
    return {double(Utilities::MPI::n_mpi_processes(comm)),
            double(dim),
            double(space.n_owned()),
            double(space.n_local()),
            double(space.n_global()),
            double(space.interior_faces.size()),
            double(space.boundary_faces.size()),
            double(parameters.with_particles)};
  }

  template <int dim>
  void
  TwoFluidProblem<dim>::check_checkpoint(const CheckpointArchive &archive) const
  {
    const std::vector<double> mine = checkpoint_shape(), &shape = archive.stored("shape");
    AssertThrow(shape == mine,
                ExcMessage("the checkpoint was written for another mesh, case or number of "
                           "ranks (" +
                           std::to_string(int(shape.empty() ? 0 : shape[0])) + " rank(s), " +
                           std::to_string(long(shape.size() > 4 ? shape[4] : 0)) +
                           " cells; this run: " + std::to_string(int(mine[0])) + " rank(s), " +
                           std::to_string(long(mine[4])) + " cells)"));
    const unsigned int n_owned = space.n_owned();
    auto               field   = [&](const std::string &name) -> const std::vector<double>                 &{
      const std::vector<double> &v = archive.stored(name);
      AssertThrow(v.size() == n_owned,
                                  ExcMessage("the checkpoint " + archive.file_name() + " holds " +
                                             std::to_string(v.size()) + " values of '" + name +
                                             "' where this run has " + std::to_string(n_owned)));
      return v;
    };
    // A restored field that is out of range would fail only steps later,
    // as a closure or solver error that does not point at the file. The
    // lower bound of α_p is the time loop's own (it lets round-off pass).
    auto check = [&](const std::string &name, const double lo, const double hi,
                     const std::string &range) {
      const std::vector<double> &v = field(name);
      for (unsigned int i = 0; i < v.size(); ++i)
        if (!(std::isfinite(v[i]) && v[i] >= lo && v[i] < hi))
          {
            std::ostringstream value;
            value << v[i];
            AssertThrow(false,
                        ExcMessage("the checkpoint " + archive.file_name() + " is corrupted: '" +
                                   name + "' of its cell " + std::to_string(i) + " is " +
                                   value.str() + ", not " + range));
          }
    };
    const double inf       = std::numeric_limits<double>::infinity();
    const double alpha_max = parameters.with_particles ? parameters.particles.alpha_max : inf;
    for (const std::string name : {"alpha_p", "alpha_p_old"})
      check(name, -1e-10, alpha_max, "in [0, α_max)");
    for (const std::string name : {"q2p", "q2p_old"})
      check(name, 0, inf, "≥ 0");
    check("pressure", -inf, inf, "finite");
    for (unsigned int k = 0; k < 2; ++k)
      for (unsigned int d = 0; d < dim; ++d)
        {
          const std::string tag = std::to_string(k) + "_" + std::to_string(d);
          check("velocity_" + tag, -inf, inf, "finite");
          check("velocity_old_" + tag, -inf, inf, "finite");
        }
    for (const std::string name : {"time", "rotor_time", "rotor_angle", "previous_dt"})
      {
        const std::vector<double> &v = archive.stored(name);
        AssertThrow(v.size() == 1 && std::isfinite(v[0]),
                    ExcMessage("the checkpoint " + archive.file_name() + " is corrupted: '" + name +
                               "' is not one finite number"));
      }
  }

  template <int dim>
  void
  TwoFluidProblem<dim>::checkpoint_state(CheckpointArchive &archive)
  {
    const unsigned int n_owned = space.n_owned();
    // The mesh: counts and a sum over the cells' reference geometry must
    // be those of the run that wrote the checkpoint.
    {
      std::vector<double>       shape = checkpoint_shape();
      const std::vector<double> mine  = shape;
      archive.io("shape", shape);
      double volume = 0;
      for (unsigned int i = 0; i < n_owned; ++i)
        volume += space.volume[i];
      double stored = volume;
      archive.io("owned_volume", stored);
      AssertThrow(shape == mine && std::abs(stored - volume) <= 1e-12 * std::abs(volume),
                  ExcMessage("the checkpoint was written for another mesh, case or number of "
                             "ranks (" +
                             std::to_string(int(shape[0])) + " rank(s), " +
                             std::to_string(long(shape[4])) +
                             " cells; this run: " + std::to_string(int(mine[0])) + " rank(s), " +
                             std::to_string(long(mine[4])) + " cells)"));
    }
    // The rotor first: the mortar faces of the restored angle.
    double time = motion.time(), angle = motion.angle();
    archive.io("rotor_time", time);
    archive.io("rotor_angle", angle);
    if (archive.restoring())
      {
        motion.restore(time, angle);
        if (parameters.gas.method == RotationMethod::rotor_stator)
          space.set_rotor_angle(angle);
      }
    double mortar = space.mortar_faces.size();
    archive.io("mortar_faces", mortar);
    AssertThrow(std::size_t(mortar) == space.mortar_faces.size(),
                ExcMessage("the checkpoint's rotor position gives another interface (" +
                           std::to_string(long(mortar)) + " mortar faces, this run " +
                           std::to_string(space.mortar_faces.size()) + ")"));
    auto owned = [&](const std::string &name, DistributedVector &v) {
      std::vector<double> x(n_owned);
      for (unsigned int i = 0; i < n_owned; ++i)
        x[i] = v.local_element(i);
      archive.io(name, x);
      if (archive.restoring())
        {
          for (unsigned int i = 0; i < n_owned; ++i)
            v.local_element(i) = x[i];
          v.update_ghost_values();
        }
    };
    owned("alpha_p", alpha_p);
    owned("alpha_p_old", alpha_p_old);
    owned("pressure", pressure);
    owned("q2p", q2p);
    owned("q2p_old", q2p_old);
    for (unsigned int k = 0; k < 2; ++k)
      for (unsigned int d = 0; d < dim; ++d)
        {
          const std::string tag = std::to_string(k) + "_" + std::to_string(d);
          owned("velocity_" + tag, velocity[k][d]);
          owned("velocity_old_" + tag, velocity_old[k][d]);
          archive.io("eliminated_" + tag, eliminated[k][d], true);
        }
    // Face fluxes and the per-cell values that the next step uses before
    // it recomputes them (the mortar fluxes' coefficients, the memory).
    for (unsigned int k = 0; k < 2; ++k)
      {
        const std::string tag = "flux_" + std::to_string(k);
        archive.io(tag + "_interior", flux[k].interior, true);
        archive.io(tag + "_boundary", flux[k].boundary, true);
        archive.io(tag + "_mortar", flux[k].mortar, true);
        archive.io("diagonal_per_volume_" + std::to_string(k), diagonal_per_volume[k], true);
      }
    archive.io("memory_flux_interior", memory_flux.interior, true);
    archive.io("memory_flux_boundary", memory_flux.boundary, true);
    archive.io("memory_flux_mortar", memory_flux.mortar, true);
    archive.io("spatial_per_volume", spatial_per_volume, true);
    for (auto &[name, v] : std::vector<std::pair<std::string, std::vector<double> *>>{
             {"drag_coefficient", &drag_coefficient},
             {"inverse_tau", &inverse_tau},
             {"particle_viscosity", &particle_viscosity},
             {"particle_bulk_viscosity", &particle_bulk_viscosity},
             {"particle_pressure", &particle_pressure},
             {"particle_stiffness", &particle_stiffness},
             {"kinetic_stiffness", &kinetic_stiffness},
             {"friction_pressure", &friction_pressure}})
      archive.io(name, *v, true);
    std::vector<double> force;
    for (const Tensor<1, dim> &f : fitted_force)
      for (unsigned int d = 0; d < dim; ++d)
        force.push_back(f[d]);
    archive.io("fitted_force", force, true);
    if (archive.restoring())
      {
        fitted_force.assign(force.size() / dim, Tensor<1, dim>());
        for (unsigned int i = 0; i < fitted_force.size(); ++i)
          for (unsigned int d = 0; d < dim; ++d)
            fitted_force[i][d] = force[dim * i + d];
      }
    archive.io("step_rotation", step_rotation);
    archive.io("previous_rotation", previous_rotation);
    archive.io("previous_dt", previous_dt);
    archive.io("output_count", output_count);
    archive.io("pressure_iterations", pressure_iterations);
    archive.io("alpha_iterations", alpha_iterations);
    archive.io("alpha_first_order_steps", alpha_first_order_steps);
    archive.io("momentum_iterations_0", momentum_iterations[0]);
    archive.io("momentum_iterations_1", momentum_iterations[1]);
  }

  template <int dim>
  void
  TwoFluidProblem<dim>::checkpoint_loop(CheckpointArchive &archive, LoopState &loop)
  {
    checkpoint_state(archive);
    archive.io("time", loop.t);
    archive.io("step", loop.step);
    archive.io("initial_particle_mass", loop.mp0);
    archive.io("initial_gas_mass", loop.mg0);
    archive.io("max_rotation_ratio", loop.max_rotation_ratio);
    archive.io("dt_sum", loop.dt_sum);
    archive.io("agitation_iterations", loop.agitation_iterations);
    archive.io("agitation_linear", loop.agitation_linear);
    archive.io("particle_mass_change", loop.summary.particle_mass_change);
    archive.io("gas_mass_change", loop.summary.gas_mass_change);
    archive.io("min_alpha", loop.summary.min_alpha);
    archive.io("max_alpha", loop.summary.max_alpha);
  }

  template <int dim>
  void
  TwoFluidProblem<dim>::restore_run(LoopState &loop)
  {
    const std::string &checkpoint_dir = loop.checkpoint_dir;
    // Restoring exchanges ghost values: every rank must have found its
    // file whole before any rank starts.
    CheckpointArchive archive;
    on_all_ranks_collectively(comm, [&]() {
      archive.read(loop.checkpoint_file);
      check_checkpoint(archive);
    });
    on_all_ranks_collectively(comm, [&]() { checkpoint_loop(archive, loop); });
    last_checkpoint_step = loop.step;
    last_checkpoint_time = loop.t;
    // Every rank's file must be of the same step.
    AssertThrow(Utilities::MPI::min(loop.step, comm) == Utilities::MPI::max(loop.step, comm),
                ExcMessage("the checkpoint files in " + checkpoint_dir +
                           " are of different steps (a run stopped while writing them?)"));
    std::ostringstream when;
    when << "t = " << loop.t << " s; Time/End time = " << parameters.gas.end_time << " s";
    AssertThrow(
        !RunSchedule(parameters.gas).finished(loop.t, loop.step),
        ExcMessage("Output/Restart: the checkpoint in " + checkpoint_dir + " is of step " +
                   std::to_string(loop.step) + ", " + when.str() +
                   (parameters.gas.max_steps > 0
                        ? " or Time/Maximum steps = " + std::to_string(parameters.gas.max_steps)
                        : std::string()) +
                   " leaves nothing to run: set a later End time"));
  }

  template <int dim>
  void
  TwoFluidProblem<dim>::write_checkpoint(LoopState &loop)
  {
    // A checkpoint with every VTU output: each rank writes its file, then
    // rank 0 the info file that names the step. The preconditioners are
    // rebuilt at the next step, as a run restarted from here does.
    const std::string &checkpoint_dir = loop.checkpoint_dir;
    if (!parameters.gas.checkpoint)
      return;
    on_root_collectively(comm, [&]() { std::filesystem::create_directories(checkpoint_dir); });
    on_all_ranks_collectively(comm, [&]() {
      CheckpointArchive archive;
      checkpoint_loop(archive, loop);
      archive.write(loop.checkpoint_file);
    });
    on_root_collectively(comm, [&]() {
      std::ofstream info(checkpoint_dir + "/info.new");
      info << std::setprecision(17) << "step " << loop.step << "\ntime " << loop.t << "\nranks "
           << Utilities::MPI::n_mpi_processes(comm) << "\ncells " << space.n_global()
           << "\n(gyre --restart case.prm goes on from here)\n";
      info.close();
      if (!info || std::rename((checkpoint_dir + "/info.new").c_str(),
                               (checkpoint_dir + "/info").c_str()) != 0)
        throw std::runtime_error("cannot write " + checkpoint_dir + "/info");
    });
    reset_preconditioners();
    last_checkpoint_step = loop.step;
    last_checkpoint_time = loop.t;
  }

  // The members defined here, for each dimension (two_fluid.cc instantiates
  // the class itself).
#define GYRE_INSTANTIATE(DIM)                                                                      \
  template std::string         TwoFluidProblem<DIM>::checkpoint_note() const;                      \
  template void                TwoFluidProblem<DIM>::reset_preconditioners();                      \
  template std::vector<double> TwoFluidProblem<DIM>::checkpoint_shape() const;                     \
  template void TwoFluidProblem<DIM>::check_checkpoint(const CheckpointArchive &) const;           \
  template void TwoFluidProblem<DIM>::checkpoint_state(CheckpointArchive &);                       \
  template void TwoFluidProblem<DIM>::checkpoint_loop(CheckpointArchive &, LoopState &);           \
  template void TwoFluidProblem<DIM>::restore_run(LoopState &);                                    \
  template void TwoFluidProblem<DIM>::write_checkpoint(LoopState &);

  GYRE_INSTANTIATE(2)
  GYRE_INSTANTIATE(3)
#undef GYRE_INSTANTIATE
} // namespace gyre
