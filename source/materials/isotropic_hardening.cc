#include <ember/materials/isotropic_hardening.h>

#include <algorithm>
#include <cmath>

namespace ember
{
  IsotropicHardening
  IsotropicHardening::linear(const double initial_yield_stress, const double hardening_modulus)
  {
    IsotropicHardening law;
    law.initial_yield_stress = initial_yield_stress;
    law.hardening_modulus    = hardening_modulus;
    return law;
  }

  IsotropicHardening
  IsotropicHardening::johnson_cook(const JohnsonCookConstants &constants)
  {
    IsotropicHardening law;
    law.is_johnson_cook = true;
    law.jc              = constants;
    return law;
  }

  bool
  IsotropicHardening::rate_dependent() const
  {
    return is_johnson_cook && jc.C > 0;
  }

  double
  IsotropicHardening::flow_stress(const double eps_p,
                                  const double eps_p_rate,
                                  const double T,
                                  double *     d_eps_p,
                                  double *     d_eps_p_rate) const
  {
    if (!is_johnson_cook)
      {
        if (d_eps_p)
          *d_eps_p = hardening_modulus;
        if (d_eps_p_rate)
          *d_eps_p_rate = 0;
        return initial_yield_stress + hardening_modulus * eps_p;
      }

    const double strain_part = jc.A + jc.B * std::pow(eps_p, jc.n);
    double strain_slope;
    if (eps_p > 0)
      strain_slope = jc.B * jc.n * std::pow(eps_p, jc.n - 1);
    else if (jc.n < 1)
      strain_slope = 1e30; // unbounded for n < 1; the bracketed Newton iteration only needs a large number
    else
      strain_slope = jc.n == 1 ? jc.B : 0.0;

    const double rate_ratio = eps_p_rate / jc.reference_strain_rate;
    const double rate_part  = rate_ratio > 1 ? 1 + jc.C * std::log(rate_ratio) : 1.0;
    const double rate_slope = rate_ratio > 1 ? jc.C / eps_p_rate : 0.0;

    const double homologous = std::clamp((T - jc.reference_temperature) /
                                           (jc.melting_temperature - jc.reference_temperature),
                                         0.0,
                                         1.0);
    const double thermal_part = 1 - std::pow(homologous, jc.m);

    if (d_eps_p)
      *d_eps_p = strain_slope * rate_part * thermal_part;
    if (d_eps_p_rate)
      *d_eps_p_rate = strain_part * rate_slope * thermal_part;
    return strain_part * rate_part * thermal_part;
  }
} // namespace ember
