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
   * (M the P-wave modulus, h the mean spacing; on a body of revolution times
   * 2 pi r, r the pair's mean reference radius, at least h / 4, as a ring's
   * mass is), a conservative force whose
   * potential k (d0 - d)^2 / 2 joins the stored energy, so its work is in the
   * energy account. A particle's current position is its site plus its
   * displacement coefficient (exact for interpolating bases, second order for
   * reproducing kernels). No friction.
   *
   * Pieces that break apart start touching: a particle that breaks off sits
   * one spacing from its former neighbours, inside d0. Such a pair's contact
   * distance starts at the distance where it separated and grows back to d0
   * as the pair moves apart, never while it acts; so a break-off is not
   * pushed apart by springs that would start compressed, and the potential
   * is zero whenever the distance changes.
   */
  template <int dim>
  class PieceContact
  {
  public:
    /** Every particle's site and spacing (all ranks hold all of them); @p axisymmetric: sites at (r, z). */
    PieceContact(std::vector<dealii::Point<dim>> sites,
                 std::vector<double>             spacing,
                 double                          modulus,
                 double                          stiffness_factor,
                 double                          distance_factor,
                 bool                            axisymmetric);

    /**
     * The piece of every particle (equal labels: one piece), and every
     * particle's @p displacement (by global id) now: the pairs that this
     * change separates closer than d0 keep their distance as their contact
     * distance.
     */
    void
    set_pieces(std::vector<unsigned int> piece_of, const std::vector<dealii::Tensor<1, dim>> &displacement);

    /** The contact distances of the pairs that separated closer than d0 (I, J, distance; I < J), for a checkpoint. */
    std::vector<double>
    separated_pairs() const;
    /** What separated_pairs() gave, read back: they replace those set_pieces found. */
    void
    set_separated_pairs(const std::vector<double> &values);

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

    /**
     * For the stable-step probe: every pair of different pieces closer than
     * 1.5 d0 on a linear spring k_IJ (x_I - x_J), added to @p force (as in
     * add_forces). Linear in the displacement, so the probe's difference sees
     * k_IJ times the identity: a bound on what the pair's spring k n n^T can
     * add, whether it acts now or is about to.
     */
    void
    add_probe_forces(const std::vector<dealii::Tensor<1, dim>> &displacement,
                     const std::vector<unsigned int> &          owned,
                     std::array<std::vector<double>, dim> &     force) const;

    /** The largest overlap d0 - d seen so far, over d0. */
    double
    largest_overlap() const
    {
      return overlap;
    }

  private:
    /** The current positions (sites plus @p displacement) binned by bin_of. */
    std::map<std::array<long, dim>, std::vector<unsigned int>>
    bin_positions(const std::vector<dealii::Tensor<1, dim>> &displacement, std::vector<dealii::Point<dim>> &x) const;
    std::array<long, dim>
    bin_of(const dealii::Point<dim> &p) const;
    /** Call @p visit(J) for every particle J in the bins around @p home. */
    template <typename Visit>
    void
    for_each_nearby(const std::map<std::array<long, dim>, std::vector<unsigned int>> &bins,
                    const std::array<long, dim> &                                       home,
                    const Visit &                                                       visit) const;
    /** d0 of the pair I, J. */
    double
    contact_distance(unsigned int I, unsigned int J) const;
    /** k of the pair I, J. */
    double
    pair_stiffness(unsigned int I, unsigned int J) const;

    std::vector<dealii::Point<dim>> sites;
    std::vector<double>             spacing;
    std::vector<unsigned int>       piece;
    double                          stiffness, distance_factor, bin_size, mean_spacing;
    bool                            axisymmetric;
    double                          overlap = 0;
    /** The contact distance, below d0, of the pairs that separated closer than d0 (keys I < J). */
    std::map<std::pair<unsigned int, unsigned int>, double> separated;
  };
} // namespace ember
