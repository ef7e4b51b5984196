#include <ember/base/input_error.h>
#include <ember/base/scene.h>
#include <ember/coupling/steady_thermal_chemistry.h>
#include <ember/discretization/discretization.h>
#include <ember/fields/field_store.h>
#include <ember/fields/thermal_field.h>
#include <ember/geometry/domain.h>
#include <ember/kinetics/frank_kamenetskii.h>
#include <ember/kinetics/reaction_model.h>
#include <ember/materials/material_description.h>
#include <ember/studies/transient_criticality_search.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace ember
{
  template <int dim>
  SteadyThermalChemistry<dim>::SteadyThermalChemistry(const SimulationContext<dim> &context,
                                                      const JoinedPhysics<dim> &    physics)
    : context(context)
    , heat(*physics.at("heat"))
    , search(context.scene.get("Chemistry/Criticality/Search") == "steady")
    , rho(context.material.density("the Frank-Kamenetskii problem (rho q)"))
    , k(context.material.conductivity("the Frank-Kamenetskii problem"))
  {
    const Scene &       scene = context.scene;
    const ReactionModel scene_model(scene);
    if (scene_model.depletes())
      scene.fail("Chemistry/Model",
                 "a steady thermal-chemical solve needs zero-order kinetics (Frank-Kamenetskii); "
                 "depleting reactions have no steady state but the burnt one");
    if (search)
      {
        check_criticality_bracket(scene, scene_model);
        if (!(scene.get_double("Chemistry/Frank-Kamenetskii reference temperature") > 0))
          scene.fail("Chemistry/Frank-Kamenetskii reference temperature",
                     "a steady search needs the ambient temperature here: delta_c is defined for the "
                     "exponential approximation");
      }
  }

  template <int dim>
  std::string
  SteadyThermalChemistry<dim>::name() const
  {
    return "heat and chemistry";
  }

  template <int dim>
  void
  SteadyThermalChemistry<dim>::publish()
  {
    context.fields.template publish<PointHeatSource<dim>>(fields::heat_source, *this, name());
  }

  template <int dim>
  void
  SteadyThermalChemistry<dim>::connect()
  {
    model       = &context.fields.template get<const ReactionModel>(fields::reaction_model, name());
    temperature = &context.fields.template get<ThermalField<dim>>(fields::temperature, name());
  }

  template <int dim>
  std::vector<std::string>
  SteadyThermalChemistry<dim>::takes_over() const
  {
    return {"heat", "chemistry"};
  }

  template <int dim>
  std::string
  SteadyThermalChemistry<dim>::describe_step() const
  {
    return search ? "bisection of delta on the existence of a steady temperature (Newton with the reaction heat)" :
                    "steady conduction with the reaction heat as a source, Newton's method";
  }

  template <int dim>
  void
  SteadyThermalChemistry<dim>::evaluate(const cell_iterator &,
                                        const std::vector<double> &T,
                                        std::vector<double> &      q,
                                        std::vector<double> &      dq_dT) const
  {
    q.resize(T.size());
    dq_dT.resize(T.size());
    const unsigned int  m = model->n_species();
    std::vector<double> Y(m, 1.0), r(m), dq_dY(m), dr_dT(m), dr_dY(m * m);
    for (unsigned int i = 0; i < T.size(); ++i)
      {
        q[i] = source_scale * rho * model->rates(T[i], Y.data(), r.data());
        model->jacobian(T[i], Y.data(), dq_dT[i], dq_dY.data(), dr_dT.data(), dr_dY.data());
        dq_dT[i] *= source_scale * rho;
      }
  }

  template <int dim>
  double
  SteadyThermalChemistry<dim>::scene_delta() const
  {
    const auto & step  = model->first_step();
    const Scene &scene = context.scene;
    return frank_kamenetskii::delta(rho,
                                    step.heat_of_reaction,
                                    step.Z,
                                    step.activation_temperature,
                                    k,
                                    scene.get_double("Chemistry/Criticality/Size"),
                                    scene.get_double("Chemistry/Frank-Kamenetskii reference temperature"));
  }

  template <int dim>
  void
  SteadyThermalChemistry<dim>::solve_steady()
  {
    dealii::TimerOutput::Scope scope(context.timer, "heat and chemistry: steady Newton");
    heat.initialize(context.scene.get_double("Time/Start time"));
    if (search)
      {
        search_critical_delta();
        return;
      }
    try
      {
        heat.solve_steady();
      }
    catch (const NoSteadySolution &e)
      {
        throw RunError(std::string(e.what()) + "; above the critical delta there is none: the body runs away");
      }
  }

  template <int dim>
  bool
  SteadyThermalChemistry<dim>::steady_solution_exists(const double delta)
  {
    source_scale = delta / scene_delta();
    try
      {
        heat.solve_steady();
        return true;
      }
    catch (const NoSteadySolution &)
      {
        return false;
      }
  }

  template <int dim>
  void
  SteadyThermalChemistry<dim>::search_critical_delta()
  {
    const Scene &scene = context.scene;
    const double low0  = scene.get_double("Chemistry/Criticality/Lower");
    const double high0 = scene.get_double("Chemistry/Criticality/Upper");
    const double tol   = scene.get_double("Chemistry/Criticality/Relative tolerance");
    if (!steady_solution_exists(low0))
      scene.fail("Chemistry/Criticality/Lower",
                 "no steady solution at delta = " + std::to_string(low0) + ": lower the bracket");
    // Bisection on existence, each trial warm-started from the last solution found.
    dealii::PETScWrappers::MPI::Vector last_found = temperature->owned_coefficients();
    double                             low = low0, high = high0;
    unsigned int                       trials = 1;
    while ((high - low) > tol * low)
      {
        const double mid = 0.5 * (low + high);
        ++trials;
        if (steady_solution_exists(mid))
          {
            low        = mid;
            last_found = temperature->owned_coefficients();
          }
        else
          {
            high = mid;
            temperature->set(last_found);
          }
      }
    if (low == low0 && !(high < high0))
      scene.fail("Chemistry/Criticality/Upper",
                 "a steady solution exists at delta = " + std::to_string(high0) + ": raise the bracket");
    temperature->set(last_found);
    source_scale = low / scene_delta();
    delta_c      = 0.5 * (low + high);
    theta_max_c  = peak_theta();
    std::ostringstream s;
    s.precision(7);
    s << "  heat and chemistry: critical delta " << delta_c << " (" << trials << " steady solves, bracket "
      << high - low << "), theta_max " << theta_max_c;
    context.log << s.str() << std::endl;
  }

  template <int dim>
  double
  SteadyThermalChemistry<dim>::peak_theta() const
  {
    QuadraturePointState T;
    T.reinit(context.domain.triangulation(), context.discretization.basis().cell_quadrature().size(), 1);
    temperature->values_at_points(T, 0);
    double peak = -std::numeric_limits<double>::max();
    for (unsigned int p = 0; p < T.n_points(); ++p)
      peak = std::max(peak, T.point(p)[0]);
    peak             = dealii::Utilities::MPI::max(peak, context.domain.communicator());
    const double Ta  = model->first_step().activation_temperature;
    const double T_a = context.scene.get_double("Chemistry/Frank-Kamenetskii reference temperature");
    return Ta * (peak - T_a) / (T_a * T_a);
  }

  // A steady solve has no steps to resume between: nothing to keep.
  template <int dim>
  void
  SteadyThermalChemistry<dim>::save_state(StateArchive &)
  {}

  template <int dim>
  void
  SteadyThermalChemistry<dim>::load_state(const StateArchive &)
  {}

  template <int dim>
  void
  SteadyThermalChemistry<dim>::write_results(JsonValue &results) const
  {
    if (delta_c <= 0)
      return;
    const Scene &     scene     = context.scene;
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
    const auto &step = model->first_step();
    auto        T_c  = [&](const double d) {
      return frank_kamenetskii::critical_temperature(rho,
                                                     step.heat_of_reaction,
                                                     step.Z,
                                                     step.activation_temperature,
                                                     k,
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
    std::snprintf(line,
                  sizeof(line),
                  "  heat and chemistry: %s, delta_c %.6f against %.6f (relative error %.1e)",
                  geometry.c_str(),
                  delta_c,
                  reference,
                  error);
    context.log << line << std::endl;
    const double expected = scene.get_nonnegative_double("Chemistry/Criticality/Expected accuracy");
    if (expected > 0 && !(error <= expected))
      throw RunError("heat and chemistry: delta_c " + std::to_string(delta_c) + " is not within " +
                     std::to_string(expected) + " of the reference " + std::to_string(reference) +
                     " (Chemistry/Criticality/Expected accuracy)");
  }

  template class SteadyThermalChemistry<2>;
  template class SteadyThermalChemistry<3>;
} // namespace ember
