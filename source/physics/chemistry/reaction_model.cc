#include <ember/base/scene.h>
#include <ember/physics/chemistry/reaction_model.h>

#include <boost/math/special_functions/expint.hpp>

#include <cmath>
#include <stdexcept>
#include <sstream>

namespace ember
{
  void
  ReactionModel::declare_parameters(dealii::ParameterHandler &prm)
  {
    using namespace dealii::Patterns;
    prm.declare_entry("Model",
                      "one step",
                      Selection("zero order|one step"),
                      "zero order: Frank-Kamenetskii kinetics without depletion; one step: "
                      "d lambda/dt = -Z lambda^n exp(-Ta/T) with depletion.");
    prm.declare_entry("Pre-exponential factor", "5.0e19", Double(), "Z (1/s); must be positive.");
    prm.declare_entry("Activation temperature",
                      "2.652e4",
                      Double(),
                      "Ta = E/R (K); must be positive.");
    prm.declare_entry("Heat of reaction", "5.5e6", Double(), "dH released per unit mass reacted (J/kg); >= 0.");
    prm.declare_entry("Reaction order", "1", Double(), "n of the one-step model; >= 0.");
  }

  ReactionModel::ReactionModel(const Scene &scene)
    : zero_order(scene.get("Chemistry/Model") == "zero order")
    , Z(scene.get_positive_double("Chemistry/Pre-exponential factor"))
    , activation_temperature(scene.get_positive_double("Chemistry/Activation temperature"))
    , dH(scene.get_nonnegative_double("Chemistry/Heat of reaction"))
    , order(scene.get_nonnegative_double("Chemistry/Reaction order"))
  {}

  double
  ReactionModel::reactant_rate(const double T, const double lambda) const
  {
    if (zero_order)
      return 0;
    // lambda^n of a slightly negative lambda (round-off) must not turn NaN.
    return -Z * std::pow(std::max(lambda, 0.0), order) * std::exp(-activation_temperature / T);
  }

  double
  ReactionModel::heat_release(const double T, const double lambda) const
  {
    if (zero_order)
      return dH * Z * std::exp(-activation_temperature / T);
    return -dH * reactant_rate(T, lambda);
  }

  void
  ReactionModel::derivatives(const double T,
                             const double lambda,
                             double &     dq_dT,
                             double &     dq_dlambda,
                             double &     dr_dT,
                             double &     dr_dlambda) const
  {
    const double arrhenius = std::exp(-activation_temperature / T);
    const double d_arrhenius_dT = arrhenius * activation_temperature / (T * T);
    if (zero_order)
      {
        dq_dT      = dH * Z * d_arrhenius_dT;
        dq_dlambda = dr_dT = dr_dlambda = 0;
        return;
      }
    const double l  = std::max(lambda, 0.0);
    const double ln = std::pow(l, order);
    // d(lambda^n)/d lambda, finite at lambda = 0 for n >= 1.
    const double dln = order == 0 ? 0.0 : (l > 0 ? order * ln / l : (order == 1 ? 1.0 : 0.0));
    dr_dT            = -Z * ln * d_arrhenius_dT;
    dr_dlambda       = -Z * dln * arrhenius;
    dq_dT            = -dH * dr_dT;
    dq_dlambda       = -dH * dr_dlambda;
  }

  double
  ReactionModel::adiabatic_time(const double c, const double T0, const double T) const
  {
    if (!zero_order)
      throw std::logic_error("adiabatic_time() is the zero-order model's closed form");
    const double a = activation_temperature;
    auto F = [a](const double x) { return x * std::exp(a / x) - a * boost::math::expint(a / x); };
    return c / (dH * Z) * (F(T) - F(T0));
  }

  double
  ReactionModel::heat_of_reaction() const
  {
    return dH;
  }

  bool
  ReactionModel::depletes() const
  {
    return !zero_order;
  }

  std::string
  ReactionModel::description() const
  {
    std::ostringstream s;
    s << (zero_order ? "zero order" : "one step, order " + std::to_string(order).substr(0, 4))
      << ", Z = " << Z << " 1/s, Ta = " << activation_temperature << " K, dH = " << dH << " J/kg";
    return s.str();
  }
} // namespace ember
