#pragma once

#include <ember/bpm/bond_law.h>
#include <ember/bpm/particles.h>

#include <vector>

namespace ember::bpm
{
  /** A bond that broke: when, where (its midpoint), which type, between which particles. */
  template <int dim>
  struct BrokenBond
  {
    double                 time;
    dealii::Tensor<1, dim> place;
    unsigned int           type;
    unsigned int           first, second;
  };

  /**
   * The bonds between particles, grouped by type so that each group's loop
   * calls one law. A bond carries its rest length and its law's history. A
   * bond past its type's breakage limit is removed and recorded, and the two
   * particles become a pair that can touch (partners() no longer lists it).
   */
  template <int dim>
  class Bonds
  {
  public:
    explicit Bonds(std::vector<BondType> types, std::size_t n_particles);

    /** Bond particles @p i and @p j with a bond of type @p type at rest length @p rest_length. */
    void
    add(unsigned int i, unsigned int j, unsigned int type, double rest_length);

    /**
     * Add every bond's force at the particles' current positions and
     * velocities to their forces; @p time_step is the time since the last
     * evaluation (0 at the start). Bonds past their limit break (they carry
     * no force from then on); returns how many broke.
     */
    unsigned int
    add_forces(Particles<dim> &particles, double time_step, double time);

    /** The elastic energy the intact bonds store. */
    double
    stored_energy(const Particles<dim> &particles) const;

    /** Add to @p stiffness[i] and @p damping[i] the sums of the laws' stiffnesses and dashpots at particle i. */
    void
    add_stiffness(std::vector<double> &stiffness, std::vector<double> &damping) const;

    /** The particles bonded to particle @p i. */
    const std::vector<unsigned int> &
    partners(unsigned int i) const
    {
      return bonded_to[i];
    }

    std::size_t
    n_intact() const;
    std::size_t
    n_made() const
    {
      return made;
    }
    const std::vector<BrokenBond<dim>> &
    broken() const
    {
      return broken_bonds;
    }
    /** The energy the bonds' dashpots, arms and plastic flow dissipated so far. */
    double
    dissipated_energy() const
    {
      return dissipated;
    }
    /** The elastic energy the broken bonds held when they broke. */
    double
    released_energy() const
    {
      return released;
    }
    const std::vector<BondType> &
    types() const
    {
      return bond_types;
    }

    /** Every intact bond as (first, second, type, rest length) and its history, for a checkpoint. */
    void
    pack(std::vector<double> &bonds, std::vector<double> &history) const;
    /** Replace the bonds by those pack() gave, with the counts and energies so far. */
    void
    unpack(const std::vector<double> &bonds, const std::vector<double> &history, std::size_t n_particles);
    void
    restore_account(std::size_t made, double dissipated, double released, std::vector<BrokenBond<dim>> broken);

  private:
    /** The bonds of one type, as arrays. */
    struct Group
    {
      std::vector<unsigned int> first, second;
      std::vector<double>       rest_length;
      /** n_state() values a bond. */
      std::vector<double> history;
    };

    void
    remove(Group &group, unsigned int type, std::size_t b, const Particles<dim> &particles, double time);

    std::vector<BondType>                  bond_types;
    std::vector<Group>                     groups;
    std::vector<std::vector<unsigned int>> bonded_to;
    std::vector<BrokenBond<dim>>           broken_bonds;
    std::size_t                            made       = 0;
    double                                 dissipated = 0;
    double                                 released   = 0;
  };
} // namespace ember::bpm
