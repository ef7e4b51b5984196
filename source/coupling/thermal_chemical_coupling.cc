#include <ember/base/scene.h>
#include <ember/coupling/heat_chemistry_splitting.h>
#include <ember/coupling/monolithic_thermal_chemistry.h>
#include <ember/coupling/registry.h>
#include <ember/coupling/steady_thermal_chemistry.h>
#include <ember/coupling/thermal_chemical_coupling.h>

namespace ember
{
  template <int dim>
  void
  ThermalChemicalCoupling<dim>::declare_parameters(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Heat and chemistry");
    prm.declare_entry("Scheme",
                      "monolithic",
                      dealii::Patterns::Selection("monolithic|strang"),
                      "With transient heat: monolithic integrates the temperature field and the "
                      "reaction progress as one implicit ARKODE system (Newton with a PETSc solve "
                      "of the condensed Jacobian); strang splits each step into conduction dt/2, "
                      "chemistry dt at every point, conduction dt/2. Steady heat always solves the "
                      "Frank-Kamenetskii problem with the reaction heat as source.");
    prm.leave_subsection();
  }

  template <int dim>
  std::unique_ptr<Coupling<dim>>
  ThermalChemicalCoupling<dim>::create(const SimulationContext<dim> &context, const JoinedPhysics<dim> &physics)
  {
    const Scene &scene = context.scene;
    if (!physics.at("heat")->is_transient())
      return std::make_unique<SteadyThermalChemistry<dim>>(context, physics);
    if (scene.get("Chemistry/Criticality/Search") == "steady")
      scene.fail("Chemistry/Criticality/Search", "a steady search needs Heat/Time integration = steady");
    if (scene.get("Coupling/Heat and chemistry/Scheme") == "strang")
      return std::make_unique<HeatChemistrySplitting<dim>>(context, physics);
    return std::make_unique<MonolithicThermalChemistry<dim>>(context);
  }

  template struct ThermalChemicalCoupling<2>;
  template struct ThermalChemicalCoupling<3>;

  EMBER_REGISTER_COUPLING(ThermalChemicalCoupling,
                          "heat and chemistry",
                          "heat, chemistry",
                          "The step of conduction and point chemistry together: Strang splitting or one "
                          "monolithic ARKODE system; with steady heat the Frank-Kamenetskii problem and "
                          "its critical delta.")
} // namespace ember
