/**
 * @file
 * A ParaView collection (.pvd) of several parts per time step.
 */
#ifndef gyre_base_pvd_writer_h
#define gyre_base_pvd_writer_h

#include <string>
#include <vector>

namespace gyre
{
  /// Writes `name.pvd` listing, for every output time, one file per part
  /// (e.g. the stator's and the rotor's .pvtu), so ParaView opens the whole
  /// composite mesh as one time series.
  class PvdWriter
  {
  public:
    /// Record the files of one time; the collection is rewritten at once.
    void
    add(const double time, const std::vector<std::string> &part_files, const std::string &pvd_file);

    /// Take over the entries of an existing collection up to time t_max
    /// (a restart); nothing if the file does not exist.
    void
    resume(const std::string &pvd_file, const double t_max);

  private:
    std::vector<std::pair<double, std::vector<std::string>>> entries;
  };
} // namespace gyre

#endif
