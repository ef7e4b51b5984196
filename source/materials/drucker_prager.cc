#include <deal.II/base/symmetric_tensor.h>

#include <ember/materials/drucker_prager.h>
#include <ember/materials/hencky_plasticity.h>

#include <cmath>

namespace ember
{
  namespace
  {
    constexpr unsigned int plastic_strain_slot = hencky::n_metric_components;

    /** The pair (eta, xi) of one angle for a fit (de Souza Neto et al. 2008, sec. 6.4.6). */
    std::pair<double, double>
    coefficients(const DruckerPrager::ConeFit fit, const double angle)
    {
      switch (fit)
        {
          case DruckerPrager::ConeFit::outer:
            return {6 * std::sin(angle) / (std::sqrt(3.0) * (3 - std::sin(angle))),
                    6 * std::cos(angle) / (std::sqrt(3.0) * (3 - std::sin(angle)))};
          case DruckerPrager::ConeFit::inner:
            return {6 * std::sin(angle) / (std::sqrt(3.0) * (3 + std::sin(angle))),
                    6 * std::cos(angle) / (std::sqrt(3.0) * (3 + std::sin(angle)))};
          case DruckerPrager::ConeFit::plane_strain:
          default:
            {
              const double root = std::sqrt(9 + 12 * std::tan(angle) * std::tan(angle));
              return {3 * std::tan(angle) / root, 3 / root};
            }
        }
    }
  } // namespace

  DruckerPrager::Cone
  DruckerPrager::cone_from_angles(const ConeFit fit, const double friction_angle, const double dilatancy_angle)
  {
    Cone cone;
    std::tie(cone.eta, cone.xi) = coefficients(fit, friction_angle);
    cone.eta_bar                = coefficients(fit, dilatancy_angle).first;
    return cone;
  }

  DruckerPrager::DruckerPrager(const double            reference_density,
                               const ElasticConstants &elastic_constants,
                               const Cone &            cone,
                               const double            cohesion,
                               const double            cohesion_hardening_modulus,
                               const double            viscosity)
    : rho0(reference_density)
    , K(elastic_constants.bulk_modulus())
    , G(elastic_constants.shear_modulus())
    , cone(cone)
    , c0(cohesion)
    , H(cohesion_hardening_modulus)
    , viscosity(viscosity)
  {}

  std::string
  DruckerPrager::name() const
  {
    return "drucker-prager";
  }

  double
  DruckerPrager::density() const
  {
    return rho0;
  }

  unsigned int
  DruckerPrager::n_state_variables() const
  {
    return hencky::n_metric_components + 1;
  }

  int
  DruckerPrager::plastic_strain_index() const
  {
    return plastic_strain_slot;
  }

  void
  DruckerPrager::initialize_state(double *state) const
  {
    hencky::initialize_inverse_plastic_metric(state);
    state[plastic_strain_slot] = 0;
  }

  double
  DruckerPrager::yield_function(const dealii::Tensor<2, 3> &tau, const double eps_p) const
  {
    const double               p = dealii::trace(tau) / 3;
    const dealii::Tensor<2, 3> s = tau - p * dealii::Tensor<2, 3>(dealii::unit_symmetric_tensor<3>());
    return std::sqrt(0.5 * dealii::scalar_product(s, s)) + cone.eta * p - cone.xi * (c0 + H * eps_p);
  }

  MaterialResponse
  DruckerPrager::update(const dealii::Tensor<2, 3> &F, const double time_step, const double, double *state) const
  {
    const hencky::ElasticTrial trial = hencky::elastic_trial(F, state, name());
    const double               eps_p = state[plastic_strain_slot];

    const auto & eps_trial  = trial.log_strain;
    const double volumetric = eps_trial[0] + eps_trial[1] + eps_trial[2];
    const double p_trial    = K * volumetric;
    double       s_trial[3], s_squared = 0;
    for (unsigned int i = 0; i < 3; ++i)
      {
        s_trial[i] = 2 * G * (eps_trial[i] - volumetric / 3);
        s_squared += s_trial[i] * s_trial[i];
      }
    const double root_J2_trial = std::sqrt(0.5 * s_squared);
    const double c_n           = c0 + H * eps_p;
    const double phi_trial     = root_J2_trial + cone.eta * p_trial - cone.xi * c_n;

    std::array<double, 3> eps_elastic = eps_trial;
    double                eps_p_new   = eps_p;
    // A viscous step of zero length has no time to flow.
    const bool flows = phi_trial > 0 && (viscosity == 0 || time_step > 0);
    if (flows)
      {
        const double viscous_term = viscosity > 0 ? viscosity / time_step : 0.0;
        const double dg =
          phi_trial / (G + K * cone.eta * cone.eta_bar + cone.xi * cone.xi * H + viscous_term);
        double p, deviator_scale;
        if (root_J2_trial - G * dg >= 0)
          {
            // Return to the smooth cone: the deviator shrinks radially, the
            // pressure drops by the dilatant plastic volume change.
            deviator_scale = root_J2_trial > 0 ? 1 - G * dg / root_J2_trial : 0.0;
            p              = p_trial - K * cone.eta_bar * dg;
            eps_p_new      = eps_p + cone.xi * dg;
          }
        else
          {
            // Return to the apex: the cone's return would overshoot the axis.
            const double eta_bar  = cone.eta_bar > 0 ? cone.eta_bar : cone.eta;
            const double alpha    = cone.xi / eta_bar;
            const double d_eps_v  = (cone.eta * p_trial - cone.xi * c_n) /
                                   (cone.eta * K + cone.xi * alpha * H + viscous_term / eta_bar);
            deviator_scale = 0;
            p              = p_trial - K * d_eps_v;
            eps_p_new      = eps_p + alpha * d_eps_v;
          }
        for (unsigned int i = 0; i < 3; ++i)
          eps_elastic[i] = p / (3 * K) + deviator_scale * s_trial[i] / (2 * G);
      }

    MaterialResponse response          = hencky::finish_increment(trial, eps_elastic, K, G, rho0, state);
    state[plastic_strain_slot]         = eps_p_new;
    response.equivalent_plastic_strain = eps_p_new;
    return response;
  }

  dealii::Tensor<2, 3>
  DruckerPrager::elastic_stress(const dealii::Tensor<2, 3> &F, double, double, const double *state) const
  {
    return hencky::elastic_first_piola_kirchhoff(hencky::elastic_trial(F, state, name()), K, G);
  }
} // namespace ember
