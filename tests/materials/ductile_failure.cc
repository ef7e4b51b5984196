// Johnson-Cook ductile failure (DuctileFailure over J2 plasticity) against
// closed forms. Perfectly plastic J2 stretched along x at a held volume ratio
// J flows at a constant triaxiality eta = K ln J / sigma_y (Hencky: the
// Kirchhoff pressure is K ln J, the Kirchhoff equivalent stress sigma_y), so
// the damage is eps_p / eps_f(eta) and the point must fail in the increment
// where the axial log strain passes eps_f(eta) + sigma_y / (3 G). Checked:
//  - the failure strain at eta = -1/3, 0, 1/3, with the rate and temperature
//    factors, and the equivalent plastic strain criterion with hardening;
//  - a failed point in tension carries nothing, in compression the intact
//    model's pressure alone, and its elastic_stress (the stable-step probe's)
//    agrees;
//  - the energy account: stored + dissipated = the work done on the point;
//  - objectivity; a model without plastic strain is refused;
//  - Mott's scatter: the median, the weakest link (a piece of twice the
//    measure survives with the square of the probability), the survival
//    function at the drawn strain, no overflow at large gamma, the empirical
//    median of 20001 draws, draws that depend on the place only, and a point
//    that fails at its drawn strain.

#include <ember/base/input_error.h>
#include <ember/materials/ductile_failure.h>
#include <ember/materials/j2_plasticity.h>
#include <ember/materials/material_point_driver.h>
#include <ember/materials/neo_hookean.h>

#include "material_test_tools.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <tuple>
#include <vector>

using namespace ember;
using namespace material_tests;
using dealii::Tensor;

namespace
{
  const double           rho0 = 8930, yield_stress = 4e8;
  const ElasticConstants elastic{1.17e11, 0.35};

  std::unique_ptr<MaterialModel>
  failing_copper(const FailureStrain &strain, const double hardening = 0)
  {
    return std::make_unique<DuctileFailure>(
      std::make_unique<J2Plasticity>(rho0, elastic, IsotropicHardening::linear(yield_stress, hardening)), strain);
  }

  /** Isochoric stretch exp(eps_end t / duration) along x at the held volume ratio J. */
  DeformationHistory
  stretch_at_volume(const double J, const double eps_end, const double duration = 1)
  {
    return [=](const double t) {
      const double e = eps_end * t / duration, s = std::cbrt(J);
      return diagonal(s * std::exp(e), s * std::exp(-e / 2), s * std::exp(-e / 2));
    };
  }

  /** The axial log strain of the first record with plastic strain and no deviatoric stress: failed (-1 if none). */
  double
  failure_log_strain(const std::vector<MaterialPointRecord> &records, const double J)
  {
    for (const auto &r : records)
      if (r.equivalent_plastic_strain > 0 && std::abs(r.cauchy[0][0] - r.cauchy[1][1]) < 1e-6 * yield_stress)
        return std::log(r.F[0][0] / std::cbrt(J));
    return -1;
  }

  void
  failure_strain_checks()
  {
    std::printf("== failure at the Johnson-Cook strain, perfectly plastic, held triaxiality\n");
    const double K = elastic.bulk_modulus(), G = elastic.shear_modulus();
    const FailureStrain copper; // OFHC copper, Johnson & Cook 1985
    // Constants with strains to failure of 0.3-0.9 over eta in [-1/3, 2/3] (copper's reach 14 in compression).
    FailureStrain modest = copper;
    modest.D1 = 0.1;
    modest.D2 = 0.5;
    modest.D3 = -1.5;
    for (const auto &[label, constants, eta] : {std::tuple{"modest", modest, -1.0 / 3},
                                                 std::tuple{"modest", modest, 0.0},
                                                 std::tuple{"modest", modest, 1.0 / 3},
                                                 std::tuple{"modest", modest, 2.0 / 3},
                                                 std::tuple{"copper", copper, 1.0 / 3},
                                                 std::tuple{"copper", copper, 2.0 / 3}})
      {
        const double J        = std::exp(eta * yield_stress / K);
        const double expected = constants(eta, 0, 293) + yield_stress / (3 * G);
        const auto   model    = failing_copper(constants);
        // 4000 increments of the stretch to 1.5 x the expected failure strain, slowly (rate factor 1).
        const unsigned int n         = 4000;
        const double       end       = 1.5 * expected;
        const auto         records   = drive_material_point(*model, stretch_at_volume(J, end, 1e4), 1e4, n);
        const double       failed_at = failure_log_strain(records, J);
        char               what[160];
        std::snprintf(what, sizeof(what), "%s, eta = %+.3f: fails at log strain %.4f (expected %.4f) within one increment",
                      label, eta, failed_at, expected);
        check(failed_at >= expected - 1e-12 && failed_at <= expected + end / n * 1.0001, what);
      }

    std::printf("== rate and temperature factors\n");
    {
      const double rate = 1e3, T = 800;
      const double eta = 0, J = 1;
      const double factor = (1 + copper.D4 * std::log(rate / copper.reference_strain_rate)) *
                            (1 + copper.D5 * (T - copper.reference_temperature) /
                                   (copper.melting_temperature - copper.reference_temperature));
      const double eps_f    = copper(eta, rate, T);
      check_error(std::abs(eps_f / copper(eta, 0, 293) - factor), 1e-14, "eps_f(0, 1e3 1/s, 800 K) / eps_f(0, 0, 293 K) = the product of the factors");
      // Driven at the plastic rate 1e3 1/s (axial = plastic once flowing): the failure moves by that factor.
      const double expected = eps_f + yield_stress / (3 * G);
      const double end      = 1.5 * expected;
      const auto   model    = failing_copper(copper);
      const auto records = drive_material_point(*model, stretch_at_volume(J, end, end / rate), end / rate, 4000, T);
      const double failed_at = failure_log_strain(records, J);
      char what[128];
      std::snprintf(what, sizeof(what), "at 1e3 1/s and 800 K fails at log strain %.4f (expected %.4f)", failed_at, expected);
      check(failed_at >= expected - 1e-12 && failed_at <= expected + end / 4000 * 1.0001, what);
    }
  }

  void
  equivalent_strain_checks()
  {
    std::printf("== equivalent plastic strain criterion, linear hardening\n");
    const double G = elastic.shear_modulus(), H = 1e9, eps_f = 0.3;
    FailureStrain constant;
    constant.D1 = eps_f;
    constant.D2 = constant.D4 = constant.D5 = 0;
    const auto   model = failing_copper(constant, H);
    // Isochoric: q = 3 G (eps - eps_p) = sigma_y + H eps_p, so eps_p = (3 G eps - sigma_y) / (3 G + H).
    const double expected = (eps_f * (3 * G + H) + yield_stress) / (3 * G);
    const double end      = 1.5 * expected;
    const auto   records  = drive_material_point(*model, stretch_at_volume(1, end, 1e4), 1e4, 3000);
    const double failed_at = failure_log_strain(records, 1);
    char what[128];
    std::snprintf(what, sizeof(what), "fails at log strain %.4f (expected %.4f) within one increment", failed_at, expected);
    check(failed_at >= expected - 1e-12 && failed_at <= expected + end / 3000 * 1.0001, what);
  }

  void
  failed_point_checks()
  {
    std::printf("== a failed point: no tension, no shear; the intact pressure in compression\n");
    FailureStrain constant;
    constant.D1 = 0.05;
    constant.D2 = constant.D4 = constant.D5 = 0;
    const auto          model = failing_copper(constant);
    std::vector<double> state(model->n_state_variables());
    model->initialize_state(state.data());
    // Stretch to failure, then pull open (tension), then squeeze (compression).
    for (unsigned int k = 1; k <= 100; ++k)
      model->update(stretch_at_volume(1, 0.1)(k / 100.0), 1e-6, 293, state.data());
    check(model->failed(state.data()), "failed after eps_p = 0.1 > 0.05");
    check(state[model->damage_index()] == 1, "damage is 1");
    // The stable-step probe's elastic_stress answers as the failed point does.
    check(model->elastic_stress(diagonal(1.3, 0.99, 0.98), 1e-6, 293, state.data()).norm() == 0,
          "elastic_stress: in tension zero too");
    const MaterialResponse pulled = model->update(diagonal(1.3, 0.99, 0.98), 1e-6, 293, state.data());
    check(pulled.first_piola_kirchhoff.norm() == 0, "in tension the stress is zero");
    const Tensor<2, 3>     squeezed_F = diagonal(0.9, 0.97, 1.02);
    const MaterialResponse squeezed   = model->update(squeezed_F, 1e-6, 293, state.data());
    const double           J = dealii::determinant(squeezed_F), K = elastic.bulk_modulus();
    // Hencky: the intact Cauchy pressure is -K ln J / J whatever the plastic state.
    const double pressure = -K * std::log(J) / J;
    Tensor<2, 3> deviator = squeezed.cauchy;
    for (unsigned int i = 0; i < 3; ++i)
      deviator[i][i] -= dealii::trace(squeezed.cauchy) / 3;
    check_error(deviator.norm() / pressure, 1e-14, "in compression no shear stress");
    check_error(std::abs(-dealii::trace(squeezed.cauchy) / 3 - pressure) / pressure, 1e-12, "in compression the pressure is -K ln J / J");
    check_error((model->elastic_stress(squeezed_F, 1e-6, 293, state.data()) - squeezed.first_piola_kirchhoff).norm() /
                  squeezed.first_piola_kirchhoff.norm(),
                1e-12,
                "elastic_stress: in compression the same pressure alone");
  }

  void
  energy_checks()
  {
    std::printf("== energy: stored + dissipated = work done, through failure and after\n");
    const double K = elastic.bulk_modulus();
    const FailureStrain copper;
    const double eta = 1.0 / 3, J = std::exp(eta * yield_stress / K);
    const auto   model = failing_copper(copper);
    // Through failure at held J, then compressed: the work of the pressure after failure is stored.
    const DeformationHistory loading = [&](const double t) {
      if (t <= 1)
        return stretch_at_volume(J, 3.5)(t);
      const double squeeze = 1 - 0.1 * (t - 1);
      return squeeze * stretch_at_volume(J, 3.5)(1.0);
    };
    const auto records = drive_material_point(*model, loading, 2.0, 8000);
    // The driver starts at F(0) = J^(1/3) I, already storing energy: the balance counts from there.
    const double initial = records[0].stored_energy + records[0].dissipated_energy;
    double       largest_work = 0;
    for (const auto &r : records)
      largest_work = std::max(largest_work, std::abs(r.external_work));
    double worst = 0, released = 0;
    for (std::size_t k = 1; k < records.size(); ++k)
      {
        const auto &r = records[k];
        worst = std::max(worst, std::abs(r.stored_energy + r.dissipated_energy - initial - r.external_work) / largest_work);
        if (records[k - 1].cauchy.norm() > 0 && dealii::trace(r.cauchy) == 0 && r.cauchy.norm() == 0)
          released = r.dissipated_energy - records[k - 1].dissipated_energy;
      }
    check(records.back().stored_energy > 0, "compressing the failed point stores energy (the pressure's work)");
    check(released > 0, "failure releases the stored elastic energy into dissipation");
    check_error(worst, 2e-3, "mismatch of stored + dissipated against the work done (trapezoidal rule), relative to the largest work");
  }

  void
  objectivity_and_input_checks()
  {
    std::printf("== objectivity; a model without plastic strain\n");
    const FailureStrain copper;
    const auto          a = failing_copper(copper), b = failing_copper(copper);
    std::vector<double> sa(a->n_state_variables()), sb(b->n_state_variables());
    a->initialize_state(sa.data());
    b->initialize_state(sb.data());
    const Tensor<2, 3> R = rotation(Tensor<1, 3>({1, 2, 3}), 0.7);
    double             worst = 0;
    for (unsigned int k = 1; k <= 400; ++k)
      {
        const Tensor<2, 3>     F  = stretch_at_volume(1.001, 3.0)(k / 400.0);
        const MaterialResponse ra = a->update(F, 1e-6, 293, sa.data());
        const MaterialResponse rb = b->update(R * F, 1e-6, 293, sb.data());
        worst = std::max(worst, relative_difference(rb.cauchy, R * ra.cauchy * dealii::transpose(R)) * (ra.cauchy.norm() > 0));
      }
    check(a->failed(sa.data()) && b->failed(sb.data()), "both fail");
    check_error(std::abs(sa[a->damage_index()] - sb[b->damage_index()]) + worst, 1e-9, "rotated: the same damage, the stress rotated");
    bool refused = false;
    try
      {
        DuctileFailure(std::make_unique<NeoHookean>(rho0, elastic), copper);
      }
    catch (const InputError &e)
      {
        refused = true;
        std::printf("  %s\n", e.what());
      }
    check(refused, "failure over neo-hookean is an input error");
  }

  void
  scatter_checks()
  {
    std::printf("== Mott's weakest-link scatter of the failure strain\n");
    MottScatter mott;
    mott.gamma          = 20;
    mott.median_strain  = 0.2;
    mott.reference_size = 1e-3;
    const double V      = 1e-6; // the reference measure in 2d, m^2
    check_error(std::abs(mott.failure_strain(V, 2, 0.5) - 0.2), 1e-14, "a piece of the reference measure at survival 1/2 fails at the median");
    check_error(std::abs(mott.failure_strain(1e-9, 3, 0.5) - 0.2), 1e-14, "in 3d the reference measure is L^3");
    double link = 0, survival = 0;
    for (const double u : {1e-9, 0.01, 0.3, 0.5, 0.9, 0.999})
      {
        link = std::max(link, std::abs(mott.failure_strain(2 * V, 2, 1 - (1 - u) * (1 - u)) - mott.failure_strain(V, 2, u)));
        // S(eps) = exp(-ln 2 (V' / V_ref) (exp(gamma eps) - 1) / (exp(gamma eps_m) - 1)) for V' = V / 4.
        const double eps = mott.failure_strain(V / 4, 2, u);
        const double S   = std::exp(-std::log(2.0) * 0.25 * std::expm1(20 * eps) / std::expm1(20 * 0.2));
        survival         = std::max(survival, std::abs(S - (1 - u)));
      }
    check_error(link, 1e-12, "weakest link: twice the measure at S^2 fails where one at S does");
    check_error(survival, 1e-13, "the survival probability at the drawn strain is 1 - u");
    MottScatter steep = mott;
    steep.gamma       = 4000; // gamma eps_m = 800: exp overflows a double
    const double e1 = steep.failure_strain(V, 2, 0.5), e2 = steep.failure_strain(V, 2, 0.999);
    check(std::isfinite(e1) && std::isfinite(e2) && std::abs(e1 - 0.2) < 1e-12 && e2 > e1, "gamma eps_m = 800: finite, the median still, increasing");

    PointSite site;
    site.measure           = V;
    site.measure_dimension = 2;
    std::vector<double> draws;
    for (unsigned int k = 0; k < 20001; ++k)
      {
        site.position = {1e-4 * k, 1e-4 * (k % 7), 0};
        draws.push_back(mott.failure_strain(site));
      }
    std::nth_element(draws.begin(), draws.begin() + 10000, draws.end());
    char what[160];
    std::snprintf(what, sizeof(what), "the median of 20001 draws over places is %.4f (0.2)", draws[10000]);
    check(std::abs(draws[10000] - 0.2) < 0.004, what);
    site.position        = {3e-3, 1e-3, 0};
    MottScatter reseeded = mott;
    reseeded.seed        = 2;
    check(mott.failure_strain(site) == mott.failure_strain(site) && reseeded.failure_strain(site) != mott.failure_strain(site),
          "a draw depends on the place and the seed only");

    // A point of the equivalent-strain law with this scatter fails at its drawn strain.
    FailureStrain constant;
    constant.D1 = 0.2;
    constant.D2 = constant.D4 = constant.D5 = 0;
    const DuctileFailure model(std::make_unique<J2Plasticity>(rho0, elastic, IsotropicHardening::linear(yield_stress, 0)),
                               constant, "equivalent plastic strain", mott);
    check(model.draws_strength(), "the failing model draws strengths");
    const double eps_f    = mott.failure_strain(site);
    const double expected = eps_f + yield_stress / (3 * elastic.shear_modulus());
    const double end      = 1.5 * expected;
    const auto   records  = drive_material_point(model, stretch_at_volume(1, end, 1e4), 1e4, 3000, 293, &site);
    const double failed_at = failure_log_strain(records, 1);
    std::snprintf(what, sizeof(what), "a point drawn eps_f = %.4f fails at log strain %.4f (expected %.4f)", eps_f, failed_at, expected);
    check(failed_at >= expected - 1e-12 && failed_at <= expected + end / 3000 * 1.0001, what);
  }
} // namespace

int
main()
{
  failure_strain_checks();
  equivalent_strain_checks();
  failed_point_checks();
  energy_checks();
  objectivity_and_input_checks();
  scatter_checks();
  std::printf("%s\n", failures == 0 ? "all checks hold" : "SOME CHECKS FAILED");
  return failures == 0 ? 0 : 1;
}
