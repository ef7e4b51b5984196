// Throughput of Ember's reproducing kernel layer, measured (not asserted):
//  - particle cloud construction and neighbour search (the candidate particles
//    of every cell, from the R-tree) against the number of particles;
//  - shape functions with gradients evaluated per second, 2D and 3D, linear
//    and quadratic;
//  - memory per particle of a complete CRK basis (bytes its data structures hold).
// Prints Markdown tables. Built by `cmake --build build --target crk_benchmark`.

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <ember/base/scene.h>
#include <ember/discretization/crk_basis.h>
#include <ember/geometry/domain.h>
#include <ember/rk/particle_cloud.h>
#include <ember/rk/reproducing_kernel.h>
#include <ember/simulation.h>
#include <ember/simulation/parameters.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>

using namespace ember;
using Clock = std::chrono::steady_clock;

namespace
{
  double
  seconds_since(const Clock::time_point start)
  {
    return std::chrono::duration<double>(Clock::now() - start).count();
  }

  double
  resident_megabytes()
  {
    std::ifstream status("/proc/self/status");
    std::string   line;
    while (std::getline(status, line))
      if (line.rfind("VmRSS:", 0) == 0)
        return std::stod(line.substr(6)) / 1024.0;
    return 0;
  }

  std::unique_ptr<Scene>
  scene_for(dealii::ParameterHandler &prm, const int dim, const int refinement, const std::string &extra = "")
  {
    std::ofstream f("benchmark.prm");
    f << "set Dimension = " << dim << "\nsubsection Geometry\n  set Generator = hyper_cube\n"
      << "  set Generator arguments = 0 : 1 : false\n  set Global refinement = " << refinement
      << "\nend\nsubsection Discretization\n  set Method = crk\n" << extra << "end\n";
    f.close();
    return std::make_unique<Scene>(prm, "benchmark.prm", std::vector<std::pair<std::string, std::string>>{});
  }

  template <int dim>
  void
  neighbour_search(const std::vector<int> &refinements)
  {
    std::printf("\n%dd neighbour search (linear basis, a = 2 h):\n\n", dim);
    std::printf("| particles | cloud build (s) | search, all cells (s) | search per particle (us) | candidates a cell |\n|---|---|---|---|---|\n");
    for (const int r : refinements)
      {
        dealii::ParameterHandler prm;
        declare_all_parameters(prm);
        const auto        scene = scene_for(prm, dim, r);
        const Domain<dim> domain(*scene, MPI_COMM_WORLD, 0, ".");
        domain.serial_triangulation();
        auto                         start = Clock::now();
        const rk::ParticleCloud<dim> cloud(domain, 1, 0.0, 1, 2.0);
        const double                 t_cloud = seconds_since(start);
        start                                = Clock::now();
        std::size_t total = 0, cells = 0;
        for (const auto &cell : domain.triangulation().active_cell_iterators())
          {
            total += cloud.particles_near(cell->bounding_box()).size();
            ++cells;
          }
        const double t_search = seconds_since(start);
        std::printf("| %u | %.4f | %.4f | %.3f | %.1f |\n",
                    cloud.size(), t_cloud, t_search, 1e6 * t_search / cloud.size(), double(total) / cells);
      }
  }

  template <int dim>
  void
  evaluation_rate(const unsigned int order, const int refinement)
  {
    dealii::ParameterHandler prm;
    declare_all_parameters(prm);
    const auto                   scene = scene_for(prm, dim, refinement);
    const Domain<dim>            domain(*scene, MPI_COMM_WORLD, 0, ".");
    const double                 c = order == 1 ? 2.0 : 3.0;
    const rk::ParticleCloud<dim> cloud(domain, 1, 0.0, 1, c);
    const rk::ReproducingKernel<dim> kernel(order,
                                            rk::Kernel(rk::Kernel::Type::cubic_spline),
                                            rk::ReproducingKernel<dim>::Support::spherical);
    std::mt19937                           random(1);
    std::uniform_real_distribution<double> u(0, 1);
    const unsigned int                     n_points = dim == 2 ? 20000 : 5000;
    std::vector<std::vector<rk::Neighbor<dim>>> lists(n_points);
    std::size_t                                 shape_functions = 0;
    for (auto &list : lists)
      {
        dealii::Point<dim> x;
        for (unsigned int d = 0; d < dim; ++d)
          x[d] = u(random);
        for (const unsigned int I : cloud.particles_near(dealii::BoundingBox<dim>(std::make_pair(x, x))))
          {
            rk::Neighbor<dim> n;
            n.offset            = x - cloud.position(I);
            n.support           = cloud.support(I);
            n.distance          = n.offset.norm();
            n.distance_gradient = n.distance > 0 ? n.offset / n.distance : dealii::Tensor<1, dim>();
            list.push_back(n);
          }
        shape_functions += list.size();
      }
    std::vector<double>                 psi;
    std::vector<dealii::Tensor<1, dim>> grad;
    const auto                          start = Clock::now();
    double                              check = 0;
    for (const auto &list : lists)
      {
        kernel.evaluate(list, psi, grad);
        check += psi[0];
      }
    const double t = seconds_since(start);
    std::printf("| %dd | %s | %.1f | %.3g | %.3g |\n",
                dim, order == 1 ? "linear" : "quadratic", double(shape_functions) / n_points,
                n_points / t, shape_functions / t);
    (void)check;
  }

  template <int dim>
  void
  memory_per_particle(const int refinement, const std::string &distance)
  {
    dealii::ParameterHandler prm;
    declare_all_parameters(prm);
    const auto        scene =
      scene_for(prm, dim, refinement, "  subsection CRK\n    set Kernel distance = " + distance + "\n  end\n");
    const Domain<dim> domain(*scene, MPI_COMM_WORLD, 0, ".");
    domain.serial_triangulation();
    const auto          start = Clock::now();
    const CRKBasis<dim> basis(*scene, domain);
    const double        t     = seconds_since(start);
    const double        bytes = basis.memory_consumption();
    std::printf("| %dd | %s | %u | %.1f | %.0f | %.3f | %.0f |\n",
                dim, distance.c_str(), static_cast<unsigned int>(basis.n_dofs()), bytes / 1048576,
                bytes / basis.n_dofs(), t, resident_megabytes());
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  neighbour_search<2>({5, 6, 7, 8, 9});
  neighbour_search<3>({3, 4, 5});

  std::printf("\nShape functions with gradients (cubic spline, spherical, regular particles):\n\n");
  std::printf("| dim | basis | neighbours a point | points per second | shape functions per second |\n|---|---|---|---|---|\n");
  evaluation_rate<2>(1, 6);
  evaluation_rate<2>(2, 6);
  evaluation_rate<3>(1, 4);
  evaluation_rate<3>(2, 4);

  std::printf("\nMemory of a CRK basis (particles, candidate lists, distances):\n\n");
  std::printf("| dim | kernel distance | particles | MB held | bytes per particle | build (s) | process resident MB |\n|---|---|---|---|---|---|---|\n");
  memory_per_particle<2>(8, "euclidean");
  memory_per_particle<2>(8, "graph");
  memory_per_particle<3>(4, "euclidean");
  return 0;
}
