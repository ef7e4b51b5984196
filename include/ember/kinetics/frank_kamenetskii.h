#pragma once

#include <string>

namespace ember
{
  /**
   * Frank-Kamenetskii theory of thermal explosion for a zero-order reaction
   * in a body of half-width or radius r held at the ambient temperature T_a
   * on its surface (../shared/reference/README.md):
   *   theta = Ta (T - T_a) / T_a^2,
   *   delta = (Ta / T_a^2) (rho dH Z r^2 / k) exp(-Ta / T_a),
   * Ta = E/R. A steady state exists only for delta below delta_c of the
   * body's shape.
   */
  namespace frank_kamenetskii
  {
    /** delta_c of "slab", "cylinder" or "sphere" (reference table); throws for others. */
    double
    critical_delta(const std::string &geometry);

    /** delta of the physical parameters. */
    double
    delta(double rho, double dH, double Z, double activation_temperature, double conductivity, double size, double ambient);

    /**
     * The critical ambient temperature T_c of a body of size @p size: the
     * root of delta(T_c) = delta_c, the lower one of the two (the formula's
     * other root, near Ta, is unphysical); found by bisection on ln(delta).
     */
    double
    critical_temperature(double rho,
                         double dH,
                         double Z,
                         double activation_temperature,
                         double conductivity,
                         double size,
                         double critical_delta);
  } // namespace frank_kamenetskii
} // namespace ember
