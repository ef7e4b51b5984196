#pragma once

#include <ember/base/json_writer.h>
#include <ember/verification/error_norms.h>

#include <ostream>
#include <string>
#include <vector>

namespace ember
{
  class Scene;

  /**
   * Errors over successive refinements of the mesh (rates with respect to h)
   * or of the time step only (rates with respect to dt), with the cost of
   * each cycle: the table a user reads to see what accuracy costs in time.
   */
  class ConvergenceStudy
  {
  public:
    struct Cycle
    {
      unsigned int  cycle;
      double        h;
      double        time_step;
      unsigned long n_dofs;
      ErrorNorms    errors;
      double        wall_seconds;
    };

    /** @p rates_in_time: rates with respect to the time step, not h. */
    explicit ConvergenceStudy(bool rates_in_time);

    void
    add(const Cycle &cycle);

    /** Rates of norm ("L2", "H1" or "Linf") between each cycle and the previous one. */
    std::vector<double>
    rates(const std::string &norm) const;

    /** The table on the screen; without wall times when @p deterministic. */
    void
    print(std::ostream &out, bool deterministic) const;

    /** convergence.csv: cycle,h,n_dofs,L2,H1,Linf,wall_s. */
    void
    write_csv(const std::string &filename) const;

    /** Cycles and rates for summary.json. */
    JsonValue
    to_json() const;

    /** What check_expected_rates found: what failed (empty if nothing) and each rate's verdict. */
    struct RateVerdicts
    {
      std::string failures;
      std::string verdicts;
    };

    /**
     * Compare the last rates with the scene's "Verification/Expected rates"
     * within "Verification/Rate tolerance". "L2=2" is the rate theory
     * promises, a lower bound: a faster rate (CRK superconverges) holds and
     * its surplus is reported; "H1>=1" says the same; "L2<=0.1" is an upper bound.
     */
    RateVerdicts
    check_expected_rates(const Scene &scene) const;

  private:
    bool               rates_in_time;
    std::vector<Cycle> cycles;

    double
    norm_of(const Cycle &c, const std::string &norm) const;
  };
} // namespace ember
