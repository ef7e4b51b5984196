#pragma once

#include <ember/bpm/bonds.h>
#include <ember/bpm/contact.h>
#include <ember/bpm/neighbour_list.h>
#include <ember/bpm/particles.h>

#include <memory>

namespace ember::bpm
{
  /** The energy account of a bonded particle system (J, or J/m in 2d). */
  struct EnergyAccount
  {
    double kinetic           = 0;
    double bonds_stored      = 0;
    double contacts_stored   = 0;
    double bonds_dissipated  = 0;
    double contacts_dissipated = 0;
    /** What broken bonds held when they broke. */
    double released          = 0;
    /** What moving walls did on the particles. */
    double wall_work         = 0;

    /** Kinetic, stored, dissipated and released: what the initial energy and the walls' work must equal. */
    double
    total() const
    {
      return kinetic + bonds_stored + contacts_stored + bonds_dissipated + contacts_dissipated + released;
    }
  };

  /**
   * Particles, their bonds, contacts and walls, advanced by velocity Verlet:
   * half a kick, a drift, the forces at the new positions (bonds, then
   * contacts), half a kick. The stable step is that of the stiffest particle,
   * 2 / omega with omega^2 = 2 (sum of its springs' stiffnesses) / m (an upper
   * bound of the system's frequencies by Gershgorin's theorem), shortened for
   * the damping, times a safety factor.
   */
  template <int dim>
  class BondedParticleSystem
  {
  public:
    BondedParticleSystem(Particles<dim> particles, std::unique_ptr<Bonds<dim>> bonds,
                         std::unique_ptr<Contacts<dim>> contacts, double skin);

    /** The forces at the start; the energy account starts here. */
    void
    start(double time);

    /** One velocity-Verlet step of @p time_step from @p time. */
    void
    step(double time, double time_step);

    /** The stable step now, times @p safety (no particle with a bond or contact: infinity). */
    double
    stable_step(double safety) const;

    EnergyAccount
    energies() const;
    /** The total energy at the start. */
    double
    initial_energy() const
    {
      return energy_at_start;
    }
    /** |total - initial - wall work| over the largest of the initial energy and the kinetic plus stored now. */
    double
    energy_error() const;

    const Particles<dim> &
    particles() const
    {
      return state;
    }
    Particles<dim> &
    particles()
    {
      return state;
    }
    const Bonds<dim> &
    bonds() const
    {
      return *bond_set;
    }
    Bonds<dim> &
    bonds()
    {
      return *bond_set;
    }
    const Contacts<dim> &
    contacts() const
    {
      return *contact_set;
    }
    Contacts<dim> &
    contacts()
    {
      return *contact_set;
    }
    const NeighbourList<dim> &
    neighbour_list() const
    {
      return list;
    }
    unsigned long
    n_steps() const
    {
      return steps;
    }
    /** Restore the step count and the initial energy of a resumed run (after start()). */
    void
    restore_account(unsigned long n_steps, double initial_energy, double largest_energy);

  private:
    void
    compute_forces(double time_step, double time);

    Particles<dim>                 state;
    std::unique_ptr<Bonds<dim>>    bond_set;
    std::unique_ptr<Contacts<dim>> contact_set;
    NeighbourList<dim>             list;
    unsigned long                  steps           = 0;
    unsigned int                   broken_last     = 0;
    double                         energy_at_start = 0;
    mutable double                 largest_energy  = 0;
  };
} // namespace ember::bpm
