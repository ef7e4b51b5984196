#include <ember/discretization/point_supports.h>

namespace ember
{
  template <int dim>
  void
  PointSupports<dim>::reinit(const ShapeData<dim> &data, const PointMajorTable<dealii::Tensor<2, dim>> *hessian_table)
  {
    const unsigned int n        = data.n_dofs();
    const bool         has_test = data.corrected_test_gradients.n_elements() > 0;
    offsets.assign(1, 0);
    local.clear();
    gradients.clear();
    test_gradients.clear();
    values.clear();
    hessians.clear();
    hessian_entries.clear();
    hessian_offsets.assign(hessian_table != nullptr ? 1 : 0, 0);
    for (unsigned int q = 0; q < data.n_points(); ++q)
      {
        for (unsigned int i = 0; i < n; ++i)
          {
            // Exact zeros only: outside its support a kernel is zero by construction.
            const bool reaches = data.values(i, q) != 0 || data.gradients(i, q).norm_square() != 0 ||
                                 (has_test && data.corrected_test_gradients(i, q).norm_square() != 0) ||
                                 (hessian_table != nullptr && (*hessian_table)(i, q).norm_square() != 0);
            if (!reaches)
              continue;
            local.push_back(i);
            gradients.push_back(data.gradients(i, q));
            values.push_back(data.values(i, q));
            if (has_test)
              test_gradients.push_back(data.corrected_test_gradients(i, q));
            if (hessian_table != nullptr && (*hessian_table)(i, q).norm_square() != 0)
              {
                hessian_entries.push_back(local.size() - 1 - offsets.back());
                hessians.push_back((*hessian_table)(i, q));
              }
          }
        offsets.push_back(local.size());
        if (hessian_table != nullptr)
          hessian_offsets.push_back(hessians.size());
      }
    dense_size = static_cast<std::size_t>(n) * data.n_points();
  }

  template class PointSupports<2>;
  template class PointSupports<3>;
} // namespace ember
