#include <deal.II/base/mpi.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_in.h>
#include <deal.II/numerics/rtree.h>

#include <ember/base/input_error.h>
#include <ember/base/scene.h>
#include <ember/geometry/domain.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

namespace ember
{
  template <int dim>
  void
  Domain<dim>::declare_parameters(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Geometry");
    prm.declare_entry("Generator",
                      "hyper_cube",
                      dealii::Patterns::Anything(),
                      "Name of the deal.II GridGenerator function that makes the coarse mesh, "
                      "e.g. hyper_cube, hyper_rectangle, hyper_L, hyper_ball, cylinder, "
                      "plate_with_a_hole, hyper_cube_slit. Ignored when a mesh file is given.");
    prm.declare_entry("Generator arguments",
                      "0 : 1 : true",
                      dealii::Patterns::Anything(),
                      "Arguments of the generator function separated by ':' (points as comma "
                      "lists), in the order of its deal.II signature; e.g. '0 : 1 : true' for "
                      "hyper_cube(left, right, colorize).");
    prm.declare_entry("Mesh file",
                      "",
                      dealii::Patterns::FileName(),
                      "A gmsh mesh (.msh) or gmsh script (.geo, meshed by the gmsh executable) "
                      "to read instead of a generator; relative to the scene file's folder.");
    prm.declare_entry("Mesh script numbers",
                      "",
                      dealii::Patterns::List(dealii::Patterns::Anything()),
                      "Numbers handed to a .geo mesh script, as 'name=value' pairs separated by "
                      "commas (gmsh -setnumber): the script reads them through DefineConstant, "
                      "e.g. 'n=16' for the cells across the radius of prm/taylor_bar_quarter.geo.");
    prm.declare_entry("Global refinement",
                      "3",
                      dealii::Patterns::Integer(0, 20),
                      "Number of global refinements of the coarse mesh.");
    prm.declare_entry("Boundary names",
                      "",
                      dealii::Patterns::List(dealii::Patterns::Anything()),
                      "Names for boundary ids, as 'name=id' pairs separated by commas, e.g. "
                      "'left=0, right=1'. Boundary conditions may use the names, the ids, or all.");
    prm.declare_entry("Coordinate system",
                      "cartesian",
                      dealii::Patterns::Selection("cartesian|axisymmetric"),
                      "cartesian: the mesh is the body (a 2d mesh is a slab of unit thickness). "
                      "axisymmetric (2d only): the mesh is the meridian half-plane of a body of "
                      "revolution, x the radius r >= 0 and y the axis z; every volume and surface "
                      "integral of every physics carries the weight 2 pi r.");
    prm.leave_subsection();
  }

  template <int dim>
  Domain<dim>::Domain(const Scene &      scene,
                      MPI_Comm           mpi_communicator,
                      const unsigned int extra_refinements,
                      const std::string &work_directory)
    : mpi_communicator(mpi_communicator)
    , tria(mpi_communicator,
           typename dealii::Triangulation<dim>::MeshSmoothing(
             dealii::Triangulation<dim>::smoothing_on_refinement |
             dealii::Triangulation<dim>::smoothing_on_coarsening))
  {
    if (!trim(scene.get("Geometry/Mesh file")).empty())
      read_mesh_file(scene, work_directory);
    else
      {
        generator                   = trim(scene.get("Geometry/Generator"));
        generator_arguments         = scene.get("Geometry/Generator arguments");
        const std::string &arguments = generator_arguments;
        try
          {
            make_coarse_mesh(tria);
          }
        catch (const std::exception &e)
          {
            scene.fail("Geometry/Generator",
                       "cannot make a " + std::to_string(dim) + "d mesh with arguments '" +
                         arguments + "': " + deal_ii_message(e));
          }
        if (tria.n_global_active_cells() == 0)
          scene.fail("Geometry/Generator",
                     "not a deal.II GridGenerator function available in " +
                       std::to_string(dim) + "d");
        source = generator + "(" + arguments + ")";
      }

    for (const auto &pair : scene.get_list("Geometry/Boundary names"))
      {
        const auto equal = pair.find('=');
        if (equal == std::string::npos)
          scene.fail("Geometry/Boundary names", "'" + pair + "' is not of the form name=id");
        try
          {
            names[trim(pair.substr(0, equal))] =
              static_cast<dealii::types::boundary_id>(std::stoul(pair.substr(equal + 1)));
          }
        catch (const std::exception &)
          {
            scene.fail("Geometry/Boundary names", "the id in '" + pair + "' is not a number");
          }
      }

    refinements = scene.get_integer("Geometry/Global refinement") + extra_refinements;
    tria.refine_global(refinements);

    axisymmetric_body = scene.get("Geometry/Coordinate system") == "axisymmetric";
    if (axisymmetric_body)
      {
        if (dim != 2)
          scene.fail("Geometry/Coordinate system",
                     "axisymmetric needs a 2d mesh (the meridian half-plane), this scene is " +
                       std::to_string(dim) + "d");
        // The radius is x: the mesh must not reach across the axis x = 0.
        double min_x = std::numeric_limits<double>::max(), max_x = 0;
        for (const auto &cell : tria.active_cell_iterators())
          if (cell->is_locally_owned())
            for (const unsigned int v : cell->vertex_indices())
              {
                min_x = std::min(min_x, cell->vertex(v)[0]);
                max_x = std::max(max_x, std::abs(cell->vertex(v)[0]));
              }
        min_x = dealii::Utilities::MPI::min(min_x, mpi_communicator);
        max_x = dealii::Utilities::MPI::max(max_x, mpi_communicator);
        if (min_x < -1e-12 * max_x)
          {
            std::ostringstream message;
            message << "axisymmetric: x is the radius, but the mesh reaches x = " << min_x
                    << " < 0; put the axis at x = 0 and the body at x >= 0";
            scene.fail("Geometry/Coordinate system", message.str());
          }
      }

    // Boundary ids present anywhere on the mesh (each rank sees only its part).
    std::vector<unsigned int> local_ids;
    for (const auto &face : tria.active_face_iterators())
      if (face->at_boundary())
        local_ids.push_back(face->boundary_id());
    for (const auto &rank_ids : dealii::Utilities::MPI::all_gather(mpi_communicator, local_ids))
      for (const unsigned int id : rank_ids)
        ids_on_mesh.insert(static_cast<dealii::types::boundary_id>(id));
    source += ", " + std::to_string(refinements) + " refinements";
    if (axisymmetric_body)
      source += ", axisymmetric (x = r, y = z)";
  }

  template <int dim>
  bool
  Domain<dim>::axisymmetric() const
  {
    return axisymmetric_body;
  }

  template <int dim>
  std::string
  Domain<dim>::mesh_script_numbers(const Scene &scene) const
  {
    // Checked here, since they go on gmsh's command line.
    const std::string parameter = "Geometry/Mesh script numbers";
    std::string       options;
    for (const auto &pair : scene.get_list(parameter))
      {
        const auto        equal = pair.find('=');
        const std::string name  = trim(pair.substr(0, equal));
        const std::string value = equal == std::string::npos ? "" : trim(pair.substr(equal + 1));
        const bool        good_name =
          !name.empty() && !std::isdigit(static_cast<unsigned char>(name[0])) &&
          std::all_of(name.begin(), name.end(), [](const char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
        if (!good_name || !dealii::Patterns::Double().match(value))
          scene.fail(parameter, "'" + pair + "' is not of the form name=number");
        options += " -setnumber " + name + " " + value;
      }
    return options;
  }

  template <int dim>
  void
  Domain<dim>::read_mesh_file(const Scene &scene, const std::string &work_directory)
  {
    const std::string parameter = "Geometry/Mesh file";
    std::string       file      = scene.get_path(parameter);
    {
      std::ifstream probe(file);
      if (!probe)
        scene.fail(parameter, "cannot open '" + file + "' (it does not exist or is not readable)");
    }

    const std::string extension = std::filesystem::path(file).extension().string();
    if (extension == ".geo")
      {
        // Mesh the script on rank 0, then every rank reads the same .msh.
        const std::string msh =
          work_directory + "/" + std::filesystem::path(file).stem().string() + ".msh";
        // Checked on every rank: a bad number must stop all of them, not
        // leave the others waiting for rank 0's gmsh.
        const std::string numbers = mesh_script_numbers(scene);
        int               status  = 0;
        if (dealii::Utilities::MPI::this_mpi_process(mpi_communicator) == 0)
          {
            std::filesystem::create_directories(work_directory);
            const std::string command = "gmsh -" + std::to_string(dim) + " -format msh2 -v 1" + numbers +
                                        " -o '" + msh + "' '" + file + "' > '" + msh + ".log' 2>&1";
            status = std::system(command.c_str());
          }
        status = dealii::Utilities::MPI::broadcast(mpi_communicator, status, 0);
        if (status != 0)
          scene.fail(parameter, "gmsh could not mesh the script (see " + msh + ".log)");
        file = msh;
      }
    else if (extension != ".msh")
      scene.fail(parameter, "expected a gmsh .msh mesh or .geo script");
    else if (!scene.get_list("Geometry/Mesh script numbers").empty())
      scene.fail("Geometry/Mesh script numbers", "only a .geo mesh script takes numbers, '" + file + "' is a mesh");

    mesh_file = file;
    try
      {
        make_coarse_mesh(tria);
      }
    catch (const std::exception &e)
      {
        scene.fail(parameter, "cannot read '" + file + "' as a " + std::to_string(dim) +
                                "d gmsh mesh: " + deal_ii_message(e));
      }
    source = file;
  }

  template <int dim>
  void
  Domain<dim>::make_coarse_mesh(dealii::Triangulation<dim> &t) const
  {
    if (!mesh_file.empty())
      {
        dealii::GridIn<dim> grid_in(t);
        std::ifstream       in(mesh_file);
        grid_in.read_msh(in);
      }
    else
      dealii::GridGenerator::generate_from_name_and_arguments(t, generator, generator_arguments);
  }

  template <int dim>
  const dealii::Triangulation<dim> &
  Domain<dim>::serial_triangulation() const
  {
    if (!serial)
      {
        serial = std::make_unique<dealii::Triangulation<dim>>();
        make_coarse_mesh(*serial);
        serial->refine_global(refinements);
      }
    return *serial;
  }

  /** The serial mesh's cells by their centres, in an R-tree. */
  template <int dim>
  struct Domain<dim>::SerialIndex
  {
    std::vector<dealii::Point<dim>>                                        centres;
    std::vector<typename dealii::Triangulation<dim>::active_cell_iterator> cells;
    decltype(dealii::pack_rtree_of_indices(std::declval<const std::vector<dealii::Point<dim>> &>())) tree;

    explicit SerialIndex(const dealii::Triangulation<dim> &mesh)
      : centres(collect_centres(mesh))
      , tree(dealii::pack_rtree_of_indices(centres))
    {
      for (const auto &cell : mesh.active_cell_iterators())
        cells.push_back(cell);
    }

    static std::vector<dealii::Point<dim>>
    collect_centres(const dealii::Triangulation<dim> &mesh)
    {
      std::vector<dealii::Point<dim>> c;
      for (const auto &cell : mesh.active_cell_iterators())
        c.push_back(cell->center());
      return c;
    }
  };

  template <int dim>
  typename dealii::Triangulation<dim>::active_cell_iterator
  Domain<dim>::serial_twin(const typename dealii::Triangulation<dim>::active_cell_iterator &cell) const
  {
    if (!serial_index)
      serial_index = std::make_shared<SerialIndex>(serial_triangulation());
    namespace bgi = boost::geometry::index;
    for (const unsigned int i : serial_index->tree | bgi::adaptors::queried(bgi::nearest(cell->center(), 1)))
      return serial_index->cells[i];
    throw std::logic_error("Domain: the serial mesh has no cells");
  }

  template <int dim>
  const dealii::parallel::distributed::Triangulation<dim> &
  Domain<dim>::triangulation() const
  {
    return tria;
  }

  template <int dim>
  dealii::parallel::distributed::Triangulation<dim> &
  Domain<dim>::triangulation()
  {
    return tria;
  }

  template <int dim>
  MPI_Comm
  Domain<dim>::communicator() const
  {
    return mpi_communicator;
  }

  template <int dim>
  std::set<dealii::types::boundary_id>
  Domain<dim>::boundary_ids(const Scene &scene, const std::string &path) const
  {
    std::set<dealii::types::boundary_id> ids;
    for (const std::string &item : scene.get_list(path))
      {
        if (item == "all")
          {
            ids.insert(ids_on_mesh.begin(), ids_on_mesh.end());
            continue;
          }
        const auto named = names.find(item);
        if (named != names.end())
          {
            ids.insert(named->second);
            continue;
          }
        char *             end = nullptr;
        const unsigned long id = std::strtoul(item.c_str(), &end, 10);
        if (end != item.c_str() && *end == '\0' &&
            ids_on_mesh.count(static_cast<dealii::types::boundary_id>(id)) > 0)
          {
            ids.insert(static_cast<dealii::types::boundary_id>(id));
            continue;
          }
        std::string known;
        for (const auto &[name, id] : names)
          known += " " + name + "=" + std::to_string(id);
        std::string on_mesh;
        for (const auto id : ids_on_mesh)
          on_mesh += " " + std::to_string(id);
        scene.fail(path, "unknown boundary '" + item + "' (named:" + (known.empty() ? " none" : known) +
                           "; ids on the mesh:" + on_mesh + "; or all)");
      }
    return ids;
  }

  template <int dim>
  double
  Domain<dim>::maximal_cell_diameter() const
  {
    double h = 0;
    for (const auto &cell : tria.active_cell_iterators())
      if (cell->is_locally_owned())
        h = std::max(h, cell->diameter());
    return dealii::Utilities::MPI::max(h, mpi_communicator);
  }

  template <int dim>
  std::string
  Domain<dim>::description() const
  {
    std::string boundaries;
    for (const auto id : ids_on_mesh)
      {
        std::string label = std::to_string(id);
        for (const auto &[name, named_id] : names)
          if (named_id == id)
            label = name + "=" + label;
        boundaries += (boundaries.empty() ? "" : ", ") + label;
      }
    return std::to_string(dim) + "d mesh " + source + ": " +
           std::to_string(tria.n_global_active_cells()) + " cells; boundaries " + boundaries;
  }

  template class Domain<2>;
  template class Domain<3>;
} // namespace ember
