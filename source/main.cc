// The ember executable: parse the command line, read the scene, run it.

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <ember/base/input_error.h>
#include <ember/base/parameter_documentation.h>
#include <ember/base/scene.h>
#include <ember/io/checkpoint.h>
#include <ember/physics/registry.h>
#include <ember/simulation.h>
#include <ember/simulation/parameters.h>
#include <ember/studies/refinement_study.h>
#include <ember/studies/transient_criticality_search.h>

#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

namespace
{
  struct CommandLine
  {
    std::string                                       scene_file;
    /** --resume DIR: the checkpoint folder to go on from. */
    std::string                                       resume;
    std::vector<std::pair<std::string, std::string>> overrides;
    ember::RunOptions                                 options;
    bool                                              help             = false;
    bool                                              version          = false;
    std::string                                       print_parameters; // "", "prm" or "markdown"
  };

  void
  print_help(std::ostream &out)
  {
    out << "Ember " << EMBER_VERSION
        << ": mechanically induced reaction in energetic materials, on deal.II.\n\n"
           "Usage:\n"
           "  ember SCENE.prm [--set \"Section/Name=value\"]... [--output-dir DIR] [--deterministic]\n"
           "  ember --resume CHECKPOINT [--set ...] [--output-dir DIR]\n"
           "  ember --print-parameters [prm|markdown]\n"
           "  ember --help | --version\n\n"
           "Options:\n"
           "  --set \"A/B/Name=value\"  override a parameter of the scene (repeatable)\n"
           "  --output-dir DIR         write results to DIR instead of Output/Directory\n"
           "  --resume CHECKPOINT      go on from a checkpoint folder (<output>/checkpoint, written\n"
           "                           by Output/Checkpoint interval) with the same number of\n"
           "                           ranks; results go on in the folder that holds it\n"
           "  --deterministic          leave wall times, progress and timer tables out of the\n"
           "                           screen log (for regression tests)\n"
           "  --print-parameters FMT   print every parameter with default, pattern and description\n\n"
           "Physics (subsection Physics / set Enabled = ...):\n";
    for (const auto &[name, entry] : ember::PhysicsRegistry::instance().entries())
      out << "  " << name << std::string(name.size() < 12 ? 12 - name.size() : 1, ' ')
          << entry.description << "\n";
    out << "\nEvery run writes <output dir>/summary.json; exit status 0: completed, 1: the run "
           "failed, 2: bad input.\n";
  }

  /** Output/Checkpoint interval or wall interval, if the scene sets either (a study refuses them). */
  std::string
  checkpoint_parameter_set(const ember::Scene &scene)
  {
    for (const std::string path : {"Output/Checkpoint interval", "Output/Checkpoint wall interval"})
      if (scene.get_double(path) > 0)
        return path;
    return "";
  }

  /** A study of many runs (a criticality search, a refinement study), or the scene once. */
  template <int dim>
  int
  run_chosen(const ember::Scene &scene, const ember::RunOptions &options, MPI_Comm comm)
  {
    const bool study = ember::wants_transient_criticality_search(scene) || ember::wants_refinement_study(scene);
    if (study && !checkpoint_parameter_set(scene).empty())
      scene.fail(checkpoint_parameter_set(scene),
                 "a study of many runs (a refinement study, a criticality search) does not checkpoint; "
                 "checkpoint single runs");
    if (ember::wants_transient_criticality_search(scene))
      return ember::search_transient_criticality<dim>(scene, options, comm);
    if (ember::wants_refinement_study(scene))
      ember::run_refinement_study<dim>(scene, options, comm);
    else
      ember::run_scene<dim>(scene, options, comm);
    return 0;
  }

  /** The --set overrides of the run that wrote @p manifest ("Path=value" each). */
  std::vector<std::pair<std::string, std::string>>
  recorded_overrides(const ember::CheckpointManifest &manifest)
  {
    std::vector<std::pair<std::string, std::string>> overrides;
    for (const auto &o : manifest.overrides)
      {
        const auto equal = o.find('=');
        ember::require_input(equal != std::string::npos, "checkpoint manifest: cannot read override '" + o + "'");
        overrides.emplace_back(o.substr(0, equal), o.substr(equal + 1));
      }
    return overrides;
  }

  CommandLine
  parse_command_line(const int argc, char **argv)
  {
    CommandLine line;
    for (int i = 1; i < argc; ++i)
      {
        const std::string argument = argv[i];
        auto              next     = [&]() -> std::string {
          if (i + 1 >= argc)
            throw ember::InputError("option " + argument + " needs a value (see ember --help)");
          return argv[++i];
        };
        if (argument == "--help" || argument == "-h")
          line.help = true;
        else if (argument == "--version")
          line.version = true;
        else if (argument == "--print-parameters")
          {
            line.print_parameters = "prm";
            if (i + 1 < argc && argv[i + 1][0] != '-')
              line.print_parameters = argv[++i];
            if (line.print_parameters != "prm" && line.print_parameters != "markdown")
              throw ember::InputError("--print-parameters takes prm or markdown, not '" +
                                      line.print_parameters + "'");
          }
        else if (argument == "--set")
          {
            const std::string assignment = next();
            const auto        equal      = assignment.find('=');
            if (equal == std::string::npos || equal == 0)
              throw ember::InputError("--set '" + assignment +
                                      "': expected \"Section/Name=value\"");
            line.overrides.emplace_back(ember::trim(assignment.substr(0, equal)),
                                        ember::trim(assignment.substr(equal + 1)));
          }
        else if (argument == "--output-dir")
          line.options.output_directory = next();
        else if (argument == "--resume")
          line.resume = next();
        else if (argument == "--deterministic")
          line.options.deterministic = true;
        else if (!argument.empty() && argument[0] == '-')
          throw ember::InputError("unknown option '" + argument + "' (see ember --help)");
        else if (line.scene_file.empty())
          line.scene_file = argument;
        else
          throw ember::InputError("more than one scene file given ('" + line.scene_file + "', '" +
                                  argument + "')");
      }
    if (!line.resume.empty() && !line.scene_file.empty())
      throw ember::InputError("--resume " + line.resume + " and scene file '" + line.scene_file +
                              "': a resumed run takes its scene from the checkpoint (change values with --set)");
    if (!line.help && !line.version && line.print_parameters.empty() && line.scene_file.empty() &&
        line.resume.empty())
      throw ember::InputError("no scene file given (usage: ember SCENE.prm; see ember --help)");
    return line;
  }
  /** Where the scene comes from: the file and --set overrides, or a checkpoint's copy and its overrides. */
  struct SceneSource
  {
    std::string                                       file;
    std::vector<std::pair<std::string, std::string>> overrides;
    std::string                                       relative_paths_from;
  };

  /**
   * The scene of @p line; with --resume, the checkpoint's (checked whole:
   * manifest, ranks, sizes, checksums, before any output is touched), which
   * goes into @p options with the folder that holds it as the default output.
   */
  SceneSource
  scene_source(const CommandLine &line, ember::RunOptions &options, MPI_Comm comm)
  {
    if (line.resume.empty())
      return {line.scene_file, line.overrides, ""};
    const auto checkpoint = std::make_shared<const ember::CheckpointReader>(line.resume, comm);
    options.resume        = checkpoint;
    SceneSource source{checkpoint->scene_file(), recorded_overrides(checkpoint->manifest()),
                       checkpoint->manifest().scene_folder};
    source.overrides.insert(source.overrides.end(), line.overrides.begin(), line.overrides.end());
    if (options.output_directory.empty())
      {
        auto folder = std::filesystem::absolute(line.resume).lexically_normal();
        if (folder.filename().empty()) // written with a trailing '/'
          folder = folder.parent_path();
        options.output_directory = folder.parent_path().string();
      }
    return source;
  }

  /** A resumed scene is a single run of the checkpoint's dimension. */
  void
  check_resumable(const ember::Scene &scene, const ember::CheckpointReader &checkpoint, const long dim)
  {
    ember::require_input(!ember::wants_transient_criticality_search(scene) && !ember::wants_refinement_study(scene),
                         "--resume " + checkpoint.folder() + ": a study of many runs does not resume");
    ember::require_input(checkpoint.manifest().dimension == dim,
                         "--resume " + checkpoint.folder() + ": the checkpoint is of a " +
                           std::to_string(checkpoint.manifest().dimension) + "d run, the scene says Dimension = " +
                           std::to_string(dim));
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const MPI_Comm comm = MPI_COMM_WORLD;
  const bool     root = dealii::Utilities::MPI::this_mpi_process(comm) == 0;

  try
    {
      const CommandLine line = parse_command_line(argc, argv);
      if (line.help)
        {
          if (root)
            print_help(std::cout);
          return 0;
        }
      if (line.version)
        {
          if (root)
            std::cout << "ember " << EMBER_VERSION << " (deal.II " << DEAL_II_PACKAGE_VERSION << ")\n";
          return 0;
        }

      dealii::ParameterHandler prm;
      ember::declare_all_parameters(prm);
      if (!line.print_parameters.empty())
        {
          if (root)
            {
              if (line.print_parameters == "markdown")
                ember::print_parameters_markdown(prm, std::cout);
              else
                prm.print_parameters(std::cout, dealii::ParameterHandler::PRM);
            }
          return 0;
        }

      ember::RunOptions  options = line.options;
      const SceneSource  source  = scene_source(line, options, comm);
      const ember::Scene scene(prm, source.file, source.overrides, source.relative_paths_from);
      const long         dim = scene.get_integer("Dimension");
      if (options.resume)
        check_resumable(scene, *options.resume, dim);
      if (dim == 2)
        return run_chosen<2>(scene, options, comm);
      return run_chosen<3>(scene, options, comm);
    }
  catch (const ember::InputError &e)
    {
      if (root)
        std::cerr << "ember: error: " << e.what() << std::endl;
      return 2;
    }
  catch (const ember::RunError &e)
    {
      if (root)
        std::cerr << "ember: run failed: " << e.what() << std::endl;
      return 1;
    }
  catch (const std::exception &e)
    {
      // Not expected: possibly raised on one rank only, so stop all of them
      // rather than leave the others waiting in a collective call.
      std::cerr << "ember: internal error: " << ember::deal_ii_message(e) << std::endl;
      MPI_Abort(comm, 3);
      return 3;
    }
}
