#include <ember/base/input_error.h>
#include <ember/bpm/bonds.h>

#include <algorithm>
#include <cmath>

namespace ember::bpm
{
  template <int dim>
  Bonds<dim>::Bonds(std::vector<BondType> types, const std::size_t n_particles)
    : bond_types(std::move(types))
    , groups(bond_types.size())
    , bonded_to(n_particles)
  {}

  template <int dim>
  void
  Bonds<dim>::add(const unsigned int i, const unsigned int j, const unsigned int type, const double rest_length)
  {
    Group &            group   = groups.at(type);
    const BondLaw &    law     = *bond_types[type].law;
    const unsigned int n_state = law.n_state();
    group.first.push_back(i);
    group.second.push_back(j);
    group.rest_length.push_back(rest_length);
    group.history.resize(group.history.size() + n_state);
    law.initialize(rest_length, group.history.data() + group.history.size() - n_state);
    bonded_to[i].push_back(j);
    bonded_to[j].push_back(i);
    ++made;
  }

  template <int dim>
  unsigned int
  Bonds<dim>::add_forces(Particles<dim> &particles, const double time_step, const double time)
  {
    auto &             x = particles.position;
    auto &             v = particles.velocity;
    auto &             f = particles.force;
    unsigned int       n_broken = 0;
    std::vector<std::size_t> breaking;
    for (unsigned int t = 0; t < groups.size(); ++t)
      {
        Group &             group    = groups[t];
        const BondLaw &     law      = *bond_types[t].law;
        const BondBreakage &breakage = bond_types[t].breakage;
        const unsigned int  n_state  = law.n_state();
        const bool          energy_limited = breakage.criterion == BondBreakage::Criterion::energy;
        breaking.clear();
        for (std::size_t b = 0; b < group.first.size(); ++b)
          {
            const unsigned int i = group.first[b], j = group.second[b];
            const auto         d = x[j] - x[i];
            const double       r = d.norm();
            const auto         direction = d / r;
            const double       r0        = group.rest_length[b];
            double *           history   = group.history.data() + b * n_state;
            const double       force     = law.force({r, r0, direction * (v[j] - v[i]), time_step}, history, dissipated);
            if (breakage.criterion != BondBreakage::Criterion::none &&
                breakage.breaks((r - r0) / r0, force, energy_limited ? law.stored_energy(r, r0, history) : 0))
              {
                breaking.push_back(b);
                continue;
              }
            f[i] += force * direction;
            f[j] -= force * direction;
          }
        // From the last, so that the indices still to remove stay valid.
        for (auto b = breaking.rbegin(); b != breaking.rend(); ++b)
          remove(group, t, *b, particles, time);
        n_broken += breaking.size();
      }
    return n_broken;
  }

  template <int dim>
  void
  Bonds<dim>::remove(Group &group, const unsigned int type, const std::size_t b, const Particles<dim> &particles,
                     const double time)
  {
    const BondLaw &    law     = *bond_types[type].law;
    const unsigned int n_state = law.n_state();
    const unsigned int i = group.first[b], j = group.second[b];
    const auto &       x = particles.position;
    released += law.stored_energy((x[j] - x[i]).norm(), group.rest_length[b], group.history.data() + b * n_state);
    broken_bonds.push_back({time, 0.5 * (x[i] + x[j]), type, i, j});
    const auto forget = [](std::vector<unsigned int> &list, const unsigned int k) {
      list.erase(std::find(list.begin(), list.end(), k));
    };
    forget(bonded_to[i], j);
    forget(bonded_to[j], i);
    // The last bond of the group takes the broken one's place.
    const std::size_t last = group.first.size() - 1;
    group.first[b]         = group.first[last];
    group.second[b]        = group.second[last];
    group.rest_length[b]   = group.rest_length[last];
    std::copy_n(group.history.begin() + last * n_state, n_state, group.history.begin() + b * n_state);
    group.first.pop_back();
    group.second.pop_back();
    group.rest_length.pop_back();
    group.history.resize(last * n_state);
  }

  template <int dim>
  double
  Bonds<dim>::stored_energy(const Particles<dim> &particles) const
  {
    double energy = 0;
    for (unsigned int t = 0; t < groups.size(); ++t)
      {
        const Group &      group   = groups[t];
        const BondLaw &    law     = *bond_types[t].law;
        const unsigned int n_state = law.n_state();
        for (std::size_t b = 0; b < group.first.size(); ++b)
          energy += law.stored_energy((particles.position[group.second[b]] - particles.position[group.first[b]]).norm(),
                                      group.rest_length[b], group.history.data() + b * n_state);
      }
    return energy;
  }

  template <int dim>
  void
  Bonds<dim>::add_stiffness(std::vector<double> &stiffness, std::vector<double> &damping) const
  {
    for (unsigned int t = 0; t < groups.size(); ++t)
      {
        const double k = bond_types[t].law->stiffness(), c = bond_types[t].law->damping();
        for (std::size_t b = 0; b < groups[t].first.size(); ++b)
          for (const unsigned int i : {groups[t].first[b], groups[t].second[b]})
            {
              stiffness[i] += k;
              damping[i] += c;
            }
      }
  }

  template <int dim>
  std::size_t
  Bonds<dim>::n_intact() const
  {
    std::size_t n = 0;
    for (const auto &g : groups)
      n += g.first.size();
    return n;
  }

  template <int dim>
  void
  Bonds<dim>::pack(std::vector<double> &bonds, std::vector<double> &history) const
  {
    bonds.clear();
    history.clear();
    for (unsigned int t = 0; t < groups.size(); ++t)
      {
        const Group &g = groups[t];
        for (std::size_t b = 0; b < g.first.size(); ++b)
          bonds.insert(bonds.end(), {double(g.first[b]), double(g.second[b]), double(t), g.rest_length[b]});
        history.insert(history.end(), g.history.begin(), g.history.end());
      }
  }

  template <int dim>
  void
  Bonds<dim>::unpack(const std::vector<double> &bonds, const std::vector<double> &history, const std::size_t n_particles)
  {
    groups.assign(bond_types.size(), Group());
    bonded_to.assign(n_particles, {});
    std::size_t read = 0;
    for (std::size_t b = 0; b + 3 < bonds.size(); b += 4)
      {
        const unsigned int t = static_cast<unsigned int>(bonds[b + 2]);
        require_input(t < bond_types.size(), "the checkpoint's bonds name a bond type this scene does not have");
        add(static_cast<unsigned int>(bonds[b]), static_cast<unsigned int>(bonds[b + 1]), t, bonds[b + 3]);
        const unsigned int n_state = bond_types[t].law->n_state();
        require_input(read + n_state <= history.size(), "the checkpoint's bond histories do not match its bonds");
        std::copy_n(history.begin() + read, n_state, groups[t].history.end() - n_state);
        read += n_state;
      }
  }

  template <int dim>
  void
  Bonds<dim>::restore_account(const std::size_t n_made, const double dissipated_so_far, const double released_so_far,
                              std::vector<BrokenBond<dim>> broken)
  {
    made         = n_made;
    dissipated   = dissipated_so_far;
    released     = released_so_far;
    broken_bonds = std::move(broken);
  }

  template class Bonds<2>;
  template class Bonds<3>;
} // namespace ember::bpm
