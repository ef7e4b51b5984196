// Nodal integration of a CRK basis: one point a particle, with the
// variationally consistent correction of the test gradients and what the
// natural stabilization needs (second derivatives, second moments).

#include <deal.II/base/geometry_info.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/mapping_q1.h>
#include <deal.II/lac/la_parallel_vector.h>

#include <ember/base/input_error.h>
#include <ember/discretization/crk_basis.h>
#include <ember/discretization/kernel_cuts.h>
#include <ember/discretization/nodal_integration.h>
#include <ember/discretization/shape_cache.h>
#include <ember/geometry/domain.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

namespace ember
{
  template <int dim>
  NodalIntegration<dim>::NodalIntegration(const CRKBasis<dim> &    basis,
                                          const ShapeCache<dim> &  gauss,
                                          const Domain<dim> &      domain,
                                          const std::vector<bool> &needs_point,
                                          const Rule               rule,
                                          const bool               keep_hessians,
                                          const KernelCuts<dim> *  cuts,
                                          const NodalIntegration * layout)
    : basis(basis)
    , gauss(gauss)
    , domain(domain)
    , rule(rule)
    , cuts(cuts)
    , layout(layout)
  {
    if (cuts != nullptr && rule != Rule::conforming)
      throw InputError("cut kernels need Discretization/CRK/Integration = scni (snni's correction would need "
                       "the crack faces' boundary integrals)");
    const auto &   tria = domain.triangulation();
    const MPI_Comm comm = domain.communicator();
    cells.resize(tria.n_active_cells());
    counts.assign(tria.n_active_cells(), 0);
    // What fails on one rank must stop them all, before the collective sums.
    std::string failure;
    try
      {
        const Located located = locate_particles();
        evaluate_points(assign_particles(located, needs_point), keep_hessians);
        if (cuts != nullptr)
          stop_if_uncovered();
        if (rule == Rule::conforming)
          smooth_over_nodal_domains(located.point_rank);
        if (cuts != nullptr)
          clear_cut_points();
      }
    catch (const UncoveredParticles &)
      {
        throw; // every rank throws it, after the same collective
      }
    catch (const std::exception &e)
      {
        failure = e.what();
      }
    for (const auto &message : dealii::Utilities::MPI::all_gather(comm, failure))
      if (!message.empty())
        throw RunError(message);
    if (rule == Rule::corrected)
      correct_test_gradients();
    // The unknowns the points reach, sorted first: IndexSet::add_index one
    // by one into an uncompressed set costs a copy of its ranges each.
    std::vector<dealii::types::global_dof_index> reached;
    for (const auto &cell : tria.active_cell_iterators())
      if (cell->is_locally_owned())
        for (const auto J : cells[cell->active_cell_index()].data.dof_indices)
          reached.push_back(J);
    std::sort(reached.begin(), reached.end());
    reached.erase(std::unique(reached.begin(), reached.end()), reached.end());
    relevant = basis.locally_relevant_dofs();
    relevant.add_indices(reached.begin(), reached.end());
    relevant.compress();
    n_cut_quadrants = cuts != nullptr ? cuts->n_quadrants() : 0;
    kept_rows.clear();
    n_points      = dealii::Utilities::MPI::sum(n_points, comm);
    n_empty_cells = dealii::Utilities::MPI::sum(n_empty_cells, comm);
    if (n_points != basis.n_dofs())
      throw RunError("nodal integration: " + std::to_string(n_points) + " points for " +
                     std::to_string(basis.n_dofs()) + " particles (each must have exactly one)");
    largest_correction = dealii::Utilities::MPI::max(largest_correction, comm);
    this->layout       = nullptr;
  }

  template <int dim>
  void
  NodalIntegration<dim>::evaluate_points(const std::vector<std::vector<Assigned>> &assigned,
                                         const bool                               keep_hessians)
  {
    for (const auto &cell : domain.triangulation().active_cell_iterators())
      if (cell->is_locally_owned())
        {
          const unsigned int index = cell->active_cell_index();
          counts[index]            = assigned[index].size();
          n_points += counts[index];
          if (counts[index] == 0)
            {
              // No point, but the cell's unknowns: its faces' terms still reach them.
              const ShapeData<dim> &cell_data = gauss.cell(cell);
              cells[index].data.resize(cell_data.n_dofs(), 0);
              cells[index].data.dof_indices = cell_data.dof_indices;
              ++n_empty_cells;
            }
          else if (unchanged_since_layout(cell, assigned[index]))
            cells[index] = layout->cells[index];
          else
            evaluate_cell(cell, assigned[index], keep_hessians);
        }
  }

  template <int dim>
  bool
  NodalIntegration<dim>::unchanged_since_layout(const cell_iterator &cell, const std::vector<Assigned> &assigned) const
  {
    // No window evaluated in a cell that no cut made since the layout can
    // reach has changed, so neither have the basis at its particles' points
    // nor its second derivatives: the layout's cell is what evaluate_cell
    // would give, bit for bit (the smoothing then takes what it needs
    // afresh), at the cost of a copy. A rebuild in 3d spent most of its time
    // on those evaluations and their segment tests.
    if (layout == nullptr || cuts == nullptr || cuts->near(cell->bounding_box(), layout->n_cut_quadrants))
      return false;
    const NodalCell &before = layout->cells[cell->active_cell_index()];
    if (before.particle.size() != assigned.size())
      return false;
    for (unsigned int q = 0; q < assigned.size(); ++q)
      if (before.particle[q] != assigned[q].particle)
        return false;
    return true;
  }

  template <int dim>
  typename NodalIntegration<dim>::Located
  NodalIntegration<dim>::locate_particles() const
  {
    // The owned cells that contain each particle (a vertex particle lies in
    // all the cells around its vertex), with its reference point in each. A
    // particle's point belongs to the lowest rank owning a cell that
    // contains it (the ghost layer shows every rank the same cells), which
    // need not be the particle's owner: a jittered particle may have moved
    // into another rank's cell.
    const auto &                         cloud   = basis.particles();
    const auto &                         mapping = dealii::StaticMappingQ1<dim>::mapping;
    const unsigned int                   rank    = dealii::Utilities::MPI::this_mpi_process(domain.communicator());
    Located                              located;
    auto &                               lowest_rank = located.point_rank;
    auto &                               around = located.around;
    auto &                               inside = located.inside;
    inside.resize(domain.triangulation().n_active_cells());
    for (const auto &cell : domain.triangulation().active_cell_iterators())
      if (cell->is_locally_owned() || cell->is_ghost())
        {
          auto box = cell->bounding_box();
          box.extend(1e-10 * cell->diameter());
          for (const unsigned int I : cloud.particles_near(box))
            if (box.point_inside(cloud.position(I)))
              {
                dealii::Point<dim> unit;
                try
                  {
                    unit = mapping.transform_real_to_unit_cell(cell, cloud.position(I));
                  }
                catch (const typename dealii::Mapping<dim>::ExcTransformationFailed &)
                  {
                    continue;
                  }
                if (!dealii::GeometryInfo<dim>::is_inside_unit_cell(unit, 1e-10))
                  continue;
                const auto owner = cell->subdomain_id();
                lowest_rank[I]   = lowest_rank.count(I) == 0 ? owner : std::min<unsigned int>(lowest_rank[I], owner);
                if (cell->is_locally_owned())
                  {
                    around[I].emplace_back(cell->active_cell_index(), unit);
                    inside[cell->active_cell_index()].push_back(I);
                  }
              }
        }
    for (auto it = around.begin(); it != around.end();)
      it = lowest_rank[it->first] == rank ? std::next(it) : around.erase(it);
    for (auto &list : inside)
      list.erase(std::remove_if(list.begin(), list.end(), [&](const unsigned int I) { return around.count(I) == 0; }),
                 list.end());
    return located;
  }

  template <int dim>
  std::vector<std::vector<typename NodalIntegration<dim>::Assigned>>
  NodalIntegration<dim>::assign_particles(const Located &located, const std::vector<bool> &needs_point) const
  {
    const auto &cloud  = basis.particles();
    const auto &around = located.around;
    const auto &inside = located.inside;
    // Cells that need a stress of their own take first, the particle with
    // the fewest other cells; every other particle then goes to its least
    // loaded cell.
    std::map<unsigned int, unsigned int> cell_of;
    std::vector<std::vector<Assigned>>   assigned(domain.triangulation().n_active_cells());
    const auto give = [&](const unsigned int I, const unsigned int index) {
      cell_of[I] = index;
      for (const auto &[c, unit] : around.at(I))
        if (c == index)
          assigned[index].push_back({I, unit});
    };
    for (unsigned int index = 0; index < inside.size(); ++index)
      if (needs_point[index] && assigned[index].empty())
        {
          // A particle on the axis of a body of revolution weighs nothing
          // (2 pi r = 0): it cannot give the cell a stress.
          unsigned int best = dealii::numbers::invalid_unsigned_int;
          for (const unsigned int I : inside[index])
            if (cell_of.count(I) == 0 && domain.measure_weight(cloud.position(I)) > 0 &&
                (best == dealii::numbers::invalid_unsigned_int || around.at(I).size() < around.at(best).size()))
              best = I;
          if (best != dealii::numbers::invalid_unsigned_int)
            give(best, index);
        }
    for (const auto &[I, cells_around] : around)
      if (cell_of.count(I) == 0)
        {
          unsigned int best = cells_around.front().first;
          for (const auto &[c, unit] : cells_around)
            if (assigned[c].size() < assigned[best].size())
              best = c;
          give(I, best);
        }
    for (const auto &cell : domain.triangulation().active_cell_iterators())
      if (cell->is_locally_owned() && needs_point[cell->active_cell_index()] &&
          std::none_of(assigned[cell->active_cell_index()].begin(),
                       assigned[cell->active_cell_index()].end(),
                       [&](const Assigned &a) { return domain.measure_weight(cloud.position(a.particle)) > 0; }))
        {
          std::ostringstream s;
          s << "nodal integration: the boundary cell centred at (" << cell->center()
            << ") gets no particle of its own for its Nitsche terms (all of them serve neighbouring cells); "
               "refine the mesh or use Discretization/CRK/Integration = vci";
          throw RunError(s.str());
        }
    return assigned;
  }

  template <int dim>
  void
  NodalIntegration<dim>::evaluate_cell(const cell_iterator &          cell,
                                       const std::vector<Assigned> &  assigned,
                                       const bool                     keep_hessians)
  {
    // The particles' points, then (for the second derivatives) the points
    // delta away from each along every axis: one evaluation of the basis.
    const auto &       cloud   = basis.particles();
    const auto &       mapping = dealii::StaticMappingQ1<dim>::mapping;
    const unsigned int np      = assigned.size();
    const double       delta   = 1e-4 * cell->minimum_vertex_distance();
    // A failed (cut) particle's point lies in its own hole, which no kernel
    // reaches: it is not evaluated, and its rows stay empty.
    std::vector<unsigned int> evaluated; // the points evaluated, in order
    for (unsigned int q = 0; q < np; ++q)
      if (cuts == nullptr || !cuts->contains(assigned[q].particle))
        evaluated.push_back(q);
    const unsigned int              ne = evaluated.size();
    std::vector<dealii::Point<dim>> unit;
    std::vector<unsigned int>       owner; // the particle of each evaluated point
    for (const unsigned int q : evaluated)
      {
        unit.push_back(assigned[q].unit);
        owner.push_back(assigned[q].particle);
      }
    if (keep_hessians)
      for (const unsigned int q : evaluated)
        for (unsigned int d = 0; d < dim; ++d)
          for (const double sign : {1.0, -1.0})
            {
              dealii::Point<dim> x = cloud.position(assigned[q].particle);
              x[d] += sign * delta;
              unit.push_back(mapping.transform_real_to_unit_cell(cell, x));
              owner.push_back(assigned[q].particle);
            }
    ShapeData<dim> raw;
    // Far from every cut no window is cut: the segment tests are skipped.
    const KernelCuts<dim> *near_cuts = cuts != nullptr && cuts->near(cell->bounding_box()) ? cuts : nullptr;
    if (ne > 0)
      {
        // An uncovered point's particle is cut and the integration built
        // again (stop_if_uncovered): this cell's data would be discarded.
        if (!reinit_or_mark_uncovered(
              cell, dealii::Quadrature<dim>(unit, std::vector<double>(unit.size(), 1.0)), raw, near_cuts, owner))
          return;
      }
    else
      {
        // Every point of the cell is cut: its unknowns are the Gauss data's, reaching none of them.
        const ShapeData<dim> &cell_data = gauss.cell(cell);
        raw.resize(cell_data.n_dofs(), 0);
        raw.dof_indices  = cell_data.dof_indices;
        raw.length_scale = cell_data.length_scale;
      }

    NodalCell &        nodal = cells[cell->active_cell_index()];
    ShapeData<dim> &   data  = nodal.data;
    const unsigned int n     = raw.n_dofs();
    data.resize(n, np);
    data.dof_indices  = raw.dof_indices;
    data.length_scale = raw.length_scale;
    nodal.moments.resize(np);
    nodal.particle_values.reinit(n, np);
    nodal.n_values = n;
    if (keep_hessians)
      nodal.hessians.reinit(n, np);
    for (unsigned int q = 0, e = 0; q < np; ++q)
      {
        const unsigned int        I = assigned[q].particle;
        const dealii::Point<dim> &x = cloud.position(I);
        nodal.particle.push_back(I);
        data.points[q]   = x;
        data.mesh_JxW[q] = cloud.volume(I);
        data.JxW[q]      = cloud.volume(I) * domain.measure_weight(x);
        nodal.moments[q] = data.JxW[q] * cloud.spacing(I) * cloud.spacing(I) / 12;
        if (e == ne || evaluated[e] != q)
          continue; // cut
        const unsigned int r = e++; // its place among the evaluated points
        if (raw.points[r].distance(x) > 1e-9 * cell->minimum_vertex_distance())
          {
            std::ostringstream s;
            s << "nodal integration: the cell's mapping puts particle " << I << " at (" << raw.points[r]
              << ") instead of (" << x << "); curved cells need Discretization/CRK/Integration = vci";
            throw RunError(s.str());
          }
        for (unsigned int i = 0; i < n; ++i)
          {
            data.values(i, q)            = raw.values(i, r);
            data.gradients(i, q)         = raw.gradients(i, r);
            nodal.particle_values(i, q) = raw.values(i, r);
          }
        if (!keep_hessians)
          continue;
        difference_second_derivatives(raw, r, ne, x, delta, nodal.hessians, q, near_cuts);
      }
  }

  template <int dim>
  void
  NodalIntegration<dim>::difference_second_derivatives(const ShapeData<dim> &                    raw,
                                                       const unsigned int                        r,
                                                       const unsigned int                        ne,
                                                       const dealii::Point<dim> &                x,
                                                       const double                              delta,
                                                       PointMajorTable<dealii::Tensor<2, dim>> &hessians,
                                                       const unsigned int                        q,
                                                       const KernelCuts<dim> *                   near_cuts) const
  {
    // Near a cut, a window cut between the particle and a difference point
    // changes every shape function there (through the moment matrix): that
    // side's difference is no second derivative, and the other side's
    // (one-sided) is taken instead, or none.
    std::array<bool, dim> forward, backward;
    for (unsigned int d = 0; d < dim; ++d)
      {
        dealii::Point<dim> x_plus = x, x_minus = x;
        x_plus[d] += delta;
        x_minus[d] -= delta;
        forward[d]  = near_cuts == nullptr || same_windows(raw.dof_indices, x, x_plus);
        backward[d] = near_cuts == nullptr || same_windows(raw.dof_indices, x, x_minus);
      }
    for (unsigned int i = 0; i < raw.n_dofs(); ++i)
      {
        dealii::Tensor<2, dim> h;
        for (unsigned int d = 0; d < dim; ++d)
          {
            const unsigned int     plus = ne + (r * dim + d) * 2;
            dealii::Tensor<1, dim> diff;
            if (forward[d] && backward[d])
              diff = (raw.gradients(i, plus) - raw.gradients(i, plus + 1)) / (2 * delta);
            else if (forward[d])
              diff = (raw.gradients(i, plus) - raw.gradients(i, r)) / delta;
            else if (backward[d])
              diff = (raw.gradients(i, r) - raw.gradients(i, plus + 1)) / delta;
            for (unsigned int c = 0; c < dim; ++c)
              h[c][d] = diff[c];
          }
        hessians(i, q) = 0.5 * (h + dealii::transpose(h));
      }
  }

  template <int dim>
  bool
  NodalIntegration<dim>::reinit_or_mark_uncovered(const cell_iterator &            cell,
                                                  const dealii::Quadrature<dim> &  points,
                                                  ShapeData<dim> &                 shapes,
                                                  const KernelCuts<dim> *          near_cuts,
                                                  const std::vector<unsigned int> &owner)
  {
    try
      {
        basis.reinit(cell, points, shapes, near_cuts);
        return true;
      }
    catch (const UncoveredPoint &)
      {
        // Without cuts nothing but a too small support leaves a point
        // uncovered: the basis' own message says so.
        if (near_cuts == nullptr)
          throw;
      }
    // Which points: each alone (rare, so the cost does not matter).
    for (unsigned int q = 0; q < points.size(); ++q)
      try
        {
          ShapeData<dim> one;
          basis.reinit(cell, dealii::Quadrature<dim>(std::vector<dealii::Point<dim>>{points.point(q)}), one, near_cuts);
        }
      catch (const UncoveredPoint &)
        {
          uncovered.insert(owner[q]);
        }
    return false;
  }

  template <int dim>
  std::vector<unsigned int>
  NodalIntegration<dim>::gather_uncovered() const
  {
    std::vector<unsigned int>       all;
    const std::vector<unsigned int> mine(uncovered.begin(), uncovered.end());
    for (const auto &theirs : dealii::Utilities::MPI::all_gather(domain.communicator(), mine))
      all.insert(all.end(), theirs.begin(), theirs.end());
    std::sort(all.begin(), all.end());
    all.erase(std::unique(all.begin(), all.end()), all.end());
    return all;
  }

  template <int dim>
  void
  NodalIntegration<dim>::stop_if_uncovered() const
  {
    if (const auto all = gather_uncovered(); !all.empty())
      throw UncoveredParticles(all);
  }

  template <int dim>
  const std::vector<unsigned int> &
  NodalIntegration<dim>::uncovered_particles() const
  {
    return uncovered_domains;
  }

  UncoveredParticles::UncoveredParticles(std::vector<unsigned int> uncovered)
    : RunError("nodal integration: " + std::to_string(uncovered.size()) +
               " particles have points that too few particles cover past the kernel cuts")
    , particles(std::move(uncovered))
  {}

  template <int dim>
  bool
  NodalIntegration<dim>::same_windows(const std::vector<dealii::types::global_dof_index> &particles,
                                      const dealii::Point<dim> &                          a,
                                      const dealii::Point<dim> &                          b) const
  {
    for (const auto I : particles)
      {
        const dealii::Point<dim> &X = basis.particles().position(I);
        if (cuts->blocks(X, a) != cuts->blocks(X, b))
          return false;
      }
    return true;
  }

  template <int dim>
  void
  NodalIntegration<dim>::clear_cut_points()
  {
    for (auto &nodal : cells)
      for (unsigned int q = 0; q < nodal.particle.size(); ++q)
        if (cuts->contains(nodal.particle[q]))
          for (unsigned int i = 0; i < nodal.data.n_dofs(); ++i)
            {
              nodal.data.values(i, q)    = 0;
              nodal.data.gradients(i, q) = dealii::Tensor<1, dim>();
              if (nodal.hessians.n_elements() > 0)
                nodal.hessians(i, q) = dealii::Tensor<2, dim>();
            }
  }

  template <int dim>
  void
  NodalIntegration<dim>::keep_cut_point_measures(const NodalIntegration &before)
  {
    // A cut particle's point carries no stress, but the energy it dissipated
    // and the heat it hands over are its density times its weight. Built
    // again, the point would take its site's weight (V_I, times 2 pi r on a
    // body of revolution; 0 on the axis) or that of a nodal domain
    // integrated again around the cuts, instead of the one it had, and the
    // energy account moved at every cut: by -46 J at one cut event of the 2d
    // copper bar at 1000 m/s.
    AssertThrow(cuts != nullptr && before.cells.size() == cells.size(), dealii::ExcInternalError());
    for (unsigned int c = 0; c < cells.size(); ++c)
      {
        const NodalCell &from = before.cells[c];
        NodalCell &      to   = cells[c];
        for (unsigned int q = 0; q < to.particle.size(); ++q)
          if (cuts->contains(to.particle[q]) && q < from.particle.size() && from.particle[q] == to.particle[q])
            {
              to.data.points[q]   = from.data.points[q];
              to.data.JxW[q]      = from.data.JxW[q];
              to.data.mesh_JxW[q] = from.data.mesh_JxW[q];
              to.moments[q]       = from.moments[q];
            }
      }
  }

  template <int dim>
  void
  NodalIntegration<dim>::drop_second_derivatives(const cell_iterator &cell, const unsigned int q)
  {
    NodalCell &nodal = cells[cell->active_cell_index()];
    if (nodal.hessians.n_elements() > 0)
      for (unsigned int i = 0; i < nodal.data.n_dofs(); ++i)
        nodal.hessians(i, q) = dealii::Tensor<2, dim>();
  }

  template <int dim>
  double
  NodalIntegration<dim>::second_derivative_size(const cell_iterator &cell, const unsigned int q) const
  {
    const NodalCell &nodal = cells[cell->active_cell_index()];
    double           size  = 0;
    if (nodal.hessians.n_elements() > 0)
      for (unsigned int i = 0; i < nodal.data.n_dofs(); ++i)
        size += nodal.hessians(i, q).norm();
    return size;
  }

  template <int dim>
  double
  NodalIntegration<dim>::particle_value(const cell_iterator &cell, const unsigned int i, const unsigned int q) const
  {
    const NodalCell &nodal = cells[cell->active_cell_index()];
    return i < nodal.n_values ? nodal.particle_values(i, q) : 0.0;
  }

  template <int dim>
  unsigned int
  NodalIntegration<dim>::particle(const cell_iterator &cell, const unsigned int q) const
  {
    return cells[cell->active_cell_index()].particle[q];
  }

  template <int dim>
  void
  NodalIntegration<dim>::correct_test_gradients()
  {
    // Per particle J, summed over every rank's points and boundary faces:
    // A_J = sum_I W_I grad Psi_J(x_I), D_J = sum_I W_I Psi_J(x_I), the hoop
    // sum R_J = sum_I 2 pi V_I Psi_J(x_I) (a body of revolution: the radial
    // identity of Psi r gains int Psi 2 pi dA) and B_J = int_boundary Psi_J N dA.
    // Then xi_J = (B_J - A_J - R_J e_r) / D_J.
    constexpr unsigned int block        = 2 * dim + 2;
    const bool             axisymmetric = domain.axisymmetric();
    const auto             N            = static_cast<dealii::types::global_dof_index>(basis.n_dofs());
    dealii::IndexSet       owned_entries(N * block), relevant_entries(N * block);
    for (const auto J : basis.locally_owned_dofs())
      owned_entries.add_range(J * block, (J + 1) * block);
    for (const auto J : basis.locally_relevant_dofs())
      relevant_entries.add_range(J * block, (J + 1) * block);
    owned_entries.compress();
    relevant_entries.compress();
    dealii::LinearAlgebra::distributed::Vector<double> sums(owned_entries, relevant_entries, domain.communicator());
    const auto entry = [&](const dealii::types::global_dof_index J, const unsigned int k) -> double & {
      return sums(J * block + k);
    };
    for (const auto &cell : domain.triangulation().active_cell_iterators())
      if (cell->is_locally_owned())
        {
          const ShapeData<dim> &data = cells[cell->active_cell_index()].data;
          for (unsigned int q = 0; q < data.n_points(); ++q)
            for (unsigned int i = 0; i < data.n_dofs(); ++i)
              {
                const auto J = data.dof_indices[i];
                for (unsigned int d = 0; d < dim; ++d)
                  entry(J, d) += data.JxW[q] * data.gradients(i, q)[d];
                entry(J, dim) += data.JxW[q] * data.values(i, q);
                if (axisymmetric && data.points[q][0] > 0) // (the force's hoop term, which skips the axis)
                  entry(J, dim + 1) += data.JxW[q] / data.points[q][0] * data.values(i, q);
              }
          for (const unsigned int f : cell->face_indices())
            if (cell->face(f)->at_boundary())
              {
                const ShapeData<dim> &face = gauss.face(cell, f);
                for (unsigned int q = 0; q < face.n_points(); ++q)
                  for (unsigned int i = 0; i < face.n_dofs(); ++i)
                    for (unsigned int d = 0; d < dim; ++d)
                      entry(face.dof_indices[i], dim + 2 + d) += face.values(i, q) * face.normals[q][d] * face.JxW[q];
              }
        }
    sums.compress(dealii::VectorOperation::add);
    sums.update_ghost_values();

    const auto &cloud = basis.particles();
    for (const auto &cell : domain.triangulation().active_cell_iterators())
      if (cell->is_locally_owned())
        {
          ShapeData<dim> &data = cells[cell->active_cell_index()].data;
          data.corrected_test_gradients.reinit(data.n_dofs(), data.n_points());
          std::vector<dealii::Tensor<1, dim>> xi(data.n_dofs());
          for (unsigned int i = 0; i < data.n_dofs(); ++i)
            {
              const auto J = data.dof_indices[i];
              if (entry(J, dim) == 0)
                continue; // no point sees this particle: its test function integrates to nothing
              for (unsigned int d = 0; d < dim; ++d)
                xi[i][d] = (entry(J, dim + 2 + d) - entry(J, d) - (d == 0 ? entry(J, dim + 1) : 0.0)) / entry(J, dim);
              largest_correction = std::max(largest_correction, xi[i].norm() * cloud.spacing(J));
            }
          for (unsigned int q = 0; q < data.n_points(); ++q)
            for (unsigned int i = 0; i < data.n_dofs(); ++i)
              data.corrected_test_gradients(i, q) = data.gradients(i, q) + xi[i] * data.values(i, q);
        }
  }

  template <int dim>
  void
  NodalIntegration<dim>::spread_to_cell_quadrature(const QuadraturePointState &at_points,
                                                   QuadraturePointState &      at_gauss) const
  {
    const unsigned int n_components = at_points.n_components();
    const auto &       unit_points  = basis.cell_quadrature().get_points();
    const dealii::FE_Q<dim> q1(1);
    // scni: each particle's total (density times its weight), shared over
    // the cells at its vertex in proportion to int N_v w dV.
    std::map<unsigned int, std::vector<double>> total;
    if (rule == Rule::conforming)
      {
        for (const auto &cell : domain.triangulation().active_cell_iterators())
          if (cell->is_locally_owned())
            {
              const NodalCell &nodal = cells[cell->active_cell_index()];
              for (const unsigned int I : nodal.vertex_particle)
                total[I].resize(n_components, 0.0);
              for (unsigned int q = 0; q < nodal.data.n_points(); ++q)
                for (unsigned int k = 0; k < n_components; ++k)
                  total[nodal.particle[q]][k] = nodal.data.JxW[q] * at_points.at(cell, q)[k];
            }
        // A particle's point may sit on another rank than a cell at its vertex.
        sum_over_ranks(basis, domain.communicator(), total);
      }
    for (const auto &cell : domain.triangulation().active_cell_iterators())
      if (cell->is_locally_owned())
        {
          const NodalCell &     nodal = cells[cell->active_cell_index()];
          const ShapeData<dim> &g     = gauss.cell(cell);
          if (rule == Rule::conforming)
            {
              for (unsigned int q = 0; q < g.n_points(); ++q)
                for (unsigned int k = 0; k < n_components; ++k)
                  {
                    double density = 0;
                    for (const unsigned int v : cell->vertex_indices())
                      {
                        const unsigned int I = nodal.vertex_particle[v];
                        density += q1.shape_value(v, unit_points[q]) * total.at(I)[k] / vertex_measure.at(I);
                      }
                    at_gauss.at(cell, q)[k] = density;
                  }
              continue;
            }
          double volume = 0;
          for (unsigned int q = 0; q < g.n_points(); ++q)
            volume += g.JxW[q];
          for (unsigned int k = 0; k < n_components; ++k)
            {
              double sum = 0;
              for (unsigned int q = 0; q < nodal.data.n_points(); ++q)
                sum += nodal.data.JxW[q] * at_points.at(cell, q)[k];
              for (unsigned int q = 0; q < g.n_points(); ++q)
                at_gauss.at(cell, q)[k] = sum / volume;
            }
        }
  }

  template <int dim>
  const ShapeData<dim> &
  NodalIntegration<dim>::cell(const cell_iterator &cell) const
  {
    return cells[cell->active_cell_index()].data;
  }

  template <int dim>
  const PointMajorTable<dealii::Tensor<2, dim>> *
  NodalIntegration<dim>::hessians(const cell_iterator &cell) const
  {
    const auto &table = cells[cell->active_cell_index()].hessians;
    return table.n_elements() > 0 ? &table : nullptr;
  }

  template <int dim>
  double
  NodalIntegration<dim>::moment(const cell_iterator &cell, const unsigned int q) const
  {
    return cells[cell->active_cell_index()].moments[q];
  }

  template <int dim>
  const dealii::IndexSet &
  NodalIntegration<dim>::relevant_unknowns() const
  {
    return relevant;
  }

  template <int dim>
  const std::vector<unsigned int> &
  NodalIntegration<dim>::points_per_cell() const
  {
    return counts;
  }

  template <int dim>
  std::string
  NodalIntegration<dim>::description() const
  {
    std::ostringstream s;
    s.precision(3);
    s << "nodal integration (" << (rule == Rule::conforming ? "scni" : "snni") << "): " << n_points
      << " points (one a particle), " << n_empty_cells << " cells without a point";
    if (rule == Rule::corrected)
      s << "; consistency correction |xi| h up to " << largest_correction;
    return s.str();
  }

  template class NodalIntegration<2>;
  template class NodalIntegration<3>;
} // namespace ember
