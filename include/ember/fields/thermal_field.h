#pragma once

#include <deal.II/base/timer.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/petsc_sparse_matrix.h>
#include <deal.II/lac/petsc_vector.h>

#include <ember/discretization/quadrature_point_state.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace ember
{
  class Scene;
  class StateArchive;
  class LinearSolver;
  template <int dim>
  class Discretization;
  template <int dim>
  class Domain;

  /**
   * The temperature field T^h on the scene's basis, as every physics and
   * coupling sees it (fields::temperature). Heat solves for it and owns it;
   * others read it at their points and hand it heat they released.
   *
   * Heat handed over at the points (J/m^3) enters by L2 projection of the
   * temperature increments onto the basis, which conserves the increment's
   * integral, so the field's content int rho c T dV grows by exactly the
   * heat given. Every contribution is booked in the field's energy ledger by
   * its contributor, the account the coupled energy balance checks.
   */
  template <int dim>
  class ThermalField
  {
  public:
    ThermalField(const Discretization<dim> &discretization,
                 const Domain<dim> &        domain,
                 double                     volumetric_heat_capacity,
                 const Scene &              scene,
                 dealii::TimerOutput &      timer);
    ~ThermalField();

    /**
     * The constraints that hold the field (fixed temperatures, hanging
     * nodes), the same with zero boundary values, and the sparsity of the
     * basis; given by heat at its setup and kept by reference.
     */
    void
    attach(const dealii::AffineConstraints<double> &constraints,
           const dealii::AffineConstraints<double> &homogeneous_constraints,
           const dealii::DynamicSparsityPattern &   sparsity);

    /** Replace the coefficients (owned entries; the constraints are applied). */
    void
    set(const dealii::PETScWrappers::MPI::Vector &owned_coefficients);
    /**
     * Start from @p owned_coefficients as they are: an initial field need
     * not meet the fixed temperatures, which hold from the first step on.
     */
    void
    set_initial(const dealii::PETScWrappers::MPI::Vector &owned_coefficients);
    /** Ghosted coefficients: owned and locally relevant entries. */
    const dealii::PETScWrappers::MPI::Vector &
    coefficients() const;
    /** Owned coefficients. */
    const dealii::PETScWrappers::MPI::Vector &
    owned_coefficients() const;

    /** T^h at the basis' cell quadrature points of every owned cell, into component @p c of @p out. */
    void
    values_at_points(QuadraturePointState &out, unsigned int c) const;

    /**
     * Add the heat @p energy_density (J/m^3, component @p c) given at the
     * cell quadrature points, booked as @p contributor; returns the heat
     * added, int q dV (J), the same on every rank. Fixed temperatures keep
     * their values.
     */
    double
    add_heat(const QuadraturePointState &energy_density, unsigned int c, const std::string &contributor);

    /** Book @p joules that entered the field by other means (a heat source), as @p contributor. */
    void
    book(const std::string &contributor, double joules);

    /** Energy that entered the field since the start, by contributor, in the order first booked. */
    const std::vector<std::pair<std::string, double>> &
    energy_ledger() const;

    /** int rho c T dV (J), the same on every rank. */
    double
    content() const;

    /**
     * Say that heat enters or leaves the field in a way nobody books (fixed
     * temperatures, convection, the reactions of a mechanism whose heat
     * cannot be told from its state): the ledger then does not close the
     * account, for @p reason.
     */
    void
    note_unbooked(const std::string &reason);
    /** Why the ledger is incomplete, "; "-separated ("" when every way heat comes and goes is booked). */
    const std::string &
    unbooked() const;

    /**
     * Say that the field's own solver does not conserve heat exactly (VCI's
     * corrected test gradients in conduction), for @p reason: the account's
     * difference is then reported but not enforced.
     */
    void
    note_not_conservative(const std::string &reason);
    const std::string &
    not_conservative() const;

    /** Whether the field's solver steps it in time (false: one steady solve); set by heat. */
    void
    set_evolves_in_time(bool evolves);
    bool
    evolves_in_time() const;

    /** rho c (J/(m^3 K)). */
    double
    volumetric_heat_capacity() const;

    /** Keep the coefficients, the ledger and the change count in @p archive under @p key. */
    void
    save_state(StateArchive &archive, const std::string &key) const;
    /** Read back what save_state() kept (the attached constraints are those of the checkpointed run). */
    void
    load_state(const StateArchive &archive, const std::string &key);

    /** Counts the changes of the field: an integrator that keeps its own copy restarts when it moved. */
    unsigned long
    version() const;

    const Discretization<dim> &
    discretization() const;

  private:
    const Discretization<dim> &                 space;
    const Domain<dim> &                         domain;
    double                                      rho_c;
    const Scene &                               scene;
    dealii::TimerOutput &                       timer;
    const dealii::AffineConstraints<double> *   constraints             = nullptr;
    const dealii::AffineConstraints<double> *   homogeneous_constraints = nullptr;
    const dealii::DynamicSparsityPattern *      sparsity                = nullptr;
    dealii::PETScWrappers::MPI::Vector          owned;
    dealii::PETScWrappers::MPI::Vector          ghosted;
    dealii::PETScWrappers::MPI::SparseMatrix    projection_matrix;
    std::unique_ptr<LinearSolver>               projection_solver;
    unsigned long                               changes = 0;
    std::string                                 unbooked_reasons;
    std::string                                 nonconservative_reasons;
    bool                                        evolves = true;
    std::vector<std::pair<std::string, double>> ledger;

    /** Solve M x = rhs with the mass matrix of the basis (assembled on first use). */
    void
    project(const dealii::PETScWrappers::MPI::Vector &rhs, dealii::PETScWrappers::MPI::Vector &x);
  };
} // namespace ember
