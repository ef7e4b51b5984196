#include <deal.II/sundials/arkode.h>

#include <arkode/arkode_arkstep.h>

#include <ember/base/input_error.h>
#include <ember/base/scene.h>
#include <ember/physics/chemistry/chemistry.h>
#include <ember/physics/registry.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace ember
{
  template <int dim>
  void
  Chemistry<dim>::declare_parameters(dealii::ParameterHandler &prm)
  {
    using namespace dealii::Patterns;
    prm.enter_subsection("Chemistry");
    ReactionModel::declare_parameters(prm);
    prm.declare_entry("Specific heat",
                      "996",
                      Double(),
                      "c (J/(kg K)) of the adiabatic point model (heat disabled); must be positive.");
    prm.declare_entry("Initial temperature", "500", Double(), "Uniform temperature at the start (K).");
    prm.declare_entry("Ignition temperature",
                      "0",
                      Double(),
                      "Stop the run when the temperature exceeds this (K), recording the ignition "
                      "time; 0: never stop.");
    prm.declare_entry("Ignition time tolerance",
                      "0",
                      Double(),
                      "Zero-order model only: fail the run unless the ignition time is within this "
                      "relative error of the exact adiabatic one (exponential integral); 0: no check.");
    prm.declare_entry("Final temperature tolerance",
                      "0",
                      Double(),
                      "Depleting models: fail the run unless the final temperature is within this "
                      "relative error of T0 + dH/c (complete reaction); 0: no check.");
    prm.enter_subsection("ARKODE");
    prm.declare_entry("Relative tolerance", "1e-8", Double(), "ARKODE's relative tolerance.");
    prm.declare_entry("Absolute tolerance", "1e-10", Double(), "ARKODE's absolute tolerance.");
    prm.declare_entry("Maximum order", "5", Integer(2, 5), "Highest order of ARKODE's implicit methods.");
    prm.leave_subsection();
    prm.leave_subsection();
  }

  template <int dim>
  Chemistry<dim>::Chemistry(const SimulationContext<dim> &context)
    : context(context)
    , model(context.scene)
  {
    const Scene &scene = context.scene;
    const auto   enabled = scene.get_list("Physics/Enabled");
    if (std::find(enabled.begin(), enabled.end(), "heat") != enabled.end())
      scene.fail("Physics/Enabled",
                 "chemistry coupled to heat conduction is not available yet; enable chemistry "
                 "alone for the adiabatic, uniform-temperature model");
    specific_heat        = scene.get_positive_double("Chemistry/Specific heat");
    initial_temperature  = scene.get_positive_double("Chemistry/Initial temperature");
    ignition_temperature = scene.get_nonnegative_double("Chemistry/Ignition temperature");
    relative_tolerance   = scene.get_positive_double("Chemistry/ARKODE/Relative tolerance");
    absolute_tolerance   = scene.get_positive_double("Chemistry/ARKODE/Absolute tolerance");
    maximum_order        = scene.get_integer("Chemistry/ARKODE/Maximum order");
    if (ignition_temperature > 0 && ignition_temperature <= initial_temperature)
      scene.fail("Chemistry/Ignition temperature", "must be above Chemistry/Initial temperature");
    if (!model.depletes() && ignition_temperature == 0)
      scene.fail("Chemistry/Ignition temperature",
                 "zero-order kinetics never burn out: set an ignition temperature to stop at");
  }

  template <int dim>
  Chemistry<dim>::~Chemistry() = default;

  template <int dim>
  std::string
  Chemistry<dim>::name() const
  {
    return "chemistry";
  }

  template <int dim>
  std::vector<std::string>
  Chemistry<dim>::provided_fields() const
  {
    return {"reaction progress"};
  }

  template <int dim>
  void
  Chemistry<dim>::setup()
  {
    state.reinit(2);
    context.log << "  chemistry: adiabatic uniform point, " << model.description()
                << ", ARKODE rtol " << relative_tolerance << " atol " << absolute_tolerance << std::endl;
  }

  template <int dim>
  bool
  Chemistry<dim>::is_transient() const
  {
    return true;
  }

  template <int dim>
  void
  Chemistry<dim>::initialize(const double start_time)
  {
    state(0) = initial_temperature;
    state(1) = 1.0;
    time     = start_time;
  }

  template <int dim>
  void
  Chemistry<dim>::integrate(dealii::Vector<double> &y, const double t0, const double t1)
  {
    using ARKode = dealii::SUNDIALS::ARKode<dealii::Vector<double>>;
    typename ARKode::AdditionalData data(t0,
                                         t1,
                                         (t1 - t0) * 1e-3,
                                         t1 - t0,
                                         0.0,
                                         maximum_order,
                                         10,
                                         false,
                                         true,
                                         false,
                                         3,
                                         absolute_tolerance,
                                         relative_tolerance);
    ARKode ode(data, MPI_COMM_SELF);
    // Implicit right-hand side: c dT/dt = q(T, lambda), d lambda/dt = r(T, lambda).
    // Above ten times the ignition temperature the rates are held at their
    // value there: the run stops at ignition, and this only keeps the step
    // that crosses it from chasing a runaway to 1e20 K.
    const double ceiling = ignition_temperature > 0 ? 10 * ignition_temperature :
                                                      std::numeric_limits<double>::max();
    ode.implicit_function = [this, ceiling](const double, const dealii::Vector<double> &u, dealii::Vector<double> &f) -> int {
      if (!(u(0) > 0) || !std::isfinite(u(0)))
        return 1; // recoverable: ARKODE retries with a smaller step
      const double T = std::min(u(0), ceiling);
      f(0) = model.heat_release(T, u(1)) / specific_heat;
      f(1) = model.reactant_rate(T, u(1));
      return std::isfinite(f(0)) && std::isfinite(f(1)) ? 0 : 1;
    };
    ode.jacobian_times_vector = [this, ceiling](const dealii::Vector<double> &v,
                                                dealii::Vector<double> &      Jv,
                                                const double,
                                                const dealii::Vector<double> &u,
                                                const dealii::Vector<double> &) -> int {
      double dq_dT, dq_dl, dr_dT, dr_dl;
      model.derivatives(std::min(u(0), ceiling), u(1), dq_dT, dq_dl, dr_dT, dr_dl);
      if (u(0) > ceiling)
        dq_dT = dr_dT = 0;
      Jv(0) = (dq_dT * v(0) + dq_dl * v(1)) / specific_heat;
      Jv(1) = dr_dT * v(0) + dr_dl * v(1);
      return 0;
    };
    ode.output_step = [](const double, const dealii::Vector<double> &, const unsigned int) {};
    // A runaway burns in ~1e-15 s: steps reach the round-off of t itself.
    // ARKODE copes; its per-step warnings about it would only flood stderr.
    ode.custom_setup = [](void *memory) { ARKStepSetMaxHnilWarns(memory, -1); };
    try
      {
        ode.solve_ode(y);
      }
    catch (const std::exception &e)
      {
        std::ostringstream message;
        message << "chemistry: ARKODE could not advance from t = " << t0 << " s to " << t1
                << " s (T = " << y(0) << " K, lambda = " << y(1)
                << "): " << deal_ii_message(e)
                << "; loosen Chemistry/ARKODE tolerances or shorten Time/Time step";
        throw RunError(message.str());
      }
    void *memory = ode.get_arkode_memory();
    long  n = 0, nfe = 0, nfi = 0;
    ARKStepGetNumSteps(memory, &n);
    statistics.steps += n;
    ARKStepGetNumRhsEvals(memory, &nfe, &nfi);
    statistics.rhs_evaluations += nfe + nfi;
    ARKStepGetNumNonlinSolvIters(memory, &n);
    statistics.newton_iterations += n;
    ARKStepGetNumLinIters(memory, &n);
    statistics.linear_iterations += n;
    ARKStepGetNumErrTestFails(memory, &n);
    statistics.error_test_failures += n;
    ARKStepGetNumNonlinSolvConvFails(memory, &n);
    statistics.convergence_failures += n;

    // Physical bounds: no reactant below zero or above one, no cooling below T0.
    y(1) = std::min(std::max(y(1), 0.0), 1.0);
    if (!std::isfinite(y(0)) || y(0) < initial_temperature * (1 - 1e-12))
      {
        std::ostringstream message;
        message << "chemistry: non-physical temperature " << y(0) << " K at t = " << t1
                << " s (below the initial " << initial_temperature << " K)";
        throw RunError(message.str());
      }
  }

  template <int dim>
  void
  Chemistry<dim>::advance(const double t, const double time_step)
  {
    dealii::TimerOutput::Scope scope(context.timer, "chemistry: ARKODE");
    const dealii::Vector<double> before = state;
    integrate(state, t, t + time_step);
    time = t + time_step;

    if (ignition_temperature > 0 && ignition_time < 0 && state(0) >= ignition_temperature)
      {
        // Locate the crossing: re-integrate the step in tenths, and the tenth
        // that crosses in tenths again, until the crossing is pinned to 1e-6
        // of the step and the state at its end is within 1% of the threshold
        // (a runaway can heat by thousands of kelvin in 1e-15 s).
        double                 t_low = t, t_high = t + time_step;
        dealii::Vector<double> y_low = before, y_high = state;
        for (unsigned int level = 0; level < 40; ++level)
          {
            const double           piece = (t_high - t_low) / 10;
            dealii::Vector<double> y     = y_low;
            for (unsigned int k = 0; k < 10; ++k)
              {
                const dealii::Vector<double> start = y;
                integrate(y, t_low + k * piece, t_low + (k + 1) * piece);
                if (y(0) >= ignition_temperature || k == 9)
                  {
                    y_low  = start;
                    y_high = y;
                    t_high = t_low + (k + 1) * piece;
                    t_low  = t_low + k * piece;
                    break;
                  }
              }
            if (level >= 5 && y_high(0) <= 1.01 * ignition_temperature)
              break;
            if (t_high - t_low <= 1e-15 * std::abs(t_high))
              break;
          }
        ignition_time = 0.5 * (t_low + t_high);
        // The run stops here: keep the state just past the crossing, not the
        // runaway the rest of the step would have produced.
        state = y_high;
        time  = t_high;
        context.log << "  chemistry: ignition (T > " << ignition_temperature << " K) at t = "
                    << ignition_time << " s" << std::endl;
      }
  }

  template <int dim>
  bool
  Chemistry<dim>::wants_to_stop() const
  {
    return ignition_time >= 0;
  }

  template <int dim>
  dealii::types::global_dof_index
  Chemistry<dim>::n_unknowns() const
  {
    return 2;
  }

  template <int dim>
  std::vector<std::pair<std::string, double>>
  Chemistry<dim>::monitored_values(const std::vector<dealii::Point<dim>> &) const
  {
    return {{"T", state(0)}, {"lambda", state(1)}};
  }

  template <int dim>
  void
  Chemistry<dim>::write_results(JsonValue &results) const
  {
    const Scene &scene = context.scene;
    results["temperature"]       = state(0);
    results["reactant_fraction"] = state(1);
    JsonValue arkode             = JsonValue::object();
    arkode["steps"]              = statistics.steps;
    arkode["rhs_evaluations"]    = statistics.rhs_evaluations;
    arkode["newton_iterations"]  = statistics.newton_iterations;
    arkode["linear_iterations"]  = statistics.linear_iterations;
    arkode["error_test_failures"]  = statistics.error_test_failures;
    arkode["convergence_failures"] = statistics.convergence_failures;
    results["arkode"]              = arkode;
    context.log << "  chemistry: ARKODE " << statistics.steps << " steps, " << statistics.rhs_evaluations
                << " RHS evaluations, " << statistics.newton_iterations << " Newton and "
                << statistics.linear_iterations << " linear iterations, " << statistics.error_test_failures
                << " error-test and " << statistics.convergence_failures << " convergence failures" << std::endl;

    if (ignition_temperature > 0)
      {
        results["ignition_time"]     = ignition_time >= 0 ? JsonValue(ignition_time) : JsonValue();
        results["ignition_location"] = "uniform";
      }

    // Against the exact adiabatic ignition time of the zero-order model.
    const double tolerance = scene.get_nonnegative_double("Chemistry/Ignition time tolerance");
    if (!model.depletes() && ignition_time >= 0)
      {
        const double exact = model.adiabatic_time(specific_heat, initial_temperature, ignition_temperature);
        const double error = std::abs(ignition_time - exact) / exact;
        results["exact_ignition_time"]          = exact;
        results["ignition_time_relative_error"] = error;
        char line[160];
        std::snprintf(line, sizeof(line), "  chemistry: exact ignition time %.10g s, relative error %.0e", exact, error);
        context.log << line << std::endl;
        if (tolerance > 0 && !(error <= tolerance))
          throw RunError("chemistry: the ignition time's relative error " + std::to_string(error) +
                         " exceeds Chemistry/Ignition time tolerance " + std::to_string(tolerance));
        if (tolerance > 0)
          context.log << "  chemistry: ignition time within " << tolerance << " of the exact one" << std::endl;
      }

    const double final_tolerance = scene.get_nonnegative_double("Chemistry/Final temperature tolerance");
    if (model.depletes())
      {
        const double adiabatic = initial_temperature + model.heat_of_reaction() / specific_heat;
        const double error     = std::abs(state(0) - adiabatic) / adiabatic;
        results["adiabatic_temperature"]                 = adiabatic;
        results["final_temperature_relative_difference"] = error;
        if (final_tolerance > 0)
          {
            if (!(error <= final_tolerance))
              throw RunError("chemistry: the final temperature " + std::to_string(state(0)) +
                             " K is not within " + std::to_string(final_tolerance) + " of T0 + dH/c = " +
                             std::to_string(adiabatic) + " K");
            context.log << "  chemistry: final temperature within " << final_tolerance
                        << " of T0 + dH/c = " << adiabatic << " K" << std::endl;
          }
      }
  }

  template class Chemistry<2>;
  template class Chemistry<3>;

  EMBER_REGISTER_PHYSICS(Chemistry,
                         "chemistry",
                         "Arrhenius decomposition integrated by SUNDIALS ARKODE; so far the adiabatic, "
                         "uniform-temperature point model (heat disabled), with ignition detection.")
} // namespace ember
