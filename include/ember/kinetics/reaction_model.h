#pragma once

#include <deal.II/base/parameter_handler.h>

#include <string>
#include <vector>

namespace ember
{
  class Scene;

  /**
   * Arrhenius decomposition at a material point. The state is the temperature
   * T and the mass fractions Y_s of the tracked species (the first one is the
   * explosive, Y = 1 at the start). Each step k turns species a_k into species
   * b_k (or into final products) at the rate
   *     r_k = Z_k Y_{a_k}^{n_k} exp(-Ta_k / T)   (1/s)
   * and releases dH_k per unit mass converted, so that
   *     dY_a/dt -= r_k,  dY_b/dt += r_k,  q = sum_k dH_k r_k   (W/kg).
   * Three forms come from the scene:
   *   zero order  (classical Frank-Kamenetskii kinetics): one step whose
   *               reactant is not depleted, q = dH Z exp(-Ta/T);
   *   one step    of order n, with depletion;
   *   multi step  a mechanism given as data (species and steps), such as the
   *               three- and four-step HMX models.
   * With a Frank-Kamenetskii reference temperature T_r > 0 the Arrhenius factor
   * is replaced by its exponential approximation
   *     exp(-Ta/T) ~ exp(-Ta/T_r) exp(Ta (T - T_r) / T_r^2),
   * the form in which the Frank-Kamenetskii critical values are exact.
   */
  class ReactionModel
  {
  public:
    struct Step
    {
      unsigned int reactant;
      int          product; ///< index of the product species, -1: final products
      double       Z;
      double       activation_temperature;
      double       heat_of_reaction;
      double       order;
    };

    static void
    declare_parameters(dealii::ParameterHandler &prm);

    /** Read and check "Chemistry/..." of the scene. */
    explicit ReactionModel(const Scene &scene);

    /** A model built from its parts (unit tests, drivers). */
    ReactionModel(const std::vector<std::string> &species,
                  const std::vector<Step> &       steps,
                  bool                            deplete = true,
                  double                          frank_kamenetskii_reference = 0);

    unsigned int
    n_species() const;
    const std::vector<std::string> &
    species_names() const;
    const std::vector<Step> &
    steps() const;

    /**
     * Rates at (@p T, @p Y): dY/dt into @p dY_dt (n_species() entries) and
     * the heat release per unit mass, returned.
     */
    double
    rates(double T, const double *Y, double *dY_dt) const;

    /**
     * Derivatives of rates(): dq/dT, dq/dY (n entries), d(dY/dt)/dT (n) and
     * d(dY/dt)/dY (n x n, row-major: [i*n + j] = d(dY_i/dt)/dY_j).
     */
    void
    jacobian(double  T,
             const double *Y,
             double &dq_dT,
             double *dq_dY,
             double *dr_dT,
             double *dr_dY) const;

    /**
     * Zero-order model only: the exact time an adiabatic point of specific
     * heat @p c takes from @p T0 to @p T,
     *   t = c / (dH Z) [F(T) - F(T0)],  F(T) = T exp(Ta/T) - Ta Ei(Ta/T)
     * (../shared/reference/README.md, adiabatic explosion).
     */
    double
    adiabatic_time(double c, double T0, double T) const;

    /**
     * Heat released per unit mass when all of the explosive has become final
     * products (the sum of dH along the chain of steps); the adiabatic flame
     * temperature is T0 + this / c.
     */
    double
    complete_heat_release() const;

    bool
    depletes() const;
    /** Whether no step absorbs heat (then an adiabatic point never cools). */
    bool
    exothermic() const;
    bool
    is_zero_order() const;
    /** The zero-order or one-step constants (first step). */
    const Step &
    first_step() const;
    std::string
    description() const;

  private:
    std::vector<std::string> species;
    std::vector<Step>        mechanism;
    bool                     deplete;
    double                   reference_temperature;

    /** The Arrhenius factor of @p step and its temperature derivative. */
    void
    arrhenius(const Step &step, double T, double &value, double &derivative) const;
  };
} // namespace ember
