// Stabilized conforming nodal integration (SCNI): each particle's gradient is
// the mean over its nodal domain, the union of the quadrants of the mesh
// cells at its vertex, written by the divergence theorem as an integral over
// the domain's boundary:
//
//   b_J(I) = 1 / W_I ( int_{dOmega_I} Psi_J N w dA - e_r int_{Omega_I} 2 pi Psi_J dA ),
//
// w = 1, or 2 pi r on a body of revolution (whose radial identity gains the
// second term; the hoop strain is then smoothed alike, h_J(I) = 1 / W_I
// int_{Omega_I} 2 pi Psi_J dA). Inside a cell the quadrants' shared faces
// cancel between neighbouring particles; a face on a cell's side cancels
// against the next cell's quadrant of the same particle, so only domain
// boundaries are integrated there. Sum_I W_I b_J(I) is then exactly the
// boundary integral of Psi_J N w: the linear patch test holds, and test and
// trial gradients are the same.

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q1.h>
#include <deal.II/lac/la_parallel_vector.h>

#include <ember/base/input_error.h>
#include <ember/discretization/crk_basis.h>
#include <ember/discretization/kernel_cuts.h>
#include <ember/discretization/nodal_integration.h>
#include <ember/discretization/shape_cache.h>
#include <ember/geometry/domain.h>

#include <cmath>
#include <map>
#include <sstream>

namespace ember
{
  namespace internal
  {
    /** What one particle's nodal domain sums: its measure, area, radius moment, second moments and rows. */
    template <int dim>
    struct NodalDomainSums
    {
      double                                          weight = 0, area = 0, radius = 0;
      dealii::Tensor<1, dim>                          second_moment;
      std::map<unsigned int, dealii::Tensor<1, dim>> gradient;
      std::map<unsigned int, double>                  hoop;
    };
  } // namespace internal

  namespace
  {
    template <int dim>
    using NodalDomain = internal::NodalDomainSums<dim>;

    /** Points of one quadrant's integrals on the reference cell. */
    template <int dim>
    struct QuadrantPoints
    {
      std::vector<dealii::Point<dim>> points;
      /** Reference weight; for a face point also its reference outward normal (zero inside). */
      std::vector<double>                 weights;
      std::vector<dealii::Tensor<1, dim>> normals;
      /** The quadrant each point belongs to (a vertex of the cell). */
      std::vector<unsigned int> corner;
    };

    /**
     * The quadrants of @p cell, one a vertex, with Gauss points inside and
     * on their faces: the faces through the cell's middle, and those on the
     * cell's sides that lie on the domain's boundary.
     */
    template <int dim>
    QuadrantPoints<dim>
    quadrant_points(const typename dealii::Triangulation<dim>::active_cell_iterator &cell,
                    const unsigned int                                                 n_gauss)
    {
      const dealii::QGauss<1> gauss(n_gauss);
      QuadrantPoints<dim>     out;
      for (const unsigned int v : cell->vertex_indices())
        {
          const dealii::Point<dim> corner = dealii::GeometryInfo<dim>::unit_cell_vertex(v);
          // The quadrant spans [lo_d, lo_d + 1/2] in each direction.
          dealii::Point<dim> lo;
          for (unsigned int d = 0; d < dim; ++d)
            lo[d] = corner[d] > 0.5 ? 0.5 : 0.0;
          const auto add_box = [&](const unsigned int fixed, const double at, const double normal) {
            // Tensor Gauss points over the quadrant, or over its face normal to @p fixed at @p at.
            const unsigned int n_free = fixed < dim ? dim - 1 : dim;
            unsigned int       count  = 1;
            for (unsigned int k = 0; k < n_free; ++k)
              count *= gauss.size();
            for (unsigned int index = 0; index < count; ++index)
              {
                dealii::Point<dim> p;
                double             w = 1;
                unsigned int       rest = index;
                for (unsigned int d = 0; d < dim; ++d)
                  if (d == fixed)
                    p[d] = at;
                  else
                    {
                      const unsigned int g = rest % gauss.size();
                      rest /= gauss.size();
                      p[d] = lo[d] + 0.5 * gauss.point(g)[0];
                      w *= 0.5 * gauss.weight(g);
                    }
                dealii::Tensor<1, dim> N;
                if (fixed < dim)
                  N[fixed] = normal;
                out.points.push_back(p);
                out.weights.push_back(w);
                out.normals.push_back(N);
                out.corner.push_back(v);
              }
          };
          add_box(dim, 0, 0); // inside
          for (unsigned int d = 0; d < dim; ++d)
            {
              add_box(d, 0.5, corner[d] > 0.5 ? -1.0 : 1.0);
              const unsigned int side = 2 * d + (corner[d] > 0.5 ? 1 : 0);
              if (cell->face(side)->at_boundary())
                add_box(d, corner[d], corner[d] > 0.5 ? 1.0 : -1.0);
            }
        }
      return out;
    }

    /** @p all without the points of the quadrants at the vertices @p left_out picks. */
    template <int dim, typename LeftOut>
    QuadrantPoints<dim>
    without_quadrants(const QuadrantPoints<dim> &all, const LeftOut &left_out)
    {
      QuadrantPoints<dim> kept;
      for (unsigned int q = 0; q < all.points.size(); ++q)
        if (!left_out(all.corner[q]))
          {
            kept.points.push_back(all.points[q]);
            kept.weights.push_back(all.weights[q]);
            kept.normals.push_back(all.normals[q]);
            kept.corner.push_back(all.corner[q]);
          }
      return kept;
    }

    /** @p nd as numbers: weight, area, radius, moments, then the gradient and hoop rows (sizes first). */
    template <int dim>
    void
    pack(const unsigned int I, const NodalDomain<dim> &nd, std::vector<double> &out)
    {
      out.insert(out.end(), {double(I), nd.weight, nd.area, nd.radius});
      for (unsigned int d = 0; d < dim; ++d)
        out.push_back(nd.second_moment[d]);
      out.push_back(nd.gradient.size());
      for (const auto &[J, g] : nd.gradient)
        {
          out.push_back(J);
          for (unsigned int d = 0; d < dim; ++d)
            out.push_back(g[d]);
        }
      out.push_back(nd.hoop.size());
      for (const auto &[J, h] : nd.hoop)
        out.insert(out.end(), {double(J), h});
    }

    /** Add the nodal domains packed in @p in to @p domains. */
    template <int dim>
    void
    unpack_and_add(const std::vector<double> &in, std::map<unsigned int, NodalDomain<dim>> &domains)
    {
      std::size_t k = 0;
      while (k < in.size())
        {
          NodalDomain<dim> &nd = domains[static_cast<unsigned int>(in[k++])];
          nd.weight += in[k++];
          nd.area += in[k++];
          nd.radius += in[k++];
          for (unsigned int d = 0; d < dim; ++d)
            nd.second_moment[d] += in[k++];
          for (auto n = static_cast<std::size_t>(in[k++]); n > 0; --n)
            {
              auto &g = nd.gradient[static_cast<unsigned int>(in[k++])];
              for (unsigned int d = 0; d < dim; ++d)
                g[d] += in[k++];
            }
          for (auto n = static_cast<std::size_t>(in[k++]); n > 0; --n)
            {
              const auto J = static_cast<unsigned int>(in[k++]);
              nd.hoop[J] += in[k++];
            }
        }
    }

    /**
     * The parts of nodal domains this rank integrated for particles whose
     * point another rank holds (@p point_rank), sent there and added to what
     * that rank integrated itself; @p domains keeps only this rank's points.
     */
    template <int dim>
    void
    gather_at_point_owners(std::map<unsigned int, NodalDomain<dim>> &  domains,
                           const std::map<unsigned int, unsigned int> &point_rank,
                           const MPI_Comm                              comm)
    {
      const unsigned int                          rank = dealii::Utilities::MPI::this_mpi_process(comm);
      std::map<unsigned int, std::vector<double>> outgoing;
      for (auto it = domains.begin(); it != domains.end();)
        if (point_rank.at(it->first) != rank)
          {
            pack(it->first, it->second, outgoing[point_rank.at(it->first)]);
            it = domains.erase(it);
          }
        else
          ++it;
      for (const auto &[from, numbers] : dealii::Utilities::MPI::some_to_some(comm, outgoing))
        unpack_and_add(numbers, domains);
    }

    /** The particle at each vertex of @p cell, among the cell's unknowns (RunError where none is). */
    template <int dim>
    std::vector<unsigned int>
    vertex_particles(const typename dealii::Triangulation<dim>::active_cell_iterator &cell,
                     const ShapeData<dim> &                                             shapes,
                     const rk::ParticleCloud<dim> &                                     cloud)
    {
      std::vector<unsigned int> at_vertex(cell->n_vertices(), dealii::numbers::invalid_unsigned_int);
      for (const unsigned int v : cell->vertex_indices())
        {
          for (unsigned int i = 0; i < shapes.n_dofs(); ++i)
            if (cloud.position(shapes.dof_indices[i]).distance(cell->vertex(v)) < 1e-10 * cell->diameter())
              at_vertex[v] = shapes.dof_indices[i];
          if (at_vertex[v] == dealii::numbers::invalid_unsigned_int)
            {
              std::ostringstream s;
              s << "nodal integration (scni) needs a particle at every vertex (Particle degree = 1, Jitter = 0); "
                   "the cell centred at ("
                << cell->center() << ") has none at a vertex: use Discretization/CRK/Integration = snni";
              throw RunError(s.str());
            }
        }
      return at_vertex;
    }

    /**
     * Add quadrant point @p q (mapped by @p geometry, with the shapes there
     * at point @p at of @p shapes) to the sums @p nd of the nodal domain of
     * the particle at @p site: inside, the measures (and the hoop integrals
     * of a body of revolution); on a face, the boundary integral of Psi_J N w.
     */
    template <int dim>
    void
    add_quadrant_point(const QuadrantPoints<dim> &  quadrants,
                       const unsigned int           q,
                       const ShapeData<dim> &       shapes,
                       const unsigned int           at,
                       const dealii::FEValues<dim> &geometry,
                       const dealii::Point<dim> &   site,
                       const double                 w,
                       const bool                   axisymmetric,
                       NodalDomain<dim> &           nd)
    {
      dealii::Tensor<2, dim> J;
      for (unsigned int a = 0; a < dim; ++a)
        for (unsigned int b = 0; b < dim; ++b)
          J[a][b] = geometry.jacobian(q)[a][b];
      const double              det = dealii::determinant(J);
      const dealii::Point<dim> &x   = geometry.quadrature_point(q);
      if (quadrants.normals[q].norm_square() == 0)
        {
          const double dA = quadrants.weights[q] * det;
          nd.weight += w * dA;
          nd.area += dA;
          nd.radius += x[0] * dA;
          for (unsigned int d = 0; d < dim; ++d)
            nd.second_moment[d] += (x[d] - site[d]) * (x[d] - site[d]) * w * dA;
          if (axisymmetric)
            for (unsigned int i = 0; i < shapes.n_dofs(); ++i)
              if (shapes.values(i, at) != 0)
                {
                  const double hoop = 2 * M_PI * shapes.values(i, at) * dA;
                  nd.hoop[shapes.dof_indices[i]] += hoop;
                  nd.gradient[shapes.dof_indices[i]][0] -= hoop;
                }
          return;
        }
      // On a face: N dA = det J J^-T N_ref dA_ref (Nanson).
      const dealii::Tensor<1, dim> NdA =
        quadrants.weights[q] * det * (dealii::transpose(dealii::invert(J)) * quadrants.normals[q]);
      for (unsigned int i = 0; i < shapes.n_dofs(); ++i)
        if (shapes.values(i, at) != 0)
          nd.gradient[shapes.dof_indices[i]] += shapes.values(i, at) * w * NdA;
    }
  } // namespace

  template <int dim>
  void
  sum_over_ranks(const CRKBasis<dim> &                         basis,
                 const MPI_Comm                                comm,
                 std::map<unsigned int, std::vector<double>> &values)
  {
    // Each particle's entries summed over the ranks that hold them, read back
    // by each of them (a particle of an owned cell is among the basis'
    // relevant unknowns).
    if (values.empty() && dealii::Utilities::MPI::n_mpi_processes(comm) == 1)
      return;
    const unsigned int n = values.empty() ? 0 : values.begin()->second.size();
    const unsigned int n_components = dealii::Utilities::MPI::max(n, comm);
    dealii::IndexSet   ghosts(basis.n_dofs());
    for (const auto &[I, v] : values)
      ghosts.add_index(I);
    ghosts.compress();
    for (unsigned int k = 0; k < n_components; ++k)
      {
        dealii::LinearAlgebra::distributed::Vector<double> sums(basis.locally_owned_dofs(), ghosts, comm);
        for (const auto &[I, v] : values)
          sums(I) += v[k];
        sums.compress(dealii::VectorOperation::add);
        sums.update_ghost_values();
        for (auto &[I, v] : values)
          v[k] = sums(I);
      }
  }

  template <int dim>
  void
  NodalIntegration<dim>::smooth_over_nodal_domains(const std::map<unsigned int, unsigned int> &point_rank)
  {
    // A nodal domain spans the cells around its vertex, on any rank: the
    // pieces go to the rank holding the particle's point.
    auto nodal_domains = integrate_nodal_domains();
    // Reported, not thrown: the next attempt takes this one as its layout.
    if (cuts != nullptr)
      uncovered_domains = gather_uncovered();
    gather_at_point_owners(nodal_domains, point_rank, domain.communicator());
    std::map<unsigned int, std::vector<double>> measures;
    for (const auto &[I, m] : vertex_measure)
      measures[I] = {m};
    sum_over_ranks(basis, domain.communicator(), measures);
    for (auto &[I, m] : vertex_measure)
      m = measures.at(I)[0];
    take_smoothed_rows(nodal_domains);
  }

  template <int dim>
  std::map<unsigned int, internal::NodalDomainSums<dim>>
  NodalIntegration<dim>::integrate_nodal_domains()
  {
    // This rank's cells' share of the nodal domains of the particles at
    // their vertices (and each vertex's int N_v w dV, for
    // spread_to_cell_quadrature), with the rule of the basis' faces on each
    // half (CRKBasis' face_rule), so that both integrate the boundary alike.
    std::map<unsigned int, NodalDomain<dim>> nodal_domains;
    const auto &                             cloud = basis.particles();
    const dealii::FE_Q<dim>                  q1(1);
    const unsigned int                       n_gauss = basis.nodal_domain_points_per_direction();
    const std::vector<bool>                  refresh = vertices_to_refresh();
    for (const auto &cell : domain.triangulation().active_cell_iterators())
      if (cell->is_locally_owned())
        {
          // The cell's candidates are its Gauss data's: the particles at its vertices are among them.
          const auto &g         = gauss.cell(cell);
          const auto  at_vertex = vertex_particles(cell, g, cloud);
          // A failed particle's quadrants are holes: no kernel reaches inside
          // them. Those of particles no new cut reaches keep the layout's rows.
          std::vector<bool> skipped(at_vertex.size());
          for (const unsigned int v : cell->vertex_indices())
            if (!refresh[cell->vertex_index(v)])
              {
                skipped[v] = true;
                kept_rows.insert(at_vertex[v]);
              }
          const QuadrantPoints<dim> quadrants =
            without_quadrants(quadrant_points<dim>(cell, n_gauss), [&](const unsigned int v) {
              return skipped[v] || (cuts != nullptr && cuts->contains(at_vertex[v]));
            });
          for (const unsigned int v : cell->vertex_indices())
            for (unsigned int q = 0; q < g.n_points(); ++q)
              vertex_measure[at_vertex[v]] += q1.shape_value(v, basis.cell_quadrature().point(q)) * g.JxW[q];
          cells[cell->active_cell_index()].vertex_particle = at_vertex;
          if (quadrants.points.empty())
            continue;
          const dealii::Quadrature<dim> quadrature(quadrants.points, quadrants.weights);
          // The basis is needed on the faces (the divergence theorem), and
          // inside only for the hoop terms of a body of revolution: the
          // inside points, 8 of a 3d quadrant's 20, need the geometry alone.
          std::vector<unsigned int>       column(quadrature.size(), dealii::numbers::invalid_unsigned_int);
          std::vector<dealii::Point<dim>> on_faces;
          std::vector<unsigned int>       owner; // the particle whose nodal domain holds each point evaluated
          for (unsigned int q = 0; q < quadrature.size(); ++q)
            if (domain.axisymmetric() || quadrants.normals[q].norm_square() > 0)
              {
                column[q] = on_faces.size();
                on_faces.push_back(quadrants.points[q]);
                owner.push_back(at_vertex[quadrants.corner[q]]);
              }
          ShapeData<dim> shapes;
          // Far from every cut no window is cut: the segment tests are skipped.
          if (!reinit_or_mark_uncovered(cell,
                                        dealii::Quadrature<dim>(on_faces, std::vector<double>(on_faces.size(), 1.0)),
                                        shapes,
                                        cuts != nullptr && cuts->near(cell->bounding_box()) ? cuts : nullptr,
                                        owner))
            continue; // its particles are cut and the integration built again (uncovered_particles)
          dealii::FEValues<dim> geometry(dealii::StaticMappingQ1<dim>::mapping,
                                         q1,
                                         quadrature,
                                         dealii::update_jacobians | dealii::update_quadrature_points);
          geometry.reinit(cell);
          for (unsigned int q = 0; q < quadrature.size(); ++q)
            {
              const unsigned int I = at_vertex[quadrants.corner[q]];
              add_quadrant_point(quadrants,
                                 q,
                                 shapes,
                                 column[q],
                                 geometry,
                                 cloud.position(I),
                                 domain.measure_weight(geometry.quadrature_point(q)),
                                 domain.axisymmetric(),
                                 nodal_domains[I]);
            }
        }
    return nodal_domains;
  }

  template <int dim>
  void
  NodalIntegration<dim>::take_smoothed_rows(const std::map<unsigned int, internal::NodalDomainSums<dim>> &nodal_domains)
  {
    // Each point takes its particle's smoothed row; its cell's unknowns grow
    // by those the nodal domain reaches beyond the cell.
    const bool axisymmetric = domain.axisymmetric();
    for (const auto &cell : domain.triangulation().active_cell_iterators())
      if (cell->is_locally_owned() && counts[cell->active_cell_index()] > 0)
        {
          NodalCell &                                    nodal        = cells[cell->active_cell_index()];
          const ShapeData<dim>                           old          = nodal.data;
          const PointMajorTable<dealii::Tensor<2, dim>> old_hessians = nodal.hessians;
          std::map<unsigned int, unsigned int>           place;
          // A rebuild keeps the list it replaces (cuts only remove unknowns from a point's reach).
          std::vector<dealii::types::global_dof_index> dofs =
            layout != nullptr ? layout->cells[cell->active_cell_index()].data.dof_indices : old.dof_indices;
          for (unsigned int i = 0; i < dofs.size(); ++i)
            place[dofs[i]] = i;
          for (unsigned int q = 0; q < old.n_points(); ++q)
            if (kept_rows.count(nodal.particle[q]) == 0 && nodal_domains.count(nodal.particle[q]) > 0) // a cut particle has none
            for (const auto &[J, g] : nodal_domains.at(nodal.particle[q]).gradient)
              if (place.count(J) == 0)
                {
                  if (layout != nullptr)
                    throw RunError("nodal integration: a cut nodal domain reaches unknown " + std::to_string(J) +
                                   ", which it did not reach before the cut");
                  place[J] = dofs.size();
                  dofs.push_back(J);
                }
          ShapeData<dim> &data = nodal.data;
          data.resize(dofs.size(), old.n_points());
          data.dof_indices  = dofs;
          data.length_scale = old.length_scale;
          if (old_hessians.n_elements() > 0)
            nodal.hessians.reinit(dofs.size(), old.n_points());
          for (unsigned int q = 0; q < old.n_points(); ++q)
            {
              if (kept_rows.count(nodal.particle[q]) > 0)
                {
                  keep_layout_point(cell, q);
                  continue;
                }
              if (nodal_domains.count(nodal.particle[q]) == 0)
                continue; // a cut particle: its rows stay empty
              const NodalDomain<dim> &nd = nodal_domains.at(nodal.particle[q]);
              data.points[q]             = old.points[q];
              // On a body of revolution the point sits at its domain's mean
              // radius, so that the hoop stretch 1 + u_r / R the force loop
              // forms is the smoothed one (u_r there being sum_J u_J h_J R).
              if (axisymmetric)
                data.points[q][0] = nd.radius / nd.area;
              data.JxW[q]      = nd.weight;
              data.mesh_JxW[q] = nd.area;
              nodal.moments[q] = 0;
              for (unsigned int d = 0; d < dim; ++d)
                nodal.moments[q] += nd.second_moment[d] / dim;
              for (const auto &[J, g] : nd.gradient)
                data.gradients(place[J], q) = g / nd.weight;
              if (axisymmetric)
                for (const auto &[J, h] : nd.hoop)
                  data.values(place[J], q) = h / nd.weight * data.points[q][0];
              else
                for (unsigned int i = 0; i < old.n_dofs(); ++i)
                  data.values(i, q) = old.values(i, q);
              if (old_hessians.n_elements() > 0)
                for (unsigned int i = 0; i < old.n_dofs(); ++i)
                  nodal.hessians(i, q) = old_hessians(i, q);
            }
        }
  }

  template <int dim>
  std::vector<bool>
  NodalIntegration<dim>::vertices_to_refresh() const
  {
    // Every rank holding a point of the particle at a vertex holds (owned or
    // ghost) every cell at that vertex, and all ranks know all cuts: they agree.
    const auto &      tria = domain.triangulation();
    std::vector<bool> refresh(tria.n_vertices(), layout == nullptr || cuts == nullptr);
    if (layout == nullptr || cuts == nullptr)
      return refresh;
    for (const auto &cell : tria.active_cell_iterators())
      if (!cell->is_artificial() && cuts->near(cell->bounding_box(), layout->n_cut_quadrants))
        for (const unsigned int v : cell->vertex_indices())
          refresh[cell->vertex_index(v)] = true;
    return refresh;
  }

  template <int dim>
  void
  NodalIntegration<dim>::keep_layout_point(const cell_iterator &cell, const unsigned int q)
  {
    const NodalCell &from = layout->cells[cell->active_cell_index()];
    NodalCell &      to   = cells[cell->active_cell_index()];
    if (from.particle.at(q) != to.particle[q] || from.data.dof_indices != to.data.dof_indices)
      throw RunError("nodal integration: a rebuild around cuts assigned particle " + std::to_string(to.particle[q]) +
                     " another point or other unknowns than the integration it replaces");
    to.data.points[q]   = from.data.points[q];
    to.data.JxW[q]      = from.data.JxW[q];
    to.data.mesh_JxW[q] = from.data.mesh_JxW[q];
    to.moments[q]       = from.moments[q];
    for (unsigned int i = 0; i < to.data.n_dofs(); ++i)
      {
        to.data.values(i, q)    = from.data.values(i, q);
        to.data.gradients(i, q) = from.data.gradients(i, q);
        if (to.hessians.n_elements() > 0)
          to.hessians(i, q) = from.hessians(i, q);
      }
  }

  template void sum_over_ranks(const CRKBasis<2> &, MPI_Comm, std::map<unsigned int, std::vector<double>> &);
  template void sum_over_ranks(const CRKBasis<3> &, MPI_Comm, std::map<unsigned int, std::vector<double>> &);
  template void NodalIntegration<2>::smooth_over_nodal_domains(const std::map<unsigned int, unsigned int> &);
  template void NodalIntegration<3>::smooth_over_nodal_domains(const std::map<unsigned int, unsigned int> &);
  template std::map<unsigned int, internal::NodalDomainSums<2>> NodalIntegration<2>::integrate_nodal_domains();
  template std::map<unsigned int, internal::NodalDomainSums<3>> NodalIntegration<3>::integrate_nodal_domains();
  template void NodalIntegration<2>::take_smoothed_rows(const std::map<unsigned int, internal::NodalDomainSums<2>> &);
  template void NodalIntegration<3>::take_smoothed_rows(const std::map<unsigned int, internal::NodalDomainSums<3>> &);
  template std::vector<bool> NodalIntegration<2>::vertices_to_refresh() const;
  template std::vector<bool> NodalIntegration<3>::vertices_to_refresh() const;
  template void NodalIntegration<2>::keep_layout_point(const cell_iterator &, unsigned int);
  template void NodalIntegration<3>::keep_layout_point(const cell_iterator &, unsigned int);
} // namespace ember
