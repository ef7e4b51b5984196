// The nodal domains of failed particles as holes for the kernels: segment
// tests against their quadrants, binned.

#include <deal.II/base/geometry_info.h>
#include <deal.II/grid/grid_tools.h>

#include <ember/base/input_error.h>
#include <ember/discretization/kernel_cuts.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace ember
{
  template <int dim>
  KernelCuts<dim>::KernelCuts(const double bin)
    : bin_size(bin)
  {}

  namespace
  {
    /** In 2d the quadrant is kept in the order round it; in 3d in the lexicographic order of @p corners. */
    template <int dim>
    typename KernelCuts<dim>::Quadrant
    stored_order(const typename KernelCuts<dim>::Quadrant &corners)
    {
      if constexpr (dim == 2)
        return {{corners[0], corners[1], corners[3], corners[2]}};
      else
        return corners;
    }

    /** Call @p f with every bin index from @p lo to @p hi (inclusive, each direction). */
    template <int dim, typename F>
    void
    for_each_bin(const std::array<long, dim> &lo, const std::array<long, dim> &hi, const F &f)
    {
      std::array<long, dim> bin = lo;
      while (true)
        {
          f(bin);
          unsigned int d = 0;
          for (; d < dim; ++d)
            {
              if (++bin[d] <= hi[d])
                break;
              bin[d] = lo[d];
            }
          if (d == dim)
            return;
        }
    }

    /**
     * The bins of size @p size that the segment a -> a + s passes through,
     * in order from a (Amanatides and Woo's traversal), until @p f returns
     * true. Where the segment crosses an edge or a corner exactly, one of
     * the bins meeting there is skipped: it holds only that point of the
     * segment.
     */
    template <int dim, typename F>
    void
    for_each_bin_along(const dealii::Point<dim> &a, const dealii::Tensor<1, dim> &s, const double size, const F &f)
    {
      std::array<long, dim>   bin;
      std::array<long, dim>   step;
      std::array<double, dim> t_next, t_delta;
      long                    steps_left = 0;
      for (unsigned int d = 0; d < dim; ++d)
        {
          bin[d]          = static_cast<long>(std::floor(a[d] / size));
          const long last = static_cast<long>(std::floor((a[d] + s[d]) / size));
          steps_left += std::abs(last - bin[d]);
          step[d]    = s[d] > 0 ? 1 : (s[d] < 0 ? -1 : 0);
          t_delta[d] = step[d] != 0 ? size / std::abs(s[d]) : std::numeric_limits<double>::infinity();
          t_next[d]  = step[d] > 0 ? ((bin[d] + 1) * size - a[d]) / s[d] :
                                     (step[d] < 0 ? (bin[d] * size - a[d]) / s[d] : t_delta[d]);
        }
      for (;;)
        {
          if (f(bin) || steps_left-- <= 0)
            return;
          unsigned int next = 0;
          for (unsigned int d = 1; d < dim; ++d)
            if (t_next[d] < t_next[next])
              next = d;
          if (t_next[next] > 1)
            return;
          bin[next] += step[next];
          t_next[next] += t_delta[next];
        }
    }
  } // namespace

  template <int dim>
  std::vector<typename KernelCuts<dim>::Quadrant>
  KernelCuts<dim>::nodal_domain(const typename dealii::Triangulation<dim>::active_cell_iterator &cell,
                                const dealii::Point<dim> &                                        position)
  {
    unsigned int vertex = dealii::numbers::invalid_unsigned_int;
    for (const unsigned int v : cell->vertex_indices())
      if (cell->vertex(v).distance(position) < 1e-9 * cell->minimum_vertex_distance())
        vertex = cell->vertex_index(v);
    if (vertex == dealii::numbers::invalid_unsigned_int)
      throw RunError("kernel cuts: the particle is at no vertex of its cell (scni puts particles at vertices)");
    constexpr unsigned int all_bits = (1u << dim) - 1;
    std::vector<Quadrant>  out;
    for (const auto &around : dealii::GridTools::find_cells_adjacent_to_vertex(cell->get_triangulation(), vertex))
      if (!around->is_artificial())
        for (const unsigned int v : around->vertex_indices())
          if (around->vertex_index(v) == vertex)
            {
              // Corner b: the mean of the cell's vertices that agree with v in
              // the directions where b has no bit (lexicographic numbering:
              // bit d of a vertex index is its place along direction d).
              Quadrant corners;
              for (unsigned int b = 0; b <= all_bits; ++b)
                {
                  dealii::Point<dim> sum;
                  unsigned int       n = 0;
                  for (const unsigned int w : around->vertex_indices())
                    if (((w ^ v) & ~b & all_bits) == 0)
                      {
                        sum += around->vertex(w);
                        ++n;
                      }
                  corners[b] = sum / double(n);
                }
              out.push_back(stored_order<dim>(corners));
              // The quadrant's side in a face normal to direction d is on face 2 d + (bit d of v).
              for (unsigned int d = 0; d < dim; ++d)
                if (around->face(2 * d + ((v >> d) & 1))->at_boundary())
                  out.push_back(stored_order<dim>(mirrored(corners, d)));
            }
    return out;
  }

  template <int dim>
  typename KernelCuts<dim>::Quadrant
  KernelCuts<dim>::mirrored(const Quadrant &corners, const unsigned int direction)
  {
    // A hole at the boundary reaches out of the body by its quadrant's mirror
    // image across the boundary. A straight segment between two points of a
    // concave boundary (a ring's bore) leaves the body by the chord's
    // sagitta, (2 h)^2 / (8 R) for a support 2 h and a radius R: without the
    // mirror it would slip past a cut section just outside the body and join
    // the pieces on either side. Segments inside the body never enter it
    // where the boundary is convex or gently concave (at a re-entrant corner
    // a mirror can reach into the body: not handled yet).
    std::vector<dealii::Point<dim>> side;
    for (unsigned int b = 0; b < corners.size(); ++b)
      if (((b >> direction) & 1) == 0)
        side.push_back(corners[b]);
    dealii::Point<dim> centre;
    for (const auto &p : side)
      centre += p / double(side.size());
    dealii::Tensor<1, dim> normal;
    if constexpr (dim == 2)
      {
        normal[0] = -(side[1] - side[0])[1];
        normal[1] = (side[1] - side[0])[0];
      }
    else // the side's diagonals, (0, 0) to (1, 1) and (1, 0) to (0, 1) in its two free bits
      normal = dealii::cross_product_3d(side[3] - side[0], side[2] - side[1]);
    normal /= normal.norm();
    Quadrant image;
    for (unsigned int b = 0; b < corners.size(); ++b)
      image[b] = corners[b] - 2 * ((corners[b] - centre) * normal) * normal;
    return image;
  }

  template <int dim>
  unsigned int
  KernelCuts<dim>::cut(const MPI_Comm comm, const std::map<unsigned int, std::vector<Quadrant>> &found)
  {
    // Flatten: particle, count, then the quadrants' coordinates.
    std::vector<double> mine;
    for (const auto &[I, list] : found)
      {
        mine.push_back(I);
        mine.push_back(list.size());
        for (const Quadrant &q : list)
          for (const auto &p : q)
            for (unsigned int d = 0; d < dim; ++d)
              mine.push_back(p[d]);
      }
    unsigned int added = 0;
    for (const auto &theirs : dealii::Utilities::MPI::all_gather(comm, mine))
      for (std::size_t k = 0; k < theirs.size();)
        {
          const auto         I = static_cast<unsigned int>(theirs[k++]);
          const auto         n = static_cast<unsigned int>(theirs[k++]);
          const bool         fresh = particles.insert(I).second;
          added += fresh ? 1 : 0;
          for (unsigned int j = 0; j < n; ++j)
            {
              Quadrant q;
              for (auto &p : q)
                for (unsigned int d = 0; d < dim; ++d)
                  p[d] = theirs[k++];
              if (fresh)
                insert(q);
            }
        }
    return added;
  }

  template <int dim>
  std::vector<double>
  KernelCuts<dim>::to_values() const
  {
    std::vector<double> values{double(particles.size())};
    values.insert(values.end(), particles.begin(), particles.end());
    values.push_back(quadrants.size());
    for (const Quadrant &q : quadrants)
      for (const auto &p : q)
        for (unsigned int d = 0; d < dim; ++d)
          values.push_back(p[d]);
    return values;
  }

  template <int dim>
  void
  KernelCuts<dim>::restore(const std::vector<double> &values)
  {
    particles.clear();
    quadrants.clear();
    holes.clear();
    last_query.clear();
    bins.clear();
    fine_bins.clear();
    std::size_t k = 0;
    for (auto n = static_cast<std::size_t>(values.at(k++)); n > 0; --n)
      particles.insert(static_cast<unsigned int>(values.at(k++)));
    for (auto n = static_cast<std::size_t>(values.at(k++)); n > 0; --n)
      {
        Quadrant q;
        for (auto &p : q)
          for (unsigned int d = 0; d < dim; ++d)
            p[d] = values.at(k++);
        insert(q);
      }
  }

  template <int dim>
  void
  KernelCuts<dim>::insert(const Quadrant &quadrant)
  {
    const unsigned int index = quadrants.size();
    quadrants.push_back(quadrant);
    holes.push_back(make_hole(quadrant));
    last_query.push_back(0);
    std::array<long, dim> lo, hi;
    for (unsigned int d = 0; d < dim; ++d)
      {
        lo[d] = static_cast<long>(std::floor(holes.back().lo[d] / bin_size));
        hi[d] = static_cast<long>(std::floor(holes.back().hi[d] / bin_size));
      }
    for_each_bin<dim>(lo, hi, [&](const std::array<long, dim> &bin) { bins[bin].push_back(index); });
    // The fine bins take the box grown by the largest margin blocks() allows.
    const Hole &hole = holes.back();
    for (unsigned int d = 0; d < dim; ++d)
      {
        // Grown about the centroid, as passes_through grows it, and by its slack.
        const double c = hole.centroid[d], slack = 1e-6 * (1 + largest_margin) * hole.scale;
        lo[d] = static_cast<long>(std::floor((c + (1 + largest_margin) * (hole.lo[d] - c) - slack) / fine_bin_size()));
        hi[d] = static_cast<long>(std::floor((c + (1 + largest_margin) * (hole.hi[d] - c) + slack) / fine_bin_size()));
      }
    for_each_bin<dim>(lo, hi, [&](const std::array<long, dim> &bin) { fine_bins[bin].push_back(index); });
  }

  namespace
  {
    /**
     * Whether the segment a -> a + s meets the box [lo, hi] widened by
     * @p slack in every direction: the slabs of its faces (Kay and Kajiya).
     */
    template <int dim>
    bool
    segment_meets_box(const dealii::Point<dim> &    a,
                      const dealii::Tensor<1, dim> &s,
                      const dealii::Point<dim> &    lo,
                      const dealii::Point<dim> &    hi,
                      const double                  slack)
    {
      double enter = 0, leave = 1;
      for (unsigned int d = 0; d < dim; ++d)
        {
          const double low = lo[d] - slack, high = hi[d] + slack;
          if (s[d] == 0)
            {
              if (a[d] < low || a[d] > high)
                return false;
              continue;
            }
          const double t_low = (low - a[d]) / s[d], t_high = (high - a[d]) / s[d];
          enter              = std::max(enter, std::min(t_low, t_high));
          leave              = std::min(leave, std::max(t_low, t_high));
          if (enter > leave)
            return false;
        }
      return true;
    }

    /**
     * Cyrus-Beck clipping of the segment a -> b (direction @p s) against the
     * closed half-space of the plane through @p p0 with unit inward normal
     * @p inward: narrows [t_in, t_out]; false when nothing is left.
     */
    template <int dim>
    bool
    clip(const dealii::Point<dim> &    p0,
         const dealii::Tensor<1, dim> &inward,
         const dealii::Point<dim> &    a,
         const dealii::Tensor<1, dim> &s,
         const double                  scale,
         double &                      t_in,
         double &                      t_out)
    {
      // Signed distance of a from the plane (positive inside), and its rate along the segment.
      const double distance = inward * (a - p0), rate = inward * s;
      if (std::abs(rate) < 1e-12 * scale)
        return distance >= -1e-9 * scale; // parallel: inside the closed half-space, or outside
      const double t = -distance / rate;
      if (rate > 0)
        t_in = std::max(t_in, t);
      else
        t_out = std::min(t_out, t);
      return t_in < t_out;
    }

    /**
     * The convex quadrilateral @p q (its corners in order round it) as its
     * four edges' inward half-planes. Closed half-planes: a segment along an
     * edge between two quadrants of the same hole is blocked.
     */
    std::array<typename KernelCuts<2>::HalfSpace, 4>
    quadrilateral_sides(const std::array<dealii::Point<2>, 4> &q)
    {
      // Orientation of the quadrilateral, so that the normals point inwards.
      const double area = (q[1] - q[0])[0] * (q[2] - q[0])[1] - (q[1] - q[0])[1] * (q[2] - q[0])[0] +
                          (q[2] - q[0])[0] * (q[3] - q[0])[1] - (q[2] - q[0])[1] * (q[3] - q[0])[0];
      const double sign = area > 0 ? 1.0 : -1.0;
      std::array<typename KernelCuts<2>::HalfSpace, 4> sides;
      for (unsigned int e = 0; e < 4; ++e)
        {
          const dealii::Point<2> &p0 = q[e], &p1 = q[(e + 1) % 4];
          dealii::Tensor<1, 2>    inward;
          inward[0] = -sign * (p1 - p0)[1];
          inward[1] = sign * (p1 - p0)[0];
          inward /= inward.norm();
          sides[e] = {p0, inward};
        }
      return sides;
    }

    /**
     * The tetrahedron @p t as its four faces' inward half-spaces, or false
     * for a flat one (which blocks nothing).
     */
    bool
    tetrahedron_sides(const std::array<dealii::Point<3>, 4> &              t,
                      const double                                         scale,
                      std::array<typename KernelCuts<3>::HalfSpace, 4> &sides)
    {
      for (unsigned int opposite = 0; opposite < 4; ++opposite)
        {
          const dealii::Point<3> &p0 = t[(opposite + 1) % 4], &p1 = t[(opposite + 2) % 4], &p2 = t[(opposite + 3) % 4];
          dealii::Tensor<1, 3>    inward = dealii::cross_product_3d(p1 - p0, p2 - p0);
          const double            norm   = inward.norm();
          if (norm < 1e-12 * scale * scale)
            return false;
          inward /= norm;
          if (inward * (t[opposite] - p0) < 0)
            inward *= -1;
          if (std::abs(inward * (t[opposite] - p0)) < 1e-9 * scale)
            return false;
          sides[opposite] = {p0, inward};
        }
      return true;
    }

    /**
     * The octant of lexicographic @p corners as 24 tetrahedra: its six faces,
     * each cut into four triangles about its centre, with the octant's centre.
     */
    void
    octant_tetrahedra(const std::array<dealii::Point<3>, 8> &corners, typename KernelCuts<3>::Hole &hole)
    {
      dealii::Point<3> centre;
      for (const auto &p : corners)
        centre += p / 8.;
      for (unsigned int d = 0; d < 3; ++d)
        for (unsigned int side = 0; side < 2; ++side)
          {
            // The face's corners round it: its two free bits (e, f) at (0, 0), (1, 0), (1, 1), (0, 1).
            const unsigned int e = (d + 1) % 3, f = (d + 2) % 3, fixed = side << d;
            const std::array<unsigned int, 4> round{{fixed, fixed | (1u << e), fixed | (1u << e) | (1u << f),
                                                     fixed | (1u << f)}};
            dealii::Point<3> face_centre;
            for (const unsigned int k : round)
              face_centre += corners[k] / 4.;
            for (unsigned int k = 0; k < 4; ++k)
              {
                std::array<typename KernelCuts<3>::HalfSpace, 4> sides;
                if (tetrahedron_sides({{centre, face_centre, corners[round[k]], corners[round[(k + 1) % 4]]}},
                                      hole.scale,
                                      sides))
                  hole.pieces.push_back(sides);
              }
          }
    }
  } // namespace

  template <int dim>
  typename KernelCuts<dim>::Hole
  KernelCuts<dim>::make_hole(const Quadrant &quadrant)
  {
    // The segment tests took the quadrant about its centroid grown by the
    // margin, 0 included: the same corners keep their results bit for bit.
    Hole hole;
    for (const auto &p : quadrant)
      hole.centroid += p / double(quadrant.size());
    Quadrant corners;
    for (unsigned int k = 0; k < quadrant.size(); ++k)
      corners[k] = hole.centroid + 1.0 * (quadrant[k] - hole.centroid);
    for (unsigned int d = 0; d < dim; ++d)
      {
        hole.lo[d] = hole.hi[d] = corners[0][d];
        for (const auto &p : corners)
          {
            hole.lo[d] = std::min(hole.lo[d], p[d]);
            hole.hi[d] = std::max(hole.hi[d], p[d]);
          }
      }
    if constexpr (dim == 2)
      {
        hole.scale = std::max((corners[2] - corners[0]).norm(), (corners[3] - corners[1]).norm());
        hole.pieces.push_back(quadrilateral_sides(corners));
      }
    else
      {
        hole.scale = std::max((corners[7] - corners[0]).norm(), (corners[6] - corners[1]).norm());
        octant_tetrahedra(corners, hole);
      }
    return hole;
  }

  template <int dim>
  bool
  KernelCuts<dim>::passes_through(const Hole &              hole,
                                  const dealii::Point<dim> &a,
                                  const dealii::Point<dim> &b,
                                  const double              margin)
  {
    // Grown by the margin about the centroid, a piece keeps its normals.
    const double growth = 1 + margin;
    const auto   grown  = [&](const dealii::Point<dim> &p) {
      return margin == 0 ? p : hole.centroid + growth * (p - hole.centroid);
    };
    // Most segments pass far from most holes: the box tells, widened by a
    // slack well above the pieces' own tolerances, so that it only rejects
    // what no piece takes.
    const dealii::Tensor<1, dim> s     = b - a;
    const double                 scale = growth * hole.scale;
    if (!segment_meets_box<dim>(a, s, grown(hole.lo), grown(hole.hi), 1e-6 * scale))
      return false;
    // Through a convex piece for a positive length: a segment that only
    // touches it, or ends on its boundary coming from outside, is not blocked.
    const double length = s.norm();
    for (const auto &piece : hole.pieces)
      {
        double t_in = 0, t_out = 1;
        bool   left = true;
        for (const HalfSpace &side : piece)
          if (!(left = clip<dim>(grown(side.point), side.inward, a, s, scale, t_in, t_out)))
            break;
        if (left && (t_out - t_in) * length > 1e-9 * scale)
          return true;
      }
    return false;
  }

  template <int dim>
  bool
  KernelCuts<dim>::blocks(const dealii::Point<dim> &a, const dealii::Point<dim> &b, const double margin) const
  {
    if (quadrants.empty())
      return false;
    if (!(margin >= 0 && margin <= largest_margin))
      throw std::logic_error("KernelCuts::blocks: a margin of " + std::to_string(margin) + " is outside [0, " +
                             std::to_string(largest_margin) + "]");
    // The fine bins the segment passes through: a hole it runs through has
    // a stretch of it inside, in bins that hold the hole. A hole in several
    // of those bins is tested once.
    if (++query == 0)
      std::fill(last_query.begin(), last_query.end(), 0u), query = 1;
    bool blocked = false;
    for_each_bin_along<dim>(a, b - a, fine_bin_size(), [&](const std::array<long, dim> &key) {
      const auto bin = fine_bins.find(key);
      if (bin == fine_bins.end())
        return false;
      for (const unsigned int k : bin->second)
        if (last_query[k] != query)
          {
            last_query[k] = query;
            if (passes_through(holes[k], a, b, margin))
              return blocked = true;
          }
      return false;
    });
    return blocked;
  }

  template <int dim>
  bool
  KernelCuts<dim>::near(const dealii::BoundingBox<dim> &box, const unsigned int first_quadrant) const
  {
    if (quadrants.size() <= first_quadrant)
      return false;
    dealii::Point<dim>    lo_point = box.get_boundary_points().first, hi_point = box.get_boundary_points().second;
    std::array<long, dim> lo, hi;
    for (unsigned int d = 0; d < dim; ++d)
      {
        lo_point[d] -= bin_size;
        hi_point[d] += bin_size;
        lo[d] = static_cast<long>(std::floor(lo_point[d] / bin_size));
        hi[d] = static_cast<long>(std::floor(hi_point[d] / bin_size));
      }
    bool found = false;
    for_each_bin<dim>(lo, hi, [&](const std::array<long, dim> &key) {
      const auto bin = bins.find(key);
      if (found || bin == bins.end())
        return;
      for (const unsigned int k : bin->second)
        {
          if (k < first_quadrant)
            continue;
          bool overlaps = true;
          for (unsigned int d = 0; d < dim && overlaps; ++d)
            overlaps = holes[k].hi[d] >= lo_point[d] && holes[k].lo[d] <= hi_point[d];
          if (overlaps)
            {
              found = true;
              return;
            }
        }
    });
    return found;
  }

  template class KernelCuts<2>;
  template class KernelCuts<3>;
} // namespace ember
