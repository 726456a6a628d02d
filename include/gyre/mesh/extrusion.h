/**
 * @file
 * Building blocks of the built-in meshes: a 2D section of quadrilaterals
 * extruded through a list of z levels, with cells left out where a part
 * has a solid (a blade), and boundary ids from where faces lie.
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

    /// Give every boundary face of `tria` the id `id_of(all)` returns, where
    /// `all(predicate)` tells whether every vertex of that face satisfies
    /// `predicate(const Point<dim> &)`.
    template <int dim, typename IdOf>
    void
    set_boundary_ids(Triangulation<dim> &tria, IdOf &&id_of)
    {
      for (const auto &cell : tria.active_cell_iterators())
        for (const auto f : cell->face_indices())
          if (cell->face(f)->at_boundary())
            {
              const auto face = cell->face(f);
              const auto all  = [&](auto &&predicate) {
                for (const auto v : face->vertex_indices())
                  if (!predicate(face->vertex(v)))
                    return false;
                return true;
              };
              face->set_boundary_id(id_of(all));
            }
    }
  } // namespace mesh_internal
} // namespace gyre

#endif
