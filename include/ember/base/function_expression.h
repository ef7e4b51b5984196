#pragma once

#include <deal.II/base/function_parser.h>
#include <deal.II/base/parameter_handler.h>

#include <memory>
#include <string>

namespace ember
{
  class Scene;

  /**
   * The function of x, y (, z) and t written in the scene at @p path, parsed
   * with deal.II's FunctionParser. The constants pi and e, and the scene's
   * "Function constants", may be used. Gradients are taken by fourth-order
   * finite differences (step 1e-5), accurate to about 1e-11 for smooth data.
   * An expression that does not parse is an InputError naming the line.
   */
  template <int dim>
  std::unique_ptr<dealii::FunctionParser<dim>>
  parse_function(const Scene &scene, const std::string &path);

  /** Declare the global "Function constants" parameter. */
  void
  declare_function_constants(dealii::ParameterHandler &prm);
} // namespace ember
