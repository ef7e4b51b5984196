#include <ember/base/function_expression.h>
#include <ember/base/input_error.h>
#include <ember/base/progress.h>
#include <ember/base/scene.h>
#include <ember/geometry/domain.h>
#include <ember/simulation/run_report.h>
#include <ember/simulation/scene_checks.h>
#include <ember/studies/refinement_study.h>
#include <ember/verification/convergence_study.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>

namespace ember
{
  bool
  wants_refinement_study(const Scene &scene)
  {
    return scene.get_integer("Verification/Refinement cycles") > 1 ||
           !trim(scene.get("Verification/Exact solution")).empty();
  }

  namespace
  {
    /** The exact solution, if the scene gives one (its physics must be enabled). */
    template <int dim>
    std::unique_ptr<dealii::Function<dim>>
    exact_solution(const Scene &scene, const std::vector<std::string> &enabled)
    {
      if (trim(scene.get("Verification/Exact solution")).empty())
        return nullptr;
      auto exact = parse_function_with_gradient<dim>(scene, "Verification/Exact solution", "Verification/Exact gradient");
      const std::string verified = scene.get("Verification/Verified physics");
      if (std::find(enabled.begin(), enabled.end(), verified) == enabled.end())
        scene.fail("Verification/Verified physics", "is not among the enabled physics");
      return exact;
    }

    /** The table, convergence.csv, and the check of the expected rates. */
    void
    report_convergence(const Scene &           scene,
                       const ConvergenceStudy &study,
                       const RunOptions &      options,
                       const bool              root,
                       RunReport &             report,
                       JsonValue &             results)
    {
      if (root)
        {
          study.write_csv(report.directory() + "/convergence.csv");
          study.print(std::cout, options.deterministic);
        }
      results["convergence"]   = study.to_json();
      const auto rates = study.check_expected_rates(scene);
      if (!rates.failures.empty())
        throw RunError("Verification: " + rates.failures + " (" + scene.file() + ", Verification/Expected rates)");
      if (!rates.verdicts.empty())
        report.log() << "Expected rates hold: " << rates.verdicts << std::endl;
    }
  } // namespace

  template <int dim>
  void
  run_refinement_study(const Scene &scene, const RunOptions &options, MPI_Comm comm)
  {
    const auto         enabled     = check_scene(scene);
    const unsigned int n_cycles    = scene.get_integer("Verification/Refinement cycles");
    const bool         refine_mesh = scene.get_bool("Verification/Refine mesh");
    const bool         refine_time = scene.get_bool("Verification/Refine time step");
    const double       time_step   = scene.get_positive_double("Time/Time step");
    const std::string  verified    = scene.get("Verification/Verified physics");
    const auto         exact       = exact_solution<dim>(scene, enabled);

    RunReport report(scene, options, dim, comm);
    report.print_header();
    ConvergenceStudy study(refine_time && !refine_mesh);
    JsonValue        results    = JsonValue::object();
    unsigned long    n_unknowns = 0;
    // A refined mesh costs about 2^dim times more (and its steps shrink with it); a halved step 2.
    StudyProgress progress(report.log().get_stream(),
                           n_cycles > 1 && !options.deterministic && !options.quiet &&
                             dealii::Utilities::MPI::this_mpi_process(comm) == 0,
                           "cycles",
                           n_cycles,
                           refine_mesh ? std::pow(2.0, dim + (refine_time ? 1 : 0)) : 2.0);
    try
      {
        for (unsigned int cycle = 0; cycle < n_cycles; ++cycle)
          {
            const auto  cycle_start = std::chrono::steady_clock::now();
            RunSettings settings;
            settings.extra_refinements = refine_mesh ? cycle : 0;
            settings.time_step         = refine_time ? time_step / std::pow(2.0, cycle) : time_step;
            settings.writes_output     = cycle + 1 == n_cycles;
            settings.shows_data_flow   = cycle == 0;
            settings.shows_progress    = settings.writes_output && !options.deterministic && !options.quiet &&
                                      dealii::Utilities::MPI::this_mpi_process(comm) == 0;
            if (n_cycles > 1)
              report.log() << "Cycle " << cycle << ": ";
            Simulation<dim> simulation(scene, comm, report.log(), report.timer(), report.directory(), settings);
            simulation.setup();
            if (cycle == 0)
              report.summary()["data_flow"] = simulation.data_flow();
            simulation.run();
            if (exact)
              {
                // The cost of the solution, not of measuring its error.
                ConvergenceStudy::Cycle c;
                c.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - cycle_start).count();
                c.cycle        = cycle;
                c.h            = simulation.domain().maximal_cell_diameter();
                c.time_step    = simulation.is_transient() ? settings.time_step : 0.0;
                c.n_dofs       = simulation.n_unknowns(verified);
                dealii::TimerOutput::Scope scope(report.timer(), "verification");
                c.errors = simulation.errors(*exact, verified);
                study.add(c);
              }
            if (settings.writes_output)
              {
                n_unknowns = simulation.n_unknowns();
                simulation.write_results(results);
              }
            progress.finished(cycle + 1,
                              std::chrono::duration<double>(std::chrono::steady_clock::now() - cycle_start).count());
          }
        if (exact)
          report_convergence(scene, study, options, dealii::Utilities::MPI::this_mpi_process(comm) == 0, report, results);
      }
    catch (const std::exception &e)
      {
        report.write_failure(e, results);
        throw;
      }
    report.write_completion(results, n_unknowns);
  }

  template void
  run_refinement_study<2>(const Scene &, const RunOptions &, MPI_Comm);
  template void
  run_refinement_study<3>(const Scene &, const RunOptions &, MPI_Comm);
} // namespace ember
