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

    namespace
    {
      /** Sites, volumes (lumped mass), spacings, path sources and boundary flags in the serial DoF numbering. */
      template <int dim>
      struct SerialSites
      {
        std::vector<dealii::Point<dim>>                           site;
        std::vector<double>                                       volume, spacing;
        std::vector<std::vector<std::pair<unsigned int, double>>> source;
        std::vector<bool>                                         at_boundary;
      };

      /** The support points of FE_Q(degree) on every cell, with what a particle there needs. */
      template <int dim>
      SerialSites<dim>
      sites_of(const dealii::DoFHandler<dim> &dofs, const dealii::FE_Q<dim> &fe, const unsigned int degree)
      {
        const unsigned int n = dofs.n_dofs();
        SerialSites<dim>   s;
        s.site.resize(n);
        s.volume.assign(n, 0.0);
        s.spacing.assign(n, 0.0);
        s.source.resize(n);
        const dealii::QGauss<dim>     quadrature(degree + 1);
        const dealii::MappingQ<dim>   mapping(1);
        dealii::FEValues<dim>         fe_values(mapping, fe, quadrature, dealii::update_values | dealii::update_JxW_values);
        const dealii::Quadrature<dim> support_points(fe.get_unit_support_points());
        dealii::FEValues<dim>         at_support(mapping, fe, support_points, dealii::update_quadrature_points);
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
                s.site[I]    = at_support.quadrature_point(i);
                s.spacing[I] = std::max(s.spacing[I], h);
                for (unsigned int q = 0; q < quadrature.size(); ++q)
                  s.volume[I] += fe_values.shape_value(i, q) * fe_values.JxW(q);
                for (const unsigned int v : cell->vertex_indices())
                  s.source[I].emplace_back(cell->vertex_index(v), cell->vertex(v).distance(s.site[I]));
              }
          }
        for (auto &list : s.source)
          {
            std::sort(list.begin(), list.end());
            list.erase(std::unique(list.begin(), list.end(), [](const auto &a, const auto &b) { return a.first == b.first; }),
                       list.end());
          }
        s.at_boundary.assign(n, false);
        for (const auto i : dealii::DoFTools::extract_boundary_dofs(dofs))
          s.at_boundary[i] = true;
        return s;
      }

      /** Move interior particles randomly by up to @p jitter of their spacing, the same way on every rank. */
      template <int dim>
      void
      jitter_interior(SerialSites<dim> &s, const double jitter, const unsigned int seed, const dealii::Triangulation<dim> &mesh)
      {
        std::mt19937                           random(seed);
        std::uniform_real_distribution<double> uniform(-1.0, 1.0);
        for (unsigned int I = 0; I < s.site.size(); ++I)
          {
            dealii::Tensor<1, dim> shift;
            for (unsigned int d = 0; d < dim; ++d)
              shift[d] = uniform(random);
            if (!s.at_boundary[I])
              {
                s.site[I] += jitter * s.spacing[I] * shift;
                for (auto &source : s.source[I])
                  source.second = mesh.get_vertices()[source.first].distance(s.site[I]);
              }
          }
      }

      /** The owner of each particle: the lowest rank owning a cell that contains its site. */
      template <int dim>
      std::vector<unsigned int>
      owners_of(const Domain<dim> &domain, const dealii::DoFHandler<dim> &dofs)
      {
        const MPI_Comm     comm    = domain.communicator();
        const unsigned int rank    = dealii::Utilities::MPI::this_mpi_process(comm);
        std::vector<unsigned int>                    owner(dofs.n_dofs(), dealii::Utilities::MPI::n_mpi_processes(comm));
        std::vector<dealii::types::global_dof_index> indices(dofs.get_fe().n_dofs_per_cell());
        for (const auto &cell : domain.triangulation().active_cell_iterators())
          if (cell->is_locally_owned())
            {
              const auto twin = domain.serial_twin(cell);
              typename dealii::DoFHandler<dim>::active_cell_iterator(&dofs.get_triangulation(), twin->level(), twin->index(), &dofs)
                ->get_dof_indices(indices);
              for (const auto I : indices)
                owner[I] = rank;
            }
        MPI_Allreduce(MPI_IN_PLACE, owner.data(), owner.size(), MPI_UNSIGNED, MPI_MIN, comm);
        return owner;
      }
    } // namespace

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
      SerialSites<dim>   s = sites_of(dofs, fe, degree);
      if (jitter > 0)
        jitter_interior(s, jitter, seed, mesh);
      const std::vector<unsigned int> owner = owners_of(domain, dofs);
      const unsigned int              rank  = dealii::Utilities::MPI::this_mpi_process(domain.communicator());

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
          positions[k]         = s.site[I];
          volumes[k]           = s.volume[I];
          spacings[k]          = s.spacing[I];
          supports[k]          = normalized_support * s.spacing[I];
          boundary[k]          = s.at_boundary[I];
          sources[k]           = std::move(s.source[I]);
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
