#pragma once

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <ember/rk/kernel.h>

#include <vector>

namespace ember
{
  namespace rk
  {
    /** One particle as seen from an evaluation point x. */
    template <int dim>
    struct Neighbor
    {
      /** x - x_I. */
      dealii::Tensor<1, dim> offset;
      /** Support size a_I. */
      double support;
      /** The distance r_I(x) the window is evaluated at (Euclidean or in-domain). */
      double distance;
      /** grad r_I(x). */
      dealii::Tensor<1, dim> distance_gradient;
    };

    /**
     * Reproducing kernel shape functions
     *   Psi_I(x) = H(0)^T M(x)^{-1} H((x - x_I)/s) phi_I(x),
     *   M(x)     = sum_J H((x - x_J)/s) H((x - x_J)/s)^T phi_J(x),
     * with H the complete monomials of degree <= order (1 linear, 2 quadratic)
     * and exact gradients from d(M^-1) = -M^-1 dM M^-1. The scale s (the
     * largest support among the neighbours) only conditions M: Psi does not
     * depend on it. By construction sum_I Psi_I(x) p(x_I) = p(x) for every
     * monomial p of H wherever M is invertible, whatever the window's
     * distance measure.
     */
    template <int dim>
    class ReproducingKernel
    {
    public:
      /** Window shapes: spherical phi(r/a), or tensor product prod_d phi(|x_d - x_Id|/a). */
      enum class Support
      {
        spherical,
        tensor_product
      };

      ReproducingKernel(unsigned int order, Kernel kernel, Support support);

      /** Number of monomials in H. */
      unsigned int
      n_monomials() const;

      unsigned int
      order() const;

      /** phi_I(x) and its gradient for one neighbour. */
      void
      window(const Neighbor<dim> &neighbor, double &value, dealii::Tensor<1, dim> &gradient) const;

      /**
       * Values and gradients of Psi_I at x for the given neighbours (all
       * particles whose window may be nonzero at x). Returns the reciprocal
       * condition estimate of M (ratio of smallest to largest squared
       * Cholesky pivot); 0 means M is singular and the outputs are not set.
       */
      double
      evaluate(const std::vector<Neighbor<dim>> &    neighbors,
               std::vector<double> &                 values,
               std::vector<dealii::Tensor<1, dim>> &gradients) const;

      /** The monomials H(z) and their z-derivatives (for VCI and tests). */
      void
      monomials(const dealii::Tensor<1, dim> &z,
                double *                      H,
                dealii::Tensor<1, dim> *      dH_dz) const;

    private:
      unsigned int polynomial_order;
      Kernel       kernel;
      Support      support;
      unsigned int n_terms;
    };

    /** Largest number of monomials (quadratic in 3D). */
    constexpr unsigned int max_monomials = 10;
  } // namespace rk
} // namespace ember
