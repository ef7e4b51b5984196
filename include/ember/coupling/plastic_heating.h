#pragma once

#include <deal.II/base/parameter_handler.h>

#include <ember/coupling/coupling.h>
#include <ember/discretization/quadrature_point_state.h>

#include <memory>

namespace ember
{
  template <int dim>
  class ThermalField;

  /**
   * Mechanics and heat: after every mechanics step, the heat its points
   * dissipated (the Taylor-Quinney share of the plastic work and all of the
   * shock viscosity's work, fields::dissipated_heat) enters heat's
   * temperature field by energy-conserving projection; mechanics reads the
   * field back at the end of the step. The coupling books the heat it handed
   * over (plastic_heat, of which viscous_heat) in the field's ledger.
   *
   * Heat must be transient: a steady field cannot take heat step by step.
   */
  template <int dim>
  class PlasticHeating : public Coupling<dim>
  {
  public:
    static void
    declare_parameters(dealii::ParameterHandler &prm);
    static std::unique_ptr<Coupling<dim>>
    create(const SimulationContext<dim> &context, const JoinedPhysics<dim> &physics);

    explicit PlasticHeating(const SimulationContext<dim> &context);

    std::string
    name() const override;
    void
    connect() override;
    std::string
    transfers_after() const override;
    void
    transfer(double time, double time_step) override;
    std::string
    describe_step() const override;
    void
    write_results(JsonValue &results) const override;
    void
    save_state(StateArchive &archive) override;
    void
    load_state(const StateArchive &archive) override;

  private:
    const SimulationContext<dim> &context;
    ThermalField<dim> *           temperature     = nullptr;
    const QuadraturePointState *  dissipated_heat = nullptr;
    /** Heat handed to the field (J), and the part of it the shock viscosity did. */
    double heat_given   = 0;
    double viscous_heat = 0;
  };
} // namespace ember
