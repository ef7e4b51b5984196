// Johnson-Cook ductile failure over any plastic model: damage summed from the
// plastic strain increments, and a failed point that carries only pressure.

#include <ember/base/input_error.h>
#include <ember/materials/ductile_failure.h>

#include <algorithm>
#include <cmath>

namespace ember
{
  double
  FailureStrain::operator()(const double triaxiality, const double plastic_strain_rate, const double temperature) const
  {
    const double rate_ratio = std::max(plastic_strain_rate / reference_strain_rate, 1.0);
    const double homologous =
      std::clamp((temperature - reference_temperature) / (melting_temperature - reference_temperature), 0.0, 1.0);
    return (D1 + D2 * std::exp(D3 * triaxiality)) * (1 + D4 * std::log(rate_ratio)) * (1 + D5 * homologous);
  }

  namespace
  {
    /** Where damage, the failed flag, J, p and the stored energy sit after the intact model's state. */
    enum FailureState : unsigned int
    {
      damage,
      failed_flag,
      last_J,
      last_pressure,
      failed_stored_energy,
      strain_factor,
      n_failure_state
    };

    /** The pressure of Cauchy stress @p sigma where it compresses, else 0: all a failed point keeps. */
    double
    compressive_pressure(const dealii::Tensor<2, 3> &sigma)
    {
      return std::max(-dealii::trace(sigma) / 3, 0.0);
    }

    /** P = -p J F^-T, the first Piola-Kirchhoff stress of sigma = -p I. */
    dealii::Tensor<2, 3>
    hydrostatic_first_piola_kirchhoff(const dealii::Tensor<2, 3> &F, const double pressure)
    {
      return -pressure * dealii::determinant(F) * dealii::transpose(dealii::invert(F));
    }

    /** sigma_m / sigma_eq of @p sigma (0 where it has no deviator). */
    double
    triaxiality(const dealii::Tensor<2, 3> &sigma)
    {
      const double         mean = dealii::trace(sigma) / 3;
      dealii::Tensor<2, 3> s    = sigma;
      for (unsigned int i = 0; i < 3; ++i)
        s[i][i] -= mean;
      const double equivalent = std::sqrt(1.5 * dealii::scalar_product(s, s));
      return equivalent > 0 ? mean / equivalent : 0.0;
    }
  } // namespace

  DuctileFailure::DuctileFailure(std::unique_ptr<MaterialModel> intact_model,
                                 const FailureStrain &          strain,
                                 const std::string &            law_name,
                                 std::optional<MottScatter>     strength_scatter)
    : intact(std::move(intact_model))
    , failure_strain(strain)
    , law(law_name)
    , scatter(strength_scatter)
  {
    if (intact->plastic_strain_index() < 0)
      throw InputError("Material/Failure: the damage grows with plastic strain, which the " + intact->name() +
                       " model has none of (choose a plastic Material/Model)");
  }

  std::string
  DuctileFailure::name() const
  {
    return intact->name() + " failing by " + law;
  }

  double
  DuctileFailure::density() const
  {
    return intact->density();
  }

  unsigned int
  DuctileFailure::offset() const
  {
    return intact->n_state_variables();
  }

  unsigned int
  DuctileFailure::n_state_variables() const
  {
    return offset() + n_failure_state;
  }

  void
  DuctileFailure::initialize_state(double *state) const
  {
    intact->initialize_state(state);
    double *failure       = state + offset();
    failure[damage]       = 0;
    failure[failed_flag]  = 0;
    failure[last_J]       = 1;
    failure[last_pressure] = 0;
    failure[failed_stored_energy] = 0;
    failure[strain_factor]        = 1;
  }

  bool
  DuctileFailure::draws_strength() const
  {
    return scatter.has_value();
  }

  void
  DuctileFailure::draw_strength(double *state, const PointSite &site) const
  {
    if (scatter)
      state[offset() + strain_factor] = scatter->failure_strain(site) / scatter->median_strain;
  }

  int
  DuctileFailure::plastic_strain_index() const
  {
    return intact->plastic_strain_index();
  }

  int
  DuctileFailure::damage_index() const
  {
    return static_cast<int>(offset()) + damage;
  }

  bool
  DuctileFailure::failed(const double *state) const
  {
    return state[offset() + failed_flag] > 0;
  }

  MaterialResponse
  DuctileFailure::update(const dealii::Tensor<2, 3> &F,
                         const double                time_step,
                         const double                temperature,
                         double *                    state) const
  {
    double *       failure         = state + offset();
    const double   plastic_before  = state[intact->plastic_strain_index()];
    MaterialResponse response      = intact->update(F, time_step, temperature, state);
    if (failure[failed_flag] > 0)
      return failed_response(F, response, failure);

    const double increment = response.equivalent_plastic_strain - plastic_before;
    if (increment > 0)
      {
        const double rate = time_step > 0 ? increment / time_step : 0.0;
        failure[damage] +=
          increment / (failure[strain_factor] * failure_strain(triaxiality(response.cauchy), rate, temperature));
      }
    if (failure[damage] < 1)
      return response;

    // Failure: the elastic energy stored now is released as the work of
    // fracture; the pressure's work counts from here.
    failure[damage]      = 1;
    failure[failed_flag] = 1;
    failure[last_J]      = dealii::determinant(F);
    failure[last_pressure] = compressive_pressure(response.cauchy);
    failure[failed_stored_energy] = 0;
    const double released = response.stored_energy + response.dissipated_energy;
    MaterialResponse broken = failed_response(F, response, failure);
    broken.dissipated_energy = released;
    return broken;
  }

  dealii::Tensor<2, 3>
  DuctileFailure::elastic_stress(const dealii::Tensor<2, 3> &F,
                                 const double                time_step,
                                 const double                temperature,
                                 const double *              state) const
  {
    const dealii::Tensor<2, 3> P = intact->elastic_stress(F, time_step, temperature, state);
    if (!(state[offset() + failed_flag] > 0))
      return P;
    // A failed point keeps only the intact model's pressure, in compression.
    const dealii::Tensor<2, 3> cauchy = P * dealii::transpose(F) / dealii::determinant(F);
    return hydrostatic_first_piola_kirchhoff(F, compressive_pressure(cauchy));
  }

  MaterialResponse
  DuctileFailure::failed_response(const dealii::Tensor<2, 3> &F,
                                  const MaterialResponse &    intact_response,
                                  double *                    failure) const
  {
    const double J        = dealii::determinant(F);
    const double pressure = compressive_pressure(intact_response.cauchy);
    // The work of sigma = -p I is P : dF = -p dJ; the trapezoidal rule over the increment.
    failure[failed_stored_energy] -= 0.5 * (pressure + failure[last_pressure]) * (J - failure[last_J]);
    failure[last_J]        = J;
    failure[last_pressure] = pressure;

    MaterialResponse response;
    response.cauchy = dealii::Tensor<2, 3>();
    for (unsigned int i = 0; i < 3; ++i)
      response.cauchy[i][i] = -pressure;
    response.first_piola_kirchhoff     = hydrostatic_first_piola_kirchhoff(F, pressure);
    response.stored_energy             = failure[failed_stored_energy];
    response.dissipated_energy         = 0;
    response.wave_speed                = intact_response.wave_speed;
    response.equivalent_plastic_strain = intact_response.equivalent_plastic_strain;
    return response;
  }
} // namespace ember
