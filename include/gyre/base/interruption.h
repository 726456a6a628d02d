/**
 * @file
 * SIGINT and SIGTERM as a request to stop: the first lets the time loop
 * finish its step and write a checkpoint, the second stops at once.
 */
#ifndef gyre_base_interruption_h
#define gyre_base_interruption_h

#include <deal.II/base/mpi.h>

#include <string>

namespace gyre
{
  /// Catch SIGINT and SIGTERM: the first is recorded, the second
  /// terminates the process with the signal's default action.
  void
  install_interrupt_handlers();

  /// The first signal caught on any rank (0: none). Collective: every rank
  /// of comm must call it at the same point, once per step, so that all
  /// stop after the same step.
  int
  interrupt_signal(const MPI_Comm comm);

  /// "SIGINT", "SIGTERM".
  std::string
  signal_name(const int signal);
} // namespace gyre

#endif
