// Small helpers shared by the material unit tests: pass/fail bookkeeping and
// the tensors the checks need.
#pragma once

#include <deal.II/base/tensor.h>

#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <string>

namespace material_tests
{
  /** Number of failed checks; main() returns 1 unless it is 0. */
  inline int failures = 0;

  /** Print "what: yes" or "what: no" (and count the failure). */
  inline void
  check(const bool holds, const std::string &what)
  {
    std::printf("%s: %s\n", what.c_str(), holds ? "yes" : "no");
    if (!holds)
      ++failures;
  }

  /** Check error < bound and print it as "what error < bound: yes". */
  inline void
  check_error(const double error, const double bound, const std::string &what)
  {
    char text[256];
    std::snprintf(text, sizeof(text), "%s error < %.0e", what.c_str(), bound);
    check(error < bound, text);
    // Round-off sized errors vary between compilers, so the expected output
    // holds the verdict only; MATERIAL_TESTS_VERBOSE=1 prints every error.
    if (!(error < bound) || std::getenv("MATERIAL_TESTS_VERBOSE"))
      std::printf("  (measured %.3e)\n", error);
  }

  /** Rotation by @p angle about the unit @p axis (Rodrigues' formula). */
  inline dealii::Tensor<2, 3>
  rotation(dealii::Tensor<1, 3> axis, const double angle)
  {
    axis /= axis.norm();
    dealii::Tensor<2, 3> K, R;
    K[0][1] = -axis[2];
    K[0][2] = axis[1];
    K[1][0] = axis[2];
    K[1][2] = -axis[0];
    K[2][0] = -axis[1];
    K[2][1] = axis[0];
    for (unsigned int i = 0; i < 3; ++i)
      R[i][i] = 1;
    return R + std::sin(angle) * K + (1 - std::cos(angle)) * K * K;
  }

  inline dealii::Tensor<2, 3>
  diagonal(const double a, const double b, const double c)
  {
    dealii::Tensor<2, 3> D;
    D[0][0] = a;
    D[1][1] = b;
    D[2][2] = c;
    return D;
  }

  inline dealii::Tensor<2, 3>
  identity()
  {
    return diagonal(1, 1, 1);
  }

  /** |a - b| / |b| (Frobenius norms), or |a - b| if b = 0. */
  inline double
  relative_difference(const dealii::Tensor<2, 3> &a, const dealii::Tensor<2, 3> &b)
  {
    const double scale = b.norm();
    return scale > 0 ? (a - b).norm() / scale : (a - b).norm();
  }
} // namespace material_tests
