#include <deal.II/lac/petsc_solver.h>
#include <deal.II/lac/solver_control.h>

#include <ember/base/input_error.h>
#include <ember/base/scene.h>
#include <ember/discretization/linear_solver.h>

#include <sstream>

namespace ember
{
  void
  LinearSolver::declare_parameters(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Linear solver");
    prm.declare_entry("Solver",
                      "cg-amg",
                      dealii::Patterns::Selection("cg-amg|mumps"),
                      "cg-amg: conjugate gradients with hypre BoomerAMG; mumps: sparse direct.");
    prm.declare_entry("Relative tolerance",
                      "1e-10",
                      dealii::Patterns::Double(0),
                      "Iterate until the residual norm is below this fraction of the right-hand side's.");
    prm.declare_entry("Maximum iterations",
                      "1000",
                      dealii::Patterns::Integer(1),
                      "Iterations after which an iterative solve counts as failed.");
    prm.declare_entry("AMG strong threshold",
                      "0.25",
                      dealii::Patterns::Double(0, 1),
                      "BoomerAMG's strength threshold; wide, dense stencils (CRK, mass-dominated "
                      "transient steps) may coarsen better with larger values such as 0.5-0.8.");
    prm.leave_subsection();
  }

  LinearSolver::LinearSolver(const Scene &      scene,
                             const std::string &section,
                             MPI_Comm           mpi_communicator)
    : section(section)
    , solver_type(scene.get(section + "/Linear solver/Solver"))
    , relative_tolerance(scene.get_positive_double(section + "/Linear solver/Relative tolerance"))
    , maximum_iterations(scene.get_integer(section + "/Linear solver/Maximum iterations"))
    , strong_threshold(scene.get_double(section + "/Linear solver/AMG strong threshold"))
    , mpi_communicator(mpi_communicator)
  {}

  const std::string &
  LinearSolver::type() const
  {
    return solver_type;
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
    dealii::SolverControl control(maximum_iterations, relative_tolerance * b_norm);
    try
      {
        if (solver_type == "mumps")
          {
            dealii::PETScWrappers::SparseDirectMUMPS direct(control, mpi_communicator);
            direct.set_symmetric_mode(symmetric);
            direct.solve(matrix, x, b);
            return 1;
          }
        if (matrix_changed || !amg)
          {
            dealii::PETScWrappers::PreconditionBoomerAMG::AdditionalData data;
            data.symmetric_operator = symmetric;
            data.strong_threshold   = strong_threshold;
            amg = std::make_unique<dealii::PETScWrappers::PreconditionBoomerAMG>();
            amg->initialize(matrix, data);
          }
        if (symmetric)
          {
            dealii::PETScWrappers::SolverCG cg(control, mpi_communicator);
            cg.solve(matrix, x, b, *amg);
          }
        else
          {
            dealii::PETScWrappers::SolverGMRES gmres(
              control, mpi_communicator, dealii::PETScWrappers::SolverGMRES::AdditionalData(100));
            gmres.solve(matrix, x, b, *amg);
          }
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
