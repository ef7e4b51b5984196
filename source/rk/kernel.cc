#include <ember/base/input_error.h>
#include <ember/rk/kernel.h>

#include <cmath>

namespace ember
{
  namespace rk
  {
    Kernel::Kernel(const Type type)
      : type(type)
    {}

    Kernel::Type
    Kernel::from_name(const std::string &name)
    {
      if (name == "cubic spline")
        return Type::cubic_spline;
      if (name == "quintic spline")
        return Type::quintic_spline;
      throw InputError("unknown kernel '" + name + "' (cubic spline, quintic spline)");
    }

    double
    Kernel::value(const double z) const
    {
      double v, d;
      value_and_derivative(z, v, d);
      return v;
    }

    void
    Kernel::value_and_derivative(const double z, double &value, double &derivative) const
    {
      value      = 0;
      derivative = 0;
      if (z >= 1)
        return;
      switch (type)
        {
          case Type::cubic_spline:
            if (z <= 0.5)
              {
                value      = 2. / 3 - 4 * z * z + 4 * z * z * z;
                derivative = -8 * z + 12 * z * z;
              }
            else
              {
                const double s = 1 - z;
                value          = 4. / 3 * s * s * s;
                derivative     = -4 * s * s;
              }
            return;
          case Type::quintic_spline:
            {
              // The B-spline of degree 5 on the knots 0, 1/3, 2/3, 1 (in q = 3z).
              const double q = 3 * z;
              auto         add = [&](const double c, const double t) {
                if (t > 0)
                  {
                    value += c * t * t * t * t * t;
                    derivative -= 3 * 5 * c * t * t * t * t;
                  }
              };
              add(1, 3 - q);
              add(-6, 2 - q);
              add(15, 1 - q);
              return;
            }
        }
    }
  } // namespace rk
} // namespace ember
