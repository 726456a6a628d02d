/**
 * @file
 * A run with a timer table that is printed only when the run succeeds.
 */
#ifndef gyre_base_timed_run_h
#define gyre_base_timed_run_h

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/timer.h>
#include <deal.II/base/utilities.h>

#include <exception>
#include <optional>

namespace gyre
{
  /**
   * Return f(timer), the timer's summary printed after it, then the peak
   * resident memory (the kernel's VmHWM) of the largest rank and of all
   * ranks together. A TimerOutput
   * destroyed while an exception unwinds the stack prints a seven-line note
   * on deal.II's MPI synchronisation before the error message; here the
   * timer is gone before the exception goes on, and a failed run prints no
   * table, so the error is the first thing the user reads.
   */
  template <typename F>
  auto
  timed_run(const MPI_Comm comm, dealii::ConditionalOStream &out, F &&f)
  {
    using Result = decltype(f(std::declval<dealii::TimerOutput &>()));
    std::optional<Result> result;
    std::exception_ptr    failure;
    {
      dealii::TimerOutput timer(comm, out, dealii::TimerOutput::summary,
                                dealii::TimerOutput::wall_times);
      try
        {
          result.emplace(f(timer));
        }
      catch (...)
        {
          failure = std::current_exception();
          timer.disable_output();
        }
    }
    if (failure)
      std::rethrow_exception(failure);
    dealii::Utilities::System::MemoryStats memory;
    dealii::Utilities::System::get_memory_stats(memory);
    const auto peak = dealii::Utilities::MPI::min_max_avg(memory.VmHWM / 1024., comm);
    out << "peak memory: " << peak.max << " MB on the largest rank, " << peak.sum << " MB over "
        << dealii::Utilities::MPI::n_mpi_processes(comm) << " rank(s)\n";
    return std::move(*result);
  }
} // namespace gyre

#endif
