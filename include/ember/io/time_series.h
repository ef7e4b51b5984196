#pragma once

#include <deal.II/base/parameter_handler.h>

#include <ember/io/monitored_value.h>

#include <fstream>
#include <string>
#include <utility>
#include <vector>

namespace ember
{
  class Scene;
  class StateArchive;

  /**
   * time_series.csv, the statistics file: one row per recorded step with the
   * time, the step size and every monitored value of the enabled physics
   * (point values, minimum, maximum, mean; counters as the count since the
   * previous row). The header, written with the first row, gives each
   * column's unit: "time [s]", "kinetic_energy [J]".
   */
  class TimeSeries
  {
  public:
    static void
    declare_parameters(dealii::ParameterHandler &prm);

    /** Only the process with @p writer true opens and writes the file. */
    TimeSeries(const Scene &scene, const std::string &filename, bool writer);

    /** Whether step @p step is to be recorded (all ranks agree). */
    bool
    wanted(unsigned int step) const;

    /** The row of step @p step, at @p time after a step of @p dt (0 for the initial row). */
    void
    add(unsigned int step, double time, double dt, const std::vector<MonitoredValue> &values);

    /**
     * Go on from @p earlier, the copy of the file a checkpoint kept ("":
     * none): its rows stay, the resumed run's rows follow them.
     */
    void
    continue_from(const std::string &earlier);
    /** The counters at the last row, kept in a checkpoint and read back. */
    void
    save_state(StateArchive &archive) const;
    void
    load_state(const StateArchive &archive);
    /** The file (complete up to the last row written). */
    const std::string &
    file_name() const;

  private:
    unsigned int  interval;
    bool          writer;
    std::string   filename;
    std::ofstream file;
    /** The counters' values at the previous row. */
    std::vector<double> previous_counts;
  };
} // namespace ember
