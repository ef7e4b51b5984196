#pragma once

#include <deal.II/base/function_parser.h>
#include <deal.II/lac/petsc_vector.h>
#include <deal.II/lac/vector.h>

#include <ember/discretization/basis.h>
#include <ember/discretization/quadrature_point_state.h>
#include <ember/materials/material_model.h>
#include <ember/physics/mechanics/energy_account.h>
#include <ember/physics/mechanics/kinematics.h>
#include <ember/physics/mechanics/rigid_wall.h>
#include <ember/physics/physics.h>

#include <array>
#include <map>
#include <memory>
#include <set>
#include <vector>

namespace ember
{
  template <int dim>
  class HeatConduction;

  /**
   * Explicit total-Lagrangian dynamics of a solid (doc/mechanics.md):
   *
   *   int w . rho0 u_tt dV + int Grad w : P(F) dV = int_G w . t dA,  F = I + Grad u,
   *
   * the displacement a vector of dim copies of the scene's scalar basis (FE
   * or CRK), the mass matrix lumped by row sums, advanced by central
   * differences (velocity Verlet) in sub-steps limited by the CFL condition
   * inside each step advance(t, dt) of the simulation's clock.
   *
   * Boundary conditions: prescribed velocity per component and symmetry
   * planes (strongly on FE nodes; on CRK by a penalty with a consistency
   * term, see apply_boundary_forces()), tractions, and a rigid frictionless
   * wall by penalty contact. Energies are accounted every step.
   */
  template <int dim>
  class Mechanics : public Physics<dim>
  {
  public:
    static void
    declare_parameters(dealii::ParameterHandler &prm);

    explicit Mechanics(const SimulationContext<dim> &context);

    std::string
    name() const override;
    std::vector<std::string>
    provided_fields() const override;
    void
    setup() override;
    void
    connect(const std::vector<Physics<dim> *> &all) override;
    bool
    is_transient() const override;
    void
    initialize(double start_time) override;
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

    /** The heat mechanics handed to heat's field so far (J): the plastic share and all the viscous work. */
    double
    plastic_heat_given_to_heat() const;
    /** int rho c (T - T0) dV of heat's field (J; 0 without heat). */
    double
    heat_content_gain() const;

  private:
    using cell_iterator = typename Basis<dim>::cell_iterator;

    SimulationContext<dim>         context;
    std::unique_ptr<MaterialModel> material;
    MechanicsGeometry              geometry;
    double                         cfl_safety;
    double                         penalty_factor;
    /** Coefficients C2 (quadratic) and C1 (linear) of the artificial bulk viscosity. */
    double                         viscosity_quadratic;
    double                         viscosity_linear;
    double                         temperature;
    bool                           use_mean_dilatation;
    double                         energy_error_limit;
    /** Fraction of the plastic work that becomes heat (Taylor-Quinney coefficient). */
    double                         plastic_work_to_heat;
    /** Specific heat of the adiabatic point update (J/(kg K)), when heat is not enabled. */
    double                         specific_heat;
    /** The enabled heat physics, if any: the temperature comes from it and the plastic heat goes to it. */
    HeatConduction<dim> *          heat = nullptr;
    /** int rho c T dV of heat's field at the start, and the plastic heat handed over since. */
    double                         initial_heat_content = 0;
    double                         plastic_heat         = 0;
    /** ... of which the work of the bulk viscosity (all of it becomes heat). */
    double                         viscous_heat         = 0;
    double                         minimum_step_fraction;
    double                         initial_stable_step = 0;
    unsigned int                   verified_component;

    std::array<std::unique_ptr<dealii::FunctionParser<dim>>, dim> initial_displacement;
    std::array<std::unique_ptr<dealii::FunctionParser<dim>>, dim> initial_velocity;
    std::array<std::unique_ptr<dealii::FunctionParser<dim>>, dim> prescribed_velocity;
    std::array<std::unique_ptr<dealii::FunctionParser<dim>>, dim> traction;
    std::array<bool, dim>                                         prescribed_component{};

    std::set<dealii::types::boundary_id> velocity_ids;
    std::set<dealii::types::boundary_id> symmetry_ids;
    std::set<dealii::types::boundary_id> traction_ids;
    std::set<dealii::types::boundary_id> contact_ids;
    /** Whether the wall also pulls contact faces back (they slide but never leave). */
    bool                                 bilateral_wall = false;
    /** The impact face whose radius is reported (the contact boundaries unless named). */
    std::set<dealii::types::boundary_id> impact_face_ids;
    RigidWall<dim>                       wall;

    std::unique_ptr<Basis<dim>> basis;
    /** Owned unknowns of one component, in the order of the owned index set. */
    std::vector<dealii::types::global_dof_index> owned_indices;
    std::vector<double>                           lumped_mass;
    /** Per component, per owned unknown: displacement, velocity, force. */
    std::array<std::vector<double>, dim> u, v, f;
    /** The part of f that boundaries apply (work is external). */
    std::array<std::vector<double>, dim> f_boundary;
    /** Ghosted displacement coefficients, per component, for the force loop and output. */
    std::array<dealii::PETScWrappers::MPI::Vector, dim> displacement;
    mutable std::array<dealii::PETScWrappers::MPI::Vector, dim> owned_work_vector;
    mutable std::array<dealii::PETScWrappers::MPI::Vector, dim> velocity_output;
    mutable dealii::Vector<float>                                cell_plastic_strain;
    /** Force accumulators (owned), kept to avoid re-allocation every sub-step. */
    std::array<dealii::PETScWrappers::MPI::Vector, dim> internal_force, boundary_force;
    /** The locally relevant unknowns and, per component, the displacement there. */
    std::vector<dealii::types::global_dof_index> relevant_indices;
    std::array<std::vector<double>, dim>          relevant_u;
    /** Positions in relevant_indices of each cached cell's unknowns. */
    mutable std::vector<std::vector<unsigned int>> cell_relevant;

    /**
     * Unknowns held strongly (FE): owned position k, component c, and whether
     * the velocity is prescribed (else zero: a symmetry plane); @p position
     * is the node's reference position.
     */
    struct HeldUnknown
    {
      unsigned int       k;
      unsigned int       component;
      bool               prescribed;
      dealii::Point<dim> position;
    };
    std::vector<HeldUnknown> held;
    bool                     strong_boundaries;

    /** Material state of every point; the layout is in mechanics.cc. */
    QuadraturePointState point_state;
    /** Prescribed displacement at CRK boundary face points (penalty), by face and point. */
    std::vector<std::vector<dealii::Tensor<1, dim>>> face_displacement;
    std::vector<int>                                 face_slot; ///< cell * faces + face -> slot

    /**
     * Call @p f(g, face data) for every locally owned face with a prescribed
     * velocity (CRK penalty faces), g the displacement its points are pulled to.
     */
    template <typename Function>
    void
    for_each_prescribed_face(const Function &f);

    double        time_now         = 0;
    double        stable_step      = 0;
    double        smallest_step    = 0;
    double        reference_modulus = 0; ///< rho0 c0^2 of the virgin material
    unsigned long n_substeps       = 0;
    double        max_plastic_strain = 0;
    double        max_energy_error   = 0;
    double        max_contact_penetration = 0;
    EnergyAccount energy;
    mutable double last_output_time = 0;

    /**
     * Shape data of a cell (at the standard quadrature) and of a boundary
     * face, computed on first use and kept: the reference configuration does
     * not change, and an explicit run asks for them at every sub-step (RK
     * shape functions are expensive to evaluate).
     */
    const ShapeData<dim> &
    cell_shape(const cell_iterator &cell) const;
    const ShapeData<dim> &
    face_shape(const cell_iterator &cell, unsigned int face) const;
    mutable std::vector<std::unique_ptr<ShapeData<dim>>> cell_shapes;
    mutable std::map<unsigned int, ShapeData<dim>>        face_shapes;

    void
    assemble_lumped_mass();
    void
    find_held_unknowns();
    /**
     * Compute f = f_boundary - f_int at the current displacement, updating
     * the material state over an increment @p dt, and the stable time step.
     * @p t is the time of the displacement.
     */
    void
    compute_forces(double t, double dt);

    /**
     * Add the artificial bulk viscosity of one cell to its points' stresses
     * @p P, book its work as dissipated energy (and, without heat, as point
     * heat) and shorten the stable @p step; @p length and @p wave_speed are
     * the cell's current length and fastest wave.
     */
    void
    add_bulk_viscosity(const typename dealii::Triangulation<dim>::active_cell_iterator &cell,
                       const std::vector<dealii::Tensor<2, 3>> &                       F,
                       const std::vector<double> &                                     W,
                       double                                                          length,
                       double                                                          wave_speed,
                       double                                                          dt,
                       std::vector<dealii::Tensor<2, 3>> &                             P,
                       double &                                                        dissipated,
                       double &                                                        step,
                       dealii::Point<dim> &                                            step_place);
    /** One velocity-Verlet step from time_now over @p dt. */
    void
    substep(double dt);
    void
    impose_held_velocities(double t);
    /** Push u into the ghosted PETSc vectors. */
    void
    communicate_displacement();
    double
    kinetic_energy() const;
    /** Hand the plastic heat of the last macro step to heat, and read its temperature at the points. */
    void
    exchange_heat();
    /** Heat's temperature at the points, which the material sees. */
    void
    read_heat_temperature();
    /** int rho c T dV of heat's temperature field. */
    double
    heat_content() const;
    /**
     * From the current positions of the mesh vertices: their extent along the
     * last axis (@p length) and the largest distance from that axis of a
     * vertex of the impact face (@p impact_radius).
     */
    void
    deformed_extent(double &length, double &impact_radius) const;
  };
} // namespace ember
