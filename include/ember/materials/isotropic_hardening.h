#pragma once

namespace ember
{
  /**
   * The flow stress of J2 plasticity as a function of the equivalent plastic
   * strain eps_p, its rate epsdot_p (1/s) and the temperature T (K):
   *   linear        sigma_y = sigma_y0 + H eps_p;
   *   johnson-cook  sigma_y = (A + B eps_p^n) (1 + C ln(max(epsdot_p / epsdot_0, 1))) (1 - T*^m),
   *                 T* = (T - T_ref) / (T_melt - T_ref) clipped to [0, 1]
   *                 (Johnson & Cook 1983; the max() keeps the rate factor from
   *                 dropping below 1, as is usual in explicit codes).
   */
  class IsotropicHardening
  {
  public:
    struct JohnsonCookConstants
    {
      double A                     = 0; ///< Pa
      double B                     = 0; ///< Pa
      double n                     = 1;
      double C                     = 0;
      double m                     = 1;
      double reference_strain_rate = 1; ///< 1/s
      double reference_temperature = 293; ///< K
      double melting_temperature   = 1793; ///< K
    };

    static IsotropicHardening
    linear(double initial_yield_stress, double hardening_modulus);

    static IsotropicHardening
    johnson_cook(const JohnsonCookConstants &constants);

    /** Does the flow stress depend on the plastic strain rate? */
    bool
    rate_dependent() const;

    /**
     * sigma_y(eps_p, epsdot_p, T) (Pa) and, if the pointers are not null, its
     * partial derivatives with respect to eps_p and epsdot_p.
     */
    double
    flow_stress(double  plastic_strain,
                double  plastic_strain_rate,
                double  temperature,
                double *d_plastic_strain      = nullptr,
                double *d_plastic_strain_rate = nullptr) const;

  private:
    bool                 is_johnson_cook = false;
    double               initial_yield_stress = 0;
    double               hardening_modulus    = 0;
    JohnsonCookConstants jc;
  };
} // namespace ember
