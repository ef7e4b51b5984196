// Mechanics' side of the particles' contact with the wall and the symmetry
// planes (Mechanics/Particle contact): which planes, the springs' stiffness,
// and where the forces join the step and the stable-step probe.

#include <deal.II/base/mpi.h>

#include <ember/base/scene.h>
#include <ember/geometry/domain.h>
#include <ember/physics/mechanics/mechanics.h>
#include <ember/physics/mechanics/particle_plane_contact.h>

#include <cmath>
#include <sstream>

namespace ember
{
  template <int dim>
  std::map<dealii::types::boundary_id, RigidWall<dim>>
  Mechanics<dim>::symmetry_planes() const
  {
    // One face point and normal per boundary agreed by all ranks (the first
    // rank that has the boundary), then every rank checks its faces against it.
    const MPI_Comm                                       comm    = context.domain.communicator();
    const unsigned int                                   n_faces = dealii::GeometryInfo<dim>::faces_per_cell;
    const double                                         h       = smallest_cell_size();
    std::map<dealii::types::boundary_id, RigidWall<dim>> planes;
    for (const auto id : symmetry_ids)
      {
        std::vector<std::pair<dealii::Point<dim>, dealii::Tensor<1, dim>>> points;
        for (const auto &cell : context.domain.triangulation().active_cell_iterators())
          if (cell->is_locally_owned())
            for (unsigned int face = 0; face < n_faces; ++face)
              if (cell->face(face)->at_boundary() && cell->face(face)->boundary_id() == id)
                {
                  const ShapeData<dim> &data = face_shape(cell, face);
                  for (unsigned int q = 0; q < data.n_points(); ++q)
                    points.emplace_back(data.points[q], -data.normals[q]);
                }
        std::vector<double> mine;
        if (!points.empty())
          for (unsigned int d = 0; d < dim; ++d)
            mine.insert(mine.end(), {points[0].first[d], points[0].second[d]});
        RigidWall<dim> plane;
        bool           found = false;
        for (const auto &theirs : dealii::Utilities::MPI::all_gather(comm, mine))
          if (!found && !theirs.empty())
            {
              for (unsigned int d = 0; d < dim; ++d)
                {
                  plane.point[d]  = theirs[2 * d];
                  plane.normal[d] = theirs[2 * d + 1];
                }
              found = true;
            }
        bool flat = true;
        for (const auto &[x, n] : points)
          flat = flat && std::abs(plane.gap(x)) < 1e-6 * h && (n - plane.normal).norm() < 1e-6;
        if (dealii::Utilities::MPI::min(static_cast<int>(flat && found), comm) == 0)
          context.scene.fail("Mechanics/Particle contact",
                             "symmetry boundary " + std::to_string(id) +
                               (found ? " is not plane: particles can be held only against a plane" :
                                        " has no face"));
        planes[id] = plane;
      }
    return planes;
  }

  template <int dim>
  void
  Mechanics<dim>::setup_particle_contact()
  {
    const std::string key    = "Mechanics/Particle contact";
    const std::string choice = context.scene.get(key);
    if (choice == "none")
      return;
    // Each plane, and the parameter that placed it (what a message names).
    std::vector<RigidWall<dim>> planes;
    std::vector<std::string>    placed_by;
    if (choice == "wall" || choice == "wall and symmetry planes")
      {
        planes.push_back(wall);
        placed_by.push_back("Mechanics/Wall normal");
      }
    if (choice == "symmetry planes" || choice == "wall and symmetry planes")
      {
        if (symmetry_ids.empty())
          context.scene.fail(key, "'" + choice + "' names the symmetry planes, but Mechanics/Symmetry boundaries is empty");
        for (const auto &[id, plane] : symmetry_planes())
          {
            planes.push_back(plane);
            placed_by.push_back("Mechanics/Symmetry boundaries");
          }
      }

    const auto                      X = owned_unknown_positions();
    std::vector<dealii::Point<dim>> sites(owned_indices.size());
    for (unsigned int k = 0; k < sites.size(); ++k)
      for (unsigned int d = 0; d < dim; ++d)
        sites[k][d] = X[d][k];
    check_sites_in_front(planes, placed_by, sites);

    // The spring's frequency^2 beta c^2 / h^2, with the stiffest material's
    // c and the mean cell size h.
    const MPI_Comm comm = context.domain.communicator();
    double         c2   = 0;
    for (unsigned int m = 0; m < materials->size(); ++m)
      c2 = std::max(c2, reference_modulus[m] / materials->model(m).density());
    double       size_sum = 0;
    unsigned int n_cells  = 0;
    for (const auto &cell : context.domain.triangulation().active_cell_iterators())
      if (cell->is_locally_owned())
        {
          size_sum += cell_size[cell->active_cell_index()];
          ++n_cells;
        }
    const double h = dealii::Utilities::MPI::sum(size_sum, comm) / dealii::Utilities::MPI::sum(n_cells, comm);
    particle_contact_stiffness = context.scene.get_positive_double("Mechanics/Particle contact stiffness");
    particle_contact           = std::make_unique<ParticlePlaneContact<dim>>(
      std::move(planes), std::move(sites), lumped_mass, particle_contact_stiffness * c2 / (h * h), h);
    context.log << "  mechanics: particle contact with " << choice << " (spring frequency "
                << std::sqrt(particle_contact_stiffness * c2) / h << " 1/s)" << std::endl;
  }

  template <int dim>
  void
  Mechanics<dim>::check_sites_in_front(const std::vector<RigidWall<dim>> &     planes,
                                       const std::vector<std::string> &        placed_by,
                                       const std::vector<dealii::Point<dim>> & sites) const
  {
    // A site behind a plane at the start: a wall normal pointing away from
    // the body would fling it off, a symmetry plane through the body is no
    // symmetry plane. The first offender of the first rank that has one.
    const double h      = smallest_cell_size();
    std::string  key, message;
    for (const auto &site : sites)
      for (std::size_t p = 0; p < planes.size() && key.empty(); ++p)
        if (planes[p].gap(site) < -1e-6 * h)
          {
            std::ostringstream s;
            s << "particle contact (Mechanics/Particle contact) needs the body on one side of each plane, but the "
              << "reference site (" << site << ") lies " << -planes[p].gap(site) << " m behind "
              << (placed_by[p] == "Mechanics/Wall normal" ?
                    "the wall: the wall normal must point to the body's side" :
                    "the plane of a symmetry boundary: the body lies on both sides of it");
            key     = placed_by[p];
            message = s.str();
          }
    const auto keys     = dealii::Utilities::MPI::all_gather(context.domain.communicator(), key);
    const auto messages = dealii::Utilities::MPI::all_gather(context.domain.communicator(), message);
    for (std::size_t r = 0; r < keys.size(); ++r)
      if (!keys[r].empty())
        context.scene.fail(keys[r], messages[r]);
  }

  template <int dim>
  void
  Mechanics<dim>::add_particle_contact_forces()
  {
    const double energy = particle_contact->add_forces(u, f);
    this->energy.stored += dealii::Utilities::MPI::sum(energy, context.domain.communicator());
  }

#define EMBER_INSTANTIATE_PARTICLE_CONTACT(dim)                                                   \
  template std::map<dealii::types::boundary_id, RigidWall<dim>> Mechanics<dim>::symmetry_planes() const; \
  template void Mechanics<dim>::setup_particle_contact();                                         \
  template void Mechanics<dim>::check_sites_in_front(const std::vector<RigidWall<dim>> &,         \
                                                     const std::vector<std::string> &,            \
                                                     const std::vector<dealii::Point<dim>> &) const; \
  template void Mechanics<dim>::add_particle_contact_forces();

  EMBER_INSTANTIATE_PARTICLE_CONTACT(2)
  EMBER_INSTANTIATE_PARTICLE_CONTACT(3)
#undef EMBER_INSTANTIATE_PARTICLE_CONTACT
} // namespace ember
