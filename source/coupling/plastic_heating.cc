#include <ember/base/scene.h>
#include <ember/coupling/plastic_heating.h>
#include <ember/coupling/registry.h>
#include <ember/discretization/discretization.h>
#include <ember/fields/field_store.h>
#include <ember/fields/thermal_field.h>
#include <ember/io/state_archive.h>

namespace ember
{
  template <int dim>
  void
  PlasticHeating<dim>::declare_parameters(dealii::ParameterHandler &)
  {}

  template <int dim>
  std::unique_ptr<Coupling<dim>>
  PlasticHeating<dim>::create(const SimulationContext<dim> &context, const JoinedPhysics<dim> &physics)
  {
    if (!physics.at("heat")->is_transient())
      context.scene.fail("Heat/Time integration",
                         "mechanics hands heat its dissipated heat every step: heat must be transient");
    return std::make_unique<PlasticHeating<dim>>(context);
  }

  template <int dim>
  PlasticHeating<dim>::PlasticHeating(const SimulationContext<dim> &context)
    : context(context)
  {}

  template <int dim>
  std::string
  PlasticHeating<dim>::name() const
  {
    return "plastic heating";
  }

  template <int dim>
  void
  PlasticHeating<dim>::connect()
  {
    temperature     = &context.fields.template get<ThermalField<dim>>(fields::temperature, name());
    dissipated_heat = &context.fields.template get<QuadraturePointState>(fields::dissipated_heat, name());
  }

  template <int dim>
  std::string
  PlasticHeating<dim>::transfers_after() const
  {
    return "mechanics";
  }

  template <int dim>
  void
  PlasticHeating<dim>::transfer(double, double)
  {
    dealii::TimerOutput::Scope scope(context.timer, "plastic heating: transfer");
    heat_given += temperature->add_heat(*dissipated_heat, 0, "plastic heat");
    viscous_heat += context.discretization.integral(*dissipated_heat, 1);
  }

  template <int dim>
  std::string
  PlasticHeating<dim>::describe_step() const
  {
    return "mechanics' dissipated heat into heat's field (projection)";
  }

  template <int dim>
  void
  PlasticHeating<dim>::save_state(StateArchive &archive)
  {
    archive.put_value(name() + "/heat given", heat_given);
    archive.put_value(name() + "/viscous heat", viscous_heat);
  }

  template <int dim>
  void
  PlasticHeating<dim>::load_state(const StateArchive &archive)
  {
    heat_given   = archive.get_value(name() + "/heat given");
    viscous_heat = archive.get_value(name() + "/viscous heat");
  }

  template <int dim>
  void
  PlasticHeating<dim>::write_results(JsonValue &results) const
  {
    // All of it: the plastic share and the viscous work.
    results["plastic_heat"] = heat_given;
    results["viscous_heat"] = viscous_heat;
  }

  template class PlasticHeating<2>;
  template class PlasticHeating<3>;

  EMBER_REGISTER_COUPLING(PlasticHeating,
                          "plastic heating",
                          "mechanics, heat",
                          "Mechanics' dissipated heat (plastic work, shock viscosity) into heat's "
                          "temperature field every step; the material sees the field.")
} // namespace ember
