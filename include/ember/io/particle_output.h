#pragma once

#include <deal.II/base/data_out_base.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/point.h>
#include <deal.II/lac/petsc_vector.h>

#include <string>
#include <utility>
#include <vector>

namespace ember
{
  /** Named (ghosted) coefficient vectors: the fields physics show on a basis' particles. */
  using NamedCoefficients = std::vector<std::pair<std::string, const dealii::PETScWrappers::MPI::Vector *>>;

  /**
   * A particle cloud for deal.II's writers: each particle a patch of
   * dimension 0 with its scalar fields, written as compressed binary VTU
   * pieces (one a rank) with a PVTU record, as the fields are. The basis sets
   * the particles and their fields; FieldOutput writes them and keeps the
   * particles.pvd series.
   */
  template <int dim>
  class ParticleOutput : public dealii::DataOutInterface<0, dim>
  {
  public:
    /** The particles this rank writes (it owns them), before any field. */
    void
    set_positions(const std::vector<dealii::Point<dim>> &positions);

    /** One value a particle, in set_positions' order. */
    void
    add_field(const std::string &name, const std::vector<double> &values);

    /** Whether the basis set any particles (a mesh basis has none). */
    bool
    has_particles() const;

    const std::vector<dealii::Point<dim>> &
    particle_positions() const;
    /** The values of field @p name (a RunError if there is none). */
    const std::vector<double> &
    field(const std::string &name) const;

    /** particles_NNNN.pvtu (returned) and its pieces in @p directory, with the time. */
    std::string
    write(const std::string &directory, unsigned int index, double time, MPI_Comm comm);

  private:
    const std::vector<dealii::DataOutBase::Patch<0, dim>> &
    get_patches() const override;
    std::vector<std::string>
    get_dataset_names() const override;

    bool                                            positions_set = false;
    std::vector<dealii::Point<dim>>                 positions;
    std::vector<std::string>                        names;
    std::vector<std::vector<double>>                fields;
    std::vector<dealii::DataOutBase::Patch<0, dim>> patches;
  };
} // namespace ember
