#include <gyre/solver/run_schedule.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace gyre
{
  RunSchedule::RunSchedule(const RunParameters &parameters)
    : parameters(parameters)
    , next_output(parameters.output_interval)
    , start(std::chrono::steady_clock::now())
    , last_progress(start)
  {}

  bool
  RunSchedule::finished(const double t, const unsigned int step) const
  {
    return t >= parameters.end_time * (1 - 1e-14) ||
           (parameters.max_steps > 0 && step >= parameters.max_steps);
  }

  bool
  RunSchedule::output_due(const double t, const unsigned int step)
  {
    return interval_due(t, step) && parameters.write_vtu;
  }

  bool
  RunSchedule::interval_due(const double t, const unsigned int step)
  {
    const bool due = finished(t, step) ||
                     (parameters.output_interval > 0 && t >= next_output * (1 - 1e-12));
    while (parameters.output_interval > 0 && next_output <= t * (1 + 1e-12))
      next_output += parameters.output_interval;
    return due;
  }

  void
  RunSchedule::resume(const double t)
  {
    resumed_at  = t;
    start       = std::chrono::steady_clock::now();
    next_output = parameters.output_interval;
    while (parameters.output_interval > 0 && next_output <= t * (1 + 1e-12))
      next_output += parameters.output_interval;
  }

  bool
  RunSchedule::progress_due(const double t, const unsigned int step)
  {
    const auto now = std::chrono::steady_clock::now();
    if (!finished(t, step) &&
        std::chrono::duration<double>(now - last_progress).count() < parameters.progress_interval)
      return false;
    last_progress = now;
    return true;
  }

  std::string
  RunSchedule::progress_line(const unsigned int step,
                             const double       t,
                             const double       dt,
                             const std::string &binding) const
  {
    const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    double done = t / parameters.end_time;
    if (parameters.max_steps > 0)
      done = std::max(done, double(step) / parameters.max_steps);
    // The rate is that of this run: after a restart, of the part since it.
    const double done_before = resumed_at / parameters.end_time;
    const double done_here   = done - done_before;
    const long   eta =
      std::lround(done_here > 0 ? elapsed * (1 - done) / done_here : 0.);
    std::ostringstream o;
    o << "step " << std::setw(6) << step << "  t = " << std::setw(10) << std::setprecision(5) << t
      << " s  dt = " << std::setw(10) << dt << " s (" << binding << ")  " << std::setw(5)
      << std::setprecision(3) << 100 * done << " %  ETA " << eta / 3600 << ':' << std::setw(2)
      << std::setfill('0') << (eta / 60) % 60 << ':' << std::setw(2) << eta % 60;
    return o.str();
  }
} // namespace gyre
