#include <ember/base/input_error.h>
#include <ember/io/particle_output.h>

namespace ember
{
  template <int dim>
  void
  ParticleOutput<dim>::set_positions(const std::vector<dealii::Point<dim>> &points)
  {
    positions     = points;
    positions_set = true;
  }

  template <int dim>
  void
  ParticleOutput<dim>::add_field(const std::string &name, const std::vector<double> &values)
  {
    if (values.size() != positions.size())
      throw RunError("particle output: field '" + name + "' has " + std::to_string(values.size()) +
                     " values for " + std::to_string(positions.size()) + " particles");
    names.push_back(name);
    fields.push_back(values);
  }

  template <int dim>
  bool
  ParticleOutput<dim>::has_particles() const
  {
    return positions_set;
  }

  template <int dim>
  const std::vector<dealii::Point<dim>> &
  ParticleOutput<dim>::particle_positions() const
  {
    return positions;
  }

  template <int dim>
  const std::vector<double> &
  ParticleOutput<dim>::field(const std::string &name) const
  {
    for (unsigned int f = 0; f < names.size(); ++f)
      if (names[f] == name)
        return fields[f];
    throw RunError("particle output: no field '" + name + "'");
  }

  template <int dim>
  std::string
  ParticleOutput<dim>::write(const std::string &directory, const unsigned int index, const double time, MPI_Comm comm)
  {
    patches.assign(positions.size(), dealii::DataOutBase::Patch<0, dim>());
    for (unsigned int p = 0; p < positions.size(); ++p)
      {
        patches[p].vertices[0] = positions[p];
        patches[p].patch_index = p;
        patches[p].data.reinit(fields.size(), 1);
        for (unsigned int f = 0; f < fields.size(); ++f)
          patches[p].data(f, 0) = fields[f][p];
      }
    dealii::DataOutBase::VtkFlags flags;
    flags.time = time;
    this->set_flags(flags);
    return this->write_vtu_with_pvtu_record(directory + "/", "particles", index, comm, 4);
  }

  template <int dim>
  const std::vector<dealii::DataOutBase::Patch<0, dim>> &
  ParticleOutput<dim>::get_patches() const
  {
    return patches;
  }

  template <int dim>
  std::vector<std::string>
  ParticleOutput<dim>::get_dataset_names() const
  {
    return names;
  }

  template class ParticleOutput<2>;
  template class ParticleOutput<3>;
} // namespace ember
