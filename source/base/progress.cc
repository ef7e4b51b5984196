#include <ember/base/progress.h>

#include <algorithm>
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

  StudyProgress::StudyProgress(std::ostream &     out,
                               const bool         enabled,
                               std::string        run_name,
                               const unsigned int n_runs,
                               const double       first_growth)
    : out(out)
    , enabled(enabled)
    , run_name(std::move(run_name))
    , n_runs(n_runs)
    , first_growth(first_growth)
  {}

  double
  StudyProgress::time_left(const unsigned int k, const unsigned int n, const double last, const double growth)
  {
    double left = 0, cost = last;
    for (unsigned int j = k + 1; j <= n; ++j)
      left += (cost *= growth);
    return left;
  }

  void
  StudyProgress::finished(const unsigned int k, const double seconds)
  {
    elapsed += seconds;
    // A run faster than the one before (caches warming up) is no reason to expect the rest to shrink.
    const double growth = previous > 0 ? std::max(1.0, std::min(seconds / previous, 64.0)) : first_growth;
    previous            = seconds;
    if (!enabled)
      return;
    char line[200];
    std::snprintf(line,
                  sizeof(line),
                  "  %u of %u %s done: the last took %.1f s (elapsed %.1f s, about %.1f s left)",
                  k,
                  std::max(n_runs, k),
                  run_name.c_str(),
                  seconds,
                  elapsed,
                  time_left(k, std::max(n_runs, k), seconds, growth));
    out << line << std::endl;
  }
} // namespace ember
