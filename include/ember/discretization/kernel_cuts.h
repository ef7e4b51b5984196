#pragma once

#include <deal.II/base/bounding_box.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/point.h>
#include <deal.II/grid/tria.h>

#include <array>
#include <map>
#include <set>
#include <unordered_map>
#include <vector>

namespace ember
{
  /**
   * The nodal domains of failed particles, cut out of the body for the
   * kernels (doc/mechanics.md, "Separation"). A failed particle's nodal
   * domain (the mesh quadrants at its vertex) becomes a hole: a window
   * Psi_I is zero at x when the segment from particle I to x passes through
   * the interior of a cut quadrant, so no kernel reaches across a line of
   * failed particles and the pieces on either side share no unknown.
   *
   * Cutting keeps scni consistent: a smoothed gradient is a boundary integral
   * of the shape functions, which reproduce linear fields wherever they are
   * evaluated, cut or not, so the patch test holds on every remaining nodal
   * domain; and the faces a remaining domain shares with a hole become free
   * boundary, carrying no traction, which is what a crack face is.
   *
   * In two dimensions (plane strain, axisymmetric) a quadrant is the
   * quadrilateral of the vertex, its two edge midpoints and the cell centre,
   * in that order round it. In three it is the octant of the vertex: the
   * hexahedron of the vertex, its three edge midpoints, three face centres
   * and the cell centre, in lexicographic order about the vertex (corner b
   * is half way along the cell's direction d where bit d of b is set); its
   * faces, bilinear in general, are each taken as four triangles about
   * their centre, so that two octants sharing a face see the same surface.
   */
  template <int dim>
  class KernelCuts
  {
  public:
    using Quadrant = std::array<dealii::Point<dim>, (1u << dim)>;

    /** @p bin_size: at least the longest support (near()'s reach; the segment tests use bins a quarter of it). */
    explicit KernelCuts(double bin_size);

    /**
     * The quadrants at the vertex at @p position of @p cell, of every owned
     * or ghost cell around that vertex (the ghost layer holds all of them
     * for a point in an owned cell), and, where a quadrant's edge lies on
     * the boundary, its mirror image outside the body.
     */
    static std::vector<Quadrant>
    nodal_domain(const typename dealii::Triangulation<dim>::active_cell_iterator &cell,
                 const dealii::Point<dim> &                                        position);

    /**
     * The quadrant of @p corners (lexicographic about the vertex) reflected
     * across its side that lies in the cell's face normal to direction
     * @p direction (a boundary face), in lexicographic order too.
     */
    static Quadrant
    mirrored(const Quadrant &corners, unsigned int direction);

    /**
     * Cut the nodal domains @p quadrants of @p particles (each rank gives
     * those it found failed; collective: every rank receives them all).
     * Returns the number of particles newly cut over all ranks.
     */
    unsigned int
    cut(MPI_Comm comm, const std::map<unsigned int, std::vector<Quadrant>> &quadrants);

    /** The cut particles and quadrants as numbers (a checkpoint's entry), and back. */
    std::vector<double>
    to_values() const;
    void
    restore(const std::vector<double> &values);

    /**
     * Whether the segment from @p a to @p b passes through the interior of a
     * cut quadrant (grown by the fraction @p margin about its centroid: a
     * margin, at most 0.1, tells the segments that only graze a hole).
     */
    bool
    blocks(const dealii::Point<dim> &a, const dealii::Point<dim> &b, double margin = 0) const;

    /**
     * Whether a segment no longer than the bin size (the longest support)
     * with an end in @p box could pass through a cut quadrant: whether some
     * quadrant's box meets @p box grown by the bin size. Where not, no
     * window evaluated in @p box is cut, and the segment tests can be
     * skipped. Only the quadrants from @p first_quadrant on count: those
     * cut since a moment known.
     */
    bool
    near(const dealii::BoundingBox<dim> &box, unsigned int first_quadrant = 0) const;

    /** How many quadrants are cut (they are numbered in the order cut: near's @p first_quadrant). */
    unsigned int
    n_quadrants() const
    {
      return quadrants.size();
    }

    /** Whether particle @p I's nodal domain is cut (it has failed). */
    bool
    contains(unsigned int I) const
    {
      return particles.count(I) > 0;
    }

    unsigned int
    n_cut_particles() const
    {
      return particles.size();
    }

    /** A closed half-space: a point on its plane and the unit normal into it. */
    struct HalfSpace
    {
      dealii::Point<dim>     point;
      dealii::Tensor<1, dim> inward;
    };
    /**
     * A cut quadrant ready for segment tests, computed once when it is cut:
     * its box and centroid, and the convex pieces that make it (2d: the
     * quadrilateral; 3d: the octant's 24 tetrahedra, flat ones left out),
     * each as its four half-spaces.
     */
    struct Hole
    {
      dealii::Point<dim>                     centroid, lo, hi;
      double                                 scale = 0;
      std::vector<std::array<HalfSpace, 4>> pieces;
    };

  private:
    void
    insert(const Quadrant &quadrant);
    static Hole
    make_hole(const Quadrant &quadrant);
    /** Whether the segment a -> b runs through @p hole, grown by @p margin about its centroid, for a positive length. */
    static bool
    passes_through(const Hole &hole, const dealii::Point<dim> &a, const dealii::Point<dim> &b, double margin);

    double                                           bin_size;
    std::set<unsigned int>                           particles;
    std::vector<Quadrant>                            quadrants;
    std::vector<Hole>                                holes; // by quadrant
    struct BinHash
    {
      std::size_t
      operator()(const std::array<long, dim> &bin) const
      {
        std::size_t h = 0;
        for (const long b : bin)
          h = h * 1000003u ^ std::hash<long>()(b);
        return h;
      }
    };
    // Bins of the longest support for near(), and finer ones for the
    // segment tests, so that a segment meets only the holes near its path.
    std::unordered_map<std::array<long, dim>, std::vector<unsigned int>, BinHash> bins, fine_bins;
    /** The largest margin blocks() takes: the fine bins hold each hole grown by it. */
    static constexpr double largest_margin = 0.1;
    double
    fine_bin_size() const
    {
      return bin_size / 4;
    }
    // blocks() marks each hole it has tested with its query's number, so
    // that a hole in several bins is tested once (work space: a const query
    // is not safe to share between threads).
    mutable std::vector<unsigned int> last_query; // by quadrant
    mutable unsigned int              query = 0;
  };
} // namespace ember
