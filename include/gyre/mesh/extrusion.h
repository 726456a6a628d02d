/**
 * @file
 * Building blocks of the built-in 3D meshes: a 2D section of quadrilaterals
 * extruded through a list of z levels, with cells left out where a part
 * has a solid (a blade).
 */
#ifndef gyre_mesh_extrusion_h
#define gyre_mesh_extrusion_h

#include <deal.II/base/point.h>
#include <deal.II/grid/tria.h>

#include <array>
#include <functional>
#include <vector>

namespace gyre
{
  using namespace dealii;

  namespace mesh_internal
  {
    /// A 2D section: vertices and quadrilaterals in deal.II's lexicographic
    /// vertex order.
    struct Section
    {
      std::vector<Point<2>>                    vertices;
      std::vector<std::array<unsigned int, 4>> quads;
    };

    /// Extrude a section through the z levels (increasing), keeping quad q
    /// in layer k (between z[k] and z[k+1]) where keep(q, k); vertices no
    /// kept cell uses are dropped.
    void
    extrude(const Section                                         &s,
            const std::vector<double>                             &z,
            const std::function<bool(unsigned int, unsigned int)> &keep,
            Triangulation<3>                                      &tria);

    /// Append n equal layers from a to b to the levels z (a itself only if
    /// z is empty).
    void
    append_levels(std::vector<double> &z, const double a, const double b, const unsigned int n);
  } // namespace mesh_internal
} // namespace gyre

#endif
