// KernelCuts' segment tests against a brute force: on a distorted mesh in
// 2d and 3d, with the nodal domains of a scatter of vertices cut (mirrors at
// the boundary included), blocks() must give, for every segment, what the same
// cuts binned in a single bin give, which tests the segment against every
// hole. The segments are random, axis-aligned along the mesh lines (where the
// traversal of the fine bins meets its ties), and from the cut vertices
// themselves, with and without a margin; a margin beyond the largest the bins
// hold is refused. Exits with status 1 on any disagreement.

#include <deal.II/base/mpi.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/tria.h>

#include <ember/discretization/kernel_cuts.h>

#include <cstdio>
#include <map>
#include <random>
#include <stdexcept>
#include <vector>

using namespace ember;

namespace
{
  template <int dim>
  bool
  check(const unsigned int subdivisions)
  {
    dealii::Triangulation<dim> tria;
    dealii::GridGenerator::subdivided_hyper_cube(tria, subdivisions, 0.0, 1.0);
    dealii::GridTools::distort_random(0.2, tria, false, 7);
    const double spacing = 1.0 / subdivisions, support = 2.2 * spacing;

    // The nodal domains of every fifth vertex, as a failed particle there would have them.
    std::map<unsigned int, std::vector<typename KernelCuts<dim>::Quadrant>> found;
    std::vector<dealii::Point<dim>>                                         cut_vertices;
    for (const auto &cell : tria.active_cell_iterators())
      for (const unsigned int v : cell->vertex_indices())
        if (cell->vertex_index(v) % 5 == 0 && found.count(cell->vertex_index(v)) == 0)
          {
            found[cell->vertex_index(v)] = KernelCuts<dim>::nodal_domain(cell, cell->vertex(v));
            cut_vertices.push_back(cell->vertex(v));
          }
    KernelCuts<dim> binned(1.01 * support), single(1e6);
    binned.cut(MPI_COMM_WORLD, found);
    single.cut(MPI_COMM_WORLD, found);

    std::mt19937                           random(2026);
    std::uniform_real_distribution<double> unit(-0.05, 1.05), offset(-1.0, 1.0);
    std::vector<std::pair<dealii::Point<dim>, dealii::Point<dim>>> segments;
    for (unsigned int k = 0; k < 20000; ++k)
      {
        dealii::Point<dim> a, b;
        for (unsigned int d = 0; d < dim; ++d)
          a[d] = unit(random);
        dealii::Tensor<1, dim> s;
        for (unsigned int d = 0; d < dim; ++d)
          s[d] = offset(random);
        b = a + support * offset(random) * s / s.norm();
        segments.emplace_back(a, b);
      }
    // Along the mesh lines of the undistorted mesh, axis-aligned: every tie of the traversal.
    for (unsigned int i = 0; i <= subdivisions; ++i)
      for (unsigned int d = 0; d < dim; ++d)
        {
          dealii::Point<dim> a;
          for (unsigned int e = 0; e < dim; ++e)
            a[e] = i * spacing;
          dealii::Point<dim> b = a;
          b[d] += support;
          segments.emplace_back(a, b);
        }
    // From each cut vertex to points around it: segments that start inside a hole.
    for (const auto &X : cut_vertices)
      for (unsigned int k = 0; k < 8; ++k)
        {
          dealii::Tensor<1, dim> s;
          for (unsigned int d = 0; d < dim; ++d)
            s[d] = offset(random);
          segments.emplace_back(X, X + support * s / s.norm());
        }

    unsigned int disagree = 0, blocked = 0;
    for (const double margin : {0.0, 0.05, 0.1})
      for (const auto &[a, b] : segments)
        {
          const bool fast = binned.blocks(a, b, margin), brute = single.blocks(a, b, margin);
          disagree += fast != brute ? 1 : 0;
          blocked += brute ? 1 : 0;
        }
    bool refused = false;
    try
      {
        binned.blocks(segments[0].first, segments[0].second, 0.2);
      }
    catch (const std::logic_error &)
      {
        refused = true;
      }
    const bool ok = disagree == 0 && refused && blocked > 0;
    std::printf("%dd, %u cut particles (%u octants): %zu segments at 3 margins, %u blocked, %u disagree with "
                "the brute force; margin 0.2 refused: %s: %s\n",
                dim,
                binned.n_cut_particles(),
                binned.n_quadrants(),
                segments.size(),
                blocked,
                disagree,
                refused ? "yes" : "no",
                ok ? "ok" : "FAILED");
    return ok;
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const bool                               ok2 = check<2>(12), ok3 = check<3>(6);
  return ok2 && ok3 ? 0 : 1;
}
