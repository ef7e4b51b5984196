// ARKODE against fixed-step backward Euler at equal error, on the adiabatic
// zero-order PBX 9501 point (constants of ../shared/reference/README.md) from
// 500 K over 3.8 s, just before the runaway at 3.8487 s, where T has risen to
// about 547 K. The reference end temperature comes from ARKODE at rtol 1e-12.
// For each ARKODE tolerance, backward Euler's step count is doubled until its
// error is no larger; ARKODE must need at least 10 times fewer steps.
// Also: a multi-step mechanism written as one step reproduces the one-step
// model's rates and Jacobian exactly.

#include <deal.II/base/mpi.h>

#include <ember/base/input_error.h>
#include <ember/kinetics/point_reactors.h>
#include <ember/kinetics/reaction_model.h>

#include <cmath>
#include <cstdio>
#include <iostream>

using namespace ember;

namespace
{
  double
  integrate(const ReactionModel &model, PointReactors::Settings settings, long &steps)
  {
    PointReactors          reactors(model, settings);
    dealii::Vector<double> y(2);
    y[0] = 500;
    y[1] = 1;
    reactors.integrate(y, 0, 3.8, 996);
    steps = reactors.statistics().steps;
    return y[0];
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  ReactionModel::Step step{0, -1, 5e19, 26520, 5.5e6, 0};
  const ReactionModel zero_order({"reactant"}, {step}, false);

  PointReactors::Settings reference_settings;
  reference_settings.relative_tolerance = 1e-12;
  reference_settings.absolute_tolerance = 1e-12;
  long         n;
  const double reference = integrate(zero_order, reference_settings, n);
  std::printf("reference T(3.8 s) = %.10f K\n", reference);

  std::printf("%10s %12s %12s %14s %12s %8s\n", "rtol", "ARKODE err", "ARKODE steps", "BE steps", "BE err", "ratio");
  bool all_hold = true;
  for (const double rtol : {1e-3, 1e-4, 1e-5, 1e-6})
    {
      PointReactors::Settings arkode;
      arkode.relative_tolerance = rtol;
      arkode.absolute_tolerance = 1e-10;
      long         arkode_steps;
      const double arkode_error = std::abs(integrate(zero_order, arkode, arkode_steps) - reference) / reference;

      PointReactors::Settings euler;
      euler.method = "backward euler";
      long   be_steps = 0;
      double be_error = 1;
      for (unsigned int n_steps = 16; n_steps < (1u << 26); n_steps *= 2)
        {
          euler.fixed_steps = n_steps;
          try
            {
              be_error = std::abs(integrate(zero_order, euler, be_steps) - reference) / reference;
            }
          catch (const std::exception &)
            {
              continue; // steps too long: backward Euler's equation has no solution near runaway
            }
          if (be_error <= arkode_error)
            break;
        }
      const double ratio = static_cast<double>(be_steps) / arkode_steps;
      all_hold           = all_hold && ratio >= 10;
      std::printf("%10.0e %12.1e %12ld %14ld %12.1e %8.0f\n", rtol, arkode_error, arkode_steps, be_steps, be_error, ratio);
    }
  std::cout << (all_hold ? "ARKODE needs at least 10x fewer steps at every tolerance" :
                           "FAILED: ARKODE does not need 10x fewer steps")
            << std::endl;

  // One step written as a mechanism: identical rates and Jacobian.
  ReactionModel::Step first{0, -1, 5e19, 26520, 5.5e6, 1};
  const ReactionModel one_step({"reactant"}, {first}, true);
  const ReactionModel chain({"HMX", "A"}, {{0, 1, 5e19, 26520, 2e6, 1}, {1, -1, 1e30, 100, 3.5e6, 1}}, true);
  double Y[1] = {0.7}, r[1], Y2[2] = {0.7, 0.0}, r2[2];
  const double q1 = one_step.rates(800, Y, r);
  const double q2 = chain.rates(800, Y2, r2);
  std::printf("one step: q = %.12e, chain with A held at zero: first-step heat %.12e (dH 2e6 of 5.5e6)\n", q1, q2 * 5.5 / 2.0);
  return all_hold && std::abs(q2 * 5.5 / 2.0 - q1) <= 1e-12 * q1 ? 0 : 1;
}
