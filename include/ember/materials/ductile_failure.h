#pragma once

#include <ember/materials/failure_scatter.h>
#include <ember/materials/material_model.h>

#include <memory>
#include <optional>
#include <string>

namespace ember
{
  /**
   * The strain to failure of Johnson and Cook (Eng. Fract. Mech. 21 (1985)
   * 31), a function of the stress triaxiality eta = sigma_m / sigma_eq, the
   * plastic strain rate and the temperature:
   *
   *   eps_f = (D1 + D2 exp(D3 eta)) (1 + D4 ln(max(epsdot_p / epsdot_0, 1))) (1 + D5 T*),
   *
   * T* = (T - T_ref) / (T_melt - T_ref), clipped to [0, 1]. With D2 = D4 = D5
   * = 0 it is a constant equivalent plastic strain to failure D1.
   */
  struct FailureStrain
  {
    double D1 = 0.54, D2 = 4.89, D3 = -3.03, D4 = 0.014, D5 = 1.12;
    double reference_strain_rate = 1;
    double reference_temperature = 293, melting_temperature = 1356;

    double
    operator()(double triaxiality, double plastic_strain_rate, double temperature) const;
  };

  /**
   * A material that fails: any plastic model (@p intact) with the damage of
   * Johnson and Cook, D = sum Delta eps_p / eps_f(eta, epsdot_p, T), summed
   * over the increments at the triaxiality of their end. The damage does not
   * soften the intact model; at D = 1 the point fails (doc/mechanics.md,
   * "Failure"):
   *
   *  - a failed point carries no shear and no tension, only the intact
   *    model's pressure where it compresses (sigma = -max(p, 0) I), as
   *    hydrocodes treat spalled or fractured metal;
   *  - the elastic energy stored at the moment of failure is released as
   *    dissipation (the work of fracture, in the energy account and the
   *    heat), and from then on the stored energy is the work of the pressure,
   *    - int p dJ, so that the account still closes.
   *
   * With a scatter (Material/Failure/Scatter = mott) each point draws its
   * own strain to failure, and the law's is scaled by its ratio to the
   * scatter's median.
   *
   * State: the intact model's, then damage, failed (0 or 1), J and p at the
   * end of the last increment, the failed point's stored energy, and the
   * point's factor on the strain to failure (1 without a scatter).
   */
  class DuctileFailure : public MaterialModel
  {
  public:
    /** @p law names the criterion for the log (Material/Failure/Model). */
    DuctileFailure(std::unique_ptr<MaterialModel> intact,
                   const FailureStrain &          failure_strain,
                   const std::string &            law     = "johnson-cook",
                   std::optional<MottScatter>     scatter = std::nullopt);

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
    int
    damage_index() const override;
    bool
    failed(const double *state) const override;
    bool
    draws_strength() const override;
    void
    draw_strength(double *state, const PointSite &site) const override;

  private:
    /** Where the failure's state starts, after the intact model's. */
    unsigned int
    offset() const;
    /** The response of a failed point, from the intact model's @p intact_response (its pressure). */
    MaterialResponse
    failed_response(const dealii::Tensor<2, 3> &F, const MaterialResponse &intact_response, double *failure_state) const;

    std::unique_ptr<MaterialModel> intact;
    FailureStrain                  failure_strain;
    std::string                    law;
    std::optional<MottScatter>     scatter;
  };
} // namespace ember
