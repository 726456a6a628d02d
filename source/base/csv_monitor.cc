#include <gyre/base/csv_monitor.h>

#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace gyre
{
  void
  CsvMonitor::open(const std::string &file, const std::vector<std::string> &columns)
  {
    out.open(file);
    if (!out)
      throw std::runtime_error("cannot write '" + file + "'");
    for (unsigned int i = 0; i < columns.size(); ++i)
      out << (i ? "," : "") << columns[i];
    out << std::endl;
    out << std::setprecision(17);
  }

  void
  CsvMonitor::resume(const std::string              &file,
                     const std::vector<std::string> &columns,
                     const double                    last_step)
  {
    std::string header;
    for (unsigned int i = 0; i < columns.size(); ++i)
      header += (i ? "," : "") + columns[i];
    check_resumable(file, columns);
    std::vector<std::string> kept;
    {
      std::ifstream in(file);
      std::string   line;
      std::getline(in, line);
      while (std::getline(in, line))
        {
          std::istringstream first(line);
          double             step = 0;
          if (first >> step && step <= last_step + 0.5)
            kept.push_back(line);
        }
    }
    open(file, columns);
    for (const std::string &line : kept)
      out << line << '\n';
    out.flush();
  }

  void
  CsvMonitor::check_resumable(const std::string &file, const std::vector<std::string> &columns)
  {
    std::string header;
    for (unsigned int i = 0; i < columns.size(); ++i)
      header += (i ? "," : "") + columns[i];
    std::ifstream in(file);
    std::string   line;
    if (in && std::getline(in, line) && line != header)
      throw std::runtime_error("'" + file + "' has other columns than this run writes (" +
                               header + "): not the monitor of this case");
  }

  void
  CsvMonitor::row(const std::vector<double> &values)
  {
    if (!out.is_open())
      return;
    for (unsigned int i = 0; i < values.size(); ++i)
      out << (i ? "," : "") << values[i];
    out << std::endl;
  }
} // namespace gyre
