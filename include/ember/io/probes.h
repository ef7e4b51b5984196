#pragma once

#include <deal.II/base/point.h>
#include <deal.II/lac/petsc_vector.h>

#include <ember/discretization/shape_data.h>

#include <functional>
#include <vector>

namespace ember
{
  class Scene;
  template <int dim>
  class Discretization;
  template <int dim>
  class Domain;

  /**
   * The scene's monitor points (Output/Monitor points), located once: each
   * is evaluated by the lowest rank owning a cell that contains it, with the
   * basis' shape data at the point computed when it was found. Every physics
   * reads its fields there through this one object.
   */
  template <int dim>
  class Probes
  {
  public:
    using cell_iterator = typename dealii::Triangulation<dim>::active_cell_iterator;

    /** Locate @p points; one outside the domain is an InputError on Output/Monitor points. */
    Probes(const Scene &                          scene,
           const std::vector<dealii::Point<dim>> &points,
           const Discretization<dim> &            discretization,
           const Domain<dim> &                    domain);

    unsigned int
    size() const;

    /** u^h of the (ghosted) @p coefficients on the scene's basis at every probe, the same on every rank. */
    std::vector<double>
    field_values(const dealii::PETScWrappers::MPI::Vector &coefficients) const;

    /**
     * @p value(cell, q) at the quadrature point of each probe's cell nearest
     * to it (point state), the same on every rank.
     */
    std::vector<double>
    point_values(const std::function<double(const cell_iterator &, unsigned int)> &value) const;

  private:
    struct Probe
    {
      bool           here = false; ///< evaluated on this rank
      cell_iterator  cell;
      ShapeData<dim> shape;         ///< the basis at the probe
      unsigned int   nearest_point = 0;
    };
    std::vector<Probe> probes;
    MPI_Comm           communicator;

    /** Sum over the ranks of what the evaluating rank of each probe gave. */
    std::vector<double>
    gather(std::vector<double> values) const;
  };
} // namespace ember
