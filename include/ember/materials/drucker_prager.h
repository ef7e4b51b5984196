#pragma once

#include <ember/materials/elastic_constants.h>
#include <ember/materials/material_model.h>

#include <string>

namespace ember
{
  /**
   * Drucker-Prager plasticity at finite strain (Hencky elasticity and the
   * exponential-map return of hencky_plasticity.h), after de Souza Neto,
   * Peric & Owen (2008), sec. 8.3.3, with the Kirchhoff stress tau in place of
   * the small-strain stress. With p = tr(tau)/3 (positive in tension) and
   * s = dev(tau):
   *   yield function   Phi = sqrt(J2(s)) + eta p - xi c(eps_p),
   *   flow potential   Psi = sqrt(J2(s)) + eta_bar p   (eta_bar = eta: associative),
   *   cohesion         c = c0 + H eps_p,  d eps_p = xi d gamma.
   * The cone's apex is at p = xi c / eta.
   *
   * Return map of a plastic step (Delta gamma the plastic multiplier):
   *   cone   Delta gamma = Phi_trial / (G + K eta eta_bar + xi^2 H + eta_v / dt),
   *          s = (1 - G Delta gamma / sqrt(J2_trial)) s_trial,
   *          p = p_trial - K eta_bar Delta gamma;
   *          valid while sqrt(J2_trial) - G Delta gamma >= 0;
   *   apex   otherwise: s = 0, and the plastic volumetric strain Delta eps_v
   *          (= eta_bar Delta gamma) solves the linear equation
   *          eta (p_trial - K Delta eps_v) - xi c(eps_p,n + alpha Delta eps_v) = eta_v Delta eps_v / (eta_bar dt),
   *          alpha = xi / eta_bar (for eta_bar = 0, psi = 0, the flow rule gives
   *          no volume change and so no apex solution; the apex is then
   *          reached as if the flow were associative, eta_bar -> eta).
   * eta_v >= 0 is the viscosity (Pa s) of Perzyna's overstress model with a
   * linear overstress function, d gamma / dt = <Phi> / eta_v (Perzyna 1966;
   * de Souza Neto et al. 2008, ch. 11), integrated by backward Euler:
   * Phi_{n+1} = eta_v Delta gamma / dt. eta_v = 0 is rate-independent
   * plasticity, and a viscous step of zero length is elastic.
   *
   * State (7 doubles): C_p^-1 (xx, yy, zz, yz, xz, xy), then eps_p.
   */
  class DruckerPrager : public MaterialModel
  {
  public:
    /** How the cone is fitted to a Mohr-Coulomb surface (de Souza Neto et al., sec. 6.4.6). */
    enum class ConeFit
    {
      outer,
      inner,
      plane_strain
    };

    /** The cone's coefficients: eta and xi of the yield function, eta_bar of the flow potential. */
    struct Cone
    {
      double eta     = 0;
      double xi      = 0;
      double eta_bar = 0;
    };

    /** eta, xi from the friction angle phi and eta_bar from the dilatancy angle psi (radians). */
    static Cone
    cone_from_angles(ConeFit fit, double friction_angle, double dilatancy_angle);

    DruckerPrager(double                  reference_density,
                  const ElasticConstants &elastic_constants,
                  const Cone &            cone,
                  double                  cohesion,
                  double                  cohesion_hardening_modulus,
                  double                  viscosity);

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

    /** Phi(tau, eps_p) (Pa), for checks of the returned stress. */
    double
    yield_function(const dealii::Tensor<2, 3> &kirchhoff_stress, double plastic_strain) const;

  private:
    const double rho0;
    const double K;
    const double G;
    const Cone   cone;
    const double c0;
    const double H;
    const double viscosity;
  };
} // namespace ember
