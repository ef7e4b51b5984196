#pragma once

#include <deal.II/base/point.h>

#include <cmath>
#include <cstdint>

namespace ember
{
  /**
   * Pseudo-random numbers that depend on a place only: the state of a
   * SplitMix64 generator seeded with @p seed and the point's coordinates
   * rounded to 1e-12 (so that round-off cannot tell two partitions or
   * numberings apart). Used where a run must be the same on any number of
   * ranks: the CRK jitter, the start vector of the stable-step estimate.
   */
  class SiteHash
  {
  public:
    template <int dim>
    SiteHash(const dealii::Point<dim> &site, const std::uint64_t seed)
      : state(0x9E3779B97F4A7C15ull * (seed + 1))
    {
      for (unsigned int d = 0; d < dim; ++d)
        state ^= static_cast<std::uint64_t>(std::llround(site[d] * 1e12)) + 0x9E3779B97F4A7C15ull + (state << 6) +
                 (state >> 2);
    }

    /** The next number, uniform in [-1, 1). */
    double
    next()
    {
      state += 0x9E3779B97F4A7C15ull;
      std::uint64_t x = state;
      x               = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
      x               = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
      x ^= x >> 31;
      return 2.0 * static_cast<double>(x >> 11) / static_cast<double>(1ull << 53) - 1.0;
    }

  private:
    std::uint64_t state;
  };
} // namespace ember
