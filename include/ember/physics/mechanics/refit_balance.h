#pragma once

#include <mpi.h>

#include <vector>

namespace ember
{
  /** What restore_momentum_and_kinetic_energy did to one velocity component. */
  struct RefitBalance
  {
    /** The factor the entries' spread about their mean velocity was scaled by. */
    double scale = 1;
    /** The lumped kinetic energy the capped scale could not restore (J; new minus old, over all ranks). */
    double unrestored = 0;
  };

  /**
   * A refit after a cut (Mechanics::refit_coefficients) keeps the velocity
   * at the particles whose shapes changed, u_new(X_J) = u_old(X_J), but the
   * explicit scheme's energy is the lumped kinetic energy of the
   * coefficients, sum m_k v_k^2 / 2: collocation alone moved it by 10 to
   * 15 J, 0.3% of the initial energy, at a cut event of the 2d copper bar at
   * 1000 m/s (doc/mechanics.md, "Failure and separation").
   * This restores both the lumped momentum sum m_k v_k and that energy over
   * the refitted @p entries (indices into @p mass and @p v, this rank's
   * share; @p before their velocities before the refit, in the same order),
   * leaving the velocity field as close to the collocation as two numbers
   * allow: the entries are shifted by one velocity so that their momentum
   * is the old one, and their spread about that mean velocity is scaled by
   * s = sqrt(old spread energy / new spread energy). A scale past
   * @p max_scale (or a new spread of zero) is capped; what it leaves is
   * returned, and the caller's energy account shows it. Collective over
   * @p comm.
   */
  RefitBalance
  restore_momentum_and_kinetic_energy(MPI_Comm                         comm,
                                      const std::vector<double> &      mass,
                                      const std::vector<unsigned int> &entries,
                                      const std::vector<double> &      before,
                                      std::vector<double> &            v,
                                      double                           max_scale);
} // namespace ember
