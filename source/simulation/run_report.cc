#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>

#include <ember/base/build_info.h>
#include <ember/base/scene.h>
#include <ember/io/checkpoint.h>
#include <ember/io/screen_log.h>
#include <ember/simulation.h>
#include <ember/simulation/parameter_record.h>
#include <ember/simulation/run_report.h>

#include <filesystem>
#include <iostream>
#include <thread>

namespace ember
{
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
    summary["commit"]           = build_info::commit();
    summary["build_type"]       = build_info::build_type();
    summary["cores"]            = static_cast<long>(std::thread::hardware_concurrency());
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

  RunReport::RunReport(const Scene &scene, const RunOptions &options, const unsigned int dim, MPI_Comm comm)
    : scene(scene)
    , options(options)
    , dim(dim)
    , comm(comm)
    , root(dealii::Utilities::MPI::this_mpi_process(comm) == 0)
    , start(std::chrono::steady_clock::now())
    , folder(output_directory(scene, options))
  {
    screen = std::make_unique<dealii::ConditionalOStream>(std::cout, root && !options.quiet);
    // Timed on each rank by itself (no communicator): a failing run must be
    // able to unwind without a collective call in the timer's destructor.
    timers = std::make_unique<dealii::TimerOutput>(*screen, dealii::TimerOutput::never, dealii::TimerOutput::wall_times);
    if (root)
      {
        std::filesystem::create_directories(folder);
        std::filesystem::remove(folder + "/summary.json");
        screen_log = std::make_unique<ScreenLog>(folder + "/log.txt", options.resume != nullptr);
      }
    MPI_Barrier(comm);
    record = summary_header(scene, dim, comm, folder);
    keep_run_record();
  }

  RunReport::~RunReport() = default;

  void
  RunReport::keep_run_record()
  {
    namespace fs                 = std::filesystem;
    const std::string as_given   = folder + "/scene.prm";
    JsonValue         run_record = JsonValue::object();
    run_record["scene_as_given"] = "scene.prm";
    run_record["parameters"]     = "parameters.prm";
    run_record["parameters_json"] = "parameters.json";
    run_record["log"]            = "log.txt";
    JsonValue overrides          = JsonValue::array();
    for (const auto &[path, value] : scene.overrides())
      overrides.push_back(path + "=" + value);
    run_record["overrides"] = overrides;
    if (options.resume)
      {
        JsonValue resumed              = JsonValue::object();
        resumed["checkpoint"]          = options.resume->folder();
        resumed["step"]                = options.resume->manifest().step;
        resumed["time"]                = options.resume->manifest().time;
        run_record["resumed_from"]     = resumed;
      }
    record["run_record"]    = run_record;
    if (!root)
      return;
    std::error_code same_error;
    if (!(fs::exists(as_given) && fs::equivalent(scene.file(), as_given, same_error)))
      fs::copy_file(scene.file(), as_given, fs::copy_options::overwrite_existing);
    write_changed_parameters(scene.parameters(), folder + "/parameters.prm");
    // Short: values only; the descriptions are in doc/parameters.md.
    scene.parameters().print_parameters(folder + "/parameters.json", dealii::ParameterHandler::ShortJSON);
  }

  void
  RunReport::print_header() const
  {
    const unsigned int n_ranks = dealii::Utilities::MPI::n_mpi_processes(comm);
    *screen << "Ember " << EMBER_VERSION << ": scene " << scene.file() << ", " << dim << "d";
    if (!options.deterministic)
      *screen << ", " << n_ranks << " MPI rank" << (n_ranks > 1 ? "s" : "");
    const auto enabled = scene.get_list("Physics/Enabled");
    *screen << "\nPhysics enabled: ";
    for (std::size_t i = 0; i < enabled.size(); ++i)
      *screen << (i > 0 ? ", " : "") << enabled[i];
    *screen << std::endl;
  }

  dealii::ConditionalOStream &
  RunReport::log()
  {
    return *screen;
  }

  dealii::TimerOutput &
  RunReport::timer()
  {
    return *timers;
  }

  const std::string &
  RunReport::directory() const
  {
    return folder;
  }

  JsonValue &
  RunReport::summary()
  {
    return record;
  }

  double
  RunReport::wall_seconds() const
  {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }

  void
  RunReport::record_peak_memory()
  {
    // Each rank's peak resident memory (the kernel's VmHWM), for the
    // memory-per-rank figures of scaling studies; not in results, since it
    // is no result of the scene and differs from run to run.
    dealii::Utilities::System::MemoryStats stats;
    dealii::Utilities::System::get_memory_stats(stats);
    JsonValue per_rank = JsonValue::array();
    for (const unsigned long kilobytes : dealii::Utilities::MPI::all_gather(comm, stats.VmHWM))
      per_rank.push_back(JsonValue(kilobytes / 1024.0));
    record["peak_memory_per_rank_mb"] = per_rank;
  }

  void
  RunReport::write_failure(const std::exception &error, const JsonValue &results)
  {
    record["status"]    = "failed";
    record["message"]   = error.what();
    record["results"]   = results;
    record["wall_time"] = wall_seconds();
    if (root)
      {
        write_json_file(folder + "/summary.json", record);
        screen_log->write_to_file(std::string("failed: ") + error.what() + "\n");
      }
  }

  void
  RunReport::write_study_completion(const JsonValue &results)
  {
    record["status"]    = "completed";
    record["results"]   = results;
    record["wall_time"] = wall_seconds();
    record_peak_memory();
    if (root)
      write_json_file(folder + "/summary.json", record);
  }

  void
  RunReport::write_completion(const JsonValue &results, const unsigned long n_unknowns)
  {
    record["status"]     = "completed";
    record["n_unknowns"] = n_unknowns;
    record["wall_time"]  = wall_seconds();
    JsonValue sections   = JsonValue::object();
    for (const auto &[section, seconds] : timers->get_summary_data(dealii::TimerOutput::total_wall_time))
      sections[section] = seconds;
    record["timers"]  = sections;
    record["results"] = results;
    record_peak_memory();
    if (root)
      write_json_file(folder + "/summary.json", record);

    *screen << "Timed sections:";
    for (const auto &[section, seconds] : timers->get_summary_data(dealii::TimerOutput::total_wall_time))
      *screen << " [" << section << "]";
    *screen << std::endl;
    if (!options.deterministic && !options.quiet)
      timers->print_summary();
    *screen << "Results written to " << folder << std::endl;
  }
} // namespace ember
