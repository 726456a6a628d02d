/**
 * @file
 * When a run stops, writes output and reports progress.
 */
#ifndef gyre_solver_run_schedule_h
#define gyre_solver_run_schedule_h

#include <gyre/solver/run_parameters.h>

#include <chrono>
#include <string>

namespace gyre
{
  /// The schedule of a time loop from its RunParameters: end time or step
  /// limit, VTU output interval, progress lines every so many wall-clock
  /// seconds with % done and ETA.
  class RunSchedule
  {
  public:
    explicit RunSchedule(const RunParameters &parameters);

    /// True once t has reached the end time or step the step limit.
    bool
    finished(const double t, const unsigned int step) const;

    /// True at the last step and whenever an output interval has passed
    /// (with Write VTU = false as well: the instants of the checkpoints).
    bool
    interval_due(const double t, const unsigned int step);

    /// interval_due() where VTU output is written, false otherwise.
    bool
    output_due(const double t, const unsigned int step);

    /// True at the last step and every 'Progress interval' seconds.
    bool
    progress_due(const double t, const unsigned int step);

    /// Go on from time t (a restart): the next output is the first one
    /// after t, as the uninterrupted run would have it, and the ETA counts
    /// the rate from here.
    void
    resume(const double t);

    /// "step N  t = … s  dt = … s (limit)  x %  ETA h:mm:ss".
    std::string
    progress_line(const unsigned int step,
                  const double       t,
                  const double       dt,
                  const std::string &binding) const;

  private:
    const RunParameters                  &parameters;
    double                                next_output;
    double                                resumed_at = 0;
    std::chrono::steady_clock::time_point start, last_progress;
  };
} // namespace gyre

#endif
