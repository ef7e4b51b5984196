#pragma once

#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/base/tensor.h>

#include <array>

namespace ember
{
  /** Eigenvalues (in no particular order) and orthonormal eigenvectors of a symmetric 3x3 tensor. */
  struct SymmetricEigenpairs
  {
    std::array<double, 3>               values;
    std::array<dealii::Tensor<1, 3>, 3> vectors;
  };

  /**
   * The spectral decomposition of a symmetric 3x3 tensor, accurate to
   * round-off (|A - sum_k l_k v_k v_k^T| and |V^T V - I| near 1e-16 |A|)
   * for every spectrum, equal and nearly equal eigenvalues included, at about
   * half the cost of Jacobi rotations.
   *
   * The idea is that of Scherzinger & Dohrmann (Comput. Methods Appl. Mech.
   * Engrg. 197, 2008): the eigenvalue of the deviator farthest from the other
   * two comes from the invariants, and its eigenvector is well defined
   * however close the other two are (the shifted deviator has rank two with
   * non-zero eigenvalues at least 0.87 sqrt(J2) apart from zero); the two
   * remaining pairs then come from the 2x2 problem in the orthogonal plane,
   * which one Jacobi rotation solves exactly.
   */
  SymmetricEigenpairs
  symmetric_eigenpairs(const dealii::SymmetricTensor<2, 3> &A);

  /**
   * The smallest eigenvalue of a symmetric 3x3 tensor from its invariants,
   * about three times cheaper than the full decomposition and real for
   * (nearly) isotropic tensors. Accurate to round-off of |A| unless the two
   * largest eigenvalues nearly coincide, where the acos of the Lode angle
   * leaves about 1e-8 |A|: enough for a stable time step, not for stresses.
   */
  double
  smallest_eigenvalue(const dealii::SymmetricTensor<2, 3> &A);
} // namespace ember
