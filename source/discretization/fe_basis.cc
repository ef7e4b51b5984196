#include <deal.II/dofs/dof_tools.h>
#include <deal.II/numerics/vector_tools.h>

#include <ember/discretization/fe_basis.h>
#include <ember/geometry/domain.h>

namespace ember
{
  template <int dim>
  FEBasis<dim>::FEBasis(const Domain<dim> &domain,
                        const unsigned int degree,
                        const unsigned int n_quadrature_points)
    : domain(domain)
    , fe(degree)
    , mapping(degree)
    , dofs(domain.triangulation())
    , quadrature(n_quadrature_points > 0 ? n_quadrature_points : degree + 1)
    , face_quadrature(n_quadrature_points > 0 ? n_quadrature_points : degree + 1)
    , fe_values(mapping,
                fe,
                quadrature,
                dealii::update_values | dealii::update_gradients |
                  dealii::update_quadrature_points | dealii::update_JxW_values)
    , fe_values_only(mapping,
                     fe,
                     quadrature,
                     dealii::update_values | dealii::update_quadrature_points | dealii::update_JxW_values)
    , fe_face_values(mapping,
                     fe,
                     face_quadrature,
                     dealii::update_values | dealii::update_gradients |
                       dealii::update_quadrature_points | dealii::update_JxW_values |
                       dealii::update_normal_vectors)
    , other_values(mapping, fe)
  {
    // Curved cells take their support points from the manifolds, which is
    // most of an FEValues reinit's work: once per cell is enough.
    mapping.initialize(dealii::MappingQ<dim>(degree), domain.triangulation());
    dofs.distribute_dofs(fe);
    owned = dofs.locally_owned_dofs();
    dealii::DoFTools::extract_locally_relevant_dofs(dofs, relevant);
  }

  template <int dim>
  std::string
  FEBasis<dim>::method() const
  {
    return "fe";
  }

  template <int dim>
  std::string
  FEBasis<dim>::description() const
  {
    return fe.get_name() + ", " + std::to_string(dofs.n_dofs()) + " unknowns, " +
           std::to_string(quadrature.size()) + " quadrature points a cell";
  }

  template <int dim>
  dealii::types::global_dof_index
  FEBasis<dim>::n_dofs() const
  {
    return dofs.n_dofs();
  }

  template <int dim>
  const dealii::IndexSet &
  FEBasis<dim>::locally_owned_dofs() const
  {
    return owned;
  }

  template <int dim>
  const dealii::IndexSet &
  FEBasis<dim>::locally_relevant_dofs() const
  {
    return relevant;
  }

  template <int dim>
  typename dealii::DoFHandler<dim>::active_cell_iterator
  FEBasis<dim>::dof_cell(const cell_iterator &cell) const
  {
    return typename dealii::DoFHandler<dim>::active_cell_iterator(
      &dofs.get_triangulation(), cell->level(), cell->index(), &dofs);
  }

  template <int dim>
  template <typename FEValuesType>
  void
  FEBasis<dim>::copy_shape_data(const FEValuesType &values,
                                const typename dealii::DoFHandler<dim>::active_cell_iterator &cell,
                                ShapeData<dim> &data,
                                const bool      with_gradients) const
  {
    const unsigned int n_dofs   = fe.n_dofs_per_cell();
    const unsigned int n_points = values.n_quadrature_points;
    data.resize(n_dofs, n_points);
    cell->get_dof_indices(data.dof_indices);
    for (unsigned int q = 0; q < n_points; ++q)
      {
        data.points[q] = values.quadrature_point(q);
        data.mesh_JxW[q] = values.JxW(q);
        data.JxW[q]      = values.JxW(q) * domain.measure_weight(data.points[q]);
        for (unsigned int i = 0; i < n_dofs; ++i)
          data.values(i, q) = values.shape_value(i, q);
        if (with_gradients)
          for (unsigned int i = 0; i < n_dofs; ++i)
            data.gradients(i, q) = values.shape_grad(i, q);
      }
    data.length_scale = cell->diameter() / fe.degree;
  }

  template <int dim>
  void
  FEBasis<dim>::reinit(const cell_iterator &cell, ShapeData<dim> &data) const
  {
    const auto c = dof_cell(cell);
    fe_values.reinit(c);
    copy_shape_data(fe_values, c, data);
    data.normals.clear();
  }

  template <int dim>
  void
  FEBasis<dim>::reinit_values(const cell_iterator &cell, ShapeData<dim> &data) const
  {
    const auto c = dof_cell(cell);
    fe_values_only.reinit(c);
    copy_shape_data(fe_values_only, c, data, false);
    data.normals.clear();
  }

  template <int dim>
  void
  FEBasis<dim>::reinit(const cell_iterator &            cell,
                       const dealii::Quadrature<dim> &points,
                       ShapeData<dim> &                data) const
  {
    auto &values = other_values.get(points);
    const auto c = dof_cell(cell);
    values.reinit(c);
    copy_shape_data(values, c, data);
    data.normals.clear();
  }

  template <int dim>
  void
  FEBasis<dim>::reinit_face(const cell_iterator &cell,
                            const unsigned int   face_no,
                            ShapeData<dim> &     data) const
  {
    const auto c = dof_cell(cell);
    fe_face_values.reinit(c, face_no);
    copy_shape_data(fe_face_values, c, data);
    data.normals.resize(fe_face_values.n_quadrature_points);
    for (unsigned int q = 0; q < fe_face_values.n_quadrature_points; ++q)
      data.normals[q] = fe_face_values.normal_vector(q);
  }

  template <int dim>
  bool
  FEBasis<dim>::interpolates() const
  {
    return true;
  }

  template <int dim>
  void
  FEBasis<dim>::make_constraints(const std::set<dealii::types::boundary_id> &dirichlet_ids,
                                 const dealii::Function<dim> &               boundary_value,
                                 dealii::AffineConstraints<double> &         constraints) const
  {
    constraints.clear();
    constraints.reinit(relevant);
    dealii::DoFTools::make_hanging_node_constraints(dofs, constraints);
    for (const auto id : dirichlet_ids)
      dealii::VectorTools::interpolate_boundary_values(mapping, dofs, id, boundary_value, constraints);
    constraints.close();
  }

  template <int dim>
  void
  FEBasis<dim>::interpolate(const dealii::Function<dim> &       f,
                            dealii::PETScWrappers::MPI::Vector &coefficients) const
  {
    dealii::VectorTools::interpolate(mapping, dofs, f, coefficients);
  }

  template <int dim>
  void
  FEBasis<dim>::add_to_output(dealii::DataOut<dim> &                    data_out,
                              const dealii::PETScWrappers::MPI::Vector &coefficients,
                              const std::string &                       name) const
  {
    data_out.add_data_vector(dofs, coefficients, name);
  }

  template <int dim>
  const dealii::Quadrature<dim> &
  FEBasis<dim>::cell_quadrature() const
  {
    return quadrature;
  }

  template <int dim>
  std::vector<unsigned int>
  FEBasis<dim>::vertex_unknowns(const cell_iterator &cell, const ShapeData<dim> & /*data*/) const
  {
    // FE_Q numbers its vertex unknowns first, in vertex order.
    std::vector<unsigned int> local(cell->n_vertices());
    for (unsigned int v = 0; v < local.size(); ++v)
      local[v] = v;
    return local;
  }

  template <int dim>
  const dealii::DoFHandler<dim> &
  FEBasis<dim>::dof_handler() const
  {
    return dofs;
  }

  template class FEBasis<2>;
  template class FEBasis<3>;
} // namespace ember
