#include <ember/materials/material_model.h>

#include <vector>

namespace ember
{
  dealii::Tensor<2, 3>
  MaterialModel::elastic_stress(const dealii::Tensor<2, 3> &F,
                                const double                time_step,
                                const double                temperature,
                                const double *              state) const
  {
    // A model without a return map answers elastically anyway, or (a
    // viscous model) relaxes by an amount that vanishes with the probe's step.
    std::vector<double> history(state, state + n_state_variables());
    return update(F, time_step, temperature, history.data()).first_piola_kirchhoff;
  }
} // namespace ember
