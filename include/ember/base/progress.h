#pragma once

#include <chrono>
#include <ostream>

namespace ember
{
  /**
   * Progress of a time loop on the screen: step, time, time step, percent
   * done, elapsed time and an estimate of the time left, at most once every
   * @p interval seconds so that fast runs are not slowed by printing.
   */
  class Progress
  {
  public:
    Progress(std::ostream &out, bool enabled, double start_time, double end_time, double interval = 1.0);

    /** Report reaching @p time after @p step steps of size @p time_step. */
    void
    update(unsigned int step, double time, double time_step);

  private:
    std::ostream &                                 out;
    bool                                           enabled;
    double                                         start_time;
    double                                         end_time;
    double                                         interval;
    std::chrono::steady_clock::time_point          started;
    std::chrono::steady_clock::time_point          last_report;
  };
} // namespace ember
