#pragma once

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <array>
#include <vector>

namespace ember
{
  /**
   * Hourglass control for a hexahedral (quadrilateral) cell integrated at
   * its centre only, in the stiffness form of Flanagan and Belytschko (Int.
   * J. Numer. Meth. Eng. 17 (1981) 679-706), written on the reference
   * configuration:
   *
   *   gamma_aI = h_aI - (sum_K h_aK X_K) . b_I,   q_a = sum_I gamma_aI u_I,
   *   f_I = -k sum_a gamma_aI q_a,                E = k/2 sum_a |q_a|^2,
   *
   * h_a the hourglass base vectors (the vertex sign products xy, yz, zx, xyz
   * in 3d, xy in 2d: the bilinear patterns one point cannot see), X_I the
   * reference vertices, b_I the Q1 shape gradients at the centre, u_I the
   * unknowns at the vertices: the Q1 element's nodal values, or the
   * coefficients of the CRK particles on the vertices, whose one-point
   * gradient misses the same patterns on a lattice. gamma_a is orthogonal to
   * every linear field (and linear coefficients reproduce a linear field in
   * both bases), so a linear displacement (the patch test; a rigid rotation,
   * u = (R - I) X) carries no hourglass force. The
   * stiffness k = kappa (K + 4/3 G) V sum_I |b_I|^2 / n_vertices scales with
   * the element's own stiffness; E is elastic energy and is booked as stored.
   */
  template <int dim>
  class HourglassControl
  {
  public:
    static constexpr unsigned int n_vertices = 1u << dim;
    static constexpr unsigned int n_modes    = dim == 2 ? 1 : 4;

    /** Room for @p n_cells cells, none set. */
    void
    reinit(unsigned int n_cells);

    /**
     * Cell @p index, from its reference @p vertices, the local indices of
     * the @p unknowns on them, the Q1 shape @p gradients at its centre (in
     * vertex order), its volume, the modulus K + 4/3 G and the coefficient kappa.
     */
    void
    set_cell(unsigned int                                  index,
             const std::array<dealii::Point<dim>, n_vertices> &vertices,
             const std::array<unsigned int, n_vertices> &      unknowns,
             const dealii::Tensor<1, dim> *                gradients,
             double                                        volume,
             double                                        modulus,
             double                                        kappa);

    /** Add the hourglass forces of cell @p index to @p f for displacements @p u; return E. */
    double
    add_forces(unsigned int index, const std::vector<dealii::Tensor<1, dim>> &u,
               std::vector<dealii::Tensor<1, dim>> &f) const;

  private:
    using Modes = std::array<std::array<double, n_vertices>, n_modes>;
    std::vector<Modes>                                  gamma;
    std::vector<std::array<unsigned int, n_vertices>> vertex_unknowns;
    std::vector<double>                                 stiffness;
  };
} // namespace ember
