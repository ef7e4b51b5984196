#pragma once

#include <array>
#include <chrono>

namespace ember
{
  /**
   * Wall time of each part of the explicit force evaluation, summed over a
   * run: where a sub-step's time goes (Mechanics/Profile force loop). Off,
   * a scope costs one branch; on, two clock reads per cell and part, a few
   * per cent of a cell's work.
   */
  class ForceProfile
  {
  public:
    enum Part
    {
      kinematics,      ///< gather u, F = I + Grad u at the points, F-bar
      material_update, ///< the material model at every point
      stable_step,     ///< smallest principal stretch and the CFL step at every point
      bulk_viscosity,  ///< the artificial viscous pressure
      internal_force,  ///< int P : Grad w and its scatter to the unknowns
      boundary_forces, ///< tractions, wall contact, penalties
      communication,   ///< ghost exchange of u and the sum of the forces over the ranks
      n_parts
    };

    static constexpr std::array<const char *, n_parts> names = {
      {"kinematics", "material_update", "stable_step", "bulk_viscosity", "internal_force", "boundary_forces",
       "communication"}};

    /** Adds the time from construction to destruction to one part, if profiling. */
    class Scope
    {
    public:
      Scope(ForceProfile &profile, const Part part)
        : profile(profile.enabled ? &profile : nullptr)
        , part(part)
      {
        if (this->profile != nullptr)
          start = std::chrono::steady_clock::now();
      }
      ~Scope()
      {
        if (profile != nullptr)
          profile->seconds[part] += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      }
      Scope(const Scope &) = delete;
      Scope &
      operator=(const Scope &) = delete;

    private:
      ForceProfile *                        profile;
      Part                                  part;
      std::chrono::steady_clock::time_point start;
    };

    bool                          enabled = false;
    std::array<double, n_parts>   seconds{};
  };
} // namespace ember
