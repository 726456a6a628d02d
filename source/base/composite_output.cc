#include <deal.II/numerics/data_out.h>

#include <gyre/base/composite_output.h>

namespace gyre
{
  namespace
  {
    /// Puts the rotor's vertices at the current angle for as long as it
    /// lives (and back to the reference configuration if writing fails).
    template <int dim>
    struct RotorAtCurrentAngle
    {
      explicit RotorAtCurrentAngle(FiniteVolumeSpace<dim> &space)
        : space(space)
      {
        space.place_rotor_vertices(true);
      }
      ~RotorAtCurrentAngle()
      {
        space.place_rotor_vertices(false);
      }
      FiniteVolumeSpace<dim> &space;
    };
  } // namespace

  template <int dim>
  std::vector<std::string>
  write_composite_vtu(FiniteVolumeSpace<dim>       &space,
                      const std::vector<CellField> &fields,
                      const std::string            &directory,
                      const unsigned int            count,
                      const double                  time)
  {
    const MPI_Comm           comm = space.get_communicator();
    std::vector<std::string> files;
    for (const Part p : space.get_mesh().parts())
      {
        const auto                 &dh = space.dof_handler(p);
        const unsigned int          n  = dh.get_triangulation().n_active_cells();
        std::vector<Vector<double>> values(fields.size() + 1, Vector<double>(n));
        for (const auto &cell : dh.active_cell_iterators())
          if (cell->is_locally_owned())
            {
              const unsigned int i = space.local_index(p, cell), c = cell->active_cell_index();
              for (unsigned int k = 0; k < fields.size(); ++k)
                values[k][c] = fields[k].second(i);
              values.back()[c] = Utilities::MPI::this_mpi_process(comm);
            }
        std::unique_ptr<RotorAtCurrentAngle<dim>> at_angle;
        if (p == Part::rotor)
          at_angle = std::make_unique<RotorAtCurrentAngle<dim>>(space);
        DataOut<dim> data_out;
        data_out.attach_triangulation(dh.get_triangulation());
        for (unsigned int k = 0; k < fields.size(); ++k)
          data_out.add_data_vector(values[k], fields[k].first, DataOut<dim>::type_cell_data);
        data_out.add_data_vector(values.back(), "rank", DataOut<dim>::type_cell_data);
        data_out.build_patches();
        DataOutBase::VtkFlags flags;
        flags.time = time;
        data_out.set_flags(flags);
        files.push_back(data_out.write_vtu_with_pvtu_record(
          directory, p == Part::stator ? "stator" : "rotor", count, comm, 4));
      }
    return files;
  }

  template std::vector<std::string>
  write_composite_vtu(FiniteVolumeSpace<2> &, const std::vector<CellField> &, const std::string &,
                      unsigned int, double);
  template std::vector<std::string>
  write_composite_vtu(FiniteVolumeSpace<3> &, const std::vector<CellField> &, const std::string &,
                      unsigned int, double);
} // namespace gyre
