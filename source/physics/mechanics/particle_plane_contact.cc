// Penalty contact of every particle (or node) with the rigid wall and the
// symmetry planes.

#include <ember/physics/mechanics/particle_plane_contact.h>

#include <algorithm>
#include <sstream>

namespace ember
{
  template <int dim>
  ParticlePlaneContact<dim>::ParticlePlaneContact(std::vector<RigidWall<dim>>     planes_in,
                                                  std::vector<std::string>        names,
                                                  std::vector<dealii::Point<dim>> sites_in,
                                                  const std::vector<double> &     mass,
                                                  const double                    frequency_squared,
                                                  const double                    h)
    : planes(std::move(planes_in))
    , plane_names(std::move(names))
    , sites(std::move(sites_in))
    , stiffness(mass.size())
    , spacing(h)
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
    for (std::size_t k = 0; k < sites.size(); ++k)
      {
        const dealii::Point<dim> x = position(u, k);
        for (const auto &plane : planes)
          {
            // The spring measured from one spacing off the plane: continuous
            // there, so a probe that crosses that line sees at most k.
            const double reach = plane.gap(x) - spacing;
            if (reach < 0)
              for (unsigned int c = 0; c < dim; ++c)
                force[c][k] -= stiffness[k] * reach * plane.normal[c];
          }
      }
  }

  template <int dim>
  void
  ParticlePlaneContact<dim>::set_largest_penetration(const double depth_over_spacing)
  {
    deepest = depth_over_spacing * spacing;
  }

  template <int dim>
  unsigned int
  ParticlePlaneContact<dim>::count_behind(const std::array<std::vector<double>, dim> &u) const
  {
    unsigned int behind = 0;
    for (std::size_t k = 0; k < sites.size(); ++k)
      {
        const dealii::Point<dim> x = position(u, k);
        if (std::any_of(planes.begin(), planes.end(), [&](const RigidWall<dim> &p) { return p.gap(x) < -0.1 * spacing; }))
          ++behind;
      }
    return behind;
  }

  template <int dim>
  std::string
  ParticlePlaneContact<dim>::first_site_behind() const
  {
    for (const auto &site : sites)
      for (std::size_t p = 0; p < planes.size(); ++p)
        if (planes[p].gap(site) < -1e-9 * spacing)
          {
            std::ostringstream s;
            s << "the reference site (" << site << ") lies " << -planes[p].gap(site) << " m behind "
              << plane_names[p];
            return s.str();
          }
    return "";
  }

  template class ParticlePlaneContact<2>;
  template class ParticlePlaneContact<3>;
} // namespace ember
