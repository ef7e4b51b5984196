#include <ember/base/patterns.h>
#include <ember/base/scene.h>
#include <ember/kinetics/reaction_model.h>

#include <boost/math/special_functions/expint.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace ember
{
  void
  ReactionModel::declare_parameters(dealii::ParameterHandler &prm)
  {
    using namespace dealii::Patterns;
    prm.declare_entry("Model",
                      "one step",
                      Selection("zero order|one step|multi step"),
                      "zero order: Frank-Kamenetskii kinetics without depletion; one step: "
                      "d lambda/dt = -Z lambda^n exp(-Ta/T) with depletion; multi step: the "
                      "mechanism of the Mechanism subsection.");
    prm.declare_entry("Pre-exponential factor", "5.0e19", ember::Patterns::Positive(), "Z (1/s) of the zero-order or one-step model; must be positive.");
    prm.declare_entry("Activation temperature",
                      "2.652e4",
                      ember::Patterns::Positive(),
                      "Ta = E/R (K) of the zero-order or one-step model; must be positive.");
    prm.declare_entry("Heat of reaction",
                      "5.5e6",
                      Double(0),
                      "dH released per unit mass reacted (J/kg) by the zero-order or one-step model; >= 0.");
    prm.declare_entry("Reaction order", "1", Double(0), "n of the one-step model; >= 0.");
    prm.declare_entry("Frank-Kamenetskii reference temperature",
                      "0",
                      Double(0),
                      "T_r > 0: replace exp(-Ta/T) by exp(-Ta/T_r) exp(Ta (T - T_r)/T_r^2), the "
                      "exponential approximation of Frank-Kamenetskii theory (T_r is usually the "
                      "ambient temperature); 0: full Arrhenius kinetics.");
    prm.enter_subsection("Mechanism");
    prm.declare_entry("Species",
                      "",
                      Anything(),
                      "Multi step: comma-separated names of the tracked species; the first is the "
                      "explosive (mass fraction 1 at the start), the others start at 0.");
    prm.declare_entry("Steps",
                      "",
                      Anything(),
                      "Multi step: steps separated by ';', each 'A -> B: Z = 1e19, Ta = 26000, "
                      "dH = 5e5, order = 1' (Z in 1/s, Ta = E/R in K, dH released per unit mass "
                      "in J/kg, negative if endothermic; order defaults to 1). B is a species or "
                      "'products'.");
    prm.leave_subsection();
  }

  namespace
  {
    /** Parse one "A -> B: Z = ..., Ta = ..., dH = ..., order = ..." step. */
    ReactionModel::Step
    parse_step(const Scene &scene, const std::string &text, const std::vector<std::string> &species)
    {
      const std::string path = "Chemistry/Mechanism/Steps";
      const auto        arrow = text.find("->");
      const auto        colon = text.find(':');
      if (arrow == std::string::npos || colon == std::string::npos || colon < arrow)
        scene.fail(path, "step '" + text + "' is not of the form 'A -> B: Z = ..., Ta = ..., dH = ...'");
      auto index_of = [&](const std::string &name) -> int {
        const auto found = std::find(species.begin(), species.end(), name);
        if (found == species.end())
          {
            if (name == "products")
              return -1;
            scene.fail(path, "step '" + text + "' names the species '" + name +
                               "', which Chemistry/Mechanism/Species does not list");
          }
        return static_cast<int>(found - species.begin());
      };
      ReactionModel::Step step;
      const int reactant = index_of(trim(text.substr(0, arrow)));
      if (reactant < 0)
        scene.fail(path, "step '" + text + "' consumes 'products'");
      step.reactant = reactant;
      step.product  = index_of(trim(text.substr(arrow + 2, colon - arrow - 2)));
      if (step.product == static_cast<int>(step.reactant))
        scene.fail(path, "step '" + text + "' turns a species into itself");
      step.Z = step.activation_temperature = -1;
      step.heat_of_reaction = std::nan("");
      step.order            = 1;
      std::stringstream constants(text.substr(colon + 1));
      std::string       item;
      while (std::getline(constants, item, ','))
        {
          const auto equal = item.find('=');
          if (equal == std::string::npos)
            scene.fail(path, "'" + trim(item) + "' in step '" + text + "' is not 'name = value'");
          const std::string key = trim(item.substr(0, equal));
          double            value;
          try
            {
              std::size_t used = 0;
              value            = std::stod(trim(item.substr(equal + 1)), &used);
              if (used != trim(item.substr(equal + 1)).size())
                throw std::invalid_argument("trailing characters");
            }
          catch (const std::exception &)
            {
              scene.fail(path, "'" + trim(item) + "' in step '" + text + "' is not a number");
            }
          if (key == "Z")
            step.Z = value;
          else if (key == "Ta")
            step.activation_temperature = value;
          else if (key == "dH")
            step.heat_of_reaction = value;
          else if (key == "order")
            step.order = value;
          else
            scene.fail(path, "unknown constant '" + key + "' in step '" + text + "' (known: Z, Ta, dH, order)");
        }
      if (!(step.Z > 0) || !(step.activation_temperature > 0) || !std::isfinite(step.heat_of_reaction) ||
          !(step.order >= 0))
        scene.fail(path, "step '" + text + "' needs Z > 0, Ta > 0, a finite dH and order >= 0");
      return step;
    }
  } // namespace

  ReactionModel::ReactionModel(const Scene &scene)
    : deplete(scene.get("Chemistry/Model") != "zero order")
    , reference_temperature(scene.get_nonnegative_double("Chemistry/Frank-Kamenetskii reference temperature"))
  {
    if (scene.get("Chemistry/Model") == "multi step")
      {
        species = scene.get_list("Chemistry/Mechanism/Species");
        if (species.empty())
          scene.fail("Chemistry/Mechanism/Species", "a multi-step model needs at least one species");
        for (std::size_t i = 0; i < species.size(); ++i)
          if (species[i] == "products" || std::count(species.begin(), species.end(), species[i]) > 1)
            scene.fail("Chemistry/Mechanism/Species", "'" + species[i] + "' is reserved or listed twice");
        for (const auto &text : scene.get_list("Chemistry/Mechanism/Steps", ";"))
          mechanism.push_back(parse_step(scene, text, species));
        if (mechanism.empty())
          scene.fail("Chemistry/Mechanism/Steps", "a multi-step model needs at least one step");
      }
    else
      {
        species = {"reactant"};
        Step step;
        step.reactant               = 0;
        step.product                = -1;
        step.Z                      = scene.get_positive_double("Chemistry/Pre-exponential factor");
        step.activation_temperature = scene.get_positive_double("Chemistry/Activation temperature");
        step.heat_of_reaction       = scene.get_nonnegative_double("Chemistry/Heat of reaction");
        step.order                  = deplete ? scene.get_nonnegative_double("Chemistry/Reaction order") : 0.0;
        mechanism.push_back(step);
      }
  }

  ReactionModel::ReactionModel(const std::vector<std::string> &species,
                               const std::vector<Step> &       steps,
                               const bool                      deplete,
                               const double                    frank_kamenetskii_reference)
    : species(species)
    , mechanism(steps)
    , deplete(deplete)
    , reference_temperature(frank_kamenetskii_reference)
  {}

  unsigned int
  ReactionModel::n_species() const
  {
    return species.size();
  }

  const std::vector<std::string> &
  ReactionModel::species_names() const
  {
    return species;
  }

  const std::vector<ReactionModel::Step> &
  ReactionModel::steps() const
  {
    return mechanism;
  }

  void
  ReactionModel::arrhenius(const Step &step, const double T, double &value, double &derivative) const
  {
    const double Ta = step.activation_temperature;
    if (reference_temperature > 0)
      {
        const double Tr = reference_temperature;
        // Capped so that a runaway far beyond the approximation's range stays finite.
        const double exponent = std::min(-Ta / Tr + Ta * (T - Tr) / (Tr * Tr), 700.0);
        value                 = std::exp(exponent);
        derivative            = exponent < 700.0 ? value * Ta / (Tr * Tr) : 0.0;
        return;
      }
    if (!(T > 0))
      {
        value = derivative = 0;
        return;
      }
    value      = std::exp(-Ta / T);
    derivative = value * Ta / (T * T);
  }

  double
  ReactionModel::rates(const double T, const double *Y, double *dY_dt) const
  {
    std::fill(dY_dt, dY_dt + species.size(), 0.0);
    double q = 0;
    for (const Step &step : mechanism)
      {
        double k, dk;
        arrhenius(step, T, k, dk);
        // Y^n of a slightly negative Y (round-off) must not turn NaN.
        const double r = step.Z * std::pow(std::max(Y[step.reactant], 0.0), step.order) * k;
        q += step.heat_of_reaction * r;
        if (deplete)
          {
            dY_dt[step.reactant] -= r;
            if (step.product >= 0)
              dY_dt[step.product] += r;
          }
      }
    return q;
  }

  void
  ReactionModel::jacobian(const double  T,
                          const double *Y,
                          double &      dq_dT,
                          double *      dq_dY,
                          double *      dr_dT,
                          double *      dr_dY) const
  {
    const unsigned int n = species.size();
    dq_dT                = 0;
    std::fill(dq_dY, dq_dY + n, 0.0);
    std::fill(dr_dT, dr_dT + n, 0.0);
    std::fill(dr_dY, dr_dY + n * n, 0.0);
    for (const Step &step : mechanism)
      {
        double k, dk;
        arrhenius(step, T, k, dk);
        const double y   = std::max(Y[step.reactant], 0.0);
        const double yn  = std::pow(y, step.order);
        // d(y^n)/dy, finite at y = 0 for n >= 1.
        const double dyn = step.order == 0 ? 0.0 : (y > 0 ? step.order * yn / y : (step.order == 1 ? 1.0 : 0.0));
        const double r_T = step.Z * yn * dk;
        const double r_Y = step.Z * dyn * k;
        dq_dT += step.heat_of_reaction * r_T;
        dq_dY[step.reactant] += step.heat_of_reaction * r_Y;
        if (deplete)
          {
            const unsigned int a = step.reactant;
            dr_dT[a] -= r_T;
            dr_dY[a * n + a] -= r_Y;
            if (step.product >= 0)
              {
                const unsigned int b = step.product;
                dr_dT[b] += r_T;
                dr_dY[b * n + a] += r_Y;
              }
          }
      }
  }

  double
  ReactionModel::adiabatic_time(const double c, const double T0, const double T) const
  {
    if (deplete || reference_temperature > 0)
      throw std::logic_error("adiabatic_time() is the closed form of the zero-order Arrhenius model");
    const Step & step = mechanism.front();
    const double a    = step.activation_temperature;
    auto F = [a](const double x) { return x * std::exp(a / x) - a * boost::math::expint(a / x); };
    return c / (step.heat_of_reaction * step.Z) * (F(T) - F(T0));
  }

  double
  ReactionModel::complete_heat_release() const
  {
    // Follow the chain of steps from the explosive; a species that two steps
    // consume (branching) has no single completion heat.
    double       total   = 0;
    int          current = 0;
    unsigned int n_links = 0;
    while (current >= 0 && n_links <= mechanism.size())
      {
        const Step *next = nullptr;
        for (const Step &step : mechanism)
          if (static_cast<int>(step.reactant) == current)
            {
              if (next != nullptr)
                throw std::logic_error("the mechanism branches at species '" + species[current] +
                                       "': no single heat of complete reaction");
              next = &step;
            }
        if (next == nullptr)
          break;
        total += next->heat_of_reaction;
        current = next->product;
        ++n_links;
      }
    return total;
  }

  bool
  ReactionModel::depletes() const
  {
    return deplete;
  }

  bool
  ReactionModel::exothermic() const
  {
    return std::all_of(mechanism.begin(), mechanism.end(), [](const Step &s) { return s.heat_of_reaction >= 0; });
  }

  bool
  ReactionModel::is_zero_order() const
  {
    return !deplete;
  }

  const ReactionModel::Step &
  ReactionModel::first_step() const
  {
    return mechanism.front();
  }

  std::string
  ReactionModel::description() const
  {
    std::ostringstream s;
    if (!deplete)
      s << "zero order";
    else if (mechanism.size() == 1 && species.size() == 1)
      s << "one step, order " << mechanism.front().order;
    else
      s << mechanism.size() << "-step mechanism over " << species.size() << " species";
    if (mechanism.size() == 1)
      s << ", Z = " << mechanism.front().Z << " 1/s, Ta = " << mechanism.front().activation_temperature
        << " K, dH = " << mechanism.front().heat_of_reaction << " J/kg";
    if (reference_temperature > 0)
      s << ", Frank-Kamenetskii exponential approximation about " << reference_temperature << " K";
    return s.str();
  }
} // namespace ember
