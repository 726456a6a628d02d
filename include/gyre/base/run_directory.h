/**
 * @file
 * The output folder of a run, prepared on rank 0 with errors seen by all.
 */
#ifndef gyre_base_run_directory_h
#define gyre_base_run_directory_h

#include <deal.II/base/exceptions.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <gyre/base/csv_monitor.h>

#include <cctype>
#include <sstream>
#include <string>
#include <vector>

namespace gyre
{
  /// deal.II exceptions carry a long header; the user needs the message.
  inline std::string
  message_of(const std::exception &e)
  {
    if (const auto *d = dynamic_cast<const dealii::ExceptionBase *>(&e))
      {
        std::ostringstream o;
        d->print_info(o);
        // One line: deal.II indents and wraps the text of its messages.
        std::string s;
        for (const char c : o.str())
          if (!std::isspace(static_cast<unsigned char>(c)))
            s += c;
          else if (!s.empty() && s.back() != ' ')
            s += ' ';
        while (!s.empty() && s.back() == ' ')
          s.pop_back();
        return s.empty() ? std::string(d->get_exc_name()) : s;
      }
    return e.what();
  }

  /// Run f on every rank; if it fails on any, every rank throws the error
  /// of the lowest failing rank (so that no rank is left waiting).
  template <typename F>
  void
  on_all_ranks_collectively(const MPI_Comm comm, F &&f)
  {
    std::string error;
    try
      {
        f();
      }
    catch (const std::exception &e)
      {
        error = message_of(e);
        if (error.empty())
          error = "failed";
      }
    const unsigned int n     = dealii::Utilities::MPI::n_mpi_processes(comm);
    const unsigned int first = dealii::Utilities::MPI::min(
      error.empty() ? n : dealii::Utilities::MPI::this_mpi_process(comm), comm);
    if (first == n)
      return;
    error = dealii::Utilities::MPI::broadcast(comm, error, first);
    AssertThrow(false, dealii::ExcMessage(error));
  }

  /// Run f on rank 0 only (file output); if it fails there, every rank
  /// throws the same error, so that no rank is left waiting.
  template <typename F>
  void
  on_root_collectively(const MPI_Comm comm, F &&f)
  {
    on_all_ranks_collectively(comm, [&]() {
      if (dealii::Utilities::MPI::this_mpi_process(comm) == 0)
        f();
    });
  }

  /// Create the folder, write the parameters used into it (if given) and
  /// open its monitor.csv with these columns; with resume_step ≥ 0 (a
  /// restart) keep the monitor's rows up to that step and append. Before
  /// anything is written, checks that the folder can be written, that
  /// monitor.csv and parameters.prm are files (or absent), that each of
  /// `subdirectories` is a folder (or absent), and on a restart that the
  /// monitor is this case's; a refused run leaves the folder as it was.
  void
  open_run_directory(const MPI_Comm                    comm,
                     const std::string                &directory,
                     const dealii::ParameterHandler   *echo,
                     const std::vector<std::string>   &columns,
                     CsvMonitor                       &monitor,
                     const double                      resume_step    = -1,
                     const std::vector<std::string>   &subdirectories = {});
} // namespace gyre

#endif
