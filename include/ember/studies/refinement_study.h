#pragma once

#include <deal.II/base/mpi.h>

#include <ember/simulation.h>

namespace ember
{
  class Scene;

  /**
   * Whether the scene asks for a study of refinements (Verification/
   * Refinement cycles > 1, or an exact solution to measure errors against).
   */
  bool
  wants_refinement_study(const Scene &scene);

  /**
   * The scene run once a cycle, refining the mesh (and/or halving the time
   * step) each time; with an exact solution, the errors of the verified
   * physics' field after each cycle, their rates and what each cycle cost
   * (convergence.csv, the table on screen, summary.json), and the check of
   * Verification/Expected rates. Only the last cycle writes fields and the
   * time series. Errors are thrown after summary.json records them.
   */
  template <int dim>
  void
  run_refinement_study(const Scene &scene, const RunOptions &options, MPI_Comm comm);
} // namespace ember
