#pragma once

#include <ember/discretization/shape_data.h>

#include <deal.II/base/tensor.h>

#include <vector>

namespace ember
{
  /**
   * A cell's shape data compressed point by point: at each quadrature point,
   * only the local unknowns whose shape function reaches it (a nonzero value,
   * gradient or test gradient), with their gradients and values stored
   * contiguously.
   *
   * ShapeData lists, at every point, every unknown of the whole cell. For a
   * finite element that is exact; for reproducing kernels a cell's unknowns
   * are the union of its points' supports, and each point sees only a third
   * or so of them. Explicit dynamics sums over the unknowns at every point and
   * every sub-step, so it reads this form and skips the zeros.
   */
  template <int dim>
  class PointSupports
  {
  public:
    /** The unknowns at one point: local indices into the cell's unknowns and their shape data. */
    struct AtPoint
    {
      const unsigned int *          local;
      const dealii::Tensor<1, dim> *gradient;
      const dealii::Tensor<1, dim> *test_gradient;
      const double *                value;
      unsigned int                  size;
      /**
       * Second derivatives (nodal integration's stabilization), only where
       * they are nonzero: hessian[e] belongs to entry hessian_entry[e] of
       * this point (an index below size), e < n_hessian. A smoothed gradient
       * reaches about twice the unknowns of the second derivatives at the
       * particle, so the stabilization skips half the entries.
       */
      const dealii::Tensor<2, dim> *hessian;
      const unsigned int *          hessian_entry;
      unsigned int                  n_hessian;
    };

    /** Compress @p data (its values, gradients and test gradients) and, if given, @p hessians at its points. */
    void
    reinit(const ShapeData<dim> &data, const PointMajorTable<dealii::Tensor<2, dim>> *hessians = nullptr);

    AtPoint
    at_point(const unsigned int q) const
    {
      const unsigned int begin = offsets[q];
      const unsigned int first = hessian_offsets.empty() ? 0 : hessian_offsets[q];
      return {local.data() + begin,
              gradients.data() + begin,
              (test_gradients.empty() ? gradients.data() : test_gradients.data()) + begin,
              values.data() + begin,
              offsets[q + 1] - begin,
              hessians.empty() ? nullptr : hessians.data() + first,
              hessian_entries.empty() ? nullptr : hessian_entries.data() + first,
              hessian_offsets.empty() ? 0 : hessian_offsets[q + 1] - first};
    }

    /** Unknowns kept, summed over the points. */
    std::size_t
    n_entries() const
    {
      return local.size();
    }

    /** Entries kept over entries of the dense tables (1 for a finite element). */
    double
    fill_fraction() const
    {
      return dense_size == 0 ? 1. : static_cast<double>(local.size()) / dense_size;
    }

  private:
    std::vector<unsigned int>           offsets;
    std::vector<unsigned int>           local;
    std::vector<dealii::Tensor<1, dim>> gradients, test_gradients;
    std::vector<double>                 values;
    /** The nonzero second derivatives, point after point, and the entry of its point each belongs to. */
    std::vector<unsigned int>           hessian_offsets, hessian_entries;
    std::vector<dealii::Tensor<2, dim>> hessians;
    std::size_t                         dense_size = 0;
  };
} // namespace ember
