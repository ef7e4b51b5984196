#pragma once

#include <deal.II/base/parameter_handler.h>

namespace ember
{
  /** Declare every parameter of Ember: global sections, every registered physics and coupling. */
  void
  declare_all_parameters(dealii::ParameterHandler &prm);
} // namespace ember
