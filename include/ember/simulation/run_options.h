#pragma once

#include <ember/base/json_writer.h>

#include <memory>
#include <string>

namespace ember
{
  class CheckpointReader;

  /** What the command line adds to a scene. */
  struct RunOptions
  {
    /** --output-dir; empty: the scene's Output/Directory. */
    std::string output_directory;
    /**
     * --deterministic: leave wall-clock times, progress and the timer table
     * out of the screen log (summary.json keeps them), for regression tests.
     */
    bool deterministic = false;
    /** --resume DIR: the checkpoint the run goes on from (checked, its state read); null: a fresh run. */
    std::shared_ptr<const CheckpointReader> resume;
    /** No screen log at all (the trial runs of a study, which logs them itself). */
    bool quiet = false;
  };

  /** How one run of a scene ended, for studies that run a scene many times. */
  struct RunOutcome
  {
    /** Whether a physics' stop criterion (ignition) ended the run before End time. */
    bool stopped_by_physics = false;
    /** The time the run reached. */
    double end_time = 0;
    /** What summary.json holds. */
    JsonValue summary;
  };
} // namespace ember
