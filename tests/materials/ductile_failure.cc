// Johnson-Cook ductile failure (DuctileFailure over J2 plasticity) against
// closed forms. Perfectly plastic J2 stretched along x at a held volume ratio
// J flows at a constant triaxiality eta = K ln J / sigma_y (Hencky: the
// Kirchhoff pressure is K ln J, the Kirchhoff equivalent stress sigma_y), so
// the damage is eps_p / eps_f(eta) and the point must fail in the increment
// where the axial log strain passes eps_f(eta) + sigma_y / (3 G). Checked:
//  - the failure strain at eta = -1/3, 0, 1/3, with the rate and temperature
//    factors, and the equivalent plastic strain criterion with hardening;
//  - a failed point in tension carries nothing, in compression the intact
//    model's pressure alone;
//  - the energy account: stored + dissipated = the work done on the point;
//  - objectivity; a model without plastic strain is refused.

#include <ember/base/input_error.h>
#include <ember/materials/ductile_failure.h>
#include <ember/materials/j2_plasticity.h>
#include <ember/materials/material_point_driver.h>
#include <ember/materials/neo_hookean.h>

#include "material_test_tools.h"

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
} // namespace

int
main()
{
  failure_strain_checks();
  equivalent_strain_checks();
  failed_point_checks();
  energy_checks();
  objectivity_and_input_checks();
  std::printf("%s\n", failures == 0 ? "all checks hold" : "SOME CHECKS FAILED");
  return failures == 0 ? 0 : 1;
}
