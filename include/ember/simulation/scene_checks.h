#pragma once

#include <string>
#include <vector>

namespace ember
{
  class Scene;

  /**
   * The checks a scene must pass before anything is built or written: the
   * enabled physics exist, every field one of them requires is provided by
   * another, no field has two providers, no coupling parameter is set for a
   * coupling whose physics are not all enabled, the clock is sensible.
   * Returns the enabled physics.
   */
  std::vector<std::string>
  check_scene(const Scene &scene);
} // namespace ember
