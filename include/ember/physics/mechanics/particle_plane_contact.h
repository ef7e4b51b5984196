#pragma once

#include <ember/physics/mechanics/rigid_wall.h>

#include <array>
#include <string>
#include <vector>

namespace ember
{
  /**
   * Contact of every particle (CRK) or node (FE) with rigid frictionless
   * planes: the wall and the symmetry planes (Mechanics/Particle contact;
   * doc/mechanics.md, "Particle contact with the wall and the symmetry
   * planes"). The contact of boundary faces acts only through the points of
   * the reference boundary faces; once those faces fail or break off,
   * nothing else would keep the material behind them on the body's side.
   *
   * An unknown's current position is its site plus its displacement
   * coefficient (exact for interpolating bases, second order for
   * reproducing kernels). Behind a plane (gap g < 0) a penalty pushes it
   * back with the force -k g n, k = beta c^2 m / h^2: its own mass m times
   * a frequency^2 beta c^2 / h^2 (c the largest P-wave speed, h the mean
   * cell size), so that the spring is as stiff, for any mass and geometry,
   * as beta times a lattice spring between neighbours. The force is
   * conservative: its potential k g^2 / 2 joins the stored energy.
   */
  template <int dim>
  class ParticlePlaneContact
  {
  public:
    /**
     * @p planes (normals pointing to the body's side) and what each is
     * called in messages; @p sites and @p mass of the owned unknowns, in
     * their owned order; @p frequency_squared beta c^2 / h^2; @p spacing h.
     */
    ParticlePlaneContact(std::vector<RigidWall<dim>>     planes,
                         std::vector<std::string>        plane_names,
                         std::vector<dealii::Point<dim>> sites,
                         const std::vector<double> &     mass,
                         double                          frequency_squared,
                         double                          spacing);

    /**
     * Adds the planes' push on every owned unknown behind one to @p force,
     * from the displacement coefficients @p u (per component, owned order),
     * and records the deepest penetration. Returns the potential energy of
     * the rank's springs.
     */
    double
    add_forces(const std::array<std::vector<double>, dim> &u, std::array<std::vector<double>, dim> &force);

    /**
     * The stable-step probe's force: every unknown within one spacing h of
     * a plane is on its spring, -k (g - h) n, so that the estimate sees the
     * stiffness of a contact that may close before the next estimate (the
     * force's offset cancels in the probe's difference; measured from g = h
     * it is continuous where an unknown enters the band). Records nothing.
     */
    void
    add_probe_forces(const std::array<std::vector<double>, dim> &u, std::array<std::vector<double>, dim> &force) const;

    /** The deepest penetration of this rank's unknowns behind a plane so far, over the spacing h. */
    double
    largest_penetration() const
    {
      return deepest / spacing;
    }

    /** Set the deepest penetration so far (on resuming from a checkpoint). */
    void
    set_largest_penetration(double depth_over_spacing);

    /** How many owned unknowns are behind some plane by more than a tenth of the spacing at @p u. */
    unsigned int
    count_behind(const std::array<std::vector<double>, dim> &u) const;

    /** The first site behind a plane by more than 1e-9 h, described with that plane's name; empty if none. */
    std::string
    first_site_behind() const;

  private:
    /** The current position of owned unknown @p k. */
    dealii::Point<dim>
    position(const std::array<std::vector<double>, dim> &u, std::size_t k) const;

    std::vector<RigidWall<dim>>     planes;
    std::vector<std::string>        plane_names;
    std::vector<dealii::Point<dim>> sites;
    /** k of each owned unknown. */
    std::vector<double> stiffness;
    double              spacing;
    /** The rank's deepest penetration so far (m). */
    double deepest = 0;
  };
} // namespace ember
