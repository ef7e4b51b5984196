#pragma once

#include <deal.II/base/parameter_handler.h>
#include <deal.II/lac/petsc_precondition.h>
#include <deal.II/lac/petsc_solver.h>
#include <deal.II/lac/petsc_sparse_matrix.h>
#include <deal.II/lac/petsc_vector.h>

#include <memory>
#include <string>

namespace ember
{
  class Scene;

  /**
   * The linear solver of a physics, as the scene chooses it in its "Linear
   * solver" subsection: conjugate gradients preconditioned by hypre's
   * BoomerAMG (default, scales to large problems) or by the diagonal (where
   * AMG cannot coarsen), or MUMPS' sparse direct factorization (robust, for
   * small and badly conditioned systems).
   */
  class LinearSolver
  {
  public:
    /** Declare the "Linear solver" subsection inside the current subsection. */
    static void
    declare_parameters(dealii::ParameterHandler &prm);

    /**
     * The matrices' stencil, which sets BoomerAMG's automatic strength
     * threshold: compact for a finite element (9 entries a row of Q1 in 2d),
     * wide for reproducing kernels (about 80 a row in 2d at a = 2 h), whose
     * many weak couplings coarsen into dense levels at the usual 0.25.
     */
    enum class Stencil
    {
      compact,
      wide
    };

    /** The stencil of the matrices of the scene's Discretization/Method: compact for "fe", wide otherwise. */
    static Stencil
    stencil_of(const Scene &scene);

    /** Read the settings at "<section>/Linear solver". */
    LinearSolver(const Scene &scene, const std::string &section, MPI_Comm mpi_communicator, Stencil stencil);

    /**
     * Solve A x = b, @p x holding the initial guess (the current state):
     * an iterative solver iterates on the correction to it until the
     * residual is Relative tolerance times the initial residual. Call with
     * @p matrix_changed true whenever A differs from
     * the previous call, so the preconditioner or factorization is rebuilt;
     * while it does not, both are reused (MUMPS solves with the factors it
     * kept, at the cost of two triangular solves).
     * Returns the number of iterations (1 for MUMPS). A solve that does not
     * reach the tolerance throws RunError naming the physics and the remedy.
     * A nonsymmetric matrix (@p symmetric false) takes GMRES instead of CG.
     */
    unsigned int
    solve(const dealii::PETScWrappers::MPI::SparseMatrix &matrix,
          dealii::PETScWrappers::MPI::Vector &            x,
          const dealii::PETScWrappers::MPI::Vector &      b,
          bool                                            matrix_changed,
          bool                                            symmetric = true);

    /** How many times MUMPS factorized a matrix (0 for the iterative solvers). */
    unsigned long
    n_factorizations() const;

    /** "cg-amg", "cg-jacobi" or "mumps". */
    const std::string &
    type() const;

  private:
    std::string  section;
    std::string  solver_type;
    double       relative_tolerance;
    unsigned int maximum_iterations;
    double       strong_threshold;
    MPI_Comm     mpi_communicator;

    /** BoomerAMG or the diagonal, kept while the matrix does not change. */
    std::unique_ptr<dealii::PETScWrappers::PreconditionBase> preconditioner;
    /** MUMPS, which keeps the factors of direct_matrix between solves, and its control. */
    std::unique_ptr<dealii::SolverControl>                   direct_control;
    std::unique_ptr<dealii::PETScWrappers::SparseDirectMUMPS> direct;
    const dealii::PETScWrappers::MPI::SparseMatrix *          direct_matrix = nullptr;
    unsigned long                                             factorizations = 0;

    /** The iterative solvers' preconditioner of @p matrix. */
    void
    build_preconditioner(const dealii::PETScWrappers::MPI::SparseMatrix &matrix, bool symmetric);

    /** Solve with MUMPS, factorizing @p matrix only when it is new or changed. */
    void
    solve_direct(const dealii::PETScWrappers::MPI::SparseMatrix &matrix,
                 dealii::PETScWrappers::MPI::Vector &            x,
                 const dealii::PETScWrappers::MPI::Vector &      b,
                 bool                                            matrix_changed,
                 bool                                            symmetric);
  };
} // namespace ember
