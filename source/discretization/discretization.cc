#include <deal.II/base/exceptions.h>

#include <ember/base/input_error.h>
#include <ember/discretization/discretization.h>
#include <ember/geometry/domain.h>

namespace ember
{
  template <int dim>
  Discretization<dim>::Discretization(const Scene &scene, const Domain<dim> &domain, dealii::TimerOutput &timer)
    : scene(scene)
    , domain(domain)
    , timer(timer)
  {}

  template <int dim>
  Discretization<dim>::~Discretization() = default;

  template <int dim>
  void
  Discretization<dim>::build()
  {
    if (scene_basis)
      return;
    dealii::TimerOutput::Scope scope(timer, "basis: setup");
    scene_basis = create_basis(scene, domain);
    cache       = std::make_unique<ShapeCache<dim>>(*scene_basis, domain.triangulation().n_active_cells());
  }

  template <int dim>
  bool
  Discretization<dim>::is_built() const
  {
    return static_cast<bool>(scene_basis);
  }

  template <int dim>
  const Basis<dim> &
  Discretization<dim>::basis() const
  {
    AssertThrow(scene_basis, dealii::ExcMessage("internal error: the scene's basis is used before it is built"));
    return *scene_basis;
  }

  template <int dim>
  ShapeCache<dim> &
  Discretization<dim>::shapes() const
  {
    AssertThrow(cache, dealii::ExcMessage("internal error: the scene's basis is used before it is built"));
    return *cache;
  }

  template <int dim>
  double
  Discretization<dim>::integral(const QuadraturePointState &v, const unsigned int c) const
  {
    ShapeData<dim> scratch;
    double         sum = 0;
    for (const auto &cell : domain.triangulation().active_cell_iterators())
      if (cell->is_locally_owned())
        {
          const ShapeData<dim> &data = shapes().cell_values(cell, scratch);
          for (unsigned int q = 0; q < data.n_points(); ++q)
            sum += v.at(cell, q)[c] * data.JxW[q];
        }
    return dealii::Utilities::MPI::sum(sum, domain.communicator());
  }

  template class Discretization<2>;
  template class Discretization<3>;
} // namespace ember
