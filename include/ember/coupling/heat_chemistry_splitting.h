#pragma once

#include <ember/coupling/coupling.h>
#include <ember/discretization/quadrature_point_state.h>

namespace ember
{
  template <int dim>
  class ThermalField;

  /**
   * Heat and chemistry by Strang splitting (Coupling/Heat and chemistry/
   * Scheme = strang): each step is conduction over dt/2, every reacting
   * point adiabatic over dt from the field's temperature, its reaction heat
   * (fields::reaction_heat) projected onto the field, and conduction over
   * dt/2 again. Second order in the step for smooth solutions; the reaction
   * heat it hands over is booked in the field's ledger (chemical_heat).
   */
  template <int dim>
  class HeatChemistrySplitting : public Coupling<dim>
  {
  public:
    HeatChemistrySplitting(const SimulationContext<dim> &context, const JoinedPhysics<dim> &physics);

    std::string
    name() const override;
    void
    connect() override;
    std::vector<std::string>
    takes_over() const override;
    void
    advance(double time, double time_step) override;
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
    Physics<dim> &                heat;
    Physics<dim> &                chemistry;
    ThermalField<dim> *           temperature   = nullptr;
    const QuadraturePointState *  reaction_heat = nullptr;
    double                        released      = 0;
  };
} // namespace ember
