#include <deal.II/fe/mapping_q1.h>
#include <deal.II/grid/grid_tools.h>

#include <ember/base/scene.h>
#include <ember/discretization/discretization.h>
#include <ember/discretization/local_field.h>
#include <ember/geometry/domain.h>
#include <ember/io/probes.h>

namespace ember
{
  template <int dim>
  Probes<dim>::Probes(const Scene &                          scene,
                      const std::vector<dealii::Point<dim>> &points,
                      const Discretization<dim> &            discretization,
                      const Domain<dim> &                    domain)
    : communicator(domain.communicator())
  {
    const unsigned int rank    = dealii::Utilities::MPI::this_mpi_process(communicator);
    const unsigned int n_ranks = dealii::Utilities::MPI::n_mpi_processes(communicator);
    probes.resize(points.size());
    for (unsigned int p = 0; p < points.size(); ++p)
      {
        Probe &probe = probes[p];
        try
          {
            const auto found = dealii::GridTools::find_active_cell_around_point(
              dealii::StaticMappingQ1<dim>::mapping, domain.triangulation(), points[p]);
            // deal.II returns an invalid iterator for points outside this rank's part of the mesh.
            if (found.first.state() == dealii::IteratorState::valid && found.first->is_locally_owned())
              {
                probe.here = true;
                probe.cell = found.first;
                discretization.basis().reinit(
                  found.first,
                  dealii::Quadrature<dim>(std::vector<dealii::Point<dim>>{found.second}, std::vector<double>{1.0}),
                  probe.shape);
                ShapeData<dim> cell_points;
                discretization.basis().reinit(found.first, cell_points);
                for (unsigned int q = 1; q < cell_points.n_points(); ++q)
                  if (cell_points.points[q].distance(points[p]) <
                      cell_points.points[probe.nearest_point].distance(points[p]))
                    probe.nearest_point = q;
              }
          }
        catch (const std::exception &)
          {}
        // The lowest rank that found it evaluates it.
        const unsigned int owner = dealii::Utilities::MPI::min(probe.here ? rank : n_ranks, communicator);
        if (owner == n_ranks)
          scene.fail("Output/Monitor points", "point " + std::to_string(p + 1) + " lies outside the domain");
        probe.here = (owner == rank);
      }
  }

  template <int dim>
  unsigned int
  Probes<dim>::size() const
  {
    return probes.size();
  }

  template <int dim>
  std::vector<double>
  Probes<dim>::gather(std::vector<double> values) const
  {
    if (!values.empty())
      dealii::Utilities::MPI::sum(values, communicator, values);
    return values;
  }

  template <int dim>
  std::vector<double>
  Probes<dim>::field_values(const dealii::PETScWrappers::MPI::Vector &coefficients) const
  {
    std::vector<double> values(probes.size(), 0.0);
    LocalField<dim>     u;
    for (unsigned int p = 0; p < probes.size(); ++p)
      if (probes[p].here)
        {
          u.reinit(probes[p].shape, coefficients);
          values[p] = u.value(0);
        }
    return gather(values);
  }

  template <int dim>
  std::vector<double>
  Probes<dim>::point_values(const std::function<double(const cell_iterator &, unsigned int)> &value) const
  {
    std::vector<double> values(probes.size(), 0.0);
    for (unsigned int p = 0; p < probes.size(); ++p)
      if (probes[p].here)
        values[p] = value(probes[p].cell, probes[p].nearest_point);
    return gather(values);
  }

  template class Probes<2>;
  template class Probes<3>;
} // namespace ember
