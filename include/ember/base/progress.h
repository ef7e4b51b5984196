#pragma once

#include <chrono>
#include <ostream>
#include <string>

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

  /**
   * Progress of a study of runs (refinement cycles, criticality trials):
   * after each run its time, the time elapsed and an estimate of the time
   * left. Each remaining run is taken to cost the last one's time times the
   * growth between the last two runs (a refined cycle costs more; trials cost
   * alike), or @p first_growth while only one run is done.
   */
  class StudyProgress
  {
  public:
    /** @p runs_name: what a run is, plural ("cycles"). */
    StudyProgress(std::ostream &out, bool enabled, std::string runs_name, unsigned int n_runs, double first_growth);

    /** Run @p k (counted from 1) took @p seconds. */
    void
    finished(unsigned int k, double seconds);

    /** Seconds left after run @p k of @p n took @p last, given the growth per run. */
    static double
    time_left(unsigned int k, unsigned int n, double last, double growth);

  private:
    std::ostream &out;
    bool          enabled;
    std::string   run_name;
    unsigned int  n_runs;
    double        first_growth;
    double        previous = 0;
    double        elapsed  = 0;
  };
} // namespace ember
