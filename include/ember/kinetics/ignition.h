#pragma once

#include <vector>

namespace ember
{
  /**
   * When and where a run ignited (fields::ignition). Chemistry detects it at
   * the end of each step; an integrator that stops itself at the crossing
   * (the monolithic thermal-chemical system) reports the time it found, and
   * chemistry then names the place.
   */
  struct IgnitionRecord
  {
    /** Ignition time (s); negative: not ignited. */
    double time = -1;
    /** Coordinates of the hottest point at ignition. */
    std::vector<double> location;
    /** A crossing found by an integrator within the last step (s); negative: none. */
    double crossing_found = -1;

    bool
    happened() const
    {
      return time >= 0;
    }
  };
} // namespace ember
