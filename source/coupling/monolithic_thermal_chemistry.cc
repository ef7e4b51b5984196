#include <deal.II/sundials/arkode.h>

#include <arkode/arkode_arkstep.h>

#include <ember/base/input_error.h>
#include <ember/base/scene.h>
#include <ember/coupling/monolithic_thermal_chemistry.h>
#include <ember/discretization/discretization.h>
#include <ember/discretization/linear_solver.h>
#include <ember/fields/field_store.h>
#include <ember/fields/thermal_field.h>
#include <ember/fields/thermal_operator.h>
#include <ember/geometry/domain.h>
#include <ember/materials/material_description.h>
#include <ember/io/state_archive.h>

#include <petscvec.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace ember
{
  namespace
  {
    /** Read access to the owned entries of a PETSc vector. */
    class LocalRead
    {
    public:
      explicit LocalRead(const dealii::PETScWrappers::VectorBase &v)
        : vector(v)
      {
        VecGetArrayRead(vector, &data);
      }
      ~LocalRead()
      {
        VecRestoreArrayRead(vector, &data);
      }
      double
      operator[](const std::size_t i) const
      {
        return data[i];
      }

    private:
      const dealii::PETScWrappers::VectorBase &vector;
      const PetscScalar *                      data;
    };

    /** Write access to the owned entries of a PETSc vector. */
    class LocalWrite
    {
    public:
      explicit LocalWrite(dealii::PETScWrappers::VectorBase &v)
        : vector(v)
      {
        VecGetArray(vector, &data);
      }
      ~LocalWrite()
      {
        VecRestoreArray(vector, &data);
      }
      double &
      operator[](const std::size_t i)
      {
        return data[i];
      }

    private:
      dealii::PETScWrappers::VectorBase &vector;
      PetscScalar *                      data;
    };
  } // namespace

  template <int dim>
  MonolithicThermalChemistry<dim>::MonolithicThermalChemistry(const SimulationContext<dim> &context)
    : context(context)
    , settings(PointReactors::settings_of_scene(context.scene))
    , rho(context.material.density("the monolithic thermal-chemical system (rho q)"))
  {
    // The system stops itself at ignition: no ceiling, no quench.
    stop_temperature = context.scene.get_nonnegative_double("Chemistry/Ignition temperature");
  }

  template <int dim>
  std::string
  MonolithicThermalChemistry<dim>::name() const
  {
    return "heat and chemistry";
  }

  template <int dim>
  std::vector<std::string>
  MonolithicThermalChemistry<dim>::takes_over() const
  {
    return {"heat", "chemistry"};
  }

  template <int dim>
  std::string
  MonolithicThermalChemistry<dim>::describe_step() const
  {
    return "one implicit ARKODE system of the temperature field and the mass fractions at every point";
  }

  template <int dim>
  void
  MonolithicThermalChemistry<dim>::connect()
  {
    temperature   = &context.fields.template get<ThermalField<dim>>(fields::temperature, name());
    heat_operator = &context.fields.template get<ThermalOperator<dim>>(fields::heat_operator, name());
    model         = &context.fields.template get<const ReactionModel>(fields::reaction_model, name());
    state         = &context.fields.template get<ReactorStates>(fields::reactor_states, name());
    ignition      = &context.fields.template get<IgnitionRecord>(fields::ignition, name());
    m             = model->n_species();
    copy_cell_shapes();
    partition_unknowns();
    find_fixed_rows();
    allocate_system();
    // What enters the field inside the system, the energy account can only
    // book for a one-step model (its heat from the burnt mass).
    if (!(model->depletes() && m == 1))
      temperature->note_unbooked("the monolithic system's reaction heat is booked for one-step depleting models only");
    if (heat_operator->has_sources())
      temperature->note_unbooked("the monolithic system integrates heat's source and flux boundaries itself");
  }

  template <int dim>
  void
  MonolithicThermalChemistry<dim>::copy_cell_shapes()
  {
    // The shape values at every owned cell, once: every right-hand side needs them.
    ShapeData<dim> scratch;
    for (const auto &cell : context.domain.triangulation().active_cell_iterators())
      if (cell->is_locally_owned())
        {
          const ShapeData<dim> &data = context.discretization.shapes().cell_values(cell, scratch);
          CellShape             c;
          c.dof_indices = data.dof_indices;
          c.values      = data.values;
          c.JxW         = data.JxW;
          c.first_point = state->point_index(cell, 0);
          cells.push_back(std::move(c));
        }
  }

  template <int dim>
  void
  MonolithicThermalChemistry<dim>::partition_unknowns()
  {
    // Block 0: the temperature coefficients; block 1: the mass fractions,
    // numbered rank after rank.
    const MPI_Comm      comm    = context.domain.communicator();
    const unsigned long n_local = static_cast<unsigned long>(state->n_points()) * m;
    unsigned long       offset  = 0;
    MPI_Exscan(&n_local, &offset, 1, MPI_UNSIGNED_LONG, MPI_SUM, comm);
    if (dealii::Utilities::MPI::this_mpi_process(comm) == 0)
      offset = 0; // MPI_Exscan leaves rank 0's result undefined
    dealii::IndexSet species(dealii::Utilities::MPI::sum(n_local, comm));
    species.add_range(offset, offset + n_local);
    partitioning = {context.discretization.basis().locally_owned_dofs(), species};
  }

  template <int dim>
  void
  MonolithicThermalChemistry<dim>::find_fixed_rows()
  {
    // Fixed temperatures become rows d (g - T) of the ODE; a constraint that
    // ties a value to others (a hanging node) would need an algebraic row.
    bool tied = false;
    for (const auto i : context.discretization.basis().locally_owned_dofs())
      if (heat_operator->constraints().is_constrained(i))
        {
          const auto *entries = heat_operator->constraints().get_constraint_entries(i);
          if (entries != nullptr && !entries->empty())
            tied = true;
          fixed_rows.push_back(i);
        }
    // Every rank refuses together, before the next collective call.
    if (dealii::Utilities::MPI::max(static_cast<int>(tied), context.domain.communicator()) > 0)
      throw RunError("heat and chemistry: the monolithic coupling supports fixed temperatures only, not "
                     "constraints between unknowns (hanging nodes); use Coupling/Heat and chemistry/Scheme = strang");
  }

  template <int dim>
  void
  MonolithicThermalChemistry<dim>::allocate_system()
  {
    const MPI_Comm comm  = context.domain.communicator();
    const auto &   owned = context.discretization.basis().locally_owned_dofs();
    mass.reinit(owned, owned, heat_operator->sparsity(), comm);
    stiffness.reinit(owned, owned, heat_operator->sparsity(), comm);
    newton_matrix.reinit(owned, owned, heat_operator->sparsity(), comm);
    load.reinit(owned, comm);
    ghosted.reinit(owned, context.discretization.basis().locally_relevant_dofs(), comm);
    time_dependent_data = heat_operator->data_depend_on_time();
    const auto stencil  = LinearSolver::stencil_of(context.scene);
    newton_solver       = std::make_unique<LinearSolver>(context.scene, "Heat", comm, stencil);
    mass_solver         = std::make_unique<LinearSolver>(context.scene, "Heat", comm, stencil);
    const unsigned int n_points = state->n_points();
    q_T.resize(n_points);
    q_Y.resize(n_points * m);
    r_T.resize(n_points * m);
    r_Y.resize(n_points * m * m);
  }

  template <int dim>
  MonolithicThermalChemistry<dim>::~MonolithicThermalChemistry() = default;

  template <int dim>
  void
  MonolithicThermalChemistry<dim>::update_load(const double t)
  {
    // Loads, boundary data and fixed temperatures are rebuilt only when the
    // scene's expressions depend on time.
    if (load_time >= 0 && (!time_dependent_data || t == load_time))
      return;
    dealii::TimerOutput::Scope scope(context.timer, "heat: assembly");
    heat_operator->assemble_semidiscrete(t, mass, stiffness, load);
    // deal.II leaves the right-hand side of a fixed row at zero (its linear
    // solves are followed by distribute()). As a row of the ODE it must hold
    // T_c at g, M_cc dT_c/dt = K_cc (g - T_c), so its load is K_cc g.
    for (const auto i : fixed_rows)
      load(i) = stiffness.el(i, i) * heat_operator->constraints().get_inhomogeneity(i);
    load.compress(dealii::VectorOperation::insert);
    load_time = t;
    mass_solver_ready = false;
  }

  template <int dim>
  void
  MonolithicThermalChemistry<dim>::temperature_at_points(const dealii::PETScWrappers::MPI::Vector &T,
                                                         std::vector<double> &values) const
  {
    ghosted = T;
    values.assign(state->n_points(), 0.0);
    for (const CellShape &c : cells)
      for (unsigned int i = 0; i < c.dof_indices.size(); ++i)
        {
          const double coefficient = ghosted(c.dof_indices[i]);
          for (unsigned int q = 0; q < c.JxW.size(); ++q)
            values[c.first_point + q] += coefficient * c.values(i, q);
        }
  }

  template <int dim>
  void
  MonolithicThermalChemistry<dim>::integrate_point_values(const std::vector<double> &         w,
                                                          dealii::PETScWrappers::MPI::Vector &out) const
  {
    out = 0;
    dealii::Vector<double> local;
    for (const CellShape &c : cells)
      {
        local.reinit(c.dof_indices.size());
        for (unsigned int q = 0; q < c.JxW.size(); ++q)
          for (unsigned int i = 0; i < c.dof_indices.size(); ++i)
            local(i) += c.values(i, q) * w[c.first_point + q] * c.JxW[q];
        heat_operator->constraints().distribute_local_to_global(local, c.dof_indices, out);
      }
    out.compress(dealii::VectorOperation::add);
  }

  template <int dim>
  int
  MonolithicThermalChemistry<dim>::rhs(const VectorType &y, VectorType &f)
  {
    const unsigned int  n   = state->n_points();
    std::vector<double> T, heat_release(n);
    temperature_at_points(y.block(0), T);
    bool not_finite = false;
    {
      const LocalRead Y(y.block(1));
      LocalWrite      fY(f.block(1));
      std::vector<double> Yp(m), rates(m);
      for (unsigned int p = 0; p < n && !not_finite; ++p)
        {
          // Rates vanish at T <= 0 (an undershoot of the interpolated field);
          // only a non-finite temperature is an error.
          not_finite = !std::isfinite(T[p]);
          if (not_finite)
            break;
          for (unsigned int i = 0; i < m; ++i)
            Yp[i] = Y[p * m + i];
          const double Tp     = std::min(T[p], settings.temperature_ceiling);
          double       dfactor;
          const double factor = settings.rate_factor(T[p], dfactor);
          heat_release[p]     = factor * rho * model->rates(Tp, Yp.data(), rates.data());
          for (unsigned int i = 0; i < m; ++i)
            fY[p * m + i] = factor * rates[i];
          not_finite = !std::isfinite(heat_release[p]);
        }
    }
    // Recoverable (ARKODE retries with a smaller step), on every rank together.
    if (dealii::Utilities::MPI::max(static_cast<int>(not_finite), context.domain.communicator()) > 0)
      return 1;
    // A stage past the ignition temperature ends the attempt (advance()
    // then narrows down the crossing); every rank evaluates together.
    if (stop_temperature > 0)
      {
        double peak = 0;
        for (const double v : T)
          peak = std::max(peak, v);
        if (dealii::Utilities::MPI::max(peak, context.domain.communicator()) >= stop_temperature)
          throw IgnitionReached();
      }
    // f_T = b - K T + R; a fixed row reads K_cc (g - T_c) (update_load).
    dealii::PETScWrappers::MPI::Vector reaction(load);
    integrate_point_values(heat_release, reaction);
    stiffness.vmult(f.block(0), y.block(0));
    f.block(0).sadd(-1.0, 1.0, load);
    f.block(0) += reaction;
    return std::isfinite(f.block(0).l2_norm()) ? 0 : 1;
  }

  template <int dim>
  void
  MonolithicThermalChemistry<dim>::linearize(const VectorType &y)
  {
    std::vector<double> T;
    temperature_at_points(y.block(0), T);
    const LocalRead     Y(y.block(1));
    std::vector<double> Yp(m);
    for (unsigned int p = 0; p < state->n_points(); ++p)
      {
        for (unsigned int i = 0; i < m; ++i)
          Yp[i] = Y[p * m + i];
        const bool held = T[p] > settings.temperature_ceiling;
        model->jacobian(std::min(T[p], settings.temperature_ceiling), Yp.data(), q_T[p], &q_Y[p * m], &r_T[p * m], &r_Y[p * m * m]);
        if (held)
          {
            // Rates of the ceiling times the quench factor (see Settings).
            double              dfactor;
            const double        factor = settings.rate_factor(T[p], dfactor);
            std::vector<double> r(m);
            const double        q = model->rates(settings.temperature_ceiling, Yp.data(), r.data());
            q_T[p]                = q * dfactor;
            for (unsigned int i = 0; i < m; ++i)
              {
                r_T[p * m + i] = r[i] * dfactor;
                q_Y[p * m + i] *= factor;
                for (unsigned int j = 0; j < m; ++j)
                  r_Y[p * m * m + i * m + j] *= factor;
              }
          }
      }
    ++jacobian_version;
  }

  template <int dim>
  int
  MonolithicThermalChemistry<dim>::solve_newton(VectorType &x, const VectorType &b, const double gamma)
  {
    const unsigned int n   = state->n_points();

    // Per point: B = I - gamma r_Y, and the pieces of the condensed system.
    std::vector<double> B(m * m), coefficient(n), rhs_weight(n), BinvrT(n * m);
    std::vector<double> BinvbY(n * m);
    bool                singular = false;
    {
      const LocalRead bY(b.block(1));
      for (unsigned int p = 0; p < n && !singular; ++p)
        {
          for (unsigned int i = 0; i < m; ++i)
            for (unsigned int j = 0; j < m; ++j)
              B[i * m + j] = (i == j ? 1.0 : 0.0) - gamma * r_Y[p * m * m + i * m + j];
          for (unsigned int i = 0; i < m; ++i)
            {
              BinvrT[p * m + i] = r_T[p * m + i];
              BinvbY[p * m + i] = bY[p * m + i];
            }
          std::vector<double> factor = B;
          singular                   = !solve_small_dense(m, factor.data(), &BinvrT[p * m]);
          factor                     = B;
          singular                   = !solve_small_dense(m, factor.data(), &BinvbY[p * m]) || singular;
          double qB_rT = 0, qB_bY = 0;
          for (unsigned int i = 0; i < m; ++i)
            {
              qB_rT += q_Y[p * m + i] * BinvrT[p * m + i];
              qB_bY += q_Y[p * m + i] * BinvbY[p * m + i];
            }
          coefficient[p] = rho * (q_T[p] + gamma * qB_rT);
          rhs_weight[p]  = gamma * rho * qB_bY;
        }
    }
    // A singular point block on any rank: every rank lets ARKODE retry.
    if (dealii::Utilities::MPI::max(static_cast<int>(singular), context.domain.communicator()) > 0)
      return 1;

    const bool rebuild = (assembled_version != jacobian_version || assembled_gamma != gamma);
    if (rebuild)
      {
        newton_matrix.copy_from(mass);
        newton_matrix.add(gamma, stiffness);
        dealii::FullMatrix<double> local;
        for (const CellShape &c : cells)
          {
            const unsigned int k = c.dof_indices.size();
            local.reinit(k, k);
            for (unsigned int q = 0; q < c.JxW.size(); ++q)
              {
                const double w = -gamma * coefficient[c.first_point + q] * c.JxW[q];
                for (unsigned int i = 0; i < k; ++i)
                  for (unsigned int j = 0; j < k; ++j)
                    local(i, j) += w * c.values(i, q) * c.values(j, q);
              }
            heat_operator->constraints().distribute_local_to_global(local, c.dof_indices, newton_matrix);
          }
        newton_matrix.compress(dealii::VectorOperation::add);
        // Distribution gave fixed rows a diagonal of the reaction part too;
        // their exact Jacobian is that of d (g - T) alone.
        for (const auto i : fixed_rows)
          newton_matrix.set(i, i, mass.el(i, i) + gamma * stiffness.el(i, i));
        newton_matrix.compress(dealii::VectorOperation::insert);
        assembled_version = jacobian_version;
        assembled_gamma   = gamma;
      }

    dealii::PETScWrappers::MPI::Vector rhs_T(load);
    integrate_point_values(rhs_weight, rhs_T);
    rhs_T += b.block(0);
    try
      {
        dealii::TimerOutput::Scope scope(context.timer, "heat and chemistry: Newton solve");
        x.block(0) = 0; // from zero: the tolerance is then relative to the right-hand side
        counters.linear_iterations += newton_solver->solve(newton_matrix, x.block(0), rhs_T, rebuild, false);
      }
    catch (const RunError &)
      {
        return 1; // ARKODE retries with a smaller step
      }

    std::vector<double> xT;
    temperature_at_points(x.block(0), xT);
    LocalWrite xY(x.block(1));
    for (unsigned int p = 0; p < n; ++p)
      for (unsigned int i = 0; i < m; ++i)
        xY[p * m + i] = BinvbY[p * m + i] + gamma * BinvrT[p * m + i] * xT[p];
    return 0;
  }

  template <int dim>
  void
  MonolithicThermalChemistry<dim>::jacobian_times(const VectorType &v, VectorType &Jv)
  {
    // J v = (-K v_T + int v rho (q_T v_T + q_Y v_Y), r_T v_T + r_Y v_Y).
    std::vector<double> vT, w(state->n_points());
    temperature_at_points(v.block(0), vT);
    {
      const LocalRead vY(v.block(1));
      LocalWrite      JY(Jv.block(1));
      for (unsigned int p = 0; p < state->n_points(); ++p)
        {
          w[p] = q_T[p] * vT[p];
          for (unsigned int i = 0; i < m; ++i)
            {
              w[p] += q_Y[p * m + i] * vY[p * m + i];
              double sum = r_T[p * m + i] * vT[p];
              for (unsigned int j = 0; j < m; ++j)
                sum += r_Y[p * m * m + i * m + j] * vY[p * m + j];
              JY[p * m + i] = sum;
            }
          w[p] *= rho;
        }
    }
    dealii::PETScWrappers::MPI::Vector reaction(load);
    integrate_point_values(w, reaction);
    stiffness.vmult(Jv.block(0), v.block(0));
    Jv.block(0) *= -1.0;
    Jv.block(0) += reaction;
  }

  template <int dim>
  int
  MonolithicThermalChemistry<dim>::solve_mass_system(VectorType &x, const VectorType &b)
  {
    try
      {
        // From zero: the tolerance is then relative to b.
        x.block(0) = 0;
        mass_solver->solve(mass, x.block(0), b.block(0), !mass_solver_ready, true);
        mass_solver_ready = true;
      }
    catch (const RunError &)
      {
        return 1; // ARKODE retries with a smaller step
      }
    x.block(1) = b.block(1);
    return 0;
  }

  template <int dim>
  void
  MonolithicThermalChemistry<dim>::create_integrator(const double t, const double dt)
  {
    using ARKode = dealii::SUNDIALS::ARKode<VectorType>;
    // One integrator for the whole run: its step size and order carry over
    // from one time step of the scene to the next.
    const double end_time = context.scene.get_double("Time/End time");
    typename ARKode::AdditionalData data(t,
                                         std::max(end_time, t + dt),
                                         dt * 1e-3,
                                         dt,
                                         0.0,
                                         settings.maximum_order,
                                         10,
                                         false,
                                         false,
                                         true,
                                         3,
                                         settings.absolute_tolerance,
                                         settings.relative_tolerance);
    ode = std::make_unique<ARKode>(data, context.domain.communicator());
    ode->implicit_function = [this](const double time, const VectorType &u, VectorType &f) -> int {
      update_load(time);
      dealii::TimerOutput::Scope scope(context.timer, "heat and chemistry: right-hand side");
      return guard.check(rhs(u, f), ode->get_arkode_memory(), time);
    };
    // Called before every Newton solve, at the current iterate.
    ode->jacobian_times_setup = [this](const double, const VectorType &u, const VectorType &) -> int {
      linearize(u);
      return 0;
    };
    ode->jacobian_times_vector =
      [this](const VectorType &v, VectorType &Jv, const double, const VectorType &, const VectorType &) -> int {
      jacobian_times(v, Jv);
      return 0;
    };
    ode->solve_linearized_system = [this](dealii::SUNDIALS::SundialsOperator<VectorType> &,
                                          dealii::SUNDIALS::SundialsPreconditioner<VectorType> &,
                                          VectorType &      x,
                                          const VectorType &b,
                                          double) -> int {
      double gamma = 0;
      ARKStepGetCurrentGamma(ode->get_arkode_memory(), &gamma);
      double t = 0;
      ARKStepGetCurrentTime(ode->get_arkode_memory(), &t);
      return guard.check(solve_newton(x, b, gamma), ode->get_arkode_memory(), t);
    };
    ode->mass_times_vector = [this](const double, const VectorType &v, VectorType &Mv) -> int {
      mass.vmult(Mv.block(0), v.block(0));
      Mv.block(1) = v.block(1);
      return 0;
    };
    ode->solve_mass = [this](dealii::SUNDIALS::SundialsOperator<VectorType> &,
                             dealii::SUNDIALS::SundialsPreconditioner<VectorType> &,
                             VectorType &      x,
                             const VectorType &b,
                             double) -> int { return solve_mass_system(x, b); };
    ode->output_step  = [](const double, const VectorType &, const unsigned int) {};
    // Steps no longer than the scene's: the wrapper lets ARKODE run past a
    // call's target (and interpolate) towards End time, and the next call's
    // stop time must not lie behind where it got to.
    ode->custom_setup = [dt](void *memory) {
      ARKStepSetMaxHnilWarns(memory, -1);
      ARKStepSetMaxStep(memory, dt);
      ArkodeStallGuard::configure(memory);
    };
  }

  template <int dim>
  void
  MonolithicThermalChemistry<dim>::integrate(VectorType &y, const double t0, const double t1)
  {
    const bool first = !ode;
    if (first)
      create_integrator(t0, t1 - t0);
    else if (restart)
      {
        // ARKODE's counters start again at zero: keep what they said.
        read_counters();
        previous = counters;
        ode->reset(t0, (t1 - t0) * 1e-3, y);
      }
    restart = false;
    guard.start(first ? nullptr : ode->get_arkode_memory());
    try
      {
        ode->solve_ode_incrementally(y, t1, first);
      }
    catch (const IgnitionReached &)
      {
        restart = true; // ARKODE's state is that of an abandoned stage
        throw;
      }
    catch (const RunError &)
      {
        throw; // the stall guard's own message
      }
    catch (const std::exception &e)
      {
        std::ostringstream message;
        message << "heat and chemistry: monolithic ARKODE could not advance from t = " << t0 << " s to " << t1
                << " s (peak temperature " << temperature->coefficients().max() << " K at the start of the step): "
                << deal_ii_message(e) << "; loosen Chemistry/ARKODE tolerances, shorten Time/Time step "
                << "or use Coupling/Heat and chemistry/Scheme = strang";
        throw RunError(message.str());
      }
  }

  template <int dim>
  void
  MonolithicThermalChemistry<dim>::advance(const double t, const double dt)
  {
    // Another physics changed the field since our last step (mechanics gave
    // it heat): ARKODE, which would go on from its own copy of the state,
    // starts again from the field as it is now.
    if (temperature->version() != version_seen)
      restart = true;
    std::vector<double> before(state->n_points());
    for (unsigned int p = 0; p < state->n_points(); ++p)
      before[p] = state->mass_fraction(p, 0);
    const double crossing = integrate_step(t, dt);
    version_seen          = temperature->version();
    if (crossing >= 0)
      ignition->crossing_found = crossing;
    book_reaction_heat(before);
  }

  template <int dim>
  void
  MonolithicThermalChemistry<dim>::book_reaction_heat(const std::vector<double> &before)
  {
    // Only a one-step depleting model tells its heat from the burnt mass.
    if (!(model->depletes() && m == 1))
      return;
    double burnt = 0;
    for (const CellShape &c : cells)
      for (unsigned int q = 0; q < c.JxW.size(); ++q)
        burnt += (before[c.first_point + q] - state->mass_fraction(c.first_point + q, 0)) * c.JxW[q];
    const double heat =
      rho * model->complete_heat_release() * dealii::Utilities::MPI::sum(burnt, context.domain.communicator());
    released += heat;
    temperature->book("reaction heat", heat);
  }

  template <int dim>
  double
  MonolithicThermalChemistry<dim>::integrate_step(const double t, const double dt)
  {
    const MPI_Comm comm = context.domain.communicator();
    update_load(t);
    VectorType y(partitioning, comm);
    y.block(0) = temperature->owned_coefficients();
    {
      LocalWrite Y(y.block(1));
      for (unsigned int p = 0; p < state->n_points(); ++p)
        for (unsigned int i = 0; i < m; ++i)
          Y[p * m + i] = state->mass_fraction(p, i);
    }
    y.compress(dealii::VectorOperation::insert);

    double crossing = -1;
    const VectorType start = y;
    try
      {
        integrate(y, t, t + dt);
      }
    catch (const IgnitionReached &)
      {
        // Re-integrate the step in tenths, and the tenth in which a stage
        // passed the ignition temperature in tenths again, down to 1e-4 of
        // the step; the state kept is the last one before the crossing.
        double a = t, piece = dt / 10;
        y        = start;
        while (piece > dt * 1e-4)
          {
            bool crossed = false;
            for (unsigned int k = 0; k < 10 && !crossed; ++k)
              {
                VectorType trial = y;
                // Each piece from a fresh start at its own beginning: a
                // continuing integrator may step past the piece's end, and a
                // crossing found there would be booked one piece early.
                restart = true;
                try
                  {
                    integrate(trial, a, a + piece);
                    y = trial;
                    a += piece;
                  }
                catch (const IgnitionReached &)
                  {
                    crossed = true;
                  }
              }
            piece /= 10;
          }
        crossing = a;
        restart  = true;
      }
    read_counters();
    temperature->set(y.block(0));
    const LocalRead Y(y.block(1));
    for (unsigned int p = 0; p < state->n_points(); ++p)
      for (unsigned int i = 0; i < m; ++i)
        state->mass_fraction(p, i) = std::min(std::max(Y[p * m + i], 0.0), 1.0);
    return crossing;
  }

  template <int dim>
  void
  MonolithicThermalChemistry<dim>::read_counters()
  {
    // ARKODE's counters are totals since the integrator was (re)started.
    void *memory = ode->get_arkode_memory();
    long  count = 0, nfe = 0, nfi = 0;
    ARKStepGetNumSteps(memory, &count);
    counters.steps = previous.steps + count;
    ARKStepGetNumRhsEvals(memory, &nfe, &nfi);
    counters.rhs_evaluations = previous.rhs_evaluations + nfe + nfi;
    ARKStepGetNumNonlinSolvIters(memory, &count);
    counters.newton_iterations = previous.newton_iterations + count;
    ARKStepGetNumErrTestFails(memory, &count);
    counters.error_test_failures = previous.error_test_failures + count;
    ARKStepGetNumNonlinSolvConvFails(memory, &count);
    counters.convergence_failures = previous.convergence_failures + count;
  }

  template <int dim>
  PointReactors::Statistics
  MonolithicThermalChemistry<dim>::statistics() const
  {
    // One system for all ranks: steps, RHS evaluations and Newton iterations
    // are the same on every rank; linear iterations too (one solve).
    return counters;
  }

  template <int dim>
  void
  MonolithicThermalChemistry<dim>::save_state(StateArchive &archive)
  {
    archive.put_value(name() + "/released", released);
    archive.put_count(name() + "/version seen", version_seen);
    archive.put_values(name() + "/counters", counters.to_values());
    // The resumed run creates its integrator afresh at this time; so does
    // this run, so that both take the same steps from here on.
    if (ode)
      {
        read_counters();
        previous = counters;
        ode.reset();
      }
  }

  template <int dim>
  void
  MonolithicThermalChemistry<dim>::load_state(const StateArchive &archive)
  {
    released     = archive.get_value(name() + "/released");
    version_seen = archive.get_count(name() + "/version seen");
    counters     = PointReactors::Statistics::from_values(archive.get_any_values(name() + "/counters"));
    // The integrator is created at the next step, its counts on top of these.
    previous = counters;
    ode.reset();
  }

  template <int dim>
  void
  MonolithicThermalChemistry<dim>::write_results(JsonValue &results) const
  {
    const PointReactors::Statistics total = statistics();
    results["arkode"]                     = total.to_json();
    context.log << "  heat and chemistry: monolithic ARKODE " << total.to_string() << std::endl;
    if (model->depletes() && m == 1)
      results["chemical_heat"] = released;
  }

  template class MonolithicThermalChemistry<2>;
  template class MonolithicThermalChemistry<3>;
} // namespace ember
