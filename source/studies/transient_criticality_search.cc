#include <ember/base/input_error.h>
#include <ember/base/json_writer.h>
#include <ember/base/progress.h>
#include <ember/base/scene.h>
#include <ember/kinetics/frank_kamenetskii.h>
#include <ember/kinetics/reaction_model.h>
#include <ember/materials/material_description.h>
#include <ember/simulation.h>
#include <ember/simulation/parameters.h>
#include <ember/simulation/run_report.h>
#include <ember/studies/transient_criticality_search.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

namespace ember
{
  void
  check_criticality_bracket(const Scene &scene, const ReactionModel &model)
  {
    const double low = scene.get_positive_double("Chemistry/Criticality/Lower");
    if (!(scene.get_double("Chemistry/Criticality/Upper") > low))
      scene.fail("Chemistry/Criticality/Upper", "must be above Chemistry/Criticality/Lower");
    scene.get_positive_double("Chemistry/Criticality/Size");
    scene.get_positive_double("Chemistry/Criticality/Relative tolerance");
    if (!model.is_zero_order())
      scene.fail("Chemistry/Model", "a criticality search needs zero-order kinetics (Frank-Kamenetskii)");
  }

  bool
  wants_transient_criticality_search(const Scene &scene)
  {
    const auto enabled = scene.get_list("Physics/Enabled");
    return std::find(enabled.begin(), enabled.end(), "chemistry") != enabled.end() &&
           scene.get("Chemistry/Criticality/Search") == "transient";
  }

  namespace
  {
    std::string
    format(const char *pattern, const double a, const double b = 0, const double c = 0, const double d = 0)
    {
      char line[256];
      std::snprintf(line, sizeof(line), pattern, a, b, c, d);
      return line;
    }

    /** What one trial at one bath temperature showed. */
    struct Trial
    {
      double bath_temperature = 0;
      bool   ignited          = false;
      /** When it ignited, or the End time it settled through. */
      double time = 0;
      /** Hottest temperature at the end of the run. */
      double peak_temperature = 0;
    };

    /** The bisection on the bath temperature, one whole run of the scene a trial. */
    template <int dim>
    class TransientCriticalitySearch
    {
    public:
      TransientCriticalitySearch(const Scene &scene, const RunOptions &options, MPI_Comm comm);

      /** Bisect, then write the results; throws when the expected accuracy is missed. */
      void
      run(JsonValue &results);

    private:
      const Scene &       scene;
      const RunOptions &  options;
      MPI_Comm            comm;
      bool                root;
      ReactionModel       model;
      MaterialDescription material;
      std::string         directory;
      std::vector<Trial>  trials;
      /** Each trial's time, and what is left: the two bracket trials and the bisection's count. */
      std::unique_ptr<StudyProgress> progress;

      /** delta of the body at ambient temperature @p T. */
      double
      delta_at(double T) const;
      /** Every check, before the first trial runs. */
      void
      check() const;
      /** The scene with the bath temperature @p T everywhere it enters, run quietly into its own folder. */
      bool
      run_trial(double T);
      void
      log_trial(const Trial &trial) const;
      void
      write_results(double low, double high, JsonValue &results) const;
    };

    template <int dim>
    TransientCriticalitySearch<dim>::TransientCriticalitySearch(const Scene &scene, const RunOptions &options, MPI_Comm comm)
      : scene(scene)
      , options(options)
      , comm(comm)
      , root(dealii::Utilities::MPI::this_mpi_process(comm) == 0)
      , model(scene)
      , material(scene)
      , directory(output_directory(scene, options))
    {
      check();
    }

    template <int dim>
    double
    TransientCriticalitySearch<dim>::delta_at(const double T) const
    {
      const auto &step = model.first_step();
      return frank_kamenetskii::delta(material.density("the criticality search (delta)"),
                                      step.heat_of_reaction,
                                      step.Z,
                                      step.activation_temperature,
                                      material.conductivity("the criticality search (delta)"),
                                      scene.get_double("Chemistry/Criticality/Size"),
                                      T);
    }

    template <int dim>
    void
    TransientCriticalitySearch<dim>::check() const
    {
      const auto enabled = scene.get_list("Physics/Enabled");
      if (std::find(enabled.begin(), enabled.end(), "heat") == enabled.end() ||
          scene.get("Heat/Time integration") == "steady")
        scene.fail("Chemistry/Criticality/Search",
                   "a transient search needs transient heat (enable heat with a time integration "
                   "other than steady)");
      if (!(scene.get_nonnegative_double("Chemistry/Ignition temperature") > 0) &&
          !(scene.get_nonnegative_double("Chemistry/Ignition heating rate") > 0))
        scene.fail("Chemistry/Ignition temperature",
                   "a transient search tells runaway from no runaway by the ignition criterion: "
                   "set an ignition temperature or heating rate");
      check_criticality_bracket(scene, model);
      scene.get_nonnegative_double("Chemistry/Criticality/Expected accuracy");
    }

    template <int dim>
    bool
    TransientCriticalitySearch<dim>::run_trial(const double T)
    {
      auto              overrides = scene.overrides();
      const std::string value     = format("%.12g", T);
      for (const char *path : {"Heat/Initial temperature", "Heat/Fixed temperature", "Heat/Ambient temperature"})
        overrides.emplace_back(path, value);
      if (scene.get_double("Chemistry/Frank-Kamenetskii reference temperature") > 0)
        overrides.emplace_back("Chemistry/Frank-Kamenetskii reference temperature", value);
      overrides.emplace_back("Chemistry/Criticality/Search", "none");
      overrides.emplace_back("Output/Formats", "none");

      dealii::ParameterHandler prm;
      declare_all_parameters(prm);
      const Scene trial_scene(prm, scene.file(), overrides);
      RunOptions  trial_options;
      trial_options.output_directory = directory + "/trials/" + std::to_string(trials.size() + 1);
      trial_options.deterministic    = true;
      trial_options.quiet            = true;

      RunOutcome outcome;
      const auto started = std::chrono::steady_clock::now();
      try
        {
          outcome = run_scene<dim>(trial_scene, trial_options, comm);
        }
      catch (const RunError &e)
        {
          throw RunError("transient criticality search, trial at a bath temperature of " + value + " K: " + e.what());
        }
      Trial trial;
      trial.bath_temperature         = T;
      trial.ignited                  = outcome.stopped_by_physics;
      const JsonValue *trial_results = outcome.summary.find("results");
      trial.time = trial.ignited ? trial_results->find("ignition_time")->as_number() : outcome.end_time;
      const JsonValue *peak  = trial_results->find("T_max");
      trial.peak_temperature = peak != nullptr ? peak->as_number() : 0;
      trials.push_back(trial);
      log_trial(trial);
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
      progress->finished(trials.size(), seconds);
      return trial.ignited;
    }

    template <int dim>
    void
    TransientCriticalitySearch<dim>::log_trial(const Trial &trial) const
    {
      if (!root)
        return;
      std::cout << format("  trial %2.0f: T_bath = %.6f K, delta = %.6f: ",
                          trials.size(),
                          trial.bath_temperature,
                          delta_at(trial.bath_temperature));
      if (trial.ignited)
        std::cout << format("ignition at t = %.6g s", trial.time) << std::endl;
      else
        std::cout << format("no ignition through t = %.6g s (T_max %.6f K)", trial.time, trial.peak_temperature)
                  << std::endl;
    }

    template <int dim>
    void
    TransientCriticalitySearch<dim>::run(JsonValue &results)
    {
      if (root)
        std::cout << "Ember " << EMBER_VERSION << ": scene " << scene.file() << ", " << dim << "d\n"
                  << "Transient criticality search (" << scene.get("Chemistry/Criticality/Geometry")
                  << ", r = " << scene.get_double("Chemistry/Criticality/Size")
                  << " m): bisection on the bath temperature, each trial a run through End time = "
                  << scene.get_double("Time/End time") << " s"
                  << (scene.get_double("Chemistry/Frank-Kamenetskii reference temperature") > 0 ?
                        ", Frank-Kamenetskii exponential approximation" :
                        "")
                  << std::endl;
      double       low       = scene.get_double("Chemistry/Criticality/Lower");
      double       high      = scene.get_double("Chemistry/Criticality/Upper");
      const double tolerance = scene.get_double("Chemistry/Criticality/Relative tolerance");
      const double halvings  = std::ceil(std::log2((high - low) / (tolerance * 0.5 * (low + high))));
      const unsigned int most_trials = 2 + static_cast<unsigned int>(std::max(halvings, 0.0));
      progress = std::make_unique<StudyProgress>(std::cout, root && !options.deterministic, "trials (at most)",
                                                 most_trials, 1.0);
      if (run_trial(low))
        scene.fail("Chemistry/Criticality/Lower",
                   "the body ignites at this bath temperature: the bracket must start below criticality");
      if (!run_trial(high))
        scene.fail("Chemistry/Criticality/Upper",
                   "the body does not ignite through End time at this bath temperature: raise it, or the End time");
      while ((high - low) > tolerance * 0.5 * (low + high))
        {
          const double middle = 0.5 * (low + high);
          (run_trial(middle) ? high : low) = middle;
        }
      write_results(low, high, results);
    }

    template <int dim>
    void
    TransientCriticalitySearch<dim>::write_results(const double low, const double high, JsonValue &results) const
    {
      const auto &      step        = model.first_step();
      const std::string geometry    = scene.get("Chemistry/Criticality/Geometry");
      const double      T_c         = 0.5 * (low + high);
      const double      delta_c     = delta_at(T_c);
      const double      reference   = frank_kamenetskii::critical_delta(geometry);
      const double      T_c_formula = frank_kamenetskii::critical_temperature(material.density("the criticality search"),
                                                                         step.heat_of_reaction,
                                                                         step.Z,
                                                                         step.activation_temperature,
                                                                         material.conductivity("the criticality search"),
                                                                         scene.get_double("Chemistry/Criticality/Size"),
                                                                         reference);
      const double delta_error      = std::abs(delta_c - reference) / reference;
      const double T_c_error        = std::abs(T_c - T_c_formula) / T_c_formula;
      double       longest_ignition = 0;
      std::vector<double> temperatures, ignition_times;
      for (const Trial &t : trials)
        {
          temperatures.push_back(t.bath_temperature);
          ignition_times.push_back(t.ignited ? t.time : -1.0);
          if (t.ignited)
            longest_ignition = std::max(longest_ignition, t.time);
        }
      results["geometry"]                            = geometry;
      results["critical_temperature"]                = T_c;
      results["critical_temperature_bracket"]        = std::vector<double>{low, high};
      results["critical_temperature_reference"]      = T_c_formula;
      results["critical_temperature_relative_error"] = T_c_error;
      results["delta_c"]                             = delta_c;
      results["delta_c_reference"]                   = reference;
      results["delta_c_relative_error"]              = delta_error;
      results["trials"]                              = static_cast<unsigned int>(trials.size());
      results["trial_bath_temperatures"]             = temperatures;
      results["trial_ignition_times"]                = ignition_times;
      results["longest_ignition_time"]               = longest_ignition;
      if (root)
        std::cout << format("  chemistry: critical bath temperature %.6f K (bracket %.6f to %.6f K)", T_c, low, high)
                  << format(", the formula's %.6f K (relative difference %.1e)", T_c_formula, T_c_error) << std::endl
                  << "  chemistry: " << geometry
                  << format(", delta_c %.6f against %.6f (relative error %.1e)", delta_c, reference, delta_error)
                  << std::endl
                  << format("  chemistry: the slowest runaway took %.6g s of the %.6g s window",
                            longest_ignition,
                            scene.get_double("Time/End time"))
                  << std::endl;
      const double expected = scene.get_double("Chemistry/Criticality/Expected accuracy");
      if (expected > 0 && !(delta_error <= expected))
        throw RunError("chemistry: delta_c " + std::to_string(delta_c) + " is not within " + std::to_string(expected) +
                       " of the reference " + std::to_string(reference) + " (Chemistry/Criticality/Expected accuracy)");
    }
  } // namespace

  template <int dim>
  int
  search_transient_criticality(const Scene &scene, const RunOptions &options, MPI_Comm comm)
  {
    TransientCriticalitySearch<dim> search(scene, options, comm);
    RunOptions                      quiet_frame = options;
    quiet_frame.quiet                           = true;
    RunReport report(scene, quiet_frame, dim, comm);
    JsonValue results = JsonValue::object();
    try
      {
        search.run(results);
      }
    catch (const std::exception &e)
      {
        report.write_failure(e, results);
        throw;
      }
    report.write_study_completion(results);
    if (dealii::Utilities::MPI::this_mpi_process(comm) == 0)
      std::cout << "Results written to " << report.directory() << std::endl;
    return 0;
  }

  template int
  search_transient_criticality<2>(const Scene &, const RunOptions &, MPI_Comm);
  template int
  search_transient_criticality<3>(const Scene &, const RunOptions &, MPI_Comm);
} // namespace ember
