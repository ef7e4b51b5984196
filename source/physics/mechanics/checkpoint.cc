// What explicit dynamics keeps in a checkpoint, and how it reads it back.

#include <ember/base/input_error.h>
#include <ember/discretization/kernel_cuts.h>
#include <ember/discretization/nodal_integration.h>
#include <ember/io/state_archive.h>
#include <ember/physics/mechanics/mechanics.h>
#include <ember/physics/mechanics/particle_plane_contact.h>
#include <ember/physics/mechanics/piece_contact.h>

#include <algorithm>
#include <array>
#include <string>
#include <utility>
#include <vector>

namespace ember
{
  template <int dim>
  template <class Self>
  auto
  Mechanics<dim>::checkpointed_vectors(Self &self)
  {
    // Self is Mechanics or const Mechanics: the pointers follow its constness.
    std::vector<std::pair<std::string, decltype(&self.u[0])>> vectors;
    for (unsigned int c = 0; c < dim; ++c)
      {
        const std::string component = std::to_string(c);
        vectors.emplace_back("u" + component, &self.u[c]);
        vectors.emplace_back("v" + component, &self.v[c]);
        vectors.emplace_back("f" + component, &self.f[c]);
        vectors.emplace_back("boundary force" + component, &self.f_boundary[c]);
      }
    return vectors;
  }

  template <int dim>
  template <class Self>
  auto
  Mechanics<dim>::running_numbers(Self &self)
  {
    return std::array<decltype(&self.time_now), 16>{{&self.time_now,
                                                     &self.stable_step,
                                                     &self.smallest_step,
                                                     &self.initial_stable_step,
                                                     &self.max_plastic_strain,
                                                     &self.max_energy_error,
                                                     &self.max_contact_penetration,
                                                     &self.last_output_time,
                                                     &self.energy.kinetic,
                                                     &self.energy.stored,
                                                     &self.energy.dissipated,
                                                     &self.energy.external_work,
                                                     &self.step_calibration,
                                                     &self.last_spacing_bound,
                                                     &self.estimated_spacing_bound,
                                                     &self.last_wave_bound}};
  }

  template <int dim>
  void
  Mechanics<dim>::save_state(StateArchive &archive) const
  {
    const std::string key = name() + "/";
    for (const auto &[entry, values] : checkpointed_vectors(*this))
      archive.put_values(key + entry, *values);
    archive.put_values(key + "material state", material_state.data);
    archive.put_values(key + "stabilization state", stabilization_state.data);
    archive.put_values(key + "dissipated heat", dissipated_heat.data);
    archive.put_records(key + "points", std::vector<MechanicsPoint>(points.begin(), points.end()));

    std::vector<double> carried;
    for (const auto &face : face_displacement)
      for (const auto &g : face)
        for (unsigned int c = 0; c < dim; ++c)
          carried.push_back(g[c]);
    archive.put_values(key + "face displacement", carried);

    std::vector<double> running;
    for (const double *number : running_numbers(*this))
      running.push_back(*number);
    archive.put_values(key + "running", running);
    archive.put_count(key + "substeps", n_substeps);
    archive.put_count(key + "eigenvalue estimates", n_eigenvalue_estimates);
    archive.put_count(key + "substeps since estimate", substeps_since_estimate);
    archive.put_value(key + "initial energy", energy.initial_total);
    if (particle_contact)
      archive.put_value(key + "particle contact penetration", particle_contact->deepest_penetration());
    if (piece_contact)
      archive.put_values(key + "piece contact separated pairs", piece_contact->separated_pairs());
    if (cuts)
      {
        archive.put_values(key + "kernel cuts", cuts->to_values());
        archive.put_values(key + "cut correction", cut_correction.data);
        archive.put_count(key + "kernel cut events", n_kernel_cuts);
        archive.put_count(key + "substeps since separation", substeps_since_separation);
      }
  }

  template <int dim>
  void
  Mechanics<dim>::load_kernel_cuts(const StateArchive &archive, const std::string &key)
  {
    // The cuts, the points' reference corrections and the counts; then the
    // nodal integration rebuilt around the cuts as the run had it (the same
    // rebuild, from the same cut set, keeping set-up's lists of unknowns).
    cuts->restore(archive.get_any_values(key + "kernel cuts"));
    archive.get_values(key + "cut correction", cut_correction.data);
    n_kernel_cuts             = archive.get_count(key + "kernel cut events");
    substeps_since_separation = archive.get_count(key + "substeps since separation");
    if (cuts->n_cut_particles() == 0)
      return;
    rebuild_around_cuts();
    cut_boundary_faces();
  }

  template <int dim>
  void
  Mechanics<dim>::load_state(const StateArchive &archive)
  {
    const std::string key = name() + "/";
    for (const auto &[entry, values] : checkpointed_vectors(*this))
      archive.get_values(key + entry, *values);
    archive.get_values(key + "material state", material_state.data);
    archive.get_values(key + "stabilization state", stabilization_state.data);
    archive.get_values(key + "dissipated heat", dissipated_heat.data);
    std::vector<MechanicsPoint> records(points.size());
    archive.get_records(key + "points", records);
    std::copy(records.begin(), records.end(), points.begin());

    std::size_t n_carried = 0;
    for (const auto &face : face_displacement)
      n_carried += face.size() * dim;
    std::vector<double> carried(n_carried);
    archive.get_values(key + "face displacement", carried);
    auto next = carried.begin();
    for (auto &face : face_displacement)
      for (auto &g : face)
        for (unsigned int c = 0; c < dim; ++c)
          g[c] = *next++;

    const auto          numbers = running_numbers(*this);
    std::vector<double> running(numbers.size());
    archive.get_values(key + "running", running);
    for (std::size_t i = 0; i < numbers.size(); ++i)
      *numbers[i] = running[i];
    n_substeps              = archive.get_count(key + "substeps");
    n_eigenvalue_estimates  = archive.get_count(key + "eigenvalue estimates");
    substeps_since_estimate = archive.get_count(key + "substeps since estimate");
    energy.initial_total = archive.get_value(key + "initial energy");
    // (A checkpoint of a run without particle contact has no record: 0.)
    if (particle_contact && archive.has(key + "particle contact penetration"))
      particle_contact->set_deepest_penetration(archive.get_value(key + "particle contact penetration"));
    // The ghosted displacement the next force evaluation reads.
    communicate_displacement();
    if (cuts)
      load_kernel_cuts(archive, key);
    // After the rebuild around the cuts, whose pieces set_pieces saw as newly
    // separated at the resumed positions. (A checkpoint from before the
    // records has none.)
    if (piece_contact && archive.has(key + "piece contact separated pairs"))
      piece_contact->set_separated_pairs(archive.get_any_values(key + "piece contact separated pairs"));
  }

  template void Mechanics<2>::save_state(StateArchive &) const;
  template void Mechanics<3>::save_state(StateArchive &) const;
  template void Mechanics<2>::load_state(const StateArchive &);
  template void Mechanics<3>::load_state(const StateArchive &);
  template void Mechanics<2>::load_kernel_cuts(const StateArchive &, const std::string &);
  template void Mechanics<3>::load_kernel_cuts(const StateArchive &, const std::string &);
} // namespace ember
