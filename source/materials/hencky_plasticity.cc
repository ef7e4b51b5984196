#include <deal.II/base/symmetric_tensor.h>

#include <ember/base/symmetric_eigen.h>
#include <ember/materials/elastic_constants.h>
#include <ember/materials/hencky_plasticity.h>
#include <ember/materials/symmetric_components.h>

#include <algorithm>
#include <cmath>

namespace ember
{
  namespace hencky
  {
    using symmetric_components::pack;
    using symmetric_components::unpack;

    void
    initialize_inverse_plastic_metric(double *inverse_plastic_metric)
    {
      pack(dealii::unit_symmetric_tensor<3>(), inverse_plastic_metric);
    }

    ElasticTrial
    elastic_trial(const dealii::Tensor<2, 3> &F, const double *inverse_plastic_metric, const std::string &model_name)
    {
      ElasticTrial trial;
      trial.F = F;
      trial.J = admissible_jacobian(F, model_name);

      const dealii::Tensor<2, 3> b_trial = F * dealii::Tensor<2, 3>(unpack(inverse_plastic_metric)) * dealii::transpose(F);
      // Accurate to round-off for close or equal eigenvalues, which uniaxial
      // and hydrostatic states always have (the closed-form solvers are not).
      const SymmetricEigenpairs eigen = symmetric_eigenpairs(dealii::symmetrize(b_trial));
      for (unsigned int i = 0; i < 3; ++i)
        {
          if (!(eigen.values[i] > 0))
            throw RunError("material model " + model_name + ": elastic left Cauchy-Green tensor is not positive definite");
          trial.log_strain[i] = 0.5 * std::log(eigen.values[i]);
          trial.direction[i]  = eigen.vectors[i];
        }
      return trial;
    }

    std::array<double, 3>
    principal_kirchhoff_stress(const std::array<double, 3> &eps, const double K, const double G)
    {
      const double volumetric = eps[0] + eps[1] + eps[2];
      std::array<double, 3> tau;
      for (unsigned int i = 0; i < 3; ++i)
        tau[i] = K * volumetric + 2 * G * (eps[i] - volumetric / 3);
      return tau;
    }

    dealii::Tensor<2, 3>
    elastic_first_piola_kirchhoff(const ElasticTrial &trial, const double K, const double G)
    {
      const std::array<double, 3> tau_principal = principal_kirchhoff_stress(trial.log_strain, K, G);
      dealii::Tensor<2, 3>        tau;
      for (unsigned int i = 0; i < 3; ++i)
        tau += tau_principal[i] * dealii::outer_product(trial.direction[i], trial.direction[i]);
      return tau * dealii::transpose(dealii::invert(trial.F));
    }

    MaterialResponse
    finish_increment(const ElasticTrial &         trial,
                     const std::array<double, 3> &eps,
                     const double                 K,
                     const double                 G,
                     const double                 rho0,
                     double *                     inverse_plastic_metric)
    {
      const std::array<double, 3> tau_principal = principal_kirchhoff_stress(eps, K, G);

      dealii::Tensor<2, 3> tau, b_e;
      for (unsigned int i = 0; i < 3; ++i)
        {
          const dealii::Tensor<2, 3> projector = dealii::outer_product(trial.direction[i], trial.direction[i]);
          tau += tau_principal[i] * projector;
          b_e += std::exp(2 * eps[i]) * projector;
        }

      const dealii::Tensor<2, 3> F_inv = dealii::invert(trial.F);
      pack(dealii::symmetrize(F_inv * b_e * dealii::transpose(F_inv)), inverse_plastic_metric);

      MaterialResponse response;
      response.first_piola_kirchhoff = tau * dealii::transpose(F_inv);
      response.cauchy                = tau / trial.J;

      const double volumetric = eps[0] + eps[1] + eps[2];
      double       deviatoric_squared = 0, dissipation = 0, largest_stress = 0;
      for (unsigned int i = 0; i < 3; ++i)
        {
          deviatoric_squared += (eps[i] - volumetric / 3) * (eps[i] - volumetric / 3);
          dissipation += tau_principal[i] * (trial.log_strain[i] - eps[i]);
          largest_stress = std::max(largest_stress, std::abs(tau_principal[i]));
        }
      response.stored_energy     = G * deviatoric_squared + K / 2 * volumetric * volumetric;
      response.dissipated_energy = dissipation;

      // A longitudinal wave along principal direction a of the Hencky law has
      // rho c^2 = (K + 4/3 G - tau_a) / J (tangent plus initial stress).
      // Replacing -tau_a by the largest principal |tau| covers every principal
      // direction; the acoustic-tensor check of tests/materials/material_models
      // finds it above the fastest wave in other directions too. The elastic
      // response is the stiffest: plastic flow only softens. At F = I this is
      // sqrt((K + 4/3 G) / rho0).
      const double rho       = rho0 / trial.J;
      response.wave_speed    = std::sqrt((K + 4. / 3. * G + largest_stress) / trial.J / rho);
      return response;
    }
  } // namespace hencky
} // namespace ember
