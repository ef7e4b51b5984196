#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/sparsity_tools.h>

#include <ember/base/function_expression.h>
#include <ember/base/input_error.h>
#include <ember/base/patterns.h>
#include <ember/base/scene.h>
#include <ember/discretization/discretization.h>
#include <ember/discretization/linear_solver.h>
#include <ember/discretization/local_field.h>
#include <ember/fields/field_store.h>
#include <ember/fields/point_heat_source.h>
#include <ember/fields/thermal_field.h>
#include <ember/geometry/domain.h>
#include <ember/io/probes.h>
#include <ember/materials/material_description.h>
#include <ember/physics/heat/heat_conduction.h>
#include <ember/physics/registry.h>
#include <ember/io/state_archive.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace ember
{
  template <int dim>
  void
  HeatConduction<dim>::declare_parameters(dealii::ParameterHandler &prm)
  {
    using dealii::Patterns::Anything;
    using dealii::Patterns::Double;
    using dealii::Patterns::Selection;

    prm.enter_subsection("Heat");
    prm.declare_entry("Time integration",
                      "steady",
                      Selection("steady|backward euler|crank nicolson"),
                      "steady: solve -div(k grad T) = q once; backward euler (first order, "
                      "L-stable) or crank nicolson (second order) over the Time section's clock. "
                      "rho, c and k are the Material section's.");
    prm.declare_entry("Source", "0", Anything(), "Volumetric heat source q(x, t) (W/m^3).");
    prm.declare_entry("Initial temperature", "0", Anything(), "Temperature T(x, 0) of a transient run (K).");
    prm.declare_entry("Fixed temperature boundaries",
                      "",
                      Patterns::boundaries(),
                      "Boundaries (names, ids or all) where T is prescribed.");
    prm.declare_entry("Fixed temperature", "0", Anything(), "Prescribed boundary temperature T_D(x, t) (K).");
    prm.declare_entry("Heat flux boundaries",
                      "",
                      Patterns::boundaries(),
                      "Boundaries where the heat flux is prescribed.");
    prm.declare_entry("Heat flux",
                      "0",
                      Anything(),
                      "Heat flux into the body g(x, t) = k grad T . n (W/m^2), n the outward normal.");
    prm.declare_entry("Convective boundaries",
                      "",
                      Patterns::boundaries(),
                      "Boundaries that exchange heat with the surroundings, k grad T . n = h (T_inf - T).");
    prm.declare_entry("Heat transfer coefficient", "0", Double(0), "h (W/(m^2 K)) of the convective boundaries.");
    prm.declare_entry("Ambient temperature", "0", Anything(), "T_inf(x, t) of the convective boundaries (K).");
    prm.declare_entry("Dirichlet method",
                      "automatic",
                      Selection("automatic|strong|nitsche"),
                      "How fixed temperatures are imposed: automatic (strongly for FE, by Nitsche "
                      "for bases that do not interpolate), or force strong or nitsche.");
    prm.declare_entry("Nitsche penalty",
                      "100",
                      Patterns::Positive(),
                      "beta in the Nitsche penalty beta k / h; must be large enough for coercivity "
                      "(tens to hundreds).");
    LinearSolver::declare_parameters(prm);
    prm.leave_subsection();
  }

  template <int dim>
  std::vector<std::string>
  HeatConduction<dim>::provided_fields()
  {
    return {fields::temperature, fields::heat_operator};
  }

  template <int dim>
  std::vector<FieldRequirement>
  HeatConduction<dim>::required_fields(const std::set<std::string> &)
  {
    return {};
  }

  template <int dim>
  HeatConduction<dim>::HeatConduction(const SimulationContext<dim> &context)
    : context(context)
  {
    const Scene &scene = context.scene;
    conductivity       = context.material.conductivity("heat conduction");
    time_integration   = scene.get("Heat/Time integration");
    // A steady field takes no heat and has no mass term: rho c is not needed.
    rho_c = time_integration == "steady" ? 0.0 : context.material.volumetric_heat_capacity("transient heat conduction (rho c)");
    theta              = time_integration == "crank nicolson" ? 0.5 : 1.0;

    source                    = parse_function<dim>(scene, "Heat/Source");
    has_source                = trim(scene.get("Heat/Source")) != "0";
    initial_temperature       = parse_function<dim>(scene, "Heat/Initial temperature");
    fixed_temperature         = parse_function<dim>(scene, "Heat/Fixed temperature");
    heat_flux                 = parse_function<dim>(scene, "Heat/Heat flux");
    ambient_temperature       = parse_function<dim>(scene, "Heat/Ambient temperature");
    heat_transfer_coefficient = scene.get_nonnegative_double("Heat/Heat transfer coefficient");
    nitsche_penalty           = scene.get_positive_double("Heat/Nitsche penalty");

    fixed_ids      = context.domain.boundary_ids(scene, "Heat/Fixed temperature boundaries");
    flux_ids       = context.domain.boundary_ids(scene, "Heat/Heat flux boundaries");
    convective_ids = context.domain.boundary_ids(scene, "Heat/Convective boundaries");
    for (const auto id : fixed_ids)
      if (flux_ids.count(id) + convective_ids.count(id) > 0)
        scene.fail("Heat/Fixed temperature boundaries",
                   "boundary " + std::to_string(id) + " also has a flux or convective condition");

    linear_solver = std::make_unique<LinearSolver>(scene, "Heat", context.domain.communicator(),
                                                   LinearSolver::stencil_of(scene));
  }

  template <int dim>
  HeatConduction<dim>::~HeatConduction() = default;

  template <int dim>
  std::string
  HeatConduction<dim>::name() const
  {
    return "heat";
  }

  template <int dim>
  bool
  HeatConduction<dim>::is_transient() const
  {
    return time_integration != "steady";
  }

  template <int dim>
  bool
  HeatConduction<dim>::keeps_shapes() const
  {
    return is_transient();
  }

  template <int dim>
  StepKind
  HeatConduction<dim>::step_kind() const
  {
    return StepKind::implicit_field;
  }

  template <int dim>
  std::string
  HeatConduction<dim>::describe_step() const
  {
    if (!is_transient())
      return steady_source != nullptr ? "steady conduction with a temperature-dependent source, Newton's method" :
                                        "steady conduction, one linear solve";
    return std::string(time_integration == "crank nicolson" ? "Crank-Nicolson" : "backward Euler") +
           " conduction, one linear solve";
  }

  template <int dim>
  void
  HeatConduction<dim>::setup()
  {
    dealii::TimerOutput::Scope scope(context.timer, "heat: setup");
    const MPI_Comm             comm  = context.domain.communicator();
    const Basis<dim> &         basis = context.discretization.basis();

    const std::string method = context.scene.get("Heat/Dirichlet method");
    if (method == "strong" && !basis.interpolates())
      context.scene.fail("Heat/Dirichlet method",
                         "strong imposition needs an interpolating basis; " + basis.method() + " needs nitsche");
    use_nitsche = method == "nitsche" || (method == "automatic" && !basis.interpolates());

    const dealii::Functions::ZeroFunction<dim> zero;
    basis.make_constraints(use_nitsche ? std::set<dealii::types::boundary_id>() : fixed_ids, zero, field_constraints);
    homogeneous_constraints.copy_from(field_constraints);

    // The sparsity comes from the same per-cell unknown lists the assembly
    // uses, so it is right for any basis.
    sparsity_pattern.reinit(basis.locally_relevant_dofs().size(),
                            basis.locally_relevant_dofs().size(),
                            basis.locally_relevant_dofs());
    ShapeData<dim> scratch;
    for (const auto &cell : context.domain.triangulation().active_cell_iterators())
      if (cell->is_locally_owned())
        field_constraints.add_entries_local_to_global(context.discretization.shapes().cell_values(cell, scratch).dof_indices,
                                                      sparsity_pattern,
                                                      false);
    dealii::SparsityTools::distribute_sparsity_pattern(sparsity_pattern,
                                                       basis.locally_owned_dofs(),
                                                       comm,
                                                       basis.locally_relevant_dofs());
    system_matrix.reinit(basis.locally_owned_dofs(), basis.locally_owned_dofs(), sparsity_pattern, comm);
    system_rhs.reinit(basis.locally_owned_dofs(), comm);
    solution.reinit(basis.locally_owned_dofs(), comm);
    matrix_time_step = -1;

    temperature = std::make_unique<ThermalField<dim>>(context.discretization,
                                                      context.domain,
                                                      rho_c,
                                                      context.scene,
                                                      context.timer);
    temperature->attach(field_constraints, homogeneous_constraints, sparsity_pattern);
    // Heat leaves or enters through fixed temperatures and convection
    // without being booked: the energy ledger then does not close the account.
    if (!fixed_ids.empty() || !convective_ids.empty())
      temperature->note_unbooked("fixed-temperature or convective boundaries exchange heat");
    // The corrected test gradients need not sum to zero over the unknowns,
    // so conduction need not conserve heat exactly.
    if (basis.corrects_test_gradients())
      temperature->note_not_conservative("VCI's corrected test gradients make conduction conserve heat only approximately");
    temperature->set_evolves_in_time(is_transient());

    context.log << "  heat: " << time_integration << (use_nitsche ? ", Nitsche boundary" : "")
                << ", linear solver " << linear_solver->type() << std::endl;
  }

  template <int dim>
  void
  HeatConduction<dim>::publish()
  {
    context.fields.publish(fields::temperature, *temperature, name());
    context.fields.template publish<ThermalOperator<dim>>(fields::heat_operator, *this, name());
  }

  template <int dim>
  void
  HeatConduction<dim>::connect()
  {
    steady_source = context.fields.template find<PointHeatSource<dim>>(fields::heat_source, name());
  }

  template <int dim>
  void
  HeatConduction<dim>::initialize(const double start_time)
  {
    initial_temperature->set_time(start_time);
    context.discretization.basis().interpolate(*initial_temperature, solution);
    temperature->set_initial(solution);
  }

  template <int dim>
  void
  HeatConduction<dim>::save_state(StateArchive &archive) const
  {
    temperature->save_state(archive, name() + "/temperature");
    archive.put_count(name() + "/linear iterations", linear_iterations);
    archive.put_count(name() + "/solves", n_solves);
    archive.put_count(name() + "/last iterations", last_iterations);
    // The step size the matrix was built for decides how the next step assembles.
    archive.put_value(name() + "/matrix time step", matrix_time_step);
  }

  template <int dim>
  void
  HeatConduction<dim>::load_state(const StateArchive &archive)
  {
    linear_iterations = archive.get_count(name() + "/linear iterations");
    n_solves          = archive.get_count(name() + "/solves");
    last_iterations   = archive.get_count(name() + "/last iterations");
    matrix_time_step  = archive.get_value(name() + "/matrix time step");
    matrix_assembled  = false;
    temperature->load_state(archive, name() + "/temperature"); // collective: last
  }

  template <int dim>
  void
  HeatConduction<dim>::solve_steady()
  {
    if (steady_source != nullptr)
      {
        solve_steady_newton(40);
        return;
      }
    const double t = context.scene.get_double("Time/Start time");
    solve_step(t, t, 0);
  }

  template <int dim>
  void
  HeatConduction<dim>::advance(const double time, const double time_step)
  {
    solve_step(time, time + time_step, time_step);
  }

  template <int dim>
  void
  HeatConduction<dim>::solve_steady_newton(const unsigned int max_iterations)
  {
    const double t         = context.scene.get_double("Time/Start time");
    bool         converged = false;
    point_source           = steady_source;
    try
      {
        for (unsigned int it = 0; it < max_iterations && !converged; ++it)
          {
            dealii::PETScWrappers::MPI::Vector previous = temperature->owned_coefficients();
            // The linearized source changes the matrix at every iteration.
            matrix_time_step = -1;
            solve_step(t, t, 0);
            previous -= temperature->owned_coefficients();
            const double change = previous.linfty_norm();
            const double size   = temperature->owned_coefficients().linfty_norm();
            if (!std::isfinite(change) || !std::isfinite(size))
              break;
            converged = change <= 1e-10 * (1 + size);
          }
      }
    catch (const RunError &)
      {
        // A diverging iteration (exp overflow, an indefinite matrix): no
        // steady solution was found.
        converged = false;
      }
    matrix_time_step = -1;
    point_source     = nullptr;
    if (!converged)
      throw NoSteadySolution("heat: no steady temperature found (Newton did not converge in " +
                             std::to_string(max_iterations) + " iterations)");
  }

  template <int dim>
  void
  HeatConduction<dim>::update_constraints(const double time)
  {
    // With strong Dirichlet conditions the constrained values follow T_D(t).
    if (!use_nitsche && !fixed_ids.empty())
      {
        fixed_temperature->set_time(time);
        context.discretization.basis().make_constraints(fixed_ids, *fixed_temperature, field_constraints);
      }
  }

  template <int dim>
  void
  HeatConduction<dim>::assemble_semidiscrete(const double                              time,
                                             dealii::PETScWrappers::MPI::SparseMatrix &mass,
                                             dealii::PETScWrappers::MPI::SparseMatrix &stiffness,
                                             dealii::PETScWrappers::MPI::Vector &      load)
  {
    update_constraints(time);
    // The steady operator: K with boundary terms, and the loads with the
    // lifting of fixed temperatures (constrained rows: K_cc T = K_cc g).
    assemble({time, time, true, 1.0, 0.0}, Assembly::matrix_and_rhs, stiffness, load);
    assemble_mass(rho_c, mass);
  }

  template <int dim>
  const dealii::DynamicSparsityPattern &
  HeatConduction<dim>::sparsity() const
  {
    return sparsity_pattern;
  }

  template <int dim>
  const dealii::AffineConstraints<double> &
  HeatConduction<dim>::constraints() const
  {
    return field_constraints;
  }

  template <int dim>
  bool
  HeatConduction<dim>::has_sources() const
  {
    return has_source || !flux_ids.empty();
  }

  template <int dim>
  bool
  HeatConduction<dim>::data_depend_on_time() const
  {
    for (const char *path : {"Heat/Source", "Heat/Fixed temperature", "Heat/Heat flux", "Heat/Ambient temperature"})
      if (expression_uses(context.scene.get(path), "t"))
        return true;
    return false;
  }

  template <int dim>
  void
  HeatConduction<dim>::solve_step(const double old_time, const double new_time, const double time_step)
  {
    update_constraints(new_time);
    const bool        new_size       = (time_step != matrix_time_step);
    const bool        rebuild_matrix = new_size || !matrix_assembled;
    const bool        steady         = (time_step == 0);
    const StepWeights w{old_time,
                        new_time,
                        steady,
                        steady ? 1.0 : theta,
                        steady ? 0.0 : rho_c / time_step};
    {
      dealii::TimerOutput::Scope scope(context.timer, "heat: assembly");
      const unsigned long        evaluated_before = context.discretization.shapes().n_evaluations();
      assemble(w,
               new_size ? Assembly::matrix_and_rhs : (matrix_assembled ? Assembly::rhs_only : Assembly::matrix_aside),
               system_matrix,
               system_rhs);
      shape_evaluations += context.discretization.shapes().n_evaluations() - evaluated_before;
    }
    {
      dealii::TimerOutput::Scope scope(context.timer, "heat: solve");
      // The current field is the initial guess of an iterative solver.
      solution        = temperature->owned_coefficients();
      last_iterations = linear_solver->solve(system_matrix,
                                             solution,
                                             system_rhs,
                                             rebuild_matrix,
                                             !context.discretization.basis().corrects_test_gradients());
      linear_iterations += last_iterations;
      ++n_solves;
      field_constraints.distribute(solution);
      // A singular system (or NaN in the data) must stop the run, not reach the output.
      if (!std::isfinite(solution.l2_norm()))
        throw RunError("heat: the temperature is not finite after the linear solve at t = " +
                       std::to_string(new_time) +
                       ": the system is singular or the scene's data evaluate to NaN (with CRK on a "
                       "cracked body, Euclidean windows of coincident particles make it singular: "
                       "use Discretization/CRK/Kernel distance = graph)");
      temperature->set(solution);
    }
    matrix_time_step = time_step;
    matrix_assembled = true;
    if (!steady && has_source)
      temperature->book("heat source", time_step * source_power);
    if (!steady && !flux_ids.empty())
      temperature->book("boundary heat flux", time_step * flux_power);
  }

  template <int dim>
  void
  HeatConduction<dim>::assemble(const StepWeights &                       w,
                                const Assembly                            what,
                                dealii::PETScWrappers::MPI::SparseMatrix &matrix,
                                dealii::PETScWrappers::MPI::Vector &      rhs)
  {
    const bool with_matrix = what != Assembly::rhs_only;
    if (with_matrix)
      matrix = 0;
    rhs          = 0;
    source_power = 0;
    flux_power   = 0;
    dealii::PETScWrappers::MPI::Vector aside;
    if (what == Assembly::matrix_aside)
      aside.reinit(rhs);
    ShapeData<dim> scratch;
    CellSystem     local;
    for (const auto &cell : context.domain.triangulation().active_cell_iterators())
      if (cell->is_locally_owned())
        {
          const ShapeData<dim> &data = context.discretization.shapes().cell(cell, scratch);
          local.matrix.reinit(data.n_dofs(), data.n_dofs());
          local.rhs.reinit(data.n_dofs());
          local.with_matrix = what != Assembly::rhs_only ||
                              std::any_of(data.dof_indices.begin(), data.dof_indices.end(), [&](const auto i) {
                                return field_constraints.is_inhomogeneously_constrained(i);
                              });
          add_volume_terms(cell, data, w, local);
          add_boundary_terms(cell, data, w, local);
          if (what == Assembly::matrix_and_rhs)
            field_constraints.distribute_local_to_global(local.matrix, local.rhs, data.dof_indices, matrix, rhs);
          else
            {
              if (what == Assembly::matrix_aside)
                field_constraints.distribute_local_to_global(local.matrix, local.rhs, data.dof_indices, matrix, aside);
              field_constraints.distribute_local_to_global(local.rhs, data.dof_indices, rhs, local.matrix);
            }
        }
    if (with_matrix)
      matrix.compress(dealii::VectorOperation::add);
    if (what == Assembly::matrix_aside)
      aside.compress(dealii::VectorOperation::add);
    rhs.compress(dealii::VectorOperation::add);
    source_power = dealii::Utilities::MPI::sum(source_power, context.domain.communicator());
    flux_power   = dealii::Utilities::MPI::sum(flux_power, context.domain.communicator());
  }

  namespace
  {
    template <int dim>
    void
    values_at(dealii::FunctionParser<dim> &          f,
              const double                           t,
              const std::vector<dealii::Point<dim>> &points,
              std::vector<double> &                  out)
    {
      f.set_time(t);
      out.resize(points.size());
      for (unsigned int q = 0; q < points.size(); ++q)
        out[q] = f.value(points[q]);
    }
  } // namespace

  template <int dim>
  void
  HeatConduction<dim>::add_volume_terms(const cell_iterator & cell,
                                        const ShapeData<dim> &data,
                                        const StepWeights &   w,
                                        CellSystem &          local)
  {
    const double       th = w.theta, k = conductivity;
    const unsigned int n  = data.n_dofs();
    LocalField<dim>    T;
    T.reinit(data, temperature->coefficients());

    std::vector<double> f_new, f_old, T_now, q_point, dq_point;
    if (has_source)
      {
        values_at(*source, w.new_time, data.points, f_new);
        values_at(*source, w.old_time, data.points, f_old);
      }
    else // "0": not worth a parser evaluation at every point of every step
      {
        f_new.assign(data.n_points(), 0.0);
        f_old.assign(data.n_points(), 0.0);
      }
    // A temperature-dependent source (steady Newton iteration), linearized
    // about the current iterate: q(T) ~ q(T_k) + q'(T_k) (T - T_k).
    if (point_source != nullptr)
      {
        T.values(T_now);
        point_source->evaluate(cell, T_now, q_point, dq_point);
      }
    for (unsigned int q = 0; q < data.n_points(); ++q)
      {
        // Old temperature and gradient (zero for steady solves).
        const double                 T_old      = w.steady ? 0.0 : T.value(q);
        const dealii::Tensor<1, dim> grad_T_old = w.steady ? dealii::Tensor<1, dim>() : T.gradient(q);
        const double                 dx         = data.JxW[q];
        double                       f          = th * f_new[q] + (1 - th) * f_old[q];
        source_power += f * dx;
        double dq = 0;
        if (point_source != nullptr)
          {
            dq = dq_point[q];
            f += q_point[q] - dq * T_now[q];
          }
        for (unsigned int i = 0; i < n; ++i)
          {
            const double v_i      = data.values(i, q);
            const auto & grad_v_i = data.test_gradient(i, q);
            if (local.with_matrix)
              for (unsigned int j = 0; j < n; ++j)
                local.matrix(i, j) +=
                  ((w.mass - dq) * v_i * data.values(j, q) + th * k * (grad_v_i * data.gradients(j, q))) * dx;
            local.rhs(i) += (w.mass * T_old * v_i - (1 - th) * k * (grad_T_old * grad_v_i) + f * v_i) * dx;
          }
      }
  }

  template <int dim>
  void
  HeatConduction<dim>::add_boundary_terms(const cell_iterator & cell,
                                          const ShapeData<dim> &cell_data,
                                          const StepWeights &   w,
                                          CellSystem &          local)
  {
    ShapeData<dim>  scratch;
    LocalField<dim> T;
    for (unsigned int f = 0; f < dealii::GeometryInfo<dim>::faces_per_cell; ++f)
      {
        if (!cell->face(f)->at_boundary())
          continue;
        const auto id         = cell->face(f)->boundary_id();
        const bool flux       = flux_ids.count(id) > 0;
        const bool convective = convective_ids.count(id) > 0;
        const bool nitsche    = use_nitsche && fixed_ids.count(id) > 0;
        if (!flux && !convective && !nitsche)
          continue;

        FaceState face;
        face.data = &context.discretization.shapes().face(cell, f, scratch);
        face.local = face_to_cell_indices(*face.data, cell_data);
        face.T.assign(face.data->n_points(), 0.0);
        face.grad_T.assign(face.data->n_points(), dealii::Tensor<1, dim>());
        if (!w.steady)
          {
            T.reinit(*face.data, temperature->coefficients());
            for (unsigned int q = 0; q < face.data->n_points(); ++q)
              {
                face.T[q]      = T.value(q);
                face.grad_T[q] = T.gradient(q);
              }
          }
        if (flux)
          add_flux_terms(face, w, local);
        if (convective)
          add_convective_terms(face, w, local);
        if (nitsche)
          add_nitsche_terms(face, w, local);
      }
  }

  template <int dim>
  void
  HeatConduction<dim>::add_flux_terms(const FaceState &face, const StepWeights &w, CellSystem &local)
  {
    const ShapeData<dim> &data = *face.data;
    const double          th   = w.theta;
    std::vector<double>   g_new, g_old;
    values_at(*heat_flux, w.new_time, data.points, g_new);
    values_at(*heat_flux, w.old_time, data.points, g_old);
    for (unsigned int q = 0; q < data.n_points(); ++q)
      {
        flux_power += (th * g_new[q] + (1 - th) * g_old[q]) * data.JxW[q];
        for (unsigned int a = 0; a < data.n_dofs(); ++a)
          local.rhs(face.local[a]) += (th * g_new[q] + (1 - th) * g_old[q]) * data.values(a, q) * data.JxW[q];
      }
  }

  template <int dim>
  void
  HeatConduction<dim>::add_convective_terms(const FaceState &face, const StepWeights &w, CellSystem &local)
  {
    const ShapeData<dim> &data = *face.data;
    const double          th = w.theta, h = heat_transfer_coefficient;
    std::vector<double>   g_new, g_old;
    values_at(*ambient_temperature, w.new_time, data.points, g_new);
    values_at(*ambient_temperature, w.old_time, data.points, g_old);
    for (unsigned int q = 0; q < data.n_points(); ++q)
      for (unsigned int a = 0; a < data.n_dofs(); ++a)
        {
          const double v_a = data.values(a, q);
          const double ds  = data.JxW[q];
          if (local.with_matrix)
            for (unsigned int b = 0; b < data.n_dofs(); ++b)
              local.matrix(face.local[a], face.local[b]) += th * h * v_a * data.values(b, q) * ds;
          local.rhs(face.local[a]) += h * (th * g_new[q] + (1 - th) * (g_old[q] - face.T[q])) * v_a * ds;
        }
  }

  template <int dim>
  void
  HeatConduction<dim>::add_nitsche_terms(const FaceState &face, const StepWeights &w, CellSystem &local)
  {
    // Symmetric Nitsche: consistency, symmetry and penalty terms.
    const ShapeData<dim> &data = *face.data;
    const double          th = w.theta, k = conductivity;
    const double          penalty = nitsche_penalty * k / data.length_scale;
    std::vector<double>   g_new, g_old;
    values_at(*fixed_temperature, w.new_time, data.points, g_new);
    values_at(*fixed_temperature, w.old_time, data.points, g_old);
    for (unsigned int q = 0; q < data.n_points(); ++q)
      {
        const auto & n_q = data.normals[q];
        const double ds  = data.JxW[q];
        for (unsigned int a = 0; a < data.n_dofs(); ++a)
          {
            const double v_a    = data.values(a, q);
            const double dv_a_n = data.gradients(a, q) * n_q;
            for (unsigned int b = 0; b < data.n_dofs() && local.with_matrix; ++b)
              {
                const double v_b    = data.values(b, q);
                const double dv_b_n = data.gradients(b, q) * n_q;
                local.matrix(face.local[a], face.local[b]) +=
                  th * (-k * dv_b_n * v_a - k * dv_a_n * v_b + penalty * v_a * v_b) * ds;
              }
            // The boundary operator applied to g, and for the theta scheme
            // its explicit part applied to T_old.
            auto boundary_form = [&](const double u, const double du_n) {
              return -k * du_n * v_a - k * dv_a_n * u + penalty * u * v_a;
            };
            local.rhs(face.local[a]) += (th * (-k * dv_a_n * g_new[q] + penalty * g_new[q] * v_a) +
                                         (1 - th) * (-k * dv_a_n * g_old[q] + penalty * g_old[q] * v_a -
                                                     boundary_form(face.T[q], face.grad_T[q] * n_q))) *
                                        ds;
          }
      }
  }

  template <int dim>
  void
  HeatConduction<dim>::assemble_mass(const double coefficient, dealii::PETScWrappers::MPI::SparseMatrix &matrix) const
  {
    matrix = 0;
    ShapeData<dim>             scratch;
    dealii::FullMatrix<double> local;
    for (const auto &cell : context.domain.triangulation().active_cell_iterators())
      if (cell->is_locally_owned())
        {
          const ShapeData<dim> &data = context.discretization.shapes().cell_values(cell, scratch);
          const unsigned int    n    = data.n_dofs();
          local.reinit(n, n);
          for (unsigned int q = 0; q < data.n_points(); ++q)
            for (unsigned int i = 0; i < n; ++i)
              for (unsigned int j = 0; j < n; ++j)
                local(i, j) += coefficient * data.values(i, q) * data.values(j, q) * data.JxW[q];
          homogeneous_constraints.distribute_local_to_global(local, data.dof_indices, matrix);
        }
    matrix.compress(dealii::VectorOperation::add);
  }

  template <int dim>
  dealii::types::global_dof_index
  HeatConduction<dim>::n_unknowns() const
  {
    return context.discretization.basis().n_dofs();
  }

  template <int dim>
  void
  HeatConduction<dim>::add_output(dealii::DataOut<dim> &data_out) const
  {
    context.discretization.basis().add_to_output(data_out, temperature->coefficients(), "temperature");
  }

  template <int dim>
  void
  HeatConduction<dim>::add_particle_fields(NamedCoefficients &fields) const
  {
    fields.emplace_back("temperature", &temperature->coefficients());
  }

  template <int dim>
  std::vector<MonitoredValue>
  HeatConduction<dim>::monitored_values(const Probes<dim> *probes) const
  {
    std::vector<MonitoredValue> values;
    if (probes != nullptr)
      {
        const auto at_probes = probes->field_values(temperature->coefficients());
        for (unsigned int p = 0; p < at_probes.size(); ++p)
          values.emplace_back("T(p" + std::to_string(p + 1) + ")", at_probes[p], "K");
      }

    // Statistics of the reconstructed field over the quadrature points.
    double          minimum = std::numeric_limits<double>::max();
    double          maximum = -minimum, integral = 0, volume = 0;
    ShapeData<dim>  scratch;
    LocalField<dim> T;
    for (const auto &cell : context.domain.triangulation().active_cell_iterators())
      if (cell->is_locally_owned())
        {
          const ShapeData<dim> &data = context.discretization.shapes().cell_values(cell, scratch);
          T.reinit(data, temperature->coefficients());
          for (unsigned int q = 0; q < data.n_points(); ++q)
            {
              const double value = T.value(q);
              minimum            = std::min(minimum, value);
              maximum            = std::max(maximum, value);
              integral += value * data.JxW[q];
              volume += data.JxW[q];
            }
        }
    const MPI_Comm comm = context.domain.communicator();
    values.emplace_back("T_min", dealii::Utilities::MPI::min(minimum, comm), "K");
    values.emplace_back("T_max", dealii::Utilities::MPI::max(maximum, comm), "K");
    const double mean = dealii::Utilities::MPI::sum(integral, comm) / dealii::Utilities::MPI::sum(volume, comm);
    values.emplace_back("T_mean", mean, "K");
    values.emplace_back("heat_linear_iterations", double(linear_iterations), "1", MonitoredValue::Kind::counter);
    return values;
  }

  template <int dim>
  ErrorNorms
  HeatConduction<dim>::compute_errors(const dealii::Function<dim> &exact, const double) const
  {
    return compute_error_norms(context.discretization.basis(), context.domain, temperature->coefficients(), exact);
  }

  template <int dim>
  void
  HeatConduction<dim>::write_results(JsonValue &results) const
  {
    results["heat_unknowns"]          = static_cast<unsigned long>(n_unknowns());
    results["heat_linear_solves"]     = n_solves;
    results["heat_linear_iterations"] = linear_iterations;
    results["heat_last_iterations"]   = last_iterations;
    if (is_transient())
      results["heat_shape_evaluations"] =
        dealii::Utilities::MPI::sum(shape_evaluations, context.domain.communicator());
    // MUMPS factorizes once a matrix: a transient run once a step size, not once a step.
    if (linear_solver->type() == "mumps")
      results["heat_factorizations"] = linear_solver->n_factorizations();
  }

  template class HeatConduction<2>;
  template class HeatConduction<3>;

  EMBER_REGISTER_PHYSICS(HeatConduction,
                         "heat",
                         "Heat conduction rho c T_t = div(k grad T) + q, steady or transient, with "
                         "fixed-temperature, heat-flux and convective boundaries.")
} // namespace ember
