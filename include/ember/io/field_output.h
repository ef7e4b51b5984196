#pragma once

#include <deal.II/base/data_out_base.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace ember
{
  class Scene;
  class StateArchive;
  template <int dim>
  class Domain;
  template <int dim>
  class Physics;
  template <int dim>
  class Basis;

  /**
   * Field output of the enabled physics: parallel VTU with a PVTU record
   * (and a .pvd collection over time), and/or XDMF + HDF5. Each physics adds
   * its own fields; nothing else is written. A basis with particles (CRK)
   * also shows the fields on them: particles_NNNN.pvtu, particles.pvd.
   */
  template <int dim>
  class FieldOutput
  {
  public:
    static void
    declare_parameters(dealii::ParameterHandler &prm);

    /** The formats of Output/Formats; auto decides by dimension and the ranks of @p comm. */
    FieldOutput(const Scene &scene, const std::string &directory, MPI_Comm comm);

    /** Write the fields of @p physics at @p time as output number @p index (@p basis: null without one). */
    void
    write(const Domain<dim> &                               domain,
          const Basis<dim> *                                basis,
          const std::vector<std::unique_ptr<Physics<dim>>> &physics,
          double                                            time,
          unsigned int                                      index);

    /** Keep the series written so far (the .pvd and .xdmf records) in @p archive; read them back. */
    void
    save_state(StateArchive &archive) const;
    void
    load_state(const StateArchive &archive);

  private:
    std::string                               directory;
    bool                                      vtu;
    bool                                      xdmf;
    std::vector<std::pair<double, std::string>> pvd_records;
    std::vector<std::pair<double, std::string>> particle_records;

    /** The particle view of the fields, if @p basis has particles; without a basis, the particles physics own. Whether there were any. */
    bool
    write_particles(const Basis<dim> *basis, const std::vector<std::unique_ptr<Physics<dim>>> &physics,
                    double time, unsigned int index, MPI_Comm comm);
    std::vector<dealii::XDMFEntry>            xdmf_entries;
  };
} // namespace ember
