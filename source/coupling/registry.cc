#include <ember/base/input_error.h>
#include <ember/base/scene.h>
#include <ember/coupling/registry.h>

#include <algorithm>
#include <cctype>

namespace ember
{
  namespace
  {
    /** The parameter section of the coupling @p name: "heat and chemistry" -> "Coupling/Heat and chemistry". */
    std::string
    section_of(const std::string &name)
    {
      std::string section = name;
      section[0]          = static_cast<char>(std::toupper(section[0]));
      return "Coupling/" + section;
    }
  } // namespace

  std::vector<std::string>
  split_coupling_joins(const std::string &joins)
  {
    std::vector<std::string> names;
    std::string              current;
    for (const char c : joins + ",")
      if (c == ',')
        {
          if (!trim(current).empty())
            names.push_back(trim(current));
          current.clear();
        }
      else
        current += c;
    return names;
  }

  CouplingRegistry &
  CouplingRegistry::instance()
  {
    static CouplingRegistry registry;
    return registry;
  }

  void
  CouplingRegistry::add(const std::string &name, Entry entry)
  {
    if (registered.count(name) > 0)
      throw std::logic_error("coupling '" + name + "' registered twice");
    registered.emplace(name, std::move(entry));
  }

  const std::map<std::string, CouplingRegistry::Entry> &
  CouplingRegistry::entries() const
  {
    return registered;
  }

  void
  CouplingRegistry::declare_parameters(dealii::ParameterHandler &prm) const
  {
    prm.enter_subsection("Coupling");
    for (const auto &[name, entry] : registered)
      entry.declare_parameters(prm);
    prm.leave_subsection();
  }

  void
  CouplingRegistry::check_scene(const Scene &scene, const std::vector<std::string> &enabled) const
  {
    for (const auto &[name, entry] : registered)
      {
        const std::string set_path = scene.first_set_under(section_of(name) + "/");
        if (set_path.empty())
          continue;
        for (const std::string &physics : entry.joins)
          if (std::find(enabled.begin(), enabled.end(), physics) == enabled.end())
            {
              std::string joins;
              for (std::size_t i = 0; i < entry.joins.size(); ++i)
                joins += (i == 0 ? "" : (i + 1 == entry.joins.size() ? " and " : ", ")) + entry.joins[i];
              scene.fail(set_path,
                         "the coupling '" + name + "' joins " + joins + ", and " + physics +
                           " is not enabled (Physics/Enabled = " + scene.get("Physics/Enabled") + ")");
            }
      }
  }

  template <int dim>
  std::vector<std::unique_ptr<Coupling<dim>>>
  CouplingRegistry::create_all(const SimulationContext<dim> &context, const std::vector<Physics<dim> *> &physics) const
  {
    std::vector<std::unique_ptr<Coupling<dim>>> built;
    for (const auto &[name, entry] : registered)
      {
        JoinedPhysics<dim> joined;
        for (const std::string &wanted : entry.joins)
          for (Physics<dim> *p : physics)
            if (p->name() == wanted)
              joined[wanted] = p;
        if (joined.size() != entry.joins.size())
          continue;
        std::unique_ptr<Coupling<dim>> coupling;
        if constexpr (dim == 2)
          coupling = entry.create_2d(context, joined);
        else
          coupling = entry.create_3d(context, joined);
        if (coupling)
          built.push_back(std::move(coupling));
      }
    return built;
  }

  template std::vector<std::unique_ptr<Coupling<2>>>
  CouplingRegistry::create_all<2>(const SimulationContext<2> &, const std::vector<Physics<2> *> &) const;
  template std::vector<std::unique_ptr<Coupling<3>>>
  CouplingRegistry::create_all<3>(const SimulationContext<3> &, const std::vector<Physics<3> *> &) const;
} // namespace ember
