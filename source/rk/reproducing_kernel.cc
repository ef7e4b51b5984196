#include <ember/rk/reproducing_kernel.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace ember
{
  namespace rk
  {
    template <int dim>
    ReproducingKernel<dim>::ReproducingKernel(const unsigned int order,
                                              const Kernel       kernel,
                                              const Support      support)
      : polynomial_order(order)
      , kernel(kernel)
      , support(support)
      , n_terms(order == 1 ? dim + 1 : (dim + 1) * (dim + 2) / 2)
    {
      if (order != 1 && order != 2)
        throw std::logic_error("reproducing kernel order must be 1 or 2");
    }

    template <int dim>
    unsigned int
    ReproducingKernel<dim>::n_monomials() const
    {
      return n_terms;
    }

    template <int dim>
    unsigned int
    ReproducingKernel<dim>::order() const
    {
      return polynomial_order;
    }

    template <int dim>
    void
    ReproducingKernel<dim>::monomials(const dealii::Tensor<1, dim> &z,
                                      double *                      H,
                                      dealii::Tensor<1, dim> *      dH) const
    {
      // Ordering: 1, z_0 .. z_{dim-1}, then z_i z_j for i <= j.
      H[0] = 1;
      if (dH)
        dH[0] = dealii::Tensor<1, dim>();
      for (unsigned int d = 0; d < dim; ++d)
        {
          H[1 + d] = z[d];
          if (dH)
            {
              dH[1 + d]    = dealii::Tensor<1, dim>();
              dH[1 + d][d] = 1;
            }
        }
      if (polynomial_order == 2)
        {
          unsigned int k = dim + 1;
          for (unsigned int i = 0; i < dim; ++i)
            for (unsigned int j = i; j < dim; ++j, ++k)
              {
                H[k] = z[i] * z[j];
                if (dH)
                  {
                    dH[k] = dealii::Tensor<1, dim>();
                    dH[k][i] += z[j];
                    dH[k][j] += z[i];
                  }
              }
        }
    }

    template <int dim>
    void
    ReproducingKernel<dim>::window(const Neighbor<dim> &   n,
                                   double &                value,
                                   dealii::Tensor<1, dim> &gradient) const
    {
      if (support == Support::spherical)
        {
          double phi, dphi;
          kernel.value_and_derivative(n.distance / n.support, phi, dphi);
          value    = phi;
          gradient = (dphi / n.support) * n.distance_gradient;
          return;
        }
      // Tensor product of 1D windows in |x_d - x_Id| / a.
      double phi[dim], dphi[dim];
      value = 1;
      for (unsigned int d = 0; d < dim; ++d)
        {
          const double z = std::abs(n.offset[d]) / n.support;
          kernel.value_and_derivative(z, phi[d], dphi[d]);
          dphi[d] *= (n.offset[d] >= 0 ? 1.0 : -1.0) / n.support;
          value *= phi[d];
        }
      for (unsigned int d = 0; d < dim; ++d)
        {
          double g = dphi[d];
          for (unsigned int e = 0; e < dim; ++e)
            if (e != d)
              g *= phi[e];
          gradient[d] = g;
        }
    }

    namespace
    {
      /**
       * The Cholesky factor L L^T of the moment matrix (m x m, its lower
       * triangle given), with solves; the ratio of the smallest to the
       * largest pivot tells how well conditioned it is.
       */
      struct MomentFactor
      {
        double       L[max_monomials][max_monomials];
        unsigned int m;

        /** Factor @p M in place of L; returns smallest / largest pivot, 0 if not positive definite. */
        double
        factor(const double (&M)[max_monomials][max_monomials], const unsigned int size)
        {
          m = size;
          for (unsigned int i = 0; i < m; ++i)
            for (unsigned int j = 0; j <= i; ++j)
              L[i][j] = M[i][j];
          double largest_pivot = 0, smallest_pivot = std::numeric_limits<double>::max();
          for (unsigned int j = 0; j < m; ++j)
            {
              double d = L[j][j];
              for (unsigned int k = 0; k < j; ++k)
                d -= L[j][k] * L[j][k];
              largest_pivot  = std::max(largest_pivot, std::abs(L[j][j]));
              smallest_pivot = std::min(smallest_pivot, d);
              if (!(d > 1e-14 * largest_pivot))
                return 0;
              L[j][j] = std::sqrt(d);
              for (unsigned int i = j + 1; i < m; ++i)
                {
                  double v = L[i][j];
                  for (unsigned int k = 0; k < j; ++k)
                    v -= L[i][k] * L[j][k];
                  L[i][j] = v / L[j][j];
                }
            }
          return smallest_pivot / largest_pivot;
        }

        /** x = M^-1 x. */
        void
        solve(double *x) const
        {
          for (unsigned int i = 0; i < m; ++i)
            {
              for (unsigned int k = 0; k < i; ++k)
                x[i] -= L[i][k] * x[k];
              x[i] /= L[i][i];
            }
          for (int i = m - 1; i >= 0; --i)
            {
              for (unsigned int k = i + 1; k < m; ++k)
                x[i] -= L[k][i] * x[k];
              x[i] /= L[i][i];
            }
        }
      };
    } // namespace

    template <int dim>
    double
    ReproducingKernel<dim>::evaluate(const std::vector<Neighbor<dim>> &    neighbors,
                                     std::vector<double> &                 values,
                                     std::vector<dealii::Tensor<1, dim>> &gradients) const
    {
      const unsigned int m = n_terms;
      const unsigned int n = neighbors.size();
      double             s = 0;
      for (const auto &nb : neighbors)
        s = std::max(s, nb.support);
      if (n == 0 || s == 0)
        return 0;

      // Windows and scaled monomials of every neighbour, and the moment matrix.
      thread_local std::vector<double>                                             phi;
      thread_local std::vector<dealii::Tensor<1, dim>>                             grad_phi;
      thread_local std::vector<std::array<double, max_monomials>>                 H;
      thread_local std::vector<std::array<dealii::Tensor<1, dim>, max_monomials>> dH;
      phi.resize(n);
      grad_phi.resize(n);
      H.resize(n);
      dH.resize(n);
      double M[max_monomials][max_monomials] = {};
      for (unsigned int J = 0; J < n; ++J)
        {
          window(neighbors[J], phi[J], grad_phi[J]);
          monomials(neighbors[J].offset / s, H[J].data(), dH[J].data());
          for (unsigned int a = 0; a < m; ++a)
            dH[J][a] /= s; // derivative with respect to x, not z
          if (phi[J] == 0)
            continue;
          for (unsigned int a = 0; a < m; ++a)
            for (unsigned int b = 0; b <= a; ++b)
              M[a][b] += H[J][a] * H[J][b] * phi[J];
        }
      MomentFactor factor;
      const double rcond = factor.factor(M, m);
      if (rcond == 0)
        return 0;

      // b = M^-1 H(0), H(0) = e_0; then d_k b = -M^-1 (d_k M) b, with (d_k M) b
      // accumulated without forming d_k M.
      double b[max_monomials] = {};
      b[0]                    = 1;
      factor.solve(b);
      double db[dim][max_monomials] = {};
      for (unsigned int J = 0; J < n; ++J)
        {
          if (phi[J] == 0 && grad_phi[J].norm_square() == 0)
            continue;
          double Hb = 0;
          for (unsigned int a = 0; a < m; ++a)
            Hb += H[J][a] * b[a];
          for (unsigned int k = 0; k < dim; ++k)
            {
              double dHb = 0;
              for (unsigned int a = 0; a < m; ++a)
                dHb += dH[J][a][k] * b[a];
              for (unsigned int a = 0; a < m; ++a)
                db[k][a] += (dH[J][a][k] * Hb + H[J][a] * dHb) * phi[J] + H[J][a] * Hb * grad_phi[J][k];
            }
        }
      for (unsigned int k = 0; k < dim; ++k)
        {
          for (unsigned int a = 0; a < m; ++a)
            db[k][a] = -db[k][a];
          factor.solve(db[k]);
        }

      // Psi_J = H_J . b phi_J and its exact gradient.
      values.resize(n);
      gradients.resize(n);
      for (unsigned int J = 0; J < n; ++J)
        {
          double Hb = 0;
          for (unsigned int a = 0; a < m; ++a)
            Hb += H[J][a] * b[a];
          values[J] = Hb * phi[J];
          for (unsigned int k = 0; k < dim; ++k)
            {
              double dbH = 0, bdH = 0;
              for (unsigned int a = 0; a < m; ++a)
                {
                  dbH += db[k][a] * H[J][a];
                  bdH += b[a] * dH[J][a][k];
                }
              gradients[J][k] = (dbH + bdH) * phi[J] + Hb * grad_phi[J][k];
            }
        }
      return rcond;
    }

    template class ReproducingKernel<1>;
    template class ReproducingKernel<2>;
    template class ReproducingKernel<3>;
  } // namespace rk
} // namespace ember
