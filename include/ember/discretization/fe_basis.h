#pragma once

#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/fe/mapping_q_cache.h>
#include <deal.II/base/quadrature_lib.h>

#include <ember/discretization/basis.h>
#include <ember/discretization/fe_values_cache.h>

#include <memory>

namespace ember
{
  /**
   * Lagrange finite elements FE_Q(degree) on a DoFHandler, with a MappingQ
   * of the same degree so that curved boundaries keep the element's rate.
   */
  template <int dim>
  class FEBasis : public Basis<dim>
  {
  public:
    using typename Basis<dim>::cell_iterator;

    /** @p n_quadrature_points Gauss points per direction (0: degree + 1). */
    FEBasis(const Domain<dim> &domain, unsigned int degree, unsigned int n_quadrature_points);

    std::string
    method() const override;
    std::string
    description() const override;
    dealii::types::global_dof_index
    n_dofs() const override;
    const dealii::IndexSet &
    locally_owned_dofs() const override;
    const dealii::IndexSet &
    locally_relevant_dofs() const override;

    void
    reinit(const cell_iterator &cell, ShapeData<dim> &data) const override;
    void
    reinit_values(const cell_iterator &cell, ShapeData<dim> &data) const override;
    void
    reinit(const cell_iterator &            cell,
           const dealii::Quadrature<dim> &quadrature,
           ShapeData<dim> &                data) const override;
    void
    reinit_face(const cell_iterator &cell, unsigned int face_no, ShapeData<dim> &data) const override;

    bool
    interpolates() const override;
    void
    make_constraints(const std::set<dealii::types::boundary_id> &dirichlet_ids,
                     const dealii::Function<dim> &               boundary_value,
                     dealii::AffineConstraints<double> &         constraints) const override;
    void
    interpolate(const dealii::Function<dim> &       f,
                dealii::PETScWrappers::MPI::Vector &coefficients) const override;
    void
    add_to_output(dealii::DataOut<dim> &                    data_out,
                  const dealii::PETScWrappers::MPI::Vector &coefficients,
                  const std::string &                       name) const override;
    const dealii::Quadrature<dim> &
    cell_quadrature() const override;
    std::vector<unsigned int>
    vertex_unknowns(const cell_iterator &cell, const ShapeData<dim> &data) const override;

    const dealii::DoFHandler<dim> &
    dof_handler() const;

  private:
    const Domain<dim> &        domain;
    dealii::FE_Q<dim>          fe;
    /** The cell geometry (support points) computed once: the mesh does not move. */
    dealii::MappingQCache<dim> mapping;
    dealii::DoFHandler<dim>    dofs;
    dealii::QGauss<dim>        quadrature;
    dealii::QGauss<dim - 1>    face_quadrature;
    dealii::IndexSet           owned;
    dealii::IndexSet           relevant;
    mutable dealii::FEValues<dim>     fe_values;
    /** The same without gradients, whose mapping work dominates a values-only evaluation. */
    mutable dealii::FEValues<dim>     fe_values_only;
    mutable dealii::FEFaceValues<dim> fe_face_values;
    /** FEValues for other quadratures (error norms, probes). */
    mutable FEValuesCache<dim>        other_values;

    typename dealii::DoFHandler<dim>::active_cell_iterator
    dof_cell(const cell_iterator &cell) const;

    template <typename FEValuesType>
    void
    copy_shape_data(const FEValuesType &values,
                    const typename dealii::DoFHandler<dim>::active_cell_iterator &cell,
                    ShapeData<dim> &data,
                    bool            with_gradients = true) const;
  };
} // namespace ember
