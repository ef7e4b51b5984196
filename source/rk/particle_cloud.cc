#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/numerics/rtree.h>

#include <ember/geometry/domain.h>
#include <ember/rk/particle_cloud.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

namespace ember
{
  namespace rk
  {
    template <int dim>
    struct ParticleCloud<dim>::SpatialIndex
    {
      std::vector<dealii::Point<dim>> points;
      decltype(dealii::pack_rtree_of_indices(std::declval<const std::vector<dealii::Point<dim>> &>())) tree;
      explicit SpatialIndex(const std::vector<dealii::Point<dim>> &p)
        : points(p)
        , tree(dealii::pack_rtree_of_indices(points))
      {}
    };

    template <int dim>
    ParticleCloud<dim>::ParticleCloud(const Domain<dim> &domain,
                                      const unsigned int degree,
                                      const double       jitter,
                                      const unsigned int seed,
                                      const double       normalized_support)
    {
      const dealii::Triangulation<dim> &mesh = domain.serial_triangulation();
      const dealii::FE_Q<dim>           fe(degree);
      dealii::DoFHandler<dim>           dofs(mesh);
      dofs.distribute_dofs(fe);
      const unsigned int n = dofs.n_dofs();

      // Sites, volumes (lumped mass), spacings and path sources, in the serial
      // DoF numbering.
      std::vector<dealii::Point<dim>> site(n);
      std::vector<double>             volume(n, 0.0), spacing(n, 0.0);
      std::vector<std::vector<std::pair<unsigned int, double>>> source(n);
      const dealii::QGauss<dim>       quadrature(degree + 1);
      const dealii::MappingQ<dim>     mapping(1);
      dealii::FEValues<dim>           fe_values(mapping, fe, quadrature, dealii::update_values | dealii::update_JxW_values);
      const dealii::Quadrature<dim>   support_points(fe.get_unit_support_points());
      dealii::FEValues<dim>           at_support(mapping, fe, support_points, dealii::update_quadrature_points);
      std::vector<dealii::types::global_dof_index> indices(fe.n_dofs_per_cell());
      for (const auto &cell : dofs.active_cell_iterators())
        {
          fe_values.reinit(cell);
          at_support.reinit(cell);
          cell->get_dof_indices(indices);
          const double h = cell->diameter() / (std::sqrt(double(dim)) * degree);
          for (unsigned int i = 0; i < indices.size(); ++i)
            {
              const auto I = indices[i];
              site[I]      = at_support.quadrature_point(i);
              spacing[I]   = std::max(spacing[I], h);
              for (unsigned int q = 0; q < quadrature.size(); ++q)
                volume[I] += fe_values.shape_value(i, q) * fe_values.JxW(q);
              for (const unsigned int v : cell->vertex_indices())
                source[I].emplace_back(cell->vertex_index(v), cell->vertex(v).distance(site[I]));
            }
        }
      for (auto &s : source)
        {
          std::sort(s.begin(), s.end());
          s.erase(std::unique(s.begin(), s.end(),
                              [](const auto &a, const auto &b) { return a.first == b.first; }),
                  s.end());
        }

      std::vector<bool> at_boundary(n, false);
      {
        const dealii::IndexSet b = dealii::DoFTools::extract_boundary_dofs(dofs);
        for (const auto i : b)
          at_boundary[i] = true;
      }

      // Jitter interior particles, the same way on every rank.
      if (jitter > 0)
        {
          std::mt19937                           random(seed);
          std::uniform_real_distribution<double> uniform(-1.0, 1.0);
          for (unsigned int I = 0; I < n; ++I)
            {
              dealii::Tensor<1, dim> shift;
              for (unsigned int d = 0; d < dim; ++d)
                shift[d] = uniform(random);
              if (!at_boundary[I])
                {
                  site[I] += jitter * spacing[I] * shift;
                  for (auto &s : source[I])
                    s.second = mesh.get_vertices()[s.first].distance(site[I]);
                }
            }
        }

      // Ownership: the lowest rank owning a cell that contains the site.
      const MPI_Comm     comm    = domain.communicator();
      const unsigned int n_ranks = dealii::Utilities::MPI::n_mpi_processes(comm);
      const unsigned int rank    = dealii::Utilities::MPI::this_mpi_process(comm);
      std::vector<unsigned int> owner(n, n_ranks);
      for (const auto &cell : domain.triangulation().active_cell_iterators())
        if (cell->is_locally_owned())
          {
            const auto twin = domain.serial_twin(cell);
            typename dealii::DoFHandler<dim>::active_cell_iterator(&mesh, twin->level(), twin->index(), &dofs)
              ->get_dof_indices(indices);
            for (const auto I : indices)
              owner[I] = rank;
          }
      MPI_Allreduce(MPI_IN_PLACE, owner.data(), n, MPI_UNSIGNED, MPI_MIN, comm);

      // Number by (owner, serial index): each rank owns a contiguous range.
      std::vector<unsigned int> order(n);
      std::iota(order.begin(), order.end(), 0);
      std::stable_sort(order.begin(), order.end(), [&](const unsigned int a, const unsigned int b) {
        return owner[a] < owner[b];
      });
      std::vector<unsigned int> new_index(n);
      for (unsigned int k = 0; k < n; ++k)
        new_index[order[k]] = k;

      positions.resize(n);
      volumes.resize(n);
      spacings.resize(n);
      supports.resize(n);
      boundary.resize(n);
      sources.resize(n);
      unsigned int first = n, last = 0;
      for (unsigned int I = 0; I < n; ++I)
        {
          const unsigned int k = new_index[I];
          positions[k]         = site[I];
          volumes[k]           = volume[I];
          spacings[k]          = spacing[I];
          supports[k]          = normalized_support * spacing[I];
          boundary[k]          = at_boundary[I];
          sources[k]           = std::move(source[I]);
          largest_support      = std::max(largest_support, supports[k]);
          if (owner[I] == rank)
            {
              first = std::min(first, k);
              last  = std::max(last, k + 1);
            }
        }
      owned.set_size(n);
      if (first < last)
        owned.add_range(first, last);
      index = std::make_shared<SpatialIndex>(positions);
    }

    template <int dim>
    unsigned int
    ParticleCloud<dim>::size() const
    {
      return positions.size();
    }

    template <int dim>
    const dealii::Point<dim> &
    ParticleCloud<dim>::position(const unsigned int i) const
    {
      return positions[i];
    }

    template <int dim>
    double
    ParticleCloud<dim>::volume(const unsigned int i) const
    {
      return volumes[i];
    }

    template <int dim>
    double
    ParticleCloud<dim>::spacing(const unsigned int i) const
    {
      return spacings[i];
    }

    template <int dim>
    double
    ParticleCloud<dim>::support(const unsigned int i) const
    {
      return supports[i];
    }

    template <int dim>
    double
    ParticleCloud<dim>::max_support() const
    {
      return largest_support;
    }

    template <int dim>
    bool
    ParticleCloud<dim>::on_boundary(const unsigned int i) const
    {
      return boundary[i];
    }

    template <int dim>
    std::size_t
    ParticleCloud<dim>::memory_consumption() const
    {
      std::size_t bytes = positions.capacity() * sizeof(dealii::Point<dim>) +
                          (volumes.capacity() + spacings.capacity() + supports.capacity()) * sizeof(double) +
                          boundary.capacity() / 8;
      for (const auto &s : sources)
        bytes += sizeof(s) + s.capacity() * sizeof(s[0]);
      // The R-tree's leaves (an index each) and its copy of the sites.
      bytes += positions.size() * (sizeof(unsigned int) + sizeof(dealii::Point<dim>));
      return bytes;
    }

    template <int dim>
    const dealii::IndexSet &
    ParticleCloud<dim>::locally_owned() const
    {
      return owned;
    }

    template <int dim>
    const std::vector<std::pair<unsigned int, double>> &
    ParticleCloud<dim>::path_sources(const unsigned int i) const
    {
      return sources[i];
    }

    template <int dim>
    std::vector<unsigned int>
    ParticleCloud<dim>::particles_near(const dealii::BoundingBox<dim> &box, const bool box_support) const
    {
      // Candidates within the box grown by the largest support, then the
      // exact test: distance from the site to the box below the own support.
      auto corners = box.get_boundary_points();
      for (unsigned int d = 0; d < dim; ++d)
        {
          corners.first[d] -= largest_support;
          corners.second[d] += largest_support;
        }
      namespace bgi = boost::geometry::index;
      std::vector<unsigned int> near;
      for (const unsigned int i :
           index->tree | bgi::adaptors::queried(bgi::intersects(dealii::BoundingBox<dim>(corners))))
        {
          double distance_squared = 0, largest_gap = 0;
          for (unsigned int d = 0; d < dim; ++d)
            {
              const double below = box.get_boundary_points().first[d] - positions[i][d];
              const double above = positions[i][d] - box.get_boundary_points().second[d];
              const double gap   = std::max({below, above, 0.0});
              distance_squared += gap * gap;
              largest_gap = std::max(largest_gap, gap);
            }
          if (box_support ? largest_gap < supports[i] : distance_squared < supports[i] * supports[i])
            near.push_back(i);
        }
      std::sort(near.begin(), near.end());
      return near;
    }

    template class ParticleCloud<2>;
    template class ParticleCloud<3>;
  } // namespace rk
} // namespace ember
