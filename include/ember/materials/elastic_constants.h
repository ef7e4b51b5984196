#pragma once

#include <deal.II/base/tensor.h>

#include <ember/base/input_error.h>

#include <string>

namespace ember
{
  /**
   * Isotropic elastic constants from Young's modulus E (Pa) and Poisson's
   * ratio nu, the two numbers a scene gives, and the moduli the models use.
   * The checks E > 0 and -1 < nu < 0.5 are the factory's (they name the
   * parameter); here the formulas only.
   */
  struct ElasticConstants
  {
    double youngs_modulus = 0;
    double poisson_ratio  = 0;

    /** Shear modulus G = mu = E / (2 (1 + nu)) (Pa). */
    double
    shear_modulus() const
    {
      return youngs_modulus / (2 * (1 + poisson_ratio));
    }

    /** Bulk modulus K = E / (3 (1 - 2 nu)) (Pa). */
    double
    bulk_modulus() const
    {
      return youngs_modulus / (3 * (1 - 2 * poisson_ratio));
    }

    /** First Lame parameter lambda = K - 2/3 G (Pa). */
    double
    lame_lambda() const
    {
      return bulk_modulus() - 2. / 3. * shear_modulus();
    }
  };

  /**
   * J = det F of an increment's deformation gradient, after checking that it
   * is admissible: a point turned inside out (J <= 0, or not a number) is no
   * input error but a failed run, usually a time step beyond the CFL limit.
   */
  inline double
  admissible_jacobian(const dealii::Tensor<2, 3> &F, const std::string &model_name)
  {
    const double J = dealii::determinant(F);
    if (!(J > 0))
      throw RunError("material model " + model_name + ": deformation gradient with det F = " +
                     std::to_string(J) + " <= 0 (the element is inverted; is the time step too long?)");
    return J;
  }
} // namespace ember
