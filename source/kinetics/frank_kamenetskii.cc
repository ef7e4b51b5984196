#include <ember/kinetics/frank_kamenetskii.h>

#include <cmath>
#include <stdexcept>

namespace ember
{
  namespace frank_kamenetskii
  {
    double
    critical_delta(const std::string &geometry)
    {
      // ../shared/reference/README.md, Frank-Kamenetskii thermal explosion.
      if (geometry == "slab")
        return 0.878458;
      if (geometry == "cylinder")
        return 2.0;
      if (geometry == "sphere")
        return 3.321992;
      throw std::invalid_argument("no critical delta for the geometry '" + geometry + "'");
    }

    double
    delta(const double rho,
          const double dH,
          const double Z,
          const double Ta,
          const double k,
          const double r,
          const double T_a)
    {
      return Ta / (T_a * T_a) * rho * dH * Z * r * r / k * std::exp(-Ta / T_a);
    }

    double
    critical_temperature(const double rho,
                         const double dH,
                         const double Z,
                         const double Ta,
                         const double k,
                         const double r,
                         const double delta_c)
    {
      // ln delta rises monotonically in T_a from 0 up to T_a = Ta/2, where
      // it peaks: bisect on [Ta/1000, Ta/2].
      auto   g    = [&](const double T) { return std::log(delta(rho, dH, Z, Ta, k, r, T)) - std::log(delta_c); };
      double low  = Ta / 1000;
      double high = Ta / 2;
      if (!(g(low) < 0 && g(high) > 0))
        throw std::invalid_argument("no critical temperature below Ta/2 for these parameters");
      for (unsigned int i = 0; i < 200 && high - low > 1e-13 * high; ++i)
        {
          const double mid = 0.5 * (low + high);
          (g(mid) < 0 ? low : high) = mid;
        }
      return 0.5 * (low + high);
    }
  } // namespace frank_kamenetskii
} // namespace ember
