#pragma once

#include <deal.II/base/function.h>
#include <deal.II/lac/petsc_vector.h>

namespace ember
{
  template <int dim>
  class Basis;
  template <int dim>
  class Domain;

  /** Errors of a computed field against an exact solution. */
  struct ErrorNorms
  {
    double L2   = 0;
    double H1   = 0; ///< the H1 seminorm, || grad(u - u_h) ||_L2
    double Linf = 0; ///< maximum over the error quadrature points
    bool   valid = false;
  };

  /**
   * Errors of the reconstructed field u^h = sum_i c_i phi_i (not of the
   * coefficients, which for RK bases are not point values) against @p exact,
   * integrated with a Gauss rule of the basis' order plus @p extra_points
   * per direction. @p coefficients must hold the locally relevant entries.
   */
  template <int dim>
  ErrorNorms
  compute_error_norms(const Basis<dim> &                        basis,
                      const Domain<dim> &                       domain,
                      const dealii::PETScWrappers::MPI::Vector &coefficients,
                      const dealii::Function<dim> &             exact,
                      unsigned int                              extra_points = 3);
} // namespace ember
