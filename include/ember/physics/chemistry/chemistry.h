#pragma once

#include <deal.II/lac/vector.h>

#include <ember/discretization/quadrature_point_state.h>
#include <ember/physics/chemistry/point_reactors.h>
#include <ember/physics/chemistry/reaction_model.h>
#include <ember/physics/physics.h>

#include <memory>

namespace ember
{
  template <int dim>
  class HeatConduction;
  template <int dim>
  class MonolithicThermalChemistry;
  template <int dim>
  class Mechanics;

  /**
   * Arrhenius chemistry (zero-order, one-step or multi-step mechanisms) with
   * its reaction progress at material points, integrated by SUNDIALS ARKODE.
   *
   * Without `heat`, every point is an adiabatic reactor, c dT/dt = q: one
   * point when the initial temperature is uniform (no mesh solve at all),
   * otherwise the quadrature points of the mesh. With `heat`, the state lives
   * at the quadrature points of heat's basis (FE or CRK alike) and chemistry
   * takes over heat's clock:
   *   strang      conduction dt/2, chemistry dt at every point, conduction dt/2;
   *   monolithic  one implicit ARKODE system for the temperature field and
   *               all reaction progress together.
   * With mechanics too (mechanics, heat, chemistry), mechanics' plastic heat
   * reaches the points through heat's field before chemistry steps; the
   * monolithic integrator restarts from the field every step, and the energy
   * account (heat's gain = plastic + reaction heat) is checked at the end.
   * Mechanics without heat is refused: the reactors would not see its heat.
   * With steady heat it supplies the temperature-dependent source of the
   * Frank-Kamenetskii problem, and can search for the critical delta.
   * Ignition (temperature or heating rate above a threshold) stops the run
   * and records when and where it happened.
   */
  template <int dim>
  class Chemistry : public Physics<dim>
  {
  public:
    static void
    declare_parameters(dealii::ParameterHandler &prm);

    explicit Chemistry(const SimulationContext<dim> &context);
    ~Chemistry() override;

    std::string
    name() const override;
    std::vector<std::string>
    provided_fields() const override;
    void
    setup() override;
    void
    connect(const std::vector<Physics<dim> *> &all) override;
    bool
    is_transient() const override;
    void
    initialize(double start_time) override;
    void
    solve_steady() override;
    void
    advance(double time, double time_step) override;
    bool
    wants_to_stop() const override;
    dealii::types::global_dof_index
    n_unknowns() const override;
    std::vector<std::pair<std::string, double>>
    monitored_values(const std::vector<dealii::Point<dim>> &points) const override;
    void
    write_results(JsonValue &results) const override;

  private:
    SimulationContext<dim> context;
    ReactionModel          model;
    std::string            coupling;
    double                 specific_heat;
    double                 ignition_temperature;
    double                 ignition_heating_rate;
    PointReactors::Settings settings;
    std::unique_ptr<PointReactors> reactors;

    /** Heat, when enabled (its clock is ours). */
    HeatConduction<dim> *heat = nullptr;
    std::unique_ptr<MonolithicThermalChemistry<dim>> monolithic;
    /** Mechanics, when enabled: its plastic heat reaches us through heat's field. */
    const Mechanics<dim> *mechanics = nullptr;
    /** Reaction heat handed to heat's field (J, heat's measure; Strang). */
    double chemical_heat = 0;

    /** One adiabatic point, no mesh (uniform initial temperature, no heat). */
    bool uniform = false;
    /** T and the mass fractions at every point. */
    QuadraturePointState state;
    /** Where each point is (ignition location). */
    std::vector<dealii::Point<dim>> positions;
    /** Quadrature weights (mean values). */
    std::vector<double> weights;

    /** Whether heat is enabled (then the points are heat's quadrature points). */
    bool   with_heat                   = false;
    double initial_uniform_temperature = 0;
    double ignition_time               = -1;
    std::vector<double> ignition_location;
    double              previous_peak = 0;

    // Steady Frank-Kamenetskii criticality (Criticality/Search = steady).
    double delta_c         = -1;
    double theta_max_c     = -1;
    double source_scale    = 1;

    void
    gather_temperature();
    /** With mechanics: peak temperature, and heat's gain against plastic plus reaction heat. */
    void
    write_coupled_energy_account(JsonValue &results) const;
    void
    scatter_increments();
    /** Peak of the ignition measure (T or heating rate) over all points, with its place. */
    double
    peak(dealii::Point<dim> &where) const;
    void
    check_ignition(double t_old, double t_new);
    /** Record ignition at @p t at @p where, and say so in the log. */
    void
    record_ignition(double t, const dealii::Point<dim> &where);
    void
    locate_uniform_ignition(const dealii::Vector<double> &before, double t, double dt);
    void
    search_steady_criticality();
    double
    reference_delta() const;
  };
} // namespace ember
