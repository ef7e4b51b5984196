// What explicit dynamics sets up once: the lumped mass, the unknowns held
// strongly on FE boundaries, and the faces whose points a CRK penalty pulls.

#include <deal.II/lac/affine_constraints.h>

#include <ember/base/input_error.h>
#include <ember/base/scene.h>
#include <ember/discretization/discretization.h>
#include <ember/geometry/domain.h>
#include <ember/physics/mechanics/mechanics.h>

#include <cmath>

namespace ember
{
  namespace
  {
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
  Mechanics<dim>::assemble_lumped_mass()
  {
    // m_I = int rho0 N_I dV: the row sum of the consistent mass matrix, since
    // the N_J sum to one (FE and RK alike reproduce constants).
    const MPI_Comm                     comm = context.domain.communicator();
    dealii::PETScWrappers::MPI::Vector mass(basis().locally_owned_dofs(), comm);
    std::vector<double>                local;
    for (const auto &cell : context.domain.triangulation().active_cell_iterators())
      if (cell->is_locally_owned())
        {
          const ShapeData<dim> &data = gauss_shape(cell);
          local.assign(data.n_dofs(), 0.0);
          for (unsigned int q = 0; q < data.n_points(); ++q)
            {
              const double W = data.JxW[q];
              for (unsigned int i = 0; i < data.n_dofs(); ++i)
                local[i] += material(cell).density() * data.values(i, q) * W;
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
      if (!(lumped_mass[k] > 0) && bad++ == 0)
        first = "unknown " + std::to_string(owned_indices[k]) + " has lumped mass " + std::to_string(lumped_mass[k]);
    const auto messages = dealii::Utilities::MPI::all_gather(comm, first);
    if (dealii::Utilities::MPI::sum(bad, comm) > 0)
      for (const auto &m : messages)
        if (!m.empty())
          throw RunError("mechanics: the row-sum lumped mass is not positive (" + m + "); the basis (" +
                         basis().description() + ") cannot be used with explicit time stepping");
  }

  template <int dim>
  std::map<dealii::types::boundary_id, int>
  Mechanics<dim>::symmetry_axes() const
  {
    // A symmetry plane is held strongly only if it is a coordinate plane:
    // then the normal velocity is one nodal component.
    const MPI_Comm                            comm    = context.domain.communicator();
    const unsigned int                        n_faces = dealii::GeometryInfo<dim>::faces_per_cell;
    std::map<dealii::types::boundary_id, int> axis_of;
    for (const auto id : symmetry_ids)
      {
        int  axis  = -1;
        bool plane = true;
        for (const auto &cell : context.domain.triangulation().active_cell_iterators())
          if (cell->is_locally_owned())
            for (unsigned int face = 0; face < n_faces; ++face)
              if (cell->face(face)->at_boundary() && cell->face(face)->boundary_id() == id)
                for (const auto &n : face_shape(cell, face).normals)
                  {
                    int here = -1;
                    for (unsigned int d = 0; d < dim; ++d)
                      if (std::abs(std::abs(n[d]) - 1) < 1e-10)
                        here = d;
                    if (here < 0 || (axis >= 0 && here != axis))
                      plane = false;
                    axis = here;
                  }
        const int  any_axis  = dealii::Utilities::MPI::max(axis, comm);
        const bool all_plane = dealii::Utilities::MPI::min(static_cast<int>(plane), comm) == 1;
        if (!all_plane || (axis >= 0 && axis != any_axis))
          context.scene.fail("Mechanics/Symmetry boundaries",
                             "boundary " + std::to_string(id) +
                               " is not a coordinate plane; strong symmetry conditions need one "
                               "(use Boundary method = penalty)");
        axis_of[id] = any_axis;
      }
    return axis_of;
  }

  template <int dim>
  std::array<std::vector<double>, dim>
  Mechanics<dim>::owned_unknown_positions() const
  {
    std::array<std::vector<double>, dim> X;
    for (unsigned int d = 0; d < dim; ++d)
      {
        dealii::PETScWrappers::MPI::Vector node_position(basis().locally_owned_dofs(), context.domain.communicator());
        basis().interpolate(Coordinate<dim>(d), node_position);
        X[d].resize(owned_indices.size());
        node_position.extract_subvector_to(owned_indices, X[d]);
      }
    return X;
  }

  template <int dim>
  void
  Mechanics<dim>::find_held_unknowns()
  {
    const auto axis_of = symmetry_axes();

    const std::array<std::vector<double>, dim> X = owned_unknown_positions();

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
        basis().make_constraints(prescribed_ids, zero, on_prescribed);
        basis().make_constraints(symmetric_ids, zero, on_symmetric);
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
  Mechanics<dim>::allocate_penalty_faces()
  {
    // Slots for the prescribed displacement at CRK boundary face points.
    const unsigned int n_faces = dealii::GeometryInfo<dim>::faces_per_cell;
    face_slot.assign(context.domain.triangulation().n_active_cells() * n_faces, -1);
    face_displacement.clear();
    if (strong_boundaries)
      return;
    for (const auto &cell : context.domain.triangulation().active_cell_iterators())
      if (cell->is_locally_owned())
        for (unsigned int face = 0; face < n_faces; ++face)
          if (cell->face(face)->at_boundary() && velocity_ids.count(cell->face(face)->boundary_id()) > 0)
            {
              face_slot[cell->active_cell_index() * n_faces + face] = face_displacement.size();
              face_displacement.emplace_back();
            }
  }

  template <int dim>
  void
  Mechanics<dim>::find_forced_faces()
  {
    // Which terms each boundary face carries does not change: the force
    // loop reads this list instead of asking every face of every cell.
    const unsigned int n_faces = dealii::GeometryInfo<dim>::faces_per_cell;
    forced_faces.assign(context.domain.triangulation().n_active_cells(), {});
    for (const auto &cell : context.domain.triangulation().active_cell_iterators())
      if (cell->is_locally_owned())
        for (unsigned int face = 0; face < n_faces; ++face)
          {
            if (!cell->face(face)->at_boundary())
              continue;
            const auto id = cell->face(face)->boundary_id();
            ForcedFace f;
            f.face      = face;
            f.tracted   = traction_ids.count(id) > 0;
            f.contact   = contact_ids.count(id) > 0;
            f.velocity  = velocity_ids.count(id) > 0;
            f.penalized = !strong_boundaries && (f.velocity || symmetry_ids.count(id) > 0);
            if (!f.tracted && !f.contact && !f.penalized)
              continue;
            f.slot       = face_slot[cell->active_cell_index() * n_faces + face];
            f.cell_local = face_to_cell_indices(face_shape(cell, face), cell_shape(cell));
            forced_faces[cell->active_cell_index()].push_back(std::move(f));
          }
  }

#define EMBER_INSTANTIATE_BOUNDARIES(dim)                                                          \
  template void                                      Mechanics<dim>::assemble_lumped_mass();       \
  template std::map<dealii::types::boundary_id, int> Mechanics<dim>::symmetry_axes() const;        \
  template std::array<std::vector<double>, dim>      Mechanics<dim>::owned_unknown_positions() const; \
  template void                                      Mechanics<dim>::find_held_unknowns();         \
  template void                                      Mechanics<dim>::impose_held_velocities(double); \
  template void                                      Mechanics<dim>::allocate_penalty_faces();       \
  template void                                      Mechanics<dim>::find_forced_faces();

  EMBER_INSTANTIATE_BOUNDARIES(2)
  EMBER_INSTANTIATE_BOUNDARIES(3)
#undef EMBER_INSTANTIATE_BOUNDARIES
} // namespace ember
