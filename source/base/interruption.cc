#include <gyre/base/interruption.h>

#include <csignal>

namespace gyre
{
  namespace
  {
    volatile std::sig_atomic_t caught = 0;

    extern "C" void
    on_signal(const int signal)
    {
      if (caught != 0)
        {
          // A second request: the user does not want to wait for the step.
          std::signal(signal, SIG_DFL);
          std::raise(signal);
          return;
        }
      caught = signal;
    }
  } // namespace

  void
  install_interrupt_handlers()
  {
    for (const int s : {SIGINT, SIGTERM})
      std::signal(s, on_signal);
  }

  int
  interrupt_signal(const MPI_Comm comm)
  {
    // mpirun forwards a signal to every rank, but not at the same instant:
    // the ranks agree on the largest, so that all stop after this step.
    return dealii::Utilities::MPI::max(int(caught), comm);
  }

  std::string
  signal_name(const int signal)
  {
    switch (signal)
      {
        case SIGINT:
          return "SIGINT";
        case SIGTERM:
          return "SIGTERM";
        default:
          return "signal " + std::to_string(signal);
      }
  }
} // namespace gyre
