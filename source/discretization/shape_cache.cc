#include <ember/discretization/shape_cache.h>

#include <deal.II/grid/tria.h>

namespace ember
{
  template <int dim>
  ShapeCache<dim>::ShapeCache(const Basis<dim> &basis, const unsigned int n_active_cells)
    : shape_basis(basis)
    , cells(n_active_cells)
  {}

  template <int dim>
  void
  ShapeCache<dim>::keep_shapes()
  {
    keep = true;
  }

  template <int dim>
  bool
  ShapeCache<dim>::keeps_shapes() const
  {
    return keep;
  }

  template <int dim>
  void
  ShapeCache<dim>::compute_all(const dealii::Triangulation<dim> &triangulation)
  {
    AssertThrow(keep, dealii::ExcMessage("internal error: shape data computed for keeping, but the scene keeps none"));
    ShapeData<dim> unused;
    for (const auto &c : triangulation.active_cell_iterators())
      if (c->is_locally_owned())
        cell(c, unused);
  }

  namespace
  {
    template <typename T>
    std::size_t
    bytes(const std::vector<T> &v)
    {
      return v.capacity() * sizeof(T);
    }

    template <int dim>
    std::size_t
    bytes(const ShapeData<dim> &data)
    {
      return sizeof(data) + bytes(data.dof_indices) + bytes(data.points) + bytes(data.JxW) + bytes(data.mesh_JxW) +
             bytes(data.normals) + data.values.n_elements() * sizeof(double) +
             (data.gradients.n_elements() + data.corrected_test_gradients.n_elements()) *
               sizeof(dealii::Tensor<1, dim>);
    }
  } // namespace

  template <int dim>
  std::size_t
  ShapeCache<dim>::memory_consumption() const
  {
    std::size_t total = bytes(cells);
    for (const auto &kept : cells)
      if (kept)
        total += bytes(*kept);
    for (const auto &[key, data] : faces)
      total += sizeof(key) + bytes(data);
    return total;
  }

  template <int dim>
  unsigned long
  ShapeCache<dim>::n_evaluations() const
  {
    return evaluations;
  }

  template <int dim>
  const ShapeData<dim> &
  ShapeCache<dim>::cell(const cell_iterator &cell, ShapeData<dim> &scratch) const
  {
    if (!keep)
      {
        ++evaluations;
        shape_basis.reinit(cell, scratch);
        return scratch;
      }
    auto &kept = cells[cell->active_cell_index()];
    if (!kept)
      {
        ++evaluations;
        kept = std::make_unique<ShapeData<dim>>();
        shape_basis.reinit(cell, *kept);
      }
    return *kept;
  }

  template <int dim>
  const ShapeData<dim> &
  ShapeCache<dim>::face(const cell_iterator &cell, const unsigned int face, ShapeData<dim> &scratch) const
  {
    if (!keep)
      {
        shape_basis.reinit_face(cell, face, scratch);
        return scratch;
      }
    const unsigned int key = cell->active_cell_index() * dealii::GeometryInfo<dim>::faces_per_cell + face;
    auto               it  = faces.find(key);
    if (it == faces.end())
      {
        it = faces.emplace(key, ShapeData<dim>()).first;
        shape_basis.reinit_face(cell, face, it->second);
      }
    return it->second;
  }

  template <int dim>
  const ShapeData<dim> &
  ShapeCache<dim>::cell_values(const cell_iterator &cell, ShapeData<dim> &scratch) const
  {
    if (keep)
      return this->cell(cell, scratch);
    ++evaluations;
    shape_basis.reinit_values(cell, scratch);
    return scratch;
  }

  template <int dim>
  const ShapeData<dim> &
  ShapeCache<dim>::cell(const cell_iterator &cell) const
  {
    AssertThrow(keep, dealii::ExcMessage("internal error: shape data asked for as kept, but the scene keeps none"));
    ShapeData<dim> unused;
    return this->cell(cell, unused);
  }

  template <int dim>
  const ShapeData<dim> &
  ShapeCache<dim>::face(const cell_iterator &cell, const unsigned int face) const
  {
    AssertThrow(keep, dealii::ExcMessage("internal error: shape data asked for as kept, but the scene keeps none"));
    ShapeData<dim> unused;
    return this->face(cell, face, unused);
  }

  template <int dim>
  const Basis<dim> &
  ShapeCache<dim>::basis() const
  {
    return shape_basis;
  }

  template class ShapeCache<2>;
  template class ShapeCache<3>;
} // namespace ember
