// In-domain (graph) distances of rk::GraphDistance:
//  - on a convex mesh they are at least the Euclidean distance and exceed it
//    by no more than the documented edge-path overestimate (square grid with
//    cell diagonals: 1/cos(22.5 deg) = 1.0824);
//  - on the square with a slit, no path crosses the slit: from a particle on
//    one side to a vertex on the other the distance is at least the geodesic
//    one, around the crack tip.
// Exits with status 1 if a bound is violated.

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <ember/base/scene.h>
#include <ember/geometry/domain.h>
#include <ember/rk/domain_distance.h>
#include <ember/rk/particle_cloud.h>
#include <ember/simulation.h>
#include <ember/simulation/parameters.h>

#include <cmath>
#include <cstdio>
#include <fstream>

using namespace ember;

namespace
{
  std::unique_ptr<Domain<2>>
  make_domain(dealii::ParameterHandler &prm, const std::string &generator, const std::string &arguments)
  {
    {
      std::ofstream f("scene.prm");
      f << "set Dimension = 2\nsubsection Geometry\n  set Generator = " << generator
        << "\n  set Generator arguments = " << arguments << "\n  set Global refinement = 4\nend\n";
    }
    static std::unique_ptr<Scene> scene;
    scene = std::make_unique<Scene>(prm, "scene.prm", std::vector<std::pair<std::string, std::string>>{});
    return std::make_unique<Domain<2>>(*scene, MPI_COMM_WORLD, 0, ".");
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  bool                                     ok = true;

  {
    dealii::ParameterHandler prm;
    declare_all_parameters(prm);
    const auto                  domain = make_domain(prm, "hyper_cube", "0 : 1 : false");
    const rk::ParticleCloud<2>  cloud(*domain, 1, 0.0, 1, 3.0, true);
    const rk::GraphDistance<2>  graph(domain->serial_triangulation(), cloud);
    const auto &                vertices = domain->serial_triangulation().get_vertices();
    double                      lowest = 10, highest = 0;
    for (unsigned int v = 0; v < vertices.size(); ++v)
      for (const auto &[I, d] : graph.at_vertex(v))
        {
          const double euclidean = vertices[v].distance(cloud.position(I));
          if (euclidean > 1e-12)
            {
              lowest  = std::min(lowest, d / euclidean);
              highest = std::max(highest, d / euclidean);
            }
        }
    const bool bounded = lowest >= 1 - 1e-12 && highest <= 1.0824 + 1e-4;
    ok                 = ok && bounded;
    std::printf("unit square, %u particles: graph / euclidean distance in [%.4f, %.4f] (bound [1, 1.0824]): %s\n",
                cloud.size(), lowest, highest, bounded ? "ok" : "FAILED");
  }

  {
    dealii::ParameterHandler prm;
    declare_all_parameters(prm);
    const auto                 domain = make_domain(prm, "hyper_cube_slit", "-1 : 1 : false");
    const rk::ParticleCloud<2> cloud(*domain, 1, 0.0, 1, 3.0, true);
    const rk::GraphDistance<2> graph(domain->serial_triangulation(), cloud);
    const auto &               vertices = domain->serial_triangulation().get_vertices();
    // The slit runs from (0,-1) to the tip (0,0). Particles strictly left of
    // it (x < 0, y < 0) reach vertices strictly right of it only around the tip.
    const dealii::Point<2> tip(0, 0);
    double                 worst = 10;
    unsigned int           pairs = 0;
    for (unsigned int v = 0; v < vertices.size(); ++v)
      if (vertices[v][0] > 1e-12 && vertices[v][1] < -1e-12)
        for (const auto &[I, d] : graph.at_vertex(v))
          if (cloud.position(I)[0] < -1e-12 && cloud.position(I)[1] < -1e-12)
            {
              const double geodesic = cloud.position(I).distance(tip) + tip.distance(vertices[v]);
              worst                 = std::min(worst, d / geodesic);
              ++pairs;
            }
    const bool around = worst >= 1 - 1e-12;
    ok                = ok && around;
    std::printf("square with slit: %u cross-slit (particle, vertex) pairs within reach, "
                "all at least the geodesic distance around the tip: %s\n",
                pairs, around ? "ok" : "FAILED");
  }
  std::printf("%s\n", ok ? "all checks passed" : "SOME CHECKS FAILED");
  return ok ? 0 : 1;
}
