#pragma once

#include <deal.II/base/tensor.h>
#include <deal.II/lac/petsc_vector.h>

#include <ember/discretization/shape_data.h>

#include <vector>

namespace ember
{
  /**
   * A field u^h = sum_i c_i N_i on one cell: the coefficients of the cell's
   * unknowns read from a ghosted PETSc vector once (element access to a
   * PETSc vector is slow), then u^h and grad u^h at the cell's points.
   */
  template <int dim>
  class LocalField
  {
  public:
    /** Read the coefficients of @p data's unknowns from @p ghosted. */
    void
    reinit(const ShapeData<dim> &data, const dealii::PETScWrappers::MPI::Vector &ghosted)
    {
      shape = &data;
      coefficients.resize(data.n_dofs());
      ghosted.extract_subvector_to(data.dof_indices, coefficients);
    }

    double
    coefficient(const unsigned int i) const
    {
      return coefficients[i];
    }

    /** u^h at point @p q. */
    double
    value(const unsigned int q) const
    {
      double u = 0;
      for (unsigned int i = 0; i < coefficients.size(); ++i)
        u += coefficients[i] * shape->values(i, q);
      return u;
    }

    /** grad u^h at point @p q. */
    dealii::Tensor<1, dim>
    gradient(const unsigned int q) const
    {
      dealii::Tensor<1, dim> g;
      for (unsigned int i = 0; i < coefficients.size(); ++i)
        g += coefficients[i] * shape->gradients(i, q);
      return g;
    }

    /** u^h at every point of the cell. */
    void
    values(std::vector<double> &out) const
    {
      out.resize(shape->n_points());
      for (unsigned int q = 0; q < out.size(); ++q)
        out[q] = value(q);
    }

  private:
    const ShapeData<dim> *  shape = nullptr;
    std::vector<double>     coefficients;
  };
} // namespace ember
