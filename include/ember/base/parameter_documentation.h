#pragma once

#include <deal.II/base/parameter_handler.h>

#include <ostream>

namespace ember
{
  /**
   * Every declared parameter as a Markdown reference: one table a section,
   * with name, default, allowed values and description (doc/parameters.md).
   */
  void
  print_parameters_markdown(const dealii::ParameterHandler &prm, std::ostream &out);
} // namespace ember
