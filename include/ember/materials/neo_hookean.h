#pragma once

#include <ember/materials/elastic_constants.h>
#include <ember/materials/material_model.h>

namespace ember
{
  /**
   * Compressible Neo-Hookean solid (for example Simo & Hughes 1998, ch. 9;
   * de Souza Neto, Peric & Owen 2008, sec. 13.5) with stored energy per unit
   * reference volume
   *     W(F) = mu/2 (tr C - 3) - mu ln J + lambda/2 (ln J)^2,   C = F^T F,
   * and first Piola-Kirchhoff stress
   *     P = dW/dF = mu (F - F^-T) + lambda ln J F^-T.
   * mu and lambda are the Lame constants of the small-strain limit, so E and
   * nu keep their usual meaning. No history: n_state_variables() is 0.
   */
  class NeoHookean : public MaterialModel
  {
  public:
    NeoHookean(double reference_density, const ElasticConstants &elastic_constants);

    std::string
    name() const override;
    double
    density() const override;
    unsigned int
    n_state_variables() const override;
    void
    initialize_state(double *state) const override;
    MaterialResponse
    update(const dealii::Tensor<2, 3> &F, double time_step, double temperature, double *state) const override;

    /** W(F) (J/m^3), also used by the tests' finite-difference check of P. */
    double
    stored_energy(const dealii::Tensor<2, 3> &F) const;

  private:
    const double rho0;
    const double mu;
    const double lambda;
  };
} // namespace ember
