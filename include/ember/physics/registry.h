#pragma once

#include <deal.II/base/parameter_handler.h>

#include <ember/physics/physics.h>

#include <functional>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

namespace ember
{
  /**
   * Every physics Ember knows, by name. A physics joins with one line in its
   * .cc file,
   *
   *   EMBER_REGISTER_PHYSICS(HeatConduction, "heat", "Heat conduction ...");
   *
   * where HeatConduction<dim> has static declare_parameters(ParameterHandler&),
   * provided_fields() and required_fields(fields_of_others), and a
   * constructor taking a SimulationContext<dim>.
   */
  class PhysicsRegistry
  {
  public:
    template <int dim>
    using Factory = std::function<std::unique_ptr<Physics<dim>>(const SimulationContext<dim> &)>;

    struct Entry
    {
      std::string                                      description;
      std::function<void(dealii::ParameterHandler &)> declare_parameters;
      /** The fields it publishes (names from fields::). */
      std::vector<std::string> provided_fields;
      /** The fields it cannot run without, given those the other enabled physics provide. */
      std::function<std::vector<FieldRequirement>(const std::set<std::string> &)> required_fields;
      Factory<2>                                                                     create_2d;
      Factory<3>                                                                     create_3d;
    };

    static PhysicsRegistry &
    instance();

    void
    add(const std::string &name, Entry entry);

    const std::map<std::string, Entry> &
    entries() const;

    /** The names, separated by @p separator (", " for messages, "|" for a pattern). */
    std::string
    names(const std::string &separator = ", ") const;

    /** The registered physics that provide @p field, comma-separated ("" if none). */
    std::string
    providers_of(const std::string &field) const;

    /** Declare every registered physics' parameters. */
    void
    declare_parameters(dealii::ParameterHandler &prm) const;

    template <int dim>
    std::unique_ptr<Physics<dim>>
    create(const std::string &name, const SimulationContext<dim> &context) const;

  private:
    std::map<std::string, Entry> registered;
  };

  /** Performs the registration of PhysicsClass<2> and PhysicsClass<3>. */
  template <template <int> class PhysicsClass>
  struct PhysicsRegistration
  {
    PhysicsRegistration(const std::string &name, const std::string &description)
    {
      PhysicsRegistry::Entry entry;
      entry.description        = description;
      entry.declare_parameters = &PhysicsClass<2>::declare_parameters;
      entry.provided_fields    = PhysicsClass<2>::provided_fields();
      entry.required_fields    = &PhysicsClass<2>::required_fields;
      entry.create_2d          = [](const SimulationContext<2> &c) {
        return std::unique_ptr<Physics<2>>(new PhysicsClass<2>(c));
      };
      entry.create_3d = [](const SimulationContext<3> &c) {
        return std::unique_ptr<Physics<3>>(new PhysicsClass<3>(c));
      };
      PhysicsRegistry::instance().add(name, std::move(entry));
    }
  };
} // namespace ember

#define EMBER_REGISTER_PHYSICS(classname, name, description)                  \
  namespace                                                                   \
  {                                                                           \
    const ember::PhysicsRegistration<classname> registration_of_##classname( \
      name, description);                                                     \
  }
