#pragma once

#include <deal.II/base/parameter_handler.h>

#include <ember/coupling/coupling.h>

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace ember
{
  class Scene;

  /**
   * Every coupling Ember knows, with the physics it joins. A coupling joins
   * with one line in its .cc file,
   *
   *   EMBER_REGISTER_COUPLING(PlasticHeating, "plastic heating", "mechanics, heat", "...");
   *
   * where PlasticHeating<dim> has static declare_parameters(ParameterHandler&)
   * and a static create(context, joined physics) that returns the coupling
   * (or the variant the scene asks for). The simulation builds every
   * registered coupling whose physics are all enabled.
   *
   * A coupling's parameters live in "Coupling/<Section>"; a scene that sets
   * one while a physics the coupling joins is not enabled is refused.
   */
  class CouplingRegistry
  {
  public:
    template <int dim>
    using Factory =
      std::function<std::unique_ptr<Coupling<dim>>(const SimulationContext<dim> &, const JoinedPhysics<dim> &)>;

    struct Entry
    {
      std::string                                      description;
      std::vector<std::string>                         joins;
      std::function<void(dealii::ParameterHandler &)> declare_parameters;
      Factory<2>                                       create_2d;
      Factory<3>                                       create_3d;
    };

    static CouplingRegistry &
    instance();

    void
    add(const std::string &name, Entry entry);

    const std::map<std::string, Entry> &
    entries() const;

    /** Declare the Coupling section and every coupling's parameters in it. */
    void
    declare_parameters(dealii::ParameterHandler &prm) const;

    /**
     * Refuse a scene that sets a parameter under Coupling/ for a coupling
     * one of whose physics is not among @p enabled.
     */
    void
    check_scene(const Scene &scene, const std::vector<std::string> &enabled) const;

    /** Build every coupling whose physics are all among @p physics. */
    template <int dim>
    std::vector<std::unique_ptr<Coupling<dim>>>
    create_all(const SimulationContext<dim> &context, const std::vector<Physics<dim> *> &physics) const;

  private:
    std::map<std::string, Entry> registered;
  };

  /** Performs the registration of CouplingClass<2> and CouplingClass<3>. */
  template <template <int> class CouplingClass>
  struct CouplingRegistration
  {
    CouplingRegistration(const std::string &name, const std::string &joins, const std::string &description);
  };
} // namespace ember

#define EMBER_REGISTER_COUPLING(classname, name, joins, description)          \
  namespace                                                                   \
  {                                                                           \
    const ember::CouplingRegistration<classname> registration_of_##classname( \
      name, joins, description);                                              \
  }

// The registration helper's body, here so that the macro's users compile it.
namespace ember
{
  std::vector<std::string>
  split_coupling_joins(const std::string &joins);

  template <template <int> class CouplingClass>
  CouplingRegistration<CouplingClass>::CouplingRegistration(const std::string &name,
                                                            const std::string &joins,
                                                            const std::string &description)
  {
    CouplingRegistry::Entry entry;
    entry.description        = description;
    entry.joins              = split_coupling_joins(joins);
    entry.declare_parameters = &CouplingClass<2>::declare_parameters;
    entry.create_2d          = &CouplingClass<2>::create;
    entry.create_3d          = &CouplingClass<3>::create;
    CouplingRegistry::instance().add(name, std::move(entry));
  }
} // namespace ember
