#pragma once

#include <deal.II/base/exceptions.h>

#include <ember/base/json_writer.h>

#include <string>
#include <typeindex>
#include <typeinfo>
#include <utility>
#include <vector>

namespace ember
{
  /**
   * The names of what physics and couplings exchange through the FieldStore,
   * with the type each is published as.
   */
  namespace fields
  {
    /** Temperature (K) on the scene's basis: ThermalField<dim>; heat solves for it. */
    inline const std::string temperature = "temperature";
    /**
     * Heat dissipated at the points and not yet given to a temperature field
     * (J/m^3): QuadraturePointState with two components, the heat and the
     * part of it the shock viscosity did; mechanics.
     */
    inline const std::string dissipated_heat = "dissipated heat";
    /** Heat the reactions released at the points over the last step (J/m^3): QuadraturePointState; chemistry. */
    inline const std::string reaction_heat = "reaction heat";
    /** Temperature and mass fractions of the reacting points: ReactorStates; chemistry. */
    inline const std::string reactor_states = "reactor states";
    /** The kinetics the reacting points follow: ReactionModel; chemistry. */
    inline const std::string reaction_model = "reaction model";
    /** When and where the run ignites: IgnitionMonitor; chemistry. */
    inline const std::string ignition = "ignition";
    /** M dT/dt = b(t) - K T of the temperature field: ThermalOperator<dim>; heat. */
    inline const std::string heat_operator = "heat operator";
    /** A volumetric source q(T) for steady heat: PointHeatSource<dim>; a coupling. */
    inline const std::string heat_source = "temperature-dependent heat source";
  } // namespace fields

  /**
   * The broker between physics (Lethe's multiphysics interface, in small):
   * a physics publishes what it solves for under a name from fields::, and
   * others, physics or couplings, look it up by that name and type. No
   * physics knows another's class. The store records who provides and who
   * reads each entry, which is the scene's data flow (printed at the start of
   * a run and written to summary.json).
   *
   * The store holds references: the provider owns the object and keeps it
   * alive for the run.
   */
  class FieldStore
  {
  public:
    /** Publish @p object as @p name; a second provider of the same name is an internal error. */
    template <typename T>
    void
    publish(const std::string &name, T &object, const std::string &provider)
    {
      AssertThrow(find_entry(name) == nullptr,
                  dealii::ExcMessage("internal error: '" + name + "' is published by " +
                                     find_entry(name)->provider + " and by " + provider));
      // Keyed on T*, whose pointee keeps its const: find() must ask for the
      // same constness, so a const object is never handed out writable.
      entries.push_back(
        {name, std::type_index(typeid(T *)), const_cast<void *>(static_cast<const void *>(&object)), provider, {}});
    }

    /** The object published as @p name, or nullptr; @p reader is recorded as reading it. */
    template <typename T>
    T *
    find(const std::string &name, const std::string &reader) const
    {
      const Entry *entry = find_entry(name);
      if (entry == nullptr)
        return nullptr;
      AssertThrow(entry->type == std::type_index(typeid(T *)),
                  dealii::ExcMessage("internal error: '" + name + "' is read as another type than " +
                                     entry->provider + " published"));
      entry->add_reader(reader);
      return static_cast<T *>(entry->object);
    }

    /** As find(), but the entry must be there (an internal error otherwise). */
    template <typename T>
    T &
    get(const std::string &name, const std::string &reader) const
    {
      T *object = find<T>(name, reader);
      AssertThrow(object != nullptr,
                  dealii::ExcMessage("internal error: " + reader + " reads '" + name + "', which nobody published"));
      return *object;
    }

    bool
    has(const std::string &name) const;

    /** Every reader of anything @p provider published. */
    std::vector<std::string>
    readers_of(const std::string &provider) const;

    /** One line an entry: name, provider, readers. */
    std::vector<std::string>
    description() const;

    /** The same for summary.json: {name: {"provider": ..., "readers": [...]}}. */
    JsonValue
    to_json() const;

  private:
    struct Entry
    {
      std::string                      name;
      std::type_index                  type;
      void *                           object;
      std::string                      provider;
      mutable std::vector<std::string> readers;

      void
      add_reader(const std::string &reader) const;
    };
    std::vector<Entry> entries;

    const Entry *
    find_entry(const std::string &name) const;
  };
} // namespace ember
