/**
 * @file
 * The `gyre` command line: parameter declaration, checking and dispatch.
 */
#ifndef gyre_app_application_h
#define gyre_app_application_h

#include <deal.II/base/parameter_handler.h>

#include <ostream>
#include <string>

namespace gyre
{
  using namespace dealii;

  /// Declare every parameter Gyre knows (top level and all subsections).
  void
  declare_all_parameters(ParameterHandler &prm);

  /// The parameter reference: every entry with its default, documentation
  /// and pattern, as a valid parameter file.
  void
  print_parameter_reference(const ParameterHandler &prm, std::ostream &out);

  /**
   * Read a parameter file into prm. On an unknown key, a value that does not
   * match its pattern or a missing file throws ExcMessage with one message
   * that names the file, the line and key, and what was expected.
   */
  void
  read_parameter_file(ParameterHandler &prm, const std::string &file);

  /**
   * Apply one command-line override "Section/Subsection/Key=value" to prm
   * (after the file). An unknown section or key, or a value that does not
   * match the entry's pattern, throws ExcMessage naming the override.
   */
  void
  apply_override(ParameterHandler &prm, const std::string &text);

  /// `gyre [--print-parameters] [--convergence N] [--set S/K=V ...] case.prm`;
  /// returns the process exit status.
  int
  run_application(int argc, char **argv);
} // namespace gyre

#endif
