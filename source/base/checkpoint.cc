#include <gyre/base/checkpoint.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <iterator>
#include <fstream>
#include <stdexcept>

namespace gyre
{
  namespace
  {
    // Version 2 ends with a checksum of everything after the magic.
    const char magic[] = "GYRE-CHECKPOINT-2";
  }

  void
  CheckpointArchive::io(const std::string &name, std::vector<double> &values, const bool any_size)
  {
    if (!loading)
      {
        if (!arrays.emplace(name, values).second)
          throw std::logic_error("checkpoint entry '" + name + "' stored twice");
        return;
      }
    const auto it = arrays.find(name);
    if (it == arrays.end())
      throw std::runtime_error("the checkpoint " + source + " has no entry '" + name +
                               "' (written by another version?)");
    if (!any_size && it->second.size() != values.size())
      throw std::runtime_error("the checkpoint " + source + " holds " +
                               std::to_string(it->second.size()) + " values of '" + name +
                               "' where this run has " + std::to_string(values.size()) +
                               ": restart with the mesh, case and number of ranks of the run "
                               "that wrote it");
    values = it->second;
  }

  void
  CheckpointArchive::io(const std::string &name, double &value)
  {
    std::vector<double> v(1, value);
    io(name, v);
    value = v[0];
  }

  void
  CheckpointArchive::io(const std::string &name, unsigned int &value)
  {
    std::vector<double> v(1, double(value));
    io(name, v);
    value = static_cast<unsigned int>(std::llround(v[0]));
  }

  void
  CheckpointArchive::io(const std::string &name, unsigned long &value)
  {
    std::vector<double> v(1, double(value));
    io(name, v);
    value = static_cast<unsigned long>(std::llround(v[0]));
  }

  const std::vector<double> &
  CheckpointArchive::stored(const std::string &name) const
  {
    const auto it = arrays.find(name);
    if (it == arrays.end())
      throw std::runtime_error("the checkpoint " + source + " has no entry '" + name +
                               "' (written by another version?)");
    return it->second;
  }

  namespace
  {
    /// FNV-1a: any changed byte changes it, which is all a checkpoint
    /// needs (it guards against damage, not against an adversary).
    std::uint64_t
    checksum(const char *data, const std::size_t size)
    {
      std::uint64_t h = 1469598103934665603ull;
      for (std::size_t i = 0; i < size; ++i)
        {
          h ^= static_cast<unsigned char>(data[i]);
          h *= 1099511628211ull;
        }
      return h;
    }

    template <typename T>
    void
    append(std::string &buffer, const T &value)
    {
      buffer.append(reinterpret_cast<const char *>(&value), sizeof(T));
    }
  } // namespace

  void
  CheckpointArchive::write(const std::string &file) const
  {
    std::string payload;
    append(payload, std::uint64_t(arrays.size()));
    for (const auto &[name, values] : arrays)
      {
        append(payload, std::uint64_t(name.size()));
        payload += name;
        append(payload, std::uint64_t(values.size()));
        payload.append(reinterpret_cast<const char *>(values.data()),
                       values.size() * sizeof(double));
      }
    const std::uint64_t sum = checksum(payload.data(), payload.size());
    const std::string   tmp = file + ".new";
    {
      std::ofstream out(tmp, std::ios::binary);
      if (!out)
        throw std::runtime_error("cannot write the checkpoint '" + tmp + "'");
      out.write(magic, sizeof(magic));
      out.write(payload.data(), payload.size());
      out.write(reinterpret_cast<const char *>(&sum), sizeof(sum));
      out.close();
      if (!out)
        throw std::runtime_error("writing the checkpoint '" + tmp + "' failed");
    }
    if (std::rename(tmp.c_str(), file.c_str()) != 0)
      throw std::runtime_error("cannot rename '" + tmp + "' to '" + file + "'");
  }

  void
  CheckpointArchive::read(const std::string &file)
  {
    std::ifstream in(file, std::ios::binary);
    if (!in)
      throw std::runtime_error("no checkpoint '" + file +
                               "' to restart from (Output/Checkpoint writes one at every "
                               "output instant)");
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (in.bad())
      throw std::runtime_error("reading the checkpoint '" + file + "' failed");
    if (bytes.size() < sizeof(magic) || bytes.compare(0, sizeof(magic), magic, sizeof(magic)) != 0)
      {
        const bool older = bytes.compare(0, 16, magic, 16) == 0;
        throw std::runtime_error("'" + file + "' is not a Gyre checkpoint" +
                                 (older ? " of this version (written without a checksum by "
                                          "an earlier Gyre)" :
                                          ""));
      }
    auto corrupted = [&](const std::string &what) {
      return std::runtime_error("the checkpoint '" + file + "' is " + what +
                                ": restart from an earlier copy, or run again without --restart");
    };
    if (bytes.size() < sizeof(magic) + 2 * sizeof(std::uint64_t))
      throw corrupted("truncated");
    const char         *payload = bytes.data() + sizeof(magic);
    const std::size_t   size    = bytes.size() - sizeof(magic) - sizeof(std::uint64_t);
    std::uint64_t       sum     = 0;
    std::memcpy(&sum, payload + size, sizeof(sum));
    if (sum != checksum(payload, size))
      throw corrupted("damaged or truncated (its checksum does not match)");
    // Every count is checked against the bytes left before it is used, so
    // that a damaged count is reported rather than allocated.
    std::size_t position = 0;
    auto        take     = [&](void *target, const std::uint64_t n) {
      if (n > size - position)
        throw corrupted("inconsistent (a count exceeds the file)");
      if (n == 0) // an empty array: its data() may be null, which memcpy may not take
        return;
      std::memcpy(target, payload + position, n);
      position += n;
    };
    std::uint64_t n = 0;
    take(&n, sizeof(n));
    arrays.clear();
    for (std::uint64_t a = 0; a < n; ++a)
      {
        std::uint64_t length = 0, count = 0;
        take(&length, sizeof(length));
        if (length > size - position)
          throw corrupted("inconsistent (a count exceeds the file)");
        std::string name(payload + position, length);
        position += length;
        take(&count, sizeof(count));
        if (count > (size - position) / sizeof(double))
          throw corrupted("inconsistent (a count exceeds the file)");
        std::vector<double> values(count);
        take(values.data(), count * sizeof(double));
        arrays.emplace(std::move(name), std::move(values));
      }
    if (position != size)
      throw corrupted("inconsistent (bytes after its last entry)");
    loading = true;
    source  = "'" + file + "'";
  }
} // namespace gyre
