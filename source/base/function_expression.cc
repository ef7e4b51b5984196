#include <ember/base/function_expression.h>
#include <ember/base/input_error.h>
#include <ember/base/scene.h>

#include <cmath>
#include <map>

namespace ember
{
  void
  declare_function_constants(dealii::ParameterHandler &prm)
  {
    prm.declare_entry("Function constants",
                      "",
                      dealii::Patterns::Anything(),
                      "Named constants usable in every function expression of the scene, "
                      "as 'name=value' pairs separated by commas (pi and e are always defined).");
  }

  template <int dim>
  std::unique_ptr<dealii::FunctionParser<dim>>
  parse_function(const Scene &scene, const std::string &path)
  {
    std::map<std::string, double> constants{{"pi", M_PI}, {"e", std::exp(1.0)}};
    for (const std::string &pair : scene.get_list("Function constants"))
      {
        const auto equal = pair.find('=');
        if (equal == std::string::npos)
          scene.fail("Function constants", "'" + pair + "' is not of the form name=value");
        const std::string name = trim(pair.substr(0, equal));
        try
          {
            constants[name] = std::stod(pair.substr(equal + 1));
          }
        catch (const std::exception &)
          {
            scene.fail("Function constants", "the value of '" + name + "' is not a number");
          }
      }

    const std::string variables =
      dim == 1 ? "x,t" : (dim == 2 ? "x,y,t" : "x,y,z,t");
    auto function = std::make_unique<dealii::FunctionParser<dim>>(1, 0.0, 1e-5);
    function->set_formula(dealii::AutoDerivativeFunction<dim>::FourthOrder);
    const std::string expression = scene.get(path);
    try
      {
        function->initialize(variables, expression, constants, true);
        // muparser checks syntax only when it first evaluates.
        const double probe = function->value(dealii::Point<dim>());
        (void)probe;
      }
    catch (const std::exception &e)
      {
        scene.fail(path,
                   "cannot parse the expression (variables " + variables + "): " +
                     deal_ii_message(e));
      }
    return function;
  }

  template std::unique_ptr<dealii::FunctionParser<1>>
  parse_function<1>(const Scene &, const std::string &);
  template std::unique_ptr<dealii::FunctionParser<2>>
  parse_function<2>(const Scene &, const std::string &);
  template std::unique_ptr<dealii::FunctionParser<3>>
  parse_function<3>(const Scene &, const std::string &);
} // namespace ember
