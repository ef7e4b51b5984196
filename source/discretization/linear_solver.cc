#include <deal.II/lac/petsc_solver.h>
#include <deal.II/lac/solver_control.h>

#include <ember/base/input_error.h>
#include <ember/base/patterns.h>
#include <ember/base/scene.h>
#include <ember/discretization/linear_solver.h>

#include <algorithm>
#include <sstream>

namespace ember
{
  void
  LinearSolver::declare_parameters(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Linear solver");
    prm.declare_entry("Solver",
                      "cg-amg",
                      dealii::Patterns::Selection("cg-amg|cg-jacobi|mumps"),
                      "cg-amg: conjugate gradients with hypre BoomerAMG; cg-jacobi: conjugate "
                      "gradients with the diagonal, cheaper where AMG finds nothing to coarsen (CRK's "
                      "transient steps in 3d, whose every entry is positive: 4.9x faster on 4913 "
                      "particles); mumps: sparse direct. Nonsymmetric systems take GMRES instead of CG.");
    prm.declare_entry("Relative tolerance",
                      "1e-10",
                      Patterns::Positive(),
                      "Iterate until the (preconditioned) residual is below this fraction of the "
                      "smaller of the right-hand side and the initial residual b - A x0, x0 the "
                      "current state: a small change a step makes is not lost against a large "
                      "right-hand side.");
    prm.declare_entry("Maximum iterations",
                      "1000",
                      dealii::Patterns::Integer(1),
                      "Iterations after which an iterative solve counts as failed.");
    prm.declare_entry("AMG strong threshold",
                      "automatic",
                      Patterns::Optional(dealii::Patterns::Double(0, 1), "automatic"),
                      "BoomerAMG's strength threshold, a number in [0, 1], or automatic: 0.25 for a "
                      "finite element's matrix, 0.7 for reproducing kernels', whose wide stencils "
                      "coarsen into dense levels at 0.25 (a CRK step on 66,049 particles in 2d "
                      "solves 3x faster at 0.7; verification/heat_transient_scaling).");
    prm.leave_subsection();
  }

  namespace
  {
    /** The scene's threshold, or the automatic one of the matrices' stencil. */
    double
    read_strong_threshold(const Scene &scene, const std::string &path, const LinearSolver::Stencil stencil)
    {
      if (scene.get(path) == "automatic")
        return stencil == LinearSolver::Stencil::wide ? 0.7 : 0.25;
      return scene.get_double(path); // the pattern admits nothing else
    }
  } // namespace

  LinearSolver::Stencil
  LinearSolver::stencil_of(const Scene &scene)
  {
    return scene.get("Discretization/Method") == "fe" ? Stencil::compact : Stencil::wide;
  }

  LinearSolver::LinearSolver(const Scene &      scene,
                             const std::string &section,
                             MPI_Comm           mpi_communicator,
                             const Stencil      stencil)
    : section(section)
    , solver_type(scene.get(section + "/Linear solver/Solver"))
    , relative_tolerance(scene.get_positive_double(section + "/Linear solver/Relative tolerance"))
    , maximum_iterations(scene.get_integer(section + "/Linear solver/Maximum iterations"))
    , strong_threshold(read_strong_threshold(scene, section + "/Linear solver/AMG strong threshold", stencil))
    , mpi_communicator(mpi_communicator)
  {}

  void
  LinearSolver::solve_direct(const dealii::PETScWrappers::MPI::SparseMatrix &matrix,
                             dealii::PETScWrappers::MPI::Vector &            x,
                             const dealii::PETScWrappers::MPI::Vector &      b,
                             const bool                                      matrix_changed,
                             const bool                                      symmetric)
  {
    // deal.II's MUMPS solver sets PETSc's operator at its first solve and
    // keeps the factorization in it: a new solver object for a new or
    // changed matrix, the kept one otherwise.
    if (!direct || matrix_changed || direct_matrix != &matrix)
      {
        direct_control = std::make_unique<dealii::SolverControl>(maximum_iterations, 0);
        direct = std::make_unique<dealii::PETScWrappers::SparseDirectMUMPS>(*direct_control, mpi_communicator);
        direct->set_symmetric_mode(symmetric);
        direct_matrix = &matrix;
        ++factorizations;
      }
    direct_control->set_tolerance(relative_tolerance * b.l2_norm());
    direct->solve(matrix, x, b);
  }

  unsigned long
  LinearSolver::n_factorizations() const
  {
    return factorizations;
  }

  const std::string &
  LinearSolver::type() const
  {
    return solver_type;
  }

  void
  LinearSolver::build_preconditioner(const dealii::PETScWrappers::MPI::SparseMatrix &matrix, const bool symmetric)
  {
    if (solver_type == "cg-jacobi")
      {
        auto jacobi = std::make_unique<dealii::PETScWrappers::PreconditionJacobi>();
        jacobi->initialize(matrix);
        preconditioner = std::move(jacobi);
        return;
      }
    dealii::PETScWrappers::PreconditionBoomerAMG::AdditionalData data;
    data.symmetric_operator = symmetric;
    data.strong_threshold   = strong_threshold;
    auto amg                = std::make_unique<dealii::PETScWrappers::PreconditionBoomerAMG>();
    amg->initialize(matrix, data);
    preconditioner = std::move(amg);
  }

  unsigned int
  LinearSolver::solve(const dealii::PETScWrappers::MPI::SparseMatrix &matrix,
                      dealii::PETScWrappers::MPI::Vector &            x,
                      const dealii::PETScWrappers::MPI::Vector &      b,
                      const bool                                      matrix_changed,
                      const bool                                      symmetric)
  {
    const double b_norm = b.l2_norm();
    if (b_norm == 0)
      {
        x = 0;
        return 0;
      }
    if (solver_type == "mumps")
      {
        solve_direct(matrix, x, b, matrix_changed, symmetric);
        return 1;
      }
    // Iterate on the correction d to the initial guess (the current state),
    // A d = b - A x, until the residual PETSc measures (the preconditioned
    // one, |B r|) is Relative tolerance times the smaller of |b| (the
    // criterion of a solve from zero) and its start |B r0| (the change a step
    // makes): relative to |b| alone, a step whose change is small against
    // the mass term (a short step, a weak source) stopped before it started
    // and lost the change.
    if (matrix_changed || !preconditioner)
      build_preconditioner(matrix, symmetric);
    dealii::PETScWrappers::MPI::Vector residual(b), correction(b);
    matrix.vmult(residual, x);
    residual.sadd(-1.0, 1.0, b);
    preconditioner->vmult(correction, residual);
    const double start = correction.l2_norm();
    // |B r| has the units of x: below 1e-14 |x| it is the round-off of x
    // itself, which no iteration improves (a Newton tail must not chase it).
    const double target = std::max(relative_tolerance * std::min(b_norm, start), 1e-14 * x.l2_norm());
    if (start <= target)
      return 0;
    dealii::SolverControl control(maximum_iterations, target);
    correction = 0;
    try
      {
        if (symmetric)
          {
            dealii::PETScWrappers::SolverCG cg(control, mpi_communicator);
            cg.solve(matrix, correction, residual, *preconditioner);
          }
        else
          {
            dealii::PETScWrappers::SolverGMRES gmres(
              control, mpi_communicator, dealii::PETScWrappers::SolverGMRES::AdditionalData(100));
            gmres.solve(matrix, correction, residual, *preconditioner);
          }
        x += correction;
      }
    catch (const dealii::SolverControl::NoConvergence &e)
      {
        std::ostringstream message;
        message << section << ": the " << solver_type << " linear solve did not converge in "
                << e.last_step << " iterations (residual " << e.last_residual << ", target "
                << control.tolerance() << "); raise " << section
                << "/Linear solver/Maximum iterations or choose Solver = mumps";
        throw RunError(message.str());
      }
    return control.last_step();
  }
} // namespace ember
