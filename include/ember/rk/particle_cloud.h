#pragma once

#include <deal.II/base/bounding_box.h>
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
     * Particles are numbered so that each rank owns a contiguous range: a
     * particle belongs to the lowest rank owning a cell that contains it.
     * Their data is kept on every rank (built from the domain's serial copy of
     * the mesh), so that whatever the partition every rank sees every
     * particle whose support reaches its cells, and all ranks see the same
     * particles. Memory is O(particles) a rank.
     */
    template <int dim>
    class ParticleCloud
    {
    public:
      ParticleCloud(const Domain<dim> &domain,
                    unsigned int       layout_degree,
                    double             jitter,
                    unsigned int       seed,
                    double             normalized_support);

      unsigned int
      size() const;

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
