#pragma once

#include <deal.II/lac/petsc_block_vector.h>
#include <deal.II/lac/petsc_sparse_matrix.h>
#include <deal.II/lac/petsc_vector.h>
#include <deal.II/sundials/arkode.h>

#include <ember/coupling/coupling.h>
#include <ember/discretization/shape_data.h>
#include <ember/kinetics/ignition.h>
#include <ember/kinetics/point_reactors.h>
#include <ember/kinetics/reactor_states.h>

#include <memory>
#include <vector>

namespace ember
{
  class LinearSolver;
  template <int dim>
  class ThermalField;
  template <int dim>
  class ThermalOperator;

  /**
   * The temperature field and the reaction progress at every quadrature
   * point integrated as one implicit ARKODE system:
   *     M dT/dt = b(t) - K T + R(T, Y),   R_i = int v_i rho q(T_h, Y) dV,
   *     dY_p/dt = r(T_h(x_p), Y_p)         at every point p,
   * with heat's mass matrix M, stiffness K (boundary terms included) and
   * loads b. The unknowns are a two-block PETSc vector (temperature
   * coefficients; mass fractions at the owned points).
   *
   * Newton's systems (M - gamma J) x = b are solved exactly: the mass
   * fractions are point-local, so they are eliminated point by point,
   *     x_Y = B^-1 (b_Y + gamma r_T T'),   B = I - gamma r_Y,
   * which leaves the condensed temperature system
   *     (M + gamma K - gamma int v rho (q_T + gamma q_Y B^-1 r_T) v) x_T
   *         = b_T + gamma int v rho q_Y B^-1 b_Y,
   * assembled with heat's sparsity and solved by PETSc (heat's linear solver
   * settings, GMRES since it may be indefinite near runaway).
   *
   * As a coupling of heat and chemistry it takes over both: it reads heat's
   * operator (fields::heat_operator), integrates the temperature field
   * (fields::temperature) and the reacting points' mass fractions
   * (fields::reactor_states) together, and stops a step at the ignition
   * temperature, reporting the crossing (fields::ignition). When the field
   * changed from outside since its last step (mechanics gave it heat), it
   * starts again from the field as it is.
   */
  template <int dim>
  class MonolithicThermalChemistry : public Coupling<dim>
  {
  public:
    explicit MonolithicThermalChemistry(const SimulationContext<dim> &context);
    ~MonolithicThermalChemistry() override;

    std::string
    name() const override;
    void
    connect() override;
    std::vector<std::string>
    takes_over() const override;
    std::string
    describe_step() const override;
    /** Advance the temperature and the mass fractions from t to t + dt. */
    void
    advance(double t, double dt) override;
    void
    write_results(JsonValue &results) const override;
    void
    save_state(StateArchive &archive) override;
    void
    load_state(const StateArchive &archive) override;

  private:
    using VectorType = dealii::PETScWrappers::MPI::BlockVector;

    const SimulationContext<dim> &context;
    ThermalField<dim> *           temperature   = nullptr;
    ThermalOperator<dim> *        heat_operator = nullptr;
    const ReactionModel *         model         = nullptr;
    ReactorStates *               state         = nullptr;
    IgnitionRecord *              ignition      = nullptr;
    PointReactors::Settings       settings;
    /** rho: the reaction heat per volume is rho q. */
    double                        rho;
    unsigned int                  m = 0; ///< species
    /** The field's version after our last step: another change restarts the integrator. */
    unsigned long version_seen = 0;
    /** Reaction heat of the steps so far (J), one-step depleting models only. */
    double released = 0;

    /** Shape values of heat's basis at each owned cell, computed once. */
    struct CellShape
    {
      std::vector<dealii::types::global_dof_index> dof_indices;
      PointMajorTable<double>                      values;
      std::vector<double>                          JxW;
      unsigned int                                 first_point;
    };
    std::vector<CellShape> cells;
    /** Locally owned unknowns held at a fixed temperature. */
    std::vector<dealii::types::global_dof_index> fixed_rows;

    std::vector<dealii::IndexSet>            partitioning;
    dealii::PETScWrappers::MPI::SparseMatrix mass, stiffness, newton_matrix;
    dealii::PETScWrappers::MPI::Vector       load;
    /** Scratch: owned + relevant temperature coefficients, reused by every evaluation. */
    mutable dealii::PETScWrappers::MPI::Vector ghosted;
    double                                   load_time = -1;
    bool                                     time_dependent_data;
    std::unique_ptr<LinearSolver>            newton_solver, mass_solver;
    bool                                     mass_solver_ready = false;

    /** The Jacobian of the point rates at the last linearization. */
    std::vector<double> q_T, q_Y, r_T, r_Y;
    unsigned long       jacobian_version = 0, assembled_version = static_cast<unsigned long>(-1);
    double              assembled_gamma  = 0;

    PointReactors::Statistics counters;
    std::unique_ptr<dealii::SUNDIALS::ARKode<VectorType>> ode;

    /** Thrown by the right-hand side when a stage passes the stop temperature. */
    struct IgnitionReached
    {};
    double                    stop_temperature = 0;
    PointReactors::Statistics previous; ///< counters of integrators replaced by a restart
    ArkodeStallGuard guard{"monolithic ARKODE",
                           "set Chemistry/Ignition temperature, shorten Time/Time step, tighten "
                           "Chemistry/ARKODE tolerances or use Heat/Linear solver/Solver = mumps"};
    bool             restart = false;

    /** The shape values, weights and first point of every owned cell. */
    void
    copy_cell_shapes();
    /** The two blocks of unknowns: temperature coefficients and mass fractions. */
    void
    partition_unknowns();
    /** The owned rows of fixed temperatures; constraints between unknowns are refused. */
    void
    find_fixed_rows();
    /** Matrices and vectors of the system, with heat's sparsity. */
    void
    allocate_system();
    void
    create_integrator(double t, double dt);
    /** counters = previous + the current integrator's totals. */
    void
    read_counters();
    /** Integrate @p y from @p t0 to @p t1 (throws IgnitionReached). */
    void
    integrate(VectorType &y, double t0, double t1);
    /**
     * One step of the system from t to t + dt; a step that would pass the
     * stop temperature ends just before the crossing, whose time is
     * returned (-1: no crossing).
     */
    double
    integrate_step(double t, double dt);
    /** Book the reaction heat of the step (mass fractions @p before) in the field's ledger. */
    void
    book_reaction_heat(const std::vector<double> &before);
    /** Counters summed over the ranks. */
    PointReactors::Statistics
    statistics() const;

    void
    update_load(double t);
    /** Temperature at every owned point from the (owned) coefficients @p T. */
    void
    temperature_at_points(const dealii::PETScWrappers::MPI::Vector &T, std::vector<double> &values) const;
    /** int v_i w_p at the points, condensed, into @p out. */
    void
    integrate_point_values(const std::vector<double> &w, dealii::PETScWrappers::MPI::Vector &out) const;
    int
    rhs(const VectorType &y, VectorType &f);
    void
    linearize(const VectorType &y);
    int
    solve_newton(VectorType &x, const VectorType &b, double gamma);
    /** J v of the linearized system at the last linearize(). */
    void
    jacobian_times(const VectorType &v, VectorType &Jv);
    /** x = M^-1 b (identity on the mass fractions); nonzero if the solve fails. */
    int
    solve_mass_system(VectorType &x, const VectorType &b);
  };
} // namespace ember
