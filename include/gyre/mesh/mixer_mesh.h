/**
 * @file
 * The built-in mesh of the flat-bladed mixer (Mesh/Type = mixer): a
 * vertical vessel with a shaft on its axis and two opposed flat blades.
 */
#ifndef gyre_mesh_mixer_mesh_h
#define gyre_mesh_mixer_mesh_h

#include <gyre/mesh/composite_mesh.h>

#include <deal.II/grid/tria.h>

namespace gyre
{
  /**
   * The mixer's two parts, z up, the axis through the origin.
   *
   * The rotor is everything inside the interface cylinder r < R_j over the
   * vessel's whole height: the shaft (r = 'Inner radius', boundary id
   * inner_wall) and the two blades along ±x (id BoundaryIds::blade) are its
   * walls, and its share of the floor and the lid (ids bottom, top) are
   * surfaces of revolution that the case declares stationary (moving-wall,
   * angular velocity 0). The stator is the ring R_j < r < R between the blade
   * tips and the vessel's wall (id outer_wall), so the interface is the
   * cylinder alone.
   *
   * The section is an O-grid whose lines of cells run from the shaft to the
   * interface: across each blade along y = const (so the blade's sides are
   * the planes y = ±t/2 exactly), and between the blades at angles spread
   * evenly from the blade's side to the y axis. Each blade is the cells
   * between its sides, from the shaft out to the tip radius and from
   * 'Blade bottom' to 'Blade top', left out; its tip is the arc r = tip
   * radius (the cells' edges are chords of it), which keeps the gap to the
   * wall the same across the blade. Radially the layers are halfway between
   * uniform and geometric (finer at the shaft, where the cells are narrow
   * around); one layer fills the gap from the tip to the interface, and
   * 'Stator radial cells' the ring. Axially: one layer under the blades,
   * 'Rotor axial cells' over their height, 'Stator axial cells' above them,
   * the same levels in both parts. Throws ExcMessage on a geometry that does
   * not close.
   */
  void
  build_mixer_mesh(const MeshParameters &p, Triangulation<3> &stator, Triangulation<3> &rotor);
} // namespace gyre

#endif
