#pragma once

#include <deal.II/base/parameter_handler.h>

#include <string>

namespace ember
{
  class Scene;

  /**
   * Arrhenius decomposition at a material point, in terms of the reactant
   * mass fraction lambda (1 at the start):
   *   zero order (classical Frank-Kamenetskii, no depletion):
   *       d lambda / dt = 0,                 q = dH Z exp(-Ta / T)
   *   one step of order n, with depletion:
   *       d lambda / dt = -Z lambda^n exp(-Ta / T),   q = -dH d lambda / dt
   * q is the heat released per unit mass (W/kg), Ta = E / R the activation
   * temperature. Multi-step mechanisms are not yet available.
   */
  class ReactionModel
  {
  public:
    static void
    declare_parameters(dealii::ParameterHandler &prm);

    /** Read and check "Chemistry/..." of the scene. */
    explicit ReactionModel(const Scene &scene);

    /** d lambda / dt. */
    double
    reactant_rate(double temperature, double lambda) const;
    /** Heat release per unit mass, W/kg. */
    double
    heat_release(double temperature, double lambda) const;
    /** Partial derivatives of heat_release() and reactant_rate(). */
    void
    derivatives(double  temperature,
                double  lambda,
                double &dq_dT,
                double &dq_dlambda,
                double &dr_dT,
                double &dr_dlambda) const;

    /**
     * Zero-order model only: the exact time an adiabatic point of specific
     * heat @p c takes from @p T0 to @p T,
     *   t = c / (dH Z) [F(T) - F(T0)],  F(T) = T exp(Ta/T) - Ta Ei(Ta/T)
     * (../shared/reference/README.md, adiabatic explosion).
     */
    double
    adiabatic_time(double c, double T0, double T) const;

    double
    heat_of_reaction() const;
    bool
    depletes() const;
    std::string
    description() const;

  private:
    bool   zero_order;
    double Z;
    double activation_temperature;
    double dH;
    double order;
  };
} // namespace ember
