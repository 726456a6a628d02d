#include <gyre/base/pvd_writer.h>

#include <fstream>
#include <iomanip>
#include <regex>
#include <stdexcept>

namespace gyre
{
  void
  PvdWriter::add(const double                    time,
                 const std::vector<std::string> &part_files,
                 const std::string              &pvd_file)
  {
    entries.emplace_back(time, part_files);
    const std::string tmp = pvd_file + ".tmp";
    {
      std::ofstream out(tmp);
      if (!out)
        throw std::runtime_error("cannot write '" + tmp + "'");
      out << "<?xml version=\"1.0\"?>\n"
          << "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
          << "  <Collection>\n";
      out << std::setprecision(12);
      for (const auto &[t, files] : entries)
        for (unsigned int p = 0; p < files.size(); ++p)
          out << "    <DataSet timestep=\"" << t << "\" group=\"\" part=\"" << p << "\" file=\""
              << files[p] << "\"/>\n";
      out << "  </Collection>\n</VTKFile>\n";
    }
    // Replace atomically so that a reader never sees a half-written file.
    std::rename(tmp.c_str(), pvd_file.c_str());
  }

  void
  PvdWriter::resume(const std::string &pvd_file, const double t_max)
  {
    entries.clear();
    std::ifstream in(pvd_file);
    const std::regex data_set(R"re(timestep="([^"]*)".*part="([0-9]+)".*file="([^"]*)")re");
    std::string      line;
    while (std::getline(in, line))
      {
        std::smatch m;
        if (!std::regex_search(line, m, data_set))
          continue;
        const double       t    = std::stod(m[1]);
        const unsigned int part = std::stoul(m[2]);
        if (t > t_max * (1 + 1e-9) + 1e-300)
          continue;
        if (part == 0 || entries.empty())
          entries.emplace_back(t, std::vector<std::string>());
        entries.back().second.push_back(m[3]);
      }
  }
} // namespace gyre
