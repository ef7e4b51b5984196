#pragma once

#include <deal.II/lac/vector.h>

#include <ember/discretization/quadrature_point_state.h>

namespace ember
{
  /**
   * The state of the reacting points (fields::reactor_states): at each point
   * its temperature T (K) and the mass fractions Y_s of the tracked species,
   * stored point after point as [T, Y_0, ..., Y_{m-1}], the vector the point
   * integrators (PointReactors) advance. The points are the quadrature points
   * of the scene's basis, or points of no mesh (a uniform body).
   */
  class ReactorStates
  {
  public:
    /** At the @p n_points_per_cell points of each locally owned cell. */
    template <int dim>
    void
    reinit(const dealii::Triangulation<dim> &triangulation, unsigned int n_points_per_cell, unsigned int n_species)
    {
      species = n_species;
      state.reinit(triangulation, n_points_per_cell, 1 + n_species);
    }

    /** @p n_points points that belong to no mesh cell. */
    void
    reinit(const unsigned int n_points, const unsigned int n_species)
    {
      species = n_species;
      state.reinit(n_points, 1 + n_species);
    }

    unsigned int
    n_points() const
    {
      return state.n_points();
    }
    unsigned int
    n_species() const
    {
      return species;
    }

    double &
    temperature(const unsigned int p)
    {
      return state.point(p)[0];
    }
    double
    temperature(const unsigned int p) const
    {
      return state.point(p)[0];
    }

    double &
    mass_fraction(const unsigned int p, const unsigned int s)
    {
      return state.point(p)[1 + s];
    }
    double
    mass_fraction(const unsigned int p, const unsigned int s) const
    {
      return state.point(p)[1 + s];
    }

    /** The n_species() mass fractions of point @p p. */
    const double *
    mass_fractions(const unsigned int p) const
    {
      return state.point(p) + 1;
    }

    /** The state as values at the quadrature points: component 0 is T, 1 + s is Y_s. */
    QuadraturePointState &
    points()
    {
      return state;
    }

    /** The index of point @p q of @p cell among this rank's points. */
    template <class CellIterator>
    unsigned int
    point_index(const CellIterator &cell, const unsigned int q) const
    {
      return state.point_index(cell, q);
    }

    /** The whole state, [T, Y...] point after point, as the integrators take it. */
    dealii::Vector<double> &
    vector()
    {
      return state.data;
    }
    const dealii::Vector<double> &
    vector() const
    {
      return state.data;
    }

  private:
    unsigned int         species = 0;
    QuadraturePointState state;
  };
} // namespace ember
