// The run's own record (issue 16): a run's output folder holds the scene as
// given (scene.prm), every parameter's value after the --set overrides
// (parameters.prm: those that differ from their defaults, a scene of its own;
// parameters.json: all), what the screen showed (log.txt), and
// summary.json names them with the overrides, the commit, the build type and
// the core count.

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <ember/base/scene.h>
#include <ember/simulation/parameters.h>
#include <ember/simulation/run_report.h>

#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

using namespace ember;

namespace
{
  std::string
  read(const std::string &file)
  {
    std::ifstream      in(file);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
  }

  /** The first line of @p file that contains @p needle, trimmed; "(none)" if none does. */
  std::string
  line_with(const std::string &file, const std::string &needle)
  {
    std::ifstream in(file);
    std::string   line;
    while (std::getline(in, line))
      if (line.find(needle) != std::string::npos)
        return trim(line);
    return "(none)";
  }

  unsigned int
  count_lines(const std::string &file)
  {
    std::ifstream in(file);
    std::string   line;
    unsigned int  n = 0;
    while (std::getline(in, line))
      ++n;
    return n;
  }

  /** parameters.prm is a scene of its own: what it says End time is. */
  std::string
  rerun_end_time(const std::string &file)
  {
    dealii::ParameterHandler prm;
    declare_all_parameters(prm);
    const Scene scene(prm, file, {});
    return scene.get("Time/End time");
  }

  void
  check_record()
  {
    const std::string given = "# a comment the record keeps\nset Dimension = 2\nsubsection Time\n"
                              "  set End time = 1\nend\n";
    std::ofstream("given.prm") << given;
    dealii::ParameterHandler prm;
    declare_all_parameters(prm);
    const Scene scene(prm, "given.prm", {{"Time/End time", "2.5"}});
    RunOptions  options;
    options.output_directory = "record";
    options.deterministic    = true;
    {
      RunReport report(scene, options, 2, MPI_COMM_WORLD);
      std::cout << "a line the screen shows" << std::endl;
      report.write_completion(JsonValue::object(), 0);
    }
    std::cout << "scene.prm is the scene as given: " << (read("record/scene.prm") == given ? "yes" : "no") << '\n'
              << "parameters.prm: " << line_with("record/parameters.prm", "End time") << '\n'
              << "parameters.json: " << line_with("record/parameters.json", "End time") << '\n'
              << "log.txt: " << line_with("record/log.txt", "a line the screen shows") << '\n'
              << "summary.json: " << line_with("record/summary.json", "overrides") << '\n'
              << "summary.json: " << line_with("record/summary.json", "parameters_json") << '\n'
              << "parameters.prm lines: " << count_lines("record/parameters.prm") << '\n'
              << "parameters.prm read as a scene: End time = " << rerun_end_time("record/parameters.prm") << '\n'
              << "summary.json names the commit, the build type and the cores: "
              << (line_with("record/summary.json", "\"commit\"") != "(none)" &&
                      line_with("record/summary.json", "\"build_type\"") != "(none)" &&
                      line_with("record/summary.json", "\"cores\"") != "(none)" ?
                    "yes" :
                    "no")
              << std::endl;
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  check_record();
}
