#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q1.h>

#include <ember/base/function_expression.h>
#include <ember/base/input_error.h>
#include <ember/base/scene.h>
#include <ember/geometry/domain.h>
#include <ember/physics/chemistry/chemistry.h>
#include <ember/physics/chemistry/frank_kamenetskii.h>
#include <ember/physics/chemistry/monolithic_thermal_chemistry.h>
#include <ember/physics/chemistry/transient_criticality_search.h>
#include <ember/physics/heat/heat_conduction.h>
#include <ember/physics/mechanics/mechanics.h>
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
                      "c (J/(kg K)) of the adiabatic point model (heat disabled; with heat, heat's "
                      "specific heat is used); must be positive.");
    prm.declare_entry("Initial temperature",
                      "500",
                      Anything(),
                      "Temperature T(x) at the start (K), heat disabled: a constant gives one "
                      "uniform point and no mesh work, an expression of x gives an adiabatic "
                      "reactor at every quadrature point. With heat, Heat/Initial temperature holds.");
    prm.declare_entry("Coupling",
                      "monolithic",
                      Selection("monolithic|strang"),
                      "With transient heat: monolithic integrates the temperature field and the "
                      "reaction progress as one implicit ARKODE system (Newton with a PETSc solve "
                      "of the condensed Jacobian); strang splits each step into conduction dt/2, "
                      "chemistry dt at every point, conduction dt/2.");
    prm.declare_entry("Integrator",
                      "arkode",
                      Selection("arkode|backward euler"),
                      "Integrator of the point chemistry: ARKODE (adaptive, implicit, up to fifth "
                      "order) or fixed-step backward Euler with Newton (the baseline it is "
                      "compared with).");
    prm.declare_entry("Backward Euler steps",
                      "1",
                      Integer(1),
                      "Backward Euler: fixed steps per time step.");
    prm.declare_entry("Ignition temperature",
                      "0",
                      Double(),
                      "Stop the run when the temperature at some point exceeds this (K), recording "
                      "the ignition time and place; 0: no temperature criterion.");
    prm.declare_entry("Ignition heating rate",
                      "0",
                      Double(),
                      "Stop the run when the chemical heating rate q/c at some point exceeds this "
                      "(K/s); 0: no heating-rate criterion.");
    prm.declare_entry("Ignition time tolerance",
                      "0",
                      Double(),
                      "Uniform zero-order model: fail the run unless the ignition time is within "
                      "this relative error of the exact adiabatic one (exponential integral); 0: no check.");
    prm.declare_entry("Final temperature tolerance",
                      "0",
                      Double(),
                      "Uniform depleting models: fail the run unless the final temperature is within "
                      "this relative error of T0 + (heat of complete reaction)/c; 0: no check.");
    prm.enter_subsection("ARKODE");
    prm.declare_entry("Relative tolerance", "1e-8", Double(), "ARKODE's relative tolerance.");
    prm.declare_entry("Absolute tolerance", "1e-10", Double(), "ARKODE's absolute tolerance.");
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
    prm.declare_entry("Size", "1", Double(), "r: half-width of a slab, radius of a cylinder or sphere (m).");
    prm.declare_entry("Lower", "0", Double(), "Lower end of the bracket: delta (steady search) or bath temperature in K (transient).");
    prm.declare_entry("Upper", "0", Double(), "Upper end of the bracket: delta (steady search) or bath temperature in K (transient).");
    prm.declare_entry("Relative tolerance", "1e-4", Double(), "Bisection stops when the bracket is this narrow, relative to its middle.");
    prm.declare_entry("Expected accuracy",
                      "0",
                      Double(),
                      "Fail the run unless delta_c is within this "
                      "relative error of the reference; 0: no check.");
    prm.leave_subsection();
    prm.leave_subsection();
  }

  template <int dim>
  Chemistry<dim>::Chemistry(const SimulationContext<dim> &context)
    : context(context)
    , model(context.scene)
  {
    const Scene &scene    = context.scene;
    coupling              = scene.get("Chemistry/Coupling");
    specific_heat         = scene.get_positive_double("Chemistry/Specific heat");
    ignition_temperature  = scene.get_nonnegative_double("Chemistry/Ignition temperature");
    ignition_heating_rate = scene.get_nonnegative_double("Chemistry/Ignition heating rate");
    settings.method             = scene.get("Chemistry/Integrator");
    settings.fixed_steps        = scene.get_integer("Chemistry/Backward Euler steps");
    settings.relative_tolerance = scene.get_positive_double("Chemistry/ARKODE/Relative tolerance");
    settings.absolute_tolerance = scene.get_positive_double("Chemistry/ARKODE/Absolute tolerance");
    settings.maximum_order      = scene.get_integer("Chemistry/ARKODE/Maximum order");
    settings.points_per_batch   = scene.get_integer("Chemistry/ARKODE/Points per batch");
    const auto enabled = scene.get_list("Physics/Enabled");
    with_heat          = std::find(enabled.begin(), enabled.end(), "heat") != enabled.end();
    const bool with_mechanics = std::find(enabled.begin(), enabled.end(), "mechanics") != enabled.end();
    // Without heat, chemistry's adiabatic reactors are points of their own,
    // which never see the temperature mechanics' plastic work raises at its
    // points: the run would ignore the coupling the scene asks for.
    if (with_mechanics && !with_heat)
      scene.fail("Physics/Enabled",
                 "chemistry with mechanics needs heat: plastic heat reaches the reacting points "
                 "through heat's temperature field (enable mechanics, heat, chemistry)");
    if (with_mechanics && with_heat && scene.get("Heat/Time integration") == "steady")
      scene.fail("Heat/Time integration", "mechanics with heat and chemistry needs transient heat");
    // The run stops at ignition. A uniform point pins the crossing by
    // re-integration, with the rates held above 10 T_ign; a field run lets
    // reactions die off above 2 T_ign so its last step stays bounded.
    if (ignition_temperature > 0)
      {
        const bool field = with_heat || expression_uses(scene.get("Chemistry/Initial temperature"), "xyz");
        settings.temperature_ceiling  = (field ? 2 : 10) * ignition_temperature;
        settings.quench_above_ceiling = field;
      }
    reactors = std::make_unique<PointReactors>(model, settings);
    const std::string search = scene.get("Chemistry/Criticality/Search");
    if (!with_heat)
      {
        const std::string T0 = scene.get("Chemistry/Initial temperature");
        uniform              = !expression_uses(T0, "xyz");
        if (!model.depletes() && ignition_temperature == 0 && ignition_heating_rate == 0)
          scene.fail("Chemistry/Ignition temperature",
                     "zero-order kinetics never burn out: set an ignition temperature or heating "
                     "rate to stop at");
        if (search == "steady")
          scene.fail("Chemistry/Criticality/Search", "a steady search needs heat (Heat/Time integration = steady)");
      }
    else if (scene.get("Heat/Time integration") == "steady")
      {
        if (model.depletes())
          scene.fail("Chemistry/Model",
                     "a steady thermal-chemical solve needs zero-order kinetics (Frank-Kamenetskii); "
                     "depleting reactions have no steady state but the burnt one");
      }
    else if (search == "steady")
      scene.fail("Chemistry/Criticality/Search", "a steady search needs Heat/Time integration = steady");
    // The transient search is a study over whole runs (transient_criticality_search.cc);
    // its trials build this physics with Search = none.
    if (search == "steady")
      check_criticality_bracket(scene, model);
    if (search == "steady" && !(scene.get_double("Chemistry/Frank-Kamenetskii reference temperature") > 0))
      scene.fail("Chemistry/Frank-Kamenetskii reference temperature",
                 "a steady search needs the ambient temperature here: delta_c is defined for the "
                 "exponential approximation");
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
    const unsigned int stride = reactors->stride();
    std::ostringstream line;
    line << "  chemistry: " << model.description() << "; integrator ";
    if (settings.method == "arkode")
      line << "ARKODE, rtol " << settings.relative_tolerance << " atol " << settings.absolute_tolerance;
    else
      line << "backward Euler, " << settings.fixed_steps << " steps a time step";
    if (with_heat)
      {
        context.log << line.str() << std::endl; // the state follows heat's basis, in connect()
        return;
      }
    if (uniform)
      {
        state.reinit(1, stride);
        positions.assign(1, dealii::Point<dim>());
        weights.assign(1, 1.0);
        context.log << line.str() << "; adiabatic uniform point, no mesh solve" << std::endl;
        return;
      }
    // An adiabatic reactor at each Gauss point of the mesh.
    dealii::TimerOutput::Scope scope(context.timer, "chemistry: setup");
    const dealii::QGauss<dim>  quadrature(2);
    const dealii::FE_Q<dim>    fe(1);
    dealii::FEValues<dim>      fe_values(dealii::StaticMappingQ1<dim>::mapping,
                                    fe,
                                    quadrature,
                                    dealii::update_quadrature_points | dealii::update_JxW_values);
    state.reinit(context.domain.triangulation(), quadrature.size(), stride);
    for (const auto &cell : context.domain.triangulation().active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fe_values.reinit(cell);
          for (unsigned int q = 0; q < quadrature.size(); ++q)
            {
              positions.push_back(fe_values.quadrature_point(q));
              weights.push_back(fe_values.JxW(q) *
                                context.domain.measure_weight(fe_values.quadrature_point(q)));
            }
        }
    context.log << line.str() << "; adiabatic reactors at "
                << dealii::Utilities::MPI::sum(state.n_points(), context.domain.communicator())
                << " quadrature points" << std::endl;
  }

  template <int dim>
  void
  Chemistry<dim>::connect(const std::vector<Physics<dim> *> &all)
  {
    for (Physics<dim> *p : all)
      {
        if (auto *h = dynamic_cast<HeatConduction<dim> *>(p))
          heat = h;
        if (auto *m = dynamic_cast<Mechanics<dim> *>(p))
          mechanics = m;
      }
    if (heat == nullptr)
      return;
    heat->hand_over_time_stepping();
    specific_heat = heat->specific_heat_value();

    // The state lives at the points of heat's cell quadrature, whatever the basis.
    dealii::TimerOutput::Scope scope(context.timer, "chemistry: setup");
    const Basis<dim> &         basis = heat->temperature_basis();
    state.reinit(context.domain.triangulation(), basis.cell_quadrature().size(), reactors->stride());
    ShapeData<dim> data;
    for (const auto &cell : context.domain.triangulation().active_cell_iterators())
      if (cell->is_locally_owned())
        {
          basis.reinit(cell, data);
          for (unsigned int q = 0; q < data.n_points(); ++q)
            {
              positions.push_back(data.points[q]);
              weights.push_back(data.JxW[q]);
            }
        }
    if (is_transient() && coupling == "monolithic")
      {
        // The monolithic system stops itself at ignition: no quench needed.
        PointReactors::Settings own = settings;
        own.quench_above_ceiling    = false;
        own.temperature_ceiling     = std::numeric_limits<double>::max();
        monolithic = std::make_unique<MonolithicThermalChemistry<dim>>(context, *heat, model, own, state);
        monolithic->set_stop_temperature(ignition_temperature);
      }
    context.log << "  chemistry: coupled to heat ("
                << (!is_transient() ? "steady Newton" : coupling == "strang" ? "Strang splitting" : "monolithic ARKODE")
                << ") at " << dealii::Utilities::MPI::sum(state.n_points(), context.domain.communicator())
                << " quadrature points of the " << basis.method() << " basis" << std::endl;
  }

  template <int dim>
  bool
  Chemistry<dim>::is_transient() const
  {
    return !with_heat || context.scene.get("Heat/Time integration") != "steady";
  }

  template <int dim>
  void
  Chemistry<dim>::initialize(const double start_time)
  {
    ignition_time = -1;
    chemical_heat = 0;
    const unsigned int s = reactors->stride();
    for (unsigned int p = 0; p < state.n_points(); ++p)
      {
        double *y = state.point(p);
        y[1]      = 1; // all explosive
        for (unsigned int i = 2; i < s; ++i)
          y[i] = 0;
      }
    if (heat != nullptr)
      {
        heat->initialize(start_time);
        gather_temperature();
      }
    else
      {
        const auto T0 = parse_function<dim>(context.scene, "Chemistry/Initial temperature");
        T0->set_time(start_time);
        for (unsigned int p = 0; p < state.n_points(); ++p)
          {
            state.point(p)[0] = T0->value(positions[p]);
            if (!(state.point(p)[0] > 0))
              context.scene.fail("Chemistry/Initial temperature", "must be positive (K)");
          }
        initial_uniform_temperature = state.data[0];
      }
    if (ignition_temperature > 0 && heat == nullptr)
      for (unsigned int p = 0; p < state.n_points(); ++p)
        if (state.point(p)[0] >= ignition_temperature)
          context.scene.fail("Chemistry/Ignition temperature", "must be above the initial temperature");
    dealii::Point<dim> where;
    previous_peak = peak(where);
  }

  template <int dim>
  void
  Chemistry<dim>::gather_temperature()
  {
    const Basis<dim> &  basis = heat->temperature_basis();
    ShapeData<dim>      data;
    std::vector<double> T;
    for (const auto &cell : context.domain.triangulation().active_cell_iterators())
      if (cell->is_locally_owned())
        {
          basis.reinit(cell, data);
          heat->temperature_at_points(data, T);
          for (unsigned int q = 0; q < data.n_points(); ++q)
            state.at(cell, q)[0] = T[q];
        }
  }

  template <int dim>
  double
  Chemistry<dim>::peak(dealii::Point<dim> &where) const
  {
    // The ignition measure: temperature, or the chemical heating rate.
    const bool         by_rate = ignition_heating_rate > 0 && ignition_temperature == 0;
    const unsigned int s       = reactors->stride();
    std::vector<double> rates(s), value(state.n_points());
    double              best = -std::numeric_limits<double>::max();
    for (unsigned int p = 0; p < state.n_points(); ++p)
      {
        const double *y = state.point(p);
        value[p]        = by_rate ? model.rates(y[0], y + 1, rates.data()) / specific_heat : y[0];
        best            = std::max(best, value[p]);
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
    if (heat == nullptr)
      {
        dealii::TimerOutput::Scope   scope(context.timer, "chemistry: point integration");
        const dealii::Vector<double> before = state.data;
        reactors->integrate(state.data, t, t + dt, specific_heat);
        if (uniform && ignition_temperature > 0 && state.data[0] >= ignition_temperature)
          locate_uniform_ignition(before, t, dt);
        else
          check_ignition(t, t + dt);
        return;
      }

    if (monolithic)
      {
        // Mechanics added its plastic heat to heat's field since the last
        // step: ARKODE, which would go on from its own copy of the state,
        // starts again from the field as it is now.
        if (mechanics != nullptr)
          monolithic->restart_integrator();
        const double crossing = monolithic->advance(t, dt);
        gather_temperature();
        if (crossing >= 0)
          {
            // The state is that just before the crossing: its peak is the place.
            dealii::Point<dim> where;
            peak(where);
            record_ignition(crossing, where);
            return;
          }
      }
    else
      {
        // Strang: conduction dt/2, chemistry dt at every point, conduction dt/2.
        heat->conduct(t, dt / 2);
        {
          dealii::TimerOutput::Scope scope(context.timer, "chemistry: point integration");
          gather_temperature();
          const unsigned int  s = reactors->stride();
          std::vector<double> before(state.n_points());
          for (unsigned int p = 0; p < state.n_points(); ++p)
            before[p] = state.point(p)[0];
          reactors->integrate(state.data, t, t + dt, specific_heat);
          // The field takes the increments; the points take the field back next step.
          double released = 0;
          for (unsigned int p = 0; p < state.n_points(); ++p)
            {
              state.data[p * s] -= before[p];
              released += state.data[p * s] * weights[p];
            }
          chemical_heat += heat->density_value() * specific_heat *
                           dealii::Utilities::MPI::sum(released, context.domain.communicator());
        }
        heat->add_temperature_increment(state, 0);
        heat->conduct(t + dt / 2, dt / 2);
        gather_temperature();
      }
    check_ignition(t, t + dt);
  }

  template <int dim>
  void
  Chemistry<dim>::check_ignition(const double t_old, const double t_new)
  {
    if (ignition_time >= 0 || (ignition_temperature == 0 && ignition_heating_rate == 0))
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
    ignition_time = t;
    ignition_location.assign(where.begin_raw(), where.end_raw());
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
    // again, until the crossing is pinned to 1e-6 of the step and the state
    // at its end is within 1% of the threshold (a runaway can heat by
    // thousands of kelvin in 1e-15 s).
    double                 t_low = t, t_high = t + dt;
    dealii::Vector<double> y_low = before, y_high = state.data;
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
        if (level >= 5 && y_high[0] <= 1.01 * ignition_temperature)
          break;
        if (t_high - t_low <= 1e-15 * std::abs(t_high))
          break;
      }
    ignition_time = 0.5 * (t_low + t_high);
    // The run stops here: keep the state just past the crossing, not the
    // runaway the rest of the step would have produced.
    state.data = y_high;
    context.log << "  chemistry: ignition (T > " << ignition_temperature << " K) at t = " << ignition_time << " s"
                << std::endl;
  }

  template <int dim>
  void
  Chemistry<dim>::write_coupled_energy_account(JsonValue &results) const
  {
    const MPI_Comm comm  = context.domain.communicator();
    const Scene &  scene = context.scene;
    double         T_max = -std::numeric_limits<double>::max(), burnt = 0;
    for (unsigned int p = 0; p < state.n_points(); ++p)
      {
        T_max = std::max(T_max, state.point(p)[0]);
        burnt += (1 - state.point(p)[1]) * weights[p];
      }
    results["peak_point_temperature"] = dealii::Utilities::MPI::max(T_max, comm);

    // Heat's field holds the initial content, the plastic heat mechanics gave
    // it and the reaction heat: conduction moves energy but does not make it
    // (insulated body, no source). The monolithic system's reaction heat is
    // read from the burnt mass of a one-step model.
    double released = chemical_heat;
    if (monolithic)
      {
        if (!(model.depletes() && model.n_species() == 1))
          return;
        released = heat->density_value() * model.complete_heat_release() * dealii::Utilities::MPI::sum(burnt, comm);
      }
    const double plastic = mechanics->plastic_heat_given_to_heat();
    const double gain    = mechanics->heat_content_gain();
    const double error   = std::abs(gain - plastic - released) / std::max(plastic + released, 1e-300);
    results["chemical_heat"]                = released;
    results["coupled_energy_balance_error"] = error;
    const bool closed = trim(scene.get("Heat/Fixed temperature boundaries")).empty() &&
                        trim(scene.get("Heat/Heat flux boundaries")).empty() &&
                        trim(scene.get("Heat/Convective boundaries")).empty() && trim(scene.get("Heat/Source")) == "0";
    std::ostringstream s;
    s << "  chemistry: heat content gain " << gain << " J = plastic heat " << plastic << " J + reaction heat "
      << released << " J (relative difference " << error << ")";
    context.log << s.str() << std::endl;
    if (closed && plastic + released > 0 && !(error <= 1e-6))
      throw RunError("chemistry: the coupled energy account does not close: heat's field gained " +
                     std::to_string(gain) + " J, mechanics gave " + std::to_string(plastic) +
                     " J and the reaction " + std::to_string(released) + " J");
  }

  template <int dim>
  double
  Chemistry<dim>::reference_delta() const
  {
    const auto & step = model.first_step();
    const Scene &scene = context.scene;
    return frank_kamenetskii::delta(heat->density_value(),
                                    step.heat_of_reaction,
                                    step.Z,
                                    step.activation_temperature,
                                    heat->conductivity_value(),
                                    scene.get_double("Chemistry/Criticality/Size"),
                                    scene.get_double("Chemistry/Frank-Kamenetskii reference temperature"));
  }

  template <int dim>
  void
  Chemistry<dim>::solve_steady()
  {
    if (heat == nullptr)
      return;
    const double rho = heat->density_value();
    // Reaction heat rho q(T) of the zero-order model, scaled for the search.
    const typename HeatConduction<dim>::PointSource source = [&](const auto &,
                                                                 const std::vector<double> &T,
                                                                 std::vector<double> &      q,
                                                                 std::vector<double> &      dq_dT) {
      q.resize(T.size());
      dq_dT.resize(T.size());
      const unsigned int  m = model.n_species();
      std::vector<double> Y(m, 1.0), r(m), dq_dY(m), dr_dT(m), dr_dY(m * m);
      for (unsigned int i = 0; i < T.size(); ++i)
        {
          q[i] = source_scale * rho * model.rates(T[i], Y.data(), r.data());
          model.jacobian(T[i], Y.data(), dq_dT[i], dq_dY.data(), dr_dT.data(), dr_dY.data());
          dq_dT[i] *= source_scale * rho;
        }
    };
    dealii::TimerOutput::Scope scope(context.timer, "chemistry: steady Newton");
    if (context.scene.get("Chemistry/Criticality/Search") == "steady")
      {
        const double delta0 = reference_delta();
        const double low0   = context.scene.get_double("Chemistry/Criticality/Lower");
        const double high0  = context.scene.get_double("Chemistry/Criticality/Upper");
        const double tol    = context.scene.get_double("Chemistry/Criticality/Relative tolerance");
        heat->initialize(context.scene.get_double("Time/Start time"));
        source_scale = low0 / delta0;
        if (!heat->solve_steady_newton(source, 40))
          context.scene.fail("Chemistry/Criticality/Lower",
                             "no steady solution at delta = " + std::to_string(low0) + ": lower the bracket");
        // Bisection on existence, each trial warm-started from the last solution found.
        dealii::PETScWrappers::MPI::Vector last_found = heat->temperature();
        double                             low = low0, high = high0;
        unsigned int                       trials = 1;
        while ((high - low) > tol * low)
          {
            const double mid = 0.5 * (low + high);
            source_scale     = mid / delta0;
            ++trials;
            if (heat->solve_steady_newton(source, 40))
              {
                low        = mid;
                last_found = heat->temperature();
              }
            else
              {
                high = mid;
                heat->set_temperature(last_found);
              }
          }
        if (low == low0 && !(high < high0))
          context.scene.fail("Chemistry/Criticality/Upper",
                             "a steady solution exists at delta = " + std::to_string(high0) + ": raise the bracket");
        heat->set_temperature(last_found);
        source_scale = low / delta0;
        delta_c      = 0.5 * (low + high);
        // theta_max of the last solution: Ta (T - T_a) / T_a^2.
        const double Ta  = model.first_step().activation_temperature;
        const double T_a = context.scene.get_double("Chemistry/Frank-Kamenetskii reference temperature");
        gather_temperature();
        double peak_T = -std::numeric_limits<double>::max();
        for (unsigned int p = 0; p < state.n_points(); ++p)
          peak_T = std::max(peak_T, state.point(p)[0]);
        peak_T      = dealii::Utilities::MPI::max(peak_T, context.domain.communicator());
        theta_max_c = Ta * (peak_T - T_a) / (T_a * T_a);
        std::ostringstream s;
        s.precision(7);
        s << "  chemistry: critical delta " << delta_c << " (" << trials << " steady solves, bracket "
          << high - low << "), theta_max " << theta_max_c;
        context.log << s.str() << std::endl;
        return;
      }
    heat->initialize(context.scene.get_double("Time/Start time"));
    if (!heat->solve_steady_newton(source, 40))
      throw RunError("chemistry: no steady temperature found (Newton did not converge in 40 iterations); "
                     "above the critical delta there is none: the body runs away");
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
    return dealii::Utilities::MPI::sum(state.data.size(), context.domain.communicator());
  }

  template <int dim>
  std::vector<std::pair<std::string, double>>
  Chemistry<dim>::monitored_values(const std::vector<dealii::Point<dim>> &) const
  {
    std::vector<std::pair<std::string, double>> values;
    const unsigned int                          s = reactors->stride();
    if (uniform)
      {
        values.emplace_back("T", state.data[0]);
        values.emplace_back("lambda", state.data[1]);
        if (s > 2)
          for (unsigned int i = 1; i < s - 1; ++i)
            values.emplace_back("Y(" + model.species_names()[i] + ")", state.data[1 + i]);
        return values;
      }
    const MPI_Comm comm = context.domain.communicator();
    double         lambda_min = std::numeric_limits<double>::max(), integral = 0, volume = 0;
    double         T_max = -lambda_min;
    for (unsigned int p = 0; p < state.n_points(); ++p)
      {
        lambda_min = std::min(lambda_min, state.point(p)[1]);
        T_max      = std::max(T_max, state.point(p)[0]);
        integral += state.point(p)[1] * weights[p];
        volume += weights[p];
      }
    if (heat == nullptr)
      values.emplace_back("T_max", dealii::Utilities::MPI::max(T_max, comm));
    values.emplace_back("lambda_min", dealii::Utilities::MPI::min(lambda_min, comm));
    values.emplace_back("lambda_mean",
                        dealii::Utilities::MPI::sum(integral, comm) / dealii::Utilities::MPI::sum(volume, comm));
    return values;
  }

  template <int dim>
  void
  Chemistry<dim>::write_results(JsonValue &results) const
  {
    const Scene &  scene = context.scene;
    const MPI_Comm comm  = context.domain.communicator();
    if (uniform)
      {
        results["temperature"]       = state.data[0];
        results["reactant_fraction"] = state.data[1];
      }
    if (is_transient())
      {
        PointReactors::Statistics total = monolithic ? monolithic->statistics() : reactors->statistics().sum(comm);
        results["arkode"]               = total.to_json();
        context.log << "  chemistry: " << (settings.method == "arkode" || monolithic ? "ARKODE " : "backward Euler ")
                    << total.to_string() << std::endl;
      }

    if (mechanics != nullptr)
      write_coupled_energy_account(results);

    if (ignition_temperature > 0 || ignition_heating_rate > 0)
      {
        results["ignition_time"] = ignition_time >= 0 ? JsonValue(ignition_time) : JsonValue();
        if (uniform)
          results["ignition_location"] = "uniform";
        else if (ignition_time >= 0)
          results["ignition_location"] = ignition_location;
        else
          results["ignition_location"] = JsonValue();
      }

    // Against the exact adiabatic ignition time of the zero-order model.
    const double tolerance = scene.get_nonnegative_double("Chemistry/Ignition time tolerance");
    if (uniform && model.is_zero_order() && ignition_time >= 0 && ignition_temperature > 0 &&
        scene.get_double("Chemistry/Frank-Kamenetskii reference temperature") == 0)
      {
        const double exact = model.adiabatic_time(specific_heat, initial_uniform_temperature, ignition_temperature);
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
    if (uniform && model.depletes())
      {
        const double adiabatic = initial_uniform_temperature + model.complete_heat_release() / specific_heat;
        const double error     = std::abs(state.data[0] - adiabatic) / adiabatic;
        results["adiabatic_temperature"]                 = adiabatic;
        results["final_temperature_relative_difference"] = error;
        if (final_tolerance > 0)
          {
            if (!(error <= final_tolerance))
              throw RunError("chemistry: the final temperature " + std::to_string(state.data[0]) +
                             " K is not within " + std::to_string(final_tolerance) +
                             " of T0 + (heat of complete reaction)/c = " + std::to_string(adiabatic) + " K");
            context.log << "  chemistry: final temperature within " << final_tolerance
                        << " of T0 + (heat of complete reaction)/c = " << adiabatic << " K" << std::endl;
          }
      }

    if (delta_c > 0)
      {
        const std::string geometry  = scene.get("Chemistry/Criticality/Geometry");
        const double      reference = frank_kamenetskii::critical_delta(geometry);
        const double      error     = std::abs(delta_c - reference) / reference;
        results["geometry"]                 = geometry;
        results["delta_c"]                  = delta_c;
        results["delta_c_reference"]        = reference;
        results["delta_c_relative_error"]   = error;
        results["theta_max_at_criticality"] = theta_max_c;
        // The critical ambient temperature of this body by the Frank-Kamenetskii
        // formula, with the computed and with the reference delta_c.
        const auto & step = model.first_step();
        auto         T_c  = [&](const double d) {
          return frank_kamenetskii::critical_temperature(heat->density_value(),
                                                         step.heat_of_reaction,
                                                         step.Z,
                                                         step.activation_temperature,
                                                         heat->conductivity_value(),
                                                         scene.get_double("Chemistry/Criticality/Size"),
                                                         d);
        };
        try
          {
            results["critical_temperature"]           = T_c(delta_c);
            results["critical_temperature_reference"] = T_c(reference);
          }
        catch (const std::exception &)
          {} // dimensionless scenes: no physical T_c
        char line[200];
        std::snprintf(line, sizeof(line), "  chemistry: %s, delta_c %.6f against %.6f (relative error %.1e)",
                      geometry.c_str(), delta_c, reference, error);
        context.log << line << std::endl;
        const double expected = scene.get_nonnegative_double("Chemistry/Criticality/Expected accuracy");
        if (expected > 0 && !(error <= expected))
          throw RunError("chemistry: delta_c " + std::to_string(delta_c) + " is not within " +
                         std::to_string(expected) + " of the reference " + std::to_string(reference) +
                         " (Chemistry/Criticality/Expected accuracy)");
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
