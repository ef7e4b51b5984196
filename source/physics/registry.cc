#include <ember/base/input_error.h>
#include <ember/physics/registry.h>

namespace ember
{
  PhysicsRegistry &
  PhysicsRegistry::instance()
  {
    static PhysicsRegistry registry;
    return registry;
  }

  void
  PhysicsRegistry::add(const std::string &name, Entry entry)
  {
    if (registered.count(name) > 0)
      throw std::logic_error("physics '" + name + "' registered twice");
    registered.emplace(name, std::move(entry));
  }

  const std::map<std::string, PhysicsRegistry::Entry> &
  PhysicsRegistry::entries() const
  {
    return registered;
  }

  std::string
  PhysicsRegistry::names(const std::string &separator) const
  {
    std::string list;
    for (const auto &[name, entry] : registered)
      list += (list.empty() ? "" : separator) + name;
    return list;
  }

  std::string
  PhysicsRegistry::providers_of(const std::string &field) const
  {
    std::string list;
    for (const auto &[name, entry] : registered)
      for (const auto &provided : entry.provided_fields)
        if (provided == field)
          list += (list.empty() ? "" : ", ") + name;
    return list;
  }

  void
  PhysicsRegistry::declare_parameters(dealii::ParameterHandler &prm) const
  {
    for (const auto &[name, entry] : registered)
      entry.declare_parameters(prm);
  }

  template <int dim>
  std::unique_ptr<Physics<dim>>
  PhysicsRegistry::create(const std::string &name, const SimulationContext<dim> &context) const
  {
    const auto entry = registered.find(name);
    if (entry == registered.end())
      throw InputError("unknown physics '" + name + "' (known: " + names() + ")");
    if constexpr (dim == 2)
      return entry->second.create_2d(context);
    else
      return entry->second.create_3d(context);
  }

  template std::unique_ptr<Physics<2>>
  PhysicsRegistry::create<2>(const std::string &, const SimulationContext<2> &) const;
  template std::unique_ptr<Physics<3>>
  PhysicsRegistry::create<3>(const std::string &, const SimulationContext<3> &) const;
} // namespace ember
