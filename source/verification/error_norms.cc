#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>

#include <ember/discretization/basis.h>
#include <ember/geometry/domain.h>
#include <ember/verification/error_norms.h>

#include <cmath>

namespace ember
{
  template <int dim>
  ErrorNorms
  compute_error_norms(const Basis<dim> &                        basis,
                      const Domain<dim> &                       domain,
                      const dealii::PETScWrappers::MPI::Vector &coefficients,
                      const dealii::Function<dim> &             exact,
                      const unsigned int                        extra_points)
  {
    const unsigned int n_1d =
      static_cast<unsigned int>(std::round(std::pow(basis.cell_quadrature().size(), 1.0 / dim)));
    const dealii::QGauss<dim> quadrature(n_1d + extra_points);

    double         l2_squared = 0, h1_squared = 0, linf = 0;
    ShapeData<dim> data;
    for (const auto &cell : domain.triangulation().active_cell_iterators())
      if (cell->is_locally_owned())
        {
          basis.reinit(cell, quadrature, data);
          for (unsigned int q = 0; q < data.n_points(); ++q)
            {
              double                 u_h = 0;
              dealii::Tensor<1, dim> grad_u_h;
              for (unsigned int i = 0; i < data.n_dofs(); ++i)
                {
                  const double c = coefficients(data.dof_indices[i]);
                  u_h += c * data.values(i, q);
                  grad_u_h += c * data.gradients(i, q);
                }
              const double e      = exact.value(data.points[q]) - u_h;
              const auto   grad_e = exact.gradient(data.points[q]) - grad_u_h;
              l2_squared += e * e * data.JxW[q];
              h1_squared += grad_e * grad_e * data.JxW[q];
              linf = std::max(linf, std::abs(e));
            }
        }
    const MPI_Comm comm = domain.communicator();
    ErrorNorms     errors;
    errors.L2    = std::sqrt(dealii::Utilities::MPI::sum(l2_squared, comm));
    errors.H1    = std::sqrt(dealii::Utilities::MPI::sum(h1_squared, comm));
    errors.Linf  = dealii::Utilities::MPI::max(linf, comm);
    errors.valid = true;
    return errors;
  }

  template ErrorNorms
  compute_error_norms<2>(const Basis<2> &,
                         const Domain<2> &,
                         const dealii::PETScWrappers::MPI::Vector &,
                         const dealii::Function<2> &,
                         unsigned int);
  template ErrorNorms
  compute_error_norms<3>(const Basis<3> &,
                         const Domain<3> &,
                         const dealii::PETScWrappers::MPI::Vector &,
                         const dealii::Function<3> &,
                         unsigned int);
} // namespace ember
