// Drucker-Prager return maps (de Souza Neto, Peric & Owen 2008, sec. 8.3.3,
// in Kirchhoff stress and logarithmic strain) against the equations that
// define them rather than against the model's own formulas:
//  - the cone coefficients of the three Mohr-Coulomb fits at phi = 30 deg
//    against their closed values;
//  - hydrostatic tension beyond the apex: zero deviator, and the pressure of
//    a closed form derived from the kinematics (doc/materials.md);
//  - a deviatoric trial: on the yield surface, and the plastic log-strain
//    increment along the flow potential's gradient at the returned stress;
//  - a sweep over random trial states for three cones, associative and not:
//    the backward-Euler conditions of whichever branch each state takes,
//    and the dissipation tau : Delta eps_p;
//  - Perzyna viscosity: overstress = eta_v dg / dt, and the rate-independent
//    result approached linearly as eta_v -> 0;
//  - objectivity and consistency along a loaded path.

#include <deal.II/base/symmetric_tensor.h>

#include <ember/materials/drucker_prager.h>
#include <ember/materials/material_point_driver.h>

#include "material_test_tools.h"

#include <map>
#include <random>
#include <vector>

using namespace ember;
using namespace material_tests;
using dealii::Tensor;

namespace
{
  const double           rho0 = 1800;
  const ElasticConstants elastic{5.0e9, 0.25};
  const double           G = elastic.shear_modulus(), K = elastic.bulk_modulus();
  const double           c0 = 1.0e7, H = 2.0e8;
  const double           degree = M_PI / 180;

  struct Step
  {
    Tensor<2, 3> tau;            ///< returned Kirchhoff stress
    Tensor<2, 3> plastic_strain; ///< eps_trial - eps_e, spatial
    double       eps_p      = 0;
    double       dissipated = 0;
    double       trial_size = 0; ///< |eps_trial|: the plastic strain is a difference of strains this size
  };

  /**
   * One increment from the virgin state to F = R1 diag(exp(e)) R2, whose
   * trial log strain is R1 diag(e) R1^T; the elastic log strain of the
   * returned stress by inverting Hencky's law.
   */
  Step
  one_step(const DruckerPrager &model, const std::array<double, 3> &e, const Tensor<2, 3> &R1, const Tensor<2, 3> &R2, const double dt = 1e-6)
  {
    const Tensor<2, 3>  F = R1 * diagonal(std::exp(e[0]), std::exp(e[1]), std::exp(e[2])) * R2;
    std::vector<double> state(model.n_state_variables());
    model.initialize_state(state.data());
    const MaterialResponse response = model.update(F, dt, 293, state.data());

    Step step;
    step.tau                    = dealii::determinant(F) * response.cauchy;
    const double       p        = dealii::trace(step.tau) / 3;
    const Tensor<2, 3> s        = step.tau - p * identity();
    const Tensor<2, 3> elastic_strain = p / (3 * K) * identity() + s / (2 * G);
    step.plastic_strain         = R1 * diagonal(e[0], e[1], e[2]) * dealii::transpose(R1) - elastic_strain;
    step.eps_p                  = state[model.plastic_strain_index()];
    step.trial_size             = std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
    step.dissipated             = response.dissipated_energy;
    return step;
  }

  double
  root_J2(const Tensor<2, 3> &tau)
  {
    const Tensor<2, 3> s = tau - dealii::trace(tau) / 3 * identity();
    return std::sqrt(0.5 * dealii::scalar_product(s, s));
  }

  void
  cone_coefficient_checks()
  {
    std::printf("== cone coefficients at phi = 30 deg\n");
    struct Fit
    {
      DruckerPrager::ConeFit fit;
      const char *           name;
      double                 eta, xi;
    };
    // phi = 30 deg: sin = 1/2, cos = sqrt(3)/2, tan = 1/sqrt(3).
    for (const Fit f : {Fit{DruckerPrager::ConeFit::outer, "outer", 2 * std::sqrt(3.0) / 5, 1.2},
                        Fit{DruckerPrager::ConeFit::inner, "inner", 2 * std::sqrt(3.0) / 7, 6. / 7.},
                        Fit{DruckerPrager::ConeFit::plane_strain, "plane strain", std::sqrt(3. / 13.), 3 / std::sqrt(13.)}})
      {
        const auto cone = DruckerPrager::cone_from_angles(f.fit, 30 * degree, 30 * degree);
        std::printf("%-12s eta = %.9f, xi = %.9f\n", f.name, cone.eta, cone.xi);
        check_error(std::abs(cone.eta - f.eta) + std::abs(cone.xi - f.xi) + std::abs(cone.eta_bar - f.eta), 1e-14, "  against the closed values");
      }
  }

  void
  apex_checks()
  {
    std::printf("== hydrostatic tension beyond the apex\n");
    const auto          cone = DruckerPrager::cone_from_angles(DruckerPrager::ConeFit::outer, 30 * degree, 10 * degree);
    const DruckerPrager model(rho0, elastic, cone, c0, H, 0);
    const double        log_stretch = std::log(1.01);
    const Step          step = one_step(model, {{log_stretch, log_stretch, log_stretch}}, identity(), identity());

    // With s = 0 the yield condition is p = (xi/eta) c; the hardening variable
    // grows by alpha = xi/eta_bar per unit plastic volume strain, which is the
    // total 3 ln(lambda) less the elastic p/K. Solved for p:
    const double alpha = cone.xi / cone.eta_bar, beta = cone.xi / cone.eta;
    const double p_expected = beta * (c0 + H * alpha * 3 * log_stretch) / (1 + beta * H * alpha / K);
    const double p          = dealii::trace(step.tau) / 3;
    std::printf("stretch 1.01: trial p = %.6e Pa, returned p = %.6e Pa, closed form %.6e Pa, xi c / eta = %.6e Pa\n",
                K * 3 * log_stretch, p, p_expected, beta * (c0 + H * step.eps_p));
    check_error(std::abs(p - p_expected) / p_expected, 1e-12, "apex pressure against closed form, relative,");
    check_error(root_J2(step.tau) / p, 1e-14, "deviator at the apex, sqrt(J2) / p,");
    check_error(std::abs(p - beta * (c0 + H * step.eps_p)) / c0, 1e-12, "apex pressure - xi c(eps_p) / eta, per c0,");
    check_error(std::abs(step.eps_p - alpha * dealii::trace(step.plastic_strain)) / step.eps_p, 1e-10, "eps_p = alpha x plastic volume strain, relative,");

    // Tension with a small deviator still lands on the apex.
    const Step sheared = one_step(model, {{0.0045, 0.0033, 0.0032}}, rotation(Tensor<1, 3>({1, 1, 0}), 0.4), identity());
    check_error(root_J2(sheared.tau) / (dealii::trace(sheared.tau) / 3), 1e-14, "tension with a small deviator: sqrt(J2) / p at the apex");
    check_error(std::abs(model.yield_function(sheared.tau, sheared.eps_p)) / c0, 1e-12, "  and on the yield surface, |Phi| / c0,");
  }

  /** The backward-Euler conditions of the return of one trial; returns "elastic", "cone" or "apex". */
  std::string
  check_return(const DruckerPrager &model, const DruckerPrager::Cone &cone, const Step &step, double &worst_yield, double &worst_flow, double &worst_dissipation)
  {
    const double plastic = step.plastic_strain.norm();
    const double p       = dealii::trace(step.tau) / 3;
    const double q       = root_J2(step.tau);
    const double phi     = model.yield_function(step.tau, step.eps_p);
    if (step.eps_p == 0)
      {
        // Elastic: inside the surface, and no plastic strain beyond round-off.
        worst_yield = std::max(worst_yield, std::max(phi, 0.0) / c0);
        worst_flow  = std::max(worst_flow, plastic / step.trial_size);
        return "elastic";
      }
    worst_yield = std::max(worst_yield, std::abs(phi) / c0);
    // Errors are measured against the size of the numbers they come from:
    // a small plastic strain is the difference of two strains of trial size.
    worst_dissipation = std::max(worst_dissipation,
                                 std::abs(step.dissipated - dealii::scalar_product(step.tau, step.plastic_strain)) /
                                   (step.tau.norm() * step.trial_size));
    if (step.dissipated < 0)
      worst_dissipation = 1;
    if (q < 1e-12 * std::abs(p))
      {
        // Apex: eps_p = alpha x plastic volume strain.
        const double eta_bar = cone.eta_bar > 0 ? cone.eta_bar : cone.eta;
        worst_flow = std::max(worst_flow, std::abs(step.eps_p - cone.xi / eta_bar * dealii::trace(step.plastic_strain)) / (cone.xi / eta_bar * step.trial_size));
        return "apex";
      }
    // Cone: Delta eps_p = dg (s / (2 sqrt(J2)) + eta_bar / 3 I), dg = eps_p / xi.
    const double       dg        = step.eps_p / cone.xi;
    const Tensor<2, 3> s         = step.tau - p * identity();
    const Tensor<2, 3> direction = s / (2 * q) + cone.eta_bar / 3 * identity();
    worst_flow = std::max(worst_flow, (step.plastic_strain - dg * direction).norm() / step.trial_size);
    return "cone";
  }

  void
  sweep_checks()
  {
    std::printf("== random trial states (500 per cone): backward-Euler conditions of each branch\n");
    struct Variant
    {
      const char *           name;
      DruckerPrager::ConeFit fit;
      double                 phi, psi;
    };
    std::mt19937                           random(2026);
    std::uniform_real_distribution<double> uniform(-1, 1);
    for (const Variant v : {Variant{"outer, phi 30, psi 10", DruckerPrager::ConeFit::outer, 30, 10},
                            Variant{"inner, associative 35", DruckerPrager::ConeFit::inner, 35, 35},
                            Variant{"plane strain, phi 25, psi 0", DruckerPrager::ConeFit::plane_strain, 25, 0}})
      {
        const auto          cone = DruckerPrager::cone_from_angles(v.fit, v.phi * degree, v.psi * degree);
        const DruckerPrager model(rho0, elastic, cone, c0, H, 0);
        std::map<std::string, int> branches;
        double worst_yield = 0, worst_flow = 0, worst_dissipation = 0;
        for (int n = 0; n < 500; ++n)
          {
            const double volumetric = 0.006 * uniform(random);
            const std::array<double, 3> e = {{volumetric + 0.01 * uniform(random), volumetric + 0.01 * uniform(random), volumetric + 0.01 * uniform(random)}};
            const Tensor<2, 3> R1 = rotation(Tensor<1, 3>({uniform(random), uniform(random), uniform(random)}), 3 * uniform(random));
            const Tensor<2, 3> R2 = rotation(Tensor<1, 3>({uniform(random), uniform(random), uniform(random)}), 3 * uniform(random));
            ++branches[check_return(model, cone, one_step(model, e, R1, R2), worst_yield, worst_flow, worst_dissipation)];
          }
        std::printf("%s: %d elastic, %d cone, %d apex\n", v.name, branches["elastic"], branches["cone"], branches["apex"]);
        check(branches["elastic"] > 20 && branches["cone"] > 20 && branches["apex"] > 20, "  every branch is exercised");
        check_error(worst_yield, 1e-10, "  |Phi| / c0 after return (Phi <= 0 if elastic)");
        // 1e-11: near the apex the deviator s = tau - p I the test extracts is
        // small beside p, and its direction only good to ~1e-13.
        check_error(worst_flow, 1e-11, "  flow rule (cone), eps_p = alpha eps_v^p (apex), no plastic strain (elastic), per |eps_trial|,");
        check_error(worst_dissipation, 1e-11, "  dissipation against tau : Delta eps_p per |tau| |eps_trial|, and >= 0,");
      }
  }

  void
  cone_return_values()
  {
    std::printf("== a deviatoric trial, psi = 10 deg outer cone\n");
    const auto          cone = DruckerPrager::cone_from_angles(DruckerPrager::ConeFit::outer, 30 * degree, 10 * degree);
    const DruckerPrager model(rho0, elastic, cone, c0, H, 0);
    const Step          step = one_step(model, {{0.006, -0.004, -0.002}}, identity(), identity());
    std::printf("returned tau = diag(%.6e, %.6e, %.6e) Pa, eps_p = %.6e\n", step.tau[0][0], step.tau[1][1], step.tau[2][2], step.eps_p);
    double yield = 0, flow = 0, dissipation = 0;
    check(check_return(model, cone, step, yield, flow, dissipation) == "cone", "returns to the cone");
    check_error(yield, 1e-12, "|Phi| / c0");
    check_error(flow, 1e-12, "plastic strain along d Psi / d tau at the returned stress, relative,");
  }

  void
  viscous_checks()
  {
    std::printf("== Perzyna viscosity: dt = 1e-4 s\n");
    const auto          cone = DruckerPrager::cone_from_angles(DruckerPrager::ConeFit::outer, 30 * degree, 10 * degree);
    const DruckerPrager rate_independent(rho0, elastic, cone, c0, H, 0);
    const double        dt = 1e-4;
    for (const auto &trial : {std::array<double, 3>{{0.006, -0.004, -0.002}}, std::array<double, 3>{{0.004, 0.0035, 0.003}}})
      {
        const Step          limit = one_step(rate_independent, trial, identity(), identity(), dt);
        std::vector<double> differences;
        std::printf("trial log strains (%.4f, %.4f, %.4f)\n", trial[0], trial[1], trial[2]);
        for (const double viscosity : {1e6, 1e4, 1e2, 1.0})
          {
            const DruckerPrager viscous(rho0, elastic, cone, c0, H, viscosity);
            const Step          step = one_step(viscous, trial, identity(), identity(), dt);
            differences.push_back((step.tau - limit.tau).norm() / c0);
            // Overstress: Phi = eta_v dg / dt, dg = eps_p / xi on the cone and at the apex alike.
            const double overstress = viscous.yield_function(step.tau, step.eps_p) - viscosity * step.eps_p / cone.xi / dt;
            std::printf("  viscosity %.0e Pa s: |tau - tau_rate_independent| / c0 = %.2e\n", viscosity, differences.back());
            check_error(std::abs(overstress) / c0, 1e-10, "    Phi - eta_v dg / dt, per c0,");
          }
        const double ratio = differences[2] / differences[3];
        check(ratio > 80 && ratio < 120, "  difference falls in proportion to the viscosity");
      }
    const DruckerPrager viscous(rho0, elastic, cone, c0, H, 1e4);
    const Step          instant = one_step(viscous, {{0.006, -0.004, -0.002}}, identity(), identity(), 0);
    check(instant.eps_p == 0 && instant.plastic_strain.norm() < 1e-15, "a viscous step of zero length is elastic");
  }

  /** A loading path: compression with shear, then tension that reaches the apex. */
  Tensor<2, 3>
  loading_path(const double t)
  {
    Tensor<2, 3> F = diagonal(1 - 0.01 * std::sin(M_PI * t), 1 + 0.003 * t, 1 + 0.004 * t * t);
    F[0][1]        = 0.012 * t;
    F[2][0]        = 0.004 * std::sin(2 * t);
    return F;
  }

  void
  path_checks()
  {
    std::printf("== loaded path: consistency and objectivity\n");
    const auto          cone = DruckerPrager::cone_from_angles(DruckerPrager::ConeFit::outer, 30 * degree, 15 * degree);
    const DruckerPrager model(rho0, elastic, cone, c0, H, 0);
    const auto          records = drive_material_point(model, loading_path, 2.0, 200);
    double              worst = 0;
    unsigned int        plastic_steps = 0;
    for (unsigned int n = 1; n < records.size(); ++n)
      {
        const Tensor<2, 3> tau = dealii::determinant(records[n].F) * records[n].cauchy;
        const double       phi = model.yield_function(tau, records[n].equivalent_plastic_strain);
        if (records[n].equivalent_plastic_strain > records[n - 1].equivalent_plastic_strain)
          {
            ++plastic_steps;
            worst = std::max(worst, std::abs(phi) / c0);
          }
        else
          worst = std::max(worst, std::max(phi, 0.0) / c0);
      }
    std::printf("%u of 200 increments plastic, final eps_p %.6e, dissipated %.6e J/m^3\n",
                plastic_steps, records.back().equivalent_plastic_strain, records.back().dissipated_energy);
    check(plastic_steps > 20, "the path yields");
    check_error(worst, 1e-10, "|Phi| / c0 on plastic increments, Phi <= 0 on elastic ones,");

    const auto rotated = drive_material_point(
      model, [](const double t) { return Tensor<2, 3>(rotation(Tensor<1, 3>({-0.3, 1, 0.7}), 1.5 * t) * loading_path(t)); }, 2.0, 200);
    double worst_stress = 0, worst_state = 0;
    for (unsigned int n = 0; n < records.size(); ++n)
      {
        const Tensor<2, 3> Q = rotation(Tensor<1, 3>({-0.3, 1, 0.7}), 1.5 * records[n].time);
        worst_stress = std::max(worst_stress, (rotated[n].cauchy - Q * records[n].cauchy * dealii::transpose(Q)).norm() / std::max(records[n].cauchy.norm(), c0));
        worst_state  = std::max(worst_state, std::abs(rotated[n].equivalent_plastic_strain - records[n].equivalent_plastic_strain));
      }
    // Elastic log strains of 1e-3 come from eigenvalues of b_e near 1 and so
    // carry ~1e-13 relative round-off, which 200 increments accumulate.
    check_error(worst_stress, 1e-11, "objectivity: |sigma(QF) - Q sigma(F) Q^T| / |sigma|");
    check_error(worst_state, 1e-13, "objectivity: eps_p unchanged");
  }
} // namespace

int
main()
{
  cone_coefficient_checks();
  apex_checks();
  cone_return_values();
  sweep_checks();
  viscous_checks();
  path_checks();
  std::printf("%s\n", failures == 0 ? "all checks hold" : "SOME CHECKS FAILED");
  return failures == 0 ? 0 : 1;
}
