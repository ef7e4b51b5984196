// Reproducing kernel shape functions on point clouds, without a mesh:
//  - reproducing conditions sum_I Psi_I(x) p(x_I) = p(x) and
//    sum_I grad Psi_I(x) p(x_I) = grad p(x) for every monomial p of the basis
//    (partition of unity is p = 1), at random points, on regular and
//    50%-jittered clouds, 1D, 2D, 3D, linear and quadratic, both windows and
//    both support shapes: relative error at most 1e-12;
//  - gradients against central finite differences (step 1e-6): at most 1e-6;
//  - a point no particle covers enough is reported as singular.
// The program exits with status 1 if any bound is violated.

#include <ember/rk/reproducing_kernel.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

using namespace ember::rk;

namespace
{
  bool all_ok = true;

  template <int dim>
  struct Cloud
  {
    std::vector<dealii::Point<dim>> x;
    std::vector<double>             a;
  };

  // n^dim particles on [0,1]^dim with spacing h, interior ones jittered.
  template <int dim>
  Cloud<dim>
  make_cloud(const unsigned int n, const double jitter, const double c, std::mt19937 &random)
  {
    std::uniform_real_distribution<double> u(-1, 1);
    Cloud<dim>                             cloud;
    const double                           h = 1.0 / (n - 1);
    const unsigned int                     total = std::pow(n, dim);
    for (unsigned int k = 0; k < total; ++k)
      {
        dealii::Point<dim> p;
        unsigned int       rest = k;
        bool               interior = true;
        for (unsigned int d = 0; d < dim; ++d)
          {
            const unsigned int i = rest % n;
            rest /= n;
            p[d] = i * h;
            interior = interior && i > 0 && i + 1 < n;
          }
        if (interior)
          for (unsigned int d = 0; d < dim; ++d)
            p[d] += jitter * h * u(random);
        cloud.x.push_back(p);
        cloud.a.push_back(c * h);
      }
    return cloud;
  }

  template <int dim>
  std::vector<Neighbor<dim>>
  neighbors_of(const Cloud<dim> &cloud, const dealii::Point<dim> &x)
  {
    std::vector<Neighbor<dim>> n(cloud.x.size());
    for (unsigned int I = 0; I < cloud.x.size(); ++I)
      {
        n[I].offset            = x - cloud.x[I];
        n[I].support           = cloud.a[I];
        n[I].distance          = n[I].offset.norm();
        n[I].distance_gradient = n[I].distance > 0 ? n[I].offset / n[I].distance : dealii::Tensor<1, dim>();
      }
    return n;
  }

  template <int dim>
  void
  check(const unsigned int order,
        const Kernel::Type type,
        const typename ReproducingKernel<dim>::Support support,
        const double       jitter)
  {
    std::mt19937               random(17 + dim + 10 * order);
    const double               c     = order == 1 ? 2.0 : 3.0;
    const Cloud<dim>           cloud = make_cloud<dim>(dim == 3 ? 6 : (dim == 2 ? 9 : 17), jitter, c, random);
    const ReproducingKernel<dim> rk(order, Kernel(type), support);
    const unsigned int         m = rk.n_monomials();

    std::uniform_real_distribution<double> u(0, 1);
    double value_error = 0, gradient_error = 0, fd_error = 0;
    std::vector<double>                 psi, psi_plus, psi_minus;
    std::vector<dealii::Tensor<1, dim>> grad, unused;
    for (unsigned int trial = 0; trial < 50; ++trial)
      {
        dealii::Point<dim> x;
        for (unsigned int d = 0; d < dim; ++d)
          x[d] = u(random);
        if (rk.evaluate(neighbors_of(cloud, x), psi, grad) == 0)
          {
            std::printf("  unexpected singular moment matrix\n");
            all_ok = false;
            continue;
          }
        // Monomials of x (unscaled), their gradients, and the sums.
        for (unsigned int k = 0; k < m; ++k)
          {
            double                 H[max_monomials];
            dealii::Tensor<1, dim> dH[max_monomials];
            rk.monomials(x - dealii::Point<dim>(), H, dH);
            double                 sum = 0;
            dealii::Tensor<1, dim> grad_sum;
            for (unsigned int I = 0; I < cloud.x.size(); ++I)
              {
                double H_I[max_monomials];
                rk.monomials(cloud.x[I] - dealii::Point<dim>(), H_I, nullptr);
                sum += psi[I] * H_I[k];
                grad_sum += grad[I] * H_I[k];
              }
            const double scale = 1 + std::abs(H[k]);
            value_error        = std::max(value_error, std::abs(sum - H[k]) / scale);
            gradient_error     = std::max(gradient_error, (grad_sum - dH[k]).norm() / (1 + dH[k].norm()));
          }
        // Finite differences of each Psi_I.
        for (unsigned int d = 0; d < dim; ++d)
          {
            const double step = 1e-6;
            auto         xp = x, xm = x;
            xp[d] += step;
            xm[d] -= step;
            rk.evaluate(neighbors_of(cloud, xp), psi_plus, unused);
            rk.evaluate(neighbors_of(cloud, xm), psi_minus, unused);
            double largest = 0;
            for (unsigned int I = 0; I < cloud.x.size(); ++I)
              largest = std::max(largest, std::abs(grad[I][d]));
            for (unsigned int I = 0; I < cloud.x.size(); ++I)
              fd_error = std::max(fd_error,
                                  std::abs((psi_plus[I] - psi_minus[I]) / (2 * step) - grad[I][d]) / largest);
          }
      }
    const bool ok = value_error <= 1e-12 && gradient_error <= 1e-12 && fd_error <= 1e-6;
    all_ok        = all_ok && ok;
    std::printf("%dd %-9s %-14s %-14s jitter %.1f: reproduction values %s, gradients %s, "
                "finite differences %s\n",
                dim,
                order == 1 ? "linear" : "quadratic",
                type == Kernel::Type::cubic_spline ? "cubic spline" : "quintic spline",
                support == ReproducingKernel<dim>::Support::spherical ? "spherical" : "tensor product",
                jitter,
                value_error <= 1e-12 ? "<= 1e-12" : "FAILED",
                gradient_error <= 1e-12 ? "<= 1e-12" : "FAILED",
                fd_error <= 1e-6 ? "<= 1e-6" : "FAILED");
    if (!ok)
      std::printf("  errors: %.3e %.3e %.3e\n", value_error, gradient_error, fd_error);
  }

  template <int dim>
  void
  check_all()
  {
    using S = typename ReproducingKernel<dim>::Support;
    for (const unsigned int order : {1u, 2u})
      for (const double jitter : {0.0, 0.5})
        {
          check<dim>(order, Kernel::Type::cubic_spline, S::spherical, jitter);
          check<dim>(order, Kernel::Type::quintic_spline, S::spherical, jitter);
          check<dim>(order, Kernel::Type::cubic_spline, S::tensor_product, jitter);
        }
  }
} // namespace

int
main()
{
  check_all<1>();
  check_all<2>();
  check_all<3>();

  // Three particles cannot carry a linear basis in 2D at a point only they cover.
  {
    Cloud<2> cloud;
    cloud.x = {dealii::Point<2>(0, 0), dealii::Point<2>(1, 0), dealii::Point<2>(2, 0)};
    cloud.a = {1.5, 1.5, 1.5};
    const ReproducingKernel<2> rk(1, Kernel(Kernel::Type::cubic_spline), ReproducingKernel<2>::Support::spherical);
    std::vector<double>                 psi;
    std::vector<dealii::Tensor<1, 2>> grad;
    const double rcond = rk.evaluate(neighbors_of(cloud, dealii::Point<2>(1, 0.1)), psi, grad);
    std::printf("collinear particles: moment matrix %s\n", rcond < 1e-12 ? "detected as singular" : "NOT DETECTED");
    all_ok = all_ok && rcond < 1e-12;
  }
  std::printf("%s\n", all_ok ? "all checks passed" : "SOME CHECKS FAILED");
  return all_ok ? 0 : 1;
}
