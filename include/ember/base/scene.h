#pragma once

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <map>
#include <string>
#include <utility>
#include <vector>

namespace ember
{
  /**
   * A parsed scene: the .prm file plus the command line's --set overrides,
   * read into a ParameterHandler on which every parameter of Ember has been
   * declared.
   *
   * Parameters are addressed by their full path, "Heat/Conductivity". The
   * getters check the physics a value must obey and report a violation as
   * "file:line: Path = value: what is allowed", so the user can go straight
   * to the line at fault.
   */
  class Scene
  {
  public:
    /**
     * Parse @p scene_file into @p prm (already declared), then apply the
     * overrides ("Sub/Sub/Name", "value"). Throws InputError naming the file,
     * line and parameter when the file is missing, a parameter is unknown or a
     * value does not match its pattern. Relative paths in the scene start at
     * @p relative_paths_from, or at the scene file's folder if that is empty
     * (a resumed run reads the copy of its scene in the checkpoint, and its
     * mesh file where the first run found it).
     */
    Scene(dealii::ParameterHandler &                             prm,
          const std::string &                                    scene_file,
          const std::vector<std::pair<std::string, std::string>> &overrides,
          const std::string &                                    relative_paths_from = "");

    const std::string &
    file() const;

    /** The folder, as an absolute path, where relative paths in the scene start. */
    std::string
    relative_path_base() const;

    /** The scene file's name without folder and extension. */
    std::string
    name() const;

    std::string
    get(const std::string &path) const;
    double
    get_double(const std::string &path) const;
    /** A double that must be > 0 (a density, a conductivity, a time step). */
    double
    get_positive_double(const std::string &path) const;
    /** A double that must be >= 0. */
    double
    get_nonnegative_double(const std::string &path) const;
    long
    get_integer(const std::string &path) const;
    bool
    get_bool(const std::string &path) const;
    /** A comma-separated list, entries trimmed, empty entries dropped. */
    std::vector<std::string>
    get_list(const std::string &path, const std::string &separator = ",") const;

    /**
     * A vector of @p dim numbers from a comma-separated list (its pattern
     * has 2 or 3): the first dim of them; fewer is an InputError.
     */
    template <int dim>
    dealii::Tensor<1, dim>
    get_vector(const std::string &path) const;

    /** Points separated by ';', each @p dim comma-separated coordinates. */
    template <int dim>
    std::vector<dealii::Point<dim>>
    get_points(const std::string &path) const;

    /**
     * A file named by a parameter: relative paths are taken relative to the
     * scene file's folder, so scenes can be run from anywhere.
     */
    std::string
    get_path(const std::string &path) const;

    /** Whether the scene file or a --set gives @p path (rather than its default). */
    bool
    is_set(const std::string &path) const;

    /** The first path the scene gives that starts with @p prefix ("" if none). */
    std::string
    first_set_under(const std::string &prefix) const;

    /** "scene.prm:12: Heat/Conductivity = -1" (or "--set Heat/Conductivity=-1"). */
    std::string
    where(const std::string &path) const;

    /** Throw InputError "where(path): message". */
    [[noreturn]] void
    fail(const std::string &path, const std::string &message) const;

    dealii::ParameterHandler &
    parameters() const;

    /** The command line's --set overrides, in order (a study re-reads the scene with more). */
    const std::vector<std::pair<std::string, std::string>> &
    overrides() const;

  private:
    dealii::ParameterHandler &                       prm;
    std::string                                      scene_file;
    /** Where relative paths start, with a trailing '/' ("" : the working folder). */
    std::string                                      path_base;
    std::vector<std::pair<std::string, std::string>> command_line_overrides;
    std::map<std::string, std::string> origin_of_path;
    std::map<unsigned long, std::string> path_at_line;

    /** Note the line of each parameter set; false if the file holds nothing but blanks and comments. */
    bool
    record_line_numbers();
    /** deal.II's message about the scene file, with the file, line, path and what is allowed. */
    std::string
    explain_parse_error(const std::string &message) const;
    /** ": it moved to ..." for a parameter of older scenes that has a new place, else "". */
    static std::string
    moved_to(const std::string &path);
  };

  /** Split "A/B/Name" into {"A","B"} and "Name". */
  std::pair<std::vector<std::string>, std::string>
  split_parameter_path(const std::string &path);

  /** Remove leading and trailing white space. */
  std::string
  trim(const std::string &s);

  /** The one-line message of a deal.II exception (its additional information). */
  std::string
  deal_ii_message(const std::exception &e);
} // namespace ember
