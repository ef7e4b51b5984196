#pragma once

#include <deal.II/base/mpi.h>
#include <deal.II/lac/vector.h>

#include <ember/base/json_writer.h>
#include <ember/kinetics/reaction_model.h>

#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace ember
{
  class Scene;

  /**
   * Solve the small dense system A x = b (@p n x @p n, row-major; A is
   * overwritten, x replaces b) by Gaussian elimination with partial
   * pivoting; false if A is singular. The per-point Newton blocks of the
   * chemistry integrators are this small.
   */
  bool
  solve_small_dense(unsigned int n, double *A, double *b);

  /**
   * deal.II 9.4's SUNDIALS::ARKode ignores ARKStepEvolve's error codes in a
   * release build and calls it again from the same state, forever. The
   * callbacks of an integration pass their status through check(): 50
   * failures without a completed step in between, or 20000 internal steps
   * since start(), end the run
   * with a RunError naming @p who and @p remedy instead of a hang.
   */
  class ArkodeStallGuard
  {
  public:
    ArkodeStallGuard(std::string who, std::string remedy);

    /**
     * Internal steps allowed within one time step of the scene; integrators
     * also give it to ARKStepSetMaxNumSteps, whose default (500) would
     * otherwise end a call short of its target without a word.
     */
    static constexpr long max_steps = 20000;

    /** Set ARKODE's own step limit to max_steps (for custom_setup). */
    static void
    configure(void *arkode_memory);

    /** Count steps from now (@p arkode_memory may be null: not yet created). */
    void
    start(void *arkode_memory);

    /** Pass @p status on, or throw when ARKODE is not getting anywhere at @p t. */
    int
    check(int status, void *arkode_memory, double t);

  private:
    std::string  who;
    std::string  remedy;
    unsigned int failures_without_progress = 0;
    long         steps_at_start            = 0;
    long         steps_at_last_failure     = 0;
  };

  /**
   * A batch of independent material points, each an adiabatic reactor
   *     c dT/dt = q(T, Y),   dY/dt = r(T, Y),
   * advanced together over an interval. The state vector holds, point after
   * point, T followed by the n_species() mass fractions.
   *
   * The default integrator is SUNDIALS ARKODE (deal.II's SUNDIALS::ARKode,
   * implicit, adaptive order and step). The points are uncoupled, so the
   * Newton matrix I - gamma J is block diagonal; each (1+m) x (1+m) block is
   * solved directly, and the cost of a Newton iteration grows linearly with
   * the number of points. The alternative is fixed-step backward Euler with
   * Newton at each point, kept as the baseline that shows what adaptivity
   * and order buy.
   */
  class PointReactors
  {
  public:
    struct Settings
    {
      std::string  method             = "arkode"; ///< "arkode" or "backward euler"
      double       relative_tolerance = 1e-8;
      double       absolute_tolerance = 1e-10;
      unsigned int maximum_order      = 5;
      /** Backward Euler: steps per call of integrate(). */
      unsigned int fixed_steps = 1;
      /**
       * ARKODE: points integrated together, with one adaptive step (0: all).
       * A batch steps as finely as its hottest point needs, so batches keep
       * a runaway from dragging every quiet point of the body along.
       */
      unsigned int points_per_batch = 64;
      /**
       * Above this temperature the rates are held at their value there; a
       * run that stops at ignition uses it to keep the step that crosses
       * the threshold from chasing a runaway to absurd temperatures.
       */
      double temperature_ceiling = std::numeric_limits<double>::max();
      /**
       * Above the ceiling, let the rates die off, exp(-(T - T_c) / (0.05 T_c)),
       * instead of holding them: a field run that stops at ignition then
       * finishes its last step with a bounded hot spot.
       */
      bool quench_above_ceiling = false;

      /** The factor on the rates at @p T and its derivative. */
      double
      rate_factor(double T, double &derivative) const;
    };

    /** Integrator counters, summed over all calls. */
    struct Statistics
    {
      long steps = 0, rhs_evaluations = 0, newton_iterations = 0, linear_iterations = 0,
           error_test_failures = 0, convergence_failures = 0;

      /** The counters as summary.json's "arkode" object. */
      JsonValue
      to_json() const;
      /** One line for the log. */
      std::string
      to_string() const;
      /** Sum over the ranks of @p comm. */
      Statistics
      sum(MPI_Comm comm) const;
      /** The counters in order (steps first), and back (a checkpoint keeps them). */
      std::vector<double>
      to_values() const;
      static Statistics
      from_values(const std::vector<double> &values);
    };

    /**
     * The integrator settings of the scene's Chemistry section: Integrator,
     * Backward Euler steps and the ARKODE subsection (no temperature ceiling).
     */
    static Settings
    settings_of_scene(const Scene &scene);

    PointReactors(const ReactionModel &model, const Settings &settings);

    /** Values per point: 1 + n_species(). */
    unsigned int
    stride() const;

    /**
     * Advance every point of @p state from @p t0 to @p t1. @p specific_heat
     * is c (J/(kg K)). Throws RunError with the hottest point's state if the
     * integrator cannot proceed or the result is not physical.
     */
    void
    integrate(dealii::Vector<double> &state, double t0, double t1, double specific_heat);

    const Statistics &
    statistics() const;
    /** Go on counting from @p statistics (a resumed run). */
    void
    continue_counting_from(const Statistics &statistics);

  private:
    const ReactionModel &model;
    Settings             settings;
    Statistics           counters;

    void
    integrate_arkode(dealii::Vector<double> &state, double t0, double t1, double c);
    void
    integrate_backward_euler(dealii::Vector<double> &state, double t0, double t1, double c);

    /**
     * The (1+m) x (1+m) Jacobian of one point's right-hand side at @p y
     * (row-major), rates held above the ceiling.
     */
    void
    point_jacobian(const double *y, double c, double *J) const;
    /** Solve the block-diagonal Newton system (I - gamma J) x = b; false if a block is singular. */
    bool
    solve_newton_blocks(const std::vector<double> &blocks, double gamma, const dealii::Vector<double> &b,
                        dealii::Vector<double> &x) const;
    /** Add the counters of the ARKODE integrator at @p memory. */
    void
    add_counters(void *memory);
    /** One point's right-hand side; false if it is not finite. */
    bool
    point_rhs(const double *y, double c, double *f) const;
  };
} // namespace ember
