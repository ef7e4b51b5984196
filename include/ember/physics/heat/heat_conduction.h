#pragma once

#include <deal.II/base/function_parser.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/petsc_sparse_matrix.h>
#include <deal.II/lac/petsc_vector.h>
#include <deal.II/lac/vector.h>

#include <ember/discretization/basis.h>
#include <ember/fields/thermal_operator.h>
#include <ember/physics/physics.h>

#include <memory>
#include <set>

namespace ember
{
  class LinearSolver;
  template <int dim>
  class ThermalField;
  template <int dim>
  class PointHeatSource;

  /**
   * Heat conduction, rho c T_t = div(k grad T) + q, steady or transient
   * (theta scheme: backward Euler or Crank-Nicolson), with fixed-temperature,
   * heat-flux and convective boundaries; rho, c and k from the Material
   * section.
   *
   * The weak form is written once against Basis<dim>, one term a function.
   * Fixed temperatures are imposed strongly (constraints) when the basis
   * interpolates, and by Nitsche's symmetric method otherwise or when the
   * scene asks for it:
   *   a(T, v) - (k grad T.n, v)_D - (k grad v.n, T)_D + (beta k / h T, v)_D.
   *
   * Heat publishes its temperature field (fields::temperature), which others
   * read and hand heat to, and its semi-discrete operator
   * (fields::heat_operator) for integrators that take over its steps. A
   * steady solve with a published temperature-dependent source
   * (fields::heat_source) is Newton's method.
   */
  template <int dim>
  class HeatConduction : public Physics<dim>, public ThermalOperator<dim>
  {
  public:
    static void
    declare_parameters(dealii::ParameterHandler &prm);
    static std::vector<std::string>
    provided_fields();
    static std::vector<FieldRequirement>
    required_fields(const std::set<std::string> &fields_of_others);

    explicit HeatConduction(const SimulationContext<dim> &context);
    ~HeatConduction() override;

    std::string
    name() const override;
    void
    setup() override;
    void
    publish() override;
    void
    connect() override;
    bool
    is_transient() const override;
    /** A transient run assembles at every step: then the scene keeps the shapes. */
    bool
    keeps_shapes() const override;
    StepKind
    step_kind() const override;
    std::string
    describe_step() const override;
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
    add_particle_fields(NamedCoefficients &fields) const override;
    std::vector<MonitoredValue>
    monitored_values(const Probes<dim> *probes) const override;
    ErrorNorms
    compute_errors(const dealii::Function<dim> &exact, double time) const override;
    void
    write_results(JsonValue &results) const override;
    void
    save_state(StateArchive &archive) const override;
    void
    load_state(const StateArchive &archive) override;

    void
    assemble_semidiscrete(double                                    time,
                          dealii::PETScWrappers::MPI::SparseMatrix &mass,
                          dealii::PETScWrappers::MPI::SparseMatrix &stiffness,
                          dealii::PETScWrappers::MPI::Vector &      load) override;
    const dealii::DynamicSparsityPattern &
    sparsity() const override;
    const dealii::AffineConstraints<double> &
    constraints() const override;
    bool
    has_sources() const override;
    bool
    data_depend_on_time() const override;

  private:
    using cell_iterator = typename Basis<dim>::cell_iterator;

    /**
     * What an assembly builds. deal.II adds a cell's right-hand side in
     * another order with its matrix than without, so a step assembles the
     * right-hand side the same way whenever its size is the previous one's:
     * then a resumed run, which must build its matrix again, builds it aside
     * and its steps add the numbers the run it continues added.
     */
    enum class Assembly
    {
      /** Matrix and right-hand side together (a new step size). */
      matrix_and_rhs,
      /** The right-hand side alone (the matrix is kept). */
      rhs_only,
      /** The matrix, and the right-hand side as rhs_only adds it (the first step after resuming). */
      matrix_aside
    };

    /** The weights of one assembly: a theta step from old to new time, or the steady problem. */
    struct StepWeights
    {
      double old_time;
      double new_time;
      bool   steady;
      double theta; ///< implicit weight (1 when steady)
      double mass;  ///< rho c / dt (0 when steady)
    };

    /** What one cell contributes, and where its boundary faces' unknowns sit in it. */
    struct CellSystem
    {
      dealii::FullMatrix<double> matrix;
      dealii::Vector<double>     rhs;
      /**
       * Whether the matrix is wanted: a right-hand side alone needs it only
       * where a cell has unknowns with inhomogeneous constraints (their
       * lifting); elsewhere the kept matrix makes its O(n^2) terms a waste.
       */
      bool with_matrix = true;
    };

    /** The data of one boundary face in a cell's numbering, with T and grad T of the old state. */
    struct FaceState
    {
      const ShapeData<dim> *              data;
      std::vector<unsigned int>           local;
      std::vector<double>                 T;
      std::vector<dealii::Tensor<1, dim>> grad_T;
    };

    SimulationContext<dim> context;

    double      conductivity;
    /** rho c (0 for a steady solve, which needs none). */
    double      rho_c;
    std::string time_integration;
    double      theta;
    bool        use_nitsche = false;
    double      nitsche_penalty;
    bool        has_source;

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

    std::unique_ptr<ThermalField<dim>>       temperature;
    dealii::AffineConstraints<double>        field_constraints;
    /** Constraints with zero boundary values: increments and corrections keep fixed values. */
    dealii::AffineConstraints<double>        homogeneous_constraints;
    dealii::DynamicSparsityPattern           sparsity_pattern;
    dealii::PETScWrappers::MPI::SparseMatrix system_matrix;
    dealii::PETScWrappers::MPI::Vector       system_rhs;
    dealii::PETScWrappers::MPI::Vector       solution; ///< owned work vector of the solves
    std::unique_ptr<LinearSolver>            linear_solver;
    double                                   matrix_time_step  = -1;
    /** Whether system_matrix holds the matrix of matrix_time_step (false after resuming). */
    bool                                     matrix_assembled  = false;
    unsigned long                            linear_iterations = 0;
    unsigned long                            n_solves          = 0;
    /** Cells the basis evaluated during the steps (none when the shapes are kept). */
    unsigned long                            shape_evaluations = 0;
    unsigned int                             last_iterations   = 0;
    /** A temperature-dependent source a coupling publishes for the steady solve, or null. */
    const PointHeatSource<dim> *steady_source = nullptr;
    /** The source of the Newton iteration under way (null outside it). */
    const PointHeatSource<dim> *point_source = nullptr;
    /** Heat the scene's source and flux boundaries gave in the last assembly, per unit time (W). */
    double source_power = 0;
    double flux_power   = 0;

    /** Assemble and solve one theta step from @p old_time to @p new_time (@p time_step 0: steady). */
    void
    solve_step(double old_time, double new_time, double time_step);
    /** Steady Newton iteration with the point source; NoSteadySolution unless it converges. */
    void
    solve_steady_newton(unsigned int max_iterations);
    /** The constraints of fixed temperatures at @p time (strong imposition only). */
    void
    update_constraints(double time);

    void
    assemble(const StepWeights &w, Assembly what, dealii::PETScWrappers::MPI::SparseMatrix &matrix,
             dealii::PETScWrappers::MPI::Vector &rhs);
    /** Mass, conduction and volumetric sources of one cell. */
    void
    add_volume_terms(const cell_iterator &cell, const ShapeData<dim> &data, const StepWeights &w, CellSystem &local);
    /** Flux, convective and Nitsche terms of every boundary face of one cell. */
    void
    add_boundary_terms(const cell_iterator &cell, const ShapeData<dim> &cell_data, const StepWeights &w,
                       CellSystem &local);
    void
    add_flux_terms(const FaceState &face, const StepWeights &w, CellSystem &local);
    void
    add_convective_terms(const FaceState &face, const StepWeights &w, CellSystem &local);
    void
    add_nitsche_terms(const FaceState &face, const StepWeights &w, CellSystem &local);

    /** M_ij = int coefficient v_i v_j, condensed with the homogeneous constraints. */
    void
    assemble_mass(double coefficient, dealii::PETScWrappers::MPI::SparseMatrix &matrix) const;
  };
} // namespace ember
