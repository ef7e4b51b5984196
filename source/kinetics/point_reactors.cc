#include <deal.II/sundials/arkode.h>

#include <arkode/arkode_arkstep.h>

#include <ember/base/input_error.h>
#include <ember/base/scene.h>
#include <ember/kinetics/point_reactors.h>

#include <algorithm>
#include <numeric>
#include <cmath>
#include <sstream>

namespace ember
{
  bool
  solve_small_dense(const unsigned int n, double *A, double *b)
  {
    for (unsigned int k = 0; k < n; ++k)
      {
        unsigned int pivot = k;
        for (unsigned int i = k + 1; i < n; ++i)
          if (std::abs(A[i * n + k]) > std::abs(A[pivot * n + k]))
            pivot = i;
        if (!(std::abs(A[pivot * n + k]) > 0))
          return false;
        if (pivot != k)
          {
            for (unsigned int j = 0; j < n; ++j)
              std::swap(A[k * n + j], A[pivot * n + j]);
            std::swap(b[k], b[pivot]);
          }
        for (unsigned int i = k + 1; i < n; ++i)
          {
            const double factor = A[i * n + k] / A[k * n + k];
            for (unsigned int j = k; j < n; ++j)
              A[i * n + j] -= factor * A[k * n + j];
            b[i] -= factor * b[k];
          }
      }
    for (int i = n - 1; i >= 0; --i)
      {
        for (unsigned int j = i + 1; j < n; ++j)
          b[i] -= A[i * n + j] * b[j];
        b[i] /= A[i * n + i];
      }
    return true;
  }


  ArkodeStallGuard::ArkodeStallGuard(std::string who, std::string remedy)
    : who(std::move(who))
    , remedy(std::move(remedy))
  {}

  void
  ArkodeStallGuard::configure(void *arkode_memory)
  {
    ARKStepSetMaxNumSteps(arkode_memory, max_steps + 1);
  }

  void
  ArkodeStallGuard::start(void *arkode_memory)
  {
    failures_without_progress = 0;
    steps_at_start            = 0;
    if (arkode_memory != nullptr)
      ARKStepGetNumSteps(arkode_memory, &steps_at_start);
    steps_at_last_failure = steps_at_start;
  }

  int
  ArkodeStallGuard::check(const int status, void *arkode_memory, const double t)
  {
    long steps = 0;
    if (arkode_memory != nullptr)
      ARKStepGetNumSteps(arkode_memory, &steps);
    // Failures count until ARKODE completes a step again. (A failed attempt
    // ends the evolve call; the wrapper's next call succeeds at the start
    // state first, so failures are never consecutive callback by callback.)
    if (status != 0)
      {
        failures_without_progress = (steps == steps_at_last_failure) ? failures_without_progress + 1 : 1;
        steps_at_last_failure     = steps;
      }
    std::ostringstream message;
    if (steps - steps_at_start > max_steps)
      message << "chemistry: " << who << " took " << max_steps << " steps within one time step and reached only t = " << t
              << " s; the solution changes too fast for the tolerances (a runaway without an ignition "
              << "criterion to stop at?): " << remedy;
    else if (failures_without_progress > 50)
      message << "chemistry: " << who << " cannot proceed at t = " << t
              << " s: the right-hand side or the Newton solve failed 50 times without a completed "
              << "step (the state is not finite or the linear solver does not converge): " << remedy;
    else
      return status;
    throw RunError(message.str());
  }

  JsonValue
  PointReactors::Statistics::to_json() const
  {
    JsonValue json               = JsonValue::object();
    json["steps"]                = steps;
    json["rhs_evaluations"]      = rhs_evaluations;
    json["newton_iterations"]    = newton_iterations;
    json["linear_iterations"]    = linear_iterations;
    json["error_test_failures"]  = error_test_failures;
    json["convergence_failures"] = convergence_failures;
    return json;
  }

  std::string
  PointReactors::Statistics::to_string() const
  {
    std::ostringstream s;
    s << steps << " steps, " << rhs_evaluations << " RHS evaluations, " << newton_iterations
      << " Newton and " << linear_iterations << " linear iterations, " << error_test_failures
      << " error-test and " << convergence_failures << " convergence failures";
    return s.str();
  }

  std::vector<double>
  PointReactors::Statistics::to_values() const
  {
    return {double(steps),
            double(rhs_evaluations),
            double(newton_iterations),
            double(linear_iterations),
            double(error_test_failures),
            double(convergence_failures)};
  }

  PointReactors::Statistics
  PointReactors::Statistics::from_values(const std::vector<double> &values)
  {
    Statistics s;
    if (values.size() != 6)
      throw InputError("checkpoint: the integrator counters are corrupted (" + std::to_string(values.size()) +
                       " values, not 6)");
    s.steps                = values[0];
    s.rhs_evaluations      = values[1];
    s.newton_iterations    = values[2];
    s.linear_iterations    = values[3];
    s.error_test_failures  = values[4];
    s.convergence_failures = values[5];
    return s;
  }

  void
  PointReactors::continue_counting_from(const Statistics &statistics)
  {
    counters = statistics;
  }

  PointReactors::Statistics
  PointReactors::Statistics::sum(const MPI_Comm comm) const
  {
    // Steps are those of the slowest rank; the work counters add up.
    Statistics total;
    total.steps                = dealii::Utilities::MPI::max(steps, comm);
    total.rhs_evaluations      = dealii::Utilities::MPI::sum(rhs_evaluations, comm);
    total.newton_iterations    = dealii::Utilities::MPI::sum(newton_iterations, comm);
    total.linear_iterations    = dealii::Utilities::MPI::sum(linear_iterations, comm);
    total.error_test_failures  = dealii::Utilities::MPI::sum(error_test_failures, comm);
    total.convergence_failures = dealii::Utilities::MPI::sum(convergence_failures, comm);
    return total;
  }

  double
  PointReactors::Settings::rate_factor(const double T, double &derivative) const
  {
    derivative = 0;
    if (!quench_above_ceiling || !(T > temperature_ceiling))
      return 1;
    const double width  = 0.05 * temperature_ceiling;
    const double factor = std::exp(-(T - temperature_ceiling) / width);
    derivative          = -factor / width;
    return factor;
  }

  PointReactors::PointReactors(const ReactionModel &model, const Settings &settings)
    : model(model)
    , settings(settings)
  {}

  PointReactors::Settings
  PointReactors::settings_of_scene(const Scene &scene)
  {
    Settings settings;
    settings.method             = scene.get("Chemistry/Integrator");
    settings.fixed_steps        = scene.get_integer("Chemistry/Backward Euler steps");
    settings.relative_tolerance = scene.get_positive_double("Chemistry/ARKODE/Relative tolerance");
    settings.absolute_tolerance = scene.get_positive_double("Chemistry/ARKODE/Absolute tolerance");
    settings.maximum_order      = scene.get_integer("Chemistry/ARKODE/Maximum order");
    settings.points_per_batch   = scene.get_integer("Chemistry/ARKODE/Points per batch");
    return settings;
  }

  unsigned int
  PointReactors::stride() const
  {
    return 1 + model.n_species();
  }

  const PointReactors::Statistics &
  PointReactors::statistics() const
  {
    return counters;
  }

  bool
  PointReactors::point_rhs(const double *y, const double c, double *f) const
  {
    if (!(y[0] > 0) || !std::isfinite(y[0]))
      return false;
    const double T = std::min(y[0], settings.temperature_ceiling);
    double       dfactor;
    const double factor = settings.rate_factor(y[0], dfactor);
    f[0]                = factor * model.rates(T, y + 1, f + 1) / c;
    for (unsigned int i = 1; i < stride(); ++i)
      f[i] *= factor;
    for (unsigned int i = 0; i < stride(); ++i)
      if (!std::isfinite(f[i]))
        return false;
    return true;
  }

  void
  PointReactors::point_jacobian(const double *y, const double c, double *J) const
  {
    const unsigned int m = model.n_species(), s = stride();
    std::vector<double> dq_dY(m), dr_dT(m), dr_dY(m * m);
    double              dq_dT;
    const bool          held = y[0] > settings.temperature_ceiling;
    model.jacobian(std::min(y[0], settings.temperature_ceiling), y + 1, dq_dT, dq_dY.data(), dr_dT.data(), dr_dY.data());
    // Above the ceiling the rates are those at the ceiling times the factor.
    double       dfactor;
    const double factor = settings.rate_factor(y[0], dfactor);
    std::vector<double> r(m);
    const double q = held && dfactor != 0 ? model.rates(settings.temperature_ceiling, y + 1, r.data()) : 0.0;
    J[0] = held ? q * dfactor / c : dq_dT / c;
    for (unsigned int j = 0; j < m; ++j)
      J[1 + j] = factor * dq_dY[j] / c;
    for (unsigned int i = 0; i < m; ++i)
      {
        J[(1 + i) * s] = held ? r[i] * dfactor : dr_dT[i];
        for (unsigned int j = 0; j < m; ++j)
          J[(1 + i) * s + 1 + j] = factor * dr_dY[i * m + j];
      }
  }

  void
  PointReactors::integrate(dealii::Vector<double> &state, const double t0, const double t1, const double c)
  {
    if (state.size() == 0 || !(t1 > t0))
      return;
    const dealii::Vector<double> start = state;
    const unsigned int s = stride();
    const unsigned int n = state.size() / s;
    const unsigned int batch = settings.points_per_batch == 0 ? n : settings.points_per_batch;
    if (settings.method == "backward euler")
      integrate_backward_euler(state, t0, t1, c);
    else if (n <= batch)
      integrate_arkode(state, t0, t1, c);
    else
      {
        dealii::Vector<double> part;
        for (unsigned int first = 0; first < n; first += batch)
          {
            const unsigned int count = std::min(batch, n - first);
            part.reinit(count * s);
            std::copy(state.begin() + first * s, state.begin() + (first + count) * s, part.begin());
            integrate_arkode(part, t0, t1, c);
            std::copy(part.begin(), part.end(), state.begin() + first * s);
          }
      }

    // Physical bounds: mass fractions in [0, 1] (ARKODE may undershoot zero
    // by its tolerance), and, unless a step absorbs heat, an adiabatic point
    // never cools.
    for (unsigned int p = 0; p < state.size() / s; ++p)
      {
        for (unsigned int i = 1; i < s; ++i)
          state[p * s + i] = std::min(std::max(state[p * s + i], 0.0), 1.0);
        const double T = state[p * s];
        if (!std::isfinite(T) || (model.exothermic() && T < start[p * s] * (1 - 1e-10)))
          {
            std::ostringstream message;
            message << "chemistry: non-physical temperature " << T << " K at point " << p << " at t = " << t1
                    << " s (it started the step at " << start[p * s]
                    << " K and reactions only release heat); tighten Chemistry/ARKODE tolerances";
            throw RunError(message.str());
          }
      }
  }

  void
  PointReactors::integrate_arkode(dealii::Vector<double> &state, const double t0, const double t1, const double c)
  {
    using ARKode         = dealii::SUNDIALS::ARKode<dealii::Vector<double>>;
    const unsigned int s = stride();
    const unsigned int n = state.size() / s;
    // Implicit only (the reactions are stiff), adaptive order up to the scene's.
    ARKode           ode(typename ARKode::AdditionalData(t0, t1, (t1 - t0) * 1e-3, t1 - t0, 0.0, settings.maximum_order, 10,
                                                         false, true, false, 3, settings.absolute_tolerance,
                                                         settings.relative_tolerance),
               MPI_COMM_SELF);
    ArkodeStallGuard guard("ARKODE at the material points",
                           "set Chemistry/Ignition temperature, shorten Time/Time step or loosen "
                           "Chemistry/ARKODE tolerances");
    guard.start(nullptr);

    ode.implicit_function = [&](const double t, const dealii::Vector<double> &y, dealii::Vector<double> &f) -> int {
      int status = 0;
      for (unsigned int p = 0; p < n && status == 0; ++p)
        if (!point_rhs(y.begin() + p * s, c, f.begin() + p * s))
          status = 1; // recoverable: ARKODE retries with a smaller step
      return guard.check(status, ode.get_arkode_memory(), t);
    };

    // The Jacobian blocks at the state ARKODE linearizes about; each Newton
    // system (I - gamma J) x = b is then solved block by block.
    std::vector<double> blocks(n * s * s);
    ode.jacobian_times_setup = [&](const double, const dealii::Vector<double> &y, const dealii::Vector<double> &) -> int {
      for (unsigned int p = 0; p < n; ++p)
        point_jacobian(y.begin() + p * s, c, &blocks[p * s * s]);
      return 0;
    };
    ode.jacobian_times_vector = [&](const dealii::Vector<double> &v,
                                    dealii::Vector<double> &      Jv,
                                    const double,
                                    const dealii::Vector<double> &,
                                    const dealii::Vector<double> &) -> int {
      // J is block diagonal: one (1+m) x (1+m) block a point.
      for (unsigned int p = 0; p < n; ++p)
        for (unsigned int i = 0; i < s; ++i)
          Jv[p * s + i] = std::inner_product(&blocks[p * s * s + i * s], &blocks[p * s * s + i * s] + s, v.begin() + p * s, 0.0);
      return 0;
    };
    ode.solve_linearized_system = [&](dealii::SUNDIALS::SundialsOperator<dealii::Vector<double>> &,
                                      dealii::SUNDIALS::SundialsPreconditioner<dealii::Vector<double>> &,
                                      dealii::Vector<double> &      x,
                                      const dealii::Vector<double> &b,
                                      double) -> int {
      double gamma = 0;
      ARKStepGetCurrentGamma(ode.get_arkode_memory(), &gamma);
      if (!solve_newton_blocks(blocks, gamma, b, x))
        {
          double t = 0;
          ARKStepGetCurrentTime(ode.get_arkode_memory(), &t);
          return guard.check(1, ode.get_arkode_memory(), t);
        }
      ++counters.linear_iterations;
      return 0;
    };
    ode.output_step = [](const double, const dealii::Vector<double> &, const unsigned int) {};
    // A runaway burns in ~1e-15 s: steps reach the round-off of t itself.
    // ARKODE copes; its per-step warnings about it would only flood stderr.
    ode.custom_setup = [](void *memory) {
      ARKStepSetMaxHnilWarns(memory, -1);
      ArkodeStallGuard::configure(memory);
    };

    const dealii::Vector<double> start = state;
    try
      {
        ode.solve_ode(state);
      }
    catch (const RunError &)
      {
        throw; // the stall guard's own message
      }
    catch (const std::exception &e)
      {
        unsigned int hottest = 0;
        for (unsigned int p = 0; p < n; ++p)
          if (start[p * s] > start[hottest * s])
            hottest = p;
        std::ostringstream message;
        message << "chemistry: ARKODE could not advance from t = " << t0 << " s to " << t1
                << " s (the hottest point of its batch started the step at T = " << start[hottest * s]
                << " K, explosive fraction " << start[hottest * s + 1] << "): " << deal_ii_message(e)
                << "; loosen Chemistry/ARKODE tolerances or shorten Time/Time step";
        throw RunError(message.str());
      }
    add_counters(ode.get_arkode_memory());
  }

  bool
  PointReactors::solve_newton_blocks(const std::vector<double> &   blocks,
                                     const double                  gamma,
                                     const dealii::Vector<double> &b,
                                     dealii::Vector<double> &      x) const
  {
    // (I - gamma J) x = b, point by point: the points are uncoupled.
    const unsigned int  s = stride();
    std::vector<double> A(s * s), r(s);
    for (unsigned int p = 0; p < b.size() / s; ++p)
      {
        for (unsigned int i = 0; i < s; ++i)
          {
            for (unsigned int j = 0; j < s; ++j)
              A[i * s + j] = (i == j ? 1.0 : 0.0) - gamma * blocks[p * s * s + i * s + j];
            r[i] = b[p * s + i];
          }
        if (!solve_small_dense(s, A.data(), r.data()))
          return false;
        for (unsigned int i = 0; i < s; ++i)
          x[p * s + i] = r[i];
      }
    return true;
  }

  void
  PointReactors::add_counters(void *memory)
  {
    long count = 0, nfe = 0, nfi = 0;
    ARKStepGetNumSteps(memory, &count);
    counters.steps += count;
    ARKStepGetNumRhsEvals(memory, &nfe, &nfi);
    counters.rhs_evaluations += nfe + nfi;
    ARKStepGetNumNonlinSolvIters(memory, &count);
    counters.newton_iterations += count;
    ARKStepGetNumErrTestFails(memory, &count);
    counters.error_test_failures += count;
    ARKStepGetNumNonlinSolvConvFails(memory, &count);
    counters.convergence_failures += count;
  }

  void
  PointReactors::integrate_backward_euler(dealii::Vector<double> &state,
                                          const double            t0,
                                          const double            t1,
                                          const double            c)
  {
    const unsigned int s  = stride();
    const unsigned int n  = state.size() / s;
    const double       dt = (t1 - t0) / settings.fixed_steps;
    std::vector<double> y_old(s), f(s), J(s * s), A(s * s), residual(s);
    for (unsigned int p = 0; p < n; ++p)
      {
        double *y = &state[p * s];
        for (unsigned int step = 0; step < settings.fixed_steps; ++step)
          {
            std::copy(y, y + s, y_old.begin());
            // Newton on y - y_old - dt f(y) = 0, from the old state.
            bool converged = false;
            for (unsigned int it = 0; it < 100 && !converged; ++it)
              {
                ++counters.rhs_evaluations;
                ++counters.newton_iterations;
                if (!point_rhs(y, c, f.data()))
                  break;
                point_jacobian(y, c, J.data());
                for (unsigned int i = 0; i < s; ++i)
                  {
                    residual[i] = -(y[i] - y_old[i] - dt * f[i]);
                    for (unsigned int j = 0; j < s; ++j)
                      A[i * s + j] = (i == j ? 1.0 : 0.0) - dt * J[i * s + j];
                  }
                if (!solve_small_dense(s, A.data(), residual.data()))
                  break;
                ++counters.linear_iterations;
                double change = 0;
                for (unsigned int i = 0; i < s; ++i)
                  {
                    y[i] += residual[i];
                    change = std::max(change, std::abs(residual[i]) / (std::abs(y[i]) + 1e-3));
                  }
                converged = change < 1e-13;
              }
            if (!converged)
              {
                std::ostringstream message;
                message << "chemistry: backward Euler's Newton iteration did not converge at point " << p
                        << " in the step from t = " << t0 + step * dt << " s (T = " << y_old[0]
                        << " K, step " << dt << " s); shorten Time/Time step or use ARKODE";
                throw RunError(message.str());
              }
            ++counters.steps;
          }
      }
    // Steps count per point, not summed over points.
    counters.steps -= static_cast<long>(settings.fixed_steps) * (n > 0 ? n - 1 : 0);
  }
} // namespace ember
