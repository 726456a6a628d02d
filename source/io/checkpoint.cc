#include <gyre/io/checkpoint.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace gyre
{
  namespace
  {
    const char magic[] = "GYRE-CHECKPOINT-1";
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

  void
  CheckpointArchive::write(const std::string &file) const
  {
    const std::string tmp = file + ".new";
    {
      std::ofstream out(tmp, std::ios::binary);
      if (!out)
        throw std::runtime_error("cannot write the checkpoint '" + tmp + "'");
      out.write(magic, sizeof(magic));
      const std::uint64_t n = arrays.size();
      out.write(reinterpret_cast<const char *>(&n), sizeof(n));
      for (const auto &[name, values] : arrays)
        {
          const std::uint64_t length = name.size(), size = values.size();
          out.write(reinterpret_cast<const char *>(&length), sizeof(length));
          out.write(name.data(), length);
          out.write(reinterpret_cast<const char *>(&size), sizeof(size));
          out.write(reinterpret_cast<const char *>(values.data()), size * sizeof(double));
        }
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
    char head[sizeof(magic)] = {};
    in.read(head, sizeof(head));
    if (!in || std::string(head) != magic)
      throw std::runtime_error("'" + file + "' is not a Gyre checkpoint");
    auto truncated = [&]() { return std::runtime_error("the checkpoint '" + file + "' is truncated"); };
    std::uint64_t n = 0;
    if (!in.read(reinterpret_cast<char *>(&n), sizeof(n)))
      throw truncated();
    arrays.clear();
    for (std::uint64_t a = 0; a < n; ++a)
      {
        std::uint64_t length = 0, size = 0;
        if (!in.read(reinterpret_cast<char *>(&length), sizeof(length)) || length > 4096)
          throw truncated();
        std::string name(length, ' ');
        in.read(name.data(), length);
        if (!in.read(reinterpret_cast<char *>(&size), sizeof(size)) || size > (1ull << 40))
          throw truncated();
        std::vector<double> values(size);
        if (!in.read(reinterpret_cast<char *>(values.data()), size * sizeof(double)))
          throw truncated();
        arrays.emplace(std::move(name), std::move(values));
      }
    loading = true;
    source  = "'" + file + "'";
  }
} // namespace gyre
