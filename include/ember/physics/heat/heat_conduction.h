#pragma once

#include <deal.II/base/function_parser.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/petsc_sparse_matrix.h>
#include <deal.II/lac/petsc_vector.h>

#include <ember/discretization/basis.h>
#include <ember/discretization/linear_solver.h>
#include <ember/physics/physics.h>

#include <memory>
#include <set>

namespace ember
{
  /**
   * Heat conduction, rho c T_t = div(k grad T) + q, steady or transient
   * (theta scheme: backward Euler or Crank-Nicolson), with fixed-temperature,
   * heat-flux and convective boundaries.
   *
   * The weak form is written once against Basis<dim>. Fixed temperatures are
   * imposed strongly (constraints) when the basis interpolates, and by
   * Nitsche's symmetric method otherwise or when the scene asks for it:
   *   a(T, v) - (k grad T.n, v)_D - (k grad v.n, T)_D + (beta k / h T, v)_D.
   */
  template <int dim>
  class HeatConduction : public Physics<dim>
  {
  public:
    static void
    declare_parameters(dealii::ParameterHandler &prm);

    explicit HeatConduction(const SimulationContext<dim> &context);

    std::string
    name() const override;
    std::vector<std::string>
    provided_fields() const override;
    void
    setup() override;
    bool
    is_transient() const override;
    void
    initialize(double start_time) override;
    void
    solve_steady() override;
    void
    advance(double time, double time_step) override;
    dealii::types::global_dof_index
    n_unknowns() const override;
    void
    add_output(dealii::DataOut<dim> &data_out) const override;
    void
    write_particle_output(const std::string &directory, unsigned int index) const override;
    std::vector<std::pair<std::string, double>>
    monitored_values(const std::vector<dealii::Point<dim>> &points) const override;
    ErrorNorms
    compute_errors(const dealii::Function<dim> &exact, double time) const override;
    void
    write_results(JsonValue &results) const override;

  private:
    SimulationContext<dim> context;

    // Material and scheme.
    double      density;
    double      specific_heat;
    double      conductivity;
    std::string time_integration;
    double      theta;
    bool        use_nitsche;
    double      nitsche_penalty;

    // Data of the problem, functions of x and t.
    std::unique_ptr<dealii::FunctionParser<dim>> source;
    std::unique_ptr<dealii::FunctionParser<dim>> initial_temperature;
    std::unique_ptr<dealii::FunctionParser<dim>> fixed_temperature;
    std::unique_ptr<dealii::FunctionParser<dim>> heat_flux;
    std::unique_ptr<dealii::FunctionParser<dim>> ambient_temperature;
    double                                       heat_transfer_coefficient;

    std::set<dealii::types::boundary_id> fixed_ids;
    std::set<dealii::types::boundary_id> flux_ids;
    std::set<dealii::types::boundary_id> convective_ids;

    std::unique_ptr<Basis<dim>>                basis;
    dealii::AffineConstraints<double>          constraints;
    dealii::PETScWrappers::MPI::SparseMatrix   system_matrix;
    dealii::PETScWrappers::MPI::Vector         system_rhs;
    dealii::PETScWrappers::MPI::Vector         solution;       ///< owned entries
    dealii::PETScWrappers::MPI::Vector         ghosted;        ///< owned + relevant
    std::unique_ptr<LinearSolver>              linear_solver;
    double                                     matrix_time_step = -1;
    unsigned long                              linear_iterations = 0;
    unsigned long                              n_solves          = 0;
    unsigned int                               last_iterations   = 0;

    /**
     * Assemble and solve one theta step from @p old_time to @p new_time
     * (@p time_step 0: the steady problem).
     */
    void
    solve_step(double old_time, double new_time, double time_step);

    void
    assemble(double old_time, double new_time, double time_step, bool rebuild_matrix);
  };
} // namespace ember
