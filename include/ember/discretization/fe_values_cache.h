#pragma once

#include <deal.II/fe/fe_values.h>

#include <memory>

namespace ember
{
  /**
   * An FEValues for whatever quadrature a caller asks for, kept while the
   * rule stays the same: loops over all cells with one rule (error norms,
   * output at vertices) must not build an FEValues a cell.
   */
  template <int dim>
  class FEValuesCache
  {
  public:
    FEValuesCache(const dealii::Mapping<dim> &mapping, const dealii::FiniteElement<dim> &fe)
      : mapping(mapping)
      , fe(fe)
    {}

    /** Values, gradients, points and JxW of @p fe at @p quadrature. */
    dealii::FEValues<dim> &
    get(const dealii::Quadrature<dim> &quadrature)
    {
      if (!values || !(values->get_quadrature() == quadrature))
        values = std::make_unique<dealii::FEValues<dim>>(
          mapping,
          fe,
          quadrature,
          dealii::update_values | dealii::update_gradients | dealii::update_quadrature_points |
            dealii::update_JxW_values);
      return *values;
    }

  private:
    const dealii::Mapping<dim> &          mapping;
    const dealii::FiniteElement<dim> &    fe;
    std::unique_ptr<dealii::FEValues<dim>> values;
  };
} // namespace ember
