// Separation and contact between pieces (doc/mechanics.md, "Failure and
// separation", "Contact between pieces"): failed particles' nodal domains
// cut out of the kernels, the nodal integration rebuilt around them, the
// pieces the body has broken into, and the contact forces between them.

#include <deal.II/base/quadrature.h>
#include <deal.II/base/timer.h>
#include <deal.II/fe/mapping_q1.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/vector.h>

#include <ember/base/input_error.h>
#include <ember/base/json_writer.h>
#include <ember/base/scene.h>
#include <ember/discretization/crk_basis.h>
#include <ember/discretization/discretization.h>
#include <ember/discretization/kernel_cuts.h>
#include <ember/discretization/nodal_integration.h>
#include <ember/geometry/domain.h>
#include <ember/physics/mechanics/kinematics.h>
#include <ember/physics/mechanics/mechanics.h>
#include <ember/physics/mechanics/piece_contact.h>
#include <ember/physics/mechanics/refit_balance.h>
#include <ember/rk/particle_cloud.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>
#include <sstream>

namespace ember
{
  template <int dim>
  void
  Mechanics<dim>::setup_separation()
  {
    const std::string key = "Mechanics/Separation";
    separation_interval   = context.scene.get_integer("Mechanics/Separation interval");
    if (context.scene.get(key) == "none")
      return;
    // The safeguards' defaults and what they rest on: doc/mechanics.md, "Failure and separation".
    cut_limits.correction_stretch = context.scene.get_double("Mechanics/Cut correction limit");
    cut_limits.hessian_growth     = context.scene.get_double("Mechanics/Cut second derivative limit");
    cut_limits.face_lebesgue      = context.scene.get_double("Mechanics/Cut face Lebesgue limit");
    cut_refit_keeps_energy        = context.scene.get("Mechanics/Cut refit") != "collocation";
    if (!nodal || context.scene.get("Discretization/CRK/Integration") != "scni")
      context.scene.fail(key, "cut kernels need Discretization/Method = crk with Discretization/CRK/Integration = scni");
    // A cut marks a window by its distance, which a tensor-product window does not read.
    if (context.scene.get("Discretization/CRK/Support shape") != "spherical")
      context.scene.fail(key, "cut kernels need Discretization/CRK/Support shape = spherical");
    if (!materials->any_damage())
      context.scene.fail(key, "cut kernels cut failed particles: choose a failure law (Material/Failure/Model)");
    const auto &crk = dynamic_cast<const CRKBasis<dim> &>(basis());
    cuts            = std::make_unique<KernelCuts<dim>>(1.01 * crk.particles().max_support());
    cut_correction.reinit(context.domain.triangulation(), nodal->points_per_cell(), 9);
    for (unsigned int k = 0; k < cut_correction.data.size(); k += 9)
      for (unsigned int i = 0; i < 3; ++i)
        cut_correction.data[k + 4 * i] = 1;
    if (nodal_stabilization)
      {
        uncut_hessian_size.reinit(context.domain.triangulation(), nodal->points_per_cell(), 1);
        for (const auto &cell : context.domain.triangulation().active_cell_iterators())
          if (cell->is_locally_owned())
            for (unsigned int q = 0; q < nodal->points_per_cell()[cell->active_cell_index()]; ++q)
              *uncut_hessian_size.at(cell, q) = nodal->second_derivative_size(cell, q);
      }
    context.log << "  mechanics: failed particles cut the kernels (looked for every " << separation_interval
                << " sub-steps)" << std::endl;
  }

  template <int dim>
  void
  Mechanics<dim>::index_cell_unknowns()
  {
    // Where each cell's unknowns sit among the ghosted ones: the force loop
    // gathers the displacement from there without touching PETSc.
    const auto &tria = context.domain.triangulation();
    cell_relevant.assign(tria.n_active_cells(), {});
    point_supports.assign(tria.n_active_cells(), {});
    for (const auto &cell : tria.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          for (const auto i : cell_shape(cell).dof_indices)
            {
              if (!relevant_dofs().is_element(i))
                throw RunError("mechanics: unknown " + std::to_string(i) +
                               " reaches a point of this rank but is not among its ghosted unknowns");
              cell_relevant[cell->active_cell_index()].push_back(relevant_dofs().index_within_set(i));
            }
          point_supports[cell->active_cell_index()].reinit(cell_shape(cell), nodal ? nodal->hessians(cell) : nullptr);
        }
  }

  namespace
  {
    /**
     * Whether particle @p I still sees, among @p candidates and itself, at
     * least dim + 1 particles not on one line (plane) within their supports
     * and not behind a cut: what the moment matrix of a linear basis needs.
     * A particle seen only past the corner of a hole does not count (the
     * holes grown by 5%): points a little off the particle, where its
     * gradients are differenced and its nodal domain integrated, would not
     * see it. The seen offsets' scatter must have a determinant of at least
     * 0.1 h^(2 dim), against 36 h^4 for a whole neighbourhood of a square
     * lattice with a = 2 h: at 1e-6 a particle beside the hole of a single failed
     * particle (the fragmenting ring, prm/fragmenting_ring_copper.prm) stayed
     * on with a nearly singular moment matrix, and its gradients raised
     * omega_max sixty-fold and drove the run unstable.
     */
    template <int dim>
    bool
    sees_enough_particles(const rk::ParticleCloud<dim> &                      cloud,
                          const KernelCuts<dim> &                             cuts,
                          const unsigned int                                  I,
                          const std::vector<dealii::types::global_dof_index> &candidates)
    {
      const dealii::Point<dim> &X = cloud.position(I);
      std::vector<dealii::Tensor<1, dim>> seen;
      for (const auto J : candidates)
        if (!cuts.contains(J) && X.distance(cloud.position(J)) < cloud.support(J) &&
            (J == I || !cuts.blocks(cloud.position(J), X, 0.05)))
          seen.push_back(cloud.position(J) - X);
      if (seen.size() < dim + 1)
        return false;
      dealii::Tensor<1, dim> mean;
      for (const auto &d : seen)
        mean += d / double(seen.size());
      dealii::Tensor<2, dim> scatter;
      for (const auto &d : seen)
        scatter += dealii::outer_product(d - mean, d - mean);
      const double h = cloud.spacing(I);
      return dealii::determinant(scatter) > 1e-1 * std::pow(h * h, dim);
    }
  } // namespace

  template <int dim>
  void
  Mechanics<dim>::cut_failed_particles()
  {
    // The look costs too, found or not: the timer holds both.
    dealii::TimerOutput::Scope scope(context.timer, "mechanics: kernel cuts");
    substeps_since_separation = 0;
    unsigned int added        = cut_nodal_domains([&](const cell_iterator &cell, const unsigned int q, unsigned int) {
      return material(cell).failed(material_state.at(cell, q));
    });
    if (added == 0)
      return;
    added += break_off_isolated();
    // F before the cut, for the corrections K that keep the material's F
    // continuous, and the coefficients the refit starts from.
    const std::vector<dealii::Tensor<2, 3>>    F_old   = kinematic_gradients();
    const std::array<std::vector<double>, dim> u_uncut = u, v_uncut = v;
    const auto                                 before  = rebuild_around_cuts(&added);
    refit_coefficients(*before);
    std::vector<dealii::Tensor<2, 3>> F_new = kinematic_gradients();
    unsigned int nearly_folded = 0;
    while (const unsigned int folded = break_off_folded(F_old, F_new, nearly_folded))
      {
        // Each round refits from the integration before the cut, so the
        // displacement stays the one the run had.
        context.log << "  mechanics: t = " << time_now << " s: " << folded
                    << " particles whose points the rebuilt kinematics fold (" << nearly_folded
                    << " of them nearly: a cut correction stretching past " << cut_limits.correction_stretch
                    << ") break off" << std::endl;
        added += folded + break_off_isolated();
        u = u_uncut;
        v = v_uncut;
        communicate_displacement();
        rebuild_around_cuts(&added);
        refit_coefficients(*before);
        F_new = kinematic_gradients();
      }
    carry_cut_corrections(F_old, F_new);
    if (const unsigned int extrapolating = cut_boundary_faces())
      context.log << "  mechanics: t = " << time_now << " s: " << extrapolating
                  << " boundary face points whose cut support extrapolates (Lebesgue constant above "
                  << cut_limits.face_lebesgue << ") reach nothing" << std::endl;
    if (nodal_stabilization)
      rebase_stabilization();
    // The cut supports change the highest frequency: the stable step is re-estimated.
    if (eigenvalue_step)
      calibrate_stable_step();
    ++n_kernel_cuts;
    context.log << "  mechanics: t = " << time_now << " s: " << added << " particles failed or broke off, kernels cut ("
                << cuts->n_cut_particles() << " in all)" << std::endl;
  }

  template <int dim>
  unsigned int
  Mechanics<dim>::cut_nodal_domains(
    const std::function<bool(const cell_iterator &, unsigned int, unsigned int)> &chosen)
  {
    const auto &                                                            crk = dynamic_cast<const CRKBasis<dim> &>(basis());
    std::map<unsigned int, std::vector<typename KernelCuts<dim>::Quadrant>> found;
    for (const auto &cell : context.domain.triangulation().active_cell_iterators())
      if (cell->is_locally_owned())
        for (unsigned int q = 0; q < cell_shape(cell).n_points(); ++q)
          {
            const unsigned int I = nodal->particle(cell, q);
            if (!cuts->contains(I) && chosen(cell, q, I))
              found[I] = KernelCuts<dim>::nodal_domain(cell, crk.particles().position(I));
          }
    return cuts->cut(context.domain.communicator(), found);
  }

  template <int dim>
  unsigned int
  Mechanics<dim>::break_off_isolated()
  {
    // A particle the cuts leave seeing too few others for a linear
    // reproduction breaks off with them (a piece of one particle), until none does.
    const auto & crk   = dynamic_cast<const CRKBasis<dim> &>(basis());
    unsigned int added = 0;
    for (unsigned int more = 1; more > 0; added += more)
      more = cut_nodal_domains([&](const cell_iterator &cell, unsigned int, const unsigned int I) {
        // Far from every cut a particle sees all it saw before.
        return cuts->near(cell->bounding_box()) &&
               !sees_enough_particles(crk.particles(), *cuts, I, cell_shape(cell).dof_indices);
      });
    return added;
  }

  template <int dim>
  unsigned int
  Mechanics<dim>::break_off_folded(const std::vector<dealii::Tensor<2, 3>> &F_old,
                                   const std::vector<dealii::Tensor<2, 3>> &F_new,
                                   unsigned int &                           nearly_folded)
  {
    // The rebuilt shape functions give a point near the cut a new F; the
    // correction K = F_new^-1 F_old K_old keeps what the material sees, but
    // where F_new is folded the point has lost the support that kept its
    // motion admissible, and any further motion inverts it: its particle
    // breaks off, as a too thinly covered one does. Nearly folded, K is so
    // large that the point's stiffness alone sets the stable step. A point
    // the rebuild left as it was (its F the same, to the bit) is not judged:
    // a limit lowered on resuming must not break off what no cut reached.
    std::set<unsigned int> folded, nearly;
    std::size_t            p = 0;
    for (const auto &cell : context.domain.triangulation().active_cell_iterators())
      if (cell->is_locally_owned())
        for (unsigned int q = 0; q < cell_shape(cell).n_points(); ++q, ++p)
          {
            const unsigned int I = nodal->particle(cell, q);
            if (cuts->contains(I) || F_new[p] == F_old[p])
              continue;
            if (!(dealii::determinant(F_new[p]) > 0))
              folded.insert(I);
            else if (!(largest_principal_stretch(dealii::invert(F_new[p]) * F_old[p] * correction(cell, q)) <=
                       cut_limits.correction_stretch))
              nearly.insert(I);
          }
    for (const unsigned int I : folded)
      nearly.erase(I);
    nearly_folded = dealii::Utilities::MPI::sum(static_cast<unsigned int>(nearly.size()), context.domain.communicator());
    folded.insert(nearly.begin(), nearly.end());
    return cut_nodal_domains(
      [&](const cell_iterator &, unsigned int, const unsigned int I) { return folded.count(I) > 0; });
  }

  template <int dim>
  unsigned int
  Mechanics<dim>::cut_boundary_faces()
  {
    // The uncut face data would still tie a wall or a symmetry plane to
    // particles the cuts have separated (free particles among them), through
    // shape functions the body no longer has. Each face near a cut takes the
    // basis at its points with the cut windows, in the cell's list of
    // unknowns as before (CRKBasis evaluates a cell's candidates), keeping
    // its points, weights and normals.
    const auto &                          crk     = dynamic_cast<const CRKBasis<dim> &>(basis());
    const auto &                          mapping = dealii::StaticMappingQ1<dim>::mapping;
    cut_face_shapes.clear();
    unsigned int extrapolating = 0;
    for (const auto &cell : context.domain.triangulation().active_cell_iterators())
      if (cell->is_locally_owned() && !forced_faces[cell->active_cell_index()].empty() &&
          cuts->near(cell->bounding_box()))
        for (const ForcedFace &forced : forced_faces[cell->active_cell_index()])
          {
            ShapeData<dim>                  data = context.discretization.shapes().face(cell, forced.face);
            std::vector<dealii::Point<dim>> units;
            for (const auto &x : data.points)
              units.push_back(mapping.transform_real_to_unit_cell(cell, x));
            // All the face's points at once; only a face with a point inside a
            // hole (which no window reaches: a crack face touches nothing) is
            // evaluated point by point.
            std::vector<ShapeData<dim>> evaluated(1);
            try
              {
                crk.reinit(cell, dealii::Quadrature<dim>(units), evaluated[0], cuts.get());
              }
            catch (const UncoveredPoint &)
              {
                evaluated.assign(units.size(), ShapeData<dim>());
                for (unsigned int q = 0; q < units.size(); ++q)
                  try
                    {
                      crk.reinit(cell, dealii::Quadrature<dim>(std::vector<dealii::Point<dim>>{units[q]}), evaluated[q], cuts.get());
                    }
                  catch (const UncoveredPoint &)
                    {
                      evaluated[q].resize(data.n_dofs(), 1);
                      evaluated[q].dof_indices = data.dof_indices;
                    }
              }
            for (unsigned int q = 0; q < data.n_points(); ++q)
              {
                const bool            batch = evaluated.size() == 1;
                const ShapeData<dim> &at    = batch ? evaluated[0] : evaluated[q];
                const unsigned int    r     = batch ? q : 0;
                if (at.dof_indices != data.dof_indices)
                  {
                    std::ostringstream where;
                    where << "mechanics: the cut basis lists other unknowns than the face data of the boundary face "
                             "centred at ("
                          << cell->face(forced.face)->center() << ")";
                    throw RunError(where.str());
                  }
                double lebesgue = 0;
                for (unsigned int i = 0; i < data.n_dofs(); ++i)
                  lebesgue += std::abs(at.values(i, r));
                // An extrapolating point reaches nothing, as a point in a hole.
                const bool reaches = lebesgue <= cut_limits.face_lebesgue;
                extrapolating += reaches ? 0 : 1;
                for (unsigned int i = 0; i < data.n_dofs(); ++i)
                  {
                    data.values(i, q)    = reaches ? at.values(i, r) : 0.0;
                    data.gradients(i, q) = reaches ? at.gradients(i, r) : dealii::Tensor<1, dim>();
                  }
              }
            cut_face_shapes[{cell->active_cell_index(), forced.face}] = std::move(data);
          }
    return dealii::Utilities::MPI::sum(extrapolating, context.domain.communicator());
  }

  template <int dim>
  std::array<std::vector<double>, dim>
  Mechanics<dim>::relevant_velocity() const
  {
    std::array<std::vector<double>, dim> relevant_v;
    for (unsigned int c = 0; c < dim; ++c)
      {
        relevant_v[c].resize(relevant_indices.size());
        ghost_values(c, v[c], velocity_output[c], relevant_v[c]);
      }
    return relevant_v;
  }

  namespace
  {
    /** A collocation equation: a point's particle, its new shape values (unknown, value), u and v before the cut. */
    template <int dim>
    struct CollocationRow
    {
      unsigned int                                  particle;
      std::vector<std::pair<unsigned int, double>> entries;
      std::array<double, 2 * dim>                   target{};
    };

    /**
     * Solve the collocation rows of every rank for the coefficients of their
     * particles (the set A, the columns in increasing particle order), the
     * other unknowns' @p value_of(I, component, velocity) moved to the right;
     * every rank solves the same small dense system. Returns each particle of
     * A's column and the solutions (u components, then v components).
     */
    template <int dim, typename ValueOf>
    std::pair<std::map<unsigned int, unsigned int>, std::array<dealii::Vector<double>, 2 * dim>>
    solve_collocation(const MPI_Comm comm, const std::vector<CollocationRow<dim>> &rows, const ValueOf &value_of)
    {
      std::vector<unsigned int> mine;
      for (const auto &row : rows)
        mine.push_back(row.particle);
      std::map<unsigned int, unsigned int> column;
      for (const auto &theirs : dealii::Utilities::MPI::all_gather(comm, mine))
        for (const unsigned int J : theirs)
          column.emplace(J, 0);
      unsigned int n = 0;
      for (auto &[J, j] : column)
        j = n++;
      std::array<dealii::Vector<double>, 2 * dim> solution;
      if (n == 0)
        return {column, solution};
      // Each row as numbers: its column, its entries in A's columns (count, then pairs), its right-hand sides.
      std::vector<double> packed;
      for (const auto &row : rows)
        {
          std::array<double, 2 * dim>                   rhs = row.target;
          std::vector<std::pair<unsigned int, double>> in_A;
          for (const auto &[I, value] : row.entries)
            if (column.count(I) > 0)
              in_A.emplace_back(column.at(I), value);
            else
              for (unsigned int c = 0; c < dim; ++c)
                {
                  rhs[c] -= value * value_of(I, c, false);
                  rhs[dim + c] -= value * value_of(I, c, true);
                }
          packed.push_back(column.at(row.particle));
          packed.push_back(in_A.size());
          for (const auto &[j, value] : in_A)
            packed.insert(packed.end(), {double(j), value});
          packed.insert(packed.end(), rhs.begin(), rhs.end());
        }
      dealii::FullMatrix<double>                  A(n, n);
      std::array<dealii::Vector<double>, 2 * dim> rhs;
      for (auto &b : rhs)
        b.reinit(n);
      for (const auto &theirs : dealii::Utilities::MPI::all_gather(comm, packed))
        for (std::size_t k = 0; k < theirs.size();)
          {
            const auto r = static_cast<unsigned int>(theirs[k++]);
            for (auto m = static_cast<unsigned int>(theirs[k++]); m > 0; --m, k += 2)
              A(r, static_cast<unsigned int>(theirs[k])) += theirs[k + 1];
            for (unsigned int b = 0; b < 2 * dim; ++b)
              rhs[b][r] = theirs[k++];
          }
      A.gauss_jordan();
      for (unsigned int b = 0; b < 2 * dim; ++b)
        {
          solution[b].reinit(n);
          A.vmult(solution[b], rhs[b]);
        }
      return {column, solution};
    }
  } // namespace

  template <int dim>
  std::unique_ptr<NodalIntegration<dim>>
  Mechanics<dim>::rebuild_around_cuts(unsigned int *added)
  {
    // The new integration keeps every cell's list of unknowns, so the
    // boundary faces' indices into it and the ghosted vectors stay valid.
    // The old one stays in place while the new is built: a particle with
    // points of its nodal domain that too few particles cover past the cuts
    // (sees_enough_particles looks at the particle only) breaks off, and the
    // new is built again, with the attempt that found it as the layout, so
    // that only what its cut reaches is integrated again. In the 3d bar at
    // 1000 m/s, 158 of 173 cut events needed such a second attempt; it saves
    // little, as those particles sit beside the cuts that left them thin.
    const auto &                           crk = dynamic_cast<const CRKBasis<dim> &>(basis());
    std::unique_ptr<NodalIntegration<dim>> rebuilt, attempt;
    while (!rebuilt)
      {
        std::vector<unsigned int> uncovered;
        try
          {
            auto built = std::make_unique<NodalIntegration<dim>>(crk,
                                                                 context.discretization.shapes(),
                                                                 context.domain,
                                                                 cells_needing_points,
                                                                 NodalIntegration<dim>::Rule::conforming,
                                                                 nodal_stabilization,
                                                                 cuts.get(),
                                                                 attempt ? attempt.get() : nodal.get());
            uncovered = built->uncovered_particles();
            (uncovered.empty() ? rebuilt : attempt) = std::move(built);
          }
        catch (const UncoveredParticles &e) // a particle's own point: the layout stays
          {
            uncovered = e.particles;
          }
        if (!uncovered.empty())
          break_off_uncovered(uncovered, added);
      }
    attempt.reset();
    rebuilt->keep_cut_point_measures(*nodal);
    auto before = std::move(nodal);
    nodal       = std::move(rebuilt);
    if (const unsigned int dropped = limit_cut_second_derivatives())
      context.log << "  mechanics: t = " << time_now << " s: " << dropped
                  << " points near the cuts whose second derivatives grew past " << cut_limits.hessian_growth
                  << " times their uncut size drop the stabilization" << std::endl;
    index_cell_unknowns();
    if (piece_contact)
      piece_contact->set_pieces(piece_labels().first, all_displacement_coefficients());
    return before;
  }

  template <int dim>
  void
  Mechanics<dim>::break_off_uncovered(const std::vector<unsigned int> &uncovered, unsigned int *added)
  {
    const std::string what = UncoveredParticles(uncovered).what();
    if (added == nullptr) // a checkpoint's cuts are those its run rebuilt with
      throw RunError(what);
    const std::set<unsigned int> chosen(uncovered.begin(), uncovered.end());
    const unsigned int           broken = cut_nodal_domains([&](const cell_iterator &, unsigned int, const unsigned int I) {
      return chosen.count(I) > 0;
    });
    if (broken == 0) // each rebuild must cut more, or it would repeat itself
      throw RunError("mechanics: " + what + ", but none of them could be cut");
    context.log << "  mechanics: t = " << time_now << " s: " << broken
                << " particles whose nodal domains the cuts leave too thinly covered break off" << std::endl;
    *added += broken + break_off_isolated();
  }

  template <int dim>
  unsigned int
  Mechanics<dim>::limit_cut_second_derivatives()
  {
    if (!nodal_stabilization)
      return 0;
    unsigned int dropped = 0;
    for (const auto &cell : context.domain.triangulation().active_cell_iterators())
      if (cell->is_locally_owned() && cuts->near(cell->bounding_box()))
        for (unsigned int q = 0; q < nodal->points_per_cell()[cell->active_cell_index()]; ++q)
          if (nodal->second_derivative_size(cell, q) > cut_limits.hessian_growth * *uncut_hessian_size.at(cell, q))
            {
              nodal->drop_second_derivatives(cell, q);
              ++dropped;
            }
    return dealii::Utilities::MPI::sum(dropped, context.domain.communicator());
  }

  template <int dim>
  void
  Mechanics<dim>::refit_coefficients(const NodalIntegration<dim> &before)
  {
    // Cut kernels change what the coefficients mean near the cut: the same
    // coefficients would move the particles there (and jump their strain).
    // The coefficients of the particles whose shape values changed (the set
    // A) are re-solved so that each of them keeps its displacement and
    // velocity, u_new(X_J) = u_old(X_J) for J in A, the others' coefficients
    // fixed: a collocation on A.
    const auto relevant_v = relevant_velocity();
    const auto value_of   = [&](const unsigned int I, const unsigned int c, const bool velocity) {
      const auto k = relevant_dofs().index_within_set(I);
      return velocity ? relevant_v[c][k] : relevant_u[c][k];
    };
    // This rank's points whose shape values changed.
    std::vector<CollocationRow<dim>> rows;
    for (const auto &cell : context.domain.triangulation().active_cell_iterators())
      if (cell->is_locally_owned())
        for (unsigned int q = 0; q < cell_shape(cell).n_points(); ++q)
          {
            const unsigned int J = nodal->particle(cell, q);
            if (cuts->contains(J))
              continue;
            const auto &        unknowns = cell_shape(cell).dof_indices;
            CollocationRow<dim> row{J, {}, {}};
            bool                changed = false;
            for (unsigned int i = 0; i < unknowns.size(); ++i)
              {
                const double old_value = before.particle_value(cell, i, q), value = nodal->particle_value(cell, i, q);
                changed |= std::abs(value - old_value) > 1e-14;
                for (unsigned int c = 0; c < dim; ++c)
                  {
                    row.target[c] += old_value * value_of(unknowns[i], c, false);
                    row.target[dim + c] += old_value * value_of(unknowns[i], c, true);
                  }
                if (value != 0)
                  row.entries.emplace_back(unknowns[i], value);
              }
            if (changed)
              rows.push_back(row);
          }
    const auto [column, solution] = solve_collocation<dim>(context.domain.communicator(), rows, value_of);
    if (column.empty())
      return;
    const std::array<std::vector<double>, dim> v_before = v;
    std::vector<unsigned int>                  refitted;
    for (unsigned int k = 0; k < owned_indices.size(); ++k)
      if (const auto j = column.find(owned_indices[k]); j != column.end())
        {
          refitted.push_back(k);
          for (unsigned int b = 0; b < 2 * dim; ++b)
            (b < dim ? u[b] : v[b - dim])[k] = solution[b][j->second];
        }
    if (cut_refit_keeps_energy)
      restore_refitted_kinetic_energy(refitted, v_before);
    communicate_displacement();
  }

  template <int dim>
  void
  Mechanics<dim>::restore_refitted_kinetic_energy(const std::vector<unsigned int> &         refitted,
                                                  const std::array<std::vector<double>, dim> &v_before)
  {
    // Scaling the spread by more would amplify the collocation's noise.
    constexpr double max_refit_scale = 2;
    // A held component keeps the velocity its condition imposes: changing
    // it would book the change as the reaction's work at the next sub-step.
    std::array<std::vector<bool>, dim> is_held;
    for (auto &flags : is_held)
      flags.assign(owned_indices.size(), false);
    for (const auto &h : held)
      is_held[h.component][h.k] = true;
    for (unsigned int c = 0; c < dim; ++c)
      {
        std::vector<unsigned int> entries;
        std::vector<double>       before;
        for (const unsigned int k : refitted)
          if (!is_held[c][k])
            {
              entries.push_back(k);
              before.push_back(v_before[c][k]);
            }
        const RefitBalance balance = restore_momentum_and_kinetic_energy(
          context.domain.communicator(), lumped_mass, entries, before, v[c], max_refit_scale);
        if (balance.unrestored != 0)
          context.log << "  mechanics: t = " << time_now << " s: the refit's velocity spread (component " << c
                      << ") needed a scale past " << max_refit_scale << "; " << balance.unrestored
                      << " J of kinetic energy left unrestored" << std::endl;
      }
  }

  template <int dim>
  std::vector<dealii::Tensor<2, 3>>
  Mechanics<dim>::kinematic_gradients()
  {
    std::vector<dealii::Tensor<2, 3>> gradients;
    CellState                         s;
    ForceTotals                       totals;
    for (const auto &cell : context.domain.triangulation().active_cell_iterators())
      if (cell->is_locally_owned())
        {
          uncorrected_kinematics(cell, cell_shape(cell), s);
          gradients.insert(gradients.end(), s.F.begin(), s.F.end());
        }
    return gradients;
  }

  template <int dim>
  void
  Mechanics<dim>::carry_cut_corrections(const std::vector<dealii::Tensor<2, 3>> &F_old,
                                        const std::vector<dealii::Tensor<2, 3>> &F_new)
  {
    std::size_t p = 0;
    for (const auto &cell : context.domain.triangulation().active_cell_iterators())
      if (cell->is_locally_owned())
        for (unsigned int q = 0; q < cell_shape(cell).n_points(); ++q, ++p)
          {
            double *             stored = cut_correction.at(cell, q);
            dealii::Tensor<2, 3> K;
            for (unsigned int i = 0; i < 3; ++i)
              for (unsigned int j = 0; j < 3; ++j)
                K[i][j] = stored[3 * i + j];
            // A cut particle's point carries nothing: its correction does not
            // matter. Every other point's F_new is unfolded (break_off_folded).
            if (cuts->contains(nodal->particle(cell, q)))
              continue;
            K = dealii::invert(F_new[p]) * F_old[p] * K;
            for (unsigned int i = 0; i < 3; ++i)
              for (unsigned int j = 0; j < 3; ++j)
                stored[3 * i + j] = K[i][j];
          }
  }

  template <int dim>
  void
  Mechanics<dim>::rebase_stabilization()
  {
    // The stabilization integrates the change of the second derivatives G_d;
    // a cut changes the supports, not the motion, so G_d's reference is
    // re-taken from the new supports and the stress S keeps its value.
    // (Releasing S where the second derivatives changed, its energy booked
    // as dissipated, closed the separating strip's account to 0.8% instead
    // of 0.18%: the released forces ring.)
    constexpr unsigned int block = dim * dim * dim;
    for (const auto &cell : context.domain.triangulation().active_cell_iterators())
      if (cell->is_locally_owned())
        {
          const auto &positions = cell_relevant[cell->active_cell_index()];
          const auto &supports  = point_supports[cell->active_cell_index()];
          for (unsigned int q = 0; q < cell_shape(cell).n_points(); ++q)
            {
              const auto at      = supports.at_point(q);
              double *   history = stabilization_state.at(cell, q);
              std::fill(history + block, history + 2 * block, 0.0);
              for (unsigned int e = 0; e < at.n_hessian; ++e)
                {
                  const unsigned int            k = at.local[at.hessian_entry[e]];
                  const dealii::Tensor<2, dim> &H = at.hessian[e];
                  for (unsigned int d = 0; d < dim; ++d)
                    for (unsigned int c = 0; c < dim; ++c)
                      for (unsigned int b = 0; b < dim; ++b)
                        history[block + d * dim * dim + c * dim + b] += relevant_u[c][positions[k]] * H[b][d];
                }
            }
        }
  }

  namespace
  {
    /** The root of @p i in the union-find forest @p parent, halving the path. */
    unsigned int
    find_root(std::vector<unsigned int> &parent, unsigned int i)
    {
      while (parent[i] != i)
        {
          parent[i] = parent[parent[i]];
          i         = parent[i];
        }
      return i;
    }
  } // namespace

  template <int dim>
  std::pair<std::vector<unsigned int>, std::vector<bool>>
  Mechanics<dim>::piece_labels() const
  {
    // Each point joins the particles its support reaches (nonzero gradient,
    // or value: a finite element's node); every rank unites all ranks' lists.
    std::vector<unsigned int> links; // count, then the particles, point after point
    for (const auto &cell : context.domain.triangulation().active_cell_iterators())
      if (cell->is_locally_owned())
        {
          const ShapeData<dim> &data = cell_shape(cell);
          for (unsigned int q = 0; q < data.n_points(); ++q)
            {
              std::vector<unsigned int> reached;
              for (unsigned int i = 0; i < data.n_dofs(); ++i)
                if (data.gradients(i, q).norm_square() > 0)
                  reached.push_back(data.dof_indices[i]);
              links.push_back(reached.size());
              links.insert(links.end(), reached.begin(), reached.end());
            }
        }
    const unsigned int        N = basis().n_dofs();
    std::vector<unsigned int> parent(N);
    std::iota(parent.begin(), parent.end(), 0u);
    std::vector<bool> free(N, true);
    for (const auto &list : dealii::Utilities::MPI::all_gather(context.domain.communicator(), links))
      for (std::size_t k = 0; k < list.size();)
        {
          const unsigned int n = list[k++];
          for (unsigned int j = 0; j < n; ++j)
            {
              free[list[k + j]]                       = false;
              parent[find_root(parent, list[k + j])] = find_root(parent, list[k]);
            }
          k += n;
        }
    for (unsigned int I = 0; I < N; ++I)
      parent[I] = find_root(parent, I);
    return {parent, free};
  }

  template <int dim>
  void
  Mechanics<dim>::write_fragments(JsonValue &results) const
  {
    const auto [piece_of, free] = piece_labels();
    // Per owned particle: id, mass, force (the pieces' balances).
    std::vector<double> particles;
    for (unsigned int k = 0; k < owned_indices.size(); ++k)
      {
        particles.push_back(owned_indices[k]);
        particles.push_back(lumped_mass[k]);
        for (unsigned int c = 0; c < dim; ++c)
          particles.push_back(f[c][k]);
      }
    const auto all_owned = dealii::Utilities::MPI::gather(context.domain.communicator(), particles);
    if (dealii::Utilities::MPI::this_mpi_process(context.domain.communicator()) != 0)
      return;
    // The pieces: mass, net force against the sum of its particles' force magnitudes.
    struct Piece
    {
      double                 mass = 0, force_magnitude = 0;
      dealii::Tensor<1, dim> force;
    };
    std::map<unsigned int, Piece> pieces;
    unsigned int                  n_free = 0;
    for (const auto &list : all_owned)
      for (std::size_t k = 0; k < list.size(); k += 2 + dim)
        {
          const auto I = static_cast<unsigned int>(list[k]);
          if (free[I])
            {
              ++n_free;
              continue;
            }
          Piece &piece = pieces[piece_of[I]];
          piece.mass += list[k + 1];
          dealii::Tensor<1, dim> force;
          for (unsigned int c = 0; c < dim; ++c)
            force[c] = list[k + 2 + c];
          piece.force += force;
          piece.force_magnitude += force.norm();
        }
    double total = 0, largest = 0, imbalance = 0;
    for (const auto &[root, piece] : pieces)
      {
        total += piece.mass;
        largest = std::max(largest, piece.mass);
        if (piece.force_magnitude > 0)
          imbalance = std::max(imbalance, piece.force.norm() / piece.force_magnitude);
      }
    // Flat numbers (the tests compare those), then the pieces' masses.
    results["fragments"]                      = static_cast<unsigned long>(pieces.size());
    results["free_particles"]                 = static_cast<unsigned long>(n_free);
    results["largest_fragment_mass_fraction"] = total > 0 ? largest / total : 0.0;
    results["fragment_force_imbalance"]       = imbalance;
    JsonValue &masses                         = results["fragment_masses"];
    for (const auto &[root, piece] : pieces)
      masses.push_back(JsonValue(piece.mass));
  }

  template <int dim>
  void
  Mechanics<dim>::setup_piece_contact()
  {
    const std::string key = "Mechanics/Piece contact";
    if (context.scene.get(key) == "none")
      return;
    const auto *crk = dynamic_cast<const CRKBasis<dim> *>(&basis());
    if (crk == nullptr)
      context.scene.fail(key, "contact between pieces acts on particles: use Discretization/Method = crk");
    // Every rank holds every particle's site and spacing (a contact partner may be anywhere).
    std::vector<double> mine;
    for (const auto I : crk->particles().locally_owned())
      {
        mine.push_back(I);
        for (unsigned int d = 0; d < dim; ++d)
          mine.push_back(crk->particles().position(I)[d]);
        mine.push_back(crk->particles().spacing(I));
      }
    const unsigned int              N = basis().n_dofs();
    std::vector<dealii::Point<dim>> sites(N);
    std::vector<double>             spacing(N);
    for (const auto &theirs : dealii::Utilities::MPI::all_gather(context.domain.communicator(), mine))
      for (std::size_t k = 0; k < theirs.size(); k += dim + 2)
        {
          const auto I = static_cast<unsigned int>(theirs[k]);
          for (unsigned int d = 0; d < dim; ++d)
            sites[I][d] = theirs[k + 1 + d];
          spacing[I] = theirs[k + 1 + dim];
        }
    piece_contact = std::make_unique<PieceContact<dim>>(std::move(sites),
                                                        std::move(spacing),
                                                        *std::max_element(reference_modulus.begin(), reference_modulus.end()),
                                                        context.scene.get_positive_double("Mechanics/Piece contact stiffness"),
                                                        context.scene.get_positive_double("Mechanics/Piece contact distance"),
                                                        context.domain.axisymmetric());
    piece_contact->set_pieces(piece_labels().first, all_displacement_coefficients());
  }

  template <int dim>
  void
  Mechanics<dim>::add_piece_contact_forces()
  {
    dealii::TimerOutput::Scope scope(context.timer, "mechanics: piece contact");
    std::vector<unsigned int>  owned(owned_indices.begin(), owned_indices.end());
    const double               energy = piece_contact->add_forces(all_displacement_coefficients(), owned, f);
    this->energy.stored += dealii::Utilities::MPI::sum(energy, context.domain.communicator());
  }

  template <int dim>
  std::vector<dealii::Tensor<1, dim>>
  Mechanics<dim>::all_displacement_coefficients() const
  {
    std::vector<double> mine;
    for (unsigned int k = 0; k < owned_indices.size(); ++k)
      {
        mine.push_back(owned_indices[k]);
        for (unsigned int c = 0; c < dim; ++c)
          mine.push_back(u[c][k]);
      }
    std::vector<dealii::Tensor<1, dim>> displacement(basis().n_dofs());
    for (const auto &theirs : dealii::Utilities::MPI::all_gather(context.domain.communicator(), mine))
      for (std::size_t k = 0; k < theirs.size(); k += dim + 1)
        for (unsigned int c = 0; c < dim; ++c)
          displacement[static_cast<unsigned int>(theirs[k])][c] = theirs[k + 1 + c];
    return displacement;
  }

#define EMBER_INSTANTIATE_SEPARATION(dim)                                   \
  template void Mechanics<dim>::setup_separation();                         \
  template void Mechanics<dim>::index_cell_unknowns();                      \
  template void Mechanics<dim>::cut_failed_particles();                     \
  template void Mechanics<dim>::rebase_stabilization();                     \
  template void Mechanics<dim>::refit_coefficients(const NodalIntegration<dim> &); \
  template void Mechanics<dim>::restore_refitted_kinetic_energy(const std::vector<unsigned int> &, \
                                                                const std::array<std::vector<double>, dim> &); \
  template std::unique_ptr<NodalIntegration<dim>> Mechanics<dim>::rebuild_around_cuts(unsigned int *); \
  template void Mechanics<dim>::break_off_uncovered(const std::vector<unsigned int> &, unsigned int *); \
  template unsigned int Mechanics<dim>::limit_cut_second_derivatives();      \
  template unsigned int Mechanics<dim>::cut_nodal_domains(                  \
    const std::function<bool(const cell_iterator &, unsigned int, unsigned int)> &); \
  template unsigned int Mechanics<dim>::break_off_isolated();               \
  template unsigned int Mechanics<dim>::break_off_folded(const std::vector<dealii::Tensor<2, 3>> &,   \
                                                         const std::vector<dealii::Tensor<2, 3>> &,   \
                                                         unsigned int &);                             \
  template unsigned int Mechanics<dim>::cut_boundary_faces();                       \
  template std::array<std::vector<double>, dim> Mechanics<dim>::relevant_velocity() const; \
  template std::vector<dealii::Tensor<2, 3>> Mechanics<dim>::kinematic_gradients(); \
  template void Mechanics<dim>::carry_cut_corrections(const std::vector<dealii::Tensor<2, 3>> &, \
                                                      const std::vector<dealii::Tensor<2, 3>> &); \
  template void Mechanics<dim>::write_fragments(JsonValue &) const;        \
  template void Mechanics<dim>::setup_piece_contact();                      \
  template void Mechanics<dim>::add_piece_contact_forces();                 \
  template std::vector<dealii::Tensor<1, dim>> Mechanics<dim>::all_displacement_coefficients() const; \
  template std::pair<std::vector<unsigned int>, std::vector<bool>> Mechanics<dim>::piece_labels() const;

  EMBER_INSTANTIATE_SEPARATION(2)
  EMBER_INSTANTIATE_SEPARATION(3)
#undef EMBER_INSTANTIATE_SEPARATION
} // namespace ember
