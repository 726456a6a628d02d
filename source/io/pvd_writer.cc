#include <gyre/io/pvd_writer.h>

#include <fstream>
#include <iomanip>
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
} // namespace gyre
