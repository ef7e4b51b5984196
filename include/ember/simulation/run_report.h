#pragma once

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/timer.h>

#include <ember/base/json_writer.h>

#include <chrono>
#include <exception>
#include <memory>
#include <string>

#include <ember/simulation/run_options.h>

namespace ember
{
  class Scene;
  class ScreenLog;

  /** The output folder: --output-dir, else Output/Directory, else output/<scene>. */
  std::string
  output_directory(const Scene &scene, const RunOptions &options);

  /**
   * The head of summary.json: version, scene, dimension, physics, method,
   * ranks and output folder (what a run, or a study of runs, ran).
   */
  JsonValue
  summary_header(const Scene &scene, unsigned int dim, MPI_Comm comm, const std::string &directory);


  /**
   * The frame of a run or of a study of runs: its output folder (a summary
   * left by an earlier run removed, so it cannot pass for this one's), the
   * run's record in it (scene.prm, the scene as given; parameters.prm and
   * parameters.json, every parameter's value after the --set overrides;
   * log.txt, what the screen showed), the timers, and summary.json at the
   * end, "completed" with the timers and results or "failed" with the message.
   */
  class RunReport
  {
  public:
    RunReport(const Scene &scene, const RunOptions &options, unsigned int dim, MPI_Comm comm);
    ~RunReport();

    /** "Ember <version>: scene <file>, <dim>d[, N MPI ranks]" and the enabled physics. */
    void
    print_header() const;

    dealii::ConditionalOStream &
    log();
    dealii::TimerOutput &
    timer();
    const std::string &
    directory() const;
    /** summary.json as it grows in memory (its head made at construction); written at the end. */
    JsonValue &
    summary();

    /** summary.json of a run that failed with @p error, and the results it reached. */
    void
    write_failure(const std::exception &error, const JsonValue &results);

    /** summary.json of a completed run; the timed sections on screen. */
    void
    write_completion(const JsonValue &results, unsigned long n_unknowns);

    /** summary.json of a completed study of runs (its runs have summaries of their own). */
    void
    write_study_completion(const JsonValue &results);

  private:
    /** peak_memory_per_rank_mb: every rank's peak resident memory (collective). */
    void
    record_peak_memory();

    const Scene &                               scene;
    const RunOptions &                          options;
    unsigned int                                dim;
    MPI_Comm                                    comm;
    bool                                        root;
    std::chrono::steady_clock::time_point       start;
    std::string                                 folder;
    std::unique_ptr<dealii::ConditionalOStream> screen;
    std::unique_ptr<dealii::TimerOutput>        timers;
    std::unique_ptr<ScreenLog>                  screen_log;
    JsonValue                                   record;

    double
    wall_seconds() const;

    /** Write the scene as given and its effective parameters; name them in summary.json. */
    void
    keep_run_record();
  };
} // namespace ember
