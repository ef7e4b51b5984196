#include <ember/base/symmetric_eigen.h>

#include <algorithm>
#include <cmath>

namespace ember
{
  namespace
  {
    /** The mean m of the eigenvalues, the deviator D = A - m I and J2 = D : D / 2. */
    struct DeviatoricSplit
    {
      double                        mean;
      dealii::SymmetricTensor<2, 3> deviator;
      double                        J2;
    };

    DeviatoricSplit
    split(const dealii::SymmetricTensor<2, 3> &A)
    {
      DeviatoricSplit s;
      s.mean     = dealii::trace(A) / 3;
      s.deviator = A;
      for (unsigned int i = 0; i < 3; ++i)
        s.deviator[i][i] -= s.mean;
      const auto &D = s.deviator;
      s.J2 = 0.5 * (D[0][0] * D[0][0] + D[1][1] * D[1][1] + D[2][2] * D[2][2]) + D[0][1] * D[0][1] +
             D[0][2] * D[0][2] + D[1][2] * D[1][2];
      return s;
    }

    /** True when the deviator is below round-off of A (then every direction is principal). */
    bool
    isotropic(const DeviatoricSplit &s)
    {
      const double norm_squared = 3 * s.mean * s.mean + 2 * s.J2;
      return !(2 * s.J2 > 1e-32 * norm_squared);
    }

    /**
     * The Lode angle theta in [0, pi/3] and radius r = 2 sqrt(J2 / 3) of the
     * deviator: its eigenvalues are r cos(theta), r cos(theta - 2 pi/3)
     * and r cos(theta + 2 pi/3), largest to smallest.
     */
    std::pair<double, double>
    lode_angle_and_radius(const DeviatoricSplit &s)
    {
      const double ratio = 3 / s.J2;
      // The clamp keeps acos real where round-off pushes |cos 3 theta| past 1.
      const double cos_3theta = std::clamp(0.5 * dealii::determinant(s.deviator) * ratio * std::sqrt(ratio), -1.0, 1.0);
      return {std::acos(cos_3theta) / 3, 2 * std::sqrt(s.J2 / 3)};
    }

    /** A unit vector spanning the null space of the rank-two symmetric @p B. */
    dealii::Tensor<1, 3>
    null_vector(const dealii::SymmetricTensor<2, 3> &B, dealii::Tensor<1, 3> &first_row_direction)
    {
      // The longest row, then the longest part of another row orthogonal to
      // it, span the range of B; their cross product spans its null space.
      std::array<dealii::Tensor<1, 3>, 3> row;
      unsigned int                        longest = 0;
      double                              length  = -1;
      for (unsigned int i = 0; i < 3; ++i)
        {
          for (unsigned int j = 0; j < 3; ++j)
            row[i][j] = B[i][j];
          if (row[i].norm_square() > length)
            {
              length  = row[i].norm_square();
              longest = i;
            }
        }
      const dealii::Tensor<1, 3> s1 = row[longest] / std::sqrt(length);
      dealii::Tensor<1, 3>       s2;
      double                     s2_length = -1;
      for (unsigned int i = 0; i < 3; ++i)
        if (i != longest)
          {
            const dealii::Tensor<1, 3> t = row[i] - (s1 * row[i]) * s1;
            if (t.norm_square() > s2_length)
              {
                s2_length = t.norm_square();
                s2        = t;
              }
          }
      first_row_direction = s1;
      return dealii::cross_product_3d(s1, s2 / std::sqrt(s2_length));
    }
  } // namespace

  namespace
  {
    /**
     * The power of two nearest the largest entry's magnitude (0 for a zero
     * tensor): the invariants are cubes of the entries, which underflow for
     * a tensor of 1e-110 (and overflow for one of 1e110), so both functions
     * work on A / scale. A power of two divides exactly, and by ldexp: the
     * reciprocal of a subnormal scale would overflow.
     */
    int
    binary_exponent_of(const dealii::SymmetricTensor<2, 3> &A)
    {
      double largest = 0;
      for (unsigned int i = 0; i < 3; ++i)
        for (unsigned int j = i; j < 3; ++j)
          largest = std::max(largest, std::abs(A[i][j]));
      int exponent = 0;
      std::frexp(largest, &exponent);
      return exponent;
    }

    dealii::SymmetricTensor<2, 3>
    times_power_of_two(const dealii::SymmetricTensor<2, 3> &A, const int exponent)
    {
      dealii::SymmetricTensor<2, 3> B;
      for (unsigned int i = 0; i < 3; ++i)
        for (unsigned int j = i; j < 3; ++j)
          B[i][j] = std::ldexp(A[i][j], exponent);
      return B;
    }

    SymmetricEigenpairs
    eigenpairs_of_normalized(const dealii::SymmetricTensor<2, 3> &A)
    {
    SymmetricEigenpairs  result;
    const DeviatoricSplit s = split(A);
    if (isotropic(s))
      {
        for (unsigned int k = 0; k < 3; ++k)
          {
            result.values[k]     = s.mean;
            result.vectors[k]    = dealii::Tensor<1, 3>();
            result.vectors[k][k] = 1;
          }
        return result;
      }
    // The most distinct eigenvalue of D: the largest when theta < pi/6 (the
    // other two then approach each other as theta -> 0), else the smallest.
    const auto [theta, r] = lode_angle_and_radius(s);
    const double distinct = theta < M_PI / 6 ? r * std::cos(theta) : r * std::cos(theta + 2 * M_PI / 3);
    dealii::SymmetricTensor<2, 3> B = s.deviator;
    for (unsigned int i = 0; i < 3; ++i)
      B[i][i] -= distinct;
    dealii::Tensor<1, 3>       u1;
    const dealii::Tensor<1, 3> v  = null_vector(B, u1);
    const dealii::Tensor<1, 3> u2 = dealii::cross_product_3d(v, u1);

    // D restricted to the plane (u1, u2), diagonalized by one Jacobi rotation.
    const auto & D  = s.deviator;
    const double a  = u1 * (D * u1);
    const double b  = u1 * (D * u2);
    const double c  = u2 * (D * u2);
    double       t  = 0;
    if (b != 0)
      {
        const double cot_2phi = (c - a) / (2 * b);
        t = (cot_2phi >= 0 ? 1.0 : -1.0) / (std::abs(cot_2phi) + std::sqrt(cot_2phi * cot_2phi + 1));
      }
    const double cos_phi = 1 / std::sqrt(t * t + 1), sin_phi = t * cos_phi;

    // The Rayleigh quotient refines the distinct eigenvalue past the acos.
    result.values[0]  = s.mean + v * (D * v);
    result.vectors[0] = v;
    result.values[1]  = s.mean + a - t * b;
    result.vectors[1] = cos_phi * u1 - sin_phi * u2;
    result.values[2]  = s.mean + c + t * b;
    result.vectors[2] = sin_phi * u1 + cos_phi * u2;
    return result;
    }

    double
    smallest_of_normalized(const dealii::SymmetricTensor<2, 3> &A)
    {
      const DeviatoricSplit s = split(A);
      if (isotropic(s))
        return s.mean;
      const auto [theta, r] = lode_angle_and_radius(s);
      return s.mean + r * std::cos(theta + 2 * M_PI / 3);
    }
  } // namespace

  SymmetricEigenpairs
  symmetric_eigenpairs(const dealii::SymmetricTensor<2, 3> &A)
  {
    const int           exponent = binary_exponent_of(A);
    SymmetricEigenpairs result   = eigenpairs_of_normalized(times_power_of_two(A, -exponent));
    for (double &value : result.values)
      value = std::ldexp(value, exponent);
    return result;
  }

  double
  smallest_eigenvalue(const dealii::SymmetricTensor<2, 3> &A)
  {
    const int exponent = binary_exponent_of(A);
    return std::ldexp(smallest_of_normalized(times_power_of_two(A, -exponent)), exponent);
  }
} // namespace ember
