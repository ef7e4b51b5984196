#pragma once

#include <deal.II/base/bounding_box.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/index_set.h>
#include <deal.II/base/point.h>
#include <deal.II/grid/tria.h>

#include <memory>
#include <utility>
#include <vector>

namespace ember
{
  template <int dim>
  class Domain;

  namespace rk
  {
    /**
     * The reproducing kernel particles of a domain: one at each support
     * point of FE_Q(degree) on the mesh (degree 1: the vertices), interior
     * ones optionally jittered by a fraction of the local spacing with a fixed
     * seed. Each has a volume (its share of the cell volumes, the lumped
     * FE_Q mass), a local spacing h_I and a support size a_I = c h_I.
     *
     * Particles are numbered so that each rank owns a contiguous range.
     * With Euclidean windows (@p with_paths false) they are built on the
     * distributed mesh: the particles are FE_Q(degree)'s degrees of freedom,
     * each rank owns those deal.II gives it, and keeps besides its own only
     * the particles of other ranks that lie within the largest support (plus
     * a tenth of a cell) of its cells, sent by their owners; no serial mesh
     * and no array over all particles. Conforming windows (graph distance,
     * visibility) need in-domain paths from each particle over the whole
     * mesh: then every rank builds all particles from the domain's serial
     * copy of the mesh (a particle belongs to the lowest rank owning a cell
     * that contains it), memory O(particles) a rank.
     *
     * Particles are addressed by global id everywhere; a rank answers for
     * those it keeps (local_index() throws for the others).
     */
    template <int dim>
    class ParticleCloud
    {
    public:
      ParticleCloud(const Domain<dim> &domain,
                    unsigned int       layout_degree,
                    double             jitter,
                    unsigned int       seed,
                    double             normalized_support,
                    bool               with_paths);

      /** All particles, over the ranks. */
      unsigned int
      size() const;
      /** The particles this rank keeps (owned and ghosts). */
      unsigned int
      n_local() const;
      /** The global id of kept particle @p k (ascending in k). */
      unsigned int
      global_id(unsigned int k) const;
      /** Where particle @p I is among the kept ones; RunError if this rank does not keep it. */
      unsigned int
      local_index(unsigned int I) const;

      const dealii::Point<dim> &
      position(unsigned int particle) const;
      double
      volume(unsigned int particle) const;
      /** Local spacing h_I: the largest diameter / (sqrt(dim) degree) of its cells. */
      double
      spacing(unsigned int particle) const;
      /** Support size a_I = c h_I. */
      double
      support(unsigned int particle) const;
      double
      max_support() const;
      bool
      on_boundary(unsigned int particle) const;

      /** Bytes held, the spatial index estimated from its entries. */
      std::size_t
      memory_consumption() const;

      /** This rank's particles: a contiguous range of global ids. */
      const dealii::IndexSet &
      locally_owned() const;

      /**
       * Particles whose support meets @p box: the ball of radius a_I, or with
       * @p box_support the cube of half-width a_I (tensor-product windows).
       */
      std::vector<unsigned int>
      particles_near(const dealii::BoundingBox<dim> &box, bool box_support = false) const;

      /**
       * Starting points of in-domain paths from each particle: the serial
       * mesh's vertices of the cells around its original site and the
       * straight distances to them.
       */
      const std::vector<std::pair<unsigned int, double>> &
      path_sources(unsigned int particle) const;

    private:
      /** Every rank builds all particles from the serial mesh, with their path sources. */
      void
      build_from_serial_mesh(const Domain<dim> &domain, unsigned int degree, double jitter, unsigned int seed);
      /** Each rank builds its own particles on the distributed mesh and receives its ghosts. */
      void
      build_distributed(const Domain<dim> &domain,
                        unsigned int       degree,
                        double             jitter,
                        unsigned int       seed,
                        double             normalized_support);

      /** A particle as the ranks exchange it: id, site, volume, spacing, boundary flag. */
      static constexpr unsigned int record = dim + 4;
      /** @p mine and the records other ranks send: those within @p margin of this rank's owned cells. */
      std::vector<double>
      with_ghosts(const dealii::Triangulation<dim> &tria, std::vector<double> mine, double margin, MPI_Comm comm);
      /** Keeps the particles of @p records, in ascending id. */
      void
      store_records(const std::vector<double> &records);

      unsigned int                                                 n_total = 0;
      /** Global ids of the kept particles, ascending; the arrays below follow it. */
      std::vector<unsigned int>                                    ids;
      std::vector<dealii::Point<dim>>                              positions;
      std::vector<double>                                          volumes;
      std::vector<double>                                          spacings;
      std::vector<double>                                          supports;
      std::vector<bool>                                            boundary;
      std::vector<std::vector<std::pair<unsigned int, double>>>   sources;
      dealii::IndexSet                                             owned;
      double                                                       largest_support = 0;

      struct SpatialIndex;
      std::shared_ptr<SpatialIndex> index;
    };
  } // namespace rk
} // namespace ember
