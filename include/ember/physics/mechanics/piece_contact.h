#pragma once

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <array>
#include <map>
#include <vector>

namespace ember
{
  /**
   * Contact between the pieces a body has broken into (or was made of): a
   * penalty between particles of different pieces (doc/mechanics.md,
   * "Contact between pieces"). Particles I and J of different pieces closer
   * than d0 = c (h_I + h_J) / 2 in the current configuration repel each other
   * with the force k (d0 - d) along the line between them, k = beta M h^(dim - 2)
   * (M the P-wave modulus, h the mean spacing), a conservative force whose
   * potential k (d0 - d)^2 / 2 joins the stored energy, so its work is in the
   * energy account. A particle's current position is its site plus its
   * displacement coefficient (exact for interpolating bases, second order for
   * reproducing kernels). No friction.
   */
  template <int dim>
  class PieceContact
  {
  public:
    /** Every particle's site and spacing (all ranks hold all of them). */
    PieceContact(std::vector<dealii::Point<dim>> sites,
                 std::vector<double>             spacing,
                 double                          modulus,
                 double                          stiffness_factor,
                 double                          distance_factor);

    /** The piece of every particle (equal labels: one piece). */
    void
    set_pieces(std::vector<unsigned int> piece_of);

    /**
     * The contact forces on the particles @p owned (global ids) from every
     * particle's displacement @p displacement (by global id), added to
     * @p force (by place in @p owned). Returns the potential energy of the
     * pairs with an owned first particle (I < J), so that the sum over the
     * ranks counts each pair once.
     */
    double
    add_forces(const std::vector<dealii::Tensor<1, dim>> &displacement,
               const std::vector<unsigned int> &          owned,
               std::array<std::vector<double>, dim> &     force);

    /** The largest overlap d0 - d seen so far, over d0. */
    double
    largest_overlap() const
    {
      return overlap;
    }

  private:
    std::vector<dealii::Point<dim>> sites;
    std::vector<double>             spacing;
    std::vector<unsigned int>       piece;
    double                          stiffness, distance_factor, bin_size;
    double                          overlap = 0;
  };
} // namespace ember
