#include <deal.II/base/symmetric_tensor.h>

#include <ember/base/symmetric_eigen.h>
#include <ember/physics/mechanics/kinematics.h>

#include <cmath>

namespace ember
{
  template <int dim>
  dealii::Tensor<2, 3>
  embedded_deformation_gradient(const MechanicsGeometry       geometry,
                                const dealii::Tensor<2, dim> &grad_u,
                                const double                  u_r,
                                const double                  R)
  {
    dealii::Tensor<2, 3> F;
    for (unsigned int i = 0; i < 3; ++i)
      F[i][i] = 1;
    for (unsigned int i = 0; i < dim; ++i)
      for (unsigned int j = 0; j < dim; ++j)
        F[i][j] += grad_u[i][j];
    if (geometry == MechanicsGeometry::axisymmetric)
      // On the axis (a particle's point under nodal integration) u_r / R
      // is its limit d u_r / dR: the hoop stretch equals the radial one.
      F[2][2] = R > 0 ? 1 + u_r / R : 1 + grad_u[0][0];
    return F;
  }

  template <int dim>
  double
  smallest_principal_stretch(const dealii::Tensor<2, 3> &F)
  {
    dealii::SymmetricTensor<2, dim> C;
    for (unsigned int i = 0; i < dim; ++i)
      for (unsigned int j = i; j < dim; ++j)
        for (unsigned int k = 0; k < dim; ++k)
          C[i][j] += F[k][i] * F[k][j];
    double smallest;
    if constexpr (dim == 2)
      {
        // lambda = mean -+ radius of Mohr's circle: no cancellation in tr^2 - 4 det.
        const double mean   = 0.5 * (C[0][0] + C[1][1]);
        const double half   = 0.5 * (C[0][0] - C[1][1]);
        const double radius = std::sqrt(half * half + C[0][1] * C[0][1]);
        smallest            = mean - radius;
      }
    else
      {
        // From the invariants: the stable step needs no eigenvectors.
        smallest = smallest_eigenvalue(C);
      }
    return std::sqrt(std::max(smallest, 0.0));
  }

  template double
  smallest_principal_stretch<2>(const dealii::Tensor<2, 3> &);
  template double
  smallest_principal_stretch<3>(const dealii::Tensor<2, 3> &);

  double
  largest_principal_stretch(const dealii::Tensor<2, 3> &K)
  {
    return std::sqrt(dealii::eigenvalues(dealii::symmetrize(dealii::transpose(K) * K))[0]);
  }

  namespace
  {
    /** x^(1/m) for m = 2 or 3, without the cost of pow. */
    double
    root(const double x, const unsigned int m)
    {
      return m == 3 ? std::cbrt(x) : std::sqrt(x);
    }
  } // namespace

  void
  MeanDilatation::modified_gradients(const std::vector<dealii::Tensor<2, 3>> &F,
                                     const std::vector<double> &              weights,
                                     const unsigned int                       m,
                                     std::vector<dealii::Tensor<2, 3>> &      F_bar)
  {
    double volume = 0, deformed_volume = 0;
    for (unsigned int q = 0; q < F.size(); ++q)
      {
        volume += weights[q];
        deformed_volume += weights[q] * dealii::determinant(F[q]);
      }
    const double J_bar = deformed_volume / volume;
    F_bar.resize(F.size());
    for (unsigned int q = 0; q < F.size(); ++q)
      {
        const double a = root(J_bar / dealii::determinant(F[q]), m);
        F_bar[q]       = F[q];
        for (unsigned int i = 0; i < m; ++i)
          for (unsigned int j = 0; j < m; ++j)
            F_bar[q][i][j] *= a;
      }
  }

  void
  MeanDilatation::effective_stresses(const std::vector<dealii::Tensor<2, 3>> &F,
                                     const std::vector<dealii::Tensor<2, 3>> &F_bar,
                                     const std::vector<double> &              weights,
                                     const unsigned int                       m,
                                     std::vector<dealii::Tensor<2, 3>> &      P)
  {
    // The in-plane contraction A : B over the first m directions.
    auto contract = [m](const dealii::Tensor<2, 3> &A, const dealii::Tensor<2, 3> &B) {
      double c = 0;
      for (unsigned int i = 0; i < m; ++i)
        for (unsigned int j = 0; j < m; ++j)
          c += A[i][j] * B[i][j];
      return c;
    };
    const unsigned int  n = F.size();
    std::vector<double> s(n), J(n);
    double              S = 0, weighted_J = 0;
    for (unsigned int q = 0; q < n; ++q)
      {
        J[q] = dealii::determinant(F[q]);
        s[q] = contract(P[q], F_bar[q]);
        S += weights[q] * s[q];
        weighted_J += weights[q] * J[q];
      }
    for (unsigned int q = 0; q < n; ++q)
      {
        // Jbar = det Fbar (the scaling leaves det Fbar = a^m J = Jbar).
        const double               a       = root(dealii::determinant(F_bar[q]) / J[q], m);
        const dealii::Tensor<2, 3> F_inv_T = dealii::transpose(dealii::invert(F[q]));
        P[q] = a * P[q] + (S * J[q] / weighted_J - s[q]) / m * F_inv_T;
      }
  }

  template dealii::Tensor<2, 3>
  embedded_deformation_gradient<2>(MechanicsGeometry, const dealii::Tensor<2, 2> &, double, double);
  template dealii::Tensor<2, 3>
  embedded_deformation_gradient<3>(MechanicsGeometry, const dealii::Tensor<2, 3> &, double, double);
} // namespace ember
