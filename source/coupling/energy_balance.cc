#include <ember/base/input_error.h>
#include <ember/coupling/energy_balance.h>
#include <ember/fields/field_store.h>
#include <ember/fields/thermal_field.h>
#include <ember/io/state_archive.h>

#include <cmath>
#include <sstream>

namespace ember
{
  template <int dim>
  EnergyBalance<dim>::EnergyBalance(const SimulationContext<dim> &context)
    : context(context)
  {
    temperature = context.fields.template find<ThermalField<dim>>(fields::temperature, "energy balance");
  }

  template <int dim>
  void
  EnergyBalance<dim>::initialize()
  {
    if (temperature != nullptr)
      initial_content = temperature->content();
  }

  template <int dim>
  void
  EnergyBalance<dim>::write_results(JsonValue &results) const
  {
    if (temperature == nullptr || !temperature->evolves_in_time() || temperature->energy_ledger().empty())
      return;
    const double gain  = temperature->content() - initial_content;
    double       given = 0, scale = 0;
    std::ostringstream s;
    s << "  energy balance: heat content gain " << gain << " J =";
    for (const auto &[contributor, energy] : temperature->energy_ledger())
      {
        s << (given == 0 && scale == 0 ? " " : " + ") << contributor << " " << energy << " J";
        given += energy;
        scale += std::abs(energy);
      }
    results["heat_content_gain"] = gain;
    if (!temperature->unbooked().empty())
      {
        context.log << s.str() << " (not checked: " << temperature->unbooked() << ")" << std::endl;
        return;
      }
    const double error = std::abs(gain - given) / std::max(scale, 1e-300);
    results["coupled_energy_balance_error"] = error;
    s << " (relative difference " << error << ")";
    if (!temperature->not_conservative().empty())
      {
        context.log << s.str() << ", not enforced: " << temperature->not_conservative() << std::endl;
        return;
      }
    context.log << s.str() << std::endl;
    if (scale > 0 && !(error <= 1e-6))
      throw RunError("energy balance: the temperature field gained " + std::to_string(gain) + " J, but " +
                     std::to_string(given) + " J entered it");
  }

  template <int dim>
  void
  EnergyBalance<dim>::save_state(StateArchive &archive) const
  {
    archive.put_value("energy balance/initial content", initial_content);
  }

  template <int dim>
  void
  EnergyBalance<dim>::load_state(const StateArchive &archive)
  {
    initial_content = archive.get_value("energy balance/initial content");
  }

  template class EnergyBalance<2>;
  template class EnergyBalance<3>;
} // namespace ember
