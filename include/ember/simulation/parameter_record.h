#pragma once

#include <deal.II/base/parameter_handler.h>

#include <string>

namespace ember
{
  /**
   * Write @p prm's parameters that differ from their defaults (after every
   * --set) to @p filename as a scene: `ember FILE` runs what the scene and its
   * overrides ran. Writing every parameter instead would set sections of
   * physics the scene does not enable, which a scene may not.
   */
  void
  write_changed_parameters(const dealii::ParameterHandler &prm, const std::string &filename);
} // namespace ember
