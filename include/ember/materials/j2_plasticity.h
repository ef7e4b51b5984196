#pragma once

#include <ember/materials/elastic_constants.h>
#include <ember/materials/isotropic_hardening.h>
#include <ember/materials/material_model.h>

namespace ember
{
  /**
   * von Mises (J2) plasticity at finite strain: multiplicative split, Hencky
   * elasticity and the exponential-map return (see hencky_plasticity.h),
   * with isotropic hardening (linear or Johnson-Cook).
   *
   * In principal logarithmic strain space the return is the small-strain
   * radial return (de Souza Neto, Peric & Owen 2008, box 7.3; Simo & Hughes
   * 1998, sec. 3.3): with the trial deviator s_tr = 2 G dev(eps_e,trial) and
   * q_tr = sqrt(3/2) |s_tr|, the plastic multiplier Delta gamma (the increment
   * of eps_p) solves
   *     q_tr - 3 G Delta gamma = sigma_y(eps_p,n + Delta gamma, Delta gamma / dt, T),
   * a scalar Newton iteration safeguarded by bisection on [0, q_tr / (3 G)],
   * where the left side falls and the right side rises (one step for linear
   * hardening). Then eps_e = eps_e,trial - Delta gamma 3/2 s_tr / q_tr.
   * The plastic work of the step is Delta gamma sigma_y = tau : Delta eps_p.
   *
   * State (7 doubles): C_p^-1 (xx, yy, zz, yz, xz, xy), then eps_p.
   * A time step <= 0 makes the Johnson-Cook rate factor 1.
   */
  class J2Plasticity : public MaterialModel
  {
  public:
    J2Plasticity(double reference_density, const ElasticConstants &elastic_constants, const IsotropicHardening &hardening);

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
    dealii::Tensor<2, 3>
    elastic_stress(const dealii::Tensor<2, 3> &F, double time_step, double temperature, const double *state) const override;
    int
    plastic_strain_index() const override;

  private:
    const double             rho0;
    const double             K;
    const double             G;
    const IsotropicHardening hardening;

    /** The plastic multiplier of a plastic step whose trial equivalent stress is q_trial. */
    double
    plastic_multiplier(double q_trial, double plastic_strain, double time_step, double temperature) const;
  };
} // namespace ember
