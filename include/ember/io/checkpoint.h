#pragma once

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <ember/base/json_writer.h>

#include <chrono>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace ember
{
  class Scene;
  class StateArchive;

  /**
   * Throw InputError with the message of the lowest rank that has one ("":
   * none), on every rank: a checkpoint that one rank finds unfit is refused
   * by all, and none is left waiting in a collective call.
   */
  void
  refuse_together(const std::string &message, MPI_Comm comm);

  /**
   * What a checkpoint folder's manifest.txt says: the run it continues (Ember
   * version, dimension, ranks, the scene's folder and --set overrides), where
   * it stands (step, time), and the size and checksum of every file in it.
   */
  struct CheckpointManifest
  {
    struct FileRecord
    {
      unsigned long size     = 0;
      unsigned long checksum = 0;
    };

    std::string                       ember_version;
    unsigned int                      dimension = 0;
    unsigned int                      ranks     = 0;
    unsigned long                     step      = 0;
    double                            time      = 0;
    /** Where the scene's relative paths (a mesh file) start: the folder of the scene as first given. */
    std::string                       scene_folder;
    std::vector<std::string>          overrides;
    std::map<std::string, FileRecord> files;

    /** The name of rank @p rank's state file ("rank-0001.bin"). */
    static std::string
    rank_file(unsigned int rank);
  };

  /**
   * Writes a run's checkpoints into <output>/checkpoint when Output/Checkpoint
   * interval (steps) or Output/Checkpoint wall interval (minutes) says so. A
   * new checkpoint is written whole into checkpoint.new and only then
   * replaces the previous one, so a run killed while writing keeps a
   * complete checkpoint (checkpoint, or checkpoint.old in the instant of the
   * swap).
   */
  class CheckpointWriter
  {
  public:
    static void
    declare_parameters(dealii::ParameterHandler &prm);

    CheckpointWriter(const Scene &scene, const std::string &output_directory, unsigned int dim, MPI_Comm comm);

    /** Whether the scene asks for checkpoints at all. */
    bool
    enabled() const;
    /** Whether step @p step is to be checkpointed (all ranks agree). */
    bool
    due(unsigned long step) const;

    /**
     * Write @p state (this rank's) as the checkpoint of step @p step at
     * @p time, with a copy of @p time_series (rank 0; "" if none). Collective.
     */
    void
    write(const StateArchive &state, unsigned long step, double time, const std::string &time_series);

    /** Checkpoints written, their size and the time they took, for summary.json. */
    JsonValue
    statistics() const;

  private:
    const Scene &                         scene;
    std::string                           folder;
    unsigned int                          dim;
    MPI_Comm                              comm;
    unsigned long                         step_interval;
    double                                wall_interval_seconds;
    std::chrono::steady_clock::time_point last_written;
    unsigned long                         n_written  = 0;
    unsigned long                         last_bytes = 0;
    double                                seconds    = 0;
    /**
     * Rank 0's part, once every rank's state is written to checkpoint.new:
     * the scene, the time series and the manifest (last), then the swap.
     * Returns what went wrong ("": nothing), which every rank then reports.
     */
    std::string
    complete_on_root(const std::vector<std::pair<unsigned long, unsigned long>> &rank_records,
                     unsigned long                                              step,
                     double                                                     time,
                     const std::string &                                        time_series);
  };

  /**
   * A checkpoint folder, checked before anything of the run is touched: its
   * manifest, the dimension and rank count against this run's, and the size
   * and checksum of every file; then this rank's state. A folder that fails
   * any check is refused with InputError naming the file and what is wrong
   * (on every rank, with the same message).
   */
  class CheckpointReader
  {
  public:
    CheckpointReader(const std::string &folder, MPI_Comm comm);
    ~CheckpointReader();

    const CheckpointManifest &
    manifest() const;
    const std::string &
    folder() const;
    /** The scene as first given, kept in the checkpoint. */
    std::string
    scene_file() const;
    /** The copy of time_series.csv at the checkpoint ("" if the run kept none). */
    std::string
    time_series_file() const;
    /** This rank's state. */
    const StateArchive &
    state() const;

  private:
    std::string                   path;
    CheckpointManifest            contents;
    std::unique_ptr<StateArchive> rank_state;
  };
} // namespace ember
