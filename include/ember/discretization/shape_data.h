#pragma once

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>
#include <deal.II/base/types.h>

#include <algorithm>
#include <vector>

namespace ember
{
  /**
   * A table of one entry per (local unknown i, point q), stored point by
   * point: the entries of all unknowns at one point are contiguous, the order
   * in which the weak forms read them (sum over i at each q), so that a
   * cell's loops stream through memory instead of striding by the number of
   * points.
   */
  template <typename T>
  class PointMajorTable
  {
  public:
    /** n_dofs x n_points entries, all T(). */
    void
    reinit(const unsigned int n_dofs, const unsigned int n_points)
    {
      n_columns = n_dofs;
      entries.assign(static_cast<std::size_t>(n_dofs) * n_points, T());
    }

    T &
    operator()(const unsigned int i, const unsigned int q)
    {
      return entries[static_cast<std::size_t>(q) * n_columns + i];
    }

    const T &
    operator()(const unsigned int i, const unsigned int q) const
    {
      return entries[static_cast<std::size_t>(q) * n_columns + i];
    }

    /** The n_dofs entries at point @p q, contiguous. */
    const T *
    at_point(const unsigned int q) const
    {
      return entries.data() + static_cast<std::size_t>(q) * n_columns;
    }

    std::size_t
    n_elements() const
    {
      return entries.size();
    }

  private:
    unsigned int   n_columns = 0;
    std::vector<T> entries;
  };

  /**
   * What a basis says about one cell (or boundary face) at a set of
   * quadrature points: the global indices of the unknowns whose shape
   * functions do not vanish there, and their values and gradients.
   *
   * This is the whole contract between a discretization (FE or CRK) and the
   * weak forms: physics loop over q and over the local unknowns i, j and never
   * ask what kind of basis they are using.
   */
  template <int dim>
  struct ShapeData
  {
    std::vector<dealii::types::global_dof_index> dof_indices;
    std::vector<dealii::Point<dim>>              points;
    /**
     * Quadrature weight times the body's measure at each point: the mesh's
     * dA (or dx, ds) times 2 pi r for an axisymmetric body (Domain::
     * measure_weight), so that every integral is over the real body.
     */
    std::vector<double> JxW;
    /**
     * The mesh's own measure, without the 2 pi r of an axisymmetric body
     * (equal to JxW otherwise): for terms that must not vanish on the axis,
     * such as a penalty that holds u_r = 0 there.
     */
    std::vector<double> mesh_JxW;
    /** values(i, q) of local unknown i at point q. */
    PointMajorTable<double> values;
    /** gradients(i, q). */
    PointMajorTable<dealii::Tensor<1, dim>> gradients;
    /**
     * Gradients of the test functions where they differ from the trial
     * functions' (variationally consistent integration corrects the test
     * gradients only); empty otherwise. Use test_gradient().
     */
    PointMajorTable<dealii::Tensor<1, dim>> corrected_test_gradients;
    /** Outward unit normals (boundary faces only). */
    std::vector<dealii::Tensor<1, dim>> normals;
    /** A length for penalty terms: the cell size (FE) or support size (CRK). */
    double length_scale = 0;

    unsigned int
    n_dofs() const
    {
      return dof_indices.size();
    }
    unsigned int
    n_points() const
    {
      return points.size();
    }

    /** The gradient of test function i at point q. */
    const dealii::Tensor<1, dim> &
    test_gradient(const unsigned int i, const unsigned int q) const
    {
      return corrected_test_gradients.n_elements() > 0 ? corrected_test_gradients(i, q) :
                                                         gradients(i, q);
    }

    /** The test gradients of all unknowns at point q, contiguous. */
    const dealii::Tensor<1, dim> *
    test_gradients_at_point(const unsigned int q) const
    {
      return corrected_test_gradients.n_elements() > 0 ? corrected_test_gradients.at_point(q) :
                                                         gradients.at_point(q);
    }

    /** Size the tables for @p n_dofs unknowns at @p n_points points. */
    void
    resize(const unsigned int n_dofs, const unsigned int n_points)
    {
      dof_indices.resize(n_dofs);
      points.resize(n_points);
      JxW.resize(n_points);
      mesh_JxW.resize(n_points);
      values.reinit(n_dofs, n_points);
      gradients.reinit(n_dofs, n_points);
      corrected_test_gradients.reinit(0, 0);
    }
  };

  /**
   * Where each unknown of a boundary face's @p face data sits among its
   * cell's @p cell data (the face lists the cell's unknowns, FE, or a subset
   * of them, CRK): face terms add into the cell's local system with it.
   */
  template <int dim>
  std::vector<unsigned int>
  face_to_cell_indices(const ShapeData<dim> &face, const ShapeData<dim> &cell)
  {
    std::vector<unsigned int> local(face.n_dofs());
    for (unsigned int a = 0; a < face.n_dofs(); ++a)
      local[a] = static_cast<unsigned int>(
        std::find(cell.dof_indices.begin(), cell.dof_indices.end(), face.dof_indices[a]) - cell.dof_indices.begin());
    return local;
  }
} // namespace ember
