// Penalty contact of every particle (or node) with the rigid wall and the
// symmetry planes.

#include <ember/physics/mechanics/particle_plane_contact.h>

#include <algorithm>

namespace ember
{
  template <int dim>
  ParticlePlaneContact<dim>::ParticlePlaneContact(std::vector<RigidWall<dim>>     planes,
                                                  std::vector<dealii::Point<dim>> sites,
                                                  const std::vector<double> &     mass,
                                                  const double                    frequency_squared,
                                                  const double                    spacing)
    : planes(std::move(planes))
    , sites(std::move(sites))
    , stiffness(mass.size())
    , h(spacing)
  {
    for (std::size_t k = 0; k < mass.size(); ++k)
      stiffness[k] = frequency_squared * mass[k];
  }

  template <int dim>
  dealii::Point<dim>
  ParticlePlaneContact<dim>::position(const std::array<std::vector<double>, dim> &u, const std::size_t k) const
  {
    dealii::Point<dim> x = sites[k];
    for (unsigned int c = 0; c < dim; ++c)
      x[c] += u[c][k];
    return x;
  }

  template <int dim>
  double
  ParticlePlaneContact<dim>::add_forces(const std::array<std::vector<double>, dim> &u,
                                        std::array<std::vector<double>, dim> &      force)
  {
    double energy = 0;
    for (std::size_t k = 0; k < sites.size(); ++k)
      {
        const dealii::Point<dim> x = position(u, k);
        for (const auto &plane : planes)
          {
            const double gap = plane.gap(x);
            if (gap >= 0)
              continue;
            for (unsigned int c = 0; c < dim; ++c)
              force[c][k] -= stiffness[k] * gap * plane.normal[c];
            energy += 0.5 * stiffness[k] * gap * gap;
            deepest = std::max(deepest, -gap);
          }
      }
    return energy;
  }

  template <int dim>
  void
  ParticlePlaneContact<dim>::add_probe_forces(const std::array<std::vector<double>, dim> &u,
                                              std::array<std::vector<double>, dim> &      force) const
  {
    // Linear in u, so the probe's difference sees k n n^T at every unknown:
    // a bound on what the springs can add, the offset of those not in
    // contact cancelling in the difference.
    for (std::size_t k = 0; k < sites.size(); ++k)
      {
        const dealii::Point<dim> x = position(u, k);
        for (const auto &plane : planes)
          for (unsigned int c = 0; c < dim; ++c)
            force[c][k] -= stiffness[k] * plane.gap(x) * plane.normal[c];
      }
  }

  template <int dim>
  unsigned int
  ParticlePlaneContact<dim>::count_behind(const std::array<std::vector<double>, dim> &u) const
  {
    unsigned int behind = 0;
    for (std::size_t k = 0; k < sites.size(); ++k)
      {
        const dealii::Point<dim> x = position(u, k);
        if (std::any_of(planes.begin(), planes.end(), [&](const RigidWall<dim> &p) { return p.gap(x) < -0.1 * h; }))
          ++behind;
      }
    return behind;
  }

  template class ParticlePlaneContact<2>;
  template class ParticlePlaneContact<3>;
} // namespace ember
