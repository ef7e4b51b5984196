#pragma once

#include <deal.II/base/timer.h>

#include <ember/discretization/basis.h>
#include <ember/discretization/quadrature_point_state.h>
#include <ember/discretization/shape_cache.h>

#include <memory>

namespace ember
{
  class Scene;
  template <int dim>
  class Domain;

  /**
   * The one basis and quadrature of a scene, shared by every physics and
   * coupling (DESIGN.md: a pluggable basis over deal.II quadrature), with the
   * cache of its shape data. The simulation builds it once, and only when an
   * enabled physics needs a mesh field (a uniform adiabatic reactor does not).
   */
  template <int dim>
  class Discretization
  {
  public:
    Discretization(const Scene &scene, const Domain<dim> &domain, dealii::TimerOutput &timer);
    ~Discretization();

    /** Build the basis of the scene's Discretization section (timed as "basis: setup"). */
    void
    build();
    bool
    is_built() const;

    /** The basis; an internal error before build(). */
    const Basis<dim> &
    basis() const;
    /** Shape data of the basis, kept when a physics asks (ShapeCache::keep_shapes). */
    ShapeCache<dim> &
    shapes() const;

    /**
     * int v dV of the values @p v (component @p c) at the basis' cell
     * quadrature points of every owned cell, the same on every rank.
     */
    double
    integral(const QuadraturePointState &v, unsigned int c) const;

  private:
    const Scene &                    scene;
    const Domain<dim> &              domain;
    dealii::TimerOutput &            timer;
    std::unique_ptr<Basis<dim>>      scene_basis;
    std::unique_ptr<ShapeCache<dim>> cache;
  };
} // namespace ember
