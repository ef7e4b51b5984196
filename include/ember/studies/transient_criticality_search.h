#pragma once

#include <deal.II/base/mpi.h>

#include <ember/simulation.h>

namespace ember
{
  class Scene;
  class ReactionModel;

  /**
   * The checks both criticality searches (steady and transient) make: a
   * bracket Lower < Upper, a positive Size and tolerance, zero-order kinetics.
   */
  void
  check_criticality_bracket(const Scene &scene, const ReactionModel &model);

  /**
   * The Frank-Kamenetskii critical bath temperature found the way an
   * experiment finds it (Chemistry/Criticality/Search = transient): run the
   * transient heat-chemistry scene with the body starting at, and held at,
   * a bath temperature T, and bisect T between a run that settles (no
   * ignition through End time) and one that runs away (the ignition
   * criterion stops it).
   *
   * Each trial is the scene itself, re-read with the overrides
   *   Heat/Initial temperature = Heat/Fixed temperature = Heat/Ambient temperature = T
   * (and Chemistry/Frank-Kamenetskii reference temperature = T when the scene
   * uses the exponential approximation), run quietly into
   * <output>/trials/<n>/. The critical temperature T_c is the middle of the
   * final bracket; delta(T_c) is the critical delta this discretization and
   * this time window give, compared with the reference delta_c of the
   * geometry, and T_c with the formula's critical temperature.
   *
   * A run just above criticality passes a bottleneck whose length grows as
   * (delta/delta_c - 1)^(-1/2); End time bounds how close to criticality a
   * runaway can still be seen, so it biases T_c upward. The log reports the
   * longest ignition time observed to make that visible.
   */
  /** Whether the scene asks for it (chemistry enabled, Chemistry/Criticality/Search = transient). */
  bool
  wants_transient_criticality_search(const Scene &scene);

  template <int dim>
  int
  search_transient_criticality(const Scene &scene, const RunOptions &options, MPI_Comm comm);
} // namespace ember
