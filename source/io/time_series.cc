#include <ember/base/scene.h>
#include <ember/io/state_archive.h>
#include <ember/io/time_series.h>

#include <filesystem>

#include <iomanip>

namespace ember
{
  void
  TimeSeries::declare_parameters(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Output");
    prm.declare_entry("Time series interval",
                      "1",
                      dealii::Patterns::Integer(0),
                      "Record monitored values in time_series.csv every this many steps; 0: never.");
    prm.leave_subsection();
  }

  TimeSeries::TimeSeries(const Scene &scene, const std::string &filename, const bool writer)
    : interval(scene.get_integer("Output/Time series interval"))
    , writer(writer)
    , filename(filename)
  {}

  bool
  TimeSeries::wanted(const unsigned int step) const
  {
    return interval > 0 && step % interval == 0;
  }

  void
  TimeSeries::add(const unsigned int                 step,
                  const double                       time,
                  const double                       dt,
                  const std::vector<MonitoredValue> &values)
  {
    if (!writer)
      return;
    if (!file.is_open())
      {
        file.open(filename);
        file << "step,time [s],dt [s]";
        for (const auto &v : values)
          file << ',' << v.name << " [" << v.unit << ']';
        file << '\n';
        previous_counts.assign(values.size(), 0.0);
      }
    file << step << ',' << std::setprecision(12) << time << ',' << dt;
    for (std::size_t i = 0; i < values.size(); ++i)
      if (values[i].kind == MonitoredValue::Kind::counter)
        {
          file << ',' << values[i].value - previous_counts[i];
          previous_counts[i] = values[i].value;
        }
      else
        file << ',' << values[i].value;
    file << std::endl;
  }

  void
  TimeSeries::continue_from(const std::string &earlier)
  {
    if (!writer || earlier.empty())
      return;
    std::error_code not_there;
    if (!std::filesystem::equivalent(earlier, filename, not_there))
      std::filesystem::copy_file(earlier, filename, std::filesystem::copy_options::overwrite_existing);
    file.open(filename, std::ios::app);
  }

  void
  TimeSeries::save_state(StateArchive &archive) const
  {
    archive.put_values("time series/previous counts", previous_counts);
  }

  void
  TimeSeries::load_state(const StateArchive &archive)
  {
    previous_counts = archive.get_any_values("time series/previous counts");
  }

  const std::string &
  TimeSeries::file_name() const
  {
    return filename;
  }
} // namespace ember
