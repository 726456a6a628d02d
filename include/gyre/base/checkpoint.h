/**
 * @file
 * A rank's checkpoint: named arrays of doubles in one binary file, written
 * to a temporary file and renamed, so that a run stopped while writing
 * keeps its previous checkpoint whole.
 */
#ifndef gyre_base_checkpoint_h
#define gyre_base_checkpoint_h

#include <map>
#include <string>
#include <vector>

namespace gyre
{
  class CheckpointArchive
  {
  public:
    /// Store (saving) or fetch (restoring) the array `name`. On restoring,
    /// the stored array must have the size of `values` unless `any_size`,
    /// in which case `values` takes the stored size.
    void
    io(const std::string &name, std::vector<double> &values, const bool any_size = false);
    void
    io(const std::string &name, double &value);
    void
    io(const std::string &name, unsigned int &value);
    void
    io(const std::string &name, unsigned long &value);

    /// The array `name` as read from the file; throws if there is none.
    const std::vector<double> &
    stored(const std::string &name) const;

    /// "'file'" of the file read.
    const std::string &
    file_name() const
    {
      return source;
    }

    bool
    restoring() const
    {
      return loading;
    }

    /// Write every stored array to `file` (via `file`.new and a rename).
    void
    write(const std::string &file) const;

    /// Read `file` for restoring; a missing, foreign, truncated or
    /// corrupted file (its checksum) throws with the file's name.
    void
    read(const std::string &file);

  private:
    bool                                         loading = false;
    std::string                                  source;
    std::map<std::string, std::vector<double>>   arrays;
  };
} // namespace gyre

#endif
