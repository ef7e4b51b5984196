#include <ember/base/scene.h>
#include <ember/verification/convergence_study.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace ember
{
  ConvergenceStudy::ConvergenceStudy(const bool rates_in_time)
    : rates_in_time(rates_in_time)
  {}

  void
  ConvergenceStudy::add(const Cycle &cycle)
  {
    cycles.push_back(cycle);
  }

  double
  ConvergenceStudy::norm_of(const Cycle &c, const std::string &norm) const
  {
    if (norm == "L2")
      return c.errors.L2;
    if (norm == "H1")
      return c.errors.H1;
    if (norm == "Linf")
      return c.errors.Linf;
    throw std::logic_error("unknown norm " + norm);
  }

  std::vector<double>
  ConvergenceStudy::rates(const std::string &norm) const
  {
    std::vector<double> r;
    for (std::size_t k = 1; k < cycles.size(); ++k)
      {
        const double x0 = rates_in_time ? cycles[k - 1].time_step : cycles[k - 1].h;
        const double x1 = rates_in_time ? cycles[k].time_step : cycles[k].h;
        r.push_back(std::log(norm_of(cycles[k - 1], norm) / norm_of(cycles[k], norm)) /
                    std::log(x0 / x1));
      }
    return r;
  }

  void
  ConvergenceStudy::print(std::ostream &out, const bool deterministic) const
  {
    const auto r_l2 = rates("L2"), r_h1 = rates("H1"), r_inf = rates("Linf");
    if (cycles.size() > 1)
      out << "Convergence (rates with respect to " << (rates_in_time ? "the time step" : "h")
          << "):\n";
    else
      out << "Errors against the exact solution:\n";
    char line[256];
    std::snprintf(line,
                  sizeof(line),
                  "%5s %10s %10s %10s %13s %6s %13s %6s %13s %6s %9s\n",
                  "cycle",
                  "h",
                  "dt",
                  "unknowns",
                  "L2 error",
                  "rate",
                  "H1 error",
                  "rate",
                  "Linf error",
                  "rate",
                  "wall (s)");
    out << line;
    for (std::size_t k = 0; k < cycles.size(); ++k)
      {
        const auto &c    = cycles[k];
        auto        rate = [&](const std::vector<double> &r) {
          char s[16];
          if (k == 0)
            std::snprintf(s, sizeof(s), "%6s", "-");
          else
            std::snprintf(s, sizeof(s), "%6.2f", r[k - 1]);
          return std::string(s);
        };
        char wall[16];
        if (deterministic)
          std::snprintf(wall, sizeof(wall), "%9s", "-");
        else
          std::snprintf(wall, sizeof(wall), "%9.3f", c.wall_seconds);
        std::snprintf(line,
                      sizeof(line),
                      "%5u %10.4e %10.4e %10lu %13.6e %s %13.6e %s %13.6e %s %s\n",
                      c.cycle,
                      c.h,
                      c.time_step,
                      c.n_dofs,
                      c.errors.L2,
                      rate(r_l2).c_str(),
                      c.errors.H1,
                      rate(r_h1).c_str(),
                      c.errors.Linf,
                      rate(r_inf).c_str(),
                      wall);
        out << line;
      }
    out.flush();
  }

  void
  ConvergenceStudy::write_csv(const std::string &filename) const
  {
    std::ofstream csv(filename);
    csv << "cycle,h,n_dofs,L2,H1,Linf,wall_s\n";
    char line[256];
    for (const auto &c : cycles)
      {
        std::snprintf(line,
                      sizeof(line),
                      "%u,%.12e,%lu,%.12e,%.12e,%.12e,%.6f\n",
                      c.cycle,
                      c.h,
                      c.n_dofs,
                      c.errors.L2,
                      c.errors.H1,
                      c.errors.Linf,
                      c.wall_seconds);
        csv << line;
      }
  }

  JsonValue
  ConvergenceStudy::to_json() const
  {
    JsonValue json = JsonValue::object();
    json["rates_with_respect_to"] = rates_in_time ? "time_step" : "h";
    JsonValue rows                = JsonValue::array();
    for (const auto &c : cycles)
      {
        JsonValue row       = JsonValue::object();
        row["cycle"]        = c.cycle;
        row["h"]            = c.h;
        row["time_step"]    = c.time_step;
        row["n_dofs"]       = c.n_dofs;
        row["L2"]           = c.errors.L2;
        row["H1"]           = c.errors.H1;
        row["Linf"]         = c.errors.Linf;
        row["wall_seconds"] = c.wall_seconds;
        rows.push_back(row);
      }
    json["cycles"] = rows;
    for (const std::string norm : {"L2", "H1", "Linf"})
      json["rates_" + norm] = rates(norm);
    return json;
  }

  namespace
  {
    /** One item of Verification/Expected rates: "L2=2", "H1>=1" or "Linf<=0.1". */
    struct ExpectedRate
    {
      std::string norm;
      bool        upper_bound;
      double      target;
    };

    ExpectedRate
    parse_expected_rate(const Scene &scene, const std::string &item)
    {
      const auto        op_at = item.find_first_of("<>=");
      const std::string norm  = op_at == std::string::npos ? "" : trim(item.substr(0, op_at));
      const bool        bound = op_at != std::string::npos && item[op_at] != '=';
      if (op_at == std::string::npos || (norm != "L2" && norm != "H1" && norm != "Linf") ||
          (bound && (op_at + 1 >= item.size() || item[op_at + 1] != '=')))
        scene.fail("Verification/Expected rates", "'" + item + "' is not of the form L2=2, H1>=1 or Linf<=0.1");
      try
        {
          return {norm, item[op_at] == '<', std::stod(item.substr(op_at + (bound ? 2 : 1)))};
        }
      catch (const std::exception &)
        {
          scene.fail("Verification/Expected rates", "'" + item + "' has no number");
        }
    }

    std::string
    number(const double x)
    {
      std::ostringstream s;
      s << x;
      return s.str();
    }
  } // namespace

  ConvergenceStudy::RateVerdicts
  ConvergenceStudy::check_expected_rates(const Scene &scene) const
  {
    const auto expected = scene.get_list("Verification/Expected rates");
    if (expected.empty())
      return {};
    if (cycles.size() < 2)
      scene.fail("Verification/Expected rates", "checking rates needs Refinement cycles >= 2");
    const double tolerance = scene.get_nonnegative_double("Verification/Rate tolerance");

    RateVerdicts result;
    for (const std::string &item : expected)
      {
        const ExpectedRate rate = parse_expected_rate(scene, item);
        const double       last = rates(rate.norm).back();
        const bool holds = rate.upper_bound ? last <= rate.target + tolerance : last >= rate.target - tolerance;
        const std::string said = rate.norm + " rate " + number(last) +
                                 (rate.upper_bound ? ", at most " : ", at least ") + number(rate.target) + " expected";
        const bool        beyond = rate.upper_bound ? last > rate.target : last < rate.target;
        const std::string margin = !holds ? " (tolerance " + number(tolerance) + ")" :
                                   beyond ? " (within the tolerance " + number(tolerance) + ")" :
                                   rate.upper_bound ? "" : " (surplus " + number(last - rate.target) + ")";
        std::string &list = holds ? result.verdicts : result.failures;
        list += (list.empty() ? "" : "; ") + said + margin;
      }
    return result;
  }
} // namespace ember
