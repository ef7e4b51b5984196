#pragma once

#include <deal.II/grid/tria.h>

#include <ember/base/input_error.h>

#include <vector>

namespace ember
{
  /**
   * A volumetric heat source that depends on the temperature, q(T) (W/m^3),
   * with dq/dT, at the points of a cell (fields::heat_source). Steady heat
   * solves -div(k grad T) = q(T) by Newton's method when one is published:
   * the Frank-Kamenetskii problem of the steady thermal-chemical coupling.
   */
  template <int dim>
  class PointHeatSource
  {
  public:
    using cell_iterator = typename dealii::Triangulation<dim>::active_cell_iterator;

    virtual ~PointHeatSource() = default;

    virtual void
    evaluate(const cell_iterator &      cell,
             const std::vector<double> &temperature,
             std::vector<double> &      q,
             std::vector<double> &      dq_dT) const = 0;
  };

  /**
   * Thrown by heat's steady solve when Newton's method with a PointHeatSource
   * does not converge: above criticality no steady temperature exists, and a
   * criticality search takes this as its answer.
   */
  class NoSteadySolution : public RunError
  {
  public:
    using RunError::RunError;
  };
} // namespace ember
