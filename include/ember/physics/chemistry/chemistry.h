#pragma once

#include <deal.II/base/point.h>
#include <deal.II/lac/vector.h>

#include <ember/discretization/quadrature_point_state.h>
#include <ember/kinetics/ignition.h>
#include <ember/kinetics/point_reactors.h>
#include <ember/kinetics/reaction_model.h>
#include <ember/kinetics/reactor_states.h>
#include <ember/physics/physics.h>

#include <memory>

namespace ember
{
  template <int dim>
  class ThermalField;

  /**
   * Arrhenius chemistry (zero-order, one-step or multi-step mechanisms) at
   * material points, each an adiabatic reactor over a step,
   *   c dT/dt = q(T, Y),  dY/dt = r(T, Y),
   * integrated by SUNDIALS ARKODE (or fixed-step backward Euler).
   *
   * The points: without a temperature field, one point when the initial
   * temperature is uniform (no mesh work at all), otherwise the quadrature
   * points of the scene's basis; with a temperature field (heat enabled), the
   * same points, whose temperature is read from the field at the start of
   * each advance and at the end of each step, and whose reaction heat is
   * published (fields::reaction_heat) for a coupling to give to the field.
   * How conduction and reaction share a step (Strang splitting, one
   * monolithic system, the steady Frank-Kamenetskii problem) is the
   * heat-and-chemistry coupling's business, not this class'.
   *
   * Ignition (temperature or heating rate above a threshold) stops the run
   * and records when and where it happened (fields::ignition).
   */
  template <int dim>
  class Chemistry : public Physics<dim>
  {
  public:
    static void
    declare_parameters(dealii::ParameterHandler &prm);
    static std::vector<std::string>
    provided_fields();
    static std::vector<FieldRequirement>
    required_fields(const std::set<std::string> &fields_of_others);

    explicit Chemistry(const SimulationContext<dim> &context);
    ~Chemistry() override;

    std::string
    name() const override;
    bool
    needs_basis() const override;
    void
    setup() override;
    void
    publish() override;
    void
    connect() override;
    bool
    is_transient() const override;
    StepKind
    step_kind() const override;
    std::string
    describe_step() const override;
    void
    initialize(double start_time) override;
    void
    advance(double time, double time_step) override;
    void
    end_step(double old_time, double new_time) override;
    bool
    wants_to_stop() const override;
    dealii::types::global_dof_index
    n_unknowns() const override;
    std::vector<MonitoredValue>
    monitored_values(const Probes<dim> *probes) const override;
    /** The step counter of the points' integrator (a time-series counter). */
    void
    add_integrator_steps(std::vector<MonitoredValue> &values) const;
    void
    write_results(JsonValue &results) const override;
    void
    save_state(StateArchive &archive) const override;
    void
    load_state(const StateArchive &archive) override;

  private:
    SimulationContext<dim>         context;
    ReactionModel                  model;
    double                         specific_heat;
    /** rho c, with a temperature field: the reaction heat as energy density. */
    double                         rho_c = 0;
    double                         ignition_temperature;
    double                         ignition_heating_rate;
    PointReactors::Settings        settings;
    std::unique_ptr<PointReactors> reactors;

    /** Whether heat provides the temperature of the points (else each point heats itself). */
    bool with_temperature_field;
    /** ... the field, found at connect(). */
    const ThermalField<dim> *temperature = nullptr;
    /** One adiabatic point, no mesh (uniform initial temperature, no temperature field). */
    bool uniform = false;
    /** Whether advance() ever ran (a coupling may integrate the points itself). */
    bool integrated = false;

    /** T and the mass fractions at every point. */
    ReactorStates state;
    /** Heat released at each point over the last advance (J/m^3), with a temperature field. */
    QuadraturePointState reaction_heat;
    /** Where each point is (the ignition location) and its weight (means). */
    std::vector<dealii::Point<dim>> positions;
    std::vector<double>             weights;

    double         initial_uniform_temperature = 0;
    IgnitionRecord ignition;
    double         previous_peak = 0;

    /** The points' temperature from the field. */
    void
    read_temperature();
    /** The heat each point released since @p before (its temperatures then), as J/m^3. */
    void
    publish_reaction_heat(const std::vector<double> &before);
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
    /** The uniform point against the closed forms of the adiabatic explosion. */
    void
    write_adiabatic_checks(JsonValue &results) const;
  };
} // namespace ember
