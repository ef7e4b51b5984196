#pragma once

#include <deal.II/base/point.h>
#include <deal.II/grid/tria.h>

#include <utility>
#include <vector>

namespace ember
{
  namespace rk
  {
    template <int dim>
    class ParticleCloud;

    /**
     * In-domain distances from every particle to the vertices of the mesh:
     * shortest paths through the mesh (Dijkstra), whose edges join every
     * pair of vertices of a cell (cells are convex, so each edge lies inside
     * the domain). Paths never cross a crack, slit or hole, because the mesh
     * has no cell there. Inside a cell the distance is the Q1 interpolant of
     * its vertices' distances (continuous across cells, so the windows stay
     * conforming).
     *
     * The edge paths overestimate the geodesic distance: on a square grid
     * (edges and cell diagonals) by at most 1 / cos(22.5 deg) - 1 = 8.2%,
     * plus the Q1 interpolation's overestimate inside cells near the particle.
     */
    template <int dim>
    class GraphDistance
    {
    public:
      GraphDistance(const dealii::Triangulation<dim> &mesh, const ParticleCloud<dim> &cloud);

      /**
       * Particles reaching vertex @p v of the mesh, with the path length,
       * sorted by particle: every particle with distance below a_I + (largest
       * cell diameter), so that every vertex of a cell where the window can be
       * nonzero is listed with its exact path length.
       */
      const std::vector<std::pair<unsigned int, double>> &
      at_vertex(unsigned int v) const;

      /** Total stored (particle, vertex) pairs, for memory reports. */
      std::size_t
      n_pairs() const;

    private:
      std::vector<std::vector<std::pair<unsigned int, double>>> reach;
    };

    /**
     * The visibility criterion: a particle sees a point when the segment
     * between them does not cross the boundary. Windows are cut where the
     * segment is blocked; the classic construction for cracks, kept for
     * comparison with graph distances (its shape functions are discontinuous
     * along the shadow lines of crack tips).
     */
    template <int dim>
    class Visibility
    {
    public:
      explicit Visibility(const dealii::Triangulation<dim> &mesh);

      /** Indices of the boundary faces whose box comes within @p reach of the box [lower, upper]. */
      std::vector<unsigned int>
      faces_near(const dealii::Point<dim> &lower, const dealii::Point<dim> &upper, double reach) const;

      /** Whether the segment from @p a to @p b crosses one of @p faces. */
      bool
      blocked(const dealii::Point<dim> &a,
              const dealii::Point<dim> &b,
              const std::vector<unsigned int> &faces) const;

    private:
      /** Boundary faces by their vertices (2 in 2D, 4 in 3D). */
      std::vector<std::vector<dealii::Point<dim>>> faces;
      std::vector<std::pair<dealii::Point<dim>, dealii::Point<dim>>> boxes;
      double                                                         tolerance;
    };
  } // namespace rk
} // namespace ember
