#pragma once

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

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
  };

  /** Declare every parameter of Ember: global sections and each registered physics. */
  void
  declare_all_parameters(dealii::ParameterHandler &prm);

  /**
   * Build the physics the scene enables, run them over the clock (or solve
   * them once when nothing is transient), for each cycle of a convergence
   * study, and write the output and summary.json. Returns 0 on success;
   * errors are thrown (InputError, RunError) after summary.json records them.
   */
  template <int dim>
  int
  run_simulation(const Scene &scene, const RunOptions &options, MPI_Comm mpi_communicator);
} // namespace ember
