#include <ember/coupling/heat_chemistry_splitting.h>
#include <ember/fields/field_store.h>
#include <ember/fields/thermal_field.h>
#include <ember/io/state_archive.h>

namespace ember
{
  template <int dim>
  HeatChemistrySplitting<dim>::HeatChemistrySplitting(const SimulationContext<dim> &context,
                                                      const JoinedPhysics<dim> &    physics)
    : context(context)
    , heat(*physics.at("heat"))
    , chemistry(*physics.at("chemistry"))
  {}

  template <int dim>
  std::string
  HeatChemistrySplitting<dim>::name() const
  {
    return "heat and chemistry";
  }

  template <int dim>
  void
  HeatChemistrySplitting<dim>::connect()
  {
    temperature   = &context.fields.template get<ThermalField<dim>>(fields::temperature, name());
    reaction_heat = &context.fields.template get<QuadraturePointState>(fields::reaction_heat, name());
  }

  template <int dim>
  std::vector<std::string>
  HeatChemistrySplitting<dim>::takes_over() const
  {
    return {"heat", "chemistry"};
  }

  template <int dim>
  void
  HeatChemistrySplitting<dim>::advance(const double t, const double dt)
  {
    heat.advance(t, dt / 2);
    chemistry.advance(t, dt);
    released += temperature->add_heat(*reaction_heat, 0, "reaction heat");
    heat.advance(t + dt / 2, dt / 2);
  }

  template <int dim>
  std::string
  HeatChemistrySplitting<dim>::describe_step() const
  {
    return "Strang splitting: heat dt/2, chemistry dt (its reaction heat into the field), heat dt/2";
  }

  template <int dim>
  void
  HeatChemistrySplitting<dim>::save_state(StateArchive &archive)
  {
    archive.put_value(name() + "/released", released);
  }

  template <int dim>
  void
  HeatChemistrySplitting<dim>::load_state(const StateArchive &archive)
  {
    released = archive.get_value(name() + "/released");
  }

  template <int dim>
  void
  HeatChemistrySplitting<dim>::write_results(JsonValue &results) const
  {
    results["chemical_heat"] = released;
  }

  template class HeatChemistrySplitting<2>;
  template class HeatChemistrySplitting<3>;
} // namespace ember
