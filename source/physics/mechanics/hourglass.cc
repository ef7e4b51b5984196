#include <ember/physics/mechanics/hourglass.h>

namespace ember
{
  namespace
  {
    /** +1 or -1: the side of vertex @p v along direction @p d (deal.II's lexicographic vertex order). */
    double
    side(const unsigned int v, const unsigned int d)
    {
      return ((v >> d) & 1u) ? 1. : -1.;
    }

    /** Hourglass base vector @p a at vertex @p v. */
    template <int dim>
    double
    base_vector(const unsigned int a, const unsigned int v)
    {
      if (dim == 2)
        return side(v, 0) * side(v, 1);
      switch (a)
        {
          case 0:
            return side(v, 0) * side(v, 1);
          case 1:
            return side(v, 1) * side(v, 2);
          case 2:
            return side(v, 2) * side(v, 0);
          default:
            return side(v, 0) * side(v, 1) * side(v, 2);
        }
    }
  } // namespace

  template <int dim>
  void
  HourglassControl<dim>::reinit(const unsigned int n_cells)
  {
    gamma.assign(n_cells, Modes{});
    vertex_unknowns.assign(n_cells, {});
    stiffness.assign(n_cells, 0.0);
  }

  template <int dim>
  void
  HourglassControl<dim>::set_cell(const unsigned int                                index,
                                  const std::array<dealii::Point<dim>, n_vertices> &vertices,
                                  const std::array<unsigned int, n_vertices> &      unknowns,
                                  const dealii::Tensor<1, dim> *                    gradients,
                                  const double                                      volume,
                                  const double                                      modulus,
                                  const double                                      kappa)
  {
    double gradient_squares = 0;
    for (unsigned int I = 0; I < n_vertices; ++I)
      gradient_squares += gradients[I].norm_square();
    vertex_unknowns[index] = unknowns;
    stiffness[index]       = kappa * modulus * volume * gradient_squares / n_vertices;
    for (unsigned int a = 0; a < n_modes; ++a)
      {
        // Remove the linear part of h_a: gamma_a . (c + A X) = 0 for every c, A.
        dealii::Tensor<1, dim> moment;
        for (unsigned int K = 0; K < n_vertices; ++K)
          moment += base_vector<dim>(a, K) * vertices[K];
        for (unsigned int I = 0; I < n_vertices; ++I)
          gamma[index][a][I] = base_vector<dim>(a, I) - moment * gradients[I];
      }
  }

  template <int dim>
  double
  HourglassControl<dim>::add_forces(const unsigned int                         index,
                                    const std::vector<dealii::Tensor<1, dim>> &u,
                                    std::vector<dealii::Tensor<1, dim>> &      f) const
  {
    const Modes &g      = gamma[index];
    const auto & local  = vertex_unknowns[index];
    const double k      = stiffness[index];
    double       energy = 0;
    for (unsigned int a = 0; a < n_modes; ++a)
      {
        dealii::Tensor<1, dim> q;
        for (unsigned int I = 0; I < n_vertices; ++I)
          q += g[a][I] * u[local[I]];
        energy += 0.5 * k * q.norm_square();
        for (unsigned int I = 0; I < n_vertices; ++I)
          f[local[I]] -= (k * g[a][I]) * q;
      }
    return energy;
  }

  template class HourglassControl<2>;
  template class HourglassControl<3>;
} // namespace ember
