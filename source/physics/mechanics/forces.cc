// The force evaluation of explicit dynamics, one term a function: the
// kinematics of a cell, the material update at its points, the bulk
// viscosity, the internal force, the boundary forces, and what the rank sums
// afterwards (energies, the stable step and its checks).

#include <ember/base/input_error.h>
#include <ember/discretization/discretization.h>
#include <ember/discretization/kernel_cuts.h>
#include <ember/discretization/nodal_integration.h>
#include <ember/geometry/domain.h>
#include <ember/physics/mechanics/mechanics.h>
#include <ember/physics/mechanics/particle_plane_contact.h>
#include <ember/physics/mechanics/piece_contact.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace ember
{
  namespace
  {
    template <int dim>
    std::string
    point_to_string(const dealii::Point<dim> &p)
    {
      std::ostringstream s;
      s.precision(6);
      s << "(";
      for (unsigned int d = 0; d < dim; ++d)
        s << (d > 0 ? ", " : "") << p[d];
      s << ")";
      return s.str();
    }
  } // namespace

  template <int dim>
  void
  Mechanics<dim>::compute_forces(const double t, const double dt)
  {
    dealii::TimerOutput::Scope scope(context.timer, "mechanics: forces");
    for (unsigned int c = 0; c < dim; ++c)
      {
        std::fill(relevant_force[c].begin(), relevant_force[c].end(), 0.0);
        std::fill(relevant_boundary_force[c].begin(), relevant_boundary_force[c].end(), 0.0);
        traction[c]->set_time(t);
      }

    for (auto &sums : region_sums)
      std::fill(sums.begin(), sums.end(), 0.0);
    CellState   s;
    ForceTotals totals;
    for (const auto &cell : context.domain.triangulation().active_cell_iterators())
      if (cell->is_locally_owned() && totals.failure.empty())
        {
          const ShapeData<dim> &data = cell_shape(cell);
          if (!cell_kinematics(cell, data, s, totals) || !update_material(cell, data, dt, s, totals))
            continue;
          if (s.material > 0)
            add_to_region_sums(s);
          limit_stable_step(data, s, totals);
          add_bulk_viscosity(cell, dt, s, totals);
          correct_stresses_for_cuts(cell, s);
          add_internal_force(cell, data, s);
          if (nodal_stabilization)
            {
              ForceProfile::Scope scope(profile, ForceProfile::internal_force);
              add_nodal_stabilization(cell, s, totals, true);
            }
          if (hourglass)
            {
              ForceProfile::Scope scope(profile, ForceProfile::internal_force);
              totals.stored += hourglass->add_forces(cell->active_cell_index(), s.u, s.f);
            }
          scatter(cell, s.f, relevant_force);
          if (!forced_faces[cell->active_cell_index()].empty())
            {
              add_boundary_forces(cell, data, s, totals, false);
              scatter(cell, s.f_boundary, relevant_boundary_force);
            }
        }
    finish_forces(t, totals);
    if (piece_contact)
      add_piece_contact_forces();
    if (particle_contact)
      add_particle_contact_forces();
  }

  template <int dim>
  void
  Mechanics<dim>::uncorrected_kinematics(const cell_iterator &cell, const ShapeData<dim> &data, CellState &s) const
  {
    const unsigned int n         = data.n_dofs();
    const unsigned int nq        = data.n_points();
    const auto &       positions = cell_relevant[cell->active_cell_index()];
    s.material                   = materials->index(cell->active_cell_index());
    s.u.resize(n);
    for (unsigned int i = 0; i < n; ++i)
      for (unsigned int c = 0; c < dim; ++c)
        s.u[i][c] = relevant_u[c][positions[i]];
    const bool axisymmetric = geometry == MechanicsGeometry::axisymmetric;
    s.F.resize(nq);
    s.W.resize(nq);
    const PointSupports<dim> &supports = point_supports[cell->active_cell_index()];
    for (unsigned int q = 0; q < nq; ++q)
      {
        // Grad u = sum_i u_i (x) Grad N_i over the unknowns that reach the
        // point, summed in plain scalars that the compiler keeps in registers.
        const auto at = supports.at_point(q);
        double     sum[dim][dim] = {};
        for (unsigned int k = 0; k < at.size; ++k)
          {
            const dealii::Tensor<1, dim> &u = s.u[at.local[k]];
            const dealii::Tensor<1, dim> &g = at.gradient[k];
            for (unsigned int c = 0; c < dim; ++c)
              for (unsigned int d = 0; d < dim; ++d)
                sum[c][d] += u[c] * g[d];
          }
        dealii::Tensor<2, dim> grad_u;
        for (unsigned int c = 0; c < dim; ++c)
          for (unsigned int d = 0; d < dim; ++d)
            grad_u[c][d] = sum[c][d];
        double u_r = 0;
        if (axisymmetric)
          for (unsigned int k = 0; k < at.size; ++k)
            u_r += s.u[at.local[k]][0] * at.value[k];
        s.F[q] = embedded_deformation_gradient<dim>(geometry, grad_u, u_r, data.points[q][0]);
        s.W[q] = data.JxW[q];
      }
  }

  template <int dim>
  bool
  Mechanics<dim>::cell_kinematics(const cell_iterator & cell,
                                  const ShapeData<dim> &data,
                                  CellState &           s,
                                  ForceTotals &         totals) const
  {
    ForceProfile::Scope scope(profile, ForceProfile::kinematics);
    uncorrected_kinematics(cell, data, s);
    // After a cut the material sees F K (separation.cc); F at the points;
    // a fold (J <= 0) or a NaN at a point not cut ends the run.
    s.cut.assign(data.n_points(), false);
    for (unsigned int q = 0; q < data.n_points(); ++q)
      {
        if (cuts)
          {
            s.F[q]   = s.F[q] * correction(cell, q);
            s.cut[q] = cuts->contains(nodal->particle(cell, q));
          }
        const double J = dealii::determinant(s.F[q]);
        if (!s.cut[q] && (!(J > 0) || !std::isfinite(J)))
          totals.failure =
            "det F = " + std::to_string(J) + " at the point " + point_to_string(data.points[q]) + " (reference position)";
      }
    if (!totals.failure.empty())
      return false;
    const unsigned int m = geometry == MechanicsGeometry::plane_strain ? 2 : 3;
    if (use_mean_dilatation)
      MeanDilatation::modified_gradients(s.F, s.W, m, s.F_material);
    else
      s.F_material = s.F;
    s.h = cell_size[cell->active_cell_index()];
    return true;
  }

  template <int dim>
  dealii::Tensor<2, 3>
  Mechanics<dim>::correction(const cell_iterator &cell, const unsigned int q) const
  {
    const double *       stored = cut_correction.at(cell, q);
    dealii::Tensor<2, 3> K;
    for (unsigned int i = 0; i < 3; ++i)
      for (unsigned int j = 0; j < 3; ++j)
        K[i][j] = stored[3 * i + j];
    return K;
  }

  template <int dim>
  void
  Mechanics<dim>::correct_stresses_for_cuts(const cell_iterator &cell, CellState &s) const
  {
    if (cuts)
      for (unsigned int q = 0; q < s.P.size(); ++q)
        s.P[q] = s.P[q] * dealii::transpose(correction(cell, q));
  }

  template <int dim>
  bool
  Mechanics<dim>::update_material(const cell_iterator & cell,
                                  const ShapeData<dim> &data,
                                  const double          dt,
                                  CellState &           s,
                                  ForceTotals &         totals)
  {
    ForceProfile::Scope scope(profile, ForceProfile::material_update);
    const unsigned int  nq = data.n_points();
    s.P.resize(nq);
    s.point_wave_speed.resize(nq);
    s.plastic_increment.resize(nq);
    const MaterialModel &model = materials->model(s.material);
    for (unsigned int q = 0; q < nq; ++q)
      {
        MechanicsPoint & point = points.at(cell, q);
        if (s.cut[q])
          {
            free_particle_point(point, s, q, totals);
            continue;
          }
        MaterialResponse response;
        try
          {
            response = model.update(s.F_material[q], dt, point.temperature, material_state.at(cell, q));
          }
        catch (const std::exception &e)
          {
            totals.failure = std::string(e.what()) + " at the point " + point_to_string(data.points[q]);
            return false;
          }
        s.P[q] = response.first_piola_kirchhoff;
        if (!std::isfinite(s.P[q].norm()) || !(response.wave_speed > 0) || !std::isfinite(response.wave_speed))
          {
            std::ostringstream what;
            what << "the stress or wave speed is not finite at the point " << point_to_string(data.points[q])
                 << " (F = " << s.F_material[q] << ", wave speed " << response.wave_speed << ")";
            totals.failure = what.str();
            return false;
          }
        s.point_wave_speed[q]        = response.wave_speed;
        point.stored_energy_density = response.stored_energy;
        point.dissipated_energy_density += response.dissipated_energy;
        // A model's viscous and crack heat all turns to heat, as the bulk viscosity's work does; only
        // the plastic rest by the Taylor-Quinney fraction.
        const double heats_fully = response.viscous_heat + response.crack_heat;
        point.viscous_energy_density += heats_fully;
        point.material_viscous_heat_density += response.viscous_heat;
        point.crack_heat_density += response.crack_heat;
        if (temperature == nullptr)
          point.temperature += (plastic_work_to_heat * (response.dissipated_energy - heats_fully) + heats_fully) /
                               (model.density() * materials->specific_heat(s.material));
        s.plastic_increment[q]          = response.equivalent_plastic_strain - point.equivalent_plastic_strain;
        point.equivalent_plastic_strain = response.equivalent_plastic_strain;
        totals.stored += s.W[q] * response.stored_energy;
        totals.dissipated += s.W[q] * point.dissipated_energy_density;
        totals.plastic = std::max(totals.plastic, response.equivalent_plastic_strain);
      }
    if (use_mean_dilatation)
      MeanDilatation::effective_stresses(
        s.F, s.F_material, s.W, geometry == MechanicsGeometry::plane_strain ? 2 : 3, s.P);
    return true;
  }

  template <int dim>
  void
  Mechanics<dim>::add_to_region_sums(const CellState &s)
  {
    std::vector<double> &sums = region_sums[s.material];
    for (unsigned int q = 0; q < s.P.size(); ++q)
      {
        sums[0] += s.W[q];
        for (unsigned int a = 0; a < dim; ++a)
          {
            sums[1 + a] += s.W[q] * s.P[q][a][a];
            sums[1 + dim + a] += s.W[q] * s.F[q][a][a];
          }
      }
  }

  template <int dim>
  void
  Mechanics<dim>::free_particle_point(MechanicsPoint &point, CellState &s, const unsigned int q, ForceTotals &totals) const
  {
    // A cut particle's point reaches no unknown: it carries no stress, and
    // the energy it stored when it was cut (none, if it failed) is released
    // as dissipation, so the account still closes.
    point.dissipated_energy_density += point.stored_energy_density;
    point.stored_energy_density = 0;
    s.P[q]                      = dealii::Tensor<2, 3>();
    s.point_wave_speed[q]       = std::sqrt(reference_modulus[s.material] / materials->model(s.material).density());
    s.plastic_increment[q]      = 0;
    totals.dissipated += s.W[q] * point.dissipated_energy_density;
  }

  template <int dim>
  void
  Mechanics<dim>::limit_stable_step(const ShapeData<dim> &data, CellState &s, ForceTotals &totals) const
  {
    ForceProfile::Scope scope(profile, ForceProfile::stable_step);
    // The current length of the cell in its most compressed in-plane
    // direction: h0 times the smallest principal stretch; with the cell's
    // fastest wave it also sets the bulk viscosity.
    s.stretch    = std::numeric_limits<double>::max();
    s.wave_speed = 0;
    for (unsigned int q = 0; q < data.n_points(); ++q)
      {
        if (s.cut[q]) // no stiffness: its unknown flies free
          continue;
        const double stretch   = smallest_principal_stretch<dim>(s.F[q]);
        const double step_here = s.h * stretch / s.point_wave_speed[q];
        totals.wave_step       = std::min(totals.wave_step, step_here);
        if (step_here < totals.step)
          {
            totals.step       = step_here;
            totals.step_place = data.points[q];
          }
        s.stretch    = std::min(s.stretch, stretch);
        s.wave_speed = std::max(s.wave_speed, s.point_wave_speed[q]);
      }
  }

  template <int dim>
  void
  Mechanics<dim>::add_bulk_viscosity(const cell_iterator &cell, const double dt, CellState &s, ForceTotals &totals)
  {
    ForceProfile::Scope scope(profile, ForceProfile::bulk_viscosity);
    // Gauss points share one viscous pressure a cell; under nodal
    // integration each particle's point has its own.
    if (nodal)
      for (unsigned int q = 0; q < s.F.size(); ++q)
        {
          if (!s.cut[q]) // a cut particle's point does no work: nothing to dissipate
            add_bulk_viscosity_of(cell, q, q + 1, dt, s, totals);
        }
    else
      add_bulk_viscosity_of(cell, 0, s.F.size(), dt, s, totals);
  }

  template <int dim>
  void
  Mechanics<dim>::add_bulk_viscosity_of(const cell_iterator &cell,
                                        const unsigned int   first,
                                        const unsigned int   end,
                                        const double         dt,
                                        CellState &          s,
                                        ForceTotals &        totals)
  {
    // One viscous pressure for the points, from the rate of their mean
    // volume ratio: sum_q W_q q dJ_q is then q d(sum_q W_q J_q), so the work
    // the viscous stress does is, to first order in the step, the
    // dissipation booked below. (A particle on the axis of a body of
    // revolution weighs nothing: its own J is its mean.)
    if (first == end)
      return;
    double volume = 0, J_mean = 0;
    for (unsigned int q = first; q < end; ++q)
      {
        J_mean += s.W[q] * dealii::determinant(s.F[q]);
        volume += s.W[q];
      }
    J_mean = volume > 0 ? J_mean / volume : dealii::determinant(s.F[first]);
    const double J_before = points.at(cell, first).previous_cell_volume_ratio;
    const double rate     = dt > 0 ? std::log(J_mean / J_before) / dt : 0.0;
    for (unsigned int q = first; q < end; ++q)
      points.at(cell, q).previous_cell_volume_ratio = J_mean;
    if (!(rate < 0) || (viscosity_quadratic == 0 && viscosity_linear == 0))
      return;

    const double length = s.h * s.stretch;
    const MaterialModel &model = materials->model(s.material);
    const double         rho   = model.density() / J_mean;
    const double Q      = viscosity_quadratic * viscosity_quadratic * length * -rate + viscosity_linear * s.wave_speed;
    const double q_v    = rho * length * Q * -rate; // rho l (C2^2 l e^2 - C1 c e)
    for (unsigned int q = first; q < end; ++q)
      {
        // sigma_v = -q I, so P_v = J sigma_v F^-T = -q J F^-T.
        const double J = dealii::determinant(s.F[q]);
        s.P[q] -= q_v * J * dealii::transpose(dealii::invert(s.F[q]));
        MechanicsPoint &point = points.at(cell, q);
        const double    work  = -q_v * J * rate * dt; // >= 0 per reference volume
        point.viscous_energy_density += work;
        point.dissipated_energy_density += work;
        totals.dissipated += s.W[q] * work;
        if (temperature == nullptr)
          point.temperature += work / (model.density() * materials->specific_heat(s.material));
      }
    // The viscosity shortens the stable step: dt <= l / (Q + sqrt(Q^2 + c^2)).
    const double step_here = length / (Q + std::sqrt(Q * Q + s.wave_speed * s.wave_speed));
    if (step_here < totals.step)
      {
        totals.step       = step_here;
        totals.step_place = cell->center();
      }
  }

  template <int dim>
  void
  Mechanics<dim>::add_internal_force(const cell_iterator &cell, const ShapeData<dim> &data, CellState &s) const
  {
    ForceProfile::Scope       scope(profile, ForceProfile::internal_force);
    const PointSupports<dim> &supports     = point_supports[cell->active_cell_index()];
    const bool                axisymmetric = geometry == MechanicsGeometry::axisymmetric;
    const unsigned int        n            = data.n_dofs();
    s.f.assign(n, dealii::Tensor<1, dim>());
    for (unsigned int q = 0; q < data.n_points(); ++q)
      {
        // The in-plane block of P W_q against the test gradients that reach the point.
        dealii::Tensor<2, dim> PW;
        for (unsigned int c = 0; c < dim; ++c)
          for (unsigned int b = 0; b < dim; ++b)
            PW[c][b] = s.P[q][c][b] * s.W[q];
        const auto at = supports.at_point(q);
        for (unsigned int k = 0; k < at.size; ++k)
          s.f[at.local[k]] -= PW * at.test_gradient[k];
        if (axisymmetric)
          {
            // (None on the axis, a particle's point, which weighs nothing in
            // the stored energy either: the force stays the energy's gradient.)
            const double R    = data.points[q][0];
            const double hoop = R > 0 ? s.P[q][2][2] * s.W[q] / R : 0.0;
            for (unsigned int k = 0; k < at.size; ++k)
              s.f[at.local[k]][0] -= hoop * at.value[k];
          }
      }
  }

  template <int dim>
  void
  Mechanics<dim>::add_nodal_stabilization(const cell_iterator &cell,
                                          CellState &          s,
                                          ForceTotals &        totals,
                                          const bool           commit)
  {
    // Nodal integration sees each particle's gradient only at the particle;
    // the first term of the Taylor expansion of the strain over its nodal
    // domain, M_I = int (X_d - X_I,d)^2 dV times G_d : C : G_d / 2, is what it
    // misses (Hillman and Chen 2016). It vanishes for any linear field (the
    // patch test is unchanged) and for rigid motions of any size, and gives
    // the oscillating modes one point a particle cannot see their stiffness
    // back. It is elastic, in rate form, with the virgin tangent; where a
    // point yields the stress cannot vary across its nodal domain by more
    // than the yield surface allows, and the small-strain gradient is no
    // measure of volume at finite plastic strain, so there the stabilization
    // stress relaxes to zero. (The copper Taylor bar, 160 cells: the elastic
    // term everywhere gives 20.50 mm and 5.05 mm for final length and
    // mushroom radius, keeping its bulk part while yielding 21.36 and 6.20,
    // relaxing it 21.56 and 7.24, against 21.55 and 7.23 with Gauss
    // quadrature.)
    constexpr unsigned int      block    = dim * dim * dim;
    const PointSupports<dim> &  supports = point_supports[cell->active_cell_index()];
    const dealii::Tensor<4, 3> &tangent  = reference_tangent[s.material];
    std::vector<double>       scratch; // a probe's copy of the history
    for (unsigned int q = 0; q < s.F.size(); ++q)
      {
        const auto   at = supports.at_point(q);
        const double M  = nodal->moment(cell, q);
        double *     history = stabilization_state.at(cell, q);
        if (!commit)
          {
            scratch.assign(history, history + 2 * block + 1);
            history = scratch.data();
          }
        const bool yielding = !s.plastic_increment.empty() && s.plastic_increment[q] > 0;
        // G_d,cb = sum_k u_k,c d^2 Psi_k / dX_b dX_d for every d in one pass
        // over the unknowns (each second derivative read once), then S_d, then
        // the forces in a second pass.
        double G[dim][dim][dim] = {};
        for (unsigned int e = 0; e < at.n_hessian; ++e)
          {
            const dealii::Tensor<1, dim> &u = s.u[at.local[at.hessian_entry[e]]];
            const dealii::Tensor<2, dim> &H = at.hessian[e];
            for (unsigned int c = 0; c < dim; ++c)
              for (unsigned int b = 0; b < dim; ++b)
                for (unsigned int d = 0; d < dim; ++d)
                  G[d][c][b] += u[c] * H[b][d];
          }
        double S[dim][dim][dim];
        for (unsigned int d = 0; d < dim; ++d)
          {
            // The change of G_d since the last update, and S_d's.
            double *S_d = history + d * dim * dim, *G_d = history + block + d * dim * dim;
            double  dG[dim][dim];
            for (unsigned int c = 0; c < dim; ++c)
              for (unsigned int b = 0; b < dim; ++b)
                dG[c][b] = G[d][c][b] - G_d[c * dim + b];
            for (unsigned int i = 0; i < dim; ++i)
              for (unsigned int j = 0; j < dim; ++j)
                {
                  double dS = 0;
                  for (unsigned int c = 0; c < dim; ++c)
                    for (unsigned int b = 0; b < dim; ++b)
                      dS += tangent[i][j][c][b] * dG[c][b];
                  S[d][i][j] = yielding ? 0.0 : S_d[i * dim + j] + dS;
                }
            for (unsigned int i = 0; i < dim; ++i)
              for (unsigned int j = 0; j < dim; ++j)
                {
                  history[2 * block] += 0.5 * M * (S[d][i][j] + S_d[i * dim + j]) * dG[i][j];
                  S_d[i * dim + j] = S[d][i][j];
                  G_d[i * dim + j] = G[d][i][j];
                }
          }
        for (unsigned int e = 0; e < at.n_hessian; ++e)
          {
            const dealii::Tensor<2, dim> &H = at.hessian[e];
            for (unsigned int i = 0; i < dim; ++i)
              {
                double force = 0;
                for (unsigned int d = 0; d < dim; ++d)
                  for (unsigned int j = 0; j < dim; ++j)
                    force += S[d][i][j] * H[j][d];
                s.f[at.local[at.hessian_entry[e]]][i] -= M * force;
              }
          }
        totals.stored += history[2 * block];
      }
  }

  template <int dim>
  bool
  Mechanics<dim>::on_axis(const dealii::Point<dim> &X, const double h) const
  {
    return geometry == MechanicsGeometry::axisymmetric && X[0] < 0.25 * h;
  }

  template <int dim>
  double
  Mechanics<dim>::penalty_measure(const ShapeData<dim> &face_data, const unsigned int q, const double h) const
  {
    // On the axis 2 pi R vanishes; a penalty there would hold nothing, so the
    // penalty (only: the tractions keep the true measure, or the patch test
    // fails) is weighted by a quarter cell instead.
    return on_axis(face_data.points[q], h) ? face_data.mesh_JxW[q] * 2 * M_PI * 0.25 * h : face_data.JxW[q];
  }

  template <int dim>
  double
  Mechanics<dim>::nitsche_stiffness(const cell_iterator &cell, const double h, const double volume) const
  {
    // Nitsche's boundary operator a(u, u) - 2 int (P_mean N) . u + kappa
    // int |u|^2 is positive definite on a cell if kappa > M |G| / V, M the
    // P-wave modulus, |G| the cell's penalized boundary, V its volume: the
    // cell's energy is at least V eps_mean : C : eps_mean (Jensen), and
    // Cauchy-Schwarz and Young bound the consistency term by that energy plus
    // M |G| / V int |u|^2. The Nitsche factor is kappa over that bound. (The
    // axis, where both Nitsche terms vanish with 2 pi R, is held by the plain
    // penalty and left out of |G|.)
    double measure = 0;
    for (const ForcedFace &forced : forced_faces[cell->active_cell_index()])
      if (forced.penalized)
        {
          const ShapeData<dim> &face_data = face_shape(cell, forced.face);
          for (unsigned int q = 0; q < face_data.n_points(); ++q)
            if (!on_axis(face_data.points[q], h))
              measure += face_data.JxW[q];
        }
    return nitsche_factor * reference_modulus[materials->index(cell->active_cell_index())] * measure / volume;
  }

  template <int dim>
  typename Mechanics<dim>::MeanTestShapes
  Mechanics<dim>::mean_test_shapes(const cell_iterator &cell, const double volume) const
  {
    MeanTestShapes            mean;
    const ShapeData<dim> &    data         = cell_shape(cell);
    const PointSupports<dim> &supports     = point_supports[cell->active_cell_index()];
    const bool                axisymmetric = geometry == MechanicsGeometry::axisymmetric;
    mean.gradient.assign(data.n_dofs(), dealii::Tensor<1, dim>());
    mean.hoop.assign(axisymmetric ? data.n_dofs() : 0, 0.0);
    for (unsigned int q = 0; q < data.n_points(); ++q)
      {
        const auto   at     = supports.at_point(q);
        const double weight = data.JxW[q] / volume;
        for (unsigned int k = 0; k < at.size; ++k)
          mean.gradient[at.local[k]] += weight * at.test_gradient[k];
        if (axisymmetric)
          for (unsigned int k = 0; k < at.size; ++k)
            if (data.points[q][0] > 0)
              mean.hoop[at.local[k]] += weight * at.value[k] / data.points[q][0];
      }
    return mean;
  }

  template <int dim>
  void
  Mechanics<dim>::prepare_nitsche_cells()
  {
    // The means and the penalty depend on the reference cell only (total
    // Lagrangian): once, not at every sub-step.
    nitsche_cells.assign(context.domain.triangulation().n_active_cells(), NitscheCell());
    for (const auto &cell : context.domain.triangulation().active_cell_iterators())
      if (cell->is_locally_owned())
        {
          const auto &faces = forced_faces[cell->active_cell_index()];
          if (std::none_of(faces.begin(), faces.end(), [](const ForcedFace &f) { return f.penalized; }))
            continue;
          const ShapeData<dim> &data   = cell_shape(cell);
          double                volume = 0;
          for (unsigned int q = 0; q < data.n_points(); ++q)
            volume += data.JxW[q];
          if (volume == 0)
            continue; // nodal integration: only the axis, where a plain penalty acts, is penalized here
          NitscheCell &nitsche = nitsche_cells[cell->active_cell_index()];
          nitsche.mean         = mean_test_shapes(cell, volume);
          nitsche.kappa        = nitsche_stiffness(cell, cell_size[cell->active_cell_index()], volume);
        }
  }

  template <int dim>
  dealii::Tensor<2, 3>
  Mechanics<dim>::adjoint_stress(const dealii::Tensor<4, 3> &  tangent,
                                 const dealii::Tensor<1, dim> &error,
                                 const dealii::Tensor<1, dim> &N) const
  {
    // The consistency traction P_mean N is linear in the cell's unknowns
    // through P_mean = C : mean Grad u near rest; adding its transpose applied
    // to the boundary's displacement error makes the boundary operator
    // symmetric (Nitsche's method), positive definite once the penalty
    // exceeds the bound of nitsche_stiffness, and central differences stay
    // stable. Without it the one-sided term drove a growing oscillation even
    // at a penalty of 10 M / h (tests/mechanics/nitsche_tensile).
    dealii::Tensor<2, 3> S; // S_ij = error_c N_b C_cbij
    for (unsigned int c = 0; c < dim; ++c)
      for (unsigned int b = 0; b < dim; ++b)
        if (error[c] != 0 && N[b] != 0)
          S += (error[c] * N[b]) * tangent[c][b];
    return S;
  }

  template <int dim>
  void
  Mechanics<dim>::add_adjoint_consistency(const dealii::Tensor<2, 3> &         S,
                                          const MeanTestShapes &               mean,
                                          std::vector<dealii::Tensor<1, dim>> &force) const
  {
    // The adjoint term's test function is the cell's mean test gradient, the
    // same at every face point: the points' stresses S ds are summed first
    // and spread over the unknowns once a cell.
    for (unsigned int a = 0; a < mean.gradient.size(); ++a)
      {
        for (unsigned int i = 0; i < dim; ++i)
          for (unsigned int j = 0; j < dim; ++j)
            force[a][i] += S[i][j] * mean.gradient[a][j];
        if (!mean.hoop.empty())
          force[a][0] += S[2][2] * mean.hoop[a];
      }
  }

  template <int dim>
  void
  Mechanics<dim>::add_boundary_forces(const cell_iterator & cell,
                                      const ShapeData<dim> &data,
                                      CellState &           s,
                                      ForceTotals &         totals,
                                      const bool            engage_every_contact) const
  {
    ForceProfile::Scope scope(profile, ForceProfile::boundary_forces);
    const double        kappa = penalty_factor * reference_modulus[s.material] / s.h;
    s.f_boundary.assign(data.n_dofs(), dealii::Tensor<1, dim>());

    // The first Piola traction P N of a penalized boundary comes from the
    // cell's mean effective stress: exact for homogeneous states, which is
    // what makes the CRK patch test pass. The penalty alone (Weak boundary
    // form) does not need it.
    dealii::Tensor<2, 3> P_mean;
    double               volume = 0;
    for (unsigned int q = 0; nitsche_consistency && q < s.P.size(); ++q)
      {
        P_mean += s.W[q] * s.P[q];
        volume += s.W[q];
      }
    if (volume > 0) // (a cell without a point has no Nitsche face: NodalIntegration saw to it)
      P_mean /= volume;
    const NitscheCell &nitsche = nitsche_cells[cell->active_cell_index()];
    dealii::Tensor<2, 3> adjoint; // sum over the penalized points of their adjoint stress times ds
    bool                 penalized = false;

    for (const ForcedFace &forced : forced_faces[cell->active_cell_index()])
      {
        const ShapeData<dim> &face_data = face_shape(cell, forced.face);
        const auto &          local     = forced.cell_local;
        for (unsigned int q = 0; q < face_data.n_points(); ++q)
          {
            const dealii::Point<dim> &X  = face_data.points[q];
            const double              ds = face_data.JxW[q];
            const double ds_penalty = penalty_measure(face_data, q, s.h);
            dealii::Tensor<1, dim> u_q;
            for (unsigned int a = 0; a < face_data.n_dofs(); ++a)
              u_q += face_data.values(a, q) * s.u[local[a]];

            // t acts with the measure ds, t_penalty with ds_penalty.
            dealii::Tensor<1, dim> t, t_penalty;
            if (forced.tracted)
              for (unsigned int c = 0; c < dim; ++c)
                t[c] += traction[c]->value(X);
            if (forced.contact)
              {
                const double gap = wall.gap(X + u_q);
                if (gap < 0 || bilateral_wall || engage_every_contact)
                  t -= kappa * gap * wall.normal;
                totals.penetration = std::max(totals.penetration, -gap);
              }
            if (forced.penalized)
              {
                const auto &N = face_data.normals[q];
                // Nitsche's consistency traction P N; with the penalty only
                // (Weak boundary form) it and the adjoint stay out.
                dealii::Tensor<1, dim> PN;
                if (nitsche_consistency)
                  for (unsigned int c = 0; c < dim; ++c)
                    for (unsigned int b = 0; b < dim; ++b)
                      PN[c] += P_mean[c][b] * N[b];
                // The boundary's displacement error, in the constrained directions.
                dealii::Tensor<1, dim> error;
                if (forced.velocity)
                  {
                    for (unsigned int c = 0; c < dim; ++c)
                      if (prescribed_component[c])
                        {
                          t[c] += PN[c];
                          error[c] = u_q[c] - face_displacement[forced.slot][q][c];
                        }
                  }
                else
                  {
                    t += (PN * N) * N;
                    error = (u_q * N) * N;
                  }
                // On the axis the Nitsche terms vanish with 2 pi R: a plain
                // penalty holds u_r = 0 there.
                t_penalty -= (on_axis(X, s.h) ? kappa : nitsche.kappa) * error;
                if (nitsche_consistency)
                  adjoint += ds * adjoint_stress(reference_tangent[s.material], error, N);
                penalized = true;
              }
            const dealii::Tensor<1, dim> measured = t * ds + t_penalty * ds_penalty;
            for (unsigned int a = 0; a < face_data.n_dofs(); ++a)
              s.f_boundary[local[a]] += measured * face_data.values(a, q);
          }
      }
    if (penalized && nitsche_consistency)
      add_adjoint_consistency(adjoint, nitsche.mean, s.f_boundary);
  }

  template <int dim>
  void
  Mechanics<dim>::scatter(const cell_iterator &                      cell,
                          const std::vector<dealii::Tensor<1, dim>> &local,
                          std::array<std::vector<double>, dim> &     relevant) const
  {
    const auto &positions = cell_relevant[cell->active_cell_index()];
    for (unsigned int i = 0; i < local.size(); ++i)
      for (unsigned int c = 0; c < dim; ++c)
        relevant[c][positions[i]] += local[i][c];
  }

  template <int dim>
  double
  Mechanics<dim>::sub_step_from(const double spacing_bound) const
  {
    if (step_calibration > 0)
      return cfl_safety * step_calibration * spacing_bound;
    // Penalties stiffen the boundary nodes: a node of mass rho h^d / 2 on a
    // spring beta rho c^2 h^(d-2) has omega^2 = 2 beta c^2 / h^2, which adds
    // to the bulk's (2 c / h)^2 (Gershgorin), so the step shrinks by
    // sqrt(1 + beta / 2); a cell with one constrained face has the Nitsche
    // penalty beta_N M / h. A particle contact spring adds beta_p c^2 / h^2
    // to a node's (2 c / h)^2 wherever the node is.
    double beta = 0;
    if (!contact_ids.empty())
      beta = penalty_factor;
    if (!strong_boundaries && !(velocity_ids.empty() && symmetry_ids.empty()))
      beta = std::max(beta, nitsche_factor);
    return cfl_safety * spacing_bound / std::sqrt(1 + beta / 2 + particle_contact_stiffness / 4);
  }

  template <int dim>
  void
  Mechanics<dim>::finish_forces(const double t, const ForceTotals &totals)
  {
    const MPI_Comm comm = context.domain.communicator();
    // Every rank must learn of a failure on any rank before the next
    // collective call.
    for (const auto &message : dealii::Utilities::MPI::all_gather(comm, totals.failure))
      if (!message.empty())
        {
          std::ostringstream s;
          s << "mechanics: " << message << " at t = " << t
            << " s; the last good output (fields or time series) is at t = " << last_output_time << " s";
          throw RunError(s.str());
        }

    // The rank's forces on its relevant unknowns, summed over the ranks
    // into the owners' entries.
    ForceProfile::Scope scope(profile, ForceProfile::communication);
    for (unsigned int c = 0; c < dim; ++c)
      {
        internal_force[c] = 0;
        boundary_force[c] = 0;
        internal_force[c].add(relevant_indices, relevant_force[c]);
        boundary_force[c].add(relevant_indices, relevant_boundary_force[c]);
        internal_force[c].compress(dealii::VectorOperation::add);
        boundary_force[c].compress(dealii::VectorOperation::add);
        internal_force[c].extract_subvector_to(owned_indices, f[c]);
        boundary_force[c].extract_subvector_to(owned_indices, f_boundary[c]);
        for (unsigned int k = 0; k < owned_indices.size(); ++k)
          f[c][k] += f_boundary[c][k];
      }

    energy.stored = dealii::Utilities::MPI::sum(totals.stored, comm);
    // (The dissipated energy includes the viscous work: add_bulk_viscosity
    // adds it to each point's dissipated energy density.)
    energy.dissipated       = dealii::Utilities::MPI::sum(totals.dissipated, comm);
    max_plastic_strain      = std::max(max_plastic_strain, dealii::Utilities::MPI::max(totals.plastic, comm));
    max_contact_penetration = std::max(max_contact_penetration, dealii::Utilities::MPI::max(totals.penetration, comm));
    const double smallest = dealii::Utilities::MPI::min(totals.step, comm);
    last_spacing_bound    = smallest;
    last_wave_bound       = dealii::Utilities::MPI::min(totals.wave_step, comm);
    stable_step           = sub_step_from(smallest);
    if (minimum_step_fraction > 0 && initial_stable_step > 0 && stable_step < minimum_step_fraction * initial_stable_step)
      {
        // Name the place on the rank that has it.
        std::string place;
        for (const auto &p : dealii::Utilities::MPI::all_gather(
               comm, totals.step == smallest ? point_to_string(totals.step_place) : std::string()))
          if (!p.empty() && place.empty())
            place = p;
        std::ostringstream s;
        s << "mechanics: the stable sub-step " << stable_step << " s fell below Mechanics/Minimum step fraction = "
          << minimum_step_fraction << " of the initial " << initial_stable_step
          << " s (the material near the reference point " << place << " is crushed) at t = " << t
          << " s; the last good output (fields or time series) is at t = " << last_output_time << " s";
        throw RunError(s.str());
      }
  }

#define EMBER_INSTANTIATE_FORCES(dim)                                                                          \
  template void Mechanics<dim>::compute_forces(double, double);                                                \
  template bool Mechanics<dim>::cell_kinematics(const cell_iterator &, const ShapeData<dim> &, CellState &,    \
                                                ForceTotals &) const;                                          \
  template bool Mechanics<dim>::update_material(const cell_iterator &, const ShapeData<dim> &, double,         \
                                                CellState &, ForceTotals &);                                   \
  template void Mechanics<dim>::add_bulk_viscosity(const cell_iterator &, double, CellState &, ForceTotals &);  \
  template void Mechanics<dim>::free_particle_point(MechanicsPoint &, CellState &, unsigned int, ForceTotals &) const; \
  template void Mechanics<dim>::uncorrected_kinematics(const cell_iterator &, const ShapeData<dim> &, CellState &) const; \
  template dealii::Tensor<2, 3> Mechanics<dim>::correction(const cell_iterator &, unsigned int) const; \
  template void Mechanics<dim>::correct_stresses_for_cuts(const cell_iterator &, CellState &) const; \
  template void Mechanics<dim>::add_bulk_viscosity_of(const cell_iterator &, unsigned int, unsigned int, double, \
                                                      CellState &, ForceTotals &);                               \
  template void Mechanics<dim>::limit_stable_step(const ShapeData<dim> &, CellState &, ForceTotals &) const; \
  template void Mechanics<dim>::add_nodal_stabilization(const cell_iterator &, CellState &, ForceTotals &, bool); \
  template void Mechanics<dim>::add_internal_force(const cell_iterator &, const ShapeData<dim> &, CellState &) \
    const;                                                                                                    \
  template void Mechanics<dim>::add_boundary_forces(const cell_iterator &, const ShapeData<dim> &, CellState &, \
                                                    ForceTotals &, bool) const;                                      \
  template void Mechanics<dim>::scatter(const cell_iterator &, const std::vector<dealii::Tensor<1, dim>> &,    \
                                        std::array<std::vector<double>, dim> &) const;                         \
  template void Mechanics<dim>::finish_forces(double, const ForceTotals &);                                  \
  template void Mechanics<dim>::prepare_nitsche_cells();                                                      \
  template double Mechanics<dim>::sub_step_from(double) const;                                                \
  template bool   Mechanics<dim>::on_axis(const dealii::Point<dim> &, double) const;

  EMBER_INSTANTIATE_FORCES(2)
  EMBER_INSTANTIATE_FORCES(3)
#undef EMBER_INSTANTIATE_FORCES
} // namespace ember
