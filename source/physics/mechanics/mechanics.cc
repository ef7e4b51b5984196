#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/fe/mapping_q1.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/lac/affine_constraints.h>

#include <ember/base/function_expression.h>
#include <ember/base/input_error.h>
#include <ember/base/scene.h>
#include <ember/geometry/domain.h>
#include <ember/physics/heat/heat_conduction.h>
#include <ember/physics/mechanics/mechanics.h>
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

    // Extra doubles each point keeps after the material's own state.
    enum PointExtras : unsigned int
    {
      stored_energy_density = 0,    ///< J/m^3, after the last increment
      dissipated_energy_density,    ///< J/m^3, accumulated since the start
      plastic_strain,               ///< equivalent plastic strain
      point_temperature,            ///< K, what the material sees
      dissipated_at_exchange,       ///< J/m^3, the dissipated energy density when heat last took its share
      viscous_energy_density,       ///< J/m^3, work of the bulk viscosity (part of the dissipated energy)
      viscous_at_exchange,          ///< J/m^3, ... when heat last took it
      previous_cell_volume_ratio,   ///< the cell's mean J at the last force evaluation
      n_point_extras
    };

    template <int dim>
    std::string
    point_to_string(const dealii::Point<dim> &p)
    {
      std::ostringstream s;
      s.precision(6);
      s << "(";
      for (unsigned int d = 0; d < dim; ++d)
        s << (d > 0 ? ", " : "") << p[d];
      s << ")";
      return s.str();
    }

    /** The coordinate x_d as a function (positions of FE nodes). */
    template <int dim>
    class Coordinate : public dealii::Function<dim>
    {
    public:
      explicit Coordinate(const unsigned int d)
        : d(d)
      {}
      double
      value(const dealii::Point<dim> &p, const unsigned int = 0) const override
      {
        return p[d];
      }

    private:
      unsigned int d;
    };
  } // namespace

  template <int dim>
  void
  Mechanics<dim>::declare_parameters(dealii::ParameterHandler &prm)
  {
    using dealii::Patterns::Anything;
    using dealii::Patterns::Bool;
    using dealii::Patterns::Double;
    using dealii::Patterns::Selection;

    prm.enter_subsection("Mechanics");
    prm.declare_entry("CFL safety factor",
                      "0.5",
                      Double(),
                      "Sub-step = factor * min over points of (current length / wave speed); in "
                      "(0, 1], since central differences are unstable beyond the critical step.");
    prm.declare_entry("Penalty factor",
                      "10",
                      Double(),
                      "beta in the penalty stiffness beta rho0 c0^2 / h of wall contact and of "
                      "boundary conditions imposed by penalty; the sub-step shrinks by "
                      "sqrt(1 + beta / 2) when penalties are in play.");
    prm.declare_entry("Temperature",
                      "293",
                      Double(),
                      "Initial temperature the material models see (K), uniform; with heat "
                      "enabled they see heat's temperature field instead.");
    prm.declare_entry("Plastic work to heat",
                      "0.9",
                      Double(0, 1),
                      "Fraction of the dissipated (plastic) work that becomes heat, the "
                      "Taylor-Quinney coefficient. With heat enabled it is added to heat's field "
                      "every macro step; otherwise each point heats adiabatically.");
    prm.declare_entry("Specific heat",
                      "385",
                      Double(),
                      "Specific heat c (J/(kg K)) of the adiabatic point heating when heat is not "
                      "enabled (heat's own c otherwise); must be positive.");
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
    prm.declare_entry("Boundary method",
                      "automatic",
                      Selection("automatic|strong|penalty"),
                      "How prescribed velocities and symmetry planes are imposed: automatic "
                      "(strongly on FE nodes, by penalty with a consistency term for CRK), or "
                      "force one (strong needs an interpolating basis).");
    for (const char *c : component_names)
      {
        prm.declare_entry(std::string("Initial displacement ") + c,
                          "0",
                          Anything(),
                          std::string("Component ") + c + " of the initial displacement u(X) (m).");
        prm.declare_entry(std::string("Initial velocity ") + c,
                          "0",
                          Anything(),
                          std::string("Component ") + c + " of the initial velocity v(X) (m/s).");
        prm.declare_entry(std::string("Prescribed velocity ") + c,
                          "0",
                          Anything(),
                          std::string("Component ") + c +
                            " of the velocity v(X, t) on the velocity boundaries (m/s).");
        prm.declare_entry(std::string("Traction ") + c,
                          "0",
                          Anything(),
                          std::string("Component ") + c +
                            " of the traction t(X, t) per unit reference area on the traction "
                            "boundaries (Pa).");
      }
    prm.declare_entry("Velocity boundaries",
                      "",
                      Anything(),
                      "Boundaries (names, ids or all) with prescribed velocity.");
    prm.declare_entry("Prescribed velocity components",
                      "x, y, z",
                      Anything(),
                      "Which components the velocity boundaries prescribe (x, y, z); the others stay free.");
    prm.declare_entry("Symmetry boundaries",
                      "",
                      Anything(),
                      "Boundaries on a symmetry plane (the axis of an axisymmetric body): zero "
                      "normal velocity, no shear traction.");
    prm.declare_entry("Traction boundaries", "", Anything(), "Boundaries with a prescribed traction.");
    prm.declare_entry("Contact boundaries",
                      "",
                      Anything(),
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
                      Anything(),
                      "Boundaries whose largest current distance from the last axis is reported "
                      "as mushroom_radius, with final_length (extent along the last axis); empty: "
                      "the contact boundaries. Name the face here when it is held on the wall as a "
                      "symmetry plane instead of touching it by contact.");
    prm.declare_entry("Wall point", "0, 0, 0", Anything(), "A point of the rigid wall plane (m).");
    prm.declare_entry("Wall normal",
                      "0, 1, 0",
                      Anything(),
                      "Normal of the rigid wall, pointing to the side where the body is.");
    prm.declare_entry("Minimum step fraction",
                      "1e-3",
                      Double(),
                      "Stop the run when the stable sub-step falls below this fraction of the "
                      "initial one (elements crushed so far that the run would not end); in [0, 1), "
                      "0: never.");
    prm.declare_entry("Energy error limit",
                      "0",
                      Double(),
                      "Stop the run when the relative energy balance error exceeds this at the end "
                      "of a step (an unstable or inconsistent run); 0: never.");
    prm.declare_entry("Verified component",
                      "x",
                      Selection("x|y|z"),
                      "Displacement component compared with Verification/Exact solution.");
    declare_material_parameters(prm);
    prm.leave_subsection();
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
    if (cfl_safety > 1)
      scene.fail("Mechanics/CFL safety factor", "must not exceed 1 (central differences go unstable)");
    penalty_factor      = scene.get_positive_double("Mechanics/Penalty factor");
    viscosity_quadratic = scene.get_nonnegative_double("Mechanics/Bulk viscosity quadratic");
    viscosity_linear    = scene.get_nonnegative_double("Mechanics/Bulk viscosity linear");
    temperature         = scene.get_positive_double("Mechanics/Temperature");
    plastic_work_to_heat = scene.get_nonnegative_double("Mechanics/Plastic work to heat");
    specific_heat        = scene.get_positive_double("Mechanics/Specific heat");
    use_mean_dilatation = scene.get_bool("Mechanics/Mean dilatation");
    energy_error_limit  = scene.get_nonnegative_double("Mechanics/Energy error limit");
    minimum_step_fraction = scene.get_nonnegative_double("Mechanics/Minimum step fraction");
    if (minimum_step_fraction >= 1)
      scene.fail("Mechanics/Minimum step fraction", "must be below 1");
    const std::string verified = scene.get("Mechanics/Verified component");
    verified_component = verified == "x" ? 0 : (verified == "y" ? 1 : 2);
    if (verified_component >= dim)
      scene.fail("Mechanics/Verified component", "a " + std::to_string(dim) + "d scene has no " + verified);

    for (unsigned int c = 0; c < dim; ++c)
      {
        const std::string n  = component_names[c];
        initial_displacement[c] = parse_function<dim>(scene, "Mechanics/Initial displacement " + n);
        initial_velocity[c]     = parse_function<dim>(scene, "Mechanics/Initial velocity " + n);
        prescribed_velocity[c]  = parse_function<dim>(scene, "Mechanics/Prescribed velocity " + n);
        traction[c]             = parse_function<dim>(scene, "Mechanics/Traction " + n);
      }
    for (const std::string &c : scene.get_list("Mechanics/Prescribed velocity components"))
      {
        const auto it = std::find(std::begin(component_names), std::end(component_names), c);
        const unsigned int index = it - std::begin(component_names);
        if (it == std::end(component_names))
          scene.fail("Mechanics/Prescribed velocity components", "'" + c + "' is not one of x, y, z");
        // A 2d scene ignores z, so the default "x, y, z" fits every dimension.
        if (index < dim)
          prescribed_component[index] = true;
      }

    velocity_ids = context.domain.boundary_ids(scene, "Mechanics/Velocity boundaries");
    symmetry_ids = context.domain.boundary_ids(scene, "Mechanics/Symmetry boundaries");
    traction_ids = context.domain.boundary_ids(scene, "Mechanics/Traction boundaries");
    contact_ids  = context.domain.boundary_ids(scene, "Mechanics/Contact boundaries");
    bilateral_wall = scene.get("Mechanics/Wall contact") == "bilateral";
    impact_face_ids = context.domain.boundary_ids(scene, "Mechanics/Impact face boundaries");
    if (impact_face_ids.empty())
      impact_face_ids = contact_ids;
    for (const auto id : velocity_ids)
      if (symmetry_ids.count(id) + traction_ids.count(id) > 0)
        scene.fail("Mechanics/Velocity boundaries",
                   "boundary " + std::to_string(id) + " also has a symmetry or traction condition");
    for (const auto id : symmetry_ids)
      if (traction_ids.count(id) > 0)
        scene.fail("Mechanics/Symmetry boundaries",
                   "boundary " + std::to_string(id) + " also has a traction condition");

    auto parse_vector = [&](const std::string &path) {
      std::vector<double> values;
      for (const std::string &item : scene.get_list(path))
        try
          {
            values.push_back(std::stod(item));
          }
        catch (const std::exception &)
          {
            scene.fail(path, "'" + item + "' is not a number");
          }
      if (values.size() < dim)
        scene.fail(path, "needs " + std::to_string(dim) + " comma-separated numbers");
      dealii::Tensor<1, dim> t;
      for (unsigned int d = 0; d < dim; ++d)
        t[d] = values[d];
      return t;
    };
    wall.point  = dealii::Point<dim>(parse_vector("Mechanics/Wall point"));
    wall.normal = parse_vector("Mechanics/Wall normal");
    if (wall.normal.norm() == 0)
      scene.fail("Mechanics/Wall normal", "must not be zero");
    wall.normal /= wall.normal.norm();

    material = create_material(scene, "Mechanics/Material");
  }

  template <int dim>
  std::string
  Mechanics<dim>::name() const
  {
    return "mechanics";
  }

  template <int dim>
  std::vector<std::string>
  Mechanics<dim>::provided_fields() const
  {
    return {"displacement"};
  }

  template <int dim>
  bool
  Mechanics<dim>::is_transient() const
  {
    return true;
  }

  template <int dim>
  dealii::types::global_dof_index
  Mechanics<dim>::n_unknowns() const
  {
    return dim * basis->n_dofs();
  }

  template <int dim>
  void
  Mechanics<dim>::setup()
  {
    dealii::TimerOutput::Scope scope(context.timer, "mechanics: setup");
    const Scene &              scene = context.scene;
    const MPI_Comm             comm  = context.domain.communicator();

    basis = create_basis(scene, context.domain);
    const std::string method = scene.get("Mechanics/Boundary method");
    if (method == "strong" && !basis->interpolates())
      scene.fail("Mechanics/Boundary method",
                 "strong imposition needs an interpolating basis; " + basis->method() + " needs penalty");
    strong_boundaries = method == "strong" || (method == "automatic" && basis->interpolates());

    owned_indices.clear();
    for (const auto i : basis->locally_owned_dofs())
      owned_indices.push_back(i);
    const unsigned int n_owned = owned_indices.size();
    for (unsigned int c = 0; c < dim; ++c)
      {
        u[c].assign(n_owned, 0.0);
        v[c].assign(n_owned, 0.0);
        f[c].assign(n_owned, 0.0);
        f_boundary[c].assign(n_owned, 0.0);
        displacement[c].reinit(basis->locally_owned_dofs(), basis->locally_relevant_dofs(), comm);
        owned_work_vector[c].reinit(basis->locally_owned_dofs(), comm);
        velocity_output[c].reinit(basis->locally_owned_dofs(), basis->locally_relevant_dofs(), comm);
        internal_force[c].reinit(basis->locally_owned_dofs(), comm);
        boundary_force[c].reinit(basis->locally_owned_dofs(), comm);
      }
    relevant_indices.clear();
    for (const auto i : basis->locally_relevant_dofs())
      relevant_indices.push_back(i);
    for (unsigned int c = 0; c < dim; ++c)
      relevant_u[c].assign(relevant_indices.size(), 0.0);
    cell_shapes.clear();
    cell_relevant.clear();
    face_shapes.clear();

    const unsigned int n_q = basis->cell_quadrature().size();
    point_state.reinit(context.domain.triangulation(), n_q, material->n_state_variables() + n_point_extras);

    // The P-wave modulus of the virgin material sets the penalty stiffness.
    {
      std::vector<double>  state(material->n_state_variables());
      dealii::Tensor<2, 3> identity;
      for (unsigned int i = 0; i < 3; ++i)
        identity[i][i] = 1;
      material->initialize_state(state.data());
      const MaterialResponse r = material->update(identity, 0.0, temperature, state.data());
      reference_modulus        = material->density() * r.wave_speed * r.wave_speed;
      if (!(reference_modulus > 0) || !std::isfinite(reference_modulus))
        scene.fail("Mechanics/Material/Model", "the material reports no positive wave speed at rest");
    }

    // Slots for the prescribed displacement at CRK boundary face points.
    const unsigned int n_faces = dealii::GeometryInfo<dim>::faces_per_cell;
    face_slot.assign(context.domain.triangulation().n_active_cells() * n_faces, -1);
    face_displacement.clear();
    if (!strong_boundaries)
      for (const auto &cell : context.domain.triangulation().active_cell_iterators())
        if (cell->is_locally_owned())
          for (unsigned int face = 0; face < n_faces; ++face)
            if (cell->face(face)->at_boundary() && velocity_ids.count(cell->face(face)->boundary_id()) > 0)
              {
                face_slot[cell->active_cell_index() * n_faces + face] = face_displacement.size();
                face_displacement.emplace_back();
              }

    assemble_lumped_mass();
    if (strong_boundaries)
      find_held_unknowns();

    context.log << "  mechanics: " << basis->description() << ", " << geometry_name(geometry)
                << ", material " << material->name()
                << (use_mean_dilatation ? ", mean dilatation" : "")
                << (strong_boundaries ? ", strong" : ", penalty") << " boundary conditions" << std::endl;
  }

  template <int dim>
  void
  Mechanics<dim>::connect(const std::vector<Physics<dim> *> &all)
  {
    for (Physics<dim> *p : all)
      if (auto *h = dynamic_cast<HeatConduction<dim> *>(p))
        heat = h;
    if (heat == nullptr)
      {
        context.log << "  mechanics: heat is not enabled: plastic work heats each point adiabatically"
                    << std::endl;
        return;
      }
    // Point values are exchanged at the cell quadrature points, which both
    // bases take from the same Discretization section.
    AssertThrow(heat->temperature_basis().cell_quadrature().size() == basis->cell_quadrature().size(),
                dealii::ExcMessage("heat and mechanics use different cell quadratures"));
    context.log << "  mechanics: plastic work goes to heat's field every macro step" << std::endl;
  }

  template <int dim>
  double
  Mechanics<dim>::heat_content() const
  {
    const Basis<dim> &heat_basis = heat->temperature_basis();
    ShapeData<dim>    data;
    std::vector<double> T;
    double            content = 0;
    for (const auto &cell : context.domain.triangulation().active_cell_iterators())
      if (cell->is_locally_owned())
        {
          heat_basis.reinit(cell, data);
          heat->temperature_at_points(data, T);
          for (unsigned int q = 0; q < data.n_points(); ++q)
            content += heat->density_value() * heat->specific_heat_value() * T[q] * data.JxW[q];
        }
    return dealii::Utilities::MPI::sum(content, context.domain.communicator());
  }

  template <int dim>
  void
  Mechanics<dim>::exchange_heat()
  {
    dealii::TimerOutput::Scope scope(context.timer, "mechanics: heat exchange");
    const unsigned int         n_sv = material->n_state_variables();
    const double               rho_c = heat->density_value() * heat->specific_heat_value();
    QuadraturePointState       increments;
    increments.reinit(context.domain.triangulation(), basis->cell_quadrature().size(), 1);
    double heat_now = 0, viscous_now = 0;
    for (const auto &cell : context.domain.triangulation().active_cell_iterators())
      if (cell->is_locally_owned())
        {
          const ShapeData<dim> &data = cell_shape(cell);
          for (unsigned int q = 0; q < data.n_points(); ++q)
            {
              double *     state   = point_state.at(cell, q);
              const double viscous = state[n_sv + viscous_energy_density] - state[n_sv + viscous_at_exchange];
              const double plastic = state[n_sv + dissipated_energy_density] -
                                     state[n_sv + dissipated_at_exchange] - viscous;
              const double q_v     = plastic_work_to_heat * plastic + viscous;
              state[n_sv + dissipated_at_exchange] = state[n_sv + dissipated_energy_density];
              state[n_sv + viscous_at_exchange]    = state[n_sv + viscous_energy_density];
              increments.at(cell, q)[0]             = q_v / rho_c;
              heat_now += q_v * data.JxW[q];
              viscous_now += viscous * data.JxW[q];
            }
        }
    plastic_heat += dealii::Utilities::MPI::sum(heat_now, context.domain.communicator());
    viscous_heat += dealii::Utilities::MPI::sum(viscous_now, context.domain.communicator());
    heat->add_temperature_increment(increments, 0);
    read_heat_temperature();
  }

  template <int dim>
  void
  Mechanics<dim>::read_heat_temperature()
  {
    // The material sees heat's temperature at its points from now on.
    const unsigned int  n_sv       = material->n_state_variables();
    const Basis<dim> &  heat_basis = heat->temperature_basis();
    ShapeData<dim>      data;
    std::vector<double> T;
    for (const auto &cell : context.domain.triangulation().active_cell_iterators())
      if (cell->is_locally_owned())
        {
          heat_basis.reinit(cell, data);
          heat->temperature_at_points(data, T);
          for (unsigned int q = 0; q < data.n_points(); ++q)
            point_state.at(cell, q)[n_sv + point_temperature] = T[q];
        }
  }

  template <int dim>
  double
  Mechanics<dim>::plastic_heat_given_to_heat() const
  {
    return plastic_heat;
  }

  template <int dim>
  double
  Mechanics<dim>::heat_content_gain() const
  {
    return heat != nullptr ? heat_content() - initial_heat_content : 0.0;
  }

  template <int dim>
  const ShapeData<dim> &
  Mechanics<dim>::cell_shape(const cell_iterator &cell) const
  {
    if (cell_shapes.size() != context.domain.triangulation().n_active_cells())
      cell_shapes.resize(context.domain.triangulation().n_active_cells());
    auto &shape = cell_shapes[cell->active_cell_index()];
    if (!shape)
      {
        shape = std::make_unique<ShapeData<dim>>();
        basis->reinit(cell, *shape);
        cell_relevant.resize(cell_shapes.size());
        auto &positions = cell_relevant[cell->active_cell_index()];
        for (const auto i : shape->dof_indices)
          positions.push_back(basis->locally_relevant_dofs().index_within_set(i));
      }
    return *shape;
  }

  template <int dim>
  const ShapeData<dim> &
  Mechanics<dim>::face_shape(const cell_iterator &cell, const unsigned int face) const
  {
    const unsigned int key = cell->active_cell_index() * dealii::GeometryInfo<dim>::faces_per_cell + face;
    auto               it  = face_shapes.find(key);
    if (it == face_shapes.end())
      {
        it = face_shapes.emplace(key, ShapeData<dim>()).first;
        basis->reinit_face(cell, face, it->second);
      }
    return it->second;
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
  Mechanics<dim>::assemble_lumped_mass()
  {
    // m_I = int rho0 N_I dV: the row sum of the consistent mass matrix, since
    // the N_J sum to one (FE and RK alike reproduce constants).
    const MPI_Comm                     comm = context.domain.communicator();
    dealii::PETScWrappers::MPI::Vector mass(basis->locally_owned_dofs(), comm);
    ShapeData<dim>                     data;
    std::vector<double>                local;
    for (const auto &cell : context.domain.triangulation().active_cell_iterators())
      if (cell->is_locally_owned())
        {
          basis->reinit(cell, data);
          local.assign(data.n_dofs(), 0.0);
          for (unsigned int q = 0; q < data.n_points(); ++q)
            {
              const double W = data.JxW[q];
              for (unsigned int i = 0; i < data.n_dofs(); ++i)
                local[i] += material->density() * data.values(i, q) * W;
            }
          mass.add(data.dof_indices, local);
        }
    mass.compress(dealii::VectorOperation::add);
    lumped_mass.resize(owned_indices.size());
    mass.extract_subvector_to(owned_indices, lumped_mass);

    // Row sums of a basis with negative values (high-order serendipity
    // elements, some RK layouts) can vanish or go negative; an explicit step
    // with such a mass has no meaning.
    unsigned int bad = 0;
    std::string  first;
    for (unsigned int k = 0; k < owned_indices.size(); ++k)
      if (!(lumped_mass[k] > 0))
        {
          if (bad++ == 0)
            first = "unknown " + std::to_string(owned_indices[k]) + " has lumped mass " +
                    std::to_string(lumped_mass[k]);
        }
    const auto messages = dealii::Utilities::MPI::all_gather(comm, first);
    if (dealii::Utilities::MPI::sum(bad, comm) > 0)
      for (const auto &m : messages)
        if (!m.empty())
          throw RunError("mechanics: the row-sum lumped mass is not positive (" + m +
                         "); the basis (" + basis->description() +
                         ") cannot be used with explicit time stepping");
  }

  template <int dim>
  void
  Mechanics<dim>::find_held_unknowns()
  {
    const MPI_Comm comm = context.domain.communicator();
    // A symmetry plane is held strongly only if it is a coordinate plane:
    // then the normal velocity is one nodal component.
    std::map<dealii::types::boundary_id, int> axis_of;
    {
      ShapeData<dim>     face_data;
      const unsigned int n_faces = dealii::GeometryInfo<dim>::faces_per_cell;
      for (const auto id : symmetry_ids)
        {
          int axis = -1;
          bool plane = true;
          for (const auto &cell : context.domain.triangulation().active_cell_iterators())
            if (cell->is_locally_owned())
              for (unsigned int face = 0; face < n_faces; ++face)
                if (cell->face(face)->at_boundary() && cell->face(face)->boundary_id() == id)
                  {
                    basis->reinit_face(cell, face, face_data);
                    for (const auto &n : face_data.normals)
                      {
                        int here = -1;
                        for (unsigned int d = 0; d < dim; ++d)
                          if (std::abs(std::abs(n[d]) - 1) < 1e-10)
                            here = d;
                        if (here < 0 || (axis >= 0 && here != axis))
                          plane = false;
                        axis = here;
                      }
                  }
          const int any_axis = dealii::Utilities::MPI::max(axis, comm);
          const bool all_plane = dealii::Utilities::MPI::min(static_cast<int>(plane), comm) == 1;
          if (!all_plane || (axis >= 0 && axis != any_axis))
            context.scene.fail("Mechanics/Symmetry boundaries",
                               "boundary " + std::to_string(id) +
                                 " is not a coordinate plane; strong symmetry conditions need one "
                                 "(use Boundary method = penalty)");
          axis_of[id] = any_axis;
        }
    }

    std::array<dealii::PETScWrappers::MPI::Vector, dim> node_position;
    for (unsigned int d = 0; d < dim; ++d)
      {
        node_position[d].reinit(basis->locally_owned_dofs(), comm);
        basis->interpolate(Coordinate<dim>(d), node_position[d]);
      }
    std::array<std::vector<double>, dim> X;
    for (unsigned int d = 0; d < dim; ++d)
      {
        X[d].resize(owned_indices.size());
        node_position[d].extract_subvector_to(owned_indices, X[d]);
      }

    held.clear();
    const dealii::Functions::ZeroFunction<dim> zero;
    for (unsigned int c = 0; c < dim; ++c)
      {
        std::set<dealii::types::boundary_id> prescribed_ids, symmetric_ids;
        if (prescribed_component[c])
          prescribed_ids = velocity_ids;
        for (const auto &[id, axis] : axis_of)
          if (axis == static_cast<int>(c))
            symmetric_ids.insert(id);
        dealii::AffineConstraints<double> on_prescribed, on_symmetric;
        basis->make_constraints(prescribed_ids, zero, on_prescribed);
        basis->make_constraints(symmetric_ids, zero, on_symmetric);
        for (unsigned int k = 0; k < owned_indices.size(); ++k)
          {
            const bool p = on_prescribed.is_constrained(owned_indices[k]);
            const bool s = on_symmetric.is_constrained(owned_indices[k]);
            if (p || s)
              {
                dealii::Point<dim> x;
                for (unsigned int d = 0; d < dim; ++d)
                  x[d] = X[d][k];
                // Where a velocity boundary meets a symmetry plane, the
                // prescribed velocity wins.
                held.push_back({k, c, p, x});
              }
          }
      }
  }

  template <int dim>
  void
  Mechanics<dim>::impose_held_velocities(const double t)
  {
    for (unsigned int c = 0; c < dim; ++c)
      prescribed_velocity[c]->set_time(t);
    for (const auto &h : held)
      v[h.component][h.k] = h.prescribed ? prescribed_velocity[h.component]->value(h.position) : 0.0;
  }

  template <int dim>
  void
  Mechanics<dim>::communicate_displacement()
  {
    for (unsigned int c = 0; c < dim; ++c)
      {
        owned_work_vector[c].set(owned_indices, u[c]);
        owned_work_vector[c].compress(dealii::VectorOperation::insert);
        displacement[c] = owned_work_vector[c];
        displacement[c].extract_subvector_to(relevant_indices, relevant_u[c]);
      }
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
        basis->interpolate(*initial_displacement[c], owned_work_vector[c]);
        owned_work_vector[c].extract_subvector_to(owned_indices, u[c]);
        basis->interpolate(*initial_velocity[c], owned_work_vector[c]);
        owned_work_vector[c].extract_subvector_to(owned_indices, v[c]);
      }
    impose_held_velocities(start_time);
    communicate_displacement();

    for (unsigned int p = 0; p < point_state.n_points(); ++p)
      {
        double *state = point_state.point(p);
        material->initialize_state(state);
        for (unsigned int e = 0; e < n_point_extras; ++e)
          state[material->n_state_variables() + e] = 0;
        state[material->n_state_variables() + point_temperature] = temperature;
        state[material->n_state_variables() + previous_cell_volume_ratio] = 1;
      }

    // The CRK penalty pulls boundary points towards the displacement the
    // prescribed velocity has carried them by, starting from the initial one.
    for_each_prescribed_face([&](std::vector<dealii::Tensor<1, dim>> &g, const ShapeData<dim> &face_data) {
      g.resize(face_data.n_points());
      for (unsigned int q = 0; q < face_data.n_points(); ++q)
        for (unsigned int c = 0; c < dim; ++c)
          g[q][c] = initial_displacement[c]->value(face_data.points[q]);
    });

    if (heat != nullptr)
      {
        // heat initialized before or after mechanics: read its initial field here.
        heat->initialize(start_time);
        initial_heat_content = heat_content();
        plastic_heat         = 0;
        viscous_heat         = 0;
        ShapeData<dim>      data;
        std::vector<double> T;
        for (const auto &cell : context.domain.triangulation().active_cell_iterators())
          if (cell->is_locally_owned())
            {
              heat->temperature_basis().reinit(cell, data);
              heat->temperature_at_points(data, T);
              for (unsigned int q = 0; q < data.n_points(); ++q)
                point_state.at(cell, q)[material->n_state_variables() + point_temperature] = T[q];
            }
      }
    energy              = EnergyAccount();
    initial_stable_step = 0;
    compute_forces(start_time, 0.0);
    initial_stable_step = stable_step;
    energy.kinetic       = kinetic_energy();
    energy.initial_total = energy.kinetic + energy.stored;
    smallest_step        = stable_step;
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
  Mechanics<dim>::add_bulk_viscosity(const typename dealii::Triangulation<dim>::active_cell_iterator &cell,
                                     const std::vector<dealii::Tensor<2, 3>> &                       F,
                                     const std::vector<double> &                                     W,
                                     const double                                                    length,
                                     const double                                                    wave_speed,
                                     const double                                                    dt,
                                     std::vector<dealii::Tensor<2, 3>> &                             P,
                                     double &                                                        dissipated,
                                     double &                                                        step,
                                     dealii::Point<dim> &                                            step_place)
  {
    // One viscous pressure for the whole cell, from the rate of its mean
    // volume ratio: sum_q W_q q dJ_q is then q d(sum_q W_q J_q), so the work
    // the viscous stress does is, to first order in the step, the
    // dissipation booked below.
    const unsigned int n_sv = material->n_state_variables();
    const unsigned int nq   = F.size();
    double             volume = 0, J_mean = 0;
    for (unsigned int q = 0; q < nq; ++q)
      {
        J_mean += W[q] * dealii::determinant(F[q]);
        volume += W[q];
      }
    J_mean /= volume;
    double *const first     = point_state.at(cell, 0);
    const double  J_before  = first[n_sv + previous_cell_volume_ratio];
    const double  rate      = dt > 0 ? std::log(J_mean / J_before) / dt : 0.0;
    for (unsigned int q = 0; q < nq; ++q)
      point_state.at(cell, q)[n_sv + previous_cell_volume_ratio] = J_mean;
    if (!(rate < 0) || (viscosity_quadratic == 0 && viscosity_linear == 0))
      return;

    const double rho = material->density() / J_mean;
    const double Q   = viscosity_quadratic * viscosity_quadratic * length * -rate + viscosity_linear * wave_speed;
    const double q_v = rho * length * Q * -rate; // rho l (C2^2 l e^2 - C1 c e)
    for (unsigned int q = 0; q < nq; ++q)
      {
        // sigma_v = -q I, so P_v = J sigma_v F^-T = -q J F^-T.
        const double J = dealii::determinant(F[q]);
        P[q] -= q_v * J * dealii::transpose(dealii::invert(F[q]));
        double *state      = point_state.at(cell, q);
        const double work  = -q_v * J * rate * dt; // >= 0 per reference volume
        state[n_sv + viscous_energy_density] += work;
        state[n_sv + dissipated_energy_density] += work;
        dissipated += W[q] * work;
        if (heat == nullptr)
          state[n_sv + point_temperature] += work / (material->density() * specific_heat);
      }
    // The viscosity shortens the stable step: dt <= l / (Q + sqrt(Q^2 + c^2)).
    const double step_here = length / (Q + std::sqrt(Q * Q + wave_speed * wave_speed));
    if (step_here < step)
      {
        step       = step_here;
        step_place = cell->center();
      }
  }

  template <int dim>
  void
  Mechanics<dim>::compute_forces(const double t, const double dt)
  {
    dealii::TimerOutput::Scope scope(context.timer, "mechanics: forces");
    const MPI_Comm             comm    = context.domain.communicator();
    const unsigned int         n_faces = dealii::GeometryInfo<dim>::faces_per_cell;
    const unsigned int         n_sv    = material->n_state_variables();
    const unsigned int         m       = geometry == MechanicsGeometry::plane_strain ? 2 : 3;
    const bool                 axisymmetric = geometry == MechanicsGeometry::axisymmetric;

    auto &internal = internal_force;
    auto &boundary = boundary_force;
    for (unsigned int c = 0; c < dim; ++c)
      {
        internal[c] = 0;
        boundary[c] = 0;
      }
    for (unsigned int c = 0; c < dim; ++c)
      traction[c]->set_time(t);

    std::array<std::vector<double>, dim> u_local, f_local, b_local;
    std::vector<dealii::Tensor<2, 3>>    F, F_material, P;
    std::vector<double>                  W;
    double       stored = 0, dissipated = 0, plastic = 0, step = std::numeric_limits<double>::max();
    double       penetration = 0;
    std::string  failure;
    dealii::Point<dim> step_place;
    const double penalty_stiffness_per_length = penalty_factor * reference_modulus;

    for (const auto &cell : context.domain.triangulation().active_cell_iterators())
      if (!cell->is_locally_owned() || !failure.empty())
        continue;
      else
        {
          const ShapeData<dim> &data = cell_shape(cell);
          const unsigned int    n    = data.n_dofs();
          const unsigned int    nq   = data.n_points();
          for (unsigned int c = 0; c < dim; ++c)
            {
              u_local[c].resize(n);
              const auto &positions = cell_relevant[cell->active_cell_index()];
              for (unsigned int i = 0; i < n; ++i)
                u_local[c][i] = relevant_u[c][positions[i]];
              f_local[c].assign(n, 0.0);
              b_local[c].assign(n, 0.0);
            }

          // Kinematics at the points; a fold (J <= 0) or a NaN ends the run.
          F.resize(nq);
          W.resize(nq);
          for (unsigned int q = 0; q < nq; ++q)
            {
              dealii::Tensor<2, dim> grad_u;
              double                 u_r = 0;
              for (unsigned int i = 0; i < n; ++i)
                {
                  for (unsigned int c = 0; c < dim; ++c)
                    grad_u[c] += u_local[c][i] * data.gradients(i, q);
                  u_r += u_local[0][i] * data.values(i, q);
                }
              const double R = data.points[q][0];
              F[q]           = embedded_deformation_gradient<dim>(geometry, grad_u, u_r, R);
              W[q]           = data.JxW[q];
              const double J = dealii::determinant(F[q]);
              if (!(J > 0) || !std::isfinite(J))
                failure = "det F = " + std::to_string(J) + " at the point " + point_to_string(data.points[q]) +
                          " (reference position)";
            }
          if (!failure.empty())
            continue;
          F_material = use_mean_dilatation ? MeanDilatation::modified_gradients(F, W, m) : F;

          P.resize(nq);
          const double h_cell = cell->minimum_vertex_distance();
          // The cell's current length and fastest wave, for the bulk viscosity.
          double cell_stretch = std::numeric_limits<double>::max(), cell_wave_speed = 0;
          for (unsigned int q = 0; q < nq; ++q)
            {
              double *         state = point_state.at(cell, q);
              MaterialResponse response;
              try
                {
                  response = material->update(F_material[q], dt, state[n_sv + point_temperature], state);
                }
              catch (const std::exception &e)
                {
                  failure = std::string(e.what()) + " at the point " + point_to_string(data.points[q]);
                  break;
                }
              P[q] = response.first_piola_kirchhoff;
              if (!std::isfinite(P[q].norm()) || !(response.wave_speed > 0) ||
                  !std::isfinite(response.wave_speed))
                {
                  failure = "the stress or wave speed is not finite at the point " +
                            point_to_string(data.points[q]);
                  break;
                }
              state[n_sv + stored_energy_density] = response.stored_energy;
              state[n_sv + dissipated_energy_density] += response.dissipated_energy;
              if (heat == nullptr)
                state[n_sv + point_temperature] +=
                  plastic_work_to_heat * response.dissipated_energy / (material->density() * specific_heat);
              state[n_sv + plastic_strain] = response.equivalent_plastic_strain;
              stored += W[q] * response.stored_energy;
              dissipated += W[q] * state[n_sv + dissipated_energy_density];
              plastic = std::max(plastic, response.equivalent_plastic_strain);

              // The current length of the cell in its most compressed
              // in-plane direction: h0 times the smallest principal stretch.
              const double stretch   = smallest_principal_stretch<dim>(F[q]);
              const double step_here = h_cell * stretch / response.wave_speed;
              if (step_here < step)
                {
                  step       = step_here;
                  step_place = data.points[q];
                }
              cell_stretch    = std::min(cell_stretch, stretch);
              cell_wave_speed = std::max(cell_wave_speed, response.wave_speed);
            }
          if (!failure.empty())
            continue;
          if (use_mean_dilatation)
            MeanDilatation::effective_stresses(F, F_material, W, m, P);
          add_bulk_viscosity(cell, F, W, h_cell * cell_stretch, cell_wave_speed, dt, P, dissipated, step,
                             step_place);

          // Internal force f_int,cI = int P_eff : Grad w_cI (with the hoop
          // term P_33 N_I / R of an axisymmetric radial test function).
          for (unsigned int q = 0; q < nq; ++q)
            for (unsigned int i = 0; i < n; ++i)
              {
                const auto &g = data.test_gradient(i, q);
                for (unsigned int c = 0; c < dim; ++c)
                  {
                    double s = 0;
                    for (unsigned int b = 0; b < dim; ++b)
                      s += P[q][c][b] * g[b];
                    if (axisymmetric && c == 0)
                      s += P[q][2][2] * data.values(i, q) / data.points[q][0];
                    f_local[c][i] -= s * W[q];
                  }
              }

          // Boundary forces.
          for (unsigned int face = 0; face < n_faces; ++face)
            {
              if (!cell->face(face)->at_boundary())
                continue;
              const auto id       = cell->face(face)->boundary_id();
              const bool tracted  = traction_ids.count(id) > 0;
              const bool contact  = contact_ids.count(id) > 0;
              const bool penalized = !strong_boundaries && (velocity_ids.count(id) + symmetry_ids.count(id) > 0);
              if (!tracted && !contact && !penalized)
                continue;
              const ShapeData<dim> &    face_data = face_shape(cell, face);
              std::vector<unsigned int> local(face_data.n_dofs());
              for (unsigned int a = 0; a < face_data.n_dofs(); ++a)
                local[a] = std::find(data.dof_indices.begin(), data.dof_indices.end(), face_data.dof_indices[a]) -
                           data.dof_indices.begin();

              const double kappa = penalty_stiffness_per_length / h_cell;
              // The first Piola traction P N of a penalized boundary comes
              // from the cell's mean effective stress: exact for homogeneous
              // states, which is what makes the CRK patch test pass.
              dealii::Tensor<2, 3> P_mean;
              if (penalized)
                {
                  double volume = 0;
                  for (unsigned int q = 0; q < nq; ++q)
                    {
                      P_mean += W[q] * P[q];
                      volume += W[q];
                    }
                  P_mean /= volume;
                }
              const int slot = face_slot[cell->active_cell_index() * n_faces + face];
              for (unsigned int q = 0; q < face_data.n_points(); ++q)
                {
                  const dealii::Point<dim> &X  = face_data.points[q];
                  const double              ds = face_data.JxW[q];
                  // On the axis 2 pi R vanishes; a penalty there would hold
                  // nothing, so the penalty (only: the tractions keep the true
                  // measure, or the patch test fails) is weighted by a quarter
                  // cell instead.
                  const double ds_penalty = axisymmetric && X[0] < 0.25 * h_cell ?
                                              face_data.mesh_JxW[q] * 2 * M_PI * 0.25 * h_cell :
                                              ds;
                  dealii::Tensor<1, dim> u_q;
                  for (unsigned int a = 0; a < face_data.n_dofs(); ++a)
                    for (unsigned int c = 0; c < dim; ++c)
                      u_q[c] += face_data.values(a, q) * u_local[c][local[a]];

                  // t acts with the measure ds, t_penalty with ds_penalty.
                  dealii::Tensor<1, dim> t, t_penalty;
                  if (tracted)
                    for (unsigned int c = 0; c < dim; ++c)
                      t[c] += traction[c]->value(X);
                  if (contact)
                    {
                      const double gap = wall.gap(X + u_q);
                      if (gap < 0 || bilateral_wall)
                        t -= kappa * gap * wall.normal;
                      penetration = std::max(penetration, -gap);
                    }
                  if (penalized)
                    {
                      const auto &           N = face_data.normals[q];
                      dealii::Tensor<1, dim> PN;
                      for (unsigned int c = 0; c < dim; ++c)
                        for (unsigned int b = 0; b < dim; ++b)
                          PN[c] += P_mean[c][b] * N[b];
                      if (velocity_ids.count(id) > 0)
                        {
                          for (unsigned int c = 0; c < dim; ++c)
                            if (prescribed_component[c])
                              {
                                t[c] += PN[c];
                                t_penalty[c] -= kappa * (u_q[c] - face_displacement[slot][q][c]);
                              }
                        }
                      else
                        {
                          t += (PN * N) * N;
                          t_penalty -= kappa * (u_q * N) * N;
                        }
                    }
                  for (unsigned int a = 0; a < face_data.n_dofs(); ++a)
                    for (unsigned int c = 0; c < dim; ++c)
                      b_local[c][local[a]] += (t[c] * ds + t_penalty[c] * ds_penalty) * face_data.values(a, q);
                }
            }

          for (unsigned int c = 0; c < dim; ++c)
            {
              internal[c].add(data.dof_indices, f_local[c]);
              boundary[c].add(data.dof_indices, b_local[c]);
            }
        }

    // Every rank must learn of a failure on any rank before the next
    // collective call.
    const auto failures = dealii::Utilities::MPI::all_gather(comm, failure);
    for (const auto &message : failures)
      if (!message.empty())
        {
          std::ostringstream s;
          s << "mechanics: " << message << " at t = " << t << " s; the last good output (fields or time series) is at t = "
            << last_output_time << " s";
          throw RunError(s.str());
        }

    for (unsigned int c = 0; c < dim; ++c)
      {
        internal[c].compress(dealii::VectorOperation::add);
        boundary[c].compress(dealii::VectorOperation::add);
        internal[c].extract_subvector_to(owned_indices, f[c]);
        boundary[c].extract_subvector_to(owned_indices, f_boundary[c]);
        for (unsigned int k = 0; k < owned_indices.size(); ++k)
          f[c][k] += f_boundary[c][k];
      }

    energy.stored           = dealii::Utilities::MPI::sum(stored, comm);
    // (dissipated includes the viscous work: add_bulk_viscosity adds it to
    // each point's dissipated energy density before the sum above.)
    energy.dissipated       = dealii::Utilities::MPI::sum(dissipated, comm);
    max_plastic_strain      = std::max(max_plastic_strain, dealii::Utilities::MPI::max(plastic, comm));
    max_contact_penetration = std::max(max_contact_penetration, dealii::Utilities::MPI::max(penetration, comm));
    // Penalties stiffen the boundary nodes: a node of mass rho h^d / 2 on a
    // spring beta rho c^2 h^(d-2) has omega^2 = 2 beta c^2 / h^2, which adds
    // to the bulk's (2 c / h)^2 (Gershgorin), so the step shrinks by
    // sqrt(1 + beta / 2).
    const bool penalties = !contact_ids.empty() || (!strong_boundaries && !(velocity_ids.empty() && symmetry_ids.empty()));
    const double smallest = dealii::Utilities::MPI::min(step, comm);
    stable_step = cfl_safety * smallest / (penalties ? std::sqrt(1 + penalty_factor / 2) : 1.0);
    if (minimum_step_fraction > 0 && initial_stable_step > 0 && stable_step < minimum_step_fraction * initial_stable_step)
      {
        // Name the place on the rank that has it.
        const auto places = dealii::Utilities::MPI::all_gather(
          comm, step == smallest ? point_to_string(step_place) : std::string());
        std::string place;
        for (const auto &p : places)
          if (!p.empty() && place.empty())
            place = p;
        std::ostringstream s;
        s << "mechanics: the stable sub-step " << stable_step << " s fell below Mechanics/Minimum step fraction = "
          << minimum_step_fraction << " of the initial " << initial_stable_step
          << " s (the material near the reference point " << place << " is crushed) at t = " << t
          << " s; the last good output (fields or time series) is at t = " << last_output_time << " s";
        throw RunError(s.str());
      }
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
      {
        for (unsigned int k = 0; k < n_owned; ++k)
          v[c][k] += 0.5 * dt * f[c][k] / lumped_mass[k];
      }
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
        work += 0.5 * m * (v[c][k] * v[c][k] - v_start[h] * v_start[h]) -
                0.5 * du[c][k] * (f_start[h] + f[c][k]);
      }
    energy.external_work += dealii::Utilities::MPI::sum(work, comm);
    time_now += dt;
    ++n_substeps;
    smallest_step = std::min(smallest_step, dt);
  }

  template <int dim>
  void
  Mechanics<dim>::advance(const double time, const double time_step)
  {
    dealii::TimerOutput::Scope scope(context.timer, "mechanics: time stepping");
    // Conduction and reaction (heat and chemistry advance after mechanics)
    // changed the field since the last exchange: the material sees it now.
    if (heat != nullptr)
      read_heat_temperature();
    time_now         = time;
    const double end = time + time_step;
    // Equal sub-steps that land on the end of the macro step, re-chosen after
    // every sub-step as the stable step changes with the deformation.
    while (end - time_now > 1e-12 * time_step)
      {
        const double       remaining = end - time_now;
        const unsigned int n         = static_cast<unsigned int>(std::ceil(remaining / stable_step - 1e-9));
        substep(remaining / std::max(n, 1u));
      }
    time_now       = end;
    energy.kinetic = kinetic_energy();
    if (heat != nullptr)
      exchange_heat();
    const double error = energy.relative_balance_error();
    max_energy_error   = std::max(max_energy_error, error);
    if (energy_error_limit > 0 && error > energy_error_limit)
      {
        std::ostringstream s;
        s << "mechanics: the energy balance error " << error << " exceeds Mechanics/Energy error limit = "
          << energy_error_limit << " at t = " << end << " s; the last good output (fields or time series) is at t = "
          << last_output_time << " s";
        throw RunError(s.str());
      }
  }

  template <int dim>
  void
  Mechanics<dim>::add_output(dealii::DataOut<dim> &data_out) const
  {
    last_output_time = time_now;
    for (unsigned int c = 0; c < dim; ++c)
      {
        basis->add_to_output(data_out, displacement[c], std::string("displacement_") + component_names[c]);
        owned_work_vector[c].set(owned_indices, v[c]);
        owned_work_vector[c].compress(dealii::VectorOperation::insert);
        velocity_output[c] = owned_work_vector[c];
        basis->add_to_output(data_out, velocity_output[c], std::string("velocity_") + component_names[c]);
      }
    // The largest equivalent plastic strain of each cell's points, as cell data.
    const unsigned int n_sv = material->n_state_variables();
    cell_plastic_strain.reinit(context.domain.triangulation().n_active_cells());
    for (const auto &cell : context.domain.triangulation().active_cell_iterators())
      if (cell->is_locally_owned())
        for (unsigned int q = 0; q < basis->cell_quadrature().size(); ++q)
          cell_plastic_strain[cell->active_cell_index()] =
            std::max<float>(cell_plastic_strain[cell->active_cell_index()],
                            point_state.at(cell, q)[n_sv + plastic_strain]);
    data_out.add_data_vector(cell_plastic_strain, "plastic_strain", dealii::DataOut<dim>::type_cell_data);
  }

  template <int dim>
  void
  Mechanics<dim>::write_particle_output(const std::string &directory, const unsigned int index) const
  {
    // The particle cloud with each displacement component (CRK only), one
    // folder a component, since the basis writes one field a file.
    if (basis->interpolates())
      return;
    const MPI_Comm comm = context.domain.communicator();
    for (unsigned int c = 0; c < dim; ++c)
      {
        const std::string name   = std::string("displacement_") + component_names[c];
        const std::string folder = directory + "/particles_" + name;
        if (dealii::Utilities::MPI::this_mpi_process(comm) == 0)
          std::filesystem::create_directories(folder);
        MPI_Barrier(comm);
        basis->write_particles(folder, index, displacement[c], name);
      }
  }

  template <int dim>
  void
  Mechanics<dim>::deformed_extent(double &length, double &impact_radius) const
  {
    const MPI_Comm          comm = context.domain.communicator();
    const dealii::QTrapezoid<dim> vertices;
    ShapeData<dim>          data;
    const unsigned int      n_faces = dealii::GeometryInfo<dim>::faces_per_cell;
    const unsigned int      axis    = dim - 1;
    double                  top = -std::numeric_limits<double>::max(), bottom = -top, radius = 0;
    for (const auto &cell : context.domain.triangulation().active_cell_iterators())
      if (cell->is_locally_owned())
        {
          basis->reinit(cell, vertices, data);
          std::vector<dealii::Point<dim>> on_impact_face;
          for (unsigned int face = 0; face < n_faces; ++face)
            if (cell->face(face)->at_boundary() && impact_face_ids.count(cell->face(face)->boundary_id()) > 0)
              for (unsigned int v = 0; v < dealii::GeometryInfo<dim>::vertices_per_face; ++v)
                on_impact_face.push_back(cell->face(face)->vertex(v));
          for (unsigned int q = 0; q < data.n_points(); ++q)
            {
              dealii::Point<dim> x = data.points[q];
              for (unsigned int i = 0; i < data.n_dofs(); ++i)
                for (unsigned int c = 0; c < dim; ++c)
                  x[c] += data.values(i, q) * displacement[c](data.dof_indices[i]);
              top    = std::max(top, x[axis]);
              bottom = std::min(bottom, x[axis]);
              const bool impact_face_vertex =
                std::any_of(on_impact_face.begin(), on_impact_face.end(), [&](const dealii::Point<dim> &p) {
                  return p.distance(data.points[q]) < 1e-10 * cell->diameter();
                });
              if (impact_face_vertex)
                {
                  double r = 0;
                  for (unsigned int d = 0; d + 1 < dim; ++d)
                    r += x[d] * x[d];
                  radius = std::max(radius, std::sqrt(r));
                }
            }
        }
    length        = dealii::Utilities::MPI::max(top, comm) - dealii::Utilities::MPI::min(bottom, comm);
    impact_radius = dealii::Utilities::MPI::max(radius, comm);
  }

  template <int dim>
  std::vector<std::pair<std::string, double>>
  Mechanics<dim>::monitored_values(const std::vector<dealii::Point<dim>> &points) const
  {
    const MPI_Comm     comm    = context.domain.communicator();
    const unsigned int rank    = dealii::Utilities::MPI::this_mpi_process(comm);
    const unsigned int n_ranks = dealii::Utilities::MPI::n_mpi_processes(comm);
    std::vector<std::pair<std::string, double>> values;
    ShapeData<dim>                              data;
    last_output_time = time_now;
    // Plastic models also report the equivalent plastic strain at each point:
    // that of the nearest quadrature point of the cell around it. The peak
    // over the body may sit where the solution is not smooth; a fixed
    // material point can be followed under refinement.
    const unsigned int n_sv    = material->n_state_variables();
    const bool         plastic = n_sv > 0;
    for (unsigned int p = 0; p < points.size(); ++p)
      {
        dealii::Tensor<1, dim> value;
        double                 eps_p = 0;
        bool                   found = false;
        try
          {
            const auto cell_and_point =
              dealii::GridTools::find_active_cell_around_point(dealii::StaticMappingQ1<dim>::mapping,
                                                               context.domain.triangulation(),
                                                               points[p]);
            if (cell_and_point.first.state() == dealii::IteratorState::valid &&
                cell_and_point.first->is_locally_owned())
              {
                basis->reinit(cell_and_point.first,
                              dealii::Quadrature<dim>(std::vector<dealii::Point<dim>>{cell_and_point.second},
                                                      std::vector<double>{1.0}),
                              data);
                for (unsigned int i = 0; i < data.n_dofs(); ++i)
                  for (unsigned int c = 0; c < dim; ++c)
                    value[c] += displacement[c](data.dof_indices[i]) * data.values(i, 0);
                if (plastic)
                  {
                    const ShapeData<dim> &cell_data = cell_shape(cell_and_point.first);
                    unsigned int          nearest   = 0;
                    for (unsigned int q = 1; q < cell_data.n_points(); ++q)
                      if (cell_data.points[q].distance(points[p]) < cell_data.points[nearest].distance(points[p]))
                        nearest = q;
                    eps_p = point_state.at(cell_and_point.first, nearest)[n_sv + plastic_strain];
                  }
                found = true;
              }
          }
        catch (const std::exception &)
          {}
        const unsigned int owner = dealii::Utilities::MPI::min(found ? rank : n_ranks, comm);
        if (owner == n_ranks)
          context.scene.fail("Output/Monitor points", "point " + std::to_string(p + 1) + " lies outside the domain");
        for (unsigned int c = 0; c < dim; ++c)
          values.emplace_back(std::string("u_") + component_names[c] + "(p" + std::to_string(p + 1) + ")",
                              dealii::Utilities::MPI::sum(rank == owner ? value[c] : 0.0, comm));
        if (plastic)
          values.emplace_back("eps_p(p" + std::to_string(p + 1) + ")",
                              dealii::Utilities::MPI::sum(rank == owner ? eps_p : 0.0, comm));
      }
    values.emplace_back("kinetic_energy", energy.kinetic);
    values.emplace_back("stored_energy", energy.stored);
    values.emplace_back("dissipated_energy", energy.dissipated);
    values.emplace_back("external_work", energy.external_work);
    values.emplace_back("energy_balance_error", energy.relative_balance_error());
    values.emplace_back("max_plastic_strain", max_plastic_strain);
    return values;
  }

  template <int dim>
  ErrorNorms
  Mechanics<dim>::compute_errors(const dealii::Function<dim> &exact, const double) const
  {
    return compute_error_norms(*basis, context.domain, displacement[verified_component], exact);
  }

  template <int dim>
  void
  Mechanics<dim>::write_results(JsonValue &results) const
  {
    results["mechanics_unknowns"]      = static_cast<unsigned long>(n_unknowns());
    results["mechanics_substeps"]      = n_substeps;
    results["mechanics_smallest_substep"] = smallest_step;
    results["max_energy_balance_error"]   = max_energy_error;
    // Temperature of the points (K): adiabatic update, or heat's field.
    {
      const unsigned int n_sv    = material->n_state_variables();
      double             T_max   = -std::numeric_limits<double>::max();
      for (unsigned int p = 0; p < point_state.n_points(); ++p)
        T_max = std::max(T_max, point_state.point(p)[n_sv + point_temperature]);
      results["max_point_temperature"] = dealii::Utilities::MPI::max(T_max, context.domain.communicator());
    }
    {
      // The part of the dissipated energy that the bulk viscosity did.
      const unsigned int n_sv    = material->n_state_variables();
      double             viscous = 0;
      for (const auto &cell : context.domain.triangulation().active_cell_iterators())
        if (cell->is_locally_owned())
          {
            const ShapeData<dim> &data = cell_shape(cell);
            for (unsigned int q = 0; q < data.n_points(); ++q)
              viscous += data.JxW[q] * point_state.at(cell, q)[n_sv + viscous_energy_density];
          }
      results["viscous_dissipation"] = dealii::Utilities::MPI::sum(viscous, context.domain.communicator());
    }
    if (heat != nullptr)
      {
        // What heat's field gained against what it was given: the projection
        // of point increments must conserve energy (insulated bodies).
        // plastic_heat is all of it: the plastic share and the viscous work.
        results["plastic_heat"]               = plastic_heat;
        results["viscous_heat"]               = viscous_heat;
        results["heat_content_gain"]          = heat_content_gain();
      }
    if (!impact_face_ids.empty())
      {
        double length, radius;
        deformed_extent(length, radius);
        results["final_length"]    = length;
        results["mushroom_radius"] = radius;
      }
    if (!contact_ids.empty())
      results["max_contact_penetration"] = max_contact_penetration;
  }

  template class Mechanics<2>;
  template class Mechanics<3>;

  EMBER_REGISTER_PHYSICS(Mechanics,
                         "mechanics",
                         "Explicit total-Lagrangian dynamics of solids (central differences, lumped mass, "
                         "CFL sub-steps) with velocity, symmetry, traction and rigid-wall contact "
                         "boundaries; plane strain, axisymmetric or 3d.")
} // namespace ember
