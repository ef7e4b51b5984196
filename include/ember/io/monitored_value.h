#pragma once

#include <string>
#include <utility>

namespace ember
{
  /**
   * One column of time_series.csv: a physics' value at the end of a step, with
   * its unit ("1" for a pure number). A state (a temperature, an energy) also
   * goes into summary.json's results under its name; a counter (sub-steps,
   * solver iterations) is a running total the time series turns into the
   * count since its previous row, and summary.json has its total elsewhere.
   */
  struct MonitoredValue
  {
    enum class Kind
    {
      state,
      counter
    };

    MonitoredValue(std::string name, const double value, std::string unit, const Kind kind = Kind::state)
      : name(std::move(name))
      , value(value)
      , unit(std::move(unit))
      , kind(kind)
    {}

    std::string name;
    double      value;
    std::string unit;
    Kind        kind;
  };
} // namespace ember
