#pragma once

#include <ember/coupling/coupling.h>
#include <ember/fields/point_heat_source.h>

namespace ember
{
  class ReactionModel;
  template <int dim>
  class ThermalField;

  /**
   * Steady heat and zero-order chemistry: the Frank-Kamenetskii problem
   *   -div(k grad T) = rho dH Z exp(-Ta / T)   (or its exponential approximation),
   * solved by heat's Newton iteration with this coupling's reaction heat as
   * a temperature-dependent source (fields::heat_source).
   *
   * With Chemistry/Criticality/Search = steady it bisects delta between
   * Lower and Upper on the existence of a steady solution, each trial
   * warm-started from the last solution found, and reports the critical
   * delta_c against the reference of the body's shape.
   */
  template <int dim>
  class SteadyThermalChemistry : public Coupling<dim>, public PointHeatSource<dim>
  {
  public:
    using typename PointHeatSource<dim>::cell_iterator;

    SteadyThermalChemistry(const SimulationContext<dim> &context, const JoinedPhysics<dim> &physics);

    std::string
    name() const override;
    void
    publish() override;
    void
    connect() override;
    std::vector<std::string>
    takes_over() const override;
    void
    solve_steady() override;
    std::string
    describe_step() const override;
    void
    write_results(JsonValue &results) const override;
    void
    save_state(StateArchive &archive) override;
    void
    load_state(const StateArchive &archive) override;

    /** rho q(T) of the zero-order model and its derivative, scaled for the search. */
    void
    evaluate(const cell_iterator &      cell,
             const std::vector<double> &temperature,
             std::vector<double> &      q,
             std::vector<double> &      dq_dT) const override;

  private:
    const SimulationContext<dim> &context;
    Physics<dim> &                heat;
    const ReactionModel *         model       = nullptr;
    ThermalField<dim> *           temperature = nullptr;
    bool                          search;
    /** rho and k of the material. */
    double rho;
    double k;
    /** The source is the model's times this (delta / delta of the scene). */
    double source_scale = 1;
    double delta_c      = -1;
    double theta_max_c  = -1;

    /** delta of the scene's data (Frank-Kamenetskii reference temperature as ambient). */
    double
    scene_delta() const;
    /** Whether heat finds a steady temperature with the source scaled to @p delta. */
    bool
    steady_solution_exists(double delta);
    /** Bisect delta on the existence of a steady solution. */
    void
    search_critical_delta();
    /** theta_max = Ta (T_max - T_a) / T_a^2 of the current field. */
    double
    peak_theta() const;
  };
} // namespace ember
