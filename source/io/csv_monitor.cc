#include <gyre/io/csv_monitor.h>

#include <iomanip>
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
  CsvMonitor::row(const std::vector<double> &values)
  {
    if (!out.is_open())
      return;
    for (unsigned int i = 0; i < values.size(); ++i)
      out << (i ? "," : "") << values[i];
    out << std::endl;
  }
} // namespace gyre
