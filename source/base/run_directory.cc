#include <gyre/base/run_directory.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <unistd.h>

namespace gyre
{
  namespace
  {
    namespace fs = std::filesystem;

    /// Can files be made in `directory`? Asked by making one: permission
    /// bits do not tell (root, an immutable folder, a read-only mount).
    void
    check_writable(const std::string &directory)
    {
      const std::string probe =
        directory + "/.gyre-write-test-" + std::to_string(::getpid());
      std::FILE *f = std::fopen(probe.c_str(), "w");
      const int  error = errno;
      if (!f)
        throw std::runtime_error("cannot write into the output directory '" + directory +
                                 "' (" + std::strerror(error) + ")");
      std::fclose(f);
      std::remove(probe.c_str());
    }

    void
    check_file(const std::string &file)
    {
      std::error_code ec;
      const auto      status = fs::status(file, ec);
      if (fs::exists(status) && !fs::is_regular_file(status))
        throw std::runtime_error("'" + file + "' is in the way: it is " +
                                 (fs::is_directory(status) ? "a directory" : "not a regular file") +
                                 ", where the run writes a file");
      if (fs::exists(status))
        {
          std::ofstream probe(file, std::ios::app);
          const int     error = errno;
          if (!probe)
            throw std::runtime_error("cannot write '" + file + "' (" + std::strerror(error) + ")");
        }
    }
  } // namespace

  void
  open_run_directory(const MPI_Comm                   comm,
                     const std::string               &directory,
                     const dealii::ParameterHandler  *echo,
                     const std::vector<std::string>  &columns,
                     CsvMonitor                      &monitor,
                     const double                     resume_step,
                     const std::vector<std::string>  &subdirectories)
  {
    on_root_collectively(comm, [&]() {
      // Everything is checked before the first byte is written, so that a
      // refused run leaves the results of the last one as they were.
      {
        std::error_code ec;
        const auto      status = fs::status(directory, ec);
        if (fs::exists(status) && !fs::is_directory(status))
          throw std::runtime_error("the output directory '" + directory +
                                   "' exists and is not a directory");
      }
      std::error_code ec;
      fs::create_directories(directory, ec);
      if (ec)
        throw std::runtime_error("cannot create the output directory '" + directory + "' (" +
                                 ec.message() + ")");
      check_writable(directory);
      const std::string monitor_file = directory + "/monitor.csv";
      check_file(monitor_file);
      if (echo)
        check_file(directory + "/parameters.prm");
      for (const std::string &sub : subdirectories)
        {
          const auto status = fs::status(directory + "/" + sub, ec);
          if (fs::exists(status) && !fs::is_directory(status))
            throw std::runtime_error("'" + directory + "/" + sub +
                                     "' is in the way: the run writes its " + sub +
                                     " into a directory of that name");
          if (fs::exists(status))
            check_writable(directory + "/" + sub);
        }
      if (resume_step >= 0)
        CsvMonitor::check_resumable(monitor_file, columns);
      if (echo)
        {
          // Written beside and renamed: never a half-written parameters.prm.
          const std::string file = directory + "/parameters.prm";
          {
            std::ofstream out(file + ".new");
            echo->print_parameters(out, dealii::ParameterHandler::ShortPRM);
            out.close();
            if (!out)
              throw std::runtime_error("cannot write '" + file + ".new'");
          }
          if (std::rename((file + ".new").c_str(), file.c_str()) != 0)
            throw std::runtime_error("cannot rename '" + file + ".new' to '" + file + "'");
        }
      if (resume_step >= 0)
        monitor.resume(monitor_file, columns, resume_step);
      else
        monitor.open(monitor_file, columns);
    });
  }
} // namespace gyre
