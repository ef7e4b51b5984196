#pragma once

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

namespace ember
{
  /**
   * A rigid, fixed, frictionless plane through @p point with unit normal
   * @p normal pointing into the half-space the body may occupy. Contact is
   * enforced by a penalty traction t = -kappa g n wherever the gap
   * g = (x - point) . n of a boundary point is negative; the penalty force is
   * conservative (it stores kappa g^2 / 2 and gives it back on rebound), so
   * the energy balance sees it as external work.
   */
  template <int dim>
  struct RigidWall
  {
    dealii::Point<dim>     point;
    dealii::Tensor<1, dim> normal;

    double
    gap(const dealii::Point<dim> &x) const
    {
      return (x - point) * normal;
    }
  };
} // namespace ember
