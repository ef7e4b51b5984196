#include <ember/base/progress.h>

#include <cstdio>

namespace ember
{
  Progress::Progress(std::ostream &out,
                     const bool    enabled,
                     const double  start_time,
                     const double  end_time,
                     const double  interval)
    : out(out)
    , enabled(enabled)
    , start_time(start_time)
    , end_time(end_time)
    , interval(interval)
    , started(std::chrono::steady_clock::now())
    , last_report(started)
  {}

  void
  Progress::update(const unsigned int step, const double time, const double time_step)
  {
    if (!enabled)
      return;
    const auto   now     = std::chrono::steady_clock::now();
    const double elapsed = std::chrono::duration<double>(now - started).count();
    const bool   last    = time >= end_time;
    if (!last && std::chrono::duration<double>(now - last_report).count() < interval)
      return;
    last_report = now;

    const double fraction =
      end_time > start_time ? (time - start_time) / (end_time - start_time) : 1.0;
    const double eta = fraction > 0 ? elapsed * (1 - fraction) / fraction : 0;
    char         line[200];
    std::snprintf(line,
                  sizeof(line),
                  "  step %6u  t = %-11.5g dt = %-11.4g %5.1f%%  elapsed %7.1f s  ETA %7.1f s",
                  step,
                  time,
                  time_step,
                  100 * fraction,
                  elapsed,
                  eta);
    out << line << std::endl;
  }
} // namespace ember
