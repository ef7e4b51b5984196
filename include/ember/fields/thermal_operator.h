#pragma once

#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/petsc_sparse_matrix.h>
#include <deal.II/lac/petsc_vector.h>

namespace ember
{
  /**
   * The semi-discrete conduction equation of the temperature field,
   *   M dT/dt = b(t) - K T,
   * for an integrator that takes over heat's steps (the monolithic
   * thermal-chemical coupling, fields::heat_operator). Heat provides it.
   */
  template <int dim>
  class ThermalOperator
  {
  public:
    virtual ~ThermalOperator() = default;

    /**
     * For the unknowns that are not fixed: @p mass and @p stiffness condensed
     * with the constraints at @p time, @p load holding the sources, boundary
     * data and the lifting of fixed temperatures. Fixed rows have zero load
     * and unit mass.
     */
    virtual void
    assemble_semidiscrete(double                                    time,
                          dealii::PETScWrappers::MPI::SparseMatrix &mass,
                          dealii::PETScWrappers::MPI::SparseMatrix &stiffness,
                          dealii::PETScWrappers::MPI::Vector &      load) = 0;

    /** The sparsity of the operator's matrices. */
    virtual const dealii::DynamicSparsityPattern &
    sparsity() const = 0;

    /** The constraints (fixed temperatures, hanging nodes) at the last assembly. */
    virtual const dealii::AffineConstraints<double> &
    constraints() const = 0;

    /** Whether heat enters through a volumetric source or flux boundaries (part of the load). */
    virtual bool
    has_sources() const = 0;

    /** Whether the sources or boundary data depend on time (the loads must be rebuilt). */
    virtual bool
    data_depend_on_time() const = 0;
  };
} // namespace ember
