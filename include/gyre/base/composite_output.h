/**
 * @file
 * VTU output of cell fields on both parts of a composite mesh, each part
 * drawn at its current position.
 */
#ifndef gyre_base_composite_output_h
#define gyre_base_composite_output_h

#include <gyre/fv/finite_volume_space.h>

#include <functional>
#include <string>
#include <vector>

namespace gyre
{
  /// A named cell field: its value in the cell of a local index.
  using CellField = std::pair<std::string, std::function<double(unsigned int)>>;

  /**
   * Write `stator_NNNN.pvtu` and `rotor_NNNN.pvtu` (with their .vtu pieces,
   * one per rank) into `directory`, the rotor at the space's current angle,
   * with the given fields and the owning rank; returns the two .pvtu names.
   */
  template <int dim>
  std::vector<std::string>
  write_composite_vtu(FiniteVolumeSpace<dim>       &space,
                      const std::vector<CellField> &fields,
                      const std::string            &directory,
                      const unsigned int            count,
                      const double                  time);
} // namespace gyre

#endif
