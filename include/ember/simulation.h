#pragma once

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/function.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/timer.h>

#include <ember/base/json_writer.h>
#include <ember/io/monitored_value.h>
#include <ember/simulation/run_options.h>
#include <ember/verification/error_norms.h>

#include <memory>
#include <string>
#include <vector>

namespace ember
{
  class Scene;
  class FieldStore;
  class MaterialDescription;
  template <int dim>
  class Domain;
  template <int dim>
  class Discretization;
  template <int dim>
  class Physics;
  template <int dim>
  class Coupling;
  template <int dim>
  class TimeScheme;
  template <int dim>
  class Probes;
  template <int dim>
  class EnergyBalance;
  template <int dim>
  struct SimulationContext;
  template <int dim>
  class FieldOutput;
  class TimeSeries;
  class CheckpointWriter;
  class CheckpointReader;
  class StateArchive;

  /** What one run of a scene differs in from the next (a cycle of a refinement study). */
  struct RunSettings
  {
    /** Refinements beyond Geometry/Global refinement. */
    unsigned int extra_refinements = 0;
    /** The step of the clock (s). */
    double time_step = 0;
    /** Whether this run writes fields and the time series. */
    bool writes_output = true;
    /** Whether the screen shows progress. */
    bool shows_progress = true;
    /** Whether the log shows the couplings, fields and time scheme (a study shows them once). */
    bool shows_data_flow = true;
    /** Whether the run writes the checkpoints the scene asks for (a study's runs do not). */
    bool writes_checkpoints = false;
    /** The checkpoint the run goes on from; null: from the start time. */
    const CheckpointReader *resume = nullptr;
  };

  /**
   * One run of a scene on one mesh: builds the mesh, the material, the
   * enabled physics, the one basis they share, the field store, the
   * couplings and the time scheme (setup()), runs steady or over the clock
   * (run()), and reports (results(), errors()).
   */
  template <int dim>
  class Simulation
  {
  public:
    Simulation(const Scene &               scene,
               MPI_Comm                    comm,
               dealii::ConditionalOStream &log,
               dealii::TimerOutput &       timer,
               const std::string &         directory,
               const RunSettings &         settings);
    ~Simulation();

    void
    setup();
    void
    run();

    /**
     * end_time, time_steps, and every physics' and coupling's results and
     * monitored values, into @p results (a check that fails throws, and what
     * was written before it stays for summary.json).
     */
    void
    write_results(JsonValue &results) const;
    /** Checkpoints written, their size and time (null when the run writes none), for summary.json. */
    JsonValue
    checkpoint_statistics() const;
    /** Whether shape data are kept, the megabytes each rank keeps, and the cells evaluated, for summary.json. */
    JsonValue
    shape_data_statistics() const;
    /** The couplings, the fields with their providers and readers, and the time scheme, for summary.json. */
    JsonValue
    data_flow() const;
    /** Errors of @p verified's primary field against @p exact at the end time. */
    ErrorNorms
    errors(dealii::Function<dim> &exact, const std::string &verified) const;

    const Domain<dim> &
    domain() const;
    /** The unknowns of @p physics (all physics: ""). */
    unsigned long
    n_unknowns(const std::string &physics = "") const;
    /** Whether the time scheme is transient. */
    bool
    is_transient() const;
    double
    end_time() const;
    bool
    stopped_by_physics() const;

  private:
    const Scene &               scene;
    MPI_Comm                    comm;
    dealii::ConditionalOStream &log;
    dealii::TimerOutput &       timer;
    std::string                 directory;
    RunSettings                 settings;

    std::unique_ptr<Domain<dim>>                 mesh;
    std::unique_ptr<MaterialDescription>         material;
    std::unique_ptr<Discretization<dim>>         discretization;
    std::unique_ptr<FieldStore>                  fields;
    std::unique_ptr<SimulationContext<dim>>      coupling_context;
    std::vector<std::unique_ptr<Physics<dim>>>   physics;
    std::vector<std::unique_ptr<Coupling<dim>>>  couplings;
    std::unique_ptr<TimeScheme<dim>>             scheme;
    std::unique_ptr<Probes<dim>>                 probes;
    std::unique_ptr<EnergyBalance<dim>>          energy_balance;
    std::unique_ptr<FieldOutput<dim>>            output;
    std::unique_ptr<TimeSeries>                  series;
    std::unique_ptr<CheckpointWriter>            checkpoints;

    double       time     = 0;
    /** The size of the last step taken, 0 before the first (time_series.csv). */
    double       last_dt  = 0;
    unsigned int steps    = 0;
    /** Field outputs written (the next one's number). */
    unsigned int n_outputs = 0;
    bool         stopped  = false;

    void
    create_physics();
    void
    build_discretization();
    void
    connect();
    void
    print_data_flow() const;
    void
    run_steady();
    void
    run_clock();
    /** The physics, couplings and basis of the run: a checkpoint must be of the same. */
    std::vector<std::string>
    what_runs() const;
    /** Everything the run evolves, this rank's share, for a checkpoint. */
    StateArchive
    save_state();
    /** The checkpoint of this step into <output>/checkpoint. */
    void
    write_checkpoint();
    /** Go on from settings.resume's state (every physics initialized at the start time). */
    void
    resume_from(const CheckpointReader &checkpoint);
    /** Monitored values into time_series.csv at step @p step. */
    void
    record(unsigned int step) const;
    /** Fields as output number @p index. */
    void
    write_output(unsigned int index) const;
    std::vector<MonitoredValue>
    monitored_values() const;
  };

  /**
   * Run a scene once, with the header, output and summary.json of a run.
   * Errors are thrown (InputError, RunError) after summary.json records them.
   */
  template <int dim>
  RunOutcome
  run_scene(const Scene &scene, const RunOptions &options, MPI_Comm mpi_communicator);
} // namespace ember
