#include <ember/base/function_expression.h>
#include <ember/base/input_error.h>
#include <ember/base/progress.h>
#include <ember/base/scene.h>
#include <ember/coupling/energy_balance.h>
#include <ember/coupling/registry.h>
#include <ember/discretization/discretization.h>
#include <ember/fields/field_store.h>
#include <ember/geometry/domain.h>
#include <ember/io/checkpoint.h>
#include <ember/io/field_output.h>
#include <ember/io/probes.h>
#include <ember/io/state_archive.h>
#include <ember/io/time_series.h>
#include <ember/materials/material_description.h>
#include <ember/physics/registry.h>
#include <ember/simulation.h>
#include <ember/simulation/scene_checks.h>
#include <ember/simulation/run_report.h>
#include <ember/simulation/time_scheme.h>

#include <algorithm>
#include <cmath>

namespace ember
{
  namespace
  {
    /**
     * The checksum of this rank's cells (their vertices, in order): the mesh
     * rebuilt from the scene on resuming must be the one the checkpoint was
     * written on, not only of its size (a mesh file edited since).
     */
    std::string
    join(const std::vector<std::string> &items)
    {
      std::string joined;
      for (const auto &item : items)
        joined += (joined.empty() ? "" : "; ") + item;
      return joined;
    }

    template <int dim>
    unsigned long
    mesh_fingerprint(const dealii::Triangulation<dim> &triangulation)
    {
      std::string vertices;
      for (const auto &cell : triangulation.active_cell_iterators())
        if (cell->is_locally_owned())
          for (const unsigned int v : cell->vertex_indices())
            for (unsigned int d = 0; d < dim; ++d)
              {
                const double x = cell->vertex(v)[d];
                vertices.append(reinterpret_cast<const char *>(&x), sizeof(x));
              }
      return checksum(vertices);
    }
  } // namespace

  template <int dim>
  Simulation<dim>::Simulation(const Scene &               scene,
                              MPI_Comm                    comm,
                              dealii::ConditionalOStream &log,
                              dealii::TimerOutput &       timer,
                              const std::string &         directory,
                              const RunSettings &         settings)
    : scene(scene)
    , comm(comm)
    , log(log)
    , timer(timer)
    , directory(directory)
    , settings(settings)
  {}

  template <int dim>
  Simulation<dim>::~Simulation() = default;

  template <int dim>
  void
  Simulation<dim>::setup()
  {
    {
      dealii::TimerOutput::Scope scope(timer, "mesh");
      mesh = std::make_unique<Domain<dim>>(scene, comm, settings.extra_refinements, directory);
    }
    log << mesh->description() << std::endl;
    material       = std::make_unique<MaterialDescription>(scene);
    discretization = std::make_unique<Discretization<dim>>(scene, *mesh, timer);
    fields         = std::make_unique<FieldStore>();
    create_physics();
    build_discretization();
    for (auto &p : physics)
      p->setup();
    connect();
    if (discretization->is_built())
      probes = std::make_unique<Probes<dim>>(scene, scene.get_points<dim>("Output/Monitor points"), *discretization, *mesh);
    if (settings.shows_data_flow)
      print_data_flow();
  }

  template <int dim>
  void
  Simulation<dim>::create_physics()
  {
    const auto &registry = PhysicsRegistry::instance();
    const auto  enabled  = scene.get_list("Physics/Enabled");
    for (const auto &name : enabled)
      {
        // Each physics learns which fields the others provide (chemistry
        // reads heat's temperature, or heats its points itself).
        std::set<std::string> of_others;
        for (const auto &other : enabled)
          if (other != name)
            for (const auto &field : registry.entries().at(other).provided_fields)
              of_others.insert(field);
        const SimulationContext<dim> context{
          scene, *mesh, *material, *discretization, *fields, log, timer, directory, of_others};
        physics.push_back(registry.create<dim>(name, context));
      }
    coupling_context = std::make_unique<SimulationContext<dim>>(
      SimulationContext<dim>{scene, *mesh, *material, *discretization, *fields, log, timer, directory, {}});
  }

  template <int dim>
  void
  Simulation<dim>::build_discretization()
  {
    const bool needed = std::any_of(physics.begin(), physics.end(), [](const auto &p) { return p->needs_basis(); });
    if (!needed)
      return;
    discretization->build();
    // Explicit dynamics evaluates every cell at every sub-step, transient heat
    // at every step: then every physics shares shape data computed once here.
    if (std::any_of(physics.begin(), physics.end(), [](const auto &p) { return p->keeps_shapes(); }))
      {
        dealii::TimerOutput::Scope scope(timer, "basis: shape data");
        discretization->shapes().keep_shapes();
        discretization->shapes().compute_all(mesh->triangulation());
      }
    log << "Discretization: " << discretization->basis().description() << std::endl;
  }

  template <int dim>
  void
  Simulation<dim>::connect()
  {
    // Everything is published before anything is looked up, so every reader
    // is recorded before the time scheme orders the starts by them.
    std::vector<Physics<dim> *> all;
    for (auto &p : physics)
      all.push_back(p.get());
    couplings = CouplingRegistry::instance().create_all(*coupling_context, all);
    for (auto &p : physics)
      p->publish();
    for (auto &c : couplings)
      c->publish();
    for (auto &p : physics)
      p->connect();
    for (auto &c : couplings)
      c->connect();
    energy_balance = std::make_unique<EnergyBalance<dim>>(*coupling_context);
    std::vector<Coupling<dim> *> joining;
    for (auto &c : couplings)
      joining.push_back(c.get());
    scheme = std::make_unique<TimeScheme<dim>>(all, joining, *fields);
  }

  template <int dim>
  void
  Simulation<dim>::print_data_flow() const
  {
    if (!couplings.empty())
      {
        log << "Couplings:";
        for (std::size_t i = 0; i < couplings.size(); ++i)
          log << (i > 0 ? ", " : " ") << couplings[i]->name();
        log << std::endl;
      }
    const auto flow = fields->description();
    if (!flow.empty())
      {
        log << "Fields:" << std::endl;
        for (const auto &line : flow)
          log << "  " << line << std::endl;
      }
    log << (scheme->is_transient() ? "Time scheme, each step:" : "Steady solve:") << std::endl;
    const auto stages = scheme->description();
    for (std::size_t i = 0; i < stages.size(); ++i)
      log << "  " << i + 1 << ". " << stages[i] << std::endl;
  }

  template <int dim>
  JsonValue
  Simulation<dim>::data_flow() const
  {
    JsonValue                flow = JsonValue::object();
    std::vector<std::string> names;
    for (const auto &c : couplings)
      names.push_back(c->name());
    flow["couplings"]   = names;
    flow["fields"]      = fields->to_json();
    flow["time_scheme"] = scheme->description();
    return flow;
  }

  template <int dim>
  void
  Simulation<dim>::run()
  {
    output = std::make_unique<FieldOutput<dim>>(scene, directory, comm);
    series = std::make_unique<TimeSeries>(
      scene, directory + "/time_series.csv", dealii::Utilities::MPI::this_mpi_process(comm) == 0 && settings.writes_output);
    checkpoints = std::make_unique<CheckpointWriter>(scene, directory, dim, comm);
    if (checkpoints->enabled() && !scheme->is_transient())
      scene.fail(scene.is_set("Output/Checkpoint interval") ? "Output/Checkpoint interval" : "Output/Checkpoint wall interval",
                 "a steady scene has no steps to checkpoint");
    time  = scene.get_double("Time/Start time");
    steps = 0;
    if (scheme->is_transient())
      run_clock();
    else
      run_steady();
  }

  template <int dim>
  void
  Simulation<dim>::run_steady()
  {
    scheme->solve_steady();
    write_output(n_outputs++);
    record(0);
  }

  template <int dim>
  void
  Simulation<dim>::run_clock()
  {
    const double start_time = time;
    const double end        = scene.get_double("Time/End time");
    const unsigned int interval = scene.get_integer("Output/Interval");
    // A resumed run initializes too and then overwrites the evolved state:
    // what initialize() derives and a checkpoint does not keep (caches,
    // ghost values) is set up the one way.
    scheme->initialize(start_time);
    energy_balance->initialize();
    if (settings.resume != nullptr)
      resume_from(*settings.resume);
    else
      {
        write_output(n_outputs++);
        record(0);
      }
    Progress progress(std::cout, settings.shows_progress, time, end);
    // Steps of the time step, the last one shortened to land on End time.
    while (time < end - 1e-12 * std::max(1.0, std::abs(end)))
      {
        const double dt = std::min(settings.time_step, end - time);
        scheme->advance(time, dt);
        time += dt;
        last_dt = dt;
        ++steps;
        progress.update(steps, time, dt);
        record(steps);
        if (interval > 0 && steps % interval == 0)
          write_output(n_outputs++);
        if (scheme->wants_to_stop())
          {
            log << "Stopped at t = " << time << ": a physics' stop criterion was met" << std::endl;
            stopped = true;
            break;
          }
        if (settings.writes_checkpoints && checkpoints->due(steps))
          write_checkpoint();
      }
    if (interval == 0 || steps % interval != 0)
      write_output(n_outputs++);
  }

  template <int dim>
  std::vector<std::string>
  Simulation<dim>::what_runs() const
  {
    std::vector<std::string> names;
    for (const auto &p : physics)
      names.push_back(p->name());
    for (const auto &c : couplings)
      names.push_back(c->name());
    names.push_back(discretization->is_built() ? discretization->basis().description() : "no basis");
    return names;
  }

  template <int dim>
  StateArchive
  Simulation<dim>::save_state()
  {
    StateArchive archive;
    archive.put_count("mesh", mesh_fingerprint(mesh->triangulation()));
    archive.put_texts("run", what_runs());
    archive.put_values("clock", std::vector<double>{time, last_dt});
    archive.put_count("clock/steps", steps);
    archive.put_count("clock/outputs", n_outputs);
    for (const auto &p : physics)
      p->save_state(archive);
    for (const auto &c : couplings)
      c->save_state(archive);
    energy_balance->save_state(archive);
    output->save_state(archive);
    series->save_state(archive);
    return archive;
  }

  template <int dim>
  void
  Simulation<dim>::write_checkpoint()
  {
    dealii::TimerOutput::Scope scope(timer, "checkpoint");
    checkpoints->write(save_state(), steps, time, settings.writes_output ? series->file_name() : "");
  }

  template <int dim>
  void
  Simulation<dim>::resume_from(const CheckpointReader &checkpoint)
  {
    // main() checked the checkpoint's dimension and ranks against this run's.
    const StateArchive &archive = checkpoint.state();
    const bool          same_mesh =
      archive.get_count("mesh") == mesh_fingerprint(mesh->triangulation());
    require_input(dealii::Utilities::MPI::min(same_mesh ? 1 : 0, comm) == 1,
                  "checkpoint '" + checkpoint.folder() +
                    "' was written on another mesh than the one the scene builds now (a mesh file or "
                    "geometry parameter changed since?)");
    const auto written_by = archive.get_texts("run");
    require_input(written_by == what_runs(),
                  "checkpoint '" + checkpoint.folder() + "' was written by a run of " + join(written_by) +
                    "; this one is " + join(what_runs()) + " (a physics, coupling or the discretization changed)");
    std::string unfit; // why this rank cannot take the state (a vector of another size), if it cannot
    try
      {
        std::vector<double> clock(2);
        archive.get_values("clock", clock);
        time      = clock[0];
        last_dt   = clock[1];
        steps     = archive.get_count("clock/steps");
        n_outputs = archive.get_count("clock/outputs");
        for (auto &p : physics)
          p->load_state(archive);
        for (auto &c : couplings)
          c->load_state(archive);
        energy_balance->load_state(archive);
        output->load_state(archive);
        series->load_state(archive);
      }
    catch (const InputError &e)
      {
        unfit = e.what();
      }
    refuse_together(unfit, comm);
    if (settings.writes_output)
      series->continue_from(checkpoint.time_series_file());
    log << "Resumed from " << checkpoint.folder() << " at step " << steps << ", t = " << time << " s" << std::endl;
  }

  template <int dim>
  JsonValue
  Simulation<dim>::checkpoint_statistics() const
  {
    if (!checkpoints || !checkpoints->enabled() || !settings.writes_checkpoints)
      return JsonValue();
    return checkpoints->statistics();
  }

  template <int dim>
  JsonValue
  Simulation<dim>::shape_data_statistics() const
  {
    if (!discretization->is_built())
      return JsonValue();
    const ShapeCache<dim> &cache = discretization->shapes();
    const MPI_Comm         comm  = mesh->communicator();
    JsonValue              statistics = JsonValue::object();
    statistics["kept"]               = cache.keeps_shapes();
    JsonValue per_rank               = JsonValue::array();
    for (const double bytes : dealii::Utilities::MPI::all_gather(comm, static_cast<double>(cache.memory_consumption())))
      per_rank.push_back(JsonValue(bytes / (1024.0 * 1024.0)));
    statistics["megabytes_per_rank"] = per_rank;
    statistics["evaluations"]        = dealii::Utilities::MPI::sum(cache.n_evaluations(), comm);
    return statistics;
  }

  template <int dim>
  void
  Simulation<dim>::write_output(const unsigned int index) const
  {
    if (!settings.writes_output)
      return;
    dealii::TimerOutput::Scope scope(timer, "output");
    output->write(*mesh, discretization->is_built() ? &discretization->basis() : nullptr, physics, time, index);
  }

  template <int dim>
  std::vector<MonitoredValue>
  Simulation<dim>::monitored_values() const
  {
    std::vector<MonitoredValue> values;
    for (const auto &p : physics)
      for (const auto &v : p->monitored_values(probes.get()))
        values.push_back(v);
    for (const auto &c : couplings)
      for (const auto &v : c->monitored_values())
        values.push_back(v);
    return values;
  }

  template <int dim>
  void
  Simulation<dim>::record(const unsigned int step) const
  {
    if (!settings.writes_output || !series->wanted(step))
      return;
    dealii::TimerOutput::Scope scope(timer, "output");
    series->add(step, time, last_dt, monitored_values());
  }

  template <int dim>
  void
  Simulation<dim>::write_results(JsonValue &results) const
  {
    results["end_time"]     = time;
    results["time_steps"]   = steps;
    for (const auto &p : physics)
      {
        p->write_results(results);
        for (const auto &v : p->monitored_values(probes.get()))
          if (v.kind == MonitoredValue::Kind::state)
            results[v.name] = v.value;
      }
    for (const auto &c : couplings)
      c->write_results(results);
    energy_balance->write_results(results);
  }

  template <int dim>
  ErrorNorms
  Simulation<dim>::errors(dealii::Function<dim> &exact, const std::string &verified) const
  {
    exact.set_time(time);
    for (const auto &p : physics)
      if (p->name() == verified)
        return p->compute_errors(exact, time);
    return {};
  }

  template <int dim>
  const Domain<dim> &
  Simulation<dim>::domain() const
  {
    return *mesh;
  }

  template <int dim>
  unsigned long
  Simulation<dim>::n_unknowns(const std::string &name) const
  {
    unsigned long n = 0;
    for (const auto &p : physics)
      if (name.empty() || p->name() == name)
        n += p->n_unknowns();
    return n;
  }

  template <int dim>
  bool
  Simulation<dim>::is_transient() const
  {
    return scheme->is_transient();
  }

  template <int dim>
  double
  Simulation<dim>::end_time() const
  {
    return time;
  }

  template <int dim>
  bool
  Simulation<dim>::stopped_by_physics() const
  {
    return stopped;
  }

  template <int dim>
  RunOutcome
  run_scene(const Scene &scene, const RunOptions &options, MPI_Comm comm)
  {
    check_scene(scene);
    RunReport report(scene, options, dim, comm);
    report.print_header();
    RunSettings settings;
    settings.time_step      = scene.get_positive_double("Time/Time step");
    settings.writes_checkpoints = true;
    settings.resume             = options.resume.get();
    settings.shows_progress = dealii::Utilities::MPI::this_mpi_process(comm) == 0 && !options.deterministic &&
                              !options.quiet;
    Simulation<dim> simulation(scene, comm, report.log(), report.timer(), report.directory(), settings);
    RunOutcome      outcome;
    JsonValue       results = JsonValue::object();
    try
      {
        simulation.setup();
        report.summary()["data_flow"] = simulation.data_flow();
        simulation.run();
        simulation.write_results(results);
        report.summary()["shape_data"] = simulation.shape_data_statistics();
        if (const JsonValue stats = simulation.checkpoint_statistics(); stats.has("written"))
          report.summary()["checkpoints"] = stats;
      }
    catch (const std::exception &e)
      {
        report.write_failure(e, results);
        throw;
      }
    report.write_completion(results, simulation.n_unknowns());
    outcome.stopped_by_physics = simulation.stopped_by_physics();
    outcome.end_time           = simulation.end_time();
    outcome.summary            = report.summary();
    return outcome;
  }

  template class Simulation<2>;
  template class Simulation<3>;
  template RunOutcome
  run_scene<2>(const Scene &, const RunOptions &, MPI_Comm);
  template RunOutcome
  run_scene<3>(const Scene &, const RunOptions &, MPI_Comm);
} // namespace ember
