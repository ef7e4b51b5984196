#pragma once

#include <deal.II/base/parameter_handler.h>

#include <fstream>
#include <string>
#include <utility>
#include <vector>

namespace ember
{
  class Scene;

  /**
   * time_series.csv: one row per recorded step with the time and every
   * monitored value of the enabled physics (point values, minimum, maximum,
   * mean). The header is written with the first row, from its names.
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

    void
    add(unsigned int step, double time, const std::vector<std::pair<std::string, double>> &values);

  private:
    unsigned int  interval;
    bool          writer;
    std::string   filename;
    std::ofstream file;
  };
} // namespace ember
