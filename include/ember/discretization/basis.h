#pragma once

#include <deal.II/base/function.h>
#include <deal.II/base/index_set.h>
#include <deal.II/base/quadrature.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/petsc_vector.h>
#include <deal.II/numerics/data_out.h>

#include <ember/discretization/shape_data.h>
#include <ember/io/particle_output.h>

#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace ember
{
  class Scene;
  template <int dim>
  class Domain;

  /**
   * A scalar basis over the domain's mesh and quadrature: finite elements
   * (FE_Q on a DoFHandler) or, through the same interface, reproducing kernel
   * particles. Weak forms are written once against this class (see
   * DESIGN.md); a vector field uses dim copies of a scalar basis.
   */
  template <int dim>
  class Basis
  {
  public:
    using cell_iterator = typename dealii::Triangulation<dim>::active_cell_iterator;

    virtual ~Basis() = default;

    /** "fe" or "crk": the value of Discretization/Method. */
    virtual std::string
    method() const = 0;

    /** One line for the log, e.g. "FE_Q(1), 4225 unknowns". */
    virtual std::string
    description() const = 0;

    virtual dealii::types::global_dof_index
    n_dofs() const = 0;
    virtual const dealii::IndexSet &
    locally_owned_dofs() const = 0;
    /** Owned unknowns plus every unknown that touches an owned cell. */
    virtual const dealii::IndexSet &
    locally_relevant_dofs() const = 0;

    /** Shape data of @p cell at the basis' standard cell quadrature. */
    virtual void
    reinit(const cell_iterator &cell, ShapeData<dim> &data) const = 0;
    /**
     * Shape data of @p cell at the standard cell quadrature without the
     * gradients (values, points and weights: field values, integrals, mass
     * matrices); a basis that gets them cheaper alone overrides this.
     */
    virtual void
    reinit_values(const cell_iterator &cell, ShapeData<dim> &data) const
    {
      reinit(cell, data);
    }
    /** Shape data of @p cell at the points of any @p quadrature (errors, probes). */
    virtual void
    reinit(const cell_iterator &            cell,
           const dealii::Quadrature<dim> &quadrature,
           ShapeData<dim> &                data) const = 0;
    /** Shape data of boundary face @p face_no of @p cell, with outward normals. */
    virtual void
    reinit_face(const cell_iterator &cell, unsigned int face_no, ShapeData<dim> &data) const = 0;

    /**
     * Whether nodal coefficients are point values, so essential boundary
     * conditions can be imposed strongly through constraints. FE: yes. RK
     * shape functions do not interpolate: they take Nitsche's method.
     */
    virtual bool
    interpolates() const = 0;

    /**
     * Whether test and trial gradients differ (ShapeData::test_gradient), so
     * that a symmetric weak form gives a nonsymmetric matrix.
     */
    virtual bool
    corrects_test_gradients() const
    {
      return false;
    }

    /**
     * The basis' own view of the fields, if it has one (CRK: the particles
     * this rank owns, with u^h and the coefficient of each of @p fields, and
     * their id, volume, support and rank); a mesh basis adds nothing.
     */
    virtual void
    add_particles(ParticleOutput<dim> & /*out*/, const NamedCoefficients & /*fields*/) const
    {}

    /**
     * Constraints that hold regardless of boundary conditions (hanging
     * nodes), and, when interpolates(), u = g on @p dirichlet_ids.
     */
    virtual void
    make_constraints(const std::set<dealii::types::boundary_id> &dirichlet_ids,
                     const dealii::Function<dim> &               boundary_value,
                     dealii::AffineConstraints<double> &         constraints) const = 0;

    /** Coefficients whose reconstruction approximates @p f (initial conditions). */
    virtual void
    interpolate(const dealii::Function<dim> &f, dealii::PETScWrappers::MPI::Vector &coefficients) const = 0;

    /**
     * Add the reconstructed field u^h of the (ghosted) @p coefficients to
     * @p data_out as @p name, evaluated at mesh nodes.
     */
    virtual void
    add_to_output(dealii::DataOut<dim> &                    data_out,
                  const dealii::PETScWrappers::MPI::Vector &coefficients,
                  const std::string &                       name) const = 0;

    /** The standard cell quadrature (deal.II Gauss rule of the chosen order). */
    virtual const dealii::Quadrature<dim> &
    cell_quadrature() const = 0;

    /**
     * For each vertex of @p cell (deal.II's order), the local index in
     * @p data (reinit's shape data of the cell) of the unknown that sits on
     * it; numbers::invalid_unsigned_int where none does (a jittered particle).
     * Hourglass control acts on these.
     */
    virtual std::vector<unsigned int>
    vertex_unknowns(const cell_iterator &cell, const ShapeData<dim> &data) const = 0;
  };

  /** Declare the Discretization section. */
  void
  declare_discretization_parameters(dealii::ParameterHandler &prm);

  /** The basis the scene's Discretization section asks for, set up on @p domain. */
  template <int dim>
  std::unique_ptr<Basis<dim>>
  create_basis(const Scene &scene, const Domain<dim> &domain);
} // namespace ember
