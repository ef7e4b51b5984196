#include <ember/simulation/parameter_record.h>
#include <ember/simulation/parameters.h>

#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/ptree.hpp>

#include <fstream>
#include <sstream>

namespace ember
{
  namespace
  {
    using Tree = boost::property_tree::ptree;

    Tree
    as_tree(const dealii::ParameterHandler &prm)
    {
      std::stringstream json;
      prm.print_parameters(json, dealii::ParameterHandler::ShortJSON);
      Tree tree;
      boost::property_tree::read_json(json, tree);
      return tree;
    }

    /** The entries of @p now whose values differ from @p defaults, nested in their subsections. */
    void
    write_differences(const Tree &now, const Tree &defaults, const unsigned int depth, std::ostream &out)
    {
      const std::string indent(2 * depth, ' ');
      for (const auto &[name, child] : now)
        {
          const auto  found   = defaults.find(name);
          const Tree &default_child = found == defaults.not_found() ? Tree() : found->second;
          if (child.empty())
            {
              if (found == defaults.not_found() || child.data() != default_child.data())
                out << indent << "set " << name << " = " << child.data() << '\n';
              continue;
            }
          std::ostringstream inner;
          write_differences(child, default_child, depth + 1, inner);
          if (!inner.str().empty())
            out << indent << "subsection " << name << '\n' << inner.str() << indent << "end\n";
        }
    }
  } // namespace

  void
  write_changed_parameters(const dealii::ParameterHandler &prm, const std::string &filename)
  {
    dealii::ParameterHandler defaults;
    declare_all_parameters(defaults);
    std::ofstream out(filename);
    out << "# Every parameter of this run that differs from its default, after the --set\n"
           "# overrides; `ember " << filename.substr(filename.find_last_of('/') + 1)
        << "` runs it again. parameters.json has all of them.\n";
    write_differences(as_tree(prm), as_tree(defaults), 0, out);
  }
} // namespace ember
