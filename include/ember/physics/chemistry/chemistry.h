#pragma once

#include <deal.II/lac/vector.h>

#include <ember/physics/chemistry/reaction_model.h>
#include <ember/physics/physics.h>

#include <memory>

namespace ember
{
  /**
   * Arrhenius chemistry integrated by SUNDIALS ARKODE (deal.II's
   * SUNDIALS::ARKode wrapper: implicit, adaptive, Newton with the exact
   * Jacobian of the point system).
   *
   * This first version is the adiabatic, uniform-temperature case (heat
   * disabled): c dT/dt = q(T, lambda), d lambda/dt = r(T, lambda), one point,
   * no mesh solve. Coupling to `heat` (reaction heat as its source, state at
   * quadrature points) is not yet available and is refused with a message.
   * Ignition (T above "Ignition temperature") stops the run; its time is
   * located to a fraction of the time step by re-integrating the last step
   * in finer pieces.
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
    bool
    is_transient() const override;
    void
    initialize(double start_time) override;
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
    double                 specific_heat;
    double                 initial_temperature;
    double                 ignition_temperature;
    double                 relative_tolerance;
    double                 absolute_tolerance;
    unsigned int           maximum_order;

    /** (T, lambda). */
    dealii::Vector<double> state;
    double                 time = 0;
    double                 ignition_time = -1;

    struct Statistics
    {
      long steps = 0, rhs_evaluations = 0, newton_iterations = 0, linear_iterations = 0,
           error_test_failures = 0, convergence_failures = 0;
    } statistics;

    /** Integrate @p y from @p t0 to @p t1 with a fresh ARKODE run, adding to the statistics. */
    void
    integrate(dealii::Vector<double> &y, double t0, double t1);
  };
} // namespace ember
