#pragma once

#include <algorithm>
#include <cmath>

namespace ember
{
  /**
   * The energies of an explicit dynamics run (J; per radian times 2 pi in
   * axisymmetry, per unit thickness in plane strain). Conservation says
   *
   *   kinetic + stored + dissipated - external_work = kinetic_0 + stored_0,
   *
   * with external_work the work of every boundary force (tractions,
   * prescribed-velocity reactions, penalty forces, wall contact) accumulated
   * by the trapezoidal rule over each step, as Belytschko, Liu & Moran
   * (Nonlinear Finite Elements for Continua and Structures, 2000, sec. 6.2.3)
   * recommend for central differences.
   */
  struct EnergyAccount
  {
    double kinetic       = 0;
    double stored        = 0;
    double dissipated    = 0;
    double external_work = 0;
    double initial_total = 0;

    double
    total() const
    {
      return kinetic + stored + dissipated - external_work;
    }

    /** |total - initial| relative to the largest energy in play (0 while nothing moves). */
    double
    relative_balance_error() const
    {
      const double scale =
        std::max({std::abs(kinetic), std::abs(stored) + std::abs(dissipated), std::abs(external_work),
                  std::abs(initial_total)});
      return scale > 0 ? std::abs(total() - initial_total) / scale : 0.0;
    }
  };
} // namespace ember
