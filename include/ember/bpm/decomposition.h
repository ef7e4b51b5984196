#pragma once

#include <deal.II/base/mpi.h>

#include <ember/bpm/particles.h>

#include <vector>

namespace ember::bpm
{
  template <int dim>
  class Bonds;

  /**
   * How the particles are shared among MPI ranks: slabs across the longest
   * extent of the initial aggregate, cut where each holds as many particles.
   * A rank owns the particles in its slab and holds, as ghosts, copies of
   * its neighbours' particles within a width of its slab (all that its
   * particles' bonds and contacts can reach until the ghosts are made
   * again). Particles that cross a cut move to the next rank with their
   * bonds when the neighbour list is rebuilt.
   */
  template <int dim>
  class Decomposition
  {
  public:
    explicit Decomposition(MPI_Comm comm);

    /** Cut the slabs for @p all, the complete aggregate (every rank holds it). */
    void
    cut(const Particles<dim> &all);

    /** The rank whose slab holds @p x. */
    unsigned int
    owner(const dealii::Tensor<1, dim> &x) const;

    /** Keep only the particles of the complete set @p all that this rank owns. */
    void
    keep_owned(Particles<dim> &all) const;

    /** Hand the owned particles that left this rank's slab, with their bonds, to their owners; ghosts must be gone. */
    void
    migrate(Particles<dim> &particles, Bonds<dim> &bonds) const;

    /** Append as ghosts the neighbours' particles within @p width of this rank's slab. */
    void
    make_ghosts(Particles<dim> &particles, double width);

    /** Refresh the ghosts' positions and velocities from their owners (every step). */
    void
    update_ghosts(Particles<dim> &particles) const;

    MPI_Comm
    communicator() const
    {
      return comm;
    }
    unsigned int
    n_ranks() const
    {
      return size;
    }
    /** The axis across which the slabs are cut. */
    unsigned int
    cut_axis() const
    {
      return axis;
    }

  private:
    /** What this rank sends to one neighbour every step, and where that neighbour's ghosts sit here. */
    struct Exchange
    {
      unsigned int              rank;
      std::vector<unsigned int> send;
      std::size_t               first_ghost = 0, n_ghosts = 0;
      /** The messages' buffers, kept from step to step. */
      mutable std::vector<double> outgoing, incoming;
    };

    MPI_Comm                  comm;
    unsigned int              rank, size;
    unsigned int              axis = 0;
    std::vector<double>       cuts;
    std::vector<Exchange>     exchanges;
  };
} // namespace ember::bpm
