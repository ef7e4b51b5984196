#pragma once

#include <deal.II/base/parameter_handler.h>

#include <ember/coupling/coupling.h>

#include <memory>

namespace ember
{
  /**
   * The coupling of heat and chemistry, registered once: which class joins
   * them depends on the scene. Steady heat gives the Frank-Kamenetskii
   * problem (SteadyThermalChemistry); transient heat the step of
   * Coupling/Heat and chemistry/Scheme: strang (HeatChemistrySplitting) or
   * monolithic (MonolithicThermalChemistry).
   */
  template <int dim>
  struct ThermalChemicalCoupling
  {
    static void
    declare_parameters(dealii::ParameterHandler &prm);

    static std::unique_ptr<Coupling<dim>>
    create(const SimulationContext<dim> &context, const JoinedPhysics<dim> &physics);
  };
} // namespace ember
