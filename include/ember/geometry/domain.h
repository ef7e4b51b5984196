#pragma once

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/distributed/tria.h>

#include <cmath>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

namespace ember
{
  class Scene;

  /**
   * The body a scene simulates: a distributed triangulation made by a deal.II
   * GridGenerator function or read from a gmsh mesh (.msh, or a .geo script
   * meshed by the gmsh executable), globally refined, with named boundaries.
   */
  template <int dim>
  class Domain
  {
  public:
    static void
    declare_parameters(dealii::ParameterHandler &prm);

    /**
     * Build the mesh described by the scene's Geometry section, refined
     * @p extra_refinements times beyond "Global refinement" (convergence
     * studies add one a cycle). A .geo script is meshed into
     * @p work_directory.
     */
    Domain(const Scene &      scene,
           MPI_Comm           mpi_communicator,
           unsigned int       extra_refinements,
           const std::string &work_directory);

    const dealii::parallel::distributed::Triangulation<dim> &
    triangulation() const;
    dealii::parallel::distributed::Triangulation<dim> &
    triangulation();

    MPI_Comm
    communicator() const;

    /**
     * The boundary ids listed by the scene parameter @p path: names from
     * "Boundary names", plain numbers, or "all". An unknown name is an
     * InputError that lists the names the mesh has.
     */
    std::set<dealii::types::boundary_id>
    boundary_ids(const Scene &scene, const std::string &path) const;

    /**
     * The same mesh, whole, on every rank: a serial Triangulation made the
     * same way and refined alike (built on first use). The particle layer
     * takes its geometry (particles, in-domain distances) from it, so every
     * rank sees the same particles whatever the partition.
     */
    const dealii::Triangulation<dim> &
    serial_triangulation() const;

    /**
     * The cell of serial_triangulation() that is @p cell of the distributed
     * mesh (found by its centre; the two meshes are refined alike).
     */
    typename dealii::Triangulation<dim>::active_cell_iterator
    serial_twin(const typename dealii::Triangulation<dim>::active_cell_iterator &cell) const;

    /**
     * Whether the mesh is the meridian half-plane of a body of revolution
     * (Geometry/Coordinate system = axisymmetric, 2d): x = r, y = z.
     */
    bool
    axisymmetric() const;

    /**
     * The factor that turns the mesh's measure at @p x into the body's:
     * 2 pi x[0] for an axisymmetric body, 1 otherwise. The bases fold it into
     * ShapeData::JxW, so every weak form integrates over the real body.
     */
    double
    measure_weight(const dealii::Point<dim> &x) const
    {
      return axisymmetric_body ? 2 * M_PI * x[0] : 1.0;
    }

    /** The largest cell diameter (over all ranks). */
    double
    maximal_cell_diameter() const;

    /** One line: shape, cells, refinement, boundaries. */
    std::string
    description() const;

  private:
    MPI_Comm                                          mpi_communicator;
    dealii::parallel::distributed::Triangulation<dim> tria;
    std::map<std::string, dealii::types::boundary_id> names;
    std::set<dealii::types::boundary_id>              ids_on_mesh;
    std::string                                       source;
    std::string                                       generator;
    std::string                                       generator_arguments;
    std::string                                       mesh_file; ///< the .msh read, if any
    unsigned int                                      refinements = 0;
    bool                                              axisymmetric_body = false;
    mutable std::unique_ptr<dealii::Triangulation<dim>> serial;
    struct SerialIndex;
    mutable std::shared_ptr<SerialIndex> serial_index;

    void
    read_mesh_file(const Scene &scene, const std::string &work_directory);
    /** gmsh's -setnumber options from Geometry/Mesh script numbers (checked). */
    std::string
    mesh_script_numbers(const Scene &scene) const;

    /** Make the coarse mesh in @p t, from the generator or the mesh file. */
    void
    make_coarse_mesh(dealii::Triangulation<dim> &t) const;
  };
} // namespace ember
