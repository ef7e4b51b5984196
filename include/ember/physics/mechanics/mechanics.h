#pragma once

#include <deal.II/base/function_parser.h>
#include <deal.II/lac/petsc_vector.h>
#include <deal.II/lac/vector.h>

#include <ember/discretization/basis.h>
#include <ember/discretization/point_supports.h>
#include <ember/discretization/quadrature_point_data.h>
#include <ember/discretization/quadrature_point_state.h>
#include <ember/materials/body_materials.h>
#include <ember/materials/material_model.h>
#include <ember/physics/mechanics/energy_account.h>
#include <ember/physics/mechanics/force_profile.h>
#include <ember/physics/mechanics/hourglass.h>
#include <ember/physics/mechanics/kinematics.h>
#include <ember/physics/mechanics/point_state.h>
#include <ember/physics/mechanics/rigid_wall.h>
#include <ember/physics/physics.h>

#include <array>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

namespace ember
{
  template <int dim>
  class ThermalField;
  template <int dim>
  class NodalIntegration;
  template <int dim>
  class KernelCuts;
  template <int dim>
  class PieceContact;
  template <int dim>
  class ParticlePlaneContact;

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
   * planes (strongly on FE nodes; on CRK weakly, by Nitsche's method),
   * tractions, and a rigid frictionless wall by penalty contact. The CFL
   * sub-step comes from an estimate of the largest eigenvalue of M^-1 K
   * (stable_step.cc) or from the spacing bound alone.
   * Energies are accounted every step.
   *
   * The material sees the temperature field when one is published
   * (fields::temperature), read at the end of every step; mechanics then
   * publishes the heat its points dissipated over the step
   * (fields::dissipated_heat) for a coupling to give to the field. Without a
   * temperature field each point heats itself adiabatically.
   */
  template <int dim>
  class Mechanics : public Physics<dim>
  {
  public:
    static void
    declare_parameters(dealii::ParameterHandler &prm);
    static std::vector<std::string>
    provided_fields();
    static std::vector<FieldRequirement>
    required_fields(const std::set<std::string> &fields_of_others);

    explicit Mechanics(const SimulationContext<dim> &context);
    ~Mechanics() override;

    std::string
    name() const override;
    bool
    keeps_shapes() const override;
    void
    setup() override;
    void
    publish() override;
    void
    connect() override;
    bool
    is_transient() const override;
    StepKind
    step_kind() const override;
    std::string
    describe_step() const override;
    void
    initialize(double start_time) override;
    void
    advance(double time, double time_step) override;
    void
    end_step(double old_time, double new_time) override;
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

  private:
    using cell_iterator = typename Basis<dim>::cell_iterator;

    /** The state of one cell during a force evaluation. */
    struct CellState
    {
      /** Displacement of each of the cell's unknowns. */
      std::vector<dealii::Tensor<1, dim>> u;
      /** Deformation gradients, those the material sees (F-bar), stresses and reference weights at the points. */
      std::vector<dealii::Tensor<2, 3>> F, F_material, P;
      std::vector<double>               W;
      /** The fastest wave the material allows at each point. */
      std::vector<double> point_wave_speed;
      /** The equivalent plastic strain each point gained in this update (empty in a probe). */
      std::vector<double> plastic_increment;
      /**
       * Whether each point is a cut particle's (cell_kinematics): it carries
       * no stress and reaches no unknown, and its F is not the material's, so
       * nothing (the fold check, the stable step, the viscosity) looks at it.
       */
      std::vector<bool> cut;
      /** The cell's reference size, smallest principal stretch and fastest wave (over its points not cut). */
      double h = 0, stretch = 0, wave_speed = 0;
      /** Which of the body's materials the cell is made of (BodyMaterials::index). */
      unsigned int material = 0;
      /** Forces on the cell's unknowns: internal, and of its boundary faces. */
      std::vector<dealii::Tensor<1, dim>> f, f_boundary;
    };

    /**
     * A boundary face of an owned cell that carries a force term, found once:
     * which terms, the penalty slot of a CRK face with a prescribed velocity,
     * and where the face's unknowns sit among its cell's.
     */
    struct ForcedFace
    {
      unsigned int              face;
      bool                      tracted, contact, penalized, velocity;
      int                       slot;
      std::vector<unsigned int> cell_local;
    };

    /** Cell means of each unknown's test gradient (and of N / r, axisymmetric), for the Nitsche term. */
    struct MeanTestShapes
    {
      std::vector<dealii::Tensor<1, dim>> gradient;
      std::vector<double>                 hoop;
    };
    /** What the Nitsche terms of a cell with a penalized face need, fixed by the reference cell. */
    struct NitscheCell
    {
      MeanTestShapes mean;
      double         kappa = 0;
    };

    /** What a force evaluation adds up over the cells. */
    struct ForceTotals
    {
      double             stored = 0, dissipated = 0, plastic = 0, penetration = 0;
      /** The spacing bound: min over the points of length / wave speed, and of the viscous limit. */
      double             step = std::numeric_limits<double>::max();
      /** Its wave part alone (length / wave speed), which the eigenvalue estimate calibrates. */
      double             wave_step = std::numeric_limits<double>::max();
      dealii::Point<dim> step_place;
      std::string        failure;
    };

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

    SimulationContext<dim> context;
    /** The body's materials, and which cell is made of which. */
    std::unique_ptr<BodyMaterials> materials;
    /** Per material: the function naming the site its points draw a strength for (Failure/Scatter site); null: the point itself. */
    std::vector<std::unique_ptr<dealii::FunctionParser<dim>>> scatter_sites;
    MechanicsGeometry              geometry;
    double                         cfl_safety;
    double                         penalty_factor;
    double                         nitsche_factor;
    /** Whether weak boundaries carry Nitsche's consistency and symmetric terms (Weak boundary form = nitsche), or the penalty alone. */
    bool                           nitsche_consistency = true;
    double                         hourglass_stiffness;
    /** The CRK basis' points at its particles (Discretization/CRK/Integration = scni or snni); null otherwise. */
    std::unique_ptr<NodalIntegration<dim>> nodal;
    /** Whether nodal integration adds the natural stabilization (Discretization/CRK/Nodal stabilization). */
    bool nodal_stabilization = false;
    /** Which owned cells must receive a point (Nitsche faces): kept to rebuild the nodal integration. */
    std::vector<bool> cells_needing_points;
    /** The unknowns the ghosted vectors hold: the nodal integration's at set-up (cuts only remove unknowns). */
    dealii::IndexSet ghosted_unknowns;
    /** Failed particles' nodal domains cut out of the kernels (Mechanics/Separation = cut kernels); null otherwise. */
    std::unique_ptr<KernelCuts<dim>> cuts;
    /** Sub-steps between looks for newly failed particles, and since the last look. */
    unsigned int separation_interval = 0, substeps_since_separation = 0;
    /** The cut rebuild's safeguards (Mechanics/Cut ... limit; doc/mechanics.md, "Failure and separation"). */
    struct CutLimits
    {
      /** The largest principal stretch of a point's cut correction K before its particle breaks off. */
      double correction_stretch = 5;
      /** How many times its uncut size a point's sum of |second derivatives| may reach before the stabilization drops there. */
      double hessian_growth = 10;
      /** The largest Lebesgue constant (sum |Psi_I|) of a cut boundary face point that still reaches its unknowns. */
      double face_lebesgue = 3;
    } cut_limits;
    /** Whether the refit after a cut restores the refitted coefficients' lumped momentum and kinetic energy (Mechanics/Cut refit). */
    bool cut_refit_keeps_energy = true;
    /** Contact between pieces (Mechanics/Piece contact = penalty); null otherwise. */
    std::unique_ptr<PieceContact<dim>> piece_contact;
    /** Contact of every unknown with the wall and the symmetry planes (Mechanics/Particle contact); null if none. */
    std::unique_ptr<ParticlePlaneContact<dim>> particle_contact;
    /** beta of its springs (Mechanics/Particle contact stiffness); 0 without particle contact. */
    double particle_contact_stiffness = 0;
    /** How often the kernels were cut (the time it took: the timer "mechanics: kernel cuts"). */
    unsigned int n_kernel_cuts = 0;
    /** The hourglass control of FE cells integrated at one point; null otherwise. */
    std::unique_ptr<HourglassControl<dim>> hourglass;
    /** Coefficients C2 (quadratic) and C1 (linear) of the artificial bulk viscosity. */
    double viscosity_quadratic;
    double viscosity_linear;
    double initial_temperature;
    bool   use_mean_dilatation;
    double energy_error_limit;
    /** Fraction of the plastic work that becomes heat (Taylor-Quinney coefficient). */
    double plastic_work_to_heat;
    double minimum_step_fraction;
    double initial_stable_step = 0;
    /** Whether the sub-step comes from an estimate of the largest eigenvalue (else the spacing bound alone). */
    bool         eigenvalue_step = false;
    unsigned int eigenvalue_refresh_interval = 0;
    /** Estimate again once the spacing bound falls below this fraction of estimated_spacing_bound (0: never on that account). */
    double eigenvalue_refresh_fraction = 0;
    /** Lanczos iterations: at most this many, until the Ritz residual bound is below the tolerance. */
    static constexpr unsigned int max_eigenvalue_iterations = 50;
    static constexpr double       eigenvalue_tolerance      = 1e-3;
    /** Whether each estimate's log line says where its stiffest mode sits (Locate stiffest mode). */
    bool locate_stiffest_mode = false;
    /** The critical step 2 / omega_max over the spacing bound, from the estimates (0: none yet). */
    double        step_calibration        = 0;
    double        last_spacing_bound      = 0;
    /** The wave part of last_spacing_bound (no viscous limit). */
    double        last_wave_bound         = 0;
    /** The spacing bound at the last estimate. */
    double        estimated_spacing_bound = 0;
    unsigned int  eigenvalue_iterations   = 0;
    unsigned long n_eigenvalue_estimates  = 0;
    unsigned long substeps_since_estimate = 0;
    unsigned int verified_component;

    /** The temperature field, if one is published: the material sees it, and gets the heat. */
    const ThermalField<dim> *temperature = nullptr;
    /** Heat dissipated over the last step and not yet handed over: [heat, of which viscous] (J/m^3). */
    QuadraturePointState dissipated_heat;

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
    bool bilateral_wall = false;
    /** The impact face whose radius is reported (the contact boundaries unless named). */
    std::set<dealii::types::boundary_id> impact_face_ids;
    RigidWall<dim>                       wall;

    /** Owned unknowns of one component, in the order of the owned index set. */
    std::vector<dealii::types::global_dof_index> owned_indices;
    std::vector<double>                          lumped_mass;
    /** Per component, per owned unknown: displacement, velocity, force. */
    std::array<std::vector<double>, dim> u, v, f;
    /** The part of f that boundaries apply (work is external). */
    std::array<std::vector<double>, dim> f_boundary;
    /** Ghosted displacement coefficients, per component, for output and probes. */
    std::array<dealii::PETScWrappers::MPI::Vector, dim>         displacement;
    mutable std::array<dealii::PETScWrappers::MPI::Vector, dim> owned_work_vector;
    mutable std::array<dealii::PETScWrappers::MPI::Vector, dim> velocity_output;
    mutable dealii::Vector<float>                               cell_plastic_strain, cell_damage;
    /** Force accumulators (owned), kept to avoid re-allocation every sub-step. */
    std::array<dealii::PETScWrappers::MPI::Vector, dim> internal_force, boundary_force;
    /** The forces of the rank's cells on its relevant unknowns, per component, before the sum over the ranks. */
    std::array<std::vector<double>, dim> relevant_force, relevant_boundary_force;
    /** The locally relevant unknowns and, per component, the displacement there. */
    std::vector<dealii::types::global_dof_index> relevant_indices;
    std::array<std::vector<double>, dim>         relevant_u;
    /** Positions in relevant_indices of each owned cell's unknowns. */
    std::vector<std::vector<unsigned int>> cell_relevant;
    /** Each active cell's reference minimum vertex distance (owned cells). */
    std::vector<double> cell_size;
    /** Each owned cell's shape data point by point, without the unknowns that do not reach a point. */
    std::vector<PointSupports<dim>> point_supports;
    /** The boundary faces with a force term, by active cell index. */
    std::vector<std::vector<ForcedFace>> forced_faces;
    /** By active cell index: the Nitsche terms' means and penalty (empty for cells without a penalized face). */
    std::vector<NitscheCell> nitsche_cells;
    /** Where the force loop's time goes (Mechanics/Profile force loop); mutable: a diagnostic, timed in const parts too. */
    mutable ForceProfile profile;

    std::vector<HeldUnknown> held;
    bool                     strong_boundaries;

    /** The material model's history at every point. */
    QuadraturePointState material_state;
    /**
     * The natural stabilization's history at every point of nodal
     * integration: its stress S_d and gradient G_d of each direction
     * (dim^3 values each) and the work it has stored.
     */
    QuadraturePointState stabilization_state;
    /**
     * With cut kernels, each point's reference correction K (3 x 3, row
     * major): the material sees F K, which a cut keeps continuous although
     * the supports change (separation.cc); identity until the first cut.
     */
    QuadraturePointState cut_correction;
    /**
     * With cut kernels and the stabilization: each point's sum of
     * |second derivatives| over its unknowns before any cut, against which a
     * rebuild's are read (limit_cut_second_derivatives).
     */
    QuadraturePointState uncut_hessian_size;
    /**
     * The boundary faces near a cut, by (active cell index, face): their
     * shape data with the cut windows (cut_boundary_faces), which face_shape
     * gives instead of the uncut Gauss data.
     */
    std::map<std::pair<unsigned int, unsigned int>, ShapeData<dim>> cut_face_shapes;
    /** Everything else a point keeps. */
    QuadraturePointData<MechanicsPoint> points;
    /** Prescribed displacement at CRK boundary face points (penalty), by face and point. */
    std::vector<std::vector<dealii::Tensor<1, dim>>> face_displacement;
    std::vector<int>                                 face_slot; ///< cell * faces + face -> slot

    double         time_now                = 0;
    double         stable_step             = 0;
    double         smallest_step           = 0;
    /** rho0 c0^2 of each virgin material: penalties and hourglass stiffness. */
    std::vector<double> reference_modulus;
    /** dP/dF of each virgin material at rest: the symmetric Nitsche term's linearized traction. */
    std::vector<dealii::Tensor<4, 3>> reference_tangent;
    unsigned long  n_substeps              = 0;
    double         max_plastic_strain      = 0;
    double         max_energy_error        = 0;
    double         max_contact_penetration = 0;
    EnergyAccount  energy;
    mutable double last_output_time = 0;

    const Basis<dim> &
    basis() const;
    /** The model of the material @p cell is made of. */
    const MaterialModel &
    material(const cell_iterator &cell) const
    {
      return materials->model(materials->index(cell->active_cell_index()));
    }
    /** Shape data of @p cell at its integration points: its Gauss rule, or its particles (nodal integration). */
    const ShapeData<dim> &
    cell_shape(const cell_iterator &cell) const;
    /** Point @p q of @p cell as a random strength sees it: its place (or site) and the measure it stands for. */
    PointSite
    point_site(const cell_iterator &cell, unsigned int q) const;
    /** Read each material's Failure/Scatter site. */
    void
    setup_scatter_sites();
    /** The unknowns the rank's points reach (owned and ghosts). */
    const dealii::IndexSet &
    relevant_dofs() const;
    /** Shape data of @p cell at its Gauss rule (kept: the reference configuration does not change): the mass. */
    const ShapeData<dim> &
    gauss_shape(const cell_iterator &cell) const;
    const ShapeData<dim> &
    face_shape(const cell_iterator &cell, unsigned int face) const;

    // Setup (mechanics.cc and boundaries.cc).
    void
    read_boundary_conditions();
    void
    allocate_state();
    /** Log how many unknowns reach a point on average (a meshfree basis' support size). */
    void
    log_support_sizes() const;
    void
    compute_reference_modulus();
    /** The P-wave modulus rho0 c0^2 and dP/dF at rest of the virgin @p material (described at @p section). */
    void
    compute_reference_modulus(const MaterialModel &material,
                              const std::string &  section,
                              double &             modulus,
                              dealii::Tensor<4, 3> &tangent) const;
    /** Build the nodal integration if the CRK basis asks for it. */
    void
    setup_nodal_integration();
    /** Build the hourglass control if FE cells are integrated at one point. */
    void
    setup_hourglass_control();
    /** Refuse one point a cell where hourglass control cannot act (axisymmetric, higher degrees). */
    void
    check_one_point_integration() const;
    /** Refuse CRK at one point a cell when a vertex carries no particle of the cell (why, by parameter). */
    [[noreturn]] void
    fail_without_vertex_particle() const;
    void
    assemble_lumped_mass();
    void
    find_held_unknowns();
    /** The coordinate axis each symmetry boundary is normal to (strong symmetry needs one). */
    std::map<dealii::types::boundary_id, int>
    symmetry_axes() const;
    void
    allocate_penalty_faces();
    /** Fill forced_faces. */
    void
    find_forced_faces();

    /**
     * Call @p f(g, face data) for every locally owned face with a prescribed
     * velocity (CRK penalty faces), g the displacement its points are pulled to.
     */
    template <typename Function>
    void
    for_each_prescribed_face(const Function &f);

    // Time stepping (mechanics.cc).
    /** One velocity-Verlet step from time_now over @p dt. */
    void
    substep(double dt);
    void
    impose_held_velocities(double t);
    /** Push u into the ghosted PETSc vectors and the relevant copies. */
    void
    communicate_displacement();
    /** Owned values of component @p c into @p ghosted (owned and ghosts) and its ghosted entries into @p relevant. */
    void
    ghost_values(unsigned int                        c,
                 const std::vector<double> &         owned,
                 dealii::PETScWrappers::MPI::Vector &ghosted,
                 std::vector<double> &               relevant) const;
    double
    kinetic_energy() const;
    /** The points' temperature from the temperature field. */
    void
    read_temperature();
    /** Publish the heat dissipated since the last hand-over (fields::dissipated_heat). */
    void
    publish_dissipated_heat();
    /** Track the energy balance error; stop past Mechanics/Energy error limit. */
    void
    check_energy_balance(double t);

    // Forces (forces.cc), one term a function.
    /**
     * Compute f = f_boundary - f_int at the current displacement, updating
     * the material state over an increment @p dt, and the stable time step.
     * @p t is the time of the displacement.
     */
    void
    compute_forces(double t, double dt);
    /** The cell's displacement and F = I + Grad u at its points, as the supports give them. */
    void
    uncorrected_kinematics(const cell_iterator &cell, const ShapeData<dim> &data, CellState &s) const;
    /** The reference correction K of point @p q of @p cell (cut kernels). */
    dealii::Tensor<2, 3>
    correction(const cell_iterator &cell, unsigned int q) const;
    /** With cut kernels, the material's P = dW/d(F K) becomes the force's dW/dF = P K^T at each point of @p s. */
    void
    correct_stresses_for_cuts(const cell_iterator &cell, CellState &s) const;
    /** The cell's displacement, F at its points and the F the material sees; false on a fold. */
    bool
    cell_kinematics(const cell_iterator &cell, const ShapeData<dim> &data, CellState &s, ForceTotals &totals) const;
    /** The material update at every point of the cell: P, energies, wave speeds; false on a failure. */
    bool
    update_material(const cell_iterator &cell, const ShapeData<dim> &data, double dt, CellState &s,
                    ForceTotals &totals);
    /** The point of a cut particle (Separation): no stress, its stored energy released. */
    void
    free_particle_point(MechanicsPoint &point, CellState &s, unsigned int q, ForceTotals &totals) const;
    /** Add the cell's points to its region's sums (region_sums). */
    void
    add_to_region_sums(const CellState &s);
    /** The CFL step of each point, h0 times its smallest principal stretch over its wave speed. */
    void
    limit_stable_step(const ShapeData<dim> &data, CellState &s, ForceTotals &totals) const;
    /**
     * Add the artificial bulk viscosity of one cell to its points' stresses,
     * book its work as dissipated energy (and, without a temperature field,
     * as point heat) and shorten the stable step.
     */
    void
    add_bulk_viscosity(const cell_iterator &cell, double dt, CellState &s, ForceTotals &totals);
    /** The bulk viscosity of the cell's points first .. end - 1, one pressure for all of them. */
    void
    add_bulk_viscosity_of(const cell_iterator &cell,
                          unsigned int         first,
                          unsigned int         end,
                          double               dt,
                          CellState &          s,
                          ForceTotals &        totals);
    /**
     * The natural stabilization of nodal integration, added to s.f: at each
     * point the force of sum_d M_I S_d : dG_d, G_d = d Grad u / dX_d, with
     * S_d advanced in rate form by C : dG_d (C the virgin tangent) and
     * relaxed to zero where the point yields, its work booked as stored
     * energy. @p commit false (a probe) leaves the history as it was.
     */
    void
    add_nodal_stabilization(const cell_iterator &cell, CellState &s, ForceTotals &totals, bool commit);
    /** s.f = -int P : Grad w_cI (with the hoop term of an axisymmetric radial test function). */
    void
    add_internal_force(const cell_iterator &cell, const ShapeData<dim> &data, CellState &s) const;
    /**
     * s.f_boundary: tractions, wall contact (on every contact face if
     * @p engage_every_contact) and the Nitsche terms of the cell's boundary faces.
     */
    void
    add_boundary_forces(const cell_iterator & cell,
                        const ShapeData<dim> &data,
                        CellState &           s,
                        ForceTotals &         totals,
                        bool                  engage_every_contact) const;

    /** The stress of @p s's deformation on copies of the points' histories: a force probe that leaves no trace. */
    void
    probe_material(const cell_iterator &cell, const ShapeData<dim> &data, CellState &s) const;
    /** The terms of the force a probe evaluates: all of them, or one at a time (describe_mode). */
    enum ProbeTerms : unsigned int
    {
      probe_material_term = 1,
      probe_stabilization = 2,
      probe_hourglass     = 4,
      probe_boundary      = 8,
      probe_everything    = 15
    };
    /** The force's @p terms (internal and boundary) at the current displacement, nothing committed. */
    void
    probe_forces(std::array<std::vector<double>, dim> &force, unsigned int terms = probe_everything);
    /**
     * y <- M^-1/2 K M^-1/2 y with K the current stiffness, by a forward
     * difference of probe forces from @p force_here, the probe's force at the
     * current displacement (@p h the smallest cell).
     */
    void
    apply_scaled_stiffness(std::array<std::vector<double>, dim> &      y,
                           const std::array<std::vector<double>, dim> &force_here,
                           double                                      h,
                           unsigned int                                terms = probe_everything);
    /** The smallest reference cell size over all ranks (the probes' perturbation scale). */
    double
    smallest_cell_size() const;
    /** Nodal integration: sum over the unknowns of |second derivatives| at point @p q, times h^2. */
    double
    hessian_size(const cell_iterator &cell, unsigned int q) const;
    /** The Rayleigh quotient of each force term on the mass-weighted @p mode, in the order of ProbeTerms. */
    std::array<double, 4>
    mode_stiffness_by_term(const std::array<std::vector<double>, dim> &mode);
    /**
     * omega_max = sqrt(largest eigenvalue of M^-1 K) by Lanczos iterations;
     * with locate_stiffest_mode, @p mode gets its Ritz vector (M^1/2 times
     * the displacement mode, unit length), else it is left alone.
     */
    double
    largest_frequency(std::array<std::vector<double>, dim> *mode = nullptr);
    /** Where owned unknown @p k peaks and the state there (describe_mode; empty facts if no cell has it). */
    std::vector<double>
    facts_at_unknown(unsigned int k) const;
    /** The body's mean and largest sums of |second derivatives| h^2, for the log. */
    std::string
    describe_second_derivatives() const;
    /** Where the mass-weighted @p mode of @p omega is largest, for the log: point, share, state there, terms. */
    std::string
    describe_mode(const std::array<std::vector<double>, dim> &mode, double omega);
    /** Whether a refresh is due: by the sub-steps since the estimate, or by how far the spacing bound has fallen since. */
    bool
    eigenvalue_refresh_due() const;
    /** Sets step_calibration, and stable_step, from a new estimate at the state of the last force evaluation. */
    void
    calibrate_stable_step();
    /** The sub-step from the spacing bound: calibrated by the eigenvalue estimate, or the penalty-shrunk bound. */
    double
    sub_step_from(double spacing_bound) const;

    /** Whether reference point @p X of an axisymmetric body is on the axis (within a quarter cell). */
    bool
    on_axis(const dealii::Point<dim> &X, double h) const;
    /** The measure a penalty acts with at point @p q of a face (away from the axis, the face's own). */
    double
    penalty_measure(const ShapeData<dim> &face_data, unsigned int q, double h) const;
    /** kappa of the Nitsche boundary terms of @p cell: the Nitsche factor times the cell's coercivity bound. */
    double
    nitsche_stiffness(const cell_iterator &cell, double h, double volume) const;
    /** The means over @p cell (of reference volume @p volume). */
    MeanTestShapes
    mean_test_shapes(const cell_iterator &cell, double volume) const;
    /** nitsche_cells, for every owned cell with a penalized face. */
    void
    prepare_nitsche_cells();
    /** Nitsche's symmetric term's stress at one boundary point with displacement error @p error and normal @p N. */
    dealii::Tensor<2, 3>
    adjoint_stress(const dealii::Tensor<4, 3> &tangent, const dealii::Tensor<1, dim> &error, const dealii::Tensor<1, dim> &N) const;
    /** Nitsche's symmetric term of a cell, @p S the sum of its points' adjoint stresses times ds, added to @p force. */
    void
    add_adjoint_consistency(const dealii::Tensor<2, 3> &S, const MeanTestShapes &mean, std::vector<dealii::Tensor<1, dim>> &force) const;
    /** Add a cell's forces @p local into the rank's @p relevant ones. */
    void
    scatter(const cell_iterator &                      cell,
            const std::vector<dealii::Tensor<1, dim>> &local,
            std::array<std::vector<double>, dim> &     relevant) const;
    /** Sum over the ranks, the stable step and its checks. */
    void
    finish_forces(double t, const ForceTotals &totals);

    /**
     * The axis of an impact (a point on it and its unit direction): in 2d the
     * last coordinate axis (x = 0, the symmetry axis of an axisymmetric
     * body); in 3d the line along the wall normal (the z axis without a wall)
     * through the reference centroid of the impact face, moved onto every
     * symmetry plane along that normal (the axis of a half or quarter bar).
     */
    std::pair<dealii::Point<dim>, dealii::Tensor<1, dim>>
    impact_axis() const;
    /** Centroid and mean unit outward normal of boundary @p id (a plane, for symmetry). */
    std::pair<dealii::Point<dim>, dealii::Tensor<1, dim>>
    boundary_plane(dealii::types::boundary_id id) const;
    /**
     * From the current positions of the mesh vertices: their extent along the
     * impact axis (@p length) and the largest distance from it of a vertex of
     * the impact face (@p impact_radius).
     */
    void
    deformed_extent(double &length, double &impact_radius) const;
    /** Points whose material has failed (Material/Failure), over the ranks. */
    unsigned int
    count_failed_points() const;
    /** Each region's mean first Piola stress and strain (diagonal) as monitored values. */
    void
    add_region_means(std::vector<MonitoredValue> &values) const;
    /** By material: reference volume, then sum W P_aa and sum W F_aa of the last force evaluation (regions only). */
    std::vector<std::vector<double>> region_sums;
    /** The material's viscous heat, crack heat and plastic work so far, over the ranks (J). */
    std::array<double, 3>
    heating_split() const;

    // Separation (separation.cc).
    /** Read Mechanics/Separation; with cut kernels check the scene can cut and build the empty cuts. */
    void
    setup_separation();
    /** Where each cell's unknowns sit among the ghosted ones, and its points' compressed supports. */
    void
    index_cell_unknowns();
    /** Cut the nodal domains of particles failed since the last look and rebuild the nodal integration. */
    void
    cut_failed_particles();
    /**
     * Cut the nodal domains of the particles at the points (cell, point,
     * particle) that @p chosen picks, on every rank (collective); returns how
     * many were newly cut over all ranks.
     */
    unsigned int
    cut_nodal_domains(const std::function<bool(const cell_iterator &, unsigned int, unsigned int)> &chosen);
    /** Cut the particles the cuts leave seeing too few others, until none does; returns how many. */
    unsigned int
    break_off_isolated();
    /**
     * Cut the particles whose points the rebuilt kinematics fold (det F <= 0
     * in @p F_new, point after point as kinematic_gradients() gives them) or
     * nearly fold: the cut correction F_new^-1 F_old K would stretch by more
     * than cut_limits.correction_stretch. Returns how many broke off,
     * @p nearly_folded how many of them for a near fold.
     */
    unsigned int
    break_off_folded(const std::vector<dealii::Tensor<2, 3>> &F_old,
                     const std::vector<dealii::Tensor<2, 3>> &F_new,
                     unsigned int &                           nearly_folded);
    /**
     * The shape data of the boundary faces with force terms near a cut,
     * evaluated again with the cut windows, so that the wall and symmetry
     * terms no longer reach what the cuts separated (a point inside a hole,
     * or whose cut support extrapolates, reaches nothing). Returns how many
     * points extrapolate.
     */
    unsigned int
    cut_boundary_faces();
    /**
     * The nodal integration rebuilt with the current cuts, keeping every
     * cell's list of unknowns, the cells' indices and the pieces renewed;
     * returns the integration it replaced. With @p added, particles whose
     * nodal domains the cuts leave uncovered break off first, counted there.
     */
    std::unique_ptr<NodalIntegration<dim>>
    rebuild_around_cuts(unsigned int *added = nullptr);
    /**
     * Cut the @p uncovered particles (those the nodal integration found too
     * thinly covered past the cuts) and any they isolate, counted in
     * @p added; without @p added (a checkpoint's cuts) that is an error.
     */
    void
    break_off_uncovered(const std::vector<unsigned int> &uncovered, unsigned int *added);
    /**
     * Drop the second derivatives at the points near a cut whose sum of
     * |second derivatives| has grown past cut_limits.hessian_growth times its
     * uncut value; returns how many points (over all ranks).
     */
    unsigned int
    limit_cut_second_derivatives();
    /** The velocity coefficients of the ghosted unknowns (in the order of relevant_indices). */
    std::array<std::vector<double>, dim>
    relevant_velocity() const;
    /** Re-solve the coefficients whose particles' shape values the cut changed: they keep u and v (@p before: the old integration). */
    void
    refit_coefficients(const NodalIntegration<dim> &before);
    /**
     * Per velocity component, shift and scale the @p refitted coefficients'
     * velocities (owned indices) so that their lumped momentum and kinetic
     * energy are those of @p v_before (restore_momentum_and_kinetic_energy);
     * held components keep theirs.
     */
    void
    restore_refitted_kinetic_energy(const std::vector<unsigned int> &refitted, const std::array<std::vector<double>, dim> &v_before);
    /** Each point's F (kinematic, before the correction K) at the current displacement, point after point. */
    std::vector<dealii::Tensor<2, 3>>
    kinematic_gradients();
    /** K_new = F_new^-1 F_old K_old at every point: what the material sees stays F_old K_old across a cut. */
    void
    carry_cut_corrections(const std::vector<dealii::Tensor<2, 3>> &F_old, const std::vector<dealii::Tensor<2, 3>> &F_new);
    /** The stabilization's last second derivatives set to the new supports', so that a cut adds no stress. */
    void
    rebase_stabilization();
    /** A checkpoint's cuts (under @p key), and the nodal integration rebuilt around them. */
    void
    load_kernel_cuts(const StateArchive &archive, const std::string &key);
    /** Read Mechanics/Piece contact; with penalty gather every particle's site and label the pieces. */
    void
    setup_piece_contact();
    /**
     * The piece of every particle on every rank (particles joined when a
     * point's support reaches both), and whether each is free (reached by
     * no point: a failed particle flying on its own, a piece of its own).
     */
    std::pair<std::vector<unsigned int>, std::vector<bool>>
    piece_labels() const;
    /** Add the contact forces between pieces to f and their potential to the stored energy. */
    void
    add_piece_contact_forces();
    /** Every particle's displacement coefficient, by global id, on every rank (collective). */
    std::vector<dealii::Tensor<1, dim>>
    all_displacement_coefficients() const;
    /** Read Mechanics/Particle contact and set up the planes that hold every unknown (after the lumped mass). */
    void
    setup_particle_contact();
    /**
     * The plane of each symmetry boundary, its normal pointing into the body;
     * an input error if one is not plane.
     */
    std::map<dealii::types::boundary_id, RigidWall<dim>>
    symmetry_planes() const;
    /** The reference position of every owned unknown (the basis' interpolant of x), per coordinate, owned order. */
    std::array<std::vector<double>, dim>
    owned_unknown_positions() const;
    /** An input error, naming the parameter that placed the plane, if a reference site lies behind one of @p planes. */
    void
    check_sites_in_front(const std::vector<RigidWall<dim>> &     planes,
                         const std::vector<std::string> &        placed_by,
                         const std::vector<dealii::Point<dim>> & sites) const;
    /** Add the particles' contact forces with the planes to f and their potential to the stored energy. */
    void
    add_particle_contact_forces();
    /**
     * The pieces the body has broken into: particles joined when a point's
     * support reaches both (failed particles left out), with each piece's
     * mass and the imbalance of its forces (results: fragments, free_particles,
     * largest_fragment_mass_fraction, fragment_force_imbalance, fragment_masses).
     */
    void
    write_fragments(JsonValue &results) const;

    /**
     * What a checkpoint keeps of @p self (a Mechanics, const or not), one
     * list for save and load: the vectors by key, and the running numbers.
     */
    template <class Self>
    static auto
    checkpointed_vectors(Self &self);
    template <class Self>
    static auto
    running_numbers(Self &self);
  };
} // namespace ember
