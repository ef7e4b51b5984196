// Finite-strain J2 plasticity (Hencky elasticity, exponential-map radial
// return) against closed forms:
//  - uniaxial strain F = diag(exp(eps), 1, 1) with linear hardening, loaded
//    into the plastic range, unloaded and yielded in reverse: in log strain the
//    response is that of small-strain plasticity, and on this proportional
//    path the radial return is exact (doc/materials.md derives the curve);
//  - the small-strain limit; the yield condition after every return on a
//    non-proportional path; the plastic work against the integral of the
//    yield stress; objectivity; convergence with increment size;
//  - Johnson-Cook: steady plastic flow at a constant strain rate, where the
//    flow stress is the Johnson-Cook formula at plastic rate 2/3 of the axial
//    rate, for rates and temperatures; one rate-dependent step against an
//    independent bisection.

#include <ember/materials/j2_plasticity.h>
#include <ember/materials/material_point_driver.h>

#include "material_test_tools.h"

#include <vector>

using namespace ember;
using namespace material_tests;
using dealii::Tensor;

namespace
{
  const double rho0 = 7800;

  /** von Mises equivalent stress of the Kirchhoff stress J sigma. */
  double
  equivalent_kirchhoff_stress(const MaterialPointRecord &record)
  {
    const Tensor<2, 3> tau = dealii::determinant(record.F) * record.cauchy;
    const Tensor<2, 3> s   = tau - dealii::trace(tau) / 3 * identity();
    return std::sqrt(1.5 * dealii::scalar_product(s, s));
  }

  /** Closed-form uniaxial-strain response (linear hardening) on the path 0 -> eps_max -> eps. */
  struct UniaxialStrainSolution
  {
    double G, K, yield_stress, H;

    /** (tau_11, tau_22, equivalent plastic strain) at log strain eps, on the loading (unloading = false) or unloading branch. */
    std::array<double, 3>
    operator()(const double eps, const double eps_max, const bool unloading) const
    {
      auto loaded = [&](const double e) { return 2 * G * e > yield_stress ? (2 * G * e - yield_stress) / (3 * G + H) : 0.0; };
      double axial_plastic, equivalent; // eps_p = axial_plastic diag(1, -1/2, -1/2)
      if (!unloading)
        axial_plastic = equivalent = loaded(eps);
      else
        {
          const double a_max = loaded(eps_max), elastic_q = 2 * G * (eps - 1.5 * a_max);
          const double reverse = -(yield_stress + H * a_max) - elastic_q;
          const double delta   = reverse > 0 ? reverse / (3 * G + H) : 0.0;
          axial_plastic        = a_max - delta;
          equivalent           = a_max + delta;
        }
      const double q = 2 * G * (eps - 1.5 * axial_plastic); // tau_11 - tau_22
      return {{K * eps + 2. / 3. * q, K * eps - 1. / 3. * q, equivalent}};
    }
  };

  void
  uniaxial_strain_checks()
  {
    std::printf("== uniaxial strain, linear hardening, loading and reverse yielding\n");
    const ElasticConstants elastic{1.0e10, 0.3};
    const double           sy0 = 1.0e8, H = 1.0e9;
    const J2Plasticity     model(rho0, elastic, IsotropicHardening::linear(sy0, H));
    const UniaxialStrainSolution exact{elastic.shear_modulus(), elastic.bulk_modulus(), sy0, H};

    // Log strain 0 -> 0.2 in 35 increments, then back to -0.1 in 35.
    const double eps_max = 0.2, eps_min = -0.1;
    auto         log_strain = [&](const double t) { return t <= 1 ? eps_max * t : eps_max + (eps_min - eps_max) * (t - 1); };
    const auto   records = drive_material_point(model, [&](const double t) { return diagonal(std::exp(log_strain(t)), 1, 1); }, 2.0, 70);

    double max_error = 0;
    for (const auto &record : records)
      {
        const double eps = log_strain(record.time);
        const auto   expected = exact(eps, eps_max, record.time > 1);
        const double J = std::exp(eps);
        max_error      = std::max({max_error,
                              std::abs(record.cauchy[0][0] * J - expected[0]) / sy0,
                              std::abs(record.cauchy[1][1] * J - expected[1]) / sy0,
                              std::abs(record.cauchy[2][2] * J - expected[1]) / sy0,
                              std::abs(record.equivalent_plastic_strain - expected[2])});
      }
    for (const unsigned int n : {5u, 20u, 40u, 50u, 60u, 70u})
      std::printf("log strain %+.3f: sigma_11 = %+.6e Pa, sigma_22 = %+.6e Pa, eps_p = %.6e\n",
                  log_strain(records[n].time), records[n].cauchy[0][0], records[n].cauchy[1][1], records[n].equivalent_plastic_strain);
    check_error(max_error, 1e-10, "stress / sigma_y0 and eps_p against the closed form, all 70 increments,");
    // Reverse yield where the closed form says: the first increment of
    // unloading (the 36th) to grow eps_p again must be the first one past
    // eps_r = 3/2 a_m - (sigma_y0 + H a_m) / (2 G).
    const unsigned int peak = 35;
    unsigned int       first_reverse = peak + 1;
    while (first_reverse < records.size() && records[first_reverse].equivalent_plastic_strain == records[peak].equivalent_plastic_strain)
      ++first_reverse;
    const double a_max     = records[peak].equivalent_plastic_strain;
    const double eps_r     = 1.5 * a_max - (sy0 + H * a_max) / (2 * elastic.shear_modulus());
    std::printf("reverse yield at log strain %.6f; elastic unloading for %u increments\n", eps_r, first_reverse - peak - 1);
    check(first_reverse > peak + 2 && first_reverse < records.size() && log_strain(records[first_reverse - 1].time) >= eps_r &&
            log_strain(records[first_reverse].time) < eps_r,
          "unloading is elastic down to eps_r, then eps_p grows again");

    // Plastic work: backward Euler gives sum dg_n sigma_y(eps_p,n+1), which for
    // linear hardening exceeds the integral of sigma_y d eps_p by exactly
    // H/2 sum dg_n^2.
    double sum_of_squares = 0;
    for (unsigned int n = 1; n < records.size(); ++n)
      sum_of_squares += std::pow(records[n].equivalent_plastic_strain - records[n - 1].equivalent_plastic_strain, 2);
    const double eps_p    = records.back().equivalent_plastic_strain;
    const double integral = sy0 * eps_p + H / 2 * eps_p * eps_p;
    std::printf("dissipated %.6e J/m^3, integral of sigma_y d eps_p %.6e J/m^3\n", records.back().dissipated_energy, integral);
    check_error(std::abs(records.back().dissipated_energy - integral - H / 2 * sum_of_squares) / integral, 1e-10,
                "dissipation - integral of sigma_y d eps_p - H/2 sum d eps_p^2, relative,");

    // Energy balance: work of P on F = stored + dissipated, up to the
    // time-discretisation errors, which fall with the increment.
    std::printf("increments   (work - stored - dissipated) / work\n");
    std::vector<double> gaps;
    for (const unsigned int n : {70u, 140u, 280u, 560u})
      {
        const auto run = drive_material_point(model, [&](const double t) { return diagonal(std::exp(log_strain(t)), 1, 1); }, 2.0, n);
        const auto &end = run.back();
        gaps.push_back(std::abs(end.external_work - end.stored_energy - end.dissipated_energy) / end.external_work);
        std::printf("%10u   %.2e\n", n, gaps.back());
      }
    check(gaps[1] < 0.6 * gaps[0] && gaps[2] < 0.6 * gaps[1] && gaps[3] < 0.6 * gaps[2], "energy gap falls at least linearly with the increment");
  }

  void
  small_strain_limit_checks()
  {
    std::printf("== small-strain limit (uniaxial strain, yield at 30%% of the final elastic trial)\n");
    const ElasticConstants elastic{1.0e10, 0.3};
    const double           G = elastic.shear_modulus(), K = elastic.bulk_modulus(), H = 2e9;
    std::vector<double>    differences;
    for (const double e : {1e-2, 1e-3, 1e-4})
      {
        const double       sy0 = 0.3 * 2 * G * e;
        const J2Plasticity model(rho0, elastic, IsotropicHardening::linear(sy0, H));
        const auto records = drive_material_point(model, [&](const double t) { return diagonal(1 + e * t, 1, 1); }, 1.0, 10);
        // Small-strain theory with engineering strain e.
        const double eps_p    = (2 * G * e - sy0) / (3 * G + H);
        const double sigma_11 = K * e + 2. / 3. * (sy0 + H * eps_p);
        differences.push_back(std::abs(records.back().cauchy[0][0] - sigma_11) / std::abs(sigma_11));
        std::printf("strain %.0e: relative difference to small-strain plasticity %.2e\n", e, differences.back());
      }
    check(differences[1] < 0.15 * differences[0] && differences[2] < 0.15 * differences[1] && differences[2] < 1e-3,
          "difference vanishes in proportion to the strain");
  }

  /** A non-proportional path: stretch, shear and their reversal mixed. */
  Tensor<2, 3>
  mixed_path(const double t)
  {
    Tensor<2, 3> F = diagonal(1 + 0.15 * std::sin(2 * t), 1 - 0.05 * t, 1 + 0.02 * t);
    F[0][1]        = 0.3 * t - 0.2 * t * t;
    F[1][2]        = 0.1 * std::sin(3 * t);
    return F;
  }

  void
  non_proportional_checks()
  {
    std::printf("== non-proportional path (stretch and shear), linear hardening\n");
    const ElasticConstants   elastic{1.0e10, 0.3};
    const double             sy0 = 1.0e8, H = 5e8;
    const J2Plasticity       model(rho0, elastic, IsotropicHardening::linear(sy0, H));
    const unsigned int       n_increments = 200;
    const auto               records = drive_material_point(model, mixed_path, 2.0, n_increments);

    unsigned int plastic_steps = 0;
    double       worst_plastic = 0, worst_elastic = 0;
    for (unsigned int n = 1; n < records.size(); ++n)
      {
        const double yield = sy0 + H * records[n].equivalent_plastic_strain;
        const double q     = equivalent_kirchhoff_stress(records[n]);
        if (records[n].equivalent_plastic_strain > records[n - 1].equivalent_plastic_strain)
          {
            ++plastic_steps;
            worst_plastic = std::max(worst_plastic, std::abs(q - yield) / yield);
          }
        else
          worst_elastic = std::max(worst_elastic, q / yield - 1);
      }
    std::printf("%u of %u increments plastic, final eps_p %.6f\n", plastic_steps, n_increments, records.back().equivalent_plastic_strain);
    check(plastic_steps > 50 && plastic_steps < n_increments, "the path has elastic and plastic increments");
    check_error(worst_plastic, 1e-12, "plastic increments: |q - sigma_y| / sigma_y");
    check(worst_elastic <= 1e-12, "elastic increments stay inside the yield surface");

    // Dissipation of each increment against dg * sigma_y (exactly 0 if elastic).
    double worst_dissipation = 0;
    for (unsigned int n = 1; n < records.size(); ++n)
      {
        const double dg        = records[n].equivalent_plastic_strain - records[n - 1].equivalent_plastic_strain;
        const double increment = records[n].dissipated_energy - records[n - 1].dissipated_energy;
        const double expected  = dg * (sy0 + H * records[n].equivalent_plastic_strain);
        worst_dissipation      = std::max(worst_dissipation, dg > 0 ? std::abs(increment - expected) / expected : std::abs(increment));
      }
    check_error(worst_dissipation, 1e-10, "dissipation of each increment against dg sigma_y, relative,");

    // Objectivity: the same path with a superposed rotation Q(t).
    const auto rotated = drive_material_point(
      model, [](const double t) { return Tensor<2, 3>(rotation(Tensor<1, 3>({1, 2, -0.5}), 2 * t) * mixed_path(t)); }, 2.0, n_increments);
    double worst_stress = 0, worst_state = 0;
    for (unsigned int n = 0; n < records.size(); ++n)
      {
        const Tensor<2, 3> Q = rotation(Tensor<1, 3>({1, 2, -0.5}), 2 * records[n].time);
        worst_stress = std::max(worst_stress, (rotated[n].cauchy - Q * records[n].cauchy * dealii::transpose(Q)).norm() / std::max(records[n].cauchy.norm(), sy0));
        worst_state  = std::max({worst_state,
                                std::abs(rotated[n].equivalent_plastic_strain - records[n].equivalent_plastic_strain),
                                std::abs(rotated[n].dissipated_energy - records[n].dissipated_energy) / sy0});
      }
    // Elastic log strains of 1e-2 come from eigenvalues of b_e near 1 and so
    // carry ~1e-14 relative round-off, which 200 increments accumulate.
    check_error(worst_stress, 1e-11, "objectivity: |sigma(QF) - Q sigma(F) Q^T| / |sigma|");
    check_error(worst_state, 1e-12, "objectivity: eps_p and dissipation unchanged");

    // Convergence with the increment: the return is backward Euler, first order on this path.
    const auto   reference  = drive_material_point(model, mixed_path, 2.0, 12800).back();
    std::vector<double> errors;
    std::printf("increments   |sigma - sigma_ref| / sigma_y0   eps_p error\n");
    for (const unsigned int n : {100u, 200u, 400u, 800u})
      {
        const auto end = drive_material_point(model, mixed_path, 2.0, n).back();
        errors.push_back((end.cauchy - reference.cauchy).norm() / sy0);
        std::printf("%10u   %.2e   %.2e\n", n, errors.back(), std::abs(end.equivalent_plastic_strain - reference.equivalent_plastic_strain));
      }
    const double order = std::log2(errors[2] / errors[3]);
    check(order > 0.8 && order < 1.3, "stress converges at first order in the increment");
  }

  /** Johnson-Cook flow stress written out again, independent of the model's own. */
  double
  johnson_cook_by_hand(const IsotropicHardening::JohnsonCookConstants &jc, const double eps_p, const double rate, const double T)
  {
    const double homologous = std::min(std::max((T - jc.reference_temperature) / (jc.melting_temperature - jc.reference_temperature), 0.0), 1.0);
    return (jc.A + jc.B * std::pow(eps_p, jc.n)) * (1 + jc.C * std::log(std::max(rate / jc.reference_strain_rate, 1.0))) *
           (1 - std::pow(homologous, jc.m));
  }

  void
  johnson_cook_checks()
  {
    std::printf("== Johnson-Cook (4340 steel constants of Johnson & Cook 1983)\n");
    const ElasticConstants                   elastic{2.0e11, 0.29};
    IsotropicHardening::JohnsonCookConstants jc;
    jc.A = 7.92e8, jc.B = 5.10e8, jc.n = 0.26, jc.C = 0.014, jc.m = 1.03;
    jc.reference_strain_rate = 1, jc.reference_temperature = 293, jc.melting_temperature = 1793;

    // Steady flow without strain hardening (B = 0): in uniaxial strain at a
    // constant log-strain rate epsdot, q settles where d eps_p/dt = 2/3 epsdot.
    IsotropicHardening::JohnsonCookConstants perfectly_plastic = jc;
    perfectly_plastic.B                                        = 0;
    const J2Plasticity steady_model(rho0, elastic, IsotropicHardening::johnson_cook(perfectly_plastic));
    struct Case
    {
      double rate, temperature;
    };
    for (const Case c : {Case{1.5e3, 293}, Case{1.5e5, 293}, Case{1.5e3, 900}, Case{0.15, 293}, Case{1.5e3, 2000}})
      {
        const double end_time = 0.2 / c.rate;
        const auto   end      = drive_material_point(steady_model, [&](const double t) { return diagonal(std::exp(c.rate * t), 1, 1); },
                                              end_time, 400, c.temperature).back();
        const double expected = johnson_cook_by_hand(perfectly_plastic, 0, 2. / 3. * c.rate, c.temperature);
        const double q        = equivalent_kirchhoff_stress(end);
        std::printf("axial rate %.2e 1/s, T = %4.0f K: q = %.4f MPa, hand value %.4f MPa\n", c.rate, c.temperature, q / 1e6, expected / 1e6);
        check_error(std::abs(q - expected) / jc.A, 1e-10, "  steady flow stress / A");
      }

    // One rate-dependent increment with strain hardening from the virgin
    // state, against a bisection for dg of
    //   q_trial - 3 G dg = sigma_JC(dg, dg / dt, T).
    const J2Plasticity model(rho0, elastic, IsotropicHardening::johnson_cook(jc));
    const double       dt = 1e-5, T = 600, G = elastic.shear_modulus();
    std::vector<double> state(model.n_state_variables());
    model.initialize_state(state.data());
    const MaterialResponse response = model.update(diagonal(std::exp(0.05), 1, 1), dt, T, state.data());
    const double           q_trial  = 2 * G * 0.05;
    double                 low = 0, high = q_trial / (3 * G);
    for (int i = 0; i < 200; ++i)
      {
        const double mid = 0.5 * (low + high);
        (q_trial - 3 * G * mid > johnson_cook_by_hand(jc, mid, mid / dt, T) ? low : high) = mid;
      }
    const double dg = 0.5 * (low + high);
    std::printf("one increment 0.05 in %.0e s at %.0f K: dg = %.10f (bisection %.10f), plastic rate %.4e 1/s\n",
                dt, T, response.equivalent_plastic_strain, dg, dg / dt);
    check_error(std::abs(response.equivalent_plastic_strain - dg) / dg, 1e-10, "  plastic multiplier against bisection, relative,");
    const double sigma_y = johnson_cook_by_hand(jc, dg, dg / dt, T);
    check_error(std::abs(response.dissipated_energy - dg * sigma_y) / (dg * sigma_y), 1e-10, "  dissipation against dg sigma_JC, relative,");
  }
} // namespace

int
main()
{
  uniaxial_strain_checks();
  small_strain_limit_checks();
  non_proportional_checks();
  johnson_cook_checks();
  std::printf("%s\n", failures == 0 ? "all checks hold" : "SOME CHECKS FAILED");
  return failures == 0 ? 0 : 1;
}
