#include <deal.II/grid/grid_tools.h>

#include <ember/rk/domain_distance.h>
#include <ember/rk/particle_cloud.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

namespace ember
{
  namespace rk
  {
    template <int dim>
    GraphDistance<dim>::GraphDistance(const dealii::Triangulation<dim> &mesh,
                                      const ParticleCloud<dim> &        cloud)
    {
      const auto &       vertices = mesh.get_vertices();
      const unsigned int n_v      = vertices.size();

      // Edges: every pair of vertices of every cell.
      std::vector<std::vector<std::pair<unsigned int, double>>> edges(n_v);
      double                                                    largest_cell = 0;
      for (const auto &cell : mesh.active_cell_iterators())
        {
          largest_cell = std::max(largest_cell, cell->diameter());
          for (const unsigned int a : cell->vertex_indices())
            for (const unsigned int b : cell->vertex_indices())
              if (a < b)
                {
                  const unsigned int i = cell->vertex_index(a), j = cell->vertex_index(b);
                  const double       l = vertices[i].distance(vertices[j]);
                  edges[i].emplace_back(j, l);
                  edges[j].emplace_back(i, l);
                }
        }
      for (auto &e : edges)
        {
          std::sort(e.begin(), e.end());
          e.erase(std::unique(e.begin(), e.end(),
                              [](const auto &x, const auto &y) { return x.first == y.first; }),
                  e.end());
        }

      // Dijkstra from each particle, truncated past its support.
      reach.resize(n_v);
      std::vector<double>       distance(n_v, std::numeric_limits<double>::infinity());
      std::vector<unsigned int> touched;
      using Item = std::pair<double, unsigned int>;
      for (unsigned int I = 0; I < cloud.size(); ++I)
        {
          const double                                       limit = cloud.support(I) + largest_cell;
          std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
          for (const auto &[v, d] : cloud.path_sources(I))
            if (d < distance[v])
              {
                if (distance[v] == std::numeric_limits<double>::infinity())
                  touched.push_back(v);
                distance[v] = d;
                queue.emplace(d, v);
              }
          while (!queue.empty())
            {
              const auto [d, v] = queue.top();
              queue.pop();
              if (d > distance[v])
                continue;
              for (const auto &[w, l] : edges[v])
                {
                  const double candidate = d + l;
                  if (candidate < distance[w] && candidate <= limit)
                    {
                      if (distance[w] == std::numeric_limits<double>::infinity())
                        touched.push_back(w);
                      distance[w] = candidate;
                      queue.emplace(candidate, w);
                    }
                }
            }
          for (const unsigned int v : touched)
            {
              reach[v].emplace_back(I, distance[v]);
              distance[v] = std::numeric_limits<double>::infinity();
            }
          touched.clear();
        }
    }

    template <int dim>
    const std::vector<std::pair<unsigned int, double>> &
    GraphDistance<dim>::at_vertex(const unsigned int v) const
    {
      return reach[v];
    }

    template <int dim>
    std::size_t
    GraphDistance<dim>::n_pairs() const
    {
      std::size_t n = 0;
      for (const auto &r : reach)
        n += r.size();
      return n;
    }

    template <int dim>
    Visibility<dim>::Visibility(const dealii::Triangulation<dim> &mesh)
    {
      double smallest = std::numeric_limits<double>::max();
      for (const auto &cell : mesh.active_cell_iterators())
        {
          smallest = std::min(smallest, cell->minimum_vertex_distance());
          for (const unsigned int f : cell->face_indices())
            if (cell->face(f)->at_boundary())
              {
                std::vector<dealii::Point<dim>> corners;
                dealii::Point<dim>              lower = cell->face(f)->vertex(0), upper = lower;
                for (const unsigned int v : cell->face(f)->vertex_indices())
                  {
                    const auto p = cell->face(f)->vertex(v);
                    corners.push_back(p);
                    for (unsigned int d = 0; d < dim; ++d)
                      {
                        lower[d] = std::min(lower[d], p[d]);
                        upper[d] = std::max(upper[d], p[d]);
                      }
                  }
                faces.push_back(corners);
                boxes.emplace_back(lower, upper);
              }
        }
      tolerance = 1e-9 * smallest;
    }

    template <int dim>
    std::vector<unsigned int>
    Visibility<dim>::faces_near(const dealii::Point<dim> &lower,
                                const dealii::Point<dim> &upper,
                                const double              reach) const
    {
      std::vector<unsigned int> near;
      for (unsigned int f = 0; f < faces.size(); ++f)
        {
          bool overlaps = true;
          for (unsigned int d = 0; d < dim; ++d)
            overlaps = overlaps && boxes[f].first[d] <= upper[d] + reach &&
                       boxes[f].second[d] >= lower[d] - reach;
          if (overlaps)
            near.push_back(f);
        }
      return near;
    }

    namespace
    {
      // 2D: does the open segment (p, q) cross the segment [a, b]? Touching
      // at an end of (p, q) does not count: particles on the boundary see
      // along it.
      bool
      crosses(const dealii::Point<2> &p,
              const dealii::Point<2> &q,
              const dealii::Point<2> &a,
              const dealii::Point<2> &b,
              const double            eps)
      {
        auto orient = [](const dealii::Point<2> &o, const dealii::Point<2> &u, const dealii::Point<2> &v) {
          return (u[0] - o[0]) * (v[1] - o[1]) - (u[1] - o[1]) * (v[0] - o[0]);
        };
        const double length = a.distance(b) + p.distance(q);
        const double e      = eps * length;
        const double op = orient(a, b, p), oq = orient(a, b, q);
        if (std::abs(op) <= e || std::abs(oq) <= e || (op > 0) == (oq > 0))
          return false;
        const double oa = orient(p, q, a), ob = orient(p, q, b);
        return !((oa > e && ob > e) || (oa < -e && ob < -e));
      }

      // 3D: does the open segment (p, q) cross triangle (a, b, c)?
      bool
      crosses_triangle(const dealii::Point<3> &p,
                       const dealii::Point<3> &q,
                       const dealii::Point<3> &a,
                       const dealii::Point<3> &b,
                       const dealii::Point<3> &c,
                       const double            eps)
      {
        const dealii::Tensor<1, 3> d = q - p, e1 = b - a, e2 = c - a;
        const auto                 h   = dealii::cross_product_3d(d, e2);
        const double               det = e1 * h;
        if (std::abs(det) < 1e-14 * e1.norm() * e2.norm() * d.norm())
          return false;
        const dealii::Tensor<1, 3> s = p - a;
        const double               u = (s * h) / det;
        if (u < -eps || u > 1 + eps)
          return false;
        const auto   qv = dealii::cross_product_3d(s, e1);
        const double v  = (d * qv) / det;
        if (v < -eps || u + v > 1 + eps)
          return false;
        const double t = (e2 * qv) / det;
        return t > 1e-9 && t < 1 - 1e-9;
      }
    } // namespace

    template <int dim>
    bool
    Visibility<dim>::blocked(const dealii::Point<dim> &       a,
                             const dealii::Point<dim> &       b,
                             const std::vector<unsigned int> &near) const
    {
      for (const unsigned int f : near)
        {
          const auto &c = faces[f];
          if constexpr (dim == 2)
            {
              if (crosses(a, b, c[0], c[1], 1e-12))
                return true;
            }
          else
            {
              // deal.II's quad vertex order is lexicographic: 0 1 / 2 3.
              if (crosses_triangle(a, b, c[0], c[1], c[3], 1e-12) ||
                  crosses_triangle(a, b, c[0], c[3], c[2], 1e-12))
                return true;
            }
        }
      return false;
    }

    template class GraphDistance<2>;
    template class GraphDistance<3>;
    template class Visibility<2>;
    template class Visibility<3>;
  } // namespace rk
} // namespace ember
