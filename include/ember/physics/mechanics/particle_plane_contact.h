#pragma once

#include <ember/physics/mechanics/rigid_wall.h>

#include <array>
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
     * @p planes (normals pointing to the body's side); @p sites and @p mass
     * of the owned unknowns, in their owned order; @p frequency_squared
     * beta c^2 / h^2; @p spacing h.
     */
    ParticlePlaneContact(std::vector<RigidWall<dim>>     planes,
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
     * The stable-step probe's force: every unknown on its spring for every
     * plane, -k g n whatever the sign of g, as the probe engages every
     * contact face, so that the estimate covers any contact that closes
     * before the next estimate. Records nothing.
     */
    void
    add_probe_forces(const std::array<std::vector<double>, dim> &u, std::array<std::vector<double>, dim> &force) const;

    /** The deepest penetration of this rank's unknowns behind a plane so far (m). */
    double
    deepest_penetration() const
    {
      return deepest;
    }

    /** Set the deepest penetration so far (m; on resuming from a checkpoint). */
    void
    set_deepest_penetration(const double depth)
    {
      deepest = depth;
    }

    /** The spacing h of the springs' frequency (m). */
    double
    spacing() const
    {
      return h;
    }

    /** How many owned unknowns are behind some plane by more than a tenth of the spacing at @p u. */
    unsigned int
    count_behind(const std::array<std::vector<double>, dim> &u) const;

  private:
    /** The current position of owned unknown @p k. */
    dealii::Point<dim>
    position(const std::array<std::vector<double>, dim> &u, std::size_t k) const;

    std::vector<RigidWall<dim>>     planes;
    std::vector<dealii::Point<dim>> sites;
    /** k of each owned unknown. */
    std::vector<double> stiffness;
    double              h;
    /** The rank's deepest penetration so far (m). */
    double deepest = 0;
  };
} // namespace ember
