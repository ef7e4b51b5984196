#include <ember/bpm/bonded_particle_system.h>

#include <cmath>
#include <limits>

namespace ember::bpm
{
  template <int dim>
  void
  Particles<dim>::add(const Vector &x, const Vector &v, const double r, const double density, const Phase p,
                      const unsigned int g)
  {
    const double volume = dim == 2 ? M_PI * r * r : 4.0 / 3.0 * M_PI * r * r * r;
    position.push_back(x);
    velocity.push_back(v);
    force.emplace_back();
    mass.push_back(density * volume);
    inverse_mass.push_back(1 / mass.back());
    radius.push_back(r);
    phase.push_back(p);
    grain.push_back(g);
  }

  template <int dim>
  double
  Particles<dim>::kinetic_energy() const
  {
    double energy = 0;
    for (std::size_t i = 0; i < size(); ++i)
      energy += 0.5 * mass[i] * velocity[i].norm_square();
    return energy;
  }

  template <int dim>
  double
  Particles<dim>::largest_speed() const
  {
    double fastest = 0;
    for (const auto &v : velocity)
      fastest = std::max(fastest, v.norm_square());
    return std::sqrt(fastest);
  }

  template <int dim>
  BondedParticleSystem<dim>::BondedParticleSystem(Particles<dim> particles, std::unique_ptr<Bonds<dim>> bonds,
                                                  std::unique_ptr<Contacts<dim>> contacts, const double skin)
    : state(std::move(particles))
    , bond_set(std::move(bonds))
    , contact_set(std::move(contacts))
    , list(skin)
  {}

  template <int dim>
  void
  BondedParticleSystem<dim>::compute_forces(const double time_step, const double time)
  {
    const bool touching = contact_set->effective_modulus() > 0;
    if (touching)
      list.update(state, *bond_set, broken_last > 0);
    for (auto &f : state.force)
      f = 0;
    broken_last = bond_set->add_forces(state, time_step, time);
    if (touching)
      contact_set->add_forces(state, list, time_step);
  }

  template <int dim>
  void
  BondedParticleSystem<dim>::start(const double time)
  {
    compute_forces(0, time);
    energy_at_start = energies().total();
    largest_energy  = energy_at_start;
  }

  template <int dim>
  void
  BondedParticleSystem<dim>::step(const double time, const double time_step)
  {
    auto &      x        = state.position;
    auto &      v        = state.velocity;
    const auto &f        = state.force;
    const auto &inv_mass = state.inverse_mass;
    const double half    = 0.5 * time_step;
    for (std::size_t i = 0; i < x.size(); ++i)
      {
        v[i] += (half * inv_mass[i]) * f[i];
        x[i] += time_step * v[i];
      }
    contact_set->move_walls(time_step);
    compute_forces(time_step, time + time_step);
    for (std::size_t i = 0; i < x.size(); ++i)
      v[i] += (half * inv_mass[i]) * f[i];
    ++steps;
  }

  template <int dim>
  double
  BondedParticleSystem<dim>::stable_step(const double safety) const
  {
    const std::size_t   n = state.size();
    std::vector<double> stiffness(n, 0.0), damping(n, 0.0);
    bond_set->add_stiffness(stiffness, damping);
    // Contacts: the Hertz stiffness at the deepest overlap now or at the
    // peak overlap of a head-on impact at twice the fastest speed, which
    // bounds what the next steps can bring.
    const double relative_speed = 2 * state.largest_speed();
    const double modulus        = contact_set->effective_modulus();
    const unsigned int touching = dim == 2 ? 6 : 12;                 // the most equal spheres that touch one
    double       shortest       = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < n; ++i)
      {
        const double m = state.mass[i], radius = state.radius[i];
        if (modulus > 0)
          {
            const double peak = std::pow(15 * (m / 2) * relative_speed * relative_speed /
                                           (16 * modulus * std::sqrt(radius / 2)), 0.4);
            stiffness[i] += touching * contact_set->stiffness(radius / 2, peak);
          }
        if (stiffness[i] == 0)
          continue;
        const double omega = std::sqrt(2 * stiffness[i] / m);
        const double zeta  = damping[i] / (m * omega);
        shortest           = std::min(shortest, 2 / omega * (std::sqrt(1 + zeta * zeta) - zeta));
      }
    return safety * shortest;
  }

  template <int dim>
  EnergyAccount
  BondedParticleSystem<dim>::energies() const
  {
    EnergyAccount e;
    e.kinetic             = state.kinetic_energy();
    e.bonds_stored        = bond_set->stored_energy(state);
    e.contacts_stored     = contact_set->stored_energy();
    e.bonds_dissipated    = bond_set->dissipated_energy();
    e.contacts_dissipated = contact_set->dissipated_energy();
    e.released            = bond_set->released_energy();
    e.wall_work           = contact_set->wall_work();
    return e;
  }

  template <int dim>
  double
  BondedParticleSystem<dim>::energy_error() const
  {
    const EnergyAccount e = energies();
    largest_energy        = std::max(largest_energy, e.kinetic + e.bonds_stored + e.contacts_stored);
    if (largest_energy == 0)
      return 0;
    return std::abs(e.total() - energy_at_start - e.wall_work) / largest_energy;
  }

  template <int dim>
  void
  BondedParticleSystem<dim>::restore_account(const unsigned long n_steps, const double initial_energy,
                                             const double largest)
  {
    steps           = n_steps;
    energy_at_start = initial_energy;
    largest_energy  = largest;
  }

  template struct Particles<2>;
  template struct Particles<3>;
  template class BondedParticleSystem<2>;
  template class BondedParticleSystem<3>;
} // namespace ember::bpm
