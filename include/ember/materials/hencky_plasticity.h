#pragma once

#include <deal.II/base/tensor.h>

#include <ember/materials/material_model.h>

#include <array>
#include <string>

namespace ember
{
  /**
   * The finite-strain kinematics shared by the plasticity models
   * (de Souza Neto, Peric & Owen 2008, sec. 14.4; Simo & Hughes 1998, ch. 9):
   * the multiplicative split F = F_e F_p with Hencky elasticity,
   *     tau = K tr(eps_e) I + 2 G dev(eps_e),   eps_e = 1/2 ln b_e,
   * tau the Kirchhoff stress and b_e = F_e F_e^T. The elastic predictor of an
   * increment is b_e,trial = F C_p^-1 F^T (C_p = F_p^T F_p, kept from the
   * previous increment); the return map of each model then works on the three
   * principal logarithmic strains of b_e,trial, whose principal directions
   * it does not change (the exponential-map return of Weber & Anand 1990 and
   * Eterovic & Bathe 1990: plastic flow integrated exactly for incompressible
   * flow, and the small-strain algorithm unchanged).
   *
   * The history is C_p^-1 (a reference-configuration tensor, so a rigid
   * rotation of F leaves it alone and the update is objective by
   * construction) stored as six symmetric components xx, yy, zz, yz, xz, xy.
   */
  namespace hencky
  {
    /** Number of doubles of C_p^-1 at the start of a model's state. */
    constexpr unsigned int n_metric_components = 6;

    /** C_p^-1 = I (a virgin point). */
    void
    initialize_inverse_plastic_metric(double *inverse_plastic_metric);

    /** The elastic predictor of an increment in principal form. */
    struct ElasticTrial
    {
      dealii::Tensor<2, 3>                F;
      double                              J = 1;
      /** Principal elastic logarithmic strains 1/2 ln(eigenvalues of b_e,trial). */
      std::array<double, 3>               log_strain{};
      /** Unit principal directions of b_e,trial (orthonormal). */
      std::array<dealii::Tensor<1, 3>, 3> direction{};
    };

    /** b_e,trial = F C_p^-1 F^T and its spectral decomposition; throws RunError if det F <= 0. */
    ElasticTrial
    elastic_trial(const dealii::Tensor<2, 3> &F, const double *inverse_plastic_metric, const std::string &model_name);

    /** Principal Kirchhoff stresses of principal elastic log strains (Pa). */
    std::array<double, 3>
    principal_kirchhoff_stress(const std::array<double, 3> &elastic_log_strain, double bulk_modulus, double shear_modulus);

    /** P of the elastic predictor itself (no return): MaterialModel::elastic_stress of the Hencky models. */
    dealii::Tensor<2, 3>
    elastic_first_piola_kirchhoff(const ElasticTrial &trial, double bulk_modulus, double shear_modulus);

    /**
     * Close an increment once the return map has found the principal elastic
     * log strains at its end: store C_p^-1 = F^-1 b_e F^-T, and return P,
     * sigma, the stored energy G |dev eps_e|^2 + K/2 (tr eps_e)^2, the wave
     * speed and the dissipated energy
     *     D = sum_i tau_i (eps_trial,i - eps_e,i) = tau : Delta eps_p,
     * the plastic work of the backward-Euler step (per reference volume,
     * since tau is the Kirchhoff stress). Computing it here from the stress
     * actually returned keeps the heat source exactly consistent with the
     * return, whatever the model.
     */
    MaterialResponse
    finish_increment(const ElasticTrial &         trial,
                     const std::array<double, 3> &elastic_log_strain,
                     double                       bulk_modulus,
                     double                       shear_modulus,
                     double                       reference_density,
                     double *                     inverse_plastic_metric);
  } // namespace hencky
} // namespace ember
