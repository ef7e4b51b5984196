#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/vector.h>

#include <ember/discretization/discretization.h>
#include <ember/discretization/linear_solver.h>
#include <ember/discretization/local_field.h>
#include <ember/fields/thermal_field.h>
#include <ember/geometry/domain.h>
#include <ember/io/state_archive.h>
#include <ember/base/input_error.h>

namespace ember
{
  template <int dim>
  ThermalField<dim>::ThermalField(const Discretization<dim> &discretization,
                                  const Domain<dim> &        domain,
                                  const double               volumetric_heat_capacity,
                                  const Scene &              scene,
                                  dealii::TimerOutput &      timer)
    : space(discretization)
    , domain(domain)
    , rho_c(volumetric_heat_capacity)
    , scene(scene)
    , timer(timer)
  {
    const Basis<dim> &basis = discretization.basis();
    owned.reinit(basis.locally_owned_dofs(), domain.communicator());
    ghosted.reinit(basis.locally_owned_dofs(), basis.locally_relevant_dofs(), domain.communicator());
  }

  template <int dim>
  ThermalField<dim>::~ThermalField() = default;

  template <int dim>
  void
  ThermalField<dim>::attach(const dealii::AffineConstraints<double> &field_constraints,
                            const dealii::AffineConstraints<double> &field_homogeneous_constraints,
                            const dealii::DynamicSparsityPattern &   basis_sparsity)
  {
    constraints             = &field_constraints;
    homogeneous_constraints = &field_homogeneous_constraints;
    sparsity                = &basis_sparsity;
  }

  template <int dim>
  void
  ThermalField<dim>::set(const dealii::PETScWrappers::MPI::Vector &owned_coefficients)
  {
    owned = owned_coefficients;
    constraints->distribute(owned);
    ghosted = owned;
    ++changes;
  }

  template <int dim>
  void
  ThermalField<dim>::save_state(StateArchive &archive, const std::string &key) const
  {
    archive.put_owned(key + "/coefficients", owned);
    archive.put_count(key + "/changes", changes);
    std::vector<std::string> contributors;
    std::vector<double>      joules;
    for (const auto &[who, energy] : ledger)
      {
        contributors.push_back(who);
        joules.push_back(energy);
      }
    archive.put_texts(key + "/ledger contributors", contributors);
    archive.put_values(key + "/ledger joules", joules);
  }

  template <int dim>
  void
  ThermalField<dim>::load_state(const StateArchive &archive, const std::string &key)
  {
    // Everything that can be refused first, the collective vector updates last.
    changes                 = archive.get_count(key + "/changes");
    const auto contributors = archive.get_texts(key + "/ledger contributors");
    const auto joules       = archive.get_any_values(key + "/ledger joules");
    require_input(contributors.size() == joules.size(), "checkpoint: " + key + "'s energy ledger is corrupted");
    ledger.clear();
    for (std::size_t i = 0; i < joules.size(); ++i)
      ledger.emplace_back(contributors[i], joules[i]);
    archive.get_owned(key + "/coefficients", owned);
    ghosted = owned;
  }

  template <int dim>
  void
  ThermalField<dim>::set_initial(const dealii::PETScWrappers::MPI::Vector &owned_coefficients)
  {
    owned   = owned_coefficients;
    ghosted = owned;
    ++changes;
  }

  template <int dim>
  const dealii::PETScWrappers::MPI::Vector &
  ThermalField<dim>::coefficients() const
  {
    return ghosted;
  }

  template <int dim>
  const dealii::PETScWrappers::MPI::Vector &
  ThermalField<dim>::owned_coefficients() const
  {
    return owned;
  }

  template <int dim>
  void
  ThermalField<dim>::values_at_points(QuadraturePointState &out, const unsigned int c) const
  {
    ShapeData<dim>  scratch;
    LocalField<dim> T;
    for (const auto &cell : domain.triangulation().active_cell_iterators())
      if (cell->is_locally_owned())
        {
          const ShapeData<dim> &data = space.shapes().cell_values(cell, scratch);
          T.reinit(data, ghosted);
          for (unsigned int q = 0; q < data.n_points(); ++q)
            out.at(cell, q)[c] = T.value(q);
        }
  }

  template <int dim>
  void
  ThermalField<dim>::project(const dealii::PETScWrappers::MPI::Vector &rhs, dealii::PETScWrappers::MPI::Vector &x)
  {
    const MPI_Comm comm = domain.communicator();
    if (!projection_solver)
      {
        // M_ij = int v_i v_j, condensed with the homogeneous constraints.
        const Basis<dim> &basis = space.basis();
        projection_matrix.reinit(basis.locally_owned_dofs(), basis.locally_owned_dofs(), *sparsity, comm);
        ShapeData<dim>             scratch;
        dealii::FullMatrix<double> local;
        for (const auto &cell : domain.triangulation().active_cell_iterators())
          if (cell->is_locally_owned())
            {
              const ShapeData<dim> &data = space.shapes().cell_values(cell, scratch);
              const unsigned int    n    = data.n_dofs();
              local.reinit(n, n);
              for (unsigned int q = 0; q < data.n_points(); ++q)
                for (unsigned int i = 0; i < n; ++i)
                  for (unsigned int j = 0; j < n; ++j)
                    local(i, j) += data.values(i, q) * data.values(j, q) * data.JxW[q];
              homogeneous_constraints->distribute_local_to_global(local, data.dof_indices, projection_matrix);
            }
        projection_matrix.compress(dealii::VectorOperation::add);
        projection_solver = std::make_unique<LinearSolver>(scene, "Heat", comm, LinearSolver::stencil_of(scene));
      }
    dealii::TimerOutput::Scope scope(timer, "heat: projection");
    projection_solver->solve(projection_matrix, x, rhs, false, true);
  }

  template <int dim>
  double
  ThermalField<dim>::add_heat(const QuadraturePointState &energy_density,
                              const unsigned int          c,
                              const std::string &         contributor)
  {
    const MPI_Comm                     comm = domain.communicator();
    const Basis<dim> &                 basis = space.basis();
    dealii::PETScWrappers::MPI::Vector rhs(basis.locally_owned_dofs(), comm);
    dealii::PETScWrappers::MPI::Vector increment(basis.locally_owned_dofs(), comm);
    ShapeData<dim>                     scratch;
    dealii::Vector<double>             local;
    double                             heat = 0;
    for (const auto &cell : domain.triangulation().active_cell_iterators())
      if (cell->is_locally_owned())
        {
          const ShapeData<dim> &data = space.shapes().cell_values(cell, scratch);
          local.reinit(data.n_dofs());
          for (unsigned int q = 0; q < data.n_points(); ++q)
            {
              const double q_v = energy_density.at(cell, q)[c];
              const double dT  = q_v / rho_c;
              heat += q_v * data.JxW[q];
              for (unsigned int i = 0; i < data.n_dofs(); ++i)
                local(i) += dT * data.values(i, q) * data.JxW[q];
            }
          homogeneous_constraints->distribute_local_to_global(local, data.dof_indices, rhs);
        }
    rhs.compress(dealii::VectorOperation::add);
    project(rhs, increment);
    owned += increment;
    constraints->distribute(owned);
    ghosted = owned;
    ++changes;
    heat = dealii::Utilities::MPI::sum(heat, comm);
    book(contributor, heat);
    return heat;
  }

  template <int dim>
  void
  ThermalField<dim>::book(const std::string &contributor, const double joules)
  {
    for (auto &[who, energy] : ledger)
      if (who == contributor)
        {
          energy += joules;
          return;
        }
    ledger.emplace_back(contributor, joules);
  }

  template <int dim>
  const std::vector<std::pair<std::string, double>> &
  ThermalField<dim>::energy_ledger() const
  {
    return ledger;
  }

  template <int dim>
  double
  ThermalField<dim>::content() const
  {
    ShapeData<dim>  scratch;
    LocalField<dim> T;
    double          sum = 0;
    for (const auto &cell : domain.triangulation().active_cell_iterators())
      if (cell->is_locally_owned())
        {
          const ShapeData<dim> &data = space.shapes().cell_values(cell, scratch);
          T.reinit(data, ghosted);
          for (unsigned int q = 0; q < data.n_points(); ++q)
            sum += rho_c * T.value(q) * data.JxW[q];
        }
    return dealii::Utilities::MPI::sum(sum, domain.communicator());
  }

  template <int dim>
  void
  ThermalField<dim>::note_unbooked(const std::string &reason)
  {
    if (unbooked_reasons.find(reason) == std::string::npos)
      unbooked_reasons += (unbooked_reasons.empty() ? "" : "; ") + reason;
  }

  template <int dim>
  const std::string &
  ThermalField<dim>::unbooked() const
  {
    return unbooked_reasons;
  }

  template <int dim>
  void
  ThermalField<dim>::note_not_conservative(const std::string &reason)
  {
    if (nonconservative_reasons.find(reason) == std::string::npos)
      nonconservative_reasons += (nonconservative_reasons.empty() ? "" : "; ") + reason;
  }

  template <int dim>
  const std::string &
  ThermalField<dim>::not_conservative() const
  {
    return nonconservative_reasons;
  }

  template <int dim>
  void
  ThermalField<dim>::set_evolves_in_time(const bool in_time)
  {
    evolves = in_time;
  }

  template <int dim>
  bool
  ThermalField<dim>::evolves_in_time() const
  {
    return evolves;
  }

  template <int dim>
  double
  ThermalField<dim>::volumetric_heat_capacity() const
  {
    return rho_c;
  }

  template <int dim>
  unsigned long
  ThermalField<dim>::version() const
  {
    return changes;
  }

  template <int dim>
  const Discretization<dim> &
  ThermalField<dim>::discretization() const
  {
    return space;
  }

  template class ThermalField<2>;
  template class ThermalField<3>;
} // namespace ember
