/**
 * @file
 * The output folder of a run, prepared on rank 0 with errors seen by all.
 */
#ifndef gyre_io_run_directory_h
#define gyre_io_run_directory_h

#include <deal.II/base/exceptions.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <gyre/io/csv_monitor.h>

#include <string>
#include <vector>

namespace gyre
{
  /// Run f on rank 0 only (file output); if it fails there, every rank
  /// throws the same error, so that no rank is left waiting.
  template <typename F>
  void
  on_root_collectively(const MPI_Comm comm, F &&f)
  {
    std::string error;
    if (dealii::Utilities::MPI::this_mpi_process(comm) == 0)
      try
        {
          f();
        }
      catch (const std::exception &e)
        {
          error = e.what();
          if (error.empty())
            error = "output failed";
        }
    error = dealii::Utilities::MPI::broadcast(comm, error, 0);
    AssertThrow(error.empty(), dealii::ExcMessage(error));
  }

  /// Create the folder, write the parameters used into it (if given) and
  /// open its monitor.csv with these columns.
  void
  open_run_directory(const MPI_Comm                    comm,
                     const std::string                &directory,
                     const dealii::ParameterHandler   *echo,
                     const std::vector<std::string>   &columns,
                     CsvMonitor                       &monitor);
} // namespace gyre

#endif
