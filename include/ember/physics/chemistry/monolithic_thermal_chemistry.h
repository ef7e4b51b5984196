#pragma once

#include <deal.II/lac/petsc_block_vector.h>
#include <deal.II/lac/petsc_sparse_matrix.h>
#include <deal.II/lac/petsc_vector.h>
#include <deal.II/sundials/arkode.h>

#include <ember/discretization/quadrature_point_state.h>
#include <ember/discretization/shape_data.h>
#include <ember/physics/chemistry/point_reactors.h>
#include <ember/physics/physics.h>

#include <memory>
#include <vector>

namespace ember
{
  template <int dim>
  class HeatConduction;
  class LinearSolver;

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
   */
  template <int dim>
  class MonolithicThermalChemistry
  {
  public:
    MonolithicThermalChemistry(const SimulationContext<dim> &   context,
                               HeatConduction<dim> &            heat,
                               const ReactionModel &            model,
                               const PointReactors::Settings &  settings,
                               QuadraturePointState &           state);
    ~MonolithicThermalChemistry();

    /**
     * Advance heat's temperature and the mass fractions in @p state from t
     * to t + dt. With a stop temperature, a step that would pass it ends
     * just before the crossing, whose time is returned (-1: no crossing).
     */
    double
    advance(double t, double dt);

    /** End steps at the moment the peak temperature reaches @p T (0: never). */
    void
    set_stop_temperature(const double T)
    {
      stop_temperature = T;
    }

    /** Start afresh at the next advance() (the state was reset from outside). */
    void
    restart_integrator()
    {
      restart = true;
    }

    /** Counters summed over the ranks. */
    PointReactors::Statistics
    statistics() const;

  private:
    using VectorType = dealii::PETScWrappers::MPI::BlockVector;

    const SimulationContext<dim> &context;
    HeatConduction<dim> &         heat;
    const ReactionModel &         model;
    PointReactors::Settings       settings;
    QuadraturePointState &        state;
    unsigned int                  m; ///< species

    /** Shape values of heat's basis at each owned cell, computed once. */
    struct CellShape
    {
      std::vector<dealii::types::global_dof_index> dof_indices;
      dealii::Table<2, double>                     values;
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

    void
    create_integrator(double t, double dt);
    /** counters = previous + the current integrator's totals. */
    void
    read_counters();
    /** Integrate @p y from @p t0 to @p t1 (throws IgnitionReached). */
    void
    integrate(VectorType &y, double t0, double t1);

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
  };
} // namespace ember
