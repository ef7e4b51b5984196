#pragma once

#include <string>

namespace ember
{
  namespace rk
  {
    /**
     * A window function phi(z) of the normalized distance z = r / a, with
     * support z < 1: the cubic B-spline (C2) or the quintic B-spline (C4).
     * Values are not normalized: the reproducing correction makes the
     * kernel's scale irrelevant.
     */
    class Kernel
    {
    public:
      enum class Type
      {
        cubic_spline,
        quintic_spline
      };

      explicit Kernel(Type type);

      /** "cubic spline" or "quintic spline" (the parameter's spelling). */
      static Type
      from_name(const std::string &name);

      /** phi(z) for z >= 0; zero for z >= 1. */
      double
      value(double z) const;

      /** phi(z) and d phi / dz at once. */
      void
      value_and_derivative(double z, double &value, double &derivative) const;

    private:
      Type type;
    };
  } // namespace rk
} // namespace ember
