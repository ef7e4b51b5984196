#include <boost/archive/binary_iarchive.hpp>
#include <boost/archive/binary_oarchive.hpp>
#include <boost/serialization/vector.hpp>

#include <deal.II/base/data_out_base.h>
#include <deal.II/numerics/data_out.h>

#include <ember/base/patterns.h>
#include <ember/base/scene.h>
#include <ember/geometry/domain.h>
#include <ember/discretization/basis.h>
#include <ember/base/input_error.h>
#include <ember/io/field_output.h>
#include <ember/io/state_archive.h>
#include <ember/io/particle_output.h>
#include <ember/physics/physics.h>

#include <algorithm>
#include <fstream>
#include <sstream>

namespace ember
{
  template <int dim>
  void
  FieldOutput<dim>::declare_parameters(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Output");
    prm.declare_entry("Directory",
                      "",
                      dealii::Patterns::DirectoryName(),
                      "Folder for the run's results; empty: output/<scene name> in the current "
                      "folder. The command line's --output-dir takes precedence.");
    prm.declare_entry("Formats",
                      "auto",
                      dealii::Patterns::MultipleSelection("auto|vtu|xdmf|none"),
                      "Field output formats: vtu (parallel VTU + PVTU + PVD: one file a rank and step), "
                      "xdmf (XDMF + HDF5: one file a step, written in parallel), none; auto: xdmf for "
                      "3d or parallel runs, vtu for 2d on one rank. Particles (CRK) are written as VTU "
                      "whenever fields are.");
    prm.declare_entry("Interval",
                      "0",
                      dealii::Patterns::Integer(0),
                      "Write fields every this many time steps; 0: only the initial and final state.");
    prm.declare_entry("Monitor points",
                      "",
                      Patterns::points(),
                      "Points whose values go into time_series.csv and summary.json, as coordinate "
                      "lists separated by ';', e.g. '0.5, 0.5; 0.25, 0.75' (reference coordinates "
                      "for mechanics, which also reports the equivalent plastic strain eps_p there "
                      "when the material is plastic).");
    prm.leave_subsection();
  }

  template <int dim>
  FieldOutput<dim>::FieldOutput(const Scene &scene, const std::string &directory, MPI_Comm comm)
    : directory(directory)
  {
    const auto formats = scene.get_list("Output/Formats");
    const auto chosen  = [&](const char *format) {
      return std::find(formats.begin(), formats.end(), format) != formats.end();
    };
    if ((chosen("auto") || chosen("none")) && formats.size() > 1)
      scene.fail("Output/Formats", "auto and none stand alone; list vtu and xdmf to have both");
    if (chosen("auto"))
      {
        // Large runs: one HDF5 file a step instead of a VTU file a rank and step.
        xdmf = dim == 3 || dealii::Utilities::MPI::n_mpi_processes(comm) > 1;
        vtu  = !xdmf;
        return;
      }
    vtu  = chosen("vtu");
    xdmf = chosen("xdmf");
  }

  template <int dim>
  void
  FieldOutput<dim>::write(const Domain<dim> &                               domain,
                          const Basis<dim> *                                basis,
                          const std::vector<std::unique_ptr<Physics<dim>>> &physics,
                          const double                                      time,
                          const unsigned int                                index)
  {
    if (!vtu && !xdmf)
      return;
    const MPI_Comm comm = domain.communicator();
    // Particles of their own (a bonded particle model) and no basis: the
    // mesh carries nothing to show.
    if (write_particles(basis, physics, time, index, comm) && basis == nullptr)
      return;
    dealii::DataOut<dim> data_out;
    data_out.attach_triangulation(domain.triangulation());
    for (const auto &p : physics)
      p->add_output(data_out);

    // Which rank owns each cell, for looking at the partition.
    dealii::Vector<float> subdomain(domain.triangulation().n_active_cells());
    for (auto &s : subdomain)
      s = domain.triangulation().locally_owned_subdomain();
    data_out.add_data_vector(subdomain, "subdomain");
    data_out.build_patches();

    if (vtu)
      {
        dealii::DataOutBase::VtkFlags flags;
        flags.time = time;
        data_out.set_flags(flags);
        const std::string record =
          data_out.write_vtu_with_pvtu_record(directory + "/", "fields", index, comm, 4);
        pvd_records.emplace_back(time, record);
        if (dealii::Utilities::MPI::this_mpi_process(comm) == 0)
          {
            std::ofstream pvd(directory + "/fields.pvd");
            dealii::DataOutBase::write_pvd_record(pvd, pvd_records);
          }
      }
    if (xdmf)
      {
        const std::string h5 = "fields_" + dealii::Utilities::int_to_string(index, 4) + ".h5";
        dealii::DataOutBase::DataOutFilterFlags filter_flags(true, true);
        dealii::DataOutBase::DataOutFilter      filter(filter_flags);
        data_out.write_filtered_data(filter);
        data_out.write_hdf5_parallel(filter, directory + "/" + h5, comm);
        xdmf_entries.push_back(data_out.create_xdmf_entry(filter, h5, time, comm));
        data_out.write_xdmf_file(xdmf_entries, directory + "/fields.xdmf", comm);
      }
  }

  template <int dim>
  bool
  FieldOutput<dim>::write_particles(const Basis<dim> *                                basis,
                                    const std::vector<std::unique_ptr<Physics<dim>>> &physics,
                                    const double                                      time,
                                    const unsigned int                                index,
                                    MPI_Comm                                          comm)
  {
    ParticleOutput<dim> particles;
    if (basis != nullptr)
      {
        NamedCoefficients fields;
        for (const auto &p : physics)
          p->add_particle_fields(fields);
        basis->add_particles(particles, fields);
      }
    else
      for (const auto &p : physics)
        p->add_own_particles(particles);
    if (!particles.has_particles())
      return false;
    particle_records.emplace_back(time, particles.write(directory, index, time, comm));
    if (dealii::Utilities::MPI::this_mpi_process(comm) == 0)
      {
        std::ofstream pvd(directory + "/particles.pvd");
        dealii::DataOutBase::write_pvd_record(pvd, particle_records);
      }
    return true;
  }

  namespace
  {
    void
    put_records(StateArchive &archive, const std::string &key, const std::vector<std::pair<double, std::string>> &r)
    {
      std::vector<double>      times;
      std::vector<std::string> files;
      for (const auto &[time, file] : r)
        {
          times.push_back(time);
          files.push_back(file);
        }
      archive.put_values(key + " times", times);
      archive.put_texts(key + " files", files);
    }

    std::vector<std::pair<double, std::string>>
    get_records(const StateArchive &archive, const std::string &key)
    {
      const auto times = archive.get_any_values(key + " times");
      const auto files = archive.get_texts(key + " files");
      require_input(times.size() == files.size(), "checkpoint: the output records '" + key + "' are corrupted");
      std::vector<std::pair<double, std::string>> r;
      for (std::size_t i = 0; i < times.size(); ++i)
        r.emplace_back(times[i], files[i]);
      return r;
    }
  } // namespace

  template <int dim>
  void
  FieldOutput<dim>::save_state(StateArchive &archive) const
  {
    put_records(archive, "output/fields", pvd_records);
    put_records(archive, "output/particles", particle_records);
    std::ostringstream              xdmf_bytes;
    boost::archive::binary_oarchive out(xdmf_bytes);
    out << xdmf_entries;
    archive.put_texts("output/xdmf entries", {xdmf_bytes.str()});
  }

  template <int dim>
  void
  FieldOutput<dim>::load_state(const StateArchive &archive)
  {
    pvd_records      = get_records(archive, "output/fields");
    particle_records = get_records(archive, "output/particles");
    const auto                      xdmf_bytes = archive.get_texts("output/xdmf entries");
    require_input(xdmf_bytes.size() == 1, "checkpoint: the XDMF records are corrupted");
    std::istringstream              in_bytes(xdmf_bytes[0]);
    boost::archive::binary_iarchive in(in_bytes);
    in >> xdmf_entries;
  }

  template class FieldOutput<2>;
  template class FieldOutput<3>;
} // namespace ember
