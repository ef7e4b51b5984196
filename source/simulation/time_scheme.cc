#include <ember/base/input_error.h>
#include <ember/fields/field_store.h>
#include <ember/simulation/time_scheme.h>

#include <algorithm>

namespace ember
{
  template <int dim>
  TimeScheme<dim>::TimeScheme(const std::vector<Physics<dim> *> & physics,
                              const std::vector<Coupling<dim> *> &scheme_couplings,
                              const FieldStore &                  fields)
    : couplings(scheme_couplings)
  {
    std::vector<Physics<dim> *> ordered = physics;
    std::stable_sort(ordered.begin(), ordered.end(), [](const Physics<dim> *a, const Physics<dim> *b) {
      return static_cast<int>(a->step_kind()) < static_cast<int>(b->step_kind());
    });
    physics_in_stage_order = ordered;
    transient = std::any_of(ordered.begin(), ordered.end(), [](const Physics<dim> *p) { return p->is_transient(); });
    add_stages(ordered);
    order_starts(ordered, fields);
  }

  template <int dim>
  void
  TimeScheme<dim>::add_stages(const std::vector<Physics<dim> *> &ordered)
  {
    std::vector<const Coupling<dim> *> placed;
    for (Physics<dim> *p : ordered)
      {
        // A coupling that takes over this physics stands in for it, once.
        Coupling<dim> *owner = nullptr;
        for (Coupling<dim> *c : couplings)
          {
            const auto taken = c->takes_over();
            if (std::find(taken.begin(), taken.end(), p->name()) == taken.end())
              continue;
            AssertThrow(owner == nullptr,
                        dealii::ExcMessage("internal error: " + owner->name() + " and " + c->name() +
                                           " both take over the steps of " + p->name()));
            owner = c;
          }
        if (owner != nullptr)
          {
            if (std::find(placed.begin(), placed.end(), owner) == placed.end())
              {
                placed.push_back(owner);
                stages.push_back({owner->name() + ": " + owner->describe_step(),
                                  [owner](const double t, const double dt) { owner->advance(t, dt); },
                                  [owner]() { owner->solve_steady(); }});
              }
          }
        else
          stages.push_back({p->name() + ": " + p->describe_step(),
                            [p](const double t, const double dt) { p->advance(t, dt); },
                            [p]() { p->solve_steady(); }});
        for (Coupling<dim> *c : couplings)
          if (c->transfers_after() == p->name())
            stages.push_back({c->name() + ": " + c->describe_step(),
                              [c](const double t, const double dt) { c->transfer(t, dt); },
                              []() {},
                              true});
      }
  }

  template <int dim>
  void
  TimeScheme<dim>::order_starts(const std::vector<Physics<dim> *> &ordered, const FieldStore &fields)
  {
    // Providers before their readers (a topological order of the data flow),
    // otherwise in stage order.
    const auto reads_from = [&fields](const Physics<dim> *reader, const Physics<dim> *provider) {
      const auto readers = fields.readers_of(provider->name());
      return reader != provider && std::find(readers.begin(), readers.end(), reader->name()) != readers.end();
    };
    std::vector<Physics<dim> *> remaining = ordered;
    while (!remaining.empty())
      {
        const auto ready = std::find_if(remaining.begin(), remaining.end(), [&](const Physics<dim> *p) {
          return std::none_of(remaining.begin(), remaining.end(), [&](const Physics<dim> *q) { return reads_from(p, q); });
        });
        AssertThrow(ready != remaining.end(),
                    dealii::ExcMessage("internal error: the physics read each other's fields in a circle"));
        physics_in_start_order.push_back(*ready);
        remaining.erase(ready);
      }
  }

  template <int dim>
  bool
  TimeScheme<dim>::is_transient() const
  {
    return transient;
  }

  template <int dim>
  void
  TimeScheme<dim>::initialize(const double start_time)
  {
    for (Physics<dim> *p : physics_in_start_order)
      p->initialize(start_time);
    for (Coupling<dim> *c : couplings)
      c->initialize(start_time);
  }

  template <int dim>
  void
  TimeScheme<dim>::solve_steady()
  {
    for (const Stage &stage : stages)
      if (!stage.transfer)
        stage.solve_steady();
  }

  template <int dim>
  void
  TimeScheme<dim>::advance(const double time, const double time_step)
  {
    for (const Stage &stage : stages)
      stage.advance(time, time_step);
    for (Physics<dim> *p : physics_in_stage_order)
      p->end_step(time, time + time_step);
  }

  template <int dim>
  bool
  TimeScheme<dim>::wants_to_stop() const
  {
    return std::any_of(physics_in_stage_order.begin(), physics_in_stage_order.end(), [](const Physics<dim> *p) {
      return p->wants_to_stop();
    });
  }

  template <int dim>
  std::vector<std::string>
  TimeScheme<dim>::description() const
  {
    std::vector<std::string> lines;
    for (const Stage &stage : stages)
      if (transient || !stage.transfer)
        lines.push_back(stage.description);
    return lines;
  }

  template class TimeScheme<2>;
  template class TimeScheme<3>;
} // namespace ember
