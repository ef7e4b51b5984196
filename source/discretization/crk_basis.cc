#include <deal.II/base/mpi.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/grid_tools_cache.h>
#include <deal.II/lac/la_parallel_vector.h>

#include <ember/base/input_error.h>
#include <ember/base/scene.h>
#include <ember/discretization/crk_basis.h>
#include <ember/discretization/kernel_cuts.h>
#include <ember/geometry/domain.h>
#include <ember/io/particle_output.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <numeric>
#include <sstream>

namespace ember
{
  template <int dim>
  void
  CRKBasis<dim>::declare_parameters(dealii::ParameterHandler &prm)
  {
    using namespace dealii::Patterns;
    prm.enter_subsection("CRK");
    prm.declare_entry("Basis degree",
                      "1",
                      Integer(1, 2),
                      "Degree of the complete monomial basis the kernels reproduce: 1 linear, 2 quadratic.");
    prm.declare_entry("Kernel", "cubic spline", Selection("cubic spline|quintic spline"), "Window function.");
    prm.declare_entry("Support shape",
                      "spherical",
                      Selection("spherical|tensor product"),
                      "spherical: phi(r / a); tensor product: prod_d phi(|x_d - x_Id| / a) (euclidean only).");
    prm.declare_entry("Normalized support size",
                      "0",
                      Double(0),
                      "c in a_I = c h_I; 0 picks 2 for the linear and 3 for the quadratic basis.");
    prm.declare_entry("Kernel distance",
                      "euclidean",
                      Selection("euclidean|graph|visibility"),
                      "How windows measure distance: euclidean |x - x_I|; graph: shortest paths "
                      "through the mesh (supports never cross cracks, slits or holes); visibility: "
                      "windows cut where the segment to the particle leaves the domain.");
    prm.declare_entry("Integration",
                      "gauss",
                      Selection("gauss|vci|scni|snni"),
                      "gauss: plain cell quadrature; vci: variationally consistent integration "
                      "(corrected test gradients pass the patch test of the basis degree). Nodal "
                      "integration, one point a particle, for explicit mechanics (heat and chemistry "
                      "keep the cell quadrature and exchange heat with it cell by cell; "
                      "doc/mechanics.md): scni, each particle's gradient the mean over its nodal domain "
                      "(the mesh's quadrants at its vertex; particles at the vertices); snni, "
                      "the gradient at the particle with a consistency correction of the test "
                      "functions (any cloud, jittered too; not energy-conserving).");
    prm.declare_entry("Nodal stabilization",
                      "natural",
                      Selection("natural|none"),
                      "With nodal integration (scni, snni): natural adds the strain-gradient energy of each "
                      "particle's nodal domain (Hillman and Chen 2016), which holds the zero-energy "
                      "modes one point a particle leaves; none leaves them free (a demonstration).");
    prm.declare_entry("Nodal domain points",
                      "2",
                      Integer(1, 6),
                      "With scni: Gauss points in each direction on each piece of a nodal domain's "
                      "boundary (a half face of a cell) and inside each quadrant. The boundary faces' "
                      "terms use the same points, so the discrete divergence identity holds with any number. "
                      "On the copper Taylor bar 2 gives the final length of 3 to 5e-6 and 1 to 1.3e-3; "
                      "in 3d the boundary terms cost in proportion to the square of the number, but 1 no "
                      "longer integrates the faces of distorted hexahedra exactly (the 3d patch test on a "
                      "distorted mesh: 4.1e-6 instead of 1e-14).");
    prm.declare_entry("Particle degree",
                      "1",
                      Integer(1, 4),
                      "Particles sit at the support points of FE_Q of this degree (1: mesh vertices).");
    prm.declare_entry("Jitter",
                      "0",
                      Double(0, 0.45),
                      "Move interior particles randomly by up to this fraction of their spacing, "
                      "in each direction (with Euclidean windows a hash of the seed and the "
                      "particle's site, the same on any number of ranks; with conforming windows "
                      "a random sequence over the serial mesh's numbering).");
    prm.declare_entry("Jitter seed", "1", Integer(0), "Seed of the jitter's random numbers.");
    prm.leave_subsection();
  }

  namespace
  {
    /**
     * Gauss on a face with as many points a direction as the cell rule
     * (@p n_cell_points), or for scni @p n_nodal_domain Gauss points on each
     * half of the face in each direction: the points where a nodal domain's
     * boundary meets the domain's, so that the boundary terms and the
     * smoothed gradients integrate the same sums and the patch test holds to
     * round-off.
     */
    template <int dim>
    dealii::Quadrature<dim - 1>
    face_rule(const unsigned int n_cell_points, const bool halves, const unsigned int n_nodal_domain)
    {
      const unsigned int n = n_cell_points > 0 ?
                               static_cast<unsigned int>(std::round(std::pow(n_cell_points, 1.0 / dim))) :
                               1;
      if (halves)
        return dealii::QIterated<dim - 1>(dealii::QGauss<1>(n_nodal_domain), 2);
      return dealii::QGauss<dim - 1>(n);
    }
  } // namespace

  template <int dim>
  CRKBasis<dim>::CRKBasis(const Scene &scene, const Domain<dim> &domain)
    : domain(domain)
    , distance_type(scene.get("Discretization/CRK/Kernel distance"))
    , vci(scene.get("Discretization/CRK/Integration") == "vci")
    , nodal(scene.get("Discretization/CRK/Integration") == "scni" ||
            scene.get("Discretization/CRK/Integration") == "snni")
    , mapping(scene.get_integer("Discretization/CRK/Basis degree"))
    , q1(1)
    , quadrature(scene.get_integer("Discretization/Quadrature points") > 0 ?
                   scene.get_integer("Discretization/Quadrature points") :
                   scene.get_integer("Discretization/CRK/Basis degree") + 2)
    , nodal_domain_points(scene.get_integer("Discretization/CRK/Nodal domain points"))
    , face_quadrature(face_rule<dim>(quadrature.size(),
                                     scene.get("Discretization/CRK/Integration") == "scni",
                                     nodal_domain_points))
    , cell_values(mapping,
                  q1,
                  quadrature,
                  dealii::update_values | dealii::update_gradients | dealii::update_quadrature_points |
                    dealii::update_JxW_values)
    , face_values(mapping,
                  q1,
                  face_quadrature,
                  dealii::update_values | dealii::update_gradients | dealii::update_quadrature_points |
                    dealii::update_JxW_values | dealii::update_normal_vectors)
    , other_values(mapping, q1)
    , output_dofs(domain.triangulation())
  {
    // Curved cells take their support points from the manifolds: once per cell.
    mapping.initialize(dealii::MappingQ<dim>(scene.get_integer("Discretization/CRK/Basis degree")),
                       domain.triangulation());
    const unsigned int order   = scene.get_integer("Discretization/CRK/Basis degree");
    const auto         support = scene.get("Discretization/CRK/Support shape") == "spherical" ?
                                   rk::ReproducingKernel<dim>::Support::spherical :
                                   rk::ReproducingKernel<dim>::Support::tensor_product;
    if (support == rk::ReproducingKernel<dim>::Support::tensor_product && distance_type != "euclidean")
      scene.fail("Discretization/CRK/Support shape",
                 "tensor product supports need Kernel distance = euclidean");
    normalized_support = scene.get_double("Discretization/CRK/Normalized support size");
    if (normalized_support == 0)
      normalized_support = order == 1 ? 2.0 : 3.0;
    kernel = std::make_unique<rk::ReproducingKernel<dim>>(
      order, rk::Kernel(rk::Kernel::from_name(scene.get("Discretization/CRK/Kernel"))), support);

    cloud = std::make_unique<rk::ParticleCloud<dim>>(domain,
                                                     scene.get_integer("Discretization/CRK/Particle degree"),
                                                     scene.get_double("Discretization/CRK/Jitter"),
                                                     scene.get_integer("Discretization/CRK/Jitter seed"),
                                                     normalized_support,
                                                     distance_type != "euclidean");
    count_coincident_pairs();
    build_distances();
    find_candidates(support == rk::ReproducingKernel<dim>::Support::tensor_product);
    output_dofs.distribute_dofs(q1);
    if (vci)
      compute_vci_corrections();
  }

  template <int dim>
  void
  CRKBasis<dim>::count_coincident_pairs()
  {
    // Particles on the two faces of a crack share a site. Euclidean windows
    // cannot tell them apart: their shape functions are identical and the
    // matrix singular (CG still finds u^h; a direct solver does not).
    // Each rank counts the pairs whose first particle (by id) it owns.
    std::vector<unsigned int> order(cloud->n_local());
    std::iota(order.begin(), order.end(), 0);
    const auto site = [&](const unsigned int k) -> const dealii::Point<dim> & {
      return cloud->position(cloud->global_id(k));
    };
    std::sort(order.begin(), order.end(), [&](const unsigned int a, const unsigned int b) {
      return std::lexicographical_compare(&site(a)[0], &site(a)[0] + dim, &site(b)[0], &site(b)[0] + dim);
    });
    unsigned int pairs = 0;
    for (unsigned int k = 1; k < order.size(); ++k)
      {
        const unsigned int I = cloud->global_id(order[k - 1]), J = cloud->global_id(order[k]);
        if (site(order[k]).distance(site(order[k - 1])) < 1e-10 * cloud->spacing(J) &&
            cloud->locally_owned().is_element(std::min(I, J)))
          ++pairs;
      }
    n_coincident_pairs = dealii::Utilities::MPI::sum(pairs, domain.communicator());
  }

  template <int dim>
  void
  CRKBasis<dim>::build_distances()
  {
    // Euclidean windows need no in-domain distances, and no serial mesh.
    if (distance_type == "euclidean")
      return;
    const auto &serial = domain.serial_triangulation();
    if (distance_type == "graph")
      graph = std::make_unique<rk::GraphDistance<dim>>(serial, *cloud);
    if (distance_type != "visibility")
      return;
    visibility = std::make_unique<rk::Visibility<dim>>(serial);
    // Each particle looks from just inside its own cells, so that a particle
    // on a crack face sees only its side.
    sight_origins.resize(cloud->size());
    for (unsigned int I = 0; I < cloud->size(); ++I)
      {
        dealii::Point<dim> centre;
        for (const auto &[v, d] : cloud->path_sources(I))
          centre += serial.get_vertices()[v] / double(cloud->path_sources(I).size());
        sight_origins[I] = cloud->position(I) + 1e-6 * (centre - cloud->position(I));
      }
  }

  template <int dim>
  void
  CRKBasis<dim>::find_candidates(const bool tensor_product)
  {
    const auto &tria = domain.triangulation();
    candidates.resize(tria.n_active_cells());
    serial_vertices.resize(tria.n_active_cells());
    blocking_faces.resize(tria.n_active_cells());
    owned = cloud->locally_owned();
    relevant.set_size(cloud->size());
    relevant.add_indices(owned);
    // Collected, then added at once: IndexSet::add_index in the middle of
    // the set moves its tail, quadratic in the number of particles.
    std::vector<dealii::types::global_dof_index> reached;
    for (const auto &cell : tria.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          const unsigned int c = cell->active_cell_index();
          if (graph)
            {
              const auto twin = domain.serial_twin(cell);
              for (const unsigned int v : cell->vertex_indices())
                serial_vertices[c].push_back(twin->vertex_index(v));
            }

          // Curved cells may bulge past their vertices' box: grow it a little.
          auto corners = cell->bounding_box().get_boundary_points();
          for (unsigned int d = 0; d < dim; ++d)
            {
              corners.first[d] -= 0.1 * cell->diameter();
              corners.second[d] += 0.1 * cell->diameter();
            }
          if (graph)
            {
              // Particles whose in-domain distance to a vertex is below a_I.
              for (const unsigned int v : serial_vertices[c])
                for (const auto &[I, d] : graph->at_vertex(v))
                  if (d < cloud->support(I))
                    candidates[c].push_back(I);
              std::sort(candidates[c].begin(), candidates[c].end());
              candidates[c].erase(std::unique(candidates[c].begin(), candidates[c].end()), candidates[c].end());
            }
          else
            candidates[c] = cloud->particles_near(dealii::BoundingBox<dim>(corners), tensor_product);
          if (visibility)
            blocking_faces[c] = visibility->faces_near(corners.first, corners.second, cloud->max_support());
          reached.insert(reached.end(), candidates[c].begin(), candidates[c].end());
        }
    std::sort(reached.begin(), reached.end());
    reached.erase(std::unique(reached.begin(), reached.end()), reached.end());
    relevant.add_indices(reached.begin(), reached.end());
    relevant.compress();
  }

  template <int dim>
  std::vector<double>
  CRKBasis<dim>::vertex_distances(const cell_iterator &cell) const
  {
    // In-domain distances of the cell's vertices to its candidates (graph
    // distances; a particle the graph does not reach is far away).
    const unsigned int  c    = cell->active_cell_index();
    const auto &        cand = candidates[c];
    const unsigned int  n    = cand.size();
    std::vector<double> distance(cell->n_vertices() * n);
    for (unsigned int v = 0; v < cell->n_vertices(); ++v)
      {
        const auto &reach = graph->at_vertex(serial_vertices[c][v]);
        for (unsigned int i = 0; i < n; ++i)
          {
            const auto it = std::lower_bound(reach.begin(), reach.end(), std::make_pair(cand[i], 0.0));
            distance[v * n + i] = (it != reach.end() && it->first == cand[i]) ? it->second : 10 * cloud->support(cand[i]);
          }
      }
    return distance;
  }

  template <int dim>
  void
  CRKBasis<dim>::find_neighbors(const cell_iterator &              cell,
                                const dealii::FEValuesBase<dim> &  values,
                                const unsigned int                 q,
                                const std::vector<double> &        vertex_distance,
                                std::vector<rk::Neighbor<dim>> &   neighbors,
                                const KernelCuts<dim> *            cuts) const
  {
    const unsigned int        c    = cell->active_cell_index();
    const auto &              cand = candidates[c];
    const unsigned int        n    = cand.size();
    const dealii::Point<dim> &x    = values.quadrature_point(q);
    neighbors.resize(n);
    for (unsigned int i = 0; i < n; ++i)
      {
        auto &nb   = neighbors[i];
        nb.offset  = x - cloud->position(cand[i]);
        nb.support = cloud->support(cand[i]);
        if (graph)
          {
            // The vertices' distances interpolated by the cell's Q1 functions.
            nb.distance          = 0;
            nb.distance_gradient = dealii::Tensor<1, dim>();
            for (unsigned int v = 0; v < cell->n_vertices(); ++v)
              {
                nb.distance += values.shape_value(v, q) * vertex_distance[v * n + i];
                nb.distance_gradient += values.shape_grad(v, q) * vertex_distance[v * n + i];
              }
          }
        else
          {
            nb.distance          = nb.offset.norm();
            nb.distance_gradient = nb.distance > 0 ? nb.offset / nb.distance : dealii::Tensor<1, dim>();
            if (visibility && visibility->blocked(sight_origins[cand[i]], x, blocking_faces[c]))
              nb.distance = 2 * nb.support; // the window is cut here
          }
        // A failed particle reaches no point (not even along a concave
        // boundary, past its own hole), and no window reaches past a failed
        // particle's nodal domain. Only a window that reaches x can be cut
        // (cut kernels need spherical supports): the segment tests, most of a
        // 3d rebuild's cost, are left out for the two thirds of a cell's
        // candidates that lie beyond their support from x.
        if (cuts != nullptr && nb.distance < nb.support &&
            (cuts->contains(cand[i]) || cuts->blocks(cloud->position(cand[i]), x)))
          nb.distance = 2 * nb.support;
      }
  }

  template <int dim>
  void
  CRKBasis<dim>::check_moment_matrix(const double rcond, const dealii::Point<dim> &x) const
  {
    if (rcond >= 1e-12)
      return;
    std::ostringstream where;
    where << "CRK: the moment matrix is " << (rcond == 0 ? "singular" : "ill-conditioned") << " (reciprocal condition "
          << rcond << ") at x = (" << x
          << "): too few particles cover this point; raise Discretization/CRK/Normalized support size (now "
          << normalized_support << ")";
    throw UncoveredPoint(where.str());
  }

  template <int dim>
  void
  CRKBasis<dim>::add_window_terms(const cell_iterator &                  cell,
                                  const unsigned int                     q,
                                  const std::vector<rk::Neighbor<dim>> & neighbors,
                                  const std::vector<dealii::Tensor<1, dim>> &grad_psi,
                                  ShapeData<dim> &                       data,
                                  dealii::Table<2, double> *             windows) const
  {
    // The windows at the point, and the VCI-corrected test gradients
    // grad Psi_I + sum_k eta_Ik q_k phi_I once the corrections are known.
    const bool  correct = vci && !eta.empty();
    const auto &cand    = candidates[cell->active_cell_index()];
    for (unsigned int i = 0; i < cand.size(); ++i)
      {
        double                 phi;
        dealii::Tensor<1, dim> grad_phi;
        kernel->window(neighbors[i], phi, grad_phi);
        if (windows != nullptr)
          (*windows)(i, q) = phi;
        if (!correct)
          continue;
        auto        g = grad_psi[i];
        const auto &e = eta[cloud->local_index(cand[i])];
        const auto  z = neighbors[i].offset / neighbors[i].support;
        for (unsigned int k = 0; k < n_vci_monomials; ++k)
          {
            const double qk = k == 0 ? 1.0 : z[k - 1];
            for (unsigned int j = 0; j < dim; ++j)
              g[j] += e[k * dim + j] * qk * phi;
          }
        data.corrected_test_gradients(i, q) = g;
      }
  }

  template <int dim>
  void
  CRKBasis<dim>::evaluate(const cell_iterator &            cell,
                          const dealii::FEValuesBase<dim> &values,
                          ShapeData<dim> &                 data,
                          dealii::Table<2, double> *       windows,
                          const KernelCuts<dim> *          cuts) const
  {
    const auto &       cand = candidates[cell->active_cell_index()];
    const unsigned int n    = cand.size();
    const unsigned int nq   = values.n_quadrature_points;
    data.resize(n, nq);
    for (unsigned int i = 0; i < n; ++i)
      data.dof_indices[i] = cand[i];
    data.length_scale = 0;
    for (const unsigned int I : cand)
      data.length_scale = std::max(data.length_scale, cloud->support(I));
    if (n == 0)
      {
        std::ostringstream where;
        where << "CRK: no particle reaches the cell centred at (" << cell->center()
              << "); raise Discretization/CRK/Normalized support size (now " << normalized_support << ")";
        throw RunError(where.str());
      }

    const std::vector<double>           vertex_distance = graph ? vertex_distances(cell) : std::vector<double>();
    std::vector<rk::Neighbor<dim>>      neighbors;
    std::vector<double>                 psi;
    std::vector<dealii::Tensor<1, dim>> grad_psi;
    const bool                          correct = vci && !eta.empty();
    if (correct)
      data.corrected_test_gradients.reinit(n, nq);
    if (windows != nullptr)
      windows->reinit(n, nq);
    for (unsigned int q = 0; q < nq; ++q)
      {
        const dealii::Point<dim> x = values.quadrature_point(q);
        data.points[q]             = x;
        data.mesh_JxW[q]           = values.JxW(q);
        data.JxW[q]                = values.JxW(q) * domain.measure_weight(x);
        find_neighbors(cell, values, q, vertex_distance, neighbors, cuts);
        check_moment_matrix(kernel->evaluate(neighbors, psi, grad_psi), x);
        for (unsigned int i = 0; i < n; ++i)
          {
            data.values(i, q)    = psi[i];
            data.gradients(i, q) = grad_psi[i];
          }
        if (correct || windows != nullptr)
          add_window_terms(cell, q, neighbors, grad_psi, data, windows);
      }
  }

  namespace
  {
    /**
     * eta of every particle in @p relevant, by its place in the cloud, from
     * the summed blocks of @p sums (m * m entries of A, then m * dim of R, a
     * particle): eta_I = A_I^-1 R_I.
     */
    template <int dim>
    std::vector<std::vector<double>>
    vci_coefficients(const dealii::LinearAlgebra::distributed::Vector<double> &sums,
                     const dealii::IndexSet &                                  relevant,
                     const rk::ParticleCloud<dim> &                            cloud,
                     const unsigned int                                        m)
    {
      const unsigned int               block = m * m + m * dim;
      std::vector<std::vector<double>> eta(cloud.n_local(), std::vector<double>(m * dim, 0.0));
      dealii::FullMatrix<double>       a(m, m), inverse(m, m);
      for (const auto I : relevant)
        {
          const auto first = static_cast<dealii::types::global_dof_index>(I) * block;
          if (sums(first) == 0)
            continue; // no quadrature point of any cell sees this particle
          for (unsigned int l = 0; l < m; ++l)
            for (unsigned int k = 0; k < m; ++k)
              a(l, k) = sums(first + l * m + k);
          inverse.invert(a);
          auto &e = eta[cloud.local_index(I)];
          for (unsigned int k = 0; k < m; ++k)
            for (unsigned int j = 0; j < dim; ++j)
              {
                double v = 0;
                for (unsigned int l = 0; l < m; ++l)
                  v += inverse(k, l) * sums(first + m * m + l * dim + j);
                e[k * dim + j] = v;
              }
        }
      return eta;
    }
  } // namespace

  template <int dim>
  void
  CRKBasis<dim>::compute_vci_corrections()
  {
    // For each particle I and test monomial p_l in {1} (linear) or {1, z}
    // (quadratic), z = (x - x_I) / a_I, the corrected gradient
    //   grad Psi_I + sum_k eta_Ik q_k phi_I
    // must satisfy, with this very quadrature,
    //   int (grad~ Psi_I) p_l + int Psi_I grad p_l = int_boundary Psi_I p_l n,
    // with the body's measure (2 pi r dA on a body of revolution, where the
    // radial identity gains int Psi_I p_l 2 pi dA: see below). The face
    // weights 2 pi r drop the axis out of the boundary term by themselves.
    const unsigned int m            = kernel->order() == 1 ? 1 : 1 + dim;
    const bool         axisymmetric = domain.axisymmetric();
    n_vci_monomials                 = m;
    // The sums of each particle over the quadrature points of every rank:
    // a block of m * m (A) and m * dim (R) entries a particle, each rank
    // adding into the blocks of the particles its cells reach, the owners
    // summing them, and every rank reading back those it keeps.
    const unsigned int block = m * m + m * dim;
    const auto         N     = static_cast<dealii::types::global_dof_index>(cloud->size());
    dealii::IndexSet   owned_entries(N * block), relevant_entries(N * block);
    for (const auto I : owned)
      owned_entries.add_range(I * block, (I + 1) * block);
    for (const auto I : relevant)
      relevant_entries.add_range(I * block, (I + 1) * block);
    owned_entries.compress();
    relevant_entries.compress();
    dealii::LinearAlgebra::distributed::Vector<double> sums(owned_entries, relevant_entries, domain.communicator());
    const auto A = [&](const unsigned int I, const unsigned int l, const unsigned int k) -> double & {
      return sums(static_cast<dealii::types::global_dof_index>(I) * block + l * m + k);
    };
    const auto R = [&](const unsigned int I, const unsigned int l, const unsigned int j) -> double & {
      return sums(static_cast<dealii::types::global_dof_index>(I) * block + m * m + l * dim + j);
    };
    ShapeData<dim>            data;
    std::vector<double>       q(m);
    dealii::Table<2, double>  windows;
    for (const auto &cell : domain.triangulation().active_cell_iterators())
      if (cell->is_locally_owned())
        {
          cell_values.reinit(cell);
          evaluate(cell, cell_values, data, &windows);
          for (unsigned int p = 0; p < data.n_points(); ++p)
            for (unsigned int i = 0; i < data.n_dofs(); ++i)
              {
                const unsigned int I      = data.dof_indices[i];
                const double       a      = cloud->support(I);
                const auto         offset = data.points[p] - cloud->position(I);
                const double       phi    = windows(i, p); // as evaluated, any distance
                for (unsigned int k = 0; k < m; ++k)
                  q[k] = k == 0 ? 1.0 : offset[k - 1] / a;
                const double w = data.JxW[p];
                // On a body of revolution the identity is that of Psi p r:
                // d(Psi p r)/dr = (dPsi/dr p + Psi dp/dr) r + Psi p, so the
                // radial row gains int Psi p dA = int Psi p (w / 2 pi r) 2 pi.
                const double hoop = axisymmetric ? w / data.points[p][0] : 0.0;
                for (unsigned int l = 0; l < m; ++l)
                  {
                    for (unsigned int k = 0; k < m; ++k)
                      A(I, l, k) += q[k] * q[l] * phi * w;
                    for (unsigned int j = 0; j < dim; ++j)
                      {
                        const double dp = (l == 0 || l - 1 != j) ? 0.0 : 1.0 / a;
                        R(I, l, j) -= (data.gradients(i, p)[j] * q[l] + data.values(i, p) * dp) * w;
                      }
                    R(I, l, 0) -= data.values(i, p) * q[l] * hoop;
                  }
              }
          for (const unsigned int f : cell->face_indices())
            if (cell->face(f)->at_boundary())
              {
                reinit_face(cell, f, data);
                for (unsigned int p = 0; p < data.n_points(); ++p)
                  for (unsigned int i = 0; i < data.n_dofs(); ++i)
                    {
                      const unsigned int I = data.dof_indices[i];
                      const auto         z = (data.points[p] - cloud->position(I)) / cloud->support(I);
                      for (unsigned int l = 0; l < m; ++l)
                        {
                          const double ql = l == 0 ? 1.0 : z[l - 1];
                          for (unsigned int j = 0; j < dim; ++j)
                            R(I, l, j) += data.values(i, p) * ql * data.normals[p][j] * data.JxW[p];
                        }
                    }
              }
        }
    sums.compress(dealii::VectorOperation::add);
    sums.update_ghost_values();

    eta = vci_coefficients(sums, relevant, *cloud, m);
  }

  template <int dim>
  std::string
  CRKBasis<dim>::method() const
  {
    return "crk";
  }

  template <int dim>
  std::string
  CRKBasis<dim>::description() const
  {
    std::ostringstream s;
    s << "CRK " << (kernel->order() == 1 ? "linear" : "quadratic") << ", " << cloud->size()
      << " particles, a = " << normalized_support << " h, " << distance_type << " distance, "
      << (nodal ? "nodal integration (mass and faces: Gauss " : vci ? "VCI " : "Gauss ") << quadrature.size()
      << " points a cell" << (nodal ? ")" : "");
    if (n_coincident_pairs > 0 && distance_type == "euclidean")
      s << " (warning: " << n_coincident_pairs
        << " pairs of coincident particles on crack faces have identical Euclidean windows; the "
           "matrix is singular and u^h smears across the crack: use Kernel distance = graph)";
    return s.str();
  }

  template <int dim>
  dealii::types::global_dof_index
  CRKBasis<dim>::n_dofs() const
  {
    return cloud->size();
  }

  template <int dim>
  const dealii::IndexSet &
  CRKBasis<dim>::locally_owned_dofs() const
  {
    return owned;
  }

  template <int dim>
  const dealii::IndexSet &
  CRKBasis<dim>::locally_relevant_dofs() const
  {
    return relevant;
  }

  template <int dim>
  void
  CRKBasis<dim>::reinit(const cell_iterator &cell, ShapeData<dim> &data) const
  {
    cell_values.reinit(cell);
    evaluate(cell, cell_values, data);
    data.normals.clear();
  }

  template <int dim>
  void
  CRKBasis<dim>::reinit(const cell_iterator &            cell,
                        const dealii::Quadrature<dim> &points,
                        ShapeData<dim> &                data) const
  {
    reinit(cell, points, data, nullptr);
  }

  template <int dim>
  void
  CRKBasis<dim>::reinit(const cell_iterator &            cell,
                        const dealii::Quadrature<dim> &points,
                        ShapeData<dim> &                data,
                        const KernelCuts<dim> *         cuts) const
  {
    auto &values = other_values.get(points);
    values.reinit(cell);
    evaluate(cell, values, data, nullptr, cuts);
    data.normals.clear();
  }

  template <int dim>
  void
  CRKBasis<dim>::reinit_face(const cell_iterator &cell, const unsigned int face_no, ShapeData<dim> &data) const
  {
    face_values.reinit(cell, face_no);
    evaluate(cell, face_values, data);
    data.normals.resize(face_values.n_quadrature_points);
    for (unsigned int q = 0; q < face_values.n_quadrature_points; ++q)
      data.normals[q] = face_values.normal_vector(q);
    // Nitsche's boundary terms use the plain gradients.
    data.corrected_test_gradients.reinit(0, 0);
  }

  template <int dim>
  bool
  CRKBasis<dim>::integrates_at_particles() const
  {
    return nodal;
  }

  template <int dim>
  bool
  CRKBasis<dim>::interpolates() const
  {
    return false;
  }

  template <int dim>
  bool
  CRKBasis<dim>::corrects_test_gradients() const
  {
    return vci;
  }

  template <int dim>
  void
  CRKBasis<dim>::make_constraints(const std::set<dealii::types::boundary_id> &,
                                  const dealii::Function<dim> &,
                                  dealii::AffineConstraints<double> &constraints) const
  {
    constraints.clear();
    constraints.reinit(relevant);
    constraints.close();
  }

  template <int dim>
  void
  CRKBasis<dim>::interpolate(const dealii::Function<dim> &       f,
                             dealii::PETScWrappers::MPI::Vector &coefficients) const
  {
    // Coefficients from the particles' values: the reconstruction reproduces
    // f exactly where f is a polynomial of the basis degree, and approximates
    // it to that order elsewhere.
    for (const auto I : owned)
      coefficients(I) = f.value(cloud->position(I));
    coefficients.compress(dealii::VectorOperation::insert);
  }

  template <int dim>
  void
  CRKBasis<dim>::add_to_output(dealii::DataOut<dim> &                    data_out,
                               const dealii::PETScWrappers::MPI::Vector &coefficients,
                               const std::string &                       name) const
  {
    // u^h at the mesh vertices, as a Q1 field for the usual mesh output.
    const MPI_Comm                     comm = domain.communicator();
    dealii::IndexSet                   relevant_output;
    dealii::DoFTools::extract_locally_relevant_dofs(output_dofs, relevant_output);
    dealii::PETScWrappers::MPI::Vector owned_values(output_dofs.locally_owned_dofs(), comm);
    const dealii::Quadrature<dim>      at_vertices(q1.get_unit_support_points());
    ShapeData<dim>                     data;
    std::vector<dealii::types::global_dof_index> indices(q1.n_dofs_per_cell());
    for (const auto &cell : output_dofs.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          reinit(cell, at_vertices, data);
          cell->get_dof_indices(indices);
          for (unsigned int v = 0; v < indices.size(); ++v)
            if (output_dofs.locally_owned_dofs().is_element(indices[v]))
              {
                double u = 0;
                for (unsigned int i = 0; i < data.n_dofs(); ++i)
                  u += coefficients(data.dof_indices[i]) * data.values(i, v);
                owned_values(indices[v]) = u;
              }
        }
    owned_values.compress(dealii::VectorOperation::insert);
    output_values.reinit(output_dofs.locally_owned_dofs(), relevant_output, comm);
    output_values = owned_values;
    data_out.add_data_vector(output_dofs, output_values, name);
  }

  template <int dim>
  void
  CRKBasis<dim>::add_particles(ParticleOutput<dim> &out, const NamedCoefficients &fields) const
  {
    // u^h at each owned particle, evaluated in an owned cell containing it
    // (NaN where none does: a particle outside this rank's cells).
    const unsigned int            rank = dealii::Utilities::MPI::this_mpi_process(domain.communicator());
    dealii::GridTools::Cache<dim> cache(domain.triangulation(), mapping);
    std::vector<dealii::Point<dim>> positions;
    std::vector<std::vector<double>> reconstructed(fields.size()), coefficient(fields.size());
    std::vector<double>              volume, support, id;
    ShapeData<dim>                   data;
    typename dealii::Triangulation<dim>::active_cell_iterator hint;
    for (const auto I : owned)
      {
        const bool found = shapes_at_particle(cache, I, hint, data);
        for (unsigned int f = 0; f < fields.size(); ++f)
          {
            double value = std::numeric_limits<double>::quiet_NaN();
            if (found)
              {
                value = 0;
                for (unsigned int i = 0; i < data.n_dofs(); ++i)
                  value += (*fields[f].second)(data.dof_indices[i]) * data.values(i, 0);
              }
            reconstructed[f].push_back(value);
            coefficient[f].push_back((*fields[f].second)(I));
          }
        positions.push_back(cloud->position(I));
        volume.push_back(cloud->volume(I));
        support.push_back(cloud->support(I));
        id.push_back(I);
      }
    out.set_positions(positions);
    for (unsigned int f = 0; f < fields.size(); ++f)
      {
        out.add_field(fields[f].first, reconstructed[f]);
        out.add_field(fields[f].first + "_coefficient", coefficient[f]);
      }
    out.add_field("volume", volume);
    out.add_field("support", support);
    out.add_field("id", id);
    out.add_field("rank", std::vector<double>(positions.size(), rank));
  }

  template <int dim>
  bool
  CRKBasis<dim>::shapes_at_particle(const dealii::GridTools::Cache<dim> &                        cache,
                                    const unsigned int                                           I,
                                    typename dealii::Triangulation<dim>::active_cell_iterator &hint,
                                    ShapeData<dim> &                                             data) const
  {
    const auto first = dealii::GridTools::find_active_cell_around_point(cache, cloud->position(I), hint);
    if (first.first.state() != dealii::IteratorState::valid)
      return false;
    for (const auto &candidate : dealii::GridTools::find_all_active_cells_around_point(
           mapping, domain.triangulation(), cloud->position(I), 1e-10, first))
      if (candidate.first->is_locally_owned())
        {
          hint = candidate.first;
          const std::vector<dealii::Point<dim>> unit_point(1, candidate.second);
          reinit(candidate.first, dealii::Quadrature<dim>(unit_point, std::vector<double>(1, 1.0)), data);
          return true;
        }
    return false;
  }

  template <int dim>
  const dealii::Quadrature<dim> &
  CRKBasis<dim>::cell_quadrature() const
  {
    return quadrature;
  }

  template <int dim>
  std::vector<unsigned int>
  CRKBasis<dim>::vertex_unknowns(const cell_iterator &cell, const ShapeData<dim> &data) const
  {
    // A vertex's particle is one of the cell's unknowns (its support covers
    // the cell); unjittered particles sit on the vertices exactly.
    std::vector<unsigned int> local(cell->n_vertices(), dealii::numbers::invalid_unsigned_int);
    for (unsigned int v = 0; v < local.size(); ++v)
      for (unsigned int i = 0; i < data.n_dofs(); ++i)
        {
          const unsigned int I = data.dof_indices[i];
          if (cloud->position(I).distance(cell->vertex(v)) < 1e-10 * cloud->spacing(I))
            local[v] = i;
        }
    return local;
  }

  template <int dim>
  const rk::ParticleCloud<dim> &
  CRKBasis<dim>::particles() const
  {
    return *cloud;
  }

  template <int dim>
  std::size_t
  CRKBasis<dim>::memory_consumption() const
  {
    std::size_t bytes = cloud->memory_consumption();
    for (const auto *lists : {&candidates, &serial_vertices, &blocking_faces})
      for (const auto &l : *lists)
        bytes += sizeof(l) + l.capacity() * sizeof(unsigned int);
    if (graph)
      bytes += graph->n_pairs() * sizeof(std::pair<unsigned int, double>) +
               domain.serial_triangulation().n_vertices() * sizeof(std::vector<int>);
    for (const auto &e : eta)
      bytes += sizeof(e) + e.capacity() * sizeof(double);
    bytes += sight_origins.capacity() * sizeof(dealii::Point<dim>);
    return bytes;
  }

  template class CRKBasis<2>;
  template class CRKBasis<3>;
} // namespace ember
