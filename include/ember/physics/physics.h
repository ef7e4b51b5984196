#pragma once

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/function.h>
#include <deal.II/base/timer.h>
#include <deal.II/numerics/data_out.h>

#include <ember/base/json_writer.h>
#include <ember/io/monitored_value.h>
#include <ember/io/particle_output.h>
#include <ember/verification/error_norms.h>

#include <set>
#include <string>
#include <utility>
#include <vector>

namespace ember
{
  class Scene;
  class StateArchive;
  class MaterialDescription;
  class FieldStore;
  template <int dim>
  class Domain;
  template <int dim>
  class Discretization;
  template <int dim>
  class Probes;

  /** What the simulation hands every physics and coupling it builds. */
  template <int dim>
  struct SimulationContext
  {
    const Scene &               scene;
    const Domain<dim> &         domain;
    /** The body's one material description (density, specific heat, ...). */
    const MaterialDescription & material;
    /** The scene's one basis and quadrature, built before setup() when some physics needs it. */
    Discretization<dim> &       discretization;
    /** Where physics publish what they solve for and find what others do. */
    FieldStore &                fields;
    dealii::ConditionalOStream &log;
    dealii::TimerOutput &       timer;
    std::string                 output_directory;
    /** The fields the other enabled physics provide (a physics may run differently with them). */
    std::set<std::string> fields_of_others;

    /** Whether another enabled physics provides @p field. */
    bool
    others_provide(const std::string &field) const
    {
      return fields_of_others.count(field) > 0;
    }
  };

  /** A field a physics cannot run without, and why (the message when no enabled physics provides it). */
  struct FieldRequirement
  {
    std::string field;
    std::string reason;
  };

  /**
   * How a physics advances over a step; it orders the time scheme. Explicit
   * dynamics comes first (its sub-steps release heat over the step), then
   * implicit fields (conduction spreads that heat), then local stiff systems
   * (point chemistry, which then reacts at the step's latest temperature).
   */
  enum class StepKind
  {
    explicit_dynamics,
    implicit_field,
    local_reactions
  };

  /**
   * One physics of a scene (heat conduction, chemistry, mechanics, ...). It
   * advances its own equations only and never knows another physics: what it
   * exchanges goes through the FieldStore, and what joins two physics is a
   * Coupling. The simulation constructs only the physics the scene enables,
   * builds the shared basis, calls setup() on each, then publish() on every
   * physics and coupling, then connect(), and runs the time scheme. A
   * physics looks up what it reads in connect(), so that the data flow (and
   * the order of the starts) knows every reader. Timer sections are named
   * "<name>: <what>".
   *
   * A physics class also has two static members the registry reads before
   * anything is built: provided_fields() (names from fields::) and
   * required_fields(fields_of_others), the fields it cannot run without.
   */
  template <int dim>
  class Physics
  {
  public:
    virtual ~Physics() = default;

    /** The registered name ("heat"). */
    virtual std::string
    name() const = 0;

    /** Whether it needs the scene's basis (fields on the mesh); a uniform adiabatic reactor does not. */
    virtual bool
    needs_basis() const
    {
      return true;
    }

    /** Whether it evaluates every cell's shapes at every sub-step (then the scene keeps them). */
    virtual bool
    keeps_shapes() const
    {
      return false;
    }

    /** Distribute unknowns, allocate matrices, vectors and point state (the basis is built). */
    virtual void
    setup() = 0;

    /** Publish what it provides in the field store; after every setup(). */
    virtual void
    publish()
    {}

    /** Look up in the field store what it reads; after every publish(). */
    virtual void
    connect()
    {}

    /** Whether the physics evolves in time (false: one steady solve). */
    virtual bool
    is_transient() const = 0;

    /** How it advances over a step (orders the time scheme). */
    virtual StepKind
    step_kind() const = 0;

    /** What advance() does, in a few words, for the time scheme printed at the start. */
    virtual std::string
    describe_step() const = 0;

    /** Set the state at the start time (the fields it reads are already initialized). */
    virtual void
    initialize(double /*start_time*/)
    {}

    /**
     * Keep in @p archive, under keys "<name>/...", everything the physics
     * evolves (fields, point state, counters, extremes so far): a run
     * resumed from it continues bit for bit. Called at the end of a step.
     */
    virtual void
    save_state(StateArchive &archive) const = 0;

    /** Read back what save_state() kept; after initialize() at the start time. */
    virtual void
    load_state(const StateArchive &archive) = 0;

    /** Solve the steady problem. */
    virtual void
    solve_steady()
    {}

    /** Advance its own equations from @p time to @p time + @p time_step. */
    virtual void
    advance(double /*time*/, double /*time_step*/)
    {}

    /**
     * Every stage of the step [@p old_time, @p new_time] is done: read what
     * others changed, check stop criteria.
     */
    virtual void
    end_step(double /*old_time*/, double /*new_time*/)
    {}

    /** Whether the run should end now (an ignition criterion was met). */
    virtual bool
    wants_to_stop() const
    {
      return false;
    }

    /** Number of global unknowns. */
    virtual dealii::types::global_dof_index
    n_unknowns() const = 0;

    /** Add this physics' fields to the output. */
    virtual void
    add_output(dealii::DataOut<dim> & /*data_out*/) const
    {}

    /**
     * Name this physics' fields in coefficient form (the basis shows them on
     * its particles, if it has any: CRK), appended to @p fields.
     */
    virtual void
    add_particle_fields(NamedCoefficients & /*fields*/) const
    {}

    /**
     * Particles the physics itself evolves (a bonded particle model: its
     * discs or spheres), with their fields, for particles_NNNN.pvtu; a
     * physics on the scene's basis has none.
     */
    virtual void
    add_own_particles(ParticleOutput<dim> & /*particles*/) const
    {}

    /**
     * Monitored values for the time series, with their units, the same on
     * every rank (values at the @p probes, null without a mesh basis, field
     * statistics, and counters of the work done: sub-steps, iterations).
     */
    virtual std::vector<MonitoredValue>
    monitored_values(const Probes<dim> * /*probes*/) const
    {
      return {};
    }

    /** Errors of the primary field against @p exact at @p time. */
    virtual ErrorNorms
    compute_errors(const dealii::Function<dim> & /*exact*/, double /*time*/) const
    {
      return {};
    }

    /** The physics' key numbers for summary.json's results object. */
    virtual void
    write_results(JsonValue & /*results*/) const
    {}
  };
} // namespace ember
