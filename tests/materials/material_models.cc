// Neo-Hookean stresses against closed forms, P = dW/dF by finite differences,
// objectivity, the wave-speed bound against the acoustic tensor; inverted
// deformation rejected by every model (ViscoSCRAM too); elastic_stress (the
// stable-step probe) on every model; the factory builds each model and
// names the parameter at fault for bad input; the material-point driver.

#include <deal.II/base/symmetric_tensor.h>

#include <ember/base/input_error.h>
#include <ember/base/scene.h>
#include <ember/materials/drucker_prager.h>
#include <ember/materials/j2_plasticity.h>
#include <ember/materials/material_description.h>
#include <ember/materials/material_point_driver.h>
#include <ember/materials/neo_hookean.h>
#include <ember/materials/viscoscram.h>

#include "material_test_tools.h"

#include <fstream>
#include <vector>

using namespace ember;
using namespace material_tests;
using dealii::Tensor;

namespace
{
  const double rho0 = 1860;
  const ElasticConstants elastic{2.0e9, 0.35};

  /** P of a fresh point (all models start from the virgin state). */
  Tensor<2, 3>
  piola(const MaterialModel &model, const Tensor<2, 3> &F)
  {
    std::vector<double> state(model.n_state_variables());
    model.initialize_state(state.data());
    return model.update(F, 1e-6, 293, state.data()).first_piola_kirchhoff;
  }

  /**
   * Largest eigenvalue over many directions n of the spatial acoustic tensor
   * Q_ik(n) = 1/J dP_iJ/dF_kL (F^T n)_J (F^T n)_L, the tangent taken by
   * central differences: rho c^2 of the fastest wave.
   */
  double
  largest_acoustic_eigenvalue(const MaterialModel &model, const Tensor<2, 3> &F)
  {
    const double h = 1e-6;
    double       dP[3][3][3][3];
    for (unsigned int k = 0; k < 3; ++k)
      for (unsigned int L = 0; L < 3; ++L)
        {
          Tensor<2, 3> plus = F, minus = F;
          plus[k][L] += h;
          minus[k][L] -= h;
          const Tensor<2, 3> difference = (piola(model, plus) - piola(model, minus)) / (2 * h);
          for (unsigned int i = 0; i < 3; ++i)
            for (unsigned int J = 0; J < 3; ++J)
              dP[i][J][k][L] = difference[i][J];
        }
    const double J      = dealii::determinant(F);
    double       largest = 0;
    for (unsigned int a = 0; a < 40; ++a)
      for (unsigned int b = 0; b < 40; ++b)
        {
          const double         theta = M_PI * (a + 0.5) / 40, phi = 2 * M_PI * b / 40;
          Tensor<1, 3>         n;
          n[0] = std::sin(theta) * std::cos(phi);
          n[1] = std::sin(theta) * std::sin(phi);
          n[2] = std::cos(theta);
          const Tensor<1, 3>   m = dealii::transpose(F) * n;
          dealii::SymmetricTensor<2, 3> Q;
          for (unsigned int i = 0; i < 3; ++i)
            for (unsigned int k = i; k < 3; ++k)
              {
                double q = 0;
                for (unsigned int Jj = 0; Jj < 3; ++Jj)
                  for (unsigned int L = 0; L < 3; ++L)
                    q += 0.5 * (dP[i][Jj][k][L] + dP[k][Jj][i][L]) * m[Jj] * m[L];
                Q[i][k] = q / J;
              }
          const auto eigenvalues = dealii::eigenvalues(Q);
          largest                = std::max(largest, eigenvalues[0]);
        }
    return largest;
  }

  void
  neo_hookean_checks()
  {
    std::printf("== Neo-Hookean\n");
    const NeoHookean model(rho0, elastic);
    const double     mu = elastic.shear_modulus(), lambda = elastic.lame_lambda();

    // Principal stretches diag(l1, l2, l3): P_i = mu (l_i - 1/l_i) + lambda ln J / l_i.
    for (const auto &stretches : std::vector<std::array<double, 3>>{{{1.3, 0.9, 0.9}}, {{0.7, 1.05, 1.05}}, {{1.2, 0.8, 1.1}}})
      {
        const Tensor<2, 3> F = diagonal(stretches[0], stretches[1], stretches[2]);
        const double       J = stretches[0] * stretches[1] * stretches[2];
        Tensor<2, 3>       expected;
        for (unsigned int i = 0; i < 3; ++i)
          expected[i][i] = mu * (stretches[i] - 1 / stretches[i]) + lambda * std::log(J) / stretches[i];
        char what[128];
        std::snprintf(what, sizeof(what), "stretch (%.2f, %.2f, %.2f): P against closed form", stretches[0], stretches[1], stretches[2]);
        check_error(relative_difference(piola(model, F), expected), 1e-13, what);
      }

    // Uniaxial stress: the lateral stretch s with P_22 = 0 found by bisection,
    // then the axial stress from the closed form.
    {
      const double l = 1.25;
      double       low = 0.5, high = 1.0;
      for (int i = 0; i < 200; ++i)
        {
          const double s = 0.5 * (low + high);
          (mu * (s - 1 / s) + lambda * std::log(l * s * s) / s > 0 ? high : low) = s;
        }
      const double       s = 0.5 * (low + high);
      const Tensor<2, 3> P = piola(model, diagonal(l, s, s));
      const double       expected_axial = mu * (l - 1 / l) + lambda * std::log(l * s * s) / l;
      std::printf("uniaxial stress, stretch 1.25: lateral stretch %.8f, P_11 = %.6e Pa\n", s, P[0][0]);
      check_error(std::abs(P[0][0] - expected_axial) / expected_axial, 1e-13, "uniaxial stress: P_11 against closed form");
      check_error(std::abs(P[1][1]) / expected_axial, 1e-12, "uniaxial stress: lateral P_22 = 0");
    }

    // Simple shear F = I + g e1 x e2 (J = 1): sigma = mu (F F^T - I).
    {
      const double g = 0.4;
      Tensor<2, 3> F = identity();
      F[0][1]        = g;
      std::vector<double> no_state;
      const MaterialResponse response = model.update(F, 0, 293, no_state.data());
      Tensor<2, 3>           expected;
      expected[0][0] = mu * g * g;
      expected[0][1] = expected[1][0] = mu * g;
      check_error(relative_difference(response.cauchy, expected), 1e-13, "simple shear 0.4: Cauchy stress against mu (b - I)");
    }

    // P = dW/dF by fourth-order central differences at a general F.
    {
      Tensor<2, 3> F;
      const double values[3][3] = {{1.1, 0.2, -0.05}, {0.03, 0.92, 0.1}, {-0.1, 0.07, 1.04}};
      for (unsigned int i = 0; i < 3; ++i)
        for (unsigned int j = 0; j < 3; ++j)
          F[i][j] = values[i][j];
      const double h = 1e-4;
      Tensor<2, 3> dW;
      for (unsigned int i = 0; i < 3; ++i)
        for (unsigned int j = 0; j < 3; ++j)
          {
            auto W = [&](const double shift) {
              Tensor<2, 3> G = F;
              G[i][j] += shift;
              return model.stored_energy(G);
            };
            dW[i][j] = (-W(2 * h) + 8 * W(h) - 8 * W(-h) + W(-2 * h)) / (12 * h);
          }
      check_error(relative_difference(piola(model, F), dW), 1e-8, "general F: P against finite-difference dW/dF");

      std::vector<double> no_state;
      check_error(std::abs(model.update(F, 0, 293, no_state.data()).stored_energy - model.stored_energy(F)) / model.stored_energy(F),
                  1e-15,
                  "general F: response's stored energy is W(F)");

      // Objectivity: F -> Q F rotates sigma to Q sigma Q^T and P to Q P.
      const Tensor<2, 3>     Q        = rotation(Tensor<1, 3>({0.3, -0.5, 0.8}), 1.1);
      const MaterialResponse original = model.update(F, 0, 293, no_state.data());
      const MaterialResponse rotated  = model.update(Q * F, 0, 293, no_state.data());
      check_error(relative_difference(rotated.cauchy, Q * original.cauchy * dealii::transpose(Q)), 1e-12, "objectivity: rotated Cauchy stress");
      check_error(relative_difference(rotated.first_piola_kirchhoff, Q * original.first_piola_kirchhoff), 1e-12, "objectivity: rotated P");
      check_error(std::abs(rotated.stored_energy - original.stored_energy) / original.stored_energy, 1e-13, "objectivity: stored energy unchanged");
    }

    // Wave speed: sqrt((K + 4/3 G) / rho0) at F = I, and a bound of the
    // acoustic tensor's fastest wave in deformed states.
    {
      std::vector<double> no_state;
      const double        at_rest = model.update(identity(), 0, 293, no_state.data()).wave_speed;
      const double        expected =
        std::sqrt((elastic.bulk_modulus() + 4. / 3. * elastic.shear_modulus()) / rho0);
      std::printf("wave speed at rest: %.6f m/s\n", at_rest);
      check_error(std::abs(at_rest - expected) / expected, 1e-14, "wave speed at rest against sqrt((K + 4/3 G)/rho0)");
      for (const Tensor<2, 3> &F : {diagonal(0.8, 1, 1), diagonal(1.2, 0.95, 0.95), Tensor<2, 3>(identity() + 0.3 * dealii::outer_product(Tensor<1, 3>({1, 0, 0}), Tensor<1, 3>({0, 1, 0})))})
        {
          const double J     = dealii::determinant(F);
          const double c     = model.update(F, 0, 293, no_state.data()).wave_speed;
          const double exact = std::sqrt(largest_acoustic_eigenvalue(model, F) / (rho0 / J));
          std::printf("J = %.4f: wave speed bound / acoustic-tensor speed = %.3f\n", J, c / exact);
          check(c >= exact * (1 - 1e-6), "  the bound holds");
        }
      const double stretched = model.update(diagonal(30, 1, 1), 0, 293, no_state.data()).wave_speed;
      check(std::isfinite(stretched) && stretched > 0, "extreme tension (J = 30): wave speed finite and positive");
    }
  }

  void
  hencky_wave_speed_checks()
  {
    std::printf("== Hencky models: wave speed of the elastic response\n");
    // A yield stress far above the stresses reached: the J2 model is elastic.
    const J2Plasticity model(rho0, elastic, IsotropicHardening::linear(1e12, 0));
    for (const Tensor<2, 3> &F : {identity(), diagonal(0.8, 1, 1), diagonal(1.15, 0.97, 0.97)})
      {
        std::vector<double> state(model.n_state_variables());
        model.initialize_state(state.data());
        const double J     = dealii::determinant(F);
        const double c     = model.update(F, 0, 293, state.data()).wave_speed;
        const double exact = std::sqrt(largest_acoustic_eigenvalue(model, F) / (rho0 / J));
        std::printf("J = %.4f: wave speed bound / acoustic-tensor speed = %.3f\n", J, c / exact);
        check(c >= exact * (1 - 1e-6), "  the bound holds");
      }
  }

  /** One of each mechanical model (ViscoSCRAM with two Maxwell elements), for the checks every model must pass. */
  struct EveryModel
  {
    const NeoHookean    neo_hookean{rho0, elastic};
    const J2Plasticity  j2{rho0, elastic, IsotropicHardening::linear(1e8, 0)};
    const DruckerPrager drucker_prager{
      rho0, elastic, DruckerPrager::cone_from_angles(DruckerPrager::ConeFit::outer, 0.5, 0.2), 1e7, 0, 0};
    const ViscoScram viscoscram{rho0, two_element_pbx()};

    static ViscoScramParameters
    two_element_pbx()
    {
      ViscoScramParameters pbx;
      pbx.shear_moduli     = {350e6, 173.9e6};
      pbx.relaxation_rates = {0, 7.32e3};
      return pbx;
    }

    std::vector<const MaterialModel *>
    all() const
    {
      return {&neo_hookean, &j2, &drucker_prager, &viscoscram};
    }
  };

  void
  inverted_deformation_checks()
  {
    std::printf("== det F <= 0\n");
    const EveryModel models;
    for (const MaterialModel *model : models.all())
      {
        std::vector<double> state(model->n_state_variables());
        model->initialize_state(state.data());
        try
          {
            model->update(diagonal(-1, 1, 1), 0, 293, state.data());
            check(false, model->name() + " throws RunError");
          }
        catch (const RunError &e)
          {
            std::printf("%s\n", e.what());
            check(std::string(e.what()).find(model->name()) != std::string::npos, model->name() + " throws RunError naming the model");
          }
      }
  }

  /** |A - B| / |B|, or |A| if B vanishes. */
  double
  relative_difference(const Tensor<2, 3> &A, const Tensor<2, 3> &B)
  {
    return (A - B).norm() / (B.norm() > 0 ? B.norm() : 1.0);
  }

  /**
   * MaterialModel::elastic_stress, the stable-step probe's stress, on every
   * model, at a point sheared to gamma = 0.3 (well past yield for J2 and
   * Drucker-Prager): at the committed F it is the stress update() gave; it
   * leaves the history alone; further shear meets the elastic tangent, over
   * twice the return's (here G against almost 0 for perfectly plastic J2,
   * 3 times the return's for Drucker-Prager), and shear back meets the same
   * tangent as update() (unloading is elastic).
   */
  void
  elastic_stress_checks()
  {
    std::printf("== elastic_stress (the stable-step probe)\n");
    const EveryModel models;
    for (const MaterialModel *model : models.all())
      {
        const bool          returns = model == &models.j2 || model == &models.drucker_prager;
        std::vector<double> state(model->n_state_variables());
        model->initialize_state(state.data());
        const auto sheared = [](const double gamma) {
          return Tensor<2, 3>(identity() + gamma * dealii::outer_product(Tensor<1, 3>({1, 0, 0}), Tensor<1, 3>({0, 1, 0})));
        };
        const double gamma = 0.3;
        Tensor<2, 3> F, P;
        for (unsigned int n = 1; n <= 100; ++n)
          {
            F = sheared(gamma * n / 100);
            P = model->update(F, 1e-6, 293, state.data()).first_piola_kirchhoff;
          }
        const std::vector<double> committed = state;
        const std::string         name      = model->name();
        check_error(relative_difference(model->elastic_stress(F, 0, 293, state.data()), P), 1e-12,
                    name + ": elastic_stress at the committed F is update()'s stress");
        const auto tangent = [&](const double d_gamma, const bool elastic) {
          const Tensor<2, 3> F_next = sheared(gamma + d_gamma);
          std::vector<double> copy  = committed;
          const Tensor<2, 3>  P_next = elastic ? model->elastic_stress(F_next, 0, 293, committed.data()) :
                                                model->update(F_next, 0, 293, copy.data()).first_piola_kirchhoff;
          return (P_next[0][1] - P[0][1]) / d_gamma;
        };
        check(state == committed, name + ": elastic_stress leaves the history alone");
        const double elastic_tangent = tangent(1e-6, true), return_tangent = tangent(1e-6, false);
        check(returns ? elastic_tangent > 2 * std::abs(return_tangent) :
                        std::abs(elastic_tangent / return_tangent - 1) < 1e-6,
              name + (returns ? ": further loading meets a tangent over twice the return's" :
                                ": further loading meets update()'s own tangent"));
        check_error(std::abs(tangent(-1e-6, true) / tangent(-1e-6, false) - 1), 1e-6,
                    name + ": unloading meets update()'s tangent");
      }
  }

  /** The mechanical model of a scene holding @p lines in its Material section, or the InputError's message. */
  std::string
  build(const std::string &lines, std::unique_ptr<MaterialModel> *model = nullptr)
  {
    {
      std::ofstream prm("material.prm");
      prm << "subsection Material\n  set Density = 1860\n" << lines << "end\n";
    }
    dealii::ParameterHandler parameters;
    MaterialDescription::declare_parameters(parameters);
    try
      {
        const Scene scene(parameters, "material.prm", {});
        auto        built = MaterialDescription(scene).create_mechanical_model();
        const std::string description =
          built->name() + ", " + std::to_string(built->n_state_variables()) + " state variables, plastic strain at " +
          std::to_string(built->plastic_strain_index()) + ", density " + std::to_string(built->density());
        if (model)
          *model = std::move(built);
        return description;
      }
    catch (const InputError &e)
      {
        return std::string("InputError: ") + e.what();
      }
  }

  void
  factory_checks()
  {
    std::printf("== create_material\n");
    for (const std::string model : {"neo-hookean", "j2", "drucker-prager", "viscoscram"})
      std::printf("%s\n", build("    set Model = " + model + "\n").c_str());
    std::printf("%s\n", build("    set Model = j2\n    subsection J2\n      set Hardening = johnson-cook\n    end\n").c_str());

    const std::vector<std::string> bad = {
      "    set Density = 0\n",
      "    set Young's modulus = -1e9\n",
      "    set Poisson ratio = 0.5\n",
      "    set Poisson ratio = -1.2\n",
      "    set Model = j2\n    subsection J2\n      set Yield stress = -1e6\n    end\n",
      "    set Model = j2\n    subsection J2\n      set Hardening modulus = -1\n    end\n",
      "    set Model = j2\n    subsection J2\n      set Hardening = johnson-cook\n      subsection Johnson-Cook\n        set Melting temperature = 200\n      end\n    end\n",
      "    set Model = j2\n    subsection J2\n      set Hardening = johnson-cook\n      subsection Johnson-Cook\n        set n = 0\n      end\n    end\n",
      "    set Model = drucker-prager\n    subsection Drucker-Prager\n      set Cohesion = 0\n    end\n",
      "    set Model = drucker-prager\n    subsection Drucker-Prager\n      set Friction angle = 20\n      set Dilatancy angle = 25\n    end\n",
      "    set Model = drucker-prager\n    subsection Drucker-Prager\n      set Friction angle = 90\n    end\n",
      "    set Model = drucker-prager\n    subsection Drucker-Prager\n      set Viscosity = -1\n    end\n",
      "    set Model = viscoscram\n    subsection ViscoSCRAM\n      set Relaxation rates = 0, 1e4\n    end\n",
      "    set Model = viscoscram\n    subsection ViscoSCRAM\n      set Crack friction = 1.3\n    end\n",
      "    set Model = viscoscram\n    subsection ViscoSCRAM\n      set Viscoplasticity = drucker-prager\n      set Friction angle = 90\n    end\n",
    };
    for (const auto &lines : bad)
      {
        const std::string message = build(lines);
        std::printf("%s\n", message.c_str());
        check(message.rfind("InputError: material.prm:", 0) == 0, "  rejected, naming file and line");
      }

    // A model no one registered is refused by name, not replaced by another.
    {
      std::ofstream prm("material.prm");
      prm << "subsection Material\nend\n";
    }
    dealii::ParameterHandler parameters;
    MaterialDescription::declare_parameters(parameters);
    const Scene scene(parameters, "material.prm", {});
    try
      {
        create_material_model("viscoscram-draft", scene, "Material", 1860);
        check(false, "an unknown model is refused");
      }
    catch (const InputError &e)
      {
        std::printf("InputError: %s\n", e.what());
        check(std::string(e.what()).find("viscoscram-draft") != std::string::npos, "an unknown model is refused by name");
      }

    // The parameters reach the model: a built J2 model yields where its
    // yield stress says (uniaxial strain: q = 2 G eps until yield).
    std::unique_ptr<MaterialModel> model;
    build("    set Model = j2\n    set Young's modulus = 1e10\n    set Poisson ratio = 0.25\n    subsection J2\n      set Yield stress = 4e7\n    end\n", &model);
    std::vector<double> state(model->n_state_variables());
    model->initialize_state(state.data());
    const double G = 1e10 / 2.5, first_yield = 4e7 / (2 * G);
    model->update(diagonal(std::exp(0.99 * first_yield), 1, 1), 0, 293, state.data());
    const double before = state[model->plastic_strain_index()];
    model->update(diagonal(std::exp(1.01 * first_yield), 1, 1), 0, 293, state.data());
    const double after = state[model->plastic_strain_index()];
    check(before == 0 && after > 0, "scene's J2 model first yields at log strain sigma_y0 / (2 G)");
  }

  void
  driver_checks()
  {
    std::printf("== material-point driver\n");
    const NeoHookean model(rho0, elastic);
    // A table: stretch to 1.2 and back; the elastic work must return to 0
    // and the work equal the stored energy, to the trapezoidal rule's error.
    const DeformationHistory history = tabulated_deformation({0, 1, 2}, {identity(), diagonal(1.2, 1, 1), identity()});
    for (const unsigned int n : {20u, 40u, 80u})
      {
        const auto records = drive_material_point(model, history, 1.0, n);
        const MaterialPointRecord &end = records.back();
        std::printf("%3u increments: work %.6e, stored %.6e J/m^3, relative gap %.2e\n",
                    n, end.external_work, end.stored_energy, std::abs(end.external_work - end.stored_energy) / end.stored_energy);
      }
    const auto coarse = drive_material_point(model, history, 1.0, 40);
    const auto fine   = drive_material_point(model, history, 1.0, 80);
    const double gap_coarse = std::abs(coarse.back().external_work - coarse.back().stored_energy);
    const double gap_fine   = std::abs(fine.back().external_work - fine.back().stored_energy);
    check(gap_coarse / gap_fine > 3.5 && gap_coarse / gap_fine < 4.5, "trapezoidal work converges at second order");
    const auto cycle = drive_material_point(model, history, 2.0, 80);
    check_error(std::abs(cycle.back().external_work) / coarse.back().stored_energy, 1e-3, "closed elastic cycle: net work / peak energy");
    check(cycle.size() == 81 && cycle.back().time == 2.0, "driver: one record per increment plus the initial one");
  }
} // namespace

int
main()
{
  neo_hookean_checks();
  hencky_wave_speed_checks();
  inverted_deformation_checks();
  elastic_stress_checks();
  factory_checks();
  driver_checks();
  std::printf("%s\n", failures == 0 ? "all checks hold" : "SOME CHECKS FAILED");
  return failures == 0 ? 0 : 1;
}
