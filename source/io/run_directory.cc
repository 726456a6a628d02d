#include <gyre/io/run_directory.h>

#include <filesystem>
#include <fstream>

namespace gyre
{
  void
  open_run_directory(const MPI_Comm                   comm,
                     const std::string               &directory,
                     const dealii::ParameterHandler  *echo,
                     const std::vector<std::string>  &columns,
                     CsvMonitor                      &monitor,
                     const double                     resume_step)
  {
    on_root_collectively(comm, [&]() {
      std::filesystem::create_directories(directory);
      if (echo)
        {
          std::ofstream out(directory + "/parameters.prm");
          echo->print_parameters(out, dealii::ParameterHandler::ShortPRM);
        }
      if (resume_step >= 0)
        monitor.resume(directory + "/monitor.csv", columns, resume_step);
      else
        monitor.open(directory + "/monitor.csv", columns);
    });
  }
} // namespace gyre
