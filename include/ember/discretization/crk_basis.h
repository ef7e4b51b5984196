#pragma once

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/fe/mapping_q_cache.h>
#include <deal.II/grid/grid_tools_cache.h>

#include <ember/base/input_error.h>
#include <ember/discretization/basis.h>
#include <ember/discretization/fe_values_cache.h>
#include <ember/rk/domain_distance.h>
#include <ember/rk/particle_cloud.h>
#include <ember/rk/reproducing_kernel.h>

#include <memory>
#include <string>
#include <vector>

namespace ember
{
  class Scene;
  template <int dim>
  class KernelCuts;

  /**
   * A point where the moment matrix is singular or ill-conditioned: too few
   * particles cover it. Its own type so that a rebuild around kernel cuts
   * can tell it from other failures and break off the particle whose nodal
   * domain holds the point (NodalIntegration's UncoveredParticles).
   */
  class UncoveredPoint : public RunError
  {
  public:
    using RunError::RunError;
  };

  /**
   * Conforming reproducing kernel particles as a Basis: the unknowns are the
   * coefficients of Psi_I, evaluated at the quadrature points of deal.II's
   * cells. Windows measure distance in one of three ways (Kernel distance):
   * euclidean, graph (in-domain shortest paths, supports never cross a crack
   * or hole) or visibility (cut where the segment to the particle leaves the
   * domain). With Integration = vci the test-function gradients are corrected
   * so that the cell quadrature satisfies the discrete divergence identities
   * of the patch test exactly.
   */
  template <int dim>
  class CRKBasis : public Basis<dim>
  {
  public:
    using typename Basis<dim>::cell_iterator;

    static void
    declare_parameters(dealii::ParameterHandler &prm);

    CRKBasis(const Scene &scene, const Domain<dim> &domain);

    std::string
    method() const override;
    std::string
    description() const override;
    dealii::types::global_dof_index
    n_dofs() const override;
    const dealii::IndexSet &
    locally_owned_dofs() const override;
    const dealii::IndexSet &
    locally_relevant_dofs() const override;

    void
    reinit(const cell_iterator &cell, ShapeData<dim> &data) const override;
    void
    reinit(const cell_iterator &            cell,
           const dealii::Quadrature<dim> &quadrature,
           ShapeData<dim> &                data) const override;
    void
    reinit_face(const cell_iterator &cell, unsigned int face_no, ShapeData<dim> &data) const override;
    /** The shape data at @p quadrature with the windows cut by failed particles' nodal domains (@p cuts may be null). */
    void
    reinit(const cell_iterator &            cell,
           const dealii::Quadrature<dim> &quadrature,
           ShapeData<dim> &                data,
           const KernelCuts<dim> *         cuts) const;

    bool
    interpolates() const override;
    bool
    corrects_test_gradients() const override;
    void
    make_constraints(const std::set<dealii::types::boundary_id> &dirichlet_ids,
                     const dealii::Function<dim> &               boundary_value,
                     dealii::AffineConstraints<double> &         constraints) const override;
    void
    interpolate(const dealii::Function<dim> &       f,
                dealii::PETScWrappers::MPI::Vector &coefficients) const override;
    void
    add_to_output(dealii::DataOut<dim> &                    data_out,
                  const dealii::PETScWrappers::MPI::Vector &coefficients,
                  const std::string &                       name) const override;
    void
    add_particles(ParticleOutput<dim> &out, const NamedCoefficients &fields) const override;
    const dealii::Quadrature<dim> &
    cell_quadrature() const override;
    std::vector<unsigned int>
    vertex_unknowns(const cell_iterator &cell, const ShapeData<dim> &data) const override;

    const rk::ParticleCloud<dim> &
    particles() const;
    /** Integration = scni or snni: mechanics integrates at the particles (NodalIntegration), the rest stays Gauss. */
    bool
    integrates_at_particles() const;

    /** scni: Gauss points a direction on each piece of a nodal domain (Nodal domain points). */
    unsigned int
    nodal_domain_points_per_direction() const
    {
      return nodal_domain_points;
    }

    /** Bytes held by the particle layer on this rank (particles, candidate lists, distances, VCI). */
    std::size_t
    memory_consumption() const;

  private:
    /** Shape data at particle @p I in an owned cell around it (false: no owned cell holds it). */
    bool
    shapes_at_particle(const dealii::GridTools::Cache<dim> &                        cache,
                       unsigned int                                                 I,
                       typename dealii::Triangulation<dim>::active_cell_iterator &hint,
                       ShapeData<dim> &                                             data) const;
    const Domain<dim> &                  domain;
    std::string                          distance_type;
    /** Pairs of particles at the same place (the two faces of a crack). */
    unsigned int                         n_coincident_pairs = 0;
    bool                                 vci;
    bool                                 nodal;
    double                               normalized_support;
    std::unique_ptr<rk::ParticleCloud<dim>> cloud;
    std::unique_ptr<rk::GraphDistance<dim>> graph;
    std::unique_ptr<rk::Visibility<dim>>    visibility;
    std::unique_ptr<rk::ReproducingKernel<dim>> kernel;

    /** The cell geometry (support points) computed once: the mesh does not move. */
    dealii::MappingQCache<dim> mapping;
    dealii::FE_Q<dim>       q1;
    dealii::QGauss<dim>     quadrature;
    unsigned int            nodal_domain_points;
    /** Gauss on each face; with scni Gauss on each half (quarter) of it, the nodal domains' boundary rule. */
    dealii::Quadrature<dim - 1> face_quadrature;
    mutable dealii::FEValues<dim>     cell_values;
    mutable dealii::FEFaceValues<dim> face_values;
    mutable FEValuesCache<dim>        other_values;

    dealii::IndexSet owned;
    dealii::IndexSet relevant;

    /** For each locally owned cell (by active index): particles that may touch it. */
    std::vector<std::vector<unsigned int>> candidates;
    /** ... its vertices in the serial mesh (graph distances). */
    std::vector<std::vector<unsigned int>> serial_vertices;
    /**
     * Where each particle looks from (visibility): nudged off its site into
     * its own cells, so that a particle on a crack face sees only its side.
     */
    std::vector<dealii::Point<dim>> sight_origins;
    /** ... boundary faces near it (visibility). */
    std::vector<std::vector<unsigned int>> blocking_faces;

    /** VCI coefficients of the particles this rank keeps, by their place in the cloud (ParticleCloud::local_index): eta[k * dim + j]. */
    std::vector<std::vector<double>> eta;
    unsigned int                     n_vci_monomials = 0;

    /** Output of u^h at the mesh vertices. */
    mutable dealii::DoFHandler<dim>                          output_dofs;
    mutable dealii::PETScWrappers::MPI::Vector               output_values;

    /**
     * Fill @p data at the points of @p values (reinit'ed on @p cell), and,
     * when @p windows is given, the windows phi_I there (what VCI weighs its
     * identities with); windows behind a cut (@p cuts) are zero.
     */
    void
    evaluate(const cell_iterator &            cell,
             const dealii::FEValuesBase<dim> &values,
             ShapeData<dim> &                 data,
             dealii::Table<2, double> *       windows = nullptr,
             const KernelCuts<dim> *          cuts    = nullptr) const;

    /** Graph distances of the cell's vertices to its candidates, vertex after vertex. */
    std::vector<double>
    vertex_distances(const cell_iterator &cell) const;
    /** The cell's candidates as seen from its point @p q: offsets, supports, distances. */
    void
    find_neighbors(const cell_iterator &            cell,
                   const dealii::FEValuesBase<dim> &values,
                   unsigned int                     q,
                   const std::vector<double> &      vertex_distance,
                   std::vector<rk::Neighbor<dim>> & neighbors,
                   const KernelCuts<dim> *          cuts) const;
    /** RunError when the moment matrix at @p x is singular or ill-conditioned. */
    void
    check_moment_matrix(double rcond, const dealii::Point<dim> &x) const;
    /** The windows at point @p q (into @p windows if given) and the VCI-corrected test gradients. */
    void
    add_window_terms(const cell_iterator &                      cell,
                     unsigned int                               q,
                     const std::vector<rk::Neighbor<dim>> &     neighbors,
                     const std::vector<dealii::Tensor<1, dim>> &grad_psi,
                     ShapeData<dim> &                           data,
                     dealii::Table<2, double> *                 windows) const;

    void
    compute_vci_corrections();
    /** Count particles at the same place (the faces of a crack), for the warning of Euclidean windows. */
    void
    count_coincident_pairs();
    /** In-domain distances: graph distances or visibility, as the scene asks. */
    void
    build_distances();
    /** For every owned cell, the particles whose supports may reach it; the relevant unknowns. */
    void
    find_candidates(bool tensor_product);
  };
} // namespace ember
