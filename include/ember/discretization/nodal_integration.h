#pragma once

#include <deal.II/base/index_set.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/tensor.h>

#include <ember/base/input_error.h>
#include <ember/discretization/basis.h>
#include <ember/discretization/quadrature_point_state.h>
#include <ember/discretization/shape_data.h>

#include <map>
#include <set>
#include <string>
#include <vector>

namespace ember
{
  template <int dim>
  class CRKBasis;
  template <int dim>
  class ShapeCache;
  template <int dim>
  class Domain;
  template <int dim>
  class KernelCuts;
  namespace internal
  {
    template <int dim>
    struct NodalDomainSums;
  }

  /**
   * Sum each particle's @p values (the same number of components for every
   * key) over the ranks that hold that particle, and give each of them the
   * sum. Collective; the keys must be among the basis' relevant unknowns.
   */
  template <int dim>
  void
  sum_over_ranks(const CRKBasis<dim> &basis, MPI_Comm comm, std::map<unsigned int, std::vector<double>> &values);

  /**
   * Thrown by a NodalIntegration built with kernel cuts when the points of
   * @p particles (or their second derivatives' difference points) are
   * covered by too few particles seen past the cuts for a linear
   * reproduction; particles whose nodal domains have such points are
   * reported instead (NodalIntegration::uncovered_particles()). Collective:
   * every rank throws it with the same particles, which must be cut too
   * before the integration is built again.
   */
  class UncoveredParticles : public RunError
  {
  public:
    explicit UncoveredParticles(std::vector<unsigned int> particles);
    std::vector<unsigned int> particles;
  };

  /**
   * Nodal integration of a CRK basis (doc/mechanics.md, "Nodal integration
   * (CRK)"): one integration point a particle instead of the cell's Gauss
   * rule, for explicit mechanics.
   *
   * - Each particle's point belongs to one owned cell that contains it (on
   *   the lowest rank owning such a cell), so a cell's points are the
   *   particles assigned to it (none, for some) and the point state of the
   *   physics stays cell by cell. Cells that need a stress of their own (a
   *   Nitsche face) are served first.
   * - The gradient at a point follows the Rule: scni, the mean over the
   *   particle's nodal domain (conforming_smoothing.cc); snni, the gradient
   *   at the particle with test gradients corrected variationally
   *   consistently (Chen, Hillman and Rueter, IJNME 95 (2013) 387):
   *   grad~Psi_J(x_I) = grad Psi_J(x_I) + xi_J Psi_J(x_I), xi_J such that the
   *   nodal rule satisfies sum_I W_I grad~Psi_J(x_I) = int_boundary Psi_J N dA
   *   exactly (on a body of revolution with its hoop term). Either way the
   *   linear patch test holds.
   * - For the natural stabilization (Hillman and Chen, IJNME 107 (2016) 603)
   *   each point keeps the second derivatives of the shape functions (central
   *   differences of their gradients) and the second moment of its nodal
   *   domain (scni: integrated over it; snni: V_I h_I^2 / 12, the domain
   *   taken as a cube of the particle's spacing).
   */
  template <int dim>
  class NodalIntegration
  {
  public:
    using cell_iterator = typename Basis<dim>::cell_iterator;

    /** How a particle's gradient is formed (Discretization/CRK/Integration). */
    enum class Rule
    {
      /**
       * scni: the mean gradient over the particle's nodal domain (the mesh's
       * quadrants at its vertex), by the divergence theorem on the domain's
       * boundary (Chen, Wu, Yoon and You, IJNME 50 (2001) 435): the same for
       * test and trial functions, so forces derive from the stored energy.
       */
      conforming,
      /** snni: the gradient at the particle with the consistency correction (Petrov-Galerkin). */
      corrected
    };

    /**
     * @p needs_point by active cell index: owned cells that must receive at
     * least one point (RunError if none of their particles can serve).
     * With @p cuts (scni only) the windows are cut by failed particles'
     * nodal domains, and a failed particle's own point reaches no unknown
     * (its F stays the identity, its stress zero). With @p layout (the
     * integration this one replaces) every cell keeps that one's list of
     * unknowns, in its order, so that what indexes into it stays valid; and
     * the smoothed rows of the particles whose nodal domains no cut made
     * since @p layout can reach are taken from it, not integrated again
     * (they would come out the same, bit for bit).
     *
     * Near the cuts, a particle whose own point too few particles cover
     * throws UncoveredParticles. One whose nodal domain has such points is
     * only reported (uncovered_particles()): the integration is built all
     * the same, wrong around those particles, and only good as the @p layout
     * of the next attempt once they are cut, which then integrates just
     * what their cuts reach instead of all that the earlier cuts did.
     */
    NodalIntegration(const CRKBasis<dim> &    basis,
                     const ShapeCache<dim> &  gauss,
                     const Domain<dim> &      domain,
                     const std::vector<bool> &needs_point,
                     Rule                     rule,
                     bool                     keep_hessians,
                     const KernelCuts<dim> *  cuts   = nullptr,
                     const NodalIntegration * layout = nullptr);

    /**
     * Psi_i at the particle of point @p q of @p cell, i in the cell's list of
     * unknowns: the plain value (on a body of revolution the cell data holds
     * the hoop term's smoothed one instead).
     */
    double
    particle_value(const cell_iterator &cell, unsigned int i, unsigned int q) const;
    /**
     * The points of the cut particles take their position and weight from
     * @p before, the integration this one replaces (a rebuild around cuts),
     * so that what they dissipated keeps its measure.
     */
    void
    keep_cut_point_measures(const NodalIntegration &before);
    /** The particle whose point is point @p q of @p cell. */
    unsigned int
    particle(const cell_iterator &cell, unsigned int q) const;
    /** The shape data of @p cell at its particles' points (the unknowns are those of its Gauss data). */
    const ShapeData<dim> &
    cell(const cell_iterator &cell) const;
    /** Second derivatives of the shape functions at the points of @p cell; null when not kept. */
    const PointMajorTable<dealii::Tensor<2, dim>> *
    hessians(const cell_iterator &cell) const;
    /**
     * Drop the second derivatives at point @p q of @p cell, so that the
     * stabilization acts there no more (Mechanics does it where a cut basis's
     * differences are no measure of them).
     */
    void
    drop_second_derivatives(const cell_iterator &cell, unsigned int q);
    /** Sum over the cell's unknowns of |second derivatives| (Frobenius) at point @p q of @p cell; 0 when not kept. */
    double
    second_derivative_size(const cell_iterator &cell, unsigned int q) const;
    /** The second moment int (x_d - x_I,d)^2 dV of the nodal domain of point @p q of @p cell (any d). */
    double
    moment(const cell_iterator &cell, unsigned int q) const;
    /** The unknowns this rank's points reach: the basis' relevant ones and those a nodal domain adds. */
    const dealii::IndexSet &
    relevant_unknowns() const;
    /** Points of each active cell (0 for cells not owned). */
    const std::vector<unsigned int> &
    points_per_cell() const;
    /**
     * Densities given at the points (@p at_points, per reference volume)
     * spread onto the cell quadrature's points (@p at_gauss, the same
     * components) so that every integral is kept: scni by the cells' Q1
     * shape functions of the particles' vertices (a particle's share over
     * the cells of its nodal domain, as a lumped projection), snni evenly over
     * the point's own cell. Heat that mechanics dissipates reaches heat's
     * field this way.
     */
    void
    spread_to_cell_quadrature(const QuadraturePointState &at_points, QuadraturePointState &at_gauss) const;
    /**
     * The particles whose nodal domains too few particles cover past the
     * cuts, the same on every rank; while there are any, this integration
     * must not be used but as the layout of the next.
     */
    const std::vector<unsigned int> &
    uncovered_particles() const;
    /** One line for the log: points, cells without a point, the size of the correction. */
    std::string
    description() const;

  private:
    struct NodalCell
    {
      ShapeData<dim>                          data;
      PointMajorTable<dealii::Tensor<2, dim>> hessians;
      /** Psi_i at the particle, before any smoothing (the first n_values unknowns; the rest are zero there). */
      PointMajorTable<double> particle_values;
      unsigned int            n_values = 0;
      std::vector<double>                     moments;
      /** The particle of each point; with scni also the particle at each vertex. */
      std::vector<unsigned int> particle, vertex_particle;
    };
    /** A particle's point in a cell: its global id and its place on the reference cell. */
    struct Assigned
    {
      unsigned int       particle;
      dealii::Point<dim> unit;
    };

    /** Where the particles whose points this rank holds lie: their owned cells, and each cell's particles. */
    struct Located
    {
      /** By particle: the owned cells (active index) that contain it, with its reference point in each. */
      std::map<unsigned int, std::vector<std::pair<unsigned int, dealii::Point<dim>>>> around;
      /** By active cell index: the particles inside. */
      std::vector<std::vector<unsigned int>> inside;
      /** Every particle in an owned or ghost cell: the rank holding its point (the lowest owning a cell that contains it). */
      std::map<unsigned int, unsigned int> point_rank;
    };
    /** The cells around the particles whose points this rank holds, and every nearby particle's point rank. */
    Located
    locate_particles() const;
    /** Which owned cell each point of this rank goes to (by active cell index). */
    std::vector<std::vector<Assigned>>
    assign_particles(const Located &located, const std::vector<bool> &needs_point) const;
    /** The points of every owned cell (evaluate_cell), from @p assigned. */
    void
    evaluate_points(const std::vector<std::vector<Assigned>> &assigned, bool keep_hessians);
    /** Shape data, second derivatives and moments at the points of @p cell. */
    void
    evaluate_cell(const cell_iterator &cell, const std::vector<Assigned> &assigned, bool keep_hessians);
    /** The variationally consistent correction of every test gradient. */
    void
    correct_test_gradients();
    /**
     * Replace each point's gradient by its nodal domain's mean
     * (conforming_smoothing.cc), the pieces of other ranks gathered at
     * @p point_rank.
     */
    void
    smooth_over_nodal_domains(const std::map<unsigned int, unsigned int> &point_rank);
    /** This rank's cells' share of the nodal domains of their vertices' particles. */
    std::map<unsigned int, internal::NodalDomainSums<dim>>
    integrate_nodal_domains();
    /** The smoothed rows of the complete @p nodal_domains of this rank's points, into their cells. */
    void
    take_smoothed_rows(const std::map<unsigned int, internal::NodalDomainSums<dim>> &nodal_domains);
    /**
     * The second derivatives at evaluated point @p r of @p raw (its
     * difference points after the @p ne evaluated ones, @p delta away along
     * each axis) into column @p q of @p hessians; @p near_cuts: the cuts
     * near the cell, or null.
     */
    void
    difference_second_derivatives(const ShapeData<dim> &                    raw,
                                  unsigned int                              r,
                                  unsigned int                              ne,
                                  const dealii::Point<dim> &                x,
                                  double                                    delta,
                                  PointMajorTable<dealii::Tensor<2, dim>> &hessians,
                                  unsigned int                              q,
                                  const KernelCuts<dim> *                   near_cuts) const;
    /** Whether every one of @p particles has its window cut at @p a exactly when at @p b. */
    bool
    same_windows(const std::vector<dealii::types::global_dof_index> &particles,
                 const dealii::Point<dim> &                          a,
                 const dealii::Point<dim> &                          b) const;
    /**
     * basis.reinit of @p points in @p cell, with @p near_cuts (or null).
     * Near cuts, a point that too few particles cover puts its particle
     * (@p owner, by point) among the uncovered ones, and false is returned;
     * elsewhere it is an error.
     */
    bool
    reinit_or_mark_uncovered(const cell_iterator &             cell,
                             const dealii::Quadrature<dim> &   points,
                             ShapeData<dim> &                  shapes,
                             const KernelCuts<dim> *           near_cuts,
                             const std::vector<unsigned int> & owner);
    /** Collective: the uncovered particles every rank found, sorted. */
    std::vector<unsigned int>
    gather_uncovered() const;
    /** Collective: throw UncoveredParticles if any rank found some. */
    void
    stop_if_uncovered() const;
    /** Empty the rows of the points of failed (cut) particles: they reach no unknown. */
    void
    clear_cut_points();

    const CRKBasis<dim> &   basis;
    const ShapeCache<dim> & gauss;
    const Domain<dim> &     domain;
    Rule                    rule;
    const KernelCuts<dim> * cuts;
    /** The integration whose cells' unknown lists this one keeps (during construction only). */
    const NodalIntegration *layout;
    std::vector<NodalCell>  cells;
    std::vector<unsigned int> counts;
    dealii::IndexSet          relevant;
    unsigned int            n_points = 0, n_empty_cells = 0;
    /** scni: int N_v w dV over the cells around each particle's vertex (by particle id). */
    std::map<unsigned int, double> vertex_measure;
    /**
     * By mesh vertex: whether a cut made since the layout can reach a cell
     * at the vertex (every vertex without a layout), so that the nodal
     * domain of the particle there is integrated again.
     */
    std::vector<bool>
    vertices_to_refresh() const;
    /** Whether no cut made since the layout can reach @p cell, whose points are @p assigned as the layout's were. */
    bool
    unchanged_since_layout(const cell_iterator &cell, const std::vector<Assigned> &assigned) const;
    /** Take point @p q of @p cell, whose particle's nodal domain did not change, from the layout. */
    void
    keep_layout_point(const cell_iterator &cell, unsigned int q);

    /** How many quadrants the cuts had when this integration was built. */
    unsigned int n_cut_quadrants = 0;
    /** The particles whose smoothed rows come from the layout (this rank's, while building). */
    std::set<unsigned int> kept_rows;
    /** The particles of points that too few particles cover (this rank's, while building). */
    std::set<unsigned int> uncovered;
    /** gather_uncovered() after the nodal domains' integration. */
    std::vector<unsigned int> uncovered_domains;
    /** The largest |xi_J| h_J: the correction against a gradient's size. */
    double largest_correction = 0;
  };
} // namespace ember
