#include <deal.II/lac/vector.h>

#include <ember/base/function_expression.h>
#include <ember/base/input_error.h>
#include <ember/base/scene.h>

#include <cmath>
#include <iostream>
#include <map>
#include <regex>
#include <sstream>

namespace ember
{
  void
  declare_function_constants(dealii::ParameterHandler &prm)
  {
    prm.declare_entry("Function constants",
                      "",
                      dealii::Patterns::List(dealii::Patterns::Anything()),
                      "Named constants usable in every function expression of the scene, "
                      "as 'name=value' pairs separated by commas (pi and e are always defined).");
  }

  bool
  expression_uses(const std::string &expression, const std::string &variables)
  {
    const std::regex name("(^|[^A-Za-z0-9_])[" + variables + "]([^A-Za-z0-9_]|$)");
    return std::regex_search(expression, name);
  }

  namespace
  {
    /**
     * deal.II's FunctionParser prints muparser's diagnostics to std::cerr
     * before it throws; keep them off the screen, the exception says it all.
     */
    class SilenceStandardError
    {
    public:
      SilenceStandardError()
        : saved(std::cerr.rdbuf(swallowed.rdbuf()))
      {}
      ~SilenceStandardError()
      {
        std::cerr.rdbuf(saved);
      }

    private:
      std::ostringstream swallowed;
      std::streambuf *   saved;
    };

    std::map<std::string, double>
    function_constants(const Scene &scene)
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
    return constants;
    }

    template <int dim>
    std::string
    variable_names()
    {
      return dim == 1 ? "x,t" : (dim == 2 ? "x,y,t" : "x,y,z,t");
    }

    /** A value function with a separately given gradient. */
    template <int dim>
    class FunctionWithGradient : public dealii::Function<dim>
    {
    public:
      FunctionWithGradient(std::unique_ptr<dealii::FunctionParser<dim>> value,
                           std::unique_ptr<dealii::FunctionParser<dim>> gradient)
        : value_function(std::move(value))
        , gradient_function(std::move(gradient))
      {}

      double
      value(const dealii::Point<dim> &p, const unsigned int = 0) const override
      {
        return value_function->value(p);
      }

      dealii::Tensor<1, dim>
      gradient(const dealii::Point<dim> &p, const unsigned int = 0) const override
      {
        if (!gradient_function)
          return value_function->gradient(p);
        dealii::Tensor<1, dim> g;
        for (unsigned int d = 0; d < dim; ++d)
          g[d] = gradient_function->value(p, d);
        return g;
      }

      void
      set_time(const double t) override
      {
        dealii::Function<dim>::set_time(t);
        value_function->set_time(t);
        if (gradient_function)
          gradient_function->set_time(t);
      }

    private:
      std::unique_ptr<dealii::FunctionParser<dim>> value_function;
      std::unique_ptr<dealii::FunctionParser<dim>> gradient_function;
    };
  } // namespace

  template <int dim>
  std::unique_ptr<dealii::FunctionParser<dim>>
  parse_function(const Scene &scene, const std::string &path)
  {
    const auto constants = function_constants(scene);

    const std::string variables = variable_names<dim>();
    auto function = std::make_unique<dealii::FunctionParser<dim>>(1, 0.0, 1e-5);
    function->set_formula(dealii::AutoDerivativeFunction<dim>::FourthOrder);
    const std::string expression = scene.get(path);
    try
      {
        const SilenceStandardError silence;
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

  template <int dim>
  std::unique_ptr<dealii::Function<dim>>
  parse_function_with_gradient(const Scene &      scene,
                               const std::string &value_path,
                               const std::string &gradient_path)
  {
    auto value = parse_function<dim>(scene, value_path);
    std::unique_ptr<dealii::FunctionParser<dim>> gradient;
    const std::string expression = trim(scene.get(gradient_path));
    if (!expression.empty())
      {
        // Components are separated by commas at the top level; commas inside
        // parentheses belong to function calls such as atan2(y, x).
        std::vector<std::string> components(1);
        int                      depth = 0;
        for (const char c : expression)
          {
            depth += (c == '(') - (c == ')');
            if (c == ',' && depth == 0)
              components.emplace_back();
            else
              components.back() += c;
          }
        if (components.size() != dim)
          scene.fail(gradient_path,
                     "needs " + std::to_string(dim) + " comma-separated components, not " +
                       std::to_string(components.size()));
        gradient = std::make_unique<dealii::FunctionParser<dim>>(dim);
        try
          {
            const SilenceStandardError silence;
            gradient->initialize(variable_names<dim>(), components, function_constants(scene), true);
            dealii::Vector<double> probe(dim);
            gradient->vector_value(dealii::Point<dim>(), probe);
          }
        catch (const std::exception &e)
          {
            scene.fail(gradient_path, "cannot parse the expression: " + deal_ii_message(e));
          }
      }
    return std::make_unique<FunctionWithGradient<dim>>(std::move(value), std::move(gradient));
  }

  template std::unique_ptr<dealii::Function<2>>
  parse_function_with_gradient<2>(const Scene &, const std::string &, const std::string &);
  template std::unique_ptr<dealii::Function<3>>
  parse_function_with_gradient<3>(const Scene &, const std::string &, const std::string &);

  template std::unique_ptr<dealii::FunctionParser<1>>
  parse_function<1>(const Scene &, const std::string &);
  template std::unique_ptr<dealii::FunctionParser<2>>
  parse_function<2>(const Scene &, const std::string &);
  template std::unique_ptr<dealii::FunctionParser<3>>
  parse_function<3>(const Scene &, const std::string &);
} // namespace ember
