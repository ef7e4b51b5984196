#pragma once

#include <ember/bpm/particles.h>

#include <vector>

namespace ember::bpm
{
  template <int dim>
  class Bonds;

  /**
   * The pairs of unbonded particles that may touch before the list is built
   * again: every pair closer than the sum of the radii plus a skin, found by
   * binning the particles in cells as large as the largest cutoff. The list
   * is rebuilt when some particle has moved half a skin since the last build
   * (then no pair can have come into contact unseen), or when a bond broke.
   */
  template <int dim>
  class NeighbourList
  {
  public:
    explicit NeighbourList(double skin);

    /** Rebuild the list if it may be out of date (or if @p bonds_changed); returns whether it did. */
    bool
    update(const Particles<dim> &particles, const Bonds<dim> &bonds, bool bonds_changed);

    /** The neighbours j > i of particle i are neighbours()[first()[i]] to neighbours()[first()[i + 1] - 1]. */
    const std::vector<unsigned int> &
    first() const
    {
      return first_neighbour;
    }
    const std::vector<unsigned int> &
    neighbours() const
    {
      return neighbour;
    }

    unsigned long
    n_builds() const
    {
      return builds;
    }

    /** The number of pairs in the list. */
    std::size_t
    n_pairs() const
    {
      return neighbour.size();
    }

  private:
    void
    build(const Particles<dim> &particles, const Bonds<dim> &bonds);

    bool
    outdated(const Particles<dim> &particles) const;

    const double skin;
    std::vector<unsigned int>            first_neighbour;
    std::vector<unsigned int>            neighbour;
    std::vector<dealii::Tensor<1, dim>>  position_at_build;
    unsigned long                        builds = 0;
    /** Particles sorted by bin, and where each bin's run starts: reused between builds. */
    std::vector<unsigned int> by_bin, bin_start, bin_of;
  };
} // namespace ember::bpm
