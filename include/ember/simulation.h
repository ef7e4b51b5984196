#pragma once

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <ember/base/json_writer.h>

#include <string>

namespace ember
{
  class Scene;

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

  /** The output folder: --output-dir, else Output/Directory, else output/<scene>. */
  std::string
  output_directory(const Scene &scene, const RunOptions &options);

  /**
   * The head of summary.json: version, scene, dimension, physics, method,
   * ranks and output folder (what a run, or a study of runs, ran).
   */
  JsonValue
  summary_header(const Scene &scene, unsigned int dim, MPI_Comm comm, const std::string &directory);

  /** Declare every parameter of Ember: global sections and each registered physics. */
  void
  declare_all_parameters(dealii::ParameterHandler &prm);

  /**
   * Build the physics the scene enables, run them over the clock (or solve
   * them once when nothing is transient), for each cycle of a convergence
   * study, and write the output and summary.json. Errors are thrown
   * (InputError, RunError) after summary.json records them.
   */
  template <int dim>
  RunOutcome
  run_scene(const Scene &scene, const RunOptions &options, MPI_Comm mpi_communicator);

  /**
   * What the ember executable runs: the scene once (run_scene), or, for a
   * study that needs many runs of it (Chemistry/Criticality/Search =
   * transient), that study. Returns 0 on success.
   */
  template <int dim>
  int
  run_simulation(const Scene &scene, const RunOptions &options, MPI_Comm mpi_communicator);
} // namespace ember
