#include <ember/base/input_error.h>
#include <ember/materials/hencky_plasticity.h>
#include <ember/materials/j2_plasticity.h>

#include <cmath>

namespace ember
{
  namespace
  {
    constexpr unsigned int plastic_strain_slot = hencky::n_metric_components;
  }

  J2Plasticity::J2Plasticity(const double              reference_density,
                             const ElasticConstants &  elastic_constants,
                             const IsotropicHardening &hardening)
    : rho0(reference_density)
    , K(elastic_constants.bulk_modulus())
    , G(elastic_constants.shear_modulus())
    , hardening(hardening)
  {}

  std::string
  J2Plasticity::name() const
  {
    return "j2";
  }

  double
  J2Plasticity::density() const
  {
    return rho0;
  }

  unsigned int
  J2Plasticity::n_state_variables() const
  {
    return hencky::n_metric_components + 1;
  }

  int
  J2Plasticity::plastic_strain_index() const
  {
    return plastic_strain_slot;
  }

  void
  J2Plasticity::initialize_state(double *state) const
  {
    hencky::initialize_inverse_plastic_metric(state);
    state[plastic_strain_slot] = 0;
  }

  double
  J2Plasticity::plastic_multiplier(const double q_trial,
                                   const double eps_p,
                                   const double time_step,
                                   const double T) const
  {
    const bool use_rate = hardening.rate_dependent() && time_step > 0;
    // residual(dg) = q_trial - 3 G dg - sigma_y(eps_p + dg, dg / dt, T) falls
    // strictly with dg, is > 0 at dg = 0 (the step is plastic) and <= 0 at
    // q_trial / (3 G) (sigma_y >= 0): exactly one root in the bracket.
    double lower = 0, upper = q_trial / (3 * G);
    double dg    = 0;
    for (unsigned int iteration = 0; iteration < 200; ++iteration)
      {
        double       d_strain, d_rate;
        const double rate     = use_rate ? dg / time_step : 0.0;
        const double residual = q_trial - 3 * G * dg - hardening.flow_stress(eps_p + dg, rate, T, &d_strain, &d_rate);
        if (std::abs(residual) <= 1e-14 * q_trial || upper - lower <= 1e-16 * upper)
          return dg;
        if (residual > 0)
          lower = dg;
        else
          upper = dg;
        const double slope = 3 * G + d_strain + (use_rate ? d_rate / time_step : 0.0);
        double       next  = dg + residual / slope;
        // Newton where it stays in the bracket, bisection where it would not
        // (near dg = 0 the Johnson-Cook slopes are unbounded).
        if (!(next > lower && next <= upper))
          next = 0.5 * (lower + upper);
        dg = next;
      }
    throw RunError("material model j2: the return map did not converge (trial stress " + std::to_string(q_trial) + " Pa)");
  }

  MaterialResponse
  J2Plasticity::update(const dealii::Tensor<2, 3> &F, const double time_step, const double T, double *state) const
  {
    const hencky::ElasticTrial trial = hencky::elastic_trial(F, state, name());
    const double               eps_p = state[plastic_strain_slot];

    const auto & eps_trial  = trial.log_strain;
    const double volumetric = eps_trial[0] + eps_trial[1] + eps_trial[2];
    double       s_trial[3], norm_squared = 0;
    for (unsigned int i = 0; i < 3; ++i)
      {
        s_trial[i] = 2 * G * (eps_trial[i] - volumetric / 3);
        norm_squared += s_trial[i] * s_trial[i];
      }
    const double q_trial = std::sqrt(1.5 * norm_squared);

    std::array<double, 3> eps_elastic = eps_trial;
    double                dg          = 0;
    // The trial check is at zero plastic rate: a step that only just yields
    // has a vanishing rate, so the Johnson-Cook rate factor is 1 there.
    if (q_trial > hardening.flow_stress(eps_p, 0, T))
      {
        dg = plastic_multiplier(q_trial, eps_p, time_step, T);
        for (unsigned int i = 0; i < 3; ++i)
          eps_elastic[i] -= dg * 1.5 * s_trial[i] / q_trial;
      }

    MaterialResponse response = hencky::finish_increment(trial, eps_elastic, K, G, rho0, state);
    state[plastic_strain_slot]          = eps_p + dg;
    response.equivalent_plastic_strain  = eps_p + dg;
    return response;
  }

  dealii::Tensor<2, 3>
  J2Plasticity::elastic_stress(const dealii::Tensor<2, 3> &F, double, double, const double *state) const
  {
    return hencky::elastic_first_piola_kirchhoff(hencky::elastic_trial(F, state, name()), K, G);
  }
} // namespace ember
