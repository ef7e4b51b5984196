#pragma once

#include <ember/discretization/basis.h>

#include <cstddef>
#include <map>
#include <memory>
#include <vector>

namespace ember
{
  /**
   * The shape data of the scene's basis at each cell's standard quadrature
   * and at each boundary face, kept once computed when the scene asks for it.
   *
   * The reference configuration does not change, and explicit dynamics (at
   * every sub-step) and transient heat (at every step) ask for every cell,
   * where reproducing kernel shape functions are costly to evaluate: then
   * every physics of the scene shares the kept data, computed once by
   * compute_all(). Without keeping, each call evaluates into the caller's
   * scratch and costs no memory, which suits steady runs on large meshes.
   */
  template <int dim>
  class ShapeCache
  {
  public:
    using cell_iterator = typename Basis<dim>::cell_iterator;

    ShapeCache(const Basis<dim> &basis, unsigned int n_active_cells);

    /** Keep what is computed from now on. */
    void
    keep_shapes();
    bool
    keeps_shapes() const;

    /**
     * Compute and keep every locally owned cell now (keep_shapes() first).
     * Boundary faces are kept when first asked for: most scenes need few.
     */
    void
    compute_all(const dealii::Triangulation<dim> &triangulation);

    /** Bytes held by the kept shape data on this rank. */
    std::size_t
    memory_consumption() const;

    /** Cells the basis has evaluated so far, kept or into scratch (this rank). */
    unsigned long
    n_evaluations() const;

    /** Shape data of @p cell: the kept copy, or @p scratch filled. */
    const ShapeData<dim> &
    cell(const cell_iterator &cell, ShapeData<dim> &scratch) const;

    /**
     * Values, points and weights of @p cell (the gradients may be missing):
     * the kept copy, or @p scratch filled by the basis' values-only reinit.
     */
    const ShapeData<dim> &
    cell_values(const cell_iterator &cell, ShapeData<dim> &scratch) const;

    /** Shape data of @p cell, which must be kept (keep_shapes() was called). */
    const ShapeData<dim> &
    cell(const cell_iterator &cell) const;

    /** Shape data of boundary face @p face of @p cell: the kept copy, or @p scratch filled. */
    const ShapeData<dim> &
    face(const cell_iterator &cell, unsigned int face, ShapeData<dim> &scratch) const;

    /** Shape data of boundary face @p face of @p cell, which must be kept. */
    const ShapeData<dim> &
    face(const cell_iterator &cell, unsigned int face) const;

    const Basis<dim> &
    basis() const;

  private:
    const Basis<dim> &                                   shape_basis;
    bool                                                 keep = false;
    mutable unsigned long                                evaluations = 0;
    mutable std::vector<std::unique_ptr<ShapeData<dim>>> cells;
    mutable std::map<unsigned int, ShapeData<dim>>       faces;
  };
} // namespace ember
