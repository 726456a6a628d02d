/**
 * @file
 * A CSV time series written as the run goes.
 */
#ifndef gyre_base_csv_monitor_h
#define gyre_base_csv_monitor_h

#include <fstream>
#include <string>
#include <vector>

namespace gyre
{
  /// One header line, then one flushed line per row: a run that stops early
  /// keeps everything up to its last step. Only the rank that opens it writes.
  class CsvMonitor
  {
  public:
    void
    open(const std::string &file, const std::vector<std::string> &columns);

    /// Reopen an existing monitor for a restart: keep its rows up to
    /// `last_step` (the first column), drop the later ones, append after.
    /// Its header must be `columns`.
    void
    resume(const std::string &file, const std::vector<std::string> &columns, const double last_step);

    /// Throws unless `file` is absent or a monitor with these columns: what
    /// resume() checks, without writing anything.
    static void
    check_resumable(const std::string &file, const std::vector<std::string> &columns);

    void
    row(const std::vector<double> &values);

  private:
    std::ofstream out;
  };
} // namespace gyre

#endif
