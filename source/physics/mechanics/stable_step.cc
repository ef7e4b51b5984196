// The stable sub-step from the spectrum of the discrete operator: a few Lanczos
// iterations on M^-1/2 K M^-1/2, K the stiffness of the current state applied
// by central differences of the force, so that every term the force loop has
// (material, F-bar, hourglass control, penalties, Nitsche terms, contact) is in
// the estimate without a stiffness matrix of its own.

#include <deal.II/base/function.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/symmetric_tensor.h>

#include <ember/base/input_error.h>
#include <ember/base/site_hash.h>
#include <ember/discretization/kernel_cuts.h>
#include <ember/discretization/nodal_integration.h>
#include <ember/geometry/domain.h>
#include <ember/physics/mechanics/kinematics.h>
#include <ember/physics/mechanics/mechanics.h>
#include <ember/physics/mechanics/piece_contact.h>
#include <ember/physics/mechanics/particle_plane_contact.h>
#include <ember/physics/mechanics/piece_contact.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>

namespace ember
{
  namespace
  {
    /**
     * The largest eigenvalue of the symmetric tridiagonal matrix with
     * diagonal @p alpha and off-diagonal beta[0 .. n-2] (bisection on Sturm
     * counts), and its unit eigenvector (the three-term recurrence, which is
     * stable for an extreme eigenvalue).
     */
    std::pair<double, std::vector<double>>
    largest_ritz_pair(const std::vector<double> &alpha, const std::vector<double> &beta)
    {
      const std::size_t n = alpha.size();
      // Gershgorin brackets the spectrum.
      double low = std::numeric_limits<double>::max(), high = -low;
      for (std::size_t i = 0; i < n; ++i)
        {
          const double radius = (i > 0 ? std::abs(beta[i - 1]) : 0.0) + (i + 1 < n ? std::abs(beta[i]) : 0.0);
          low                 = std::min(low, alpha[i] - radius);
          high                = std::max(high, alpha[i] + radius);
        }
      // Eigenvalues above x: sign changes of the Sturm sequence.
      const auto count_above = [&](const double x) {
        unsigned int above = 0;
        double       d     = 1;
        for (std::size_t i = 0; i < n; ++i)
          {
            const double coupling = i > 0 ? beta[i - 1] * beta[i - 1] : 0.0;
            d                     = alpha[i] - x - (i > 0 ? coupling / d : 0.0);
            if (d == 0)
              d = 1e-300;
            if (d > 0)
              ++above;
          }
        return above;
      };
      for (unsigned int iteration = 0; iteration < 200 && high - low > 1e-15 * std::abs(high); ++iteration)
        {
          const double middle = 0.5 * (low + high);
          (count_above(middle) > 0 ? low : high) = middle;
        }
      const double theta = high;
      std::vector<double> s(n);
      s[0] = 1;
      if (n > 1)
        s[1] = (theta - alpha[0]) / beta[0];
      for (std::size_t i = 1; i + 1 < n; ++i)
        s[i + 1] = ((theta - alpha[i]) * s[i] - beta[i - 1] * s[i - 1]) / beta[i];
      double norm = 0;
      for (const double v : s)
        norm += v * v;
      for (double &v : s)
        v /= std::sqrt(norm);
      return {theta, s};
    }
  } // namespace

  template <int dim>
  void
  Mechanics<dim>::probe_material(const cell_iterator &cell, const ShapeData<dim> &data, CellState &s) const
  {
    // The material answers elastically and leaves the points' histories
    // alone: a probe must leave no trace, and the elastic tangent is the
    // stiffest the point can show (MaterialModel::elastic_stress).
    const MaterialModel &model = material(cell);
    s.P.resize(data.n_points());
    s.plastic_increment.clear(); // a probe sees the elastic stabilization
    for (unsigned int q = 0; q < data.n_points(); ++q)
      // A cut particle's point reaches no unknown and carries no stress, as
      // in the force loop; its F is not the material's (it may even be
      // inverted), so it is not asked.
      s.P[q] = s.cut[q] ?
                 dealii::Tensor<2, 3>() :
                 model.elastic_stress(
                   s.F_material[q], stable_step, points.at(cell, q).temperature, material_state.at(cell, q));
    if (use_mean_dilatation)
      MeanDilatation::effective_stresses(
        s.F, s.F_material, s.W, geometry == MechanicsGeometry::plane_strain ? 2 : 3, s.P);
    correct_stresses_for_cuts(cell, s);
  }

  template <int dim>
  void
  Mechanics<dim>::probe_forces(std::array<std::vector<double>, dim> &force, const unsigned int terms)
  {
    // relevant_force and internal_force are work space here: the step's own
    // forces live in f and f_boundary, which a probe does not touch.
    for (unsigned int c = 0; c < dim; ++c)
      std::fill(relevant_force[c].begin(), relevant_force[c].end(), 0.0);
    CellState   s;
    ForceTotals totals;
    for (const auto &cell : context.domain.triangulation().active_cell_iterators())
      if (cell->is_locally_owned() && totals.failure.empty())
        {
          const ShapeData<dim> &data = cell_shape(cell);
          if (!cell_kinematics(cell, data, s, totals))
            break;
          try
            {
              probe_material(cell, data, s);
            }
          catch (const std::exception &e)
            {
              // Every rank must reach the check below, or one would wait forever.
              totals.failure = e.what();
              break;
            }
          add_internal_force(cell, data, s);
          if (!(terms & probe_material_term))
            s.f.assign(data.n_dofs(), dealii::Tensor<1, dim>());
          if (nodal_stabilization && (terms & probe_stabilization))
            add_nodal_stabilization(cell, s, totals, false);
          if (hourglass && (terms & probe_hourglass))
            hourglass->add_forces(cell->active_cell_index(), s.u, s.f);
          scatter(cell, s.f, relevant_force);
          if (!forced_faces[cell->active_cell_index()].empty() && (terms & probe_boundary))
            {
              // A face at the wall is in contact on one side of the probe
              // only; the estimate must see the contact's full stiffness.
              add_boundary_forces(cell, data, s, totals, true);
              scatter(cell, s.f_boundary, relevant_force);
            }
        }
    const MPI_Comm comm = context.domain.communicator();
    if (dealii::Utilities::MPI::max(totals.failure.empty() ? 0 : 1, comm) > 0)
      throw RunError("mechanics: the stable-step estimate's probe found an inadmissible state (" + totals.failure +
                     ") at t = " + std::to_string(time_now) + " s");
    for (unsigned int c = 0; c < dim; ++c)
      {
        internal_force[c] = 0;
        internal_force[c].add(relevant_indices, relevant_force[c]);
        internal_force[c].compress(dealii::VectorOperation::add);
        force[c].resize(owned_indices.size());
        internal_force[c].extract_subvector_to(owned_indices, force[c]);
      }
    if (particle_contact && (terms & probe_boundary))
      particle_contact->add_probe_forces(u, force);
    if (piece_contact && (terms & probe_boundary))
      piece_contact->add_probe_forces(all_displacement_coefficients(),
                                      std::vector<unsigned int>(owned_indices.begin(), owned_indices.end()),
                                      force);
  }

  template <int dim>
  void
  Mechanics<dim>::apply_scaled_stiffness(std::array<std::vector<double>, dim> &      y,
                                         const std::array<std::vector<double>, dim> &force_here,
                                         const double                                h,
                                         const unsigned int                          terms)
  {
    // y <- M^-1/2 K M^-1/2 y, K x = -(f(u + eps x) - f(u)) / eps: the
    // perturbation is a strain of about 1e-7 of the smallest cell @p h, far
    // above round-off, and the probe's force is smooth in it (an elastic
    // tangent, every contact face engaged), so the one-sided difference's
    // O(eps) error is some 1e-7 of K x: one probe an iteration, not the
    // central difference's two.
    std::array<std::vector<double>, dim> x = y;
    double                               largest = 0;
    for (unsigned int c = 0; c < dim; ++c)
      for (unsigned int k = 0; k < owned_indices.size(); ++k)
        {
          x[c][k] /= std::sqrt(lumped_mass[k]);
          largest = std::max(largest, std::abs(x[c][k]));
        }
    largest          = dealii::Utilities::MPI::max(largest, context.domain.communicator());
    const double eps = 1e-7 * h / largest;

    const std::array<std::vector<double>, dim> u_start = u;
    std::array<std::vector<double>, dim>       perturbed;
    for (unsigned int c = 0; c < dim; ++c)
      for (unsigned int k = 0; k < owned_indices.size(); ++k)
        u[c][k] = u_start[c][k] + eps * x[c][k];
    communicate_displacement();
    probe_forces(perturbed, terms);
    u = u_start;
    communicate_displacement();
    for (unsigned int c = 0; c < dim; ++c)
      for (unsigned int k = 0; k < owned_indices.size(); ++k)
        y[c][k] = -(perturbed[c][k] - force_here[c][k]) / eps / std::sqrt(lumped_mass[k]);
    // Held unknowns do not move: they are outside the operator.
    for (const HeldUnknown &h_unknown : held)
      y[h_unknown.component][h_unknown.k] = 0;
  }

  template <int dim>
  double
  Mechanics<dim>::smallest_cell_size() const
  {
    double smallest = std::numeric_limits<double>::max();
    for (const auto &cell : context.domain.triangulation().active_cell_iterators())
      if (cell->is_locally_owned())
        smallest = std::min(smallest, cell_size[cell->active_cell_index()]);
    return dealii::Utilities::MPI::min(smallest, context.domain.communicator());
  }

  template <int dim>
  double
  Mechanics<dim>::hessian_size(const cell_iterator &cell, const unsigned int q) const
  {
    // sum over the unknowns of |d^2 Psi / dX^2| (Frobenius) times h^2: the
    // same for a cloud at any spacing (9.4 on average over the 3d quarter
    // copper bar's points).
    if (!nodal_stabilization)
      return 0;
    const double h = cell_size[cell->active_cell_index()];
    return nodal->second_derivative_size(cell, q) * h * h;
  }

  template <int dim>
  std::array<double, 4>
  Mechanics<dim>::mode_stiffness_by_term(const std::array<std::vector<double>, dim> &mode)
  {
    // y^T M^-1/2 K_term M^-1/2 y for each term alone: the terms' stiffnesses
    // add up, so these shares of omega_max^2 say which term makes the mode
    // stiff (each term's forward difference from its own force here).
    const unsigned int    terms[4] = {probe_material_term, probe_stabilization, probe_hourglass, probe_boundary};
    const double          h        = smallest_cell_size();
    std::array<double, 4> quotient{};
    communicate_displacement();
    for (unsigned int t = 0; t < 4; ++t)
      {
        std::array<std::vector<double>, dim> force_here, y = mode;
        probe_forces(force_here, terms[t]);
        apply_scaled_stiffness(y, force_here, h, terms[t]);
        double sum = 0;
        for (unsigned int c = 0; c < dim; ++c)
          for (unsigned int k = 0; k < owned_indices.size(); ++k)
            sum += y[c][k] * mode[c][k];
        quotient[t] = dealii::Utilities::MPI::sum(sum, context.domain.communicator());
      }
    return quotient;
  }

  template <int dim>
  double
  Mechanics<dim>::largest_frequency(std::array<std::vector<double>, dim> *mode)
  {
    dealii::TimerOutput::Scope scope(context.timer, "mechanics: stable-step estimate");
    const MPI_Comm             comm = context.domain.communicator();
    const auto                 dot  = [&](const auto &a, const auto &b) {
      double sum = 0;
      for (unsigned int c = 0; c < dim; ++c)
        for (unsigned int k = 0; k < owned_indices.size(); ++k)
          sum += a[c][k] * b[c][k];
      return dealii::Utilities::MPI::sum(sum, comm);
    };
    const auto scale = [](auto &a, const double factor) {
      for (auto &component : a)
        for (double &value : component)
          value *= factor;
    };
    std::array<std::vector<double>, dim> q, q_previous;
    for (unsigned int c = 0; c < dim; ++c)
      {
        // A start vector that depends on the positions only, so that every
        // partition and numbering starts alike.
        basis().interpolate(dealii::ScalarFunctionFromFunctionObject<dim>(
                              [c](const dealii::Point<dim> &p) { return SiteHash(p, c).next(); }),
                            owned_work_vector[c]);
        q[c].resize(owned_indices.size());
        owned_work_vector[c].extract_subvector_to(owned_indices, q[c]);
        q_previous[c].assign(owned_indices.size(), 0.0);
      }
    for (const HeldUnknown &h : held)
      q[h.component][h.k] = 0;
    scale(q, 1.0 / std::sqrt(dot(q, q)));

    const double smallest_cell = smallest_cell_size();

    // Lanczos on the symmetric M^-1/2 K M^-1/2: the largest Ritz value of
    // the tridiagonal T converges to omega_max^2 far faster than power
    // iterations, and stays below it. It stops once the residual bound of its
    // Ritz pair, beta_j |s_j|, is below the tolerance; the estimate used is
    // the Ritz value plus that bound.
    std::array<std::vector<double>, dim> force_here;
    communicate_displacement();
    probe_forces(force_here);
    std::vector<double> alpha, beta, ritz_vector;
    double              omega_squared = 0;
    // The Lanczos vectors, kept only to assemble the Ritz vector at the end.
    std::vector<std::array<std::vector<double>, dim>> lanczos_vectors;
    for (eigenvalue_iterations = 0; eigenvalue_iterations < max_eigenvalue_iterations;)
      {
        if (mode != nullptr)
          lanczos_vectors.push_back(q);
        std::array<std::vector<double>, dim> w = q;
        apply_scaled_stiffness(w, force_here, smallest_cell);
        ++eigenvalue_iterations;
        alpha.push_back(dot(w, q));
        for (unsigned int c = 0; c < dim; ++c)
          for (unsigned int k = 0; k < owned_indices.size(); ++k)
            w[c][k] -= alpha.back() * q[c][k] + (beta.empty() ? 0.0 : beta.back()) * q_previous[c][k];
        beta.push_back(std::sqrt(dot(w, w)));
        double ritz;
        std::tie(ritz, ritz_vector) = largest_ritz_pair(alpha, beta);
        const double residual       = beta.back() * std::abs(ritz_vector.back());
        omega_squared               = ritz + residual;
        if (residual < eigenvalue_tolerance * ritz || !(beta.back() > 1e-14 * std::abs(alpha.back())))
          break;
        q_previous = std::move(q);
        q          = std::move(w);
        scale(q, 1.0 / beta.back());
      }
    if (mode != nullptr)
      for (unsigned int c = 0; c < dim; ++c)
        {
          (*mode)[c].assign(owned_indices.size(), 0.0);
          for (std::size_t j = 0; j < lanczos_vectors.size(); ++j)
            for (unsigned int k = 0; k < owned_indices.size(); ++k)
              (*mode)[c][k] += ritz_vector[j] * lanczos_vectors[j][c][k];
        }
    if (omega_squared == 0)
      return 0; // nothing holds the body together any more: every particle flies free
    if (!(omega_squared > 0) || !std::isfinite(omega_squared))
      throw RunError("mechanics: the stable-step estimate found no positive stiffness (largest eigenvalue " +
                     std::to_string(omega_squared) + ") at t = " + std::to_string(time_now) + " s");
    return std::sqrt(omega_squared);
  }

  template <int dim>
  std::vector<double>
  Mechanics<dim>::facts_at_unknown(const unsigned int k) const
  {
    // The point where owned unknown k's shape function is largest among
    // this rank's points: its position, then its volume ratio J (with the
    // cut correction), plastic strain, whether its cell has a forced face and
    // a cut near, the correction's largest stretch (F = F_uncut K can be well
    // conditioned while F_uncut is nearly folded and K large) and its sum of
    // |second derivatives| h^2.
    const auto    global = owned_indices[k];
    double        peak   = -1;
    cell_iterator at_cell;
    unsigned int  at_q = 0;
    for (const auto &cell : context.domain.triangulation().active_cell_iterators())
      if (cell->is_locally_owned())
        {
          const ShapeData<dim> &data = cell_shape(cell);
          const auto            i    = std::find(data.dof_indices.begin(), data.dof_indices.end(), global);
          if (i == data.dof_indices.end())
            continue;
          const unsigned int local = i - data.dof_indices.begin();
          for (unsigned int q = 0; q < data.n_points(); ++q)
            if (std::abs(data.values(local, q)) > peak)
              {
                peak    = std::abs(data.values(local, q));
                at_cell = cell;
                at_q    = q;
              }
        }
    std::vector<double> facts(dim + 6, 0.0);
    if (peak < 0)
      return facts;
    const ShapeData<dim> &data = cell_shape(at_cell);
    CellState             s;
    uncorrected_kinematics(at_cell, data, s);
    dealii::Tensor<2, 3> K = dealii::unit_symmetric_tensor<3>();
    if (cuts)
      K = correction(at_cell, at_q);
    for (unsigned int d = 0; d < dim; ++d)
      facts[d] = data.points[at_q][d];
    facts[dim]     = dealii::determinant(s.F[at_q] * K);
    facts[dim + 1] = points.at(at_cell, at_q).equivalent_plastic_strain;
    facts[dim + 2] = forced_faces[at_cell->active_cell_index()].empty() ? 0 : 1;
    facts[dim + 3] = cuts && cuts->near(at_cell->bounding_box()) ? 1 : 0;
    facts[dim + 4] = largest_principal_stretch(K);
    facts[dim + 5] = hessian_size(at_cell, at_q);
    return facts;
  }

  template <int dim>
  std::string
  Mechanics<dim>::describe_second_derivatives() const
  {
    // The body's mean and largest sums of |second derivatives| h^2, to read
    // a point's against: a stabilization that makes a mode stiff does it
    // through them.
    const MPI_Comm     comm = context.domain.communicator();
    double             sum = 0, n_points = 0, largest = 0;
    dealii::Point<dim> largest_at;
    for (const auto &cell : context.domain.triangulation().active_cell_iterators())
      if (cell->is_locally_owned())
        for (unsigned int q = 0; q < cell_shape(cell).n_points(); ++q, ++n_points)
          {
            const double size = hessian_size(cell, q);
            sum += size;
            if (size > largest)
              {
                largest    = size;
                largest_at = cell_shape(cell).points[q];
              }
          }
    const double mean   = dealii::Utilities::MPI::sum(sum, comm) / std::max(1.0, dealii::Utilities::MPI::sum(n_points, comm));
    const auto   winner = dealii::Utilities::MPI::min_max_avg(largest, comm);
    largest_at          = dealii::Utilities::MPI::broadcast(comm, largest_at, winner.max_index);
    std::ostringstream out;
    out << "body mean " << mean << ", largest " << winner.max << " at (" << largest_at << ")";
    return out.str();
  }

  template <int dim>
  std::string
  Mechanics<dim>::describe_mode(const std::array<std::vector<double>, dim> &mode, const double omega)
  {
    // The mode is M^1/2 x at unit length: unknown k's share of its kinetic
    // energy is sum_c mode_c[k]^2, and the shares sum to 1. The
    // participation 1 / sum share^2 counts the unknowns it effectively sits
    // on: 1 for a single unknown, the whole body for a smooth mode.
    const MPI_Comm comm    = context.domain.communicator();
    double         largest = -1, sum_of_squares = 0, mass = 0;
    unsigned int   k_largest = 0;
    for (unsigned int k = 0; k < owned_indices.size(); ++k)
      {
        double share = 0;
        for (unsigned int c = 0; c < dim; ++c)
          share += mode[c][k] * mode[c][k];
        sum_of_squares += share * share;
        mass += lumped_mass[k];
        if (share > largest)
          {
            largest   = share;
            k_largest = k;
          }
      }
    const auto   winner        = dealii::Utilities::MPI::min_max_avg(largest, comm);
    const double mean_mass     = dealii::Utilities::MPI::sum(mass, comm) / basis().n_dofs();
    const double participation = 1.0 / dealii::Utilities::MPI::sum(sum_of_squares, comm);
    std::vector<double> facts(dim + 8, 0.0);
    if (dealii::Utilities::MPI::this_mpi_process(comm) == winner.max_index)
      {
        facts = facts_at_unknown(k_largest);
        unsigned int c_largest = 0;
        for (unsigned int c = 0; c < dim; ++c)
          if (std::abs(mode[c][k_largest]) > std::abs(mode[c_largest][k_largest]))
            c_largest = c;
        facts.push_back(lumped_mass[k_largest] / mean_mass);
        facts.push_back(c_largest);
      }
    facts = dealii::Utilities::MPI::broadcast(comm, facts, winner.max_index);
    const std::array<double, 4> by_term = mode_stiffness_by_term(mode);
    const double                total   = by_term[0] + by_term[1] + by_term[2] + by_term[3];

    std::ostringstream out;
    out << "stiffest mode largest at (";
    for (unsigned int d = 0; d < dim; ++d)
      out << (d > 0 ? ", " : "") << facts[d];
    out << "), component " << facts[dim + 7] << ", " << 100 * winner.max << "% of it on that unknown, on about "
        << participation << " unknowns; there J = " << facts[dim] << ", plastic strain " << facts[dim + 1]
        << ", mass " << facts[dim + 6] << " times the mean" << (facts[dim + 2] > 0 ? ", a forced boundary face" : "")
        << (facts[dim + 3] > 0 ? ", a cut" : "") << " in its cell; |K| = " << facts[dim + 4];
    if (nodal_stabilization)
      out << ", sum of |second derivatives| h^2 " << facts[dim + 5] << " (" << describe_second_derivatives() << ")";
    out << "; of omega^2: material " << 100 * by_term[0] / total << "%, stabilization " << 100 * by_term[1] / total
        << "%, hourglass " << 100 * by_term[2] / total << "%, boundary " << 100 * by_term[3] / total
        << "% (the terms add up to " << total / (omega * omega) << " omega_max^2)";
    return out.str();
  }

  template <int dim>
  void
  Mechanics<dim>::calibrate_stable_step()
  {
    // The critical step 2 / omega_max against the spacing bound's wave part,
    // min(length / wave speed), at the same state: the ratio is what the
    // discretization (basis, penalties) makes of the bound, which follows the
    // deformation and the wave speeds between estimates. Each estimate
    // replaces the ratio, up or down: the probe's tangent is elastic, the
    // stiffest a yielding point can show, so a later estimate is as safe as
    // the first, and at large strain the one-point bound grows far more
    // pessimistic than the spectrum (one crushed point among the many a
    // kernel reaches). The wave part alone, because the estimate has no bulk
    // viscosity in it: the viscous limit l / (Q + sqrt(Q^2 + c^2)), the
    // damped oscillator's shorter critical step, must stay on top of the
    // calibrated step, not be calibrated away by a refresh made while it
    // governs.
    const double                         spacing_bound = last_spacing_bound;
    std::array<std::vector<double>, dim> mode;
    const double                         omega = largest_frequency(locate_stiffest_mode ? &mode : nullptr);
    estimated_spacing_bound    = spacing_bound;
    substeps_since_estimate    = 0; // (with no stiffness left too: the refresh waits its interval again)
    if (omega == 0)
      {
        // A body broken down to free particles has no stiffness to limit the
        // step; the spacing bound (with the calibration so far) still
        // resolves the particles' flight and any contact between them.
        context.log << "  mechanics: no stiffness left at t = " << time_now
                    << " s (every particle flies free): the sub-step follows the spacing bound" << std::endl;
        step_calibration = step_calibration > 0 ? step_calibration : 1.0;
        stable_step      = sub_step_from(spacing_bound);
        return;
      }
    const double ratio = 2.0 / omega / last_wave_bound;
    context.log << "  mechanics: omega_max = " << omega << " 1/s after " << eigenvalue_iterations
                << " Lanczos iterations at t = " << time_now << " s: critical sub-step " << 2.0 / omega << " s, "
                << ratio << " times the spacing bound" << std::endl;
    if (locate_stiffest_mode)
      context.log << "  mechanics: " << describe_mode(mode, omega) << std::endl;
    step_calibration = ratio;
    ++n_eigenvalue_estimates;
    stable_step = sub_step_from(spacing_bound);
  }

  template <int dim>
  bool
  Mechanics<dim>::eigenvalue_refresh_due() const
  {
    if (!eigenvalue_step || step_calibration == 0)
      return false;
    const bool by_count = eigenvalue_refresh_interval > 0 && substeps_since_estimate >= eigenvalue_refresh_interval;
    const bool by_fall =
      eigenvalue_refresh_fraction > 0 && last_spacing_bound < eigenvalue_refresh_fraction * estimated_spacing_bound;
    return by_count || by_fall;
  }

#define EMBER_INSTANTIATE(dim)                                                                            \
  template void   Mechanics<dim>::probe_material(const cell_iterator &, const ShapeData<dim> &, CellState &) \
    const;                                                                                                \
  template void   Mechanics<dim>::probe_forces(std::array<std::vector<double>, dim> &, unsigned int);     \
  template void   Mechanics<dim>::apply_scaled_stiffness(                                                  \
    std::array<std::vector<double>, dim> &, const std::array<std::vector<double>, dim> &, double,         \
    unsigned int);                                                                                        \
  template double Mechanics<dim>::smallest_cell_size() const;                                             \
  template double Mechanics<dim>::hessian_size(const cell_iterator &, unsigned int) const;               \
  template std::array<double, 4> Mechanics<dim>::mode_stiffness_by_term(                                 \
    const std::array<std::vector<double>, dim> &);                                                        \
  template double Mechanics<dim>::largest_frequency(std::array<std::vector<double>, dim> *);    \
  template std::vector<double> Mechanics<dim>::facts_at_unknown(unsigned int) const;                     \
  template std::string Mechanics<dim>::describe_second_derivatives() const;                               \
  template std::string Mechanics<dim>::describe_mode(const std::array<std::vector<double>, dim> &, double); \
  template void   Mechanics<dim>::calibrate_stable_step();                                          \
  template bool   Mechanics<dim>::eigenvalue_refresh_due() const;
  EMBER_INSTANTIATE(2)
  EMBER_INSTANTIATE(3)
#undef EMBER_INSTANTIATE
} // namespace ember
