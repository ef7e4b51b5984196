// What explicit dynamics keeps in a checkpoint, and how it reads it back.

#include <ember/io/state_archive.h>
#include <ember/physics/mechanics/mechanics.h>

#include <algorithm>

namespace ember
{
  namespace
  {
    /** The running numbers of a run, in the order save and load agree on. */
    constexpr unsigned int n_running_numbers = 13;
  } // namespace

  template <int dim>
  void
  Mechanics<dim>::save_state(StateArchive &archive) const
  {
    const std::string key = name() + "/";
    for (unsigned int c = 0; c < dim; ++c)
      {
        const std::string component = std::to_string(c);
        archive.put_values(key + "u" + component, u[c]);
        archive.put_values(key + "v" + component, v[c]);
        archive.put_values(key + "f" + component, f[c]);
        archive.put_values(key + "boundary force" + component, f_boundary[c]);
      }
    archive.put_values(key + "material state", material_state.data);
    archive.put_values(key + "dissipated heat", dissipated_heat.data);
    archive.put_records(key + "points", std::vector<MechanicsPoint>(points.begin(), points.end()));

    std::vector<double> carried;
    for (const auto &face : face_displacement)
      for (const auto &g : face)
        for (unsigned int c = 0; c < dim; ++c)
          carried.push_back(g[c]);
    archive.put_values(key + "face displacement", carried);

    const std::vector<double> running{time_now,
                                      stable_step,
                                      smallest_step,
                                      initial_stable_step,
                                      double(n_substeps),
                                      max_plastic_strain,
                                      max_energy_error,
                                      max_contact_penetration,
                                      last_output_time,
                                      energy.kinetic,
                                      energy.stored,
                                      energy.dissipated,
                                      energy.external_work};
    static_assert(n_running_numbers == 13, "save and load keep the same running numbers");
    archive.put_values(key + "running", running);
    archive.put_value(key + "initial energy", energy.initial_total);
  }

  template <int dim>
  void
  Mechanics<dim>::load_state(const StateArchive &archive)
  {
    const std::string key = name() + "/";
    for (unsigned int c = 0; c < dim; ++c)
      {
        const std::string component = std::to_string(c);
        archive.get_values(key + "u" + component, u[c]);
        archive.get_values(key + "v" + component, v[c]);
        archive.get_values(key + "f" + component, f[c]);
        archive.get_values(key + "boundary force" + component, f_boundary[c]);
      }
    archive.get_values(key + "material state", material_state.data);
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

    std::vector<double> running(n_running_numbers);
    archive.get_values(key + "running", running);
    time_now                = running[0];
    stable_step             = running[1];
    smallest_step           = running[2];
    initial_stable_step     = running[3];
    n_substeps              = static_cast<unsigned long>(running[4]);
    max_plastic_strain      = running[5];
    max_energy_error        = running[6];
    max_contact_penetration = running[7];
    last_output_time        = running[8];
    energy.kinetic          = running[9];
    energy.stored           = running[10];
    energy.dissipated       = running[11];
    energy.external_work    = running[12];
    energy.initial_total    = archive.get_value(key + "initial energy");
    // The ghosted displacement the next force evaluation reads.
    communicate_displacement();
  }

  template void Mechanics<2>::save_state(StateArchive &) const;
  template void Mechanics<3>::save_state(StateArchive &) const;
  template void Mechanics<2>::load_state(const StateArchive &);
  template void Mechanics<3>::load_state(const StateArchive &);
} // namespace ember
