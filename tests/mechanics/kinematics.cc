// Kinematics of the mechanics solver: the smallest in-plane principal stretch
// that sets the CFL length (against closed forms, and where
// dealii::eigenvalues' discriminant goes negative by round-off), the
// embedded deformation gradient of plane strain and axisymmetry, and the
// mean-dilatation stresses of a homogeneous deformation; the symmetric
// eigen-solver of the Hencky models against Jacobi rotations on every kind of
// spectrum (distinct, two or three equal, nearly equal down to round-off,
// a small deviator on a large mean).

#include <deal.II/base/symmetric_tensor.h>

#include <ember/base/symmetric_eigen.h>
#include <ember/physics/mechanics/kinematics.h>

#include "../materials/material_test_tools.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <iostream>
#include <vector>

using namespace ember;
using dealii::Tensor;

namespace
{
  std::ostream &out        = std::cout;
  bool          all_passed = true;

  void
  check(const bool passed, const std::string &what)
  {
    out << (passed ? "passed: " : "FAILED: ") << what << std::endl;
    all_passed = all_passed && passed;
  }

  Tensor<2, 3>
  identity()
  {
    Tensor<2, 3> F;
    for (unsigned int i = 0; i < 3; ++i)
      F[i][i] = 1;
    return F;
  }

  /** R(theta) U with U = diag(a, b, c): principal stretches a, b, c. */
  Tensor<2, 3>
  rotated_stretch(const double theta, const double a, const double b, const double c)
  {
    Tensor<2, 3> R = identity(), U;
    R[0][0] = R[1][1] = std::cos(theta);
    R[0][1]           = -std::sin(theta);
    R[1][0]           = std::sin(theta);
    U[0][0]           = a;
    U[1][1]           = b;
    U[2][2]           = c;
    return R * U;
  }

  /** A rotation about an axis drawn from @p seed. */
  Tensor<2, 3>
  rotation(const unsigned int seed)
  {
    Tensor<1, 3> axis;
    for (unsigned int d = 0; d < 3; ++d)
      axis[d] = std::sin(1.3 * seed + 2.1 * d + 0.4);
    return material_tests::rotation(axis, 3.0 * std::sin(0.7 * seed + 1.0));
  }

  /** Worst relative reconstruction, orthonormality and eigenvalue errors over one class of spectra. */
  struct EigenErrors
  {
    double reconstruction = 0, orthonormality = 0, eigenvalue = 0, smallest = 0;
  };

  void
  add_eigen_errors(const dealii::SymmetricTensor<2, 3> &A, EigenErrors &errors)
  {
    const SymmetricEigenpairs e     = symmetric_eigenpairs(A);
    // The largest entry, not |A|, whose squares underflow for entries of 1e-200.
    double scale = 1e-300;
    for (unsigned int i = 0; i < 3; ++i)
      for (unsigned int j = 0; j < 3; ++j)
        scale = std::max(scale, std::abs(A[i][j]));
    Tensor<2, 3>              R;
    for (unsigned int k = 0; k < 3; ++k)
      R += e.values[k] * dealii::outer_product(e.vectors[k], e.vectors[k]);
    errors.reconstruction = std::max(errors.reconstruction, (R - Tensor<2, 3>(A)).norm() / scale);
    for (unsigned int a = 0; a < 3; ++a)
      for (unsigned int b = 0; b < 3; ++b)
        errors.orthonormality =
          std::max(errors.orthonormality, std::abs(e.vectors[a] * e.vectors[b] - (a == b ? 1.0 : 0.0)));
    std::array<double, 3> values = e.values;
    std::sort(values.begin(), values.end(), std::greater<double>());
    const auto reference = dealii::eigenvectors(A, dealii::SymmetricTensorEigenvectorMethod::jacobi);
    for (unsigned int k = 0; k < 3; ++k)
      errors.eigenvalue = std::max(errors.eigenvalue, std::abs(values[k] - reference[k].first) / scale);
    errors.smallest = std::max(errors.smallest, std::abs(smallest_eigenvalue(A) - reference[2].first) / scale);
  }

  /** Q diag(l) Q^T over 2000 rotations Q, for spectra l = spectrum(k). */
  template <typename Spectrum>
  void
  check_eigen_class(const std::string &name, const Spectrum &spectrum)
  {
    EigenErrors errors;
    for (unsigned int k = 0; k < 2000; ++k)
      {
        const std::array<double, 3> l = spectrum(k);
        Tensor<2, 3>                L;
        for (unsigned int d = 0; d < 3; ++d)
          L[d][d] = l[d];
        const Tensor<2, 3> Q = rotation(k);
        add_eigen_errors(dealii::symmetrize(Q * L * dealii::transpose(Q)), errors);
      }
    check(errors.reconstruction < 1e-14 && errors.orthonormality < 1e-14 && errors.eigenvalue < 1e-14,
          "eigen-solver, " + name + ": |A - V L V^T|, |V^T V - I| and the eigenvalues against Jacobi rotations "
          "within 1e-14 |A|");
    // The invariants-only smallest eigenvalue is as good unless it is one of
    // a nearly equal pair, where acos loses half the digits: ample for a
    // stable step.
    check(errors.smallest < 1e-8, "  the smallest eigenvalue from the invariants within 1e-8 |A|");
  }

  void
  check_eigen_solver()
  {
    auto wave = [](const unsigned int k, const double phase) { return std::sin(0.37 * k + phase); };
    check_eigen_class("distinct", [&](unsigned int k) {
      return std::array<double, 3>{{1 + wave(k, 0), 2 + wave(k, 1), -1 + wave(k, 2)}};
    });
    check_eigen_class("two equal (uniaxial)", [&](unsigned int k) {
      return std::array<double, 3>{{1 + wave(k, 0), 0.5, 0.5}};
    });
    check_eigen_class("nearly equal, gaps 1e-16 to 1e-1", [&](unsigned int k) {
      const double gap = std::pow(10.0, -1.0 - 15.0 * (k % 101) / 100.0);
      return std::array<double, 3>{{0.8, 0.8 + gap, 1.3 + wave(k, 1)}};
    });
    check_eigen_class("three nearly equal", [&](unsigned int k) {
      const double gap = std::pow(10.0, -4.0 - 12.0 * (k % 53) / 52.0);
      return std::array<double, 3>{{1, 1 + gap * wave(k, 0), 1 + gap * wave(k, 3)}};
    });
    check_eigen_class("small deviator on a large mean (an elastic b_e)", [&](unsigned int k) {
      return std::array<double, 3>{{1 + 1e-6 * wave(k, 0), 1 + 1e-6 * wave(k, 1), 1 + 1e-6 * wave(k, 2)}};
    });
    EigenErrors errors;
    add_eigen_errors(dealii::SymmetricTensor<2, 3>(), errors);
    add_eigen_errors(dealii::unit_symmetric_tensor<3>(), errors);
    check(errors.reconstruction == 0 && errors.eigenvalue == 0, "eigen-solver: 0 and I exactly");

    // The stress of a point a wave has not reached is tiny (1e-307 Pa in a
    // 300 x 300 CRK run): the invariants, cubes of the entries, underflow.
    for (const double size : {1e-110, 1e-200, 1e-300, 1e150})
      {
        std::ostringstream name;
        name << "entries of " << size;
        check_eigen_class(name.str(), [&](unsigned int k) {
          return std::array<double, 3>{{size * (1 + wave(k, 0)), size * (2 + wave(k, 1)), size * (-1 + wave(k, 2))}};
        });
      }
    // Down to subnormal entries (4e-310, whose reciprocal overflows).
    for (const double tau : {1e-307, 4e-310})
      {
        dealii::SymmetricTensor<2, 3> shear;
        shear[0][1]       = tau;
        const double low  = smallest_eigenvalue(shear), high = -smallest_eigenvalue(-shear);
        const auto   pairs = symmetric_eigenpairs(shear);
        std::ostringstream name;
        name << "eigen-solver: a shear of " << tau << " has the eigenvalues -tau, 0, tau";
        check(std::abs(low + tau) <= 1e-3 * tau && std::abs(high - tau) <= 1e-3 * tau &&
                std::abs(*std::min_element(pairs.values.begin(), pairs.values.end()) + tau) <= 1e-3 * tau,
              name.str());
      }
  }
} // namespace

int
main()
{
  out << std::setprecision(6);

  // Closed forms: the stretches of R U are those of U.
  const double s2 = smallest_principal_stretch<2>(rotated_stretch(0.7, 1.3, 0.6, 2.0));
  check(std::abs(s2 - 0.6) < 1e-14, "2d: smallest stretch of R diag(1.3, 0.6) is 0.6");
  const double s3 = smallest_principal_stretch<3>(rotated_stretch(0.7, 1.3, 0.9, 0.4));
  check(std::abs(s3 - 0.4) < 1e-12, "3d: smallest stretch of R diag(1.3, 0.9, 0.4) is 0.4");

  // Nearly undeformed points, F = I + G with |G| from 1e-8 down to 1e-16 (the
  // material ahead of a wave): C = F^T F is nearly isotropic, and the
  // characteristic polynomial's discriminant tr^2 - 4 det, the difference of
  // two numbers near 4, comes out negative by round-off in some of them (its
  // square root, the textbook formula's, would be NaN: the hazard the helper
  // avoids, whatever a library does with such C).
  unsigned int negative_discriminant = 0, wrong_here = 0;
  for (int k = 0; k < 4000; ++k)
    {
      const double scale = std::pow(10.0, -8.0 - 8.0 * (k % 97) / 96.0);
      Tensor<2, 3> F     = identity();
      F[0][0] += scale * std::sin(1.0 + k);
      F[0][1] += scale * std::sin(2.0 + 3.0 * k);
      F[1][0] += scale * std::sin(3.0 + 5.0 * k);
      F[1][1] += scale * std::sin(4.0 + 7.0 * k);
      dealii::SymmetricTensor<2, 2> C;
      for (unsigned int i = 0; i < 2; ++i)
        for (unsigned int j = i; j < 2; ++j)
          for (unsigned int m = 0; m < 2; ++m)
            C[i][j] += F[m][i] * F[m][j];
      const double trace = C[0][0] + C[1][1];
      if (trace * trace - 4 * (C[0][0] * C[1][1] - C[0][1] * C[0][1]) < 0)
        ++negative_discriminant;
      // Reference: the smaller singular value of the 2x2 block, from
      // sigma_min = |det| / sigma_max with sigma_max^2 the larger root,
      // in the cancellation-free form.
      const double a = F[0][0], b = F[0][1], c = F[1][0], d = F[1][1];
      const double p = 0.5 * (a * a + b * b + c * c + d * d);
      const double q = std::sqrt(0.25 * std::pow((a - d) * (a + d) + (c - b) * (c + b), 2) + std::pow(a * b + c * d, 2));
      const double exact = std::abs(a * d - b * c) / std::sqrt(p + q);
      const double s     = smallest_principal_stretch<2>(F);
      if (!(std::abs(s - exact) < 1e-12))
        ++wrong_here;
    }
  check(negative_discriminant > 0,
        "nearly undeformed F, 4000 cases: tr(C)^2 - 4 det(C) < 0 by round-off in some (the hazard the helper guards against)");
  check(wrong_here == 0, "  smallest_principal_stretch is finite and equals the smaller stretch to 1e-12 in all");

  // Embedded gradients: plane strain keeps F_33 = 1, axisymmetry gives the hoop stretch.
  Tensor<2, 2> grad_u;
  grad_u[0][0] = 0.1;
  grad_u[0][1] = 0.2;
  grad_u[1][1] = -0.05;
  const auto F_plane = embedded_deformation_gradient<2>(MechanicsGeometry::plane_strain, grad_u, 0.3, 2.0);
  check(F_plane[2][2] == 1 && F_plane[0][1] == 0.2 && F_plane[1][1] == 0.95, "plane strain: F = I + grad u, F_33 = 1");
  const auto F_axi = embedded_deformation_gradient<2>(MechanicsGeometry::axisymmetric, grad_u, 0.3, 2.0);
  check(std::abs(F_axi[2][2] - 1.15) < 1e-15, "axisymmetric: F_33 = (R + u_r) / R = 1.15");

  // Mean dilatation of a homogeneous deformation: Fbar = F and P_eff = P.
  const Tensor<2, 3>              F = rotated_stretch(0.3, 1.1, 0.8, 1.05);
  const std::vector<Tensor<2, 3>> Fs(4, F);
  const std::vector<double>       W{0.1, 0.2, 0.3, 0.4};
  std::vector<Tensor<2, 3>>       F_bar;
  MeanDilatation::modified_gradients(Fs, W, 3, F_bar);
  double                          worst = 0;
  for (const auto &Fb : F_bar)
    worst = std::max(worst, (Fb - F).norm());
  check(worst < 1e-14, "mean dilatation: a homogeneous F is its own F-bar");
  Tensor<2, 3> P0;
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = 0; j < 3; ++j)
      P0[i][j] = 1.0 + i - 0.5 * j;
  std::vector<Tensor<2, 3>> P(4, P0);
  MeanDilatation::effective_stresses(Fs, F_bar, W, 3, P);
  worst = 0;
  for (const auto &Pq : P)
    worst = std::max(worst, (Pq - P0).norm());
  check(worst < 1e-13, "mean dilatation: homogeneous P_eff = P");

  check_eigen_solver();

  out << (all_passed ? "all passed" : "SOME FAILED") << std::endl;
  return all_passed ? 0 : 1;
}
