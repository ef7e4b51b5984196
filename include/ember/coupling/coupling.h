#pragma once

#include <ember/base/json_writer.h>
#include <ember/physics/physics.h>

#include <map>
#include <string>
#include <utility>
#include <vector>

namespace ember
{
  /** The physics a coupling joins, by name (the interface only: a coupling never sees their classes). */
  template <int dim>
  using JoinedPhysics = std::map<std::string, Physics<dim> *>;

  /**
   * What joins two or more physics (plastic heating, the split or monolithic
   * thermal-chemical step, the steady Frank-Kamenetskii problem): built only
   * when all of them are enabled, it exchanges fields through the FieldStore
   * and owns its share of the energy account.
   *
   * A coupling enters the time scheme in one of two ways:
   *  - it takes over the steps of the physics it names in takes_over() (a
   *    splitting or a monolithic integrator): they are advanced only through
   *    its advance() (and solve_steady());
   *  - or it hands something over between stages: transfer() runs right after
   *    the stage of the physics transfers_after() names.
   */
  template <int dim>
  class Coupling
  {
  public:
    virtual ~Coupling() = default;

    /** The registered name ("plastic heating"). */
    virtual std::string
    name() const = 0;

    /** Publish what it provides to the physics (a heat source); after every physics' publish(). */
    virtual void
    publish()
    {}

    /** Look up the fields it exchanges; after every physics' connect(). */
    virtual void
    connect()
    {}

    /** Start values (after every physics is initialized). */
    virtual void
    initialize(double /*start_time*/)
    {}

    /**
     * Keep in @p archive, under keys "<name>/...", what the coupling carries
     * from step to step (its share of the energy account, integrator
     * counters). Called at the end of a step. Not const: an adaptive
     * integrator that keeps a history restarts here, as the resumed run's
     * must, so both runs take the same steps.
     */
    virtual void
    save_state(StateArchive &archive) = 0;

    /** Read back what save_state() kept; after initialize() at the start time. */
    virtual void
    load_state(const StateArchive &archive) = 0;

    /** The physics whose steps this coupling advances (empty: none). */
    virtual std::vector<std::string>
    takes_over() const
    {
      return {};
    }

    /** Advance the physics it takes over from @p time to @p time + @p time_step. */
    virtual void
    advance(double /*time*/, double /*time_step*/)
    {}

    /** Solve the steady problem of the physics it takes over. */
    virtual void
    solve_steady()
    {}

    /** The physics after whose stage transfer() runs ("": no transfer). */
    virtual std::string
    transfers_after() const
    {
      return "";
    }

    /** Hand over what the step [time, time + time_step] produced. */
    virtual void
    transfer(double /*time*/, double /*time_step*/)
    {}

    /** What it does in a step, in a few words, for the time scheme printed at the start. */
    virtual std::string
    describe_step() const = 0;

    /** Monitored values for the time series, the same on every rank. */
    virtual std::vector<MonitoredValue>
    monitored_values() const
    {
      return {};
    }

    /** Its key numbers (and its part of the energy account) for summary.json. */
    virtual void
    write_results(JsonValue & /*results*/) const
    {}
  };
} // namespace ember
