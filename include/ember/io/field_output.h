#pragma once

#include <deal.II/base/data_out_base.h>
#include <deal.II/base/parameter_handler.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace ember
{
  class Scene;
  template <int dim>
  class Domain;
  template <int dim>
  class Physics;

  /**
   * Field output of the enabled physics: parallel VTU with a PVTU record
   * (and a .pvd collection over time), and/or XDMF + HDF5. Each physics adds
   * its own fields; nothing else is written.
   */
  template <int dim>
  class FieldOutput
  {
  public:
    static void
    declare_parameters(dealii::ParameterHandler &prm);

    FieldOutput(const Scene &scene, const std::string &directory);

    /** Write the fields of @p physics at @p time as output number @p index. */
    void
    write(const Domain<dim> &                               domain,
          const std::vector<std::unique_ptr<Physics<dim>>> &physics,
          double                                            time,
          unsigned int                                      index);

  private:
    std::string                               directory;
    bool                                      vtu;
    bool                                      xdmf;
    std::vector<std::pair<double, std::string>> pvd_records;
    std::vector<dealii::XDMFEntry>            xdmf_entries;
  };
} // namespace ember
