#include <gyre/mesh/extrusion.h>

#include <deal.II/grid/grid_tools.h>

namespace gyre
{
  namespace mesh_internal
  {
    void
    extrude(const Section                                         &s,
            const std::vector<double>                             &z,
            const std::function<bool(unsigned int, unsigned int)> &keep,
            Triangulation<3>                                      &tria)
    {
      const unsigned int    nv = s.vertices.size();
      std::vector<Point<3>> vertices;
      for (const double zk : z)
        for (const auto &p : s.vertices)
          vertices.emplace_back(p[0], p[1], zk);
      std::vector<CellData<3>> cells;
      for (unsigned int k = 0; k + 1 < z.size(); ++k)
        for (unsigned int q = 0; q < s.quads.size(); ++q)
          if (keep(q, k))
            {
              CellData<3> c;
              for (unsigned int v = 0; v < 4; ++v)
                {
                  c.vertices[v]     = s.quads[q][v] + k * nv;
                  c.vertices[v + 4] = s.quads[q][v] + (k + 1) * nv;
                }
              cells.push_back(c);
            }
      SubCellData none;
      GridTools::delete_unused_vertices(vertices, cells, none);
      tria.create_triangulation(vertices, cells, none);
    }

    void
    append_levels(std::vector<double> &z, const double a, const double b, const unsigned int n)
    {
      for (unsigned int k = z.empty() ? 0 : 1; k <= n; ++k)
        z.push_back(a + (b - a) * k / n);
    }
  } // namespace mesh_internal
} // namespace gyre
