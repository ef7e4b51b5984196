#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/lac/la_parallel_vector.h>
#include <deal.II/numerics/rtree.h>

#include <ember/base/input_error.h>
#include <ember/base/site_hash.h>
#include <ember/geometry/domain.h>
#include <ember/rk/particle_cloud.h>

#include <algorithm>
#include <cmath>
#include <map>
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

      /**
       * What a cell gives the particles at the support points of FE_Q(degree)
       * on it: their sites, their shares of its volume (the lumped mass) and
       * the spacing the cell implies, diameter / (sqrt(dim) degree).
       */
      template <int dim>
      class CellSites
      {
      public:
        CellSites(const dealii::FE_Q<dim> &fe, const unsigned int degree)
          : indices(fe.n_dofs_per_cell())
          , volume(fe.n_dofs_per_cell())
          , degree(degree)
          , quadrature(degree + 1)
          , support_points(fe.get_unit_support_points())
          , fe_values(mapping, fe, quadrature, dealii::update_values | dealii::update_JxW_values)
          , at_support(mapping, fe, support_points, dealii::update_quadrature_points)
        {}

        void
        reinit(const typename dealii::DoFHandler<dim>::active_cell_iterator &cell)
        {
          fe_values.reinit(cell);
          at_support.reinit(cell);
          cell->get_dof_indices(indices);
          spacing = cell->diameter() / (std::sqrt(double(dim)) * degree);
          for (unsigned int i = 0; i < indices.size(); ++i)
            {
              volume[i] = 0;
              for (unsigned int q = 0; q < quadrature.size(); ++q)
                volume[i] += fe_values.shape_value(i, q) * fe_values.JxW(q);
            }
        }

        const dealii::Point<dim> &
        site(const unsigned int i) const
        {
          return at_support.quadrature_point(i);
        }

        std::vector<dealii::types::global_dof_index> indices; ///< the particles' (degrees of freedom's) ids
        std::vector<double>                          volume;  ///< each one's share of the cell's volume
        double                                       spacing = 0;

      private:
        unsigned int                  degree;
        const dealii::MappingQ<dim>   mapping{1};
        const dealii::QGauss<dim>     quadrature;
        const dealii::Quadrature<dim> support_points;
        dealii::FEValues<dim>         fe_values;
        dealii::FEValues<dim>         at_support;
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
        CellSites<dim> sites(fe, degree);
        for (const auto &cell : dofs.active_cell_iterators())
          {
            sites.reinit(cell);
            for (unsigned int i = 0; i < sites.indices.size(); ++i)
              {
                const auto I = sites.indices[i];
                s.site[I]    = sites.site(i);
                s.spacing[I] = std::max(s.spacing[I], sites.spacing);
                s.volume[I] += sites.volume[i];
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
                                      const double       normalized_support,
                                      const bool         with_paths)
    {
      if (with_paths)
        build_from_serial_mesh(domain, degree, jitter, seed);
      else
        build_distributed(domain, degree, jitter, seed, normalized_support);
      supports.resize(spacings.size());
      for (unsigned int k = 0; k < spacings.size(); ++k)
        {
          supports[k]     = normalized_support * spacings[k];
          largest_support = std::max(largest_support, supports[k]);
        }
      largest_support = dealii::Utilities::MPI::max(largest_support, domain.communicator());
      index           = std::make_shared<SpatialIndex>(positions);
    }

    template <int dim>
    void
    ParticleCloud<dim>::build_from_serial_mesh(const Domain<dim> &domain,
                                               const unsigned int degree,
                                               const double       jitter,
                                               const unsigned int seed)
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
      boundary.resize(n);
      sources.resize(n);
      ids.resize(n);
      std::iota(ids.begin(), ids.end(), 0);
      n_total = n;
      unsigned int first = n, last = 0;
      for (unsigned int I = 0; I < n; ++I)
        {
          const unsigned int k = new_index[I];
          positions[k]         = s.site[I];
          volumes[k]           = s.volume[I];
          spacings[k]          = s.spacing[I];
          boundary[k]          = s.at_boundary[I];
          sources[k]           = std::move(s.source[I]);
          if (owner[I] == rank)
            {
              first = std::min(first, k);
              last  = std::max(last, k + 1);
            }
        }
      owned.set_size(n);
      if (first < last)
        owned.add_range(first, last);
    }

    namespace
    {
      /** A shift in [-1, 1]^dim that depends on the seed and the site only, so that every partition jitters alike. */
      template <int dim>
      dealii::Tensor<1, dim>
      jitter_direction(const dealii::Point<dim> &site, const unsigned int seed)
      {
        SiteHash               hash(site, seed);
        dealii::Tensor<1, dim> shift;
        for (unsigned int d = 0; d < dim; ++d)
          shift[d] = hash.next();
        return shift;
      }

      /** Each rank's owned cells' bounding box grown by @p margin, gathered on every rank (empty: no cells). */
      template <int dim>
      std::vector<std::vector<double>>
      reach_boxes(const dealii::Triangulation<dim> &tria, const double margin, const MPI_Comm comm)
      {
        std::vector<double> box;
        for (const auto &cell : tria.active_cell_iterators())
          if (cell->is_locally_owned())
            for (const unsigned int v : cell->vertex_indices())
              {
                if (box.empty())
                  for (unsigned int d = 0; d < 2 * dim; ++d)
                    box.push_back(cell->vertex(v)[d % dim]);
                for (unsigned int d = 0; d < dim; ++d)
                  {
                    box[d]       = std::min(box[d], cell->vertex(v)[d] - margin);
                    box[dim + d] = std::max(box[dim + d], cell->vertex(v)[d] + margin);
                  }
              }
        return dealii::Utilities::MPI::all_gather(comm, box);
      }
    } // namespace

    template <int dim>
    void
    ParticleCloud<dim>::build_distributed(const Domain<dim> &domain,
                                          const unsigned int degree,
                                          const double       jitter,
                                          const unsigned int seed,
                                          const double       normalized_support)
    {
      // The particles are the support points of FE_Q(degree) on the
      // distributed mesh, numbered as its degrees of freedom: each rank owns
      // a contiguous range, those of its own cells.
      const dealii::Triangulation<dim> &tria = domain.triangulation();
      const MPI_Comm                    comm = domain.communicator();
      const dealii::FE_Q<dim>           fe(degree);
      dealii::DoFHandler<dim>           dofs(tria);
      dofs.distribute_dofs(fe);
      n_total = dofs.n_dofs();
      owned   = dofs.locally_owned_dofs();
      const dealii::IndexSet relevant = dealii::DoFTools::extract_locally_relevant_dofs(dofs);

      // Volumes (the lumped mass) and spacings summed and maximized over the
      // cells of every rank that touch a particle.
      dealii::LinearAlgebra::distributed::Vector<double> volume(owned, relevant, comm), spacing(owned, relevant, comm);
      std::vector<dealii::Point<dim>>                    site(owned.n_elements());
      CellSites<dim>                                     sites(fe, degree);
      double                                             largest_cell = 0;
      for (const auto &cell : dofs.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            sites.reinit(cell);
            largest_cell = std::max(largest_cell, cell->diameter());
            for (unsigned int i = 0; i < sites.indices.size(); ++i)
              {
                const auto I = sites.indices[i];
                spacing(I)   = std::max(spacing(I), sites.spacing);
                volume(I) += sites.volume[i];
                if (owned.is_element(I))
                  site[owned.index_within_set(I)] = sites.site(i);
              }
          }
      volume.compress(dealii::VectorOperation::add);
      spacing.compress(dealii::VectorOperation::max);
      const dealii::IndexSet at_boundary = dealii::DoFTools::extract_boundary_dofs(dofs);

      // This rank's particles, jittered, as records: id, site, volume, spacing, boundary flag.
      std::vector<double> mine;
      mine.reserve(owned.n_elements() * record);
      unsigned int k = 0;
      for (const auto I : owned)
        {
          const bool         on_boundary = at_boundary.is_element(I);
          dealii::Point<dim> x           = site[k++];
          if (jitter > 0 && !on_boundary)
            x += jitter * spacing(I) * jitter_direction(x, seed);
          mine.push_back(static_cast<double>(I));
          for (unsigned int d = 0; d < dim; ++d)
            mine.push_back(x[d]);
          mine.push_back(volume(I));
          mine.push_back(spacing(I));
          mine.push_back(on_boundary ? 1.0 : 0.0);
        }

      // Ghosts: the particles of other ranks whose support may reach this
      // rank's cells (and the margin find_candidates adds to cells).
      const double margin = normalized_support * dealii::Utilities::MPI::max(spacing.linfty_norm(), comm) +
                            0.1 * dealii::Utilities::MPI::max(largest_cell, comm);
      store_records(with_ghosts(tria, std::move(mine), margin, comm));
    }

    template <int dim>
    std::vector<double>
    ParticleCloud<dim>::with_ghosts(const dealii::Triangulation<dim> &tria,
                                    std::vector<double>               mine,
                                    const double                      margin,
                                    const MPI_Comm                    comm)
    {
      // Each owner sends a particle to every rank whose owned cells' box,
      // grown by @p margin, contains it.
      const auto                                 boxes = reach_boxes(tria, margin, comm);
      const unsigned int                         rank  = dealii::Utilities::MPI::this_mpi_process(comm);
      std::map<unsigned int, std::vector<double>> outgoing;
      for (unsigned int r = 0; r < boxes.size(); ++r)
        if (r != rank && !boxes[r].empty())
          for (std::size_t at = 0; at < mine.size(); at += record)
            {
              bool inside = true;
              for (unsigned int d = 0; d < dim; ++d)
                inside = inside && mine[at + 1 + d] >= boxes[r][d] && mine[at + 1 + d] <= boxes[r][dim + d];
              if (inside)
                outgoing[r].insert(outgoing[r].end(), mine.begin() + at, mine.begin() + at + record);
            }
      std::vector<double> all = std::move(mine);
      for (const auto &[from, records] : dealii::Utilities::MPI::some_to_some(comm, outgoing))
        all.insert(all.end(), records.begin(), records.end());
      return all;
    }

    template <int dim>
    void
    ParticleCloud<dim>::store_records(const std::vector<double> &all)
    {
      // Local storage in ascending global id.
      const std::size_t         n_local = all.size() / record;
      std::vector<std::size_t> order(n_local);
      std::iota(order.begin(), order.end(), 0);
      std::sort(order.begin(), order.end(), [&](const std::size_t a, const std::size_t b) {
        return all[a * record] < all[b * record];
      });
      ids.resize(n_local);
      positions.resize(n_local);
      volumes.resize(n_local);
      spacings.resize(n_local);
      boundary.resize(n_local);
      for (std::size_t j = 0; j < n_local; ++j)
        {
          const double *r = &all[order[j] * record];
          ids[j]          = static_cast<unsigned int>(r[0]);
          for (unsigned int d = 0; d < dim; ++d)
            positions[j][d] = r[1 + d];
          volumes[j]  = r[dim + 1];
          spacings[j] = r[dim + 2];
          boundary[j] = r[dim + 3] != 0;
        }
    }

    template <int dim>
    unsigned int
    ParticleCloud<dim>::size() const
    {
      return n_total;
    }

    template <int dim>
    unsigned int
    ParticleCloud<dim>::n_local() const
    {
      return ids.size();
    }

    template <int dim>
    unsigned int
    ParticleCloud<dim>::global_id(const unsigned int k) const
    {
      return ids[k];
    }

    template <int dim>
    unsigned int
    ParticleCloud<dim>::local_index(const unsigned int I) const
    {
      const auto at = std::lower_bound(ids.begin(), ids.end(), I);
      if (at == ids.end() || *at != I)
        throw RunError("CRK: particle " + std::to_string(I) +
                       " is not among this rank's particles (owned, or within the largest support of its cells)");
      return static_cast<unsigned int>(at - ids.begin());
    }

    template <int dim>
    const dealii::Point<dim> &
    ParticleCloud<dim>::position(const unsigned int i) const
    {
      return positions[local_index(i)];
    }

    template <int dim>
    double
    ParticleCloud<dim>::volume(const unsigned int i) const
    {
      return volumes[local_index(i)];
    }

    template <int dim>
    double
    ParticleCloud<dim>::spacing(const unsigned int i) const
    {
      return spacings[local_index(i)];
    }

    template <int dim>
    double
    ParticleCloud<dim>::support(const unsigned int i) const
    {
      return supports[local_index(i)];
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
      return boundary[local_index(i)];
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
      bytes += ids.capacity() * sizeof(unsigned int);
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
      return sources[local_index(i)];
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
            near.push_back(ids[i]);
        }
      std::sort(near.begin(), near.end());
      return near;
    }

    template class ParticleCloud<2>;
    template class ParticleCloud<3>;
  } // namespace rk
} // namespace ember
