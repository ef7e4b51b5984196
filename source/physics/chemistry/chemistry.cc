#include <ember/base/function_expression.h>
#include <ember/base/input_error.h>
#include <ember/base/patterns.h>
#include <ember/base/scene.h>
#include <ember/discretization/discretization.h>
#include <ember/fields/field_store.h>
#include <ember/fields/thermal_field.h>
#include <ember/geometry/domain.h>
#include <ember/materials/material_description.h>
#include <ember/physics/chemistry/chemistry.h>
#include <ember/physics/registry.h>
#include <ember/io/state_archive.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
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
    prm.declare_entry("Initial temperature",
                      "500",
                      Anything(),
                      "Temperature T(x) at the start (K) without heat: a constant gives one uniform "
                      "point and no mesh work, an expression of x gives an adiabatic reactor at every "
                      "quadrature point. With heat, Heat/Initial temperature holds.");
    prm.declare_entry("Integrator",
                      "arkode",
                      Selection("arkode|backward euler"),
                      "Integrator of the point chemistry: ARKODE (adaptive, implicit, up to fifth "
                      "order) or fixed-step backward Euler with Newton (the baseline it is "
                      "compared with).");
    prm.declare_entry("Backward Euler steps", "1", Integer(1), "Backward Euler: fixed steps per time step.");
    prm.declare_entry("Ignition temperature",
                      "0",
                      Double(0),
                      "Stop the run when the temperature at some point exceeds this (K), recording "
                      "the ignition time and place; 0: no temperature criterion.");
    prm.declare_entry("Ignition heating rate",
                      "0",
                      Double(0),
                      "Stop the run when the chemical heating rate q/c at some point exceeds this "
                      "(K/s); 0: no heating-rate criterion.");
    prm.declare_entry("Ignition time tolerance",
                      "0",
                      Double(0),
                      "Uniform zero-order model: fail the run unless the ignition time is within "
                      "this relative error of the exact adiabatic one (exponential integral); 0: no check.");
    prm.declare_entry("Final temperature tolerance",
                      "0",
                      Double(0),
                      "Uniform depleting models: fail the run unless the final temperature is within "
                      "this relative error of T0 + (heat of complete reaction)/c; 0: no check.");
    prm.enter_subsection("ARKODE");
    prm.declare_entry("Relative tolerance", "1e-8", Patterns::Positive(), "ARKODE's relative tolerance.");
    prm.declare_entry("Absolute tolerance", "1e-10", Patterns::Positive(), "ARKODE's absolute tolerance.");
    prm.declare_entry("Maximum order", "5", Integer(2, 5), "Highest order of ARKODE's implicit methods.");
    prm.declare_entry("Points per batch",
                      "64",
                      Integer(0),
                      "Material points ARKODE integrates together with one adaptive step (0: all of "
                      "them). A batch steps as finely as its hottest point needs.");
    prm.leave_subsection();
    prm.enter_subsection("Criticality");
    prm.declare_entry("Search",
                      "none",
                      Selection("none|steady|transient"),
                      "Find the Frank-Kamenetskii critical point: steady bisects delta between "
                      "Lower and Upper on the existence of a steady solution (Newton from the last "
                      "solution found); transient bisects the bath temperature between Lower and "
                      "Upper (K) on whether a transient run through End time ignites.");
    prm.declare_entry("Geometry",
                      "slab",
                      Selection("slab|cylinder|sphere"),
                      "Shape of the body, for the reference delta_c (slab 0.878458, cylinder 2, "
                      "sphere 3.321992) and results.geometry.");
    prm.declare_entry("Size", "1", Patterns::Positive(), "r: half-width of a slab, radius of a cylinder or sphere (m).");
    prm.declare_entry("Lower", "0", Double(0), "Lower end of the bracket: delta (steady search) or bath temperature in K (transient).");
    prm.declare_entry("Upper", "0", Double(0), "Upper end of the bracket: delta (steady search) or bath temperature in K (transient).");
    prm.declare_entry("Relative tolerance",
                      "1e-4",
                      Patterns::Positive(),
                      "Bisection stops when the bracket is this narrow, relative to its middle.");
    prm.declare_entry("Expected accuracy",
                      "0",
                      Double(0),
                      "Fail the run unless delta_c is within this "
                      "relative error of the reference; 0: no check.");
    prm.leave_subsection();
    prm.leave_subsection();
  }

  template <int dim>
  std::vector<std::string>
  Chemistry<dim>::provided_fields()
  {
    return {fields::reaction_heat, fields::reactor_states, fields::reaction_model, fields::ignition};
  }

  template <int dim>
  std::vector<FieldRequirement>
  Chemistry<dim>::required_fields(const std::set<std::string> &fields_of_others)
  {
    // Alone, every point heats itself adiabatically. Heat that another
    // physics dissipates can reach the reacting points only through a
    // conducted temperature field: the points cannot see it otherwise.
    if (fields_of_others.count(fields::dissipated_heat) > 0 && fields_of_others.count(fields::temperature) == 0)
      return {{fields::temperature, "the heat another physics dissipates reaches the reacting points only through it"}};
    return {};
  }

  template <int dim>
  Chemistry<dim>::Chemistry(const SimulationContext<dim> &context)
    : context(context)
    , model(context.scene)
    , with_temperature_field(context.others_provide(fields::temperature))
  {
    const Scene &scene    = context.scene;
    specific_heat         = context.material.specific_heat("chemistry (c dT/dt = q at the reacting points)");
    if (with_temperature_field)
      rho_c = context.material.volumetric_heat_capacity("chemistry's reaction heat given to the temperature field");
    ignition_temperature  = scene.get_nonnegative_double("Chemistry/Ignition temperature");
    ignition_heating_rate = scene.get_nonnegative_double("Chemistry/Ignition heating rate");
    settings              = PointReactors::settings_of_scene(scene);
    const std::string T0  = scene.get("Chemistry/Initial temperature");
    // The run stops at ignition. A uniform point pins the crossing by
    // re-integration, with the rates held above 10 T_ign; a field run lets
    // reactions die off above 2 T_ign so its last step stays bounded.
    if (ignition_temperature > 0)
      {
        const bool field              = with_temperature_field || expression_uses(T0, "xyz");
        settings.temperature_ceiling  = (field ? 2 : 10) * ignition_temperature;
        settings.quench_above_ceiling = field;
      }
    reactors = std::make_unique<PointReactors>(model, settings);
    if (!with_temperature_field)
      {
        uniform = !expression_uses(T0, "xyz");
        if (!model.depletes() && ignition_temperature == 0 && ignition_heating_rate == 0)
          scene.fail("Chemistry/Ignition temperature",
                     "zero-order kinetics never burn out: set an ignition temperature or heating "
                     "rate to stop at");
        if (scene.get("Chemistry/Criticality/Search") == "steady")
          scene.fail("Chemistry/Criticality/Search", "a steady search needs heat (Heat/Time integration = steady)");
      }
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
  bool
  Chemistry<dim>::needs_basis() const
  {
    return !uniform;
  }

  template <int dim>
  void
  Chemistry<dim>::setup()
  {
    std::ostringstream line;
    line << "  chemistry: " << model.description() << "; integrator ";
    if (settings.method == "arkode")
      line << "ARKODE, rtol " << settings.relative_tolerance << " atol " << settings.absolute_tolerance;
    else
      line << "backward Euler, " << settings.fixed_steps << " steps a time step";
    if (uniform)
      {
        state.reinit(1, model.n_species());
        positions.assign(1, dealii::Point<dim>());
        weights.assign(1, 1.0);
        context.log << line.str() << "; adiabatic uniform point, no mesh solve" << std::endl;
        return;
      }
    // A reactor at each quadrature point of the scene's basis.
    dealii::TimerOutput::Scope scope(context.timer, "chemistry: setup");
    const auto &               tria = context.domain.triangulation();
    const unsigned int         n_q  = context.discretization.basis().cell_quadrature().size();
    state.reinit(tria, n_q, model.n_species());
    if (with_temperature_field)
      reaction_heat.reinit(tria, n_q, 1);
    ShapeData<dim> scratch;
    for (const auto &cell : tria.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          const ShapeData<dim> &data = context.discretization.shapes().cell_values(cell, scratch);
          for (unsigned int q = 0; q < data.n_points(); ++q)
            {
              positions.push_back(data.points[q]);
              weights.push_back(data.JxW[q]);
            }
        }
    const unsigned long n_points = dealii::Utilities::MPI::sum(state.n_points(), context.domain.communicator());
    if (with_temperature_field)
      context.log << line.str() << "; reactors at the " << n_points
                  << " quadrature points, their temperature from heat's field" << std::endl;
    else
      context.log << line.str() << "; adiabatic reactors at " << n_points << " quadrature points" << std::endl;
  }

  template <int dim>
  void
  Chemistry<dim>::publish()
  {
    context.fields.publish(fields::reactor_states, state, name());
    context.fields.template publish<const ReactionModel>(fields::reaction_model, model, name());
    context.fields.publish(fields::ignition, ignition, name());
    if (with_temperature_field)
      context.fields.publish(fields::reaction_heat, reaction_heat, name());
  }

  template <int dim>
  void
  Chemistry<dim>::connect()
  {
    if (with_temperature_field)
      temperature = &context.fields.template get<ThermalField<dim>>(fields::temperature, name());
  }

  template <int dim>
  bool
  Chemistry<dim>::is_transient() const
  {
    return temperature == nullptr || temperature->evolves_in_time();
  }

  template <int dim>
  StepKind
  Chemistry<dim>::step_kind() const
  {
    return StepKind::local_reactions;
  }

  template <int dim>
  std::string
  Chemistry<dim>::describe_step() const
  {
    const std::string how = settings.method == "arkode" ? "ARKODE" : "backward Euler";
    if (uniform)
      return how + " at the uniform adiabatic point";
    return how + " at every point, each adiabatic over the step";
  }

  template <int dim>
  void
  Chemistry<dim>::initialize(const double start_time)
  {
    ignition = IgnitionRecord();
    for (unsigned int p = 0; p < state.n_points(); ++p)
      {
        state.mass_fraction(p, 0) = 1; // all explosive
        for (unsigned int s = 1; s < state.n_species(); ++s)
          state.mass_fraction(p, s) = 0;
      }
    if (temperature != nullptr)
      read_temperature();
    else
      {
        const auto T0 = parse_function<dim>(context.scene, "Chemistry/Initial temperature");
        T0->set_time(start_time);
        int not_positive = 0, above_ignition = 0;
        for (unsigned int p = 0; p < state.n_points(); ++p)
          {
            state.temperature(p) = T0->value(positions[p]);
            not_positive |= !(state.temperature(p) > 0);
            above_ignition |= ignition_temperature > 0 && state.temperature(p) >= ignition_temperature;
          }
        // Every rank refuses together, before the collective calls that follow.
        const MPI_Comm comm = context.domain.communicator();
        if (dealii::Utilities::MPI::max(not_positive, comm) > 0)
          context.scene.fail("Chemistry/Initial temperature", "must be positive (K)");
        if (dealii::Utilities::MPI::max(above_ignition, comm) > 0)
          context.scene.fail("Chemistry/Ignition temperature", "must be above the initial temperature");
        initial_uniform_temperature = state.temperature(0);
      }
    dealii::Point<dim> where;
    previous_peak = peak(where);
  }

  template <int dim>
  void
  Chemistry<dim>::save_state(StateArchive &archive) const
  {
    archive.put_values(name() + "/points", state.vector());
    archive.put_values(name() + "/reaction heat", reaction_heat.data);
    archive.put_values(name() + "/ignition",
                       std::vector<double>{ignition.time, ignition.crossing_found, previous_peak});
    archive.put_values(name() + "/ignition location", ignition.location);
    archive.put_count(name() + "/integrated", integrated);
    archive.put_values(name() + "/counters", reactors->statistics().to_values());
  }

  template <int dim>
  void
  Chemistry<dim>::load_state(const StateArchive &archive)
  {
    archive.get_values(name() + "/points", state.vector());
    archive.get_values(name() + "/reaction heat", reaction_heat.data);
    std::vector<double> marks(3);
    archive.get_values(name() + "/ignition", marks);
    ignition.time           = marks[0];
    ignition.crossing_found = marks[1];
    previous_peak           = marks[2];
    ignition.location       = archive.get_any_values(name() + "/ignition location");
    integrated              = archive.get_count(name() + "/integrated") != 0;
    reactors->continue_counting_from(
      PointReactors::Statistics::from_values(archive.get_any_values(name() + "/counters")));
  }

  template <int dim>
  void
  Chemistry<dim>::read_temperature()
  {
    // The points are the field's quadrature points: T is component 0 of their state.
    temperature->values_at_points(state.points(), 0);
  }

  template <int dim>
  void
  Chemistry<dim>::publish_reaction_heat(const std::vector<double> &before)
  {
    for (unsigned int p = 0; p < state.n_points(); ++p)
      reaction_heat.point(p)[0] = rho_c * (state.temperature(p) - before[p]);
  }

  template <int dim>
  double
  Chemistry<dim>::peak(dealii::Point<dim> &where) const
  {
    // The ignition measure: temperature, or the chemical heating rate.
    const bool          by_rate = ignition_heating_rate > 0 && ignition_temperature == 0;
    std::vector<double> rates(state.n_species()), value(state.n_points());
    double              best = -std::numeric_limits<double>::max();
    for (unsigned int p = 0; p < state.n_points(); ++p)
      {
        const double T = state.temperature(p);
        value[p]       = by_rate ? model.rates(T, state.mass_fractions(p), rates.data()) / specific_heat : T;
        best = std::max(best, value[p]);
      }
    const MPI_Comm comm   = context.domain.communicator();
    const double   global = dealii::Utilities::MPI::max(best, comm);
    // Symmetric bodies peak at several points whose values differ by round-off
    // only. Of those within 1e-9 of the peak, the place named is the smallest
    // in lexicographic order, so it does not depend on round-off or ranks.
    std::vector<unsigned int> candidates;
    for (unsigned int p = 0; p < state.n_points(); ++p)
      if (value[p] >= global - 1e-9 * std::abs(global))
        candidates.push_back(p);
    for (unsigned int d = 0; d < dim; ++d)
      {
        double smallest = std::numeric_limits<double>::max();
        for (const unsigned int p : candidates)
          smallest = std::min(smallest, positions[p][d]);
        where[d] = dealii::Utilities::MPI::min(smallest, comm);
        std::vector<unsigned int> kept;
        for (const unsigned int p : candidates)
          if (positions[p][d] == where[d])
            kept.push_back(p);
        candidates.swap(kept);
      }
    return global;
  }

  template <int dim>
  void
  Chemistry<dim>::advance(const double t, const double dt)
  {
    dealii::TimerOutput::Scope scope(context.timer, "chemistry: point integration");
    integrated = true;
    if (temperature != nullptr)
      {
        // Adiabatic over the step from the field's temperature; the heat it
        // releases is for a coupling to give back to the field.
        read_temperature();
        std::vector<double> before(state.n_points());
        for (unsigned int p = 0; p < state.n_points(); ++p)
          before[p] = state.temperature(p);
        reactors->integrate(state.vector(), t, t + dt, specific_heat);
        publish_reaction_heat(before);
        return;
      }
    const dealii::Vector<double> before = state.vector();
    reactors->integrate(state.vector(), t, t + dt, specific_heat);
    if (uniform && ignition_temperature > 0 && state.temperature(0) >= ignition_temperature)
      locate_uniform_ignition(before, t, dt);
  }

  template <int dim>
  void
  Chemistry<dim>::end_step(const double t_old, const double t_new)
  {
    if (temperature != nullptr)
      read_temperature();
    if (ignition.crossing_found >= 0 && !ignition.happened())
      {
        // An integrator stopped just before the crossing: the state's peak is the place.
        dealii::Point<dim> where;
        peak(where);
        record_ignition(ignition.crossing_found, where);
        return;
      }
    check_ignition(t_old, t_new);
  }

  template <int dim>
  void
  Chemistry<dim>::check_ignition(const double t_old, const double t_new)
  {
    if (ignition.happened() || (ignition_temperature == 0 && ignition_heating_rate == 0))
      return;
    dealii::Point<dim> where;
    const double       threshold = ignition_temperature > 0 ? ignition_temperature : ignition_heating_rate;
    const double       now       = peak(where);
    if (now >= threshold)
      {
        // Within the step, where the peak crossed the threshold (linear in time).
        const double fraction = now > previous_peak ? (threshold - previous_peak) / (now - previous_peak) : 1.0;
        record_ignition(t_old + std::min(std::max(fraction, 0.0), 1.0) * (t_new - t_old), where);
      }
    previous_peak = now;
  }

  template <int dim>
  void
  Chemistry<dim>::record_ignition(const double t, const dealii::Point<dim> &where)
  {
    ignition.time = t;
    ignition.location.assign(where.begin_raw(), where.end_raw());
    std::ostringstream s;
    s << "  chemistry: ignition (";
    if (ignition_temperature > 0)
      s << "T > " << ignition_temperature << " K";
    else
      s << "dT/dt > " << ignition_heating_rate << " K/s";
    s << ") at t = " << t << " s at (" << where << ")";
    context.log << s.str() << std::endl;
  }

  template <int dim>
  void
  Chemistry<dim>::locate_uniform_ignition(const dealii::Vector<double> &before, const double t, const double dt)
  {
    // Re-integrate the step in tenths, and the tenth that crosses in tenths
    // again, until the crossing is pinned to the integrator's relative
    // tolerance of the time (so the precision follows the tolerance, not the
    // scene's step) and the state at its end is within 1% of the threshold (a
    // runaway can heat by thousands of kelvin in 1e-15 s).
    double                 t_low = t, t_high = t + dt;
    dealii::Vector<double> y_low = before, y_high = state.vector();
    for (unsigned int level = 0; level < 40; ++level)
      {
        const double           piece = (t_high - t_low) / 10;
        dealii::Vector<double> y     = y_low;
        for (unsigned int k = 0; k < 10; ++k)
          {
            const dealii::Vector<double> start = y;
            reactors->integrate(y, t_low + k * piece, t_low + (k + 1) * piece, specific_heat);
            if (y[0] >= ignition_temperature || k == 9)
              {
                y_low  = start;
                y_high = y;
                t_high = t_low + (k + 1) * piece;
                t_low  = t_low + k * piece;
                break;
              }
          }
        if (t_high - t_low <= settings.relative_tolerance * std::abs(t_high) &&
            y_high[0] <= 1.01 * ignition_temperature)
          break;
        if (t_high - t_low <= 1e-15 * std::abs(t_high))
          break;
      }
    ignition.time = 0.5 * (t_low + t_high);
    // The run stops here: keep the state just past the crossing, not the
    // runaway the rest of the step would have produced.
    state.vector() = y_high;
    context.log << "  chemistry: ignition (T > " << ignition_temperature << " K) at t = " << ignition.time << " s"
                << std::endl;
  }

  template <int dim>
  bool
  Chemistry<dim>::wants_to_stop() const
  {
    return ignition.happened();
  }

  template <int dim>
  dealii::types::global_dof_index
  Chemistry<dim>::n_unknowns() const
  {
    return dealii::Utilities::MPI::sum(state.vector().size(), context.domain.communicator());
  }

  template <int dim>
  std::vector<MonitoredValue>
  Chemistry<dim>::monitored_values(const Probes<dim> *) const
  {
    std::vector<MonitoredValue> values;
    if (uniform)
      {
        values.emplace_back("T", state.temperature(0), "K");
        values.emplace_back("lambda", state.mass_fraction(0, 0), "1");
        if (state.n_species() > 1)
          for (unsigned int s = 1; s < state.n_species(); ++s)
            values.emplace_back("Y(" + model.species_names()[s] + ")", state.mass_fraction(0, s), "1");
        add_integrator_steps(values);
        return values;
      }
    const MPI_Comm comm       = context.domain.communicator();
    double         lambda_min = std::numeric_limits<double>::max(), integral = 0, volume = 0;
    double         T_max      = -lambda_min;
    for (unsigned int p = 0; p < state.n_points(); ++p)
      {
        lambda_min = std::min(lambda_min, state.mass_fraction(p, 0));
        T_max      = std::max(T_max, state.temperature(p));
        integral += state.mass_fraction(p, 0) * weights[p];
        volume += weights[p];
      }
    if (temperature == nullptr)
      values.emplace_back("T_max", dealii::Utilities::MPI::max(T_max, comm), "K");
    values.emplace_back("lambda_min", dealii::Utilities::MPI::min(lambda_min, comm), "1");
    values.emplace_back("lambda_mean",
                        dealii::Utilities::MPI::sum(integral, comm) / dealii::Utilities::MPI::sum(volume, comm), "1");
    add_integrator_steps(values);
    return values;
  }

  template <int dim>
  void
  Chemistry<dim>::add_integrator_steps(std::vector<MonitoredValue> &values) const
  {
    // Steps of ARKODE (or backward Euler) summed over the points' batches and
    // the ranks; always a column, 0 while a monolithic coupling integrates the points.
    values.emplace_back("chemistry_integrator_steps",
                        double(reactors->statistics().sum(context.domain.communicator()).steps), "1",
                        MonitoredValue::Kind::counter);
  }

  template <int dim>
  void
  Chemistry<dim>::write_results(JsonValue &results) const
  {
    const MPI_Comm comm = context.domain.communicator();
    if (uniform)
      {
        results["temperature"]       = state.temperature(0);
        results["reactant_fraction"] = state.mass_fraction(0, 0);
      }
    if (integrated)
      {
        const PointReactors::Statistics total = reactors->statistics().sum(comm);
        results["arkode"]                     = total.to_json();
        context.log << "  chemistry: " << (settings.method == "arkode" ? "ARKODE " : "backward Euler ")
                    << total.to_string() << std::endl;
      }
    if (temperature != nullptr && is_transient())
      {
        double T_max = -std::numeric_limits<double>::max();
        for (unsigned int p = 0; p < state.n_points(); ++p)
          T_max = std::max(T_max, state.temperature(p));
        results["peak_point_temperature"] = dealii::Utilities::MPI::max(T_max, comm);
      }
    if (ignition_temperature > 0 || ignition_heating_rate > 0)
      {
        results["ignition_time"] = ignition.happened() ? JsonValue(ignition.time) : JsonValue();
        if (uniform)
          results["ignition_location"] = "uniform";
        else if (ignition.happened())
          results["ignition_location"] = ignition.location;
        else
          results["ignition_location"] = JsonValue();
      }
    if (uniform)
      write_adiabatic_checks(results);
  }

  template <int dim>
  void
  Chemistry<dim>::write_adiabatic_checks(JsonValue &results) const
  {
    const Scene &scene = context.scene;
    // Against the exact adiabatic ignition time of the zero-order model.
    const double tolerance = scene.get_nonnegative_double("Chemistry/Ignition time tolerance");
    if (model.is_zero_order() && ignition.happened() && ignition_temperature > 0 &&
        scene.get_double("Chemistry/Frank-Kamenetskii reference temperature") == 0)
      {
        const double exact = model.adiabatic_time(specific_heat, initial_uniform_temperature, ignition_temperature);
        const double error = std::abs(ignition.time - exact) / exact;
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
        const double adiabatic = initial_uniform_temperature + model.complete_heat_release() / specific_heat;
        const double error     = std::abs(state.temperature(0) - adiabatic) / adiabatic;
        results["adiabatic_temperature"]                 = adiabatic;
        results["final_temperature_relative_difference"] = error;
        if (final_tolerance > 0)
          {
            if (!(error <= final_tolerance))
              throw RunError("chemistry: the final temperature " + std::to_string(state.temperature(0)) +
                             " K is not within " + std::to_string(final_tolerance) +
                             " of T0 + (heat of complete reaction)/c = " + std::to_string(adiabatic) + " K");
            context.log << "  chemistry: final temperature within " << final_tolerance
                        << " of T0 + (heat of complete reaction)/c = " << adiabatic << " K" << std::endl;
          }
      }
  }

  template class Chemistry<2>;
  template class Chemistry<3>;

  EMBER_REGISTER_PHYSICS(Chemistry,
                         "chemistry",
                         "Arrhenius decomposition (zero-order, one-step, multi-step) at material points, "
                         "integrated by SUNDIALS ARKODE; adiabatic alone, coupled to heat by Strang "
                         "splitting or monolithically; ignition detection; Frank-Kamenetskii criticality.")
} // namespace ember
