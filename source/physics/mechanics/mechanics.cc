#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q1.h>

#include <ember/base/function_expression.h>
#include <ember/base/input_error.h>
#include <ember/base/patterns.h>
#include <ember/base/scene.h>
#include <ember/discretization/crk_basis.h>
#include <ember/discretization/discretization.h>
#include <ember/discretization/kernel_cuts.h>
#include <ember/physics/mechanics/piece_contact.h>
#include <ember/discretization/nodal_integration.h>
#include <ember/fields/field_store.h>
#include <ember/fields/thermal_field.h>
#include <ember/geometry/domain.h>
#include <ember/io/probes.h>
#include <ember/materials/material_description.h>
#include <ember/physics/mechanics/mechanics.h>
#include <ember/physics/mechanics/particle_plane_contact.h>
#include <ember/physics/registry.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>

namespace ember
{
  namespace
  {
    const char *component_names[] = {"x", "y", "z"};

    /** How the critical sub-step is found (stable_step.cc). */
    void
    declare_stable_step_parameters(dealii::ParameterHandler &prm)
    {
      using namespace dealii::Patterns;
      prm.declare_entry("Stable step estimate",
                        "eigenvalue",
                        Selection("spacing|eigenvalue"),
                        "How the critical sub-step is found. spacing: min over points of (current "
                        "length / wave speed), divided by sqrt(1 + beta / 2) when penalties are in "
                        "play. eigenvalue: 2 / omega_max, omega_max^2 the largest eigenvalue of "
                        "M^-1 K estimated by Lanczos iterations on the force loop's own stiffness "
                        "(material, F-bar, hourglass, penalties, contact) at the start; between "
                        "estimates it follows the spacing bound. The sub-step is the CFL safety "
                        "factor times the critical sub-step.");
      prm.declare_entry("Eigenvalue refresh fraction",
                        "0.5",
                        Double(0, 1),
                        "With Stable step estimate = eigenvalue: estimate again once the spacing "
                        "bound has fallen below this fraction of its value at the last estimate "
                        "(at large strain the bound's one-point length grows far more pessimistic "
                        "than the spectrum, and an estimate lets the step recover); 0: never on "
                        "that account. Either this or Eigenvalue refresh interval may call for an "
                        "estimate.");
      prm.declare_entry("Eigenvalue refresh interval",
                        "0",
                        Integer(0),
                        "With Stable step estimate = eigenvalue: estimate again every this many "
                        "sub-steps as the body deforms (an estimate costs a force evaluation an "
                        "iteration, at most 50 iterations); 0: never on that account.");
      prm.declare_entry("Locate stiffest mode",
                        "false",
                        Bool(),
                        "With Stable step estimate = eigenvalue: each estimate's log line also says "
                        "where its stiffest mode (the Ritz vector of omega_max) sits: the point where "
                        "its largest unknown's shape function peaks, that unknown's share of the mode, "
                        "how many unknowns it spreads over, the volume ratio, plastic strain and mass "
                        "there, and which force term (material, stabilization, hourglass, boundary) makes "
                        "it stiff; a diagnostic for a sub-step that collapses. It keeps the Lanczos "
                        "vectors (up to 50 copies of the displacement) and costs eight more force probes "
                        "an estimate.");
    }

    /** How failed particles cut the kernels, and how the pieces meet. */
    void
    declare_separation_parameters(dealii::ParameterHandler &prm)
    {
      using namespace dealii::Patterns;
      prm.declare_entry("Separation",
                        "none",
                        Selection("none|cut kernels"),
                        "none: failed points (Material/Failure) stop carrying load, the kernels still "
                        "reach across them; cut kernels: a failed particle's nodal domain is cut out of "
                        "every window, so that no force crosses a line of failed particles and the body "
                        "breaks into pieces (CRK with scni, 2d and 3d; doc/mechanics.md, \"Failure and separation\").");
      prm.declare_entry("Piece contact",
                        "none",
                        Selection("none|penalty"),
                        "Contact between pieces of the body (separated by cut kernels, or apart from the "
                        "start): penalty repels particles of different pieces closer than Piece contact "
                        "distance times their mean spacing (CRK; doc/mechanics.md, \"Contact between pieces\").");
      prm.declare_entry("Piece contact stiffness",
                        "1",
                        ember::Patterns::Positive(),
                        "beta in the pair stiffness k = beta M h^(dim-2), M the P-wave modulus, h the mean "
                        "particle spacing; above 1 the stable step no longer covers it.");
      prm.declare_entry("Piece contact distance",
                        "1",
                        ember::Patterns::Positive(),
                        "c in the contact distance d0 = c (h_I + h_J) / 2 between particles of different pieces.");
      prm.declare_entry("Separation interval",
                        "10",
                        Integer(1),
                        "With cut kernels: sub-steps between looks for newly failed particles (each look "
                        "that finds some rebuilds the nodal integration).");
      // The cut rebuild's safeguards; doc/mechanics.md, "Failure and separation", gives the
      // runs their defaults rest on.
      prm.declare_entry("Cut correction limit",
                        "5",
                        Double(1),
                        "With cut kernels: the largest principal stretch a rebuild may give a point's cut "
                        "correction K (F = F_uncut K keeps what the material sees). Past it the point is "
                        "nearly folded, its stiffness grows as |K|^2, and its particle breaks off.");
      prm.declare_entry("Cut second derivative limit",
                        "10",
                        Double(1),
                        "With cut kernels and natural stabilization: a point whose sum of |second "
                        "derivatives| a rebuild makes more than this many times its uncut one drops the "
                        "stabilization (the cut basis's differences are no second derivatives there).");
      prm.declare_entry("Cut refit",
                        "keep momentum and kinetic energy",
                        Selection("collocation|keep momentum and kinetic energy"),
                        "With cut kernels: how the coefficients whose shapes a cut changed are re-solved. "
                        "collocation: each such particle keeps its displacement and velocity; keep momentum "
                        "and kinetic energy: then the refitted velocity coefficients are shifted and their "
                        "spread scaled (by at most 2) so that their lumped momentum and kinetic energy are "
                        "those before the cut (collocation alone moves the energy account at every cut "
                        "event; doc/mechanics.md, \"Failure and separation\").");
      prm.declare_entry("Cut face Lebesgue limit",
                        "3",
                        Double(1),
                        "With cut kernels: a boundary face point whose cut shape functions' Lebesgue "
                        "constant (sum |Psi_I|, at least 1) exceeds this reaches nothing: its support "
                        "extrapolates, and a rebuild would move it without motion of the body.");
    }

    /** The terms of weakly imposed velocity and symmetry boundaries. */
    void
    declare_weak_boundary_parameters(dealii::ParameterHandler &prm)
    {
      using namespace dealii::Patterns;
      prm.declare_entry("Nitsche factor",
                        "4",
                        ember::Patterns::Positive(),
                        "Velocity and symmetry boundaries imposed weakly (CRK, or Boundary method = "
                        "penalty) use Nitsche's method: the consistency traction P N, its symmetric "
                        "counterpart and a penalty kappa = factor * rho0 c0^2 |G| / V on each cell, "
                        "|G| its constrained boundary and V its volume. Above 1 the operator is "
                        "positive definite at rest (doc/mechanics.md), so the factor must exceed 1 "
                        "(with Weak boundary form = penalty only any positive factor is stable); "
                        "at finite strain it needs a margin (FE with F-bar at 20% stretch went "
                        "unstable at 2). Larger values hold the boundary closer and shorten the "
                        "stable sub-step.");
      prm.declare_entry("Weak boundary form",
                        "nitsche",
                        Selection("nitsche|penalty only"),
                        "The terms of weakly imposed velocity and symmetry boundaries. nitsche: the "
                        "consistency traction, its symmetric counterpart and the penalty (exact in the "
                        "patch test). penalty only: the penalty kappa of Nitsche factor alone, a spring "
                        "that does no net work, at the price of a boundary error of order P N / kappa. "
                        "Under large plastic strain the consistency traction (from the plastic stress) and "
                        "the symmetric term (from the elastic tangent) are no longer each other's "
                        "transpose and can put energy into the body (doc/mechanics.md, \"Weak boundaries "
                        "under plastic flow\").");
    }

    void
    declare_scheme_parameters(dealii::ParameterHandler &prm)
    {
      using namespace dealii::Patterns;
      prm.declare_entry("CFL safety factor",
                        "0.5",
                        Double(0, 1),
                        "Sub-step = factor * the critical sub-step (see Stable step estimate); in "
                        "(0, 1], since central differences are unstable beyond the critical step.");
      prm.declare_entry("Penalty factor",
                        "10",
                        ember::Patterns::Positive(),
                        "beta in the penalty stiffness beta rho0 c0^2 / h of wall contact; with "
                        "Stable step estimate = spacing the sub-step shrinks by sqrt(1 + beta / 2).");
      prm.declare_entry("Hourglass stiffness",
                        "0.001",
                        ember::Patterns::Positive(),
                        "kappa of the hourglass control (Flanagan-Belytschko stiffness form, "
                        "k = kappa (K + 4/3 G) V sum |Grad N|^2 / n_vertices) that FE with one point "
                        "a cell (Discretization/Quadrature points = 1) needs against its zero-energy "
                        "modes, and CRK at one point a cell too (on the coefficients of the particles at "
                        "the cell's vertices); unused by other discretizations. The elastic stiffness resists plastic "
                        "flow too: on the 3d copper Taylor bar 0.05 shortens the mushroom radius by 19%, "
                        "0.005 by 4%, 0.001 by 1% (doc/mechanics.md).");
      prm.declare_entry("Temperature",
                        "293",
                        ember::Patterns::Positive(),
                        "Initial temperature the material models see (K), uniform; with heat "
                        "enabled they see heat's temperature field instead.");
      prm.declare_entry("Plastic work to heat",
                        "0.9",
                        Double(0, 1),
                        "Fraction of the dissipated (plastic) work that becomes heat, the "
                        "Taylor-Quinney coefficient. With heat enabled it is added to heat's field "
                        "every macro step; otherwise each point heats adiabatically (with the "
                        "Material section's specific heat).");
      prm.declare_entry("Mean dilatation",
                        "true",
                        Bool(),
                        "Evaluate the material at the F-bar gradient (J replaced by its cell average), "
                        "which keeps nearly incompressible plastic flow from locking.");
      prm.declare_entry("Bulk viscosity quadratic",
                        "1.5",
                        Double(0),
                        "C2 of the artificial bulk viscosity q = rho l (C2^2 l e^2 - C1 c e), applied "
                        "where a cell is compressed (e = d ln J / dt < 0; l the cell's current "
                        "length, c its wave speed). It spreads a shock over a few cells instead of "
                        "letting it ring (von Neumann & Richtmyer, J. Appl. Phys. 21 (1950) 232; "
                        "Wilkins, J. Comput. Phys. 36 (1980) 281). Its work is dissipated and all of "
                        "it becomes heat (the shock's entropy). Both coefficients 0: no viscosity.");
      prm.declare_entry("Bulk viscosity linear",
                        "0.06",
                        Double(0),
                        "C1 of the artificial bulk viscosity (see Bulk viscosity quadratic): the "
                        "linear term damps the ringing behind weak shocks.");
      prm.declare_entry("Minimum step fraction",
                        "1e-3",
                        Double(0, 1),
                        "Stop the run when the stable sub-step falls below this fraction of the "
                        "initial one (elements crushed so far that the run would not end); in [0, 1), "
                        "0: never.");
      prm.declare_entry("Energy error limit",
                        "0.05",
                        Double(0),
                        "Stop the run when the relative energy balance error exceeds this at the end "
                        "of a step (an unstable or inconsistent run: an explicit instability grows "
                        "the energy without bound while the run would otherwise complete); 0: never.");
      prm.declare_entry("Verified component",
                        "x",
                        Selection("x|y|z"),
                        "Displacement component compared with Verification/Exact solution.");
      prm.declare_entry("Profile force loop",
                        "false",
                        Bool(),
                        "Time each part of the force evaluation (kinematics, material update, stable "
                        "step, bulk viscosity, internal force, boundary forces, communication) and "
                        "report the seconds in summary.json as results/force_profile; costs two "
                        "clock reads per cell and part.");
    }

    void
    declare_boundary_parameters(dealii::ParameterHandler &prm)
    {
      using namespace dealii::Patterns;
      prm.declare_entry("Boundary method",
                        "automatic",
                        Selection("automatic|strong|penalty"),
                        "How prescribed velocities and symmetry planes are imposed: automatic "
                        "(strongly on FE nodes, weakly by Nitsche's method for CRK), or force one "
                        "(strong needs an interpolating basis; penalty means Nitsche's method).");
      for (const char *c : component_names)
        {
          const std::string component = std::string("Component ") + c;
          prm.declare_entry(std::string("Initial displacement ") + c,
                            "0",
                            Anything(),
                            component + " of the initial displacement u(X) (m).");
          prm.declare_entry(std::string("Initial velocity ") + c,
                            "0",
                            Anything(),
                            component + " of the initial velocity v(X) (m/s).");
          prm.declare_entry(std::string("Prescribed velocity ") + c,
                            "0",
                            Anything(),
                            component + " of the velocity v(X, t) on the velocity boundaries (m/s).");
          prm.declare_entry(std::string("Traction ") + c,
                            "0",
                            Anything(),
                            component + " of the traction t(X, t) per unit reference area on the traction "
                                        "boundaries (Pa).");
        }
      prm.declare_entry("Velocity boundaries",
                        "",
                        ember::Patterns::boundaries(),
                        "Boundaries (names, ids or all) with prescribed velocity.");
      prm.declare_entry("Prescribed velocity components",
                        "x, y, z",
                        MultipleSelection("x|y|z"),
                        "Which components the velocity boundaries prescribe (x, y, z); the others stay free.");
      prm.declare_entry("Symmetry boundaries",
                        "",
                        ember::Patterns::boundaries(),
                        "Boundaries on a symmetry plane (the axis of an axisymmetric body): zero "
                        "normal velocity, no shear traction.");
      prm.declare_entry("Traction boundaries",
                        "",
                        ember::Patterns::boundaries(),
                        "Boundaries with a prescribed traction.");
      prm.declare_entry("Contact boundaries",
                        "",
                        ember::Patterns::boundaries(),
                        "Boundaries that may touch the rigid wall (frictionless penalty contact).");
      prm.declare_entry("Wall contact",
                        "unilateral",
                        Selection("unilateral|bilateral"),
                        "unilateral: the wall only pushes, a face may leave it (rebound, lift-off); "
                        "bilateral: the penalty also pulls a contact face back to the wall plane, so "
                        "it slides on the wall but never leaves it (the held face of the Taylor bar "
                        "benchmark; with CRK the way to hold a face under impact, doc/mechanics.md).");
      prm.declare_entry("Impact face boundaries",
                        "",
                        ember::Patterns::boundaries(),
                        "Boundaries whose largest current distance from the impact axis is reported "
                        "as mushroom_radius, with final_length (the extent along that axis); empty: "
                        "the contact boundaries. The axis: in 2d the last coordinate axis; in 3d the "
                        "line along the wall normal (the z axis without a wall) through the "
                        "reference centroid of these faces. Name the face here when it is held on the wall as a "
                        "symmetry plane instead of touching it by contact.");
      prm.declare_entry("Wall point",
                        "0, 0, 0",
                        ember::Patterns::coordinates(),
                        "A point of the rigid wall plane (m).");
      prm.declare_entry("Wall normal",
                        "0, 1, 0",
                        ember::Patterns::coordinates(),
                        "Normal of the rigid wall, pointing to the side where the body is.");
      prm.declare_entry("Particle contact",
                        "none",
                        Selection("none|wall|symmetry planes|wall and symmetry planes"),
                        "Which planes also hold every particle (CRK) or node (FE), not only the points of "
                        "the boundary faces: a frictionless penalty pushes an unknown whose site plus "
                        "displacement coefficient lies behind the plane (the rigid wall of Wall point and "
                        "Wall normal, whether or not Contact boundaries names faces; the planes of the "
                        "Symmetry boundaries). It holds material whose boundary faces failed or broke off "
                        "(doc/mechanics.md, \"Particle contact with the wall and the symmetry planes\").");
      prm.declare_entry("Particle contact stiffness",
                        "1",
                        ember::Patterns::Positive(),
                        "beta in the particle's spring k = beta c^2 m / h^2 (m its lumped mass, c the "
                        "largest P-wave speed, h the mean cell size): beta = 1 is as stiff as a lattice "
                        "spring between neighbours. The stable-step estimate includes it.");
    }
  } // namespace

  template <int dim>
  void
  Mechanics<dim>::declare_parameters(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Mechanics");
    declare_scheme_parameters(prm);
    declare_weak_boundary_parameters(prm);
    declare_separation_parameters(prm);
    declare_stable_step_parameters(prm);
    declare_boundary_parameters(prm);
    prm.leave_subsection();
  }

  template <int dim>
  std::vector<std::string>
  Mechanics<dim>::provided_fields()
  {
    return {fields::dissipated_heat};
  }

  template <int dim>
  std::vector<FieldRequirement>
  Mechanics<dim>::required_fields(const std::set<std::string> &)
  {
    return {};
  }

  template <int dim>
  Mechanics<dim>::Mechanics(const SimulationContext<dim> &context)
    : context(context)
  {
    const Scene &scene = context.scene;
    // The mesh says how it stands for the body (Geometry/Coordinate system):
    // 3d as it is, a 2d mesh a plane-strain slab or a meridian half-plane.
    geometry = dim == 3                       ? MechanicsGeometry::three_dimensional :
               context.domain.axisymmetric() ? MechanicsGeometry::axisymmetric :
                                               MechanicsGeometry::plane_strain;
    cfl_safety = scene.get_positive_double("Mechanics/CFL safety factor");
    penalty_factor        = scene.get_positive_double("Mechanics/Penalty factor");
    nitsche_factor        = scene.get_positive_double("Mechanics/Nitsche factor");
    nitsche_consistency   = scene.get("Mechanics/Weak boundary form") == "nitsche";
    // Only Nitsche's consistency pair can make the stiffness indefinite; a
    // spring of any positive stiffness (penalty only) cannot.
    if (nitsche_consistency && nitsche_factor <= 1)
      scene.fail("Mechanics/Nitsche factor",
                 "must exceed 1 with Weak boundary form = nitsche: at or below it the boundary terms can make the "
                 "stiffness indefinite, and the explicit steps then grow without bound");
    eigenvalue_step       = scene.get("Mechanics/Stable step estimate") == "eigenvalue";
    locate_stiffest_mode  = scene.get_bool("Mechanics/Locate stiffest mode");
    if (locate_stiffest_mode && !eigenvalue_step)
      scene.fail("Mechanics/Locate stiffest mode",
                 "needs Mechanics/Stable step estimate = eigenvalue: the spacing bound has no mode to locate");
    eigenvalue_refresh_interval = static_cast<unsigned int>(scene.get_integer("Mechanics/Eigenvalue refresh interval"));
    eigenvalue_refresh_fraction = scene.get_double("Mechanics/Eigenvalue refresh fraction");
    hourglass_stiffness   = scene.get_positive_double("Mechanics/Hourglass stiffness");
    viscosity_quadratic   = scene.get_nonnegative_double("Mechanics/Bulk viscosity quadratic");
    viscosity_linear      = scene.get_nonnegative_double("Mechanics/Bulk viscosity linear");
    initial_temperature   = scene.get_positive_double("Mechanics/Temperature");
    plastic_work_to_heat  = scene.get_nonnegative_double("Mechanics/Plastic work to heat");
    use_mean_dilatation   = scene.get_bool("Mechanics/Mean dilatation");
    profile.enabled       = scene.get_bool("Mechanics/Profile force loop");
    energy_error_limit    = scene.get_nonnegative_double("Mechanics/Energy error limit");
    minimum_step_fraction = scene.get_nonnegative_double("Mechanics/Minimum step fraction");
    if (minimum_step_fraction >= 1)
      scene.fail("Mechanics/Minimum step fraction", "must be below 1");
    const std::string verified = scene.get("Mechanics/Verified component");
    verified_component         = verified == "x" ? 0 : (verified == "y" ? 1 : 2);
    if (verified_component >= dim)
      scene.fail("Mechanics/Verified component", "a " + std::to_string(dim) + "d scene has no " + verified);
    read_boundary_conditions();
    // Without a temperature field each point heats itself: then c is needed.
    materials = std::make_unique<BodyMaterials>(context.scene, context.material,
                                                !context.others_provide(fields::temperature));
    setup_scatter_sites();
  }

  template <int dim>
  void
  Mechanics<dim>::read_boundary_conditions()
  {
    const Scene &scene = context.scene;
    for (unsigned int c = 0; c < dim; ++c)
      {
        const std::string n     = component_names[c];
        initial_displacement[c] = parse_function<dim>(scene, "Mechanics/Initial displacement " + n);
        initial_velocity[c]     = parse_function<dim>(scene, "Mechanics/Initial velocity " + n);
        prescribed_velocity[c]  = parse_function<dim>(scene, "Mechanics/Prescribed velocity " + n);
        traction[c]             = parse_function<dim>(scene, "Mechanics/Traction " + n);
      }
    // A 2d scene ignores z, so the default "x, y, z" fits every dimension.
    for (const std::string &c : scene.get_list("Mechanics/Prescribed velocity components"))
      {
        const unsigned int index = std::find(std::begin(component_names), std::end(component_names), c) -
                                   std::begin(component_names);
        if (index < dim)
          prescribed_component[index] = true;
      }

    velocity_ids    = context.domain.boundary_ids(scene, "Mechanics/Velocity boundaries");
    symmetry_ids    = context.domain.boundary_ids(scene, "Mechanics/Symmetry boundaries");
    traction_ids    = context.domain.boundary_ids(scene, "Mechanics/Traction boundaries");
    contact_ids     = context.domain.boundary_ids(scene, "Mechanics/Contact boundaries");
    bilateral_wall  = scene.get("Mechanics/Wall contact") == "bilateral";
    impact_face_ids = context.domain.boundary_ids(scene, "Mechanics/Impact face boundaries");
    if (impact_face_ids.empty())
      impact_face_ids = contact_ids;
    for (const auto id : velocity_ids)
      if (symmetry_ids.count(id) + traction_ids.count(id) > 0)
        scene.fail("Mechanics/Velocity boundaries",
                   "boundary " + std::to_string(id) + " also has a symmetry or traction condition");
    for (const auto id : symmetry_ids)
      if (traction_ids.count(id) > 0)
        scene.fail("Mechanics/Symmetry boundaries", "boundary " + std::to_string(id) + " also has a traction condition");

    wall.point  = dealii::Point<dim>(scene.get_vector<dim>("Mechanics/Wall point"));
    wall.normal = scene.get_vector<dim>("Mechanics/Wall normal");
    if (wall.normal.norm() == 0)
      scene.fail("Mechanics/Wall normal", "must not be zero");
    wall.normal /= wall.normal.norm();
  }

  template <int dim>
  Mechanics<dim>::~Mechanics() = default;

  template <int dim>
  std::string
  Mechanics<dim>::name() const
  {
    return "mechanics";
  }

  template <int dim>
  bool
  Mechanics<dim>::keeps_shapes() const
  {
    return true;
  }

  template <int dim>
  bool
  Mechanics<dim>::is_transient() const
  {
    return true;
  }

  template <int dim>
  StepKind
  Mechanics<dim>::step_kind() const
  {
    return StepKind::explicit_dynamics;
  }

  template <int dim>
  std::string
  Mechanics<dim>::describe_step() const
  {
    return "central differences in CFL-limited sub-steps (lumped mass)";
  }

  template <int dim>
  dealii::types::global_dof_index
  Mechanics<dim>::n_unknowns() const
  {
    return dim * basis().n_dofs();
  }

  template <int dim>
  const Basis<dim> &
  Mechanics<dim>::basis() const
  {
    return context.discretization.basis();
  }

  template <int dim>
  const ShapeData<dim> &
  Mechanics<dim>::cell_shape(const cell_iterator &cell) const
  {
    return nodal ? nodal->cell(cell) : gauss_shape(cell);
  }

  template <int dim>
  void
  Mechanics<dim>::setup_scatter_sites()
  {
    scatter_sites.resize(materials->size());
    for (unsigned int m = 0; m < materials->size(); ++m)
      if (materials->model(m).draws_strength() &&
          !context.scene.get(materials->section(m) + "/Failure/Scatter site").empty())
        scatter_sites[m] = parse_function<dim>(context.scene, materials->section(m) + "/Failure/Scatter site");
  }

  template <int dim>
  PointSite
  Mechanics<dim>::point_site(const cell_iterator &cell, const unsigned int q) const
  {
    const ShapeData<dim> &shape = cell_shape(cell);
    const auto &          sites = scatter_sites[materials->index(cell->active_cell_index())];
    PointSite             site;
    if (sites)
      site.position[0] = sites->value(shape.points[q]);
    else
      for (unsigned int d = 0; d < dim; ++d)
        site.position[d] = shape.points[q][d];
    // JxW carries 2 pi r in an axisymmetric body: a volume, as in 3d.
    site.measure           = shape.JxW[q];
    site.measure_dimension = geometry == MechanicsGeometry::plane_strain ? 2 : 3;
    return site;
  }

  template <int dim>
  const dealii::IndexSet &
  Mechanics<dim>::relevant_dofs() const
  {
    // A nodal domain can reach unknowns beyond the basis' relevant ones.
    return nodal ? ghosted_unknowns : basis().locally_relevant_dofs();
  }

  template <int dim>
  const ShapeData<dim> &
  Mechanics<dim>::gauss_shape(const cell_iterator &cell) const
  {
    // Kept by the scene's cache: keeps_shapes() asks for it.
    return context.discretization.shapes().cell(cell);
  }

  template <int dim>
  const ShapeData<dim> &
  Mechanics<dim>::face_shape(const cell_iterator &cell, const unsigned int face) const
  {
    if (!cut_face_shapes.empty())
      {
        const auto cut = cut_face_shapes.find({cell->active_cell_index(), face});
        if (cut != cut_face_shapes.end())
          return cut->second;
      }
    return context.discretization.shapes().face(cell, face);
  }

  template <int dim>
  void
  Mechanics<dim>::setup()
  {
    dealii::TimerOutput::Scope scope(context.timer, "mechanics: setup");
    const std::string          method = context.scene.get("Mechanics/Boundary method");
    if (method == "strong" && !basis().interpolates())
      context.scene.fail("Mechanics/Boundary method",
                         "strong imposition needs an interpolating basis; " + basis().method() + " needs penalty");
    strong_boundaries = method == "strong" || (method == "automatic" && basis().interpolates());

    materials->assign_cells(context.domain.triangulation());
    region_sums.assign(materials->size(), std::vector<double>(1 + 2 * dim, 0.0));
    setup_nodal_integration();
    setup_separation();
    allocate_state();
    compute_reference_modulus();
    setup_piece_contact();
    setup_hourglass_control();
    allocate_penalty_faces();
    find_forced_faces();
    prepare_nitsche_cells();
    assemble_lumped_mass();
    setup_particle_contact();
    if (strong_boundaries)
      find_held_unknowns();

    context.log << "  mechanics: " << geometry_name(geometry) << ", material " << materials->describe()
                << (use_mean_dilatation ? ", mean dilatation" : "")
                << (strong_boundaries     ? ", strong boundary conditions" :
                    nitsche_consistency ? ", penalty boundary conditions" :
                                          ", penalty boundary conditions without Nitsche's consistency terms")
                << std::endl;
    if (!basis().interpolates())
      log_support_sizes();
  }

  template <int dim>
  void
  Mechanics<dim>::setup_nodal_integration()
  {
    const auto *crk = dynamic_cast<const CRKBasis<dim> *>(&basis());
    if (crk == nullptr || !crk->integrates_at_particles())
      return;
    // Cells with a Nitsche face take their boundary traction from the
    // stress at their own points: each must get one (the axis of a body of
    // revolution, held by a plain penalty, needs none).
    const auto &      tria = context.domain.triangulation();
    std::vector<bool> needs_point(tria.n_active_cells(), false);
    for (const auto &cell : tria.active_cell_iterators())
      if (cell->is_locally_owned())
        for (const unsigned int f : cell->face_indices())
          if (cell->face(f)->at_boundary() && !on_axis(cell->face(f)->center(), cell->minimum_vertex_distance()) &&
              (velocity_ids.count(cell->face(f)->boundary_id()) > 0 ||
               symmetry_ids.count(cell->face(f)->boundary_id()) > 0))
            needs_point[cell->active_cell_index()] = true;
    nodal_stabilization = context.scene.get("Discretization/CRK/Nodal stabilization") == "natural";
    const auto rule = context.scene.get("Discretization/CRK/Integration") == "scni" ?
                        NodalIntegration<dim>::Rule::conforming :
                        NodalIntegration<dim>::Rule::corrected;
    nodal = std::make_unique<NodalIntegration<dim>>(
      *crk, context.discretization.shapes(), context.domain, needs_point, rule, nodal_stabilization);
    cells_needing_points = needs_point;
    ghosted_unknowns     = nodal->relevant_unknowns();
    context.log << "  mechanics: " << nodal->description() << ", "
                << (nodal_stabilization ? "natural stabilization" : "no stabilization")
                << (use_mean_dilatation ? "; no mean dilatation (one point a particle has no cell to average over)" :
                                          "")
                << std::endl;
    use_mean_dilatation = false;
  }

  template <int dim>
  void
  Mechanics<dim>::log_support_sizes() const
  {
    // What the force loop sums over: unknowns reaching a point, against the
    // cell's whole list (which the dense shape tables would have summed over).
    double entries = 0, dense = 0, n_points = 0;
    for (const auto &cell : context.domain.triangulation().active_cell_iterators())
      if (cell->is_locally_owned())
        {
          const auto &supports = point_supports[cell->active_cell_index()];
          entries += supports.n_entries();
          dense += supports.n_entries() / supports.fill_fraction();
          n_points += cell_shape(cell).n_points();
        }
    const MPI_Comm comm = context.domain.communicator();
    entries             = dealii::Utilities::MPI::sum(entries, comm);
    dense               = dealii::Utilities::MPI::sum(dense, comm);
    n_points            = dealii::Utilities::MPI::sum(n_points, comm);
    context.log << "  mechanics: " << std::lround(entries / n_points) << " unknowns reach a point on average, of "
                << std::lround(dense / n_points) << " on its cell" << std::endl;
  }

  template <int dim>
  void
  Mechanics<dim>::allocate_state()
  {
    const MPI_Comm     comm    = context.domain.communicator();
    const auto &       tria    = context.domain.triangulation();
    const unsigned int n_q     = basis().cell_quadrature().size();
    owned_indices.clear();
    for (const auto i : basis().locally_owned_dofs())
      owned_indices.push_back(i);
    const unsigned int n_owned = owned_indices.size();
    for (unsigned int c = 0; c < dim; ++c)
      {
        u[c].assign(n_owned, 0.0);
        v[c].assign(n_owned, 0.0);
        f[c].assign(n_owned, 0.0);
        f_boundary[c].assign(n_owned, 0.0);
        displacement[c].reinit(basis().locally_owned_dofs(), relevant_dofs(), comm);
        owned_work_vector[c].reinit(basis().locally_owned_dofs(), comm);
        velocity_output[c].reinit(basis().locally_owned_dofs(), relevant_dofs(), comm);
        internal_force[c].reinit(basis().locally_owned_dofs(), comm);
        boundary_force[c].reinit(basis().locally_owned_dofs(), comm);
      }
    relevant_indices.clear();
    for (const auto i : relevant_dofs())
      relevant_indices.push_back(i);
    for (unsigned int c = 0; c < dim; ++c)
      {
        relevant_u[c].assign(relevant_indices.size(), 0.0);
        relevant_force[c].assign(relevant_indices.size(), 0.0);
        relevant_boundary_force[c].assign(relevant_indices.size(), 0.0);
      }

    cell_size.assign(tria.n_active_cells(), 0.0);
    for (const auto &cell : tria.active_cell_iterators())
      if (cell->is_locally_owned())
        cell_size[cell->active_cell_index()] = cell->minimum_vertex_distance();
    index_cell_unknowns();

    if (nodal)
      {
        material_state.reinit(tria, nodal->points_per_cell(), materials->n_state_variables());
        points.reinit(tria, nodal->points_per_cell());
        if (nodal_stabilization)
          stabilization_state.reinit(tria, nodal->points_per_cell(), 2 * dim * dim * dim + 1);
      }
    else
      {
        material_state.reinit(tria, n_q, materials->n_state_variables());
        points.reinit(tria, n_q);
      }
    if (context.others_provide(fields::temperature))
      dissipated_heat.reinit(tria, n_q, 2);
  }

  template <int dim>
  void
  Mechanics<dim>::compute_reference_modulus()
  {
    // The P-wave modulus of each virgin material sets its penalty stiffness.
    reference_modulus.assign(materials->size(), 0.0);
    reference_tangent.assign(materials->size(), dealii::Tensor<4, 3>());
    for (unsigned int m = 0; m < materials->size(); ++m)
      compute_reference_modulus(materials->model(m), materials->section(m), reference_modulus[m], reference_tangent[m]);
  }

  template <int dim>
  void
  Mechanics<dim>::compute_reference_modulus(const MaterialModel & material,
                                            const std::string &   section,
                                            double &              modulus,
                                            dealii::Tensor<4, 3> &tangent) const
  {
    std::vector<double>  state(material.n_state_variables());
    dealii::Tensor<2, 3> identity;
    for (unsigned int i = 0; i < 3; ++i)
      identity[i][i] = 1;
    material.initialize_state(state.data());
    const MaterialResponse r = material.update(identity, 0.0, initial_temperature, state.data());
    modulus                  = material.density() * r.wave_speed * r.wave_speed;
    if (!(modulus > 0) || !std::isfinite(modulus))
      context.scene.fail(section + "/Model", "the material reports no positive wave speed at rest");

    // dP/dF at rest by central differences, for any model: a relative
    // perturbation of 1e-6 is elastic for every yield strain worth the name
    // and leaves a truncation error of order 1e-12 against round-off 1e-10.
    const double eta = 1e-6;
    for (unsigned int i = 0; i < 3; ++i)
      for (unsigned int j = 0; j < 3; ++j)
        {
          dealii::Tensor<2, 3> P_plus, P_minus;
          for (const int sign : {1, -1})
            {
              dealii::Tensor<2, 3> F = identity;
              F[i][j] += sign * eta;
              material.initialize_state(state.data());
              (sign > 0 ? P_plus : P_minus) =
                material.update(F, 0.0, initial_temperature, state.data()).first_piola_kirchhoff;
            }
          for (unsigned int c = 0; c < 3; ++c)
            for (unsigned int b = 0; b < 3; ++b)
              tangent[c][b][i][j] = (P_plus[c][b] - P_minus[c][b]) / (2 * eta);
        }
  }

  template <int dim>
  void
  Mechanics<dim>::setup_hourglass_control()
  {
    // A cell integrated at its centre alone cannot see the bilinear
    // (hourglass) patterns of the unknowns on its vertices, FE nodal values
    // or CRK particle coefficients; they need a stiffness of their own.
    if (basis().cell_quadrature().size() != 1)
      return;
    check_one_point_integration();
    hourglass = std::make_unique<HourglassControl<dim>>();
    const auto &tria = context.domain.triangulation();
    hourglass->reinit(tria.n_active_cells());
    // The linear part that gamma removes is the Q1 interpolant's, whatever
    // the basis: Q1 gradients at the centre on the straight-sided cell.
    const dealii::FE_Q<dim>  q1(1);
    dealii::FEValues<dim>    centre(dealii::StaticMappingQ1<dim>::mapping, q1, dealii::QMidpoint<dim>(),
                                 dealii::update_gradients | dealii::update_JxW_values);
    std::vector<dealii::Tensor<1, dim>> gradients(q1.n_dofs_per_cell());
    for (const auto &cell : tria.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          centre.reinit(cell);
          std::array<dealii::Point<dim>, HourglassControl<dim>::n_vertices> vertices;
          std::array<unsigned int, HourglassControl<dim>::n_vertices>       unknowns;
          const auto on_vertices = basis().vertex_unknowns(cell, cell_shape(cell));
          for (unsigned int v = 0; v < vertices.size(); ++v)
            {
              vertices[v]  = cell->vertex(v);
              unknowns[v]  = on_vertices[v];
              gradients[v] = centre.shape_grad(v, 0);
              if (unknowns[v] == dealii::numbers::invalid_unsigned_int)
                fail_without_vertex_particle();
            }
          hourglass->set_cell(cell->active_cell_index(), vertices, unknowns, gradients.data(), centre.JxW(0),
                              reference_modulus[materials->index(cell->active_cell_index())], hourglass_stiffness);
        }
    context.log << "  mechanics: one point a cell, Flanagan-Belytschko hourglass stiffness " << hourglass_stiffness
                << std::endl;
  }

  template <int dim>
  void
  Mechanics<dim>::fail_without_vertex_particle() const
  {
    const std::string need = "one point a cell needs hourglass control on the particles at the cell's vertices, ";
    if (context.scene.get_double("Discretization/CRK/Jitter") > 0)
      context.scene.fail("Discretization/CRK/Jitter",
                         need + "and jittered particles are off their vertices; use no jitter or 2 or more points");
    context.scene.fail("Discretization/CRK/Normalized support size",
                       need + "and a vertex's particle does not reach the cell's centre; use a larger support or 2 "
                              "or more points");
  }

  template <int dim>
  void
  Mechanics<dim>::check_one_point_integration() const
  {
    if (geometry == MechanicsGeometry::axisymmetric)
      context.scene.fail("Discretization/Quadrature points",
                         "one point a cell (reduced integration with hourglass control) is for plane strain "
                         "and 3d; an axisymmetric body needs 2 or more");
    const bool fe = basis().interpolates();
    const std::string degree = fe ? "FE degree" : "CRK/Particle degree";
    if (context.scene.get_integer("Discretization/" + degree) != 1)
      context.scene.fail("Discretization/Quadrature points",
                         std::string("one point a cell (with hourglass control) is for ") +
                           (fe ? "the Q1 element" : "particles on the vertices only") + "; " + degree + " " +
                           context.scene.get("Discretization/" + degree) + " needs 2 or more points");
  }

  template <int dim>
  void
  Mechanics<dim>::publish()
  {
    // The heat the points dissipate goes to a temperature field when there
    // is one; otherwise each point keeps it (adiabatic heating).
    if (context.others_provide(fields::temperature))
      context.fields.publish(fields::dissipated_heat, dissipated_heat, name());
  }

  template <int dim>
  void
  Mechanics<dim>::connect()
  {
    temperature = context.fields.template find<ThermalField<dim>>(fields::temperature, name());
    if (temperature == nullptr)
      context.log << "  mechanics: no temperature field: plastic work heats each point adiabatically" << std::endl;
  }

  template <int dim>
  template <typename Function>
  void
  Mechanics<dim>::for_each_prescribed_face(const Function &f)
  {
    const unsigned int n_faces = dealii::GeometryInfo<dim>::faces_per_cell;
    for (const auto &cell : context.domain.triangulation().active_cell_iterators())
      if (cell->is_locally_owned())
        for (unsigned int face = 0; face < n_faces; ++face)
          {
            const int slot = face_slot[cell->active_cell_index() * n_faces + face];
            if (slot >= 0)
              f(face_displacement[slot], face_shape(cell, face));
          }
  }

  template <int dim>
  void
  Mechanics<dim>::communicate_displacement()
  {
    ForceProfile::Scope scope(profile, ForceProfile::communication);
    for (unsigned int c = 0; c < dim; ++c)
      ghost_values(c, u[c], displacement[c], relevant_u[c]);
  }

  template <int dim>
  void
  Mechanics<dim>::ghost_values(const unsigned int                  c,
                               const std::vector<double> &         owned,
                               dealii::PETScWrappers::MPI::Vector &ghosted,
                               std::vector<double> &               relevant) const
  {
    owned_work_vector[c].set(owned_indices, owned);
    owned_work_vector[c].compress(dealii::VectorOperation::insert);
    ghosted = owned_work_vector[c];
    ghosted.extract_subvector_to(relevant_indices, relevant);
  }

  template <int dim>
  void
  Mechanics<dim>::initialize(const double start_time)
  {
    time_now = start_time;
    for (unsigned int c = 0; c < dim; ++c)
      {
        initial_displacement[c]->set_time(start_time);
        initial_velocity[c]->set_time(start_time);
        basis().interpolate(*initial_displacement[c], owned_work_vector[c]);
        owned_work_vector[c].extract_subvector_to(owned_indices, u[c]);
        basis().interpolate(*initial_velocity[c], owned_work_vector[c]);
        owned_work_vector[c].extract_subvector_to(owned_indices, v[c]);
      }
    impose_held_velocities(start_time);
    communicate_displacement();

    stabilization_state.data = 0;
    for (const auto &cell : context.domain.triangulation().active_cell_iterators())
      if (cell->is_locally_owned())
        for (unsigned int q = 0; q < cell_shape(cell).n_points(); ++q)
          {
            material(cell).initialize_state(material_state.at(cell, q));
            if (material(cell).draws_strength())
              material(cell).draw_strength(material_state.at(cell, q), point_site(cell, q));
            points.at(cell, q)             = MechanicsPoint();
            points.at(cell, q).temperature = initial_temperature;
          }

    // The CRK penalty pulls boundary points towards the displacement the
    // prescribed velocity has carried them by, starting from the initial one.
    for_each_prescribed_face([&](std::vector<dealii::Tensor<1, dim>> &g, const ShapeData<dim> &face_data) {
      g.resize(face_data.n_points());
      for (unsigned int q = 0; q < face_data.n_points(); ++q)
        for (unsigned int c = 0; c < dim; ++c)
          g[q][c] = initial_displacement[c]->value(face_data.points[q]);
    });

    if (temperature != nullptr)
      read_temperature();
    energy              = EnergyAccount();
    initial_stable_step = 0;
    step_calibration    = 0;
    compute_forces(start_time, 0.0);
    if (eigenvalue_step)
      calibrate_stable_step();
    initial_stable_step  = stable_step;
    energy.kinetic       = kinetic_energy();
    energy.initial_total = energy.kinetic + energy.stored;
    smallest_step        = stable_step;
  }

  template <int dim>
  void
  Mechanics<dim>::read_temperature()
  {
    dealii::TimerOutput::Scope scope(context.timer, "mechanics: temperature");
    QuadraturePointState       values;
    values.reinit(context.domain.triangulation(), basis().cell_quadrature().size(), 1);
    temperature->values_at_points(values, 0);
    if (!nodal)
      {
        for (unsigned int p = 0; p < points.size(); ++p)
          points[p].temperature = values.point(p)[0];
        return;
      }
    // Nodal integration: the field lives at the Gauss points; each particle
    // of a cell takes the cell's mean temperature.
    for (const auto &cell : context.domain.triangulation().active_cell_iterators())
      if (cell->is_locally_owned() && cell_shape(cell).n_points() > 0)
        {
          const ShapeData<dim> &gauss       = gauss_shape(cell);
          double                heat_mass = 0, volume = 0;
          for (unsigned int q = 0; q < gauss.n_points(); ++q)
            {
              heat_mass += gauss.JxW[q] * values.at(cell, q)[0];
              volume += gauss.JxW[q];
            }
          for (unsigned int q = 0; q < cell_shape(cell).n_points(); ++q)
            points.at(cell, q).temperature = heat_mass / volume;
        }
  }

  template <int dim>
  void
  Mechanics<dim>::publish_dissipated_heat()
  {
    // The plastic share of the dissipation and all of the viscous work since
    // the last hand-over; the marks say what was handed over, so the next
    // step publishes only what it adds.
    const auto hand_over = [&](MechanicsPoint &point, double *heat) {
      const double viscous          = point.viscous_energy_density - point.viscous_at_hand_over;
      const double plastic          = point.dissipated_energy_density - point.dissipated_at_hand_over - viscous;
      heat[0]                       = plastic_work_to_heat * plastic + viscous;
      heat[1]                       = viscous;
      point.dissipated_at_hand_over = point.dissipated_energy_density;
      point.viscous_at_hand_over    = point.viscous_energy_density;
    };
    if (!nodal)
      {
        for (unsigned int p = 0; p < points.size(); ++p)
          hand_over(points[p], dissipated_heat.point(p));
        return;
      }
    // Nodal integration: heat's points are the cells' Gauss points, which
    // receive the particles' heat with its total kept.
    QuadraturePointState at_particles;
    at_particles.reinit(context.domain.triangulation(), nodal->points_per_cell(), 2);
    for (unsigned int p = 0; p < points.size(); ++p)
      hand_over(points[p], at_particles.point(p));
    nodal->spread_to_cell_quadrature(at_particles, dissipated_heat);
  }

  template <int dim>
  double
  Mechanics<dim>::kinetic_energy() const
  {
    double e = 0;
    for (unsigned int c = 0; c < dim; ++c)
      for (unsigned int k = 0; k < owned_indices.size(); ++k)
        e += 0.5 * lumped_mass[k] * v[c][k] * v[c][k];
    return dealii::Utilities::MPI::sum(e, context.domain.communicator());
  }

  template <int dim>
  void
  Mechanics<dim>::substep(const double dt)
  {
    const MPI_Comm     comm    = context.domain.communicator();
    const unsigned int n_owned = owned_indices.size();

    // Held unknowns keep their own energy book: what the reaction does.
    std::vector<double> v_start(held.size()), f_start(held.size());
    for (unsigned int h = 0; h < held.size(); ++h)
      {
        v_start[h] = v[held[h].component][held[h].k];
        f_start[h] = f[held[h].component][held[h].k];
      }

    std::array<std::vector<double>, dim> du, boundary_start;
    for (unsigned int c = 0; c < dim; ++c)
      for (unsigned int k = 0; k < n_owned; ++k)
        v[c][k] += 0.5 * dt * f[c][k] / lumped_mass[k];
    impose_held_velocities(time_now + 0.5 * dt);
    for (unsigned int c = 0; c < dim; ++c)
      {
        du[c].resize(n_owned);
        for (unsigned int k = 0; k < n_owned; ++k)
          {
            du[c][k] = dt * v[c][k];
            u[c][k] += du[c][k];
          }
        boundary_start[c] = f_boundary[c];
      }
    communicate_displacement();

    // The displacement the prescribed velocity carries CRK boundary points
    // by, by the midpoint rule (exact for velocities linear in time).
    if (!face_displacement.empty())
      {
        for (unsigned int c = 0; c < dim; ++c)
          prescribed_velocity[c]->set_time(time_now + 0.5 * dt);
        for_each_prescribed_face([&](std::vector<dealii::Tensor<1, dim>> &g, const ShapeData<dim> &face_data) {
          for (unsigned int q = 0; q < face_data.n_points(); ++q)
            for (unsigned int c = 0; c < dim; ++c)
              g[q][c] += dt * prescribed_velocity[c]->value(face_data.points[q]);
        });
      }

    compute_forces(time_now + dt, dt);

    double work = 0;
    for (unsigned int c = 0; c < dim; ++c)
      for (unsigned int k = 0; k < n_owned; ++k)
        {
          work += 0.5 * du[c][k] * (boundary_start[c][k] + f_boundary[c][k]);
          v[c][k] += 0.5 * dt * f[c][k] / lumped_mass[k];
        }
    impose_held_velocities(time_now + dt);
    for (unsigned int h = 0; h < held.size(); ++h)
      {
        const unsigned int c = held[h].component, k = held[h].k;
        const double       m = lumped_mass[k];
        work += 0.5 * m * (v[c][k] * v[c][k] - v_start[h] * v_start[h]) - 0.5 * du[c][k] * (f_start[h] + f[c][k]);
      }
    energy.external_work += dealii::Utilities::MPI::sum(work, comm);
    time_now += dt;
    ++n_substeps;
    ++substeps_since_estimate;
    smallest_step = std::min(smallest_step, dt);
  }

  template <int dim>
  void
  Mechanics<dim>::advance(const double time, const double time_step)
  {
    dealii::TimerOutput::Scope scope(context.timer, "mechanics: time stepping");
    time_now         = time;
    const double end = time + time_step;
    // Equal sub-steps that land on the end of the macro step, re-chosen after
    // every sub-step as the stable step changes with the deformation.
    while (end - time_now > 1e-12 * time_step)
      {
        const double       remaining = end - time_now;
        if (eigenvalue_refresh_due())
          calibrate_stable_step();
        const unsigned int n         = static_cast<unsigned int>(std::ceil(remaining / stable_step - 1e-9));
        substep(remaining / std::max(n, 1u));
        if (cuts && ++substeps_since_separation >= separation_interval)
          cut_failed_particles();
      }
    time_now       = end;
    energy.kinetic = kinetic_energy();
    if (temperature != nullptr)
      publish_dissipated_heat();
    check_energy_balance(end);
  }

  template <int dim>
  void
  Mechanics<dim>::check_energy_balance(const double t)
  {
    const double error = energy.relative_balance_error();
    max_energy_error   = std::max(max_energy_error, error);
    if (energy_error_limit > 0 && error > energy_error_limit)
      {
        std::ostringstream s;
        s << "mechanics: the energy balance error " << error << " exceeds Mechanics/Energy error limit = "
          << energy_error_limit << " at t = " << t << " s; the last good output (fields or time series) is at t = "
          << last_output_time << " s";
        throw RunError(s.str());
      }
  }

  template <int dim>
  void
  Mechanics<dim>::end_step(const double, const double)
  {
    // Conduction and reaction changed the field since mechanics handed its
    // heat over: the material sees it from now on.
    if (temperature != nullptr)
      read_temperature();
  }

  template <int dim>
  ErrorNorms
  Mechanics<dim>::compute_errors(const dealii::Function<dim> &exact, const double) const
  {
    return compute_error_norms(basis(), context.domain, displacement[verified_component], exact);
  }

  template class Mechanics<2>;
  template class Mechanics<3>;

  EMBER_REGISTER_PHYSICS(Mechanics,
                         "mechanics",
                         "Explicit total-Lagrangian dynamics of solids (central differences, lumped mass, "
                         "CFL sub-steps) with velocity, symmetry, traction and rigid-wall contact "
                         "boundaries; plane strain, axisymmetric or 3d.")
} // namespace ember
