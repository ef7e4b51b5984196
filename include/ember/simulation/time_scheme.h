#pragma once

#include <ember/base/json_writer.h>
#include <ember/coupling/coupling.h>
#include <ember/physics/physics.h>

#include <functional>
#include <string>
#include <vector>

namespace ember
{
  class FieldStore;

  /**
   * How one step of the scene's clock advances every enabled physics: the
   * step order and the splitting, owned by the simulation and printed at the
   * start of a run (not the order in which a scene lists its physics).
   *
   * The stages are the physics in the order of their StepKind (explicit
   * dynamics, implicit fields, local reactions), a coupling that takes over
   * some physics standing in one stage for all of them, and after a stage
   * the transfers of the couplings that hand over what it produced. When
   * every stage ran, each physics' end_step() reads what the others changed.
   *
   * Initialization follows the data flow instead: a physics whose field
   * others read starts before them (heat's temperature before the points of
   * mechanics and chemistry read it).
   */
  template <int dim>
  class TimeScheme
  {
  public:
    TimeScheme(const std::vector<Physics<dim> *> &physics,
               const std::vector<Coupling<dim> *> &couplings,
               const FieldStore &                  fields);

    /** Whether any physics evolves in time (else one steady solve). */
    bool
    is_transient() const;

    /** Initialize every physics, providers first, then every coupling. */
    void
    initialize(double start_time);

    /** One steady solve of every stage. */
    void
    solve_steady();

    /** One step of the clock: every stage, then every physics' end_step(). */
    void
    advance(double time, double time_step);

    /** Whether a physics asks to stop (ignition). */
    bool
    wants_to_stop() const;

    /** The stages in order, one line each ("mechanics: explicit ..."). */
    std::vector<std::string>
    description() const;

  private:
    struct Stage
    {
      std::string                         description;
      std::function<void(double, double)> advance;
      std::function<void()>               solve_steady;
      /** Whether it only hands over between stages (no equation of its own in a steady solve). */
      bool transfer = false;
    };

    std::vector<Physics<dim> *> physics_in_stage_order;
    std::vector<Physics<dim> *> physics_in_start_order;
    std::vector<Coupling<dim> *> couplings;
    std::vector<Stage>           stages;
    bool                         transient;

    void
    add_stages(const std::vector<Physics<dim> *> &ordered);
    void
    order_starts(const std::vector<Physics<dim> *> &ordered, const FieldStore &fields);
  };
} // namespace ember
