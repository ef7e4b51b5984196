#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/timer.h>

#include <ember/base/function_expression.h>
#include <ember/base/input_error.h>
#include <ember/base/json_writer.h>
#include <ember/base/progress.h>
#include <ember/base/scene.h>
#include <ember/discretization/basis.h>
#include <ember/geometry/domain.h>
#include <ember/io/field_output.h>
#include <ember/io/time_series.h>
#include <ember/physics/chemistry/transient_criticality_search.h>
#include <ember/physics/registry.h>
#include <ember/simulation.h>
#include <ember/verification/convergence_study.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>

namespace ember
{
  void
  declare_all_parameters(dealii::ParameterHandler &prm)
  {
    prm.declare_entry("Dimension",
                      "2",
                      dealii::Patterns::Integer(2, 3),
                      "Spatial dimension of the scene.");
    declare_function_constants(prm);

    prm.enter_subsection("Physics");
    prm.declare_entry("Enabled",
                      "heat",
                      dealii::Patterns::Anything(),
                      "Comma-separated list of the physics to simulate (ember --help lists them). "
                      "Only these are built, allocate fields and take time steps.");
    prm.leave_subsection();

    prm.enter_subsection("Time");
    prm.declare_entry("Start time", "0", dealii::Patterns::Double(), "Time at the start of the run (s).");
    prm.declare_entry("End time", "1", dealii::Patterns::Double(), "Time at the end of the run (s).");
    prm.declare_entry("Time step", "0.1", dealii::Patterns::Double(), "Time step (s); must be positive.");
    prm.leave_subsection();

    prm.enter_subsection("Verification");
    prm.declare_entry("Exact solution",
                      "",
                      dealii::Patterns::Anything(),
                      "Exact solution u(x, t) of the verified field; empty: no error computation.");
    prm.declare_entry("Exact gradient",
                      "",
                      dealii::Patterns::Anything(),
                      "Its gradient as comma-separated components; empty: fourth-order finite "
                      "differences of the exact solution (accurate to about 1e-11).");
    prm.declare_entry("Verified physics",
                      "heat",
                      dealii::Patterns::Anything(),
                      "The physics whose primary field is compared with the exact solution.");
    prm.declare_entry("Refinement cycles",
                      "1",
                      dealii::Patterns::Integer(1, 20),
                      "Number of successive refinements in a convergence study.");
    prm.declare_entry("Refine mesh",
                      "true",
                      dealii::Patterns::Bool(),
                      "Refine the mesh once more each cycle (rates with respect to h).");
    prm.declare_entry("Refine time step",
                      "false",
                      dealii::Patterns::Bool(),
                      "Halve the time step each cycle; alone, rates are with respect to the time step.");
    prm.declare_entry("Expected rates",
                      "",
                      dealii::Patterns::Anything(),
                      "Rates the last cycle must show: 'L2=2, H1=1' (each within the tolerance), "
                      "'H1>=1' or 'L2<=0.1' (bounds, the tolerance allowed); the run fails otherwise.");
    prm.declare_entry("Rate tolerance",
                      "0.1",
                      dealii::Patterns::Double(0),
                      "Allowed deviation of a measured rate from its expected value.");
    prm.leave_subsection();

    Domain<2>::declare_parameters(prm);
    declare_discretization_parameters(prm);
    FieldOutput<2>::declare_parameters(prm);
    TimeSeries::declare_parameters(prm);
    PhysicsRegistry::instance().declare_parameters(prm);
  }

  namespace
  {
    template <int dim>
    std::vector<dealii::Point<dim>>
    parse_points(const Scene &scene, const std::string &path)
    {
      std::vector<dealii::Point<dim>> points;
      for (const std::string &item : scene.get_list(path, ";"))
        {
          std::vector<double> coordinates;
          std::stringstream   s(item);
          std::string         c;
          while (std::getline(s, c, ','))
            try
              {
                coordinates.push_back(std::stod(c));
              }
            catch (const std::exception &)
              {
                scene.fail(path, "'" + item + "' is not a list of numbers");
              }
          if (coordinates.size() != dim)
            scene.fail(path, "'" + item + "' does not have " + std::to_string(dim) + " coordinates");
          dealii::Point<dim> p;
          for (unsigned int d = 0; d < dim; ++d)
            p[d] = coordinates[d];
          points.push_back(p);
        }
      return points;
    }
  } // namespace

  JsonValue
  summary_header(const Scene &scene, const unsigned int dim, MPI_Comm comm, const std::string &directory)
  {
    JsonValue summary           = JsonValue::object();
    summary["ember_version"]    = EMBER_VERSION;
    summary["scene"]            = scene.file();
    summary["dimension"]        = dim;
    summary["physics"]          = scene.get_list("Physics/Enabled");
    summary["method"]           = scene.get("Discretization/Method");
    summary["mpi_ranks"]        = dealii::Utilities::MPI::n_mpi_processes(comm);
    summary["output_directory"] = directory;
    return summary;
  }

  std::string
  output_directory(const Scene &scene, const RunOptions &options)
  {
    if (!options.output_directory.empty())
      return options.output_directory;
    const std::string chosen = trim(scene.get("Output/Directory"));
    return chosen.empty() ? "output/" + scene.name() : chosen;
  }

  template <int dim>
  RunOutcome
  run_scene(const Scene &scene, const RunOptions &options, MPI_Comm comm)
  {
    const auto         wall_start = std::chrono::steady_clock::now();
    const bool         root       = dealii::Utilities::MPI::this_mpi_process(comm) == 0;
    const unsigned int n_ranks    = dealii::Utilities::MPI::n_mpi_processes(comm);
    dealii::ConditionalOStream log(std::cout, root && !options.quiet);
    RunOutcome                 outcome;

    // Everything the scene asks for is checked before anything is written.
    const auto enabled = scene.get_list("Physics/Enabled");
    if (enabled.empty())
      scene.fail("Physics/Enabled", "enable at least one physics (known: " +
                                      PhysicsRegistry::instance().names() + ")");
    for (const auto &name : enabled)
      if (PhysicsRegistry::instance().entries().count(name) == 0)
        scene.fail("Physics/Enabled",
                   "unknown physics '" + name + "' (known: " + PhysicsRegistry::instance().names() + ")");
    const double start_time = scene.get_double("Time/Start time");
    const double end_time   = scene.get_double("Time/End time");
    const double time_step0 = scene.get_positive_double("Time/Time step");
    if (end_time < start_time)
      scene.fail("Time/End time", "must not be before Time/Start time");
    const unsigned int n_cycles     = scene.get_integer("Verification/Refinement cycles");
    const bool         refine_mesh  = scene.get_bool("Verification/Refine mesh");
    const bool         refine_time  = scene.get_bool("Verification/Refine time step");
    const std::string  verified     = trim(scene.get("Verification/Verified physics"));
    const auto         monitor      = parse_points<dim>(scene, "Output/Monitor points");
    const unsigned int interval     = scene.get_integer("Output/Interval");
    std::unique_ptr<dealii::Function<dim>> exact;
    if (!trim(scene.get("Verification/Exact solution")).empty())
      {
        exact = parse_function_with_gradient<dim>(scene,
                                                  "Verification/Exact solution",
                                                  "Verification/Exact gradient");
        if (std::find(enabled.begin(), enabled.end(), verified) == enabled.end())
          scene.fail("Verification/Verified physics", "is not among the enabled physics");
      }

    const std::string directory = output_directory(scene, options);
    if (root)
      {
        std::filesystem::create_directories(directory);
        // A summary left by an earlier run must not pass for this one's.
        std::filesystem::remove(directory + "/summary.json");
      }
    MPI_Barrier(comm);

    // Timed on each rank by itself (no communicator): a failing run must be
    // able to unwind without a collective call in the timer's destructor.
    dealii::TimerOutput timer(log, dealii::TimerOutput::never, dealii::TimerOutput::wall_times);
    JsonValue           summary = summary_header(scene, dim, comm, directory);

    log << "Ember " << EMBER_VERSION << ": scene " << scene.file() << ", " << dim << "d";
    if (!options.deterministic)
      log << ", " << n_ranks << " MPI rank" << (n_ranks > 1 ? "s" : "");
    log << "\nPhysics enabled: ";
    for (std::size_t i = 0; i < enabled.size(); ++i)
      log << (i > 0 ? ", " : "") << enabled[i];
    log << std::endl;

    ConvergenceStudy study(refine_time && !refine_mesh);
    JsonValue        results = JsonValue::object();
    unsigned long    n_unknowns = 0;
    try
      {
        for (unsigned int cycle = 0; cycle < n_cycles; ++cycle)
          {
            const auto   cycle_start = std::chrono::steady_clock::now();
            const bool   last_cycle  = (cycle + 1 == n_cycles);
            const double time_step   = refine_time ? time_step0 / std::pow(2.0, cycle) : time_step0;

            std::unique_ptr<Domain<dim>> domain;
            {
              dealii::TimerOutput::Scope scope(timer, "mesh");
              domain = std::make_unique<Domain<dim>>(scene, comm, refine_mesh ? cycle : 0, directory);
            }
            if (n_cycles > 1)
              log << "Cycle " << cycle << ": ";
            log << domain->description() << std::endl;

            const SimulationContext<dim> context{scene, *domain, log, timer, directory};
            std::vector<std::unique_ptr<Physics<dim>>> physics;
            for (const auto &name : enabled)
              physics.push_back(PhysicsRegistry::instance().create<dim>(name, context));

            // Every field a physics needs must come from an enabled physics.
            for (const auto &p : physics)
              for (const auto &field : p->required_fields())
                if (std::none_of(physics.begin(), physics.end(), [&](const auto &q) {
                      const auto provided = q->provided_fields();
                      return std::find(provided.begin(), provided.end(), field) != provided.end();
                    }))
                  scene.fail("Physics/Enabled",
                             p->name() + " needs the field '" + field +
                               "', which no enabled physics provides");

            for (auto &p : physics)
              p->setup();
            {
              std::vector<Physics<dim> *> all;
              for (auto &p : physics)
                all.push_back(p.get());
              for (auto &p : physics)
                p->connect(all);
            }
            n_unknowns = 0;
            for (const auto &p : physics)
              n_unknowns += p->n_unknowns();

            FieldOutput<dim> output(scene, directory);
            TimeSeries       series(scene, directory + "/time_series.csv", root && last_cycle);
            auto             write_output = [&](const double t, const unsigned int index) {
              if (!last_cycle)
                return;
              dealii::TimerOutput::Scope scope(timer, "output");
              output.write(*domain, physics, t, index);
            };
            auto record = [&](const unsigned int step, const double t) {
              if (!last_cycle || !series.wanted(step))
                return;
              dealii::TimerOutput::Scope                  scope(timer, "output");
              std::vector<std::pair<std::string, double>> values;
              for (const auto &p : physics)
                for (const auto &v : p->monitored_values(monitor))
                  values.push_back(v);
              series.add(step, t, values);
            };

            const bool transient = std::any_of(physics.begin(), physics.end(), [](const auto &p) {
              return p->is_transient();
            });
            double       time  = start_time;
            unsigned int steps = 0;
            if (transient)
              {
                for (auto &p : physics)
                  p->initialize(start_time);
                write_output(time, 0);
                record(0, time);
                Progress     progress(std::cout,
                                  root && !options.deterministic && !options.quiet && last_cycle,
                                  start_time,
                                  end_time);
                unsigned int n_outputs = 1;
                // Steps of time_step, the last one shortened to land on End time.
                while (time < end_time - 1e-12 * std::max(1.0, std::abs(end_time)))
                  {
                    const double dt = std::min(time_step, end_time - time);
                    for (auto &p : physics)
                      p->advance(time, dt);
                    time += dt;
                    ++steps;
                    progress.update(steps, time, dt);
                    record(steps, time);
                    if (interval > 0 && steps % interval == 0)
                      write_output(time, n_outputs++);
                    if (std::any_of(physics.begin(), physics.end(), [](const auto &p) {
                          return p->wants_to_stop();
                        }))
                      {
                        log << "Stopped at t = " << time << ": a physics' stop criterion was met" << std::endl;
                        outcome.stopped_by_physics = last_cycle;
                        break;
                      }
                  }
                if (interval == 0 || steps % interval != 0)
                  write_output(time, n_outputs++);
              }
            else
              {
                for (auto &p : physics)
                  p->solve_steady();
                write_output(time, 0);
                record(0, time);
              }

            if (exact)
              {
                exact->set_time(time);
                const auto verified_physics =
                  std::find_if(physics.begin(), physics.end(), [&](const auto &p) {
                    return p->name() == verified;
                  });
                // The cost of the solution, not of measuring its error.
                const double solution_seconds =
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - cycle_start).count();
                ConvergenceStudy::Cycle c;
                c.cycle        = cycle;
                c.h            = domain->maximal_cell_diameter();
                c.time_step    = transient ? time_step : 0.0;
                c.n_dofs       = (*verified_physics)->n_unknowns();
                {
                  dealii::TimerOutput::Scope scope(timer, "verification");
                  c.errors = (*verified_physics)->compute_errors(*exact, time);
                }
                c.wall_seconds = solution_seconds;
                study.add(c);
              }

            if (last_cycle)
              {
                outcome.end_time      = time;
                results["end_time"]   = time;
                results["time_steps"] = steps;
                for (const auto &p : physics)
                  {
                    p->write_results(results);
                    for (const auto &[name, value] : p->monitored_values(monitor))
                      results[name] = value;
                  }
              }
          }

        if (exact)
          {
            if (root)
              study.write_csv(directory + "/convergence.csv");
            if (root)
              study.print(std::cout, options.deterministic);
            results["convergence"] = study.to_json();
            const std::string failed = study.check_expected_rates(scene);
            if (!failed.empty())
              throw RunError("Verification: " + failed + " (" + scene.file() + ", Verification/Expected rates)");
            if (!trim(scene.get("Verification/Expected rates")).empty())
              log << "Expected rates hold: " << scene.get("Verification/Expected rates") << " within "
                  << scene.get("Verification/Rate tolerance") << std::endl;
          }
        summary["status"] = "completed";
      }
    catch (const std::exception &e)
      {
        summary["status"]  = "failed";
        summary["message"] = e.what();
        summary["results"] = results;
        summary["wall_time"] =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
        if (root)
          write_json_file(directory + "/summary.json", summary);
        throw;
      }

    summary["n_unknowns"] = n_unknowns;
    summary["wall_time"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    JsonValue timers     = JsonValue::object();
    for (const auto &[section, seconds] : timer.get_summary_data(dealii::TimerOutput::total_wall_time))
      timers[section] = seconds;
    summary["timers"]  = timers;
    summary["results"] = results;
    if (root)
      write_json_file(directory + "/summary.json", summary);

    log << "Timed sections:";
    for (const auto &[section, seconds] : timer.get_summary_data(dealii::TimerOutput::total_wall_time))
      log << " [" << section << "]";
    log << std::endl;
    if (!options.deterministic && !options.quiet)
      timer.print_summary();
    log << "Results written to " << directory << std::endl;
    outcome.summary = summary;
    return outcome;
  }

  template <int dim>
  int
  run_simulation(const Scene &scene, const RunOptions &options, MPI_Comm comm)
  {
    const auto enabled = scene.get_list("Physics/Enabled");
    if (std::find(enabled.begin(), enabled.end(), "chemistry") != enabled.end() &&
        scene.get("Chemistry/Criticality/Search") == "transient")
      return search_transient_criticality<dim>(scene, options, comm);
    run_scene<dim>(scene, options, comm);
    return 0;
  }

  template RunOutcome
  run_scene<2>(const Scene &, const RunOptions &, MPI_Comm);
  template RunOutcome
  run_scene<3>(const Scene &, const RunOptions &, MPI_Comm);
  template int
  run_simulation<2>(const Scene &, const RunOptions &, MPI_Comm);
  template int
  run_simulation<3>(const Scene &, const RunOptions &, MPI_Comm);
} // namespace ember
