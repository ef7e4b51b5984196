#pragma once

#include <deal.II/base/tensor.h>

#include <string>
#include <vector>

namespace ember
{
  /**
   * How a dim-dimensional computation stands for a three-dimensional body.
   * Material models always see a 3x3 deformation gradient (MaterialModel);
   * this is where the solver builds it.
   *
   *  - plane strain (2d): F_33 = 1, unit thickness;
   *  - axisymmetric (2d): x = r, y = z, F_33 = (R + u_r) / R, the hoop
   *    stretch (the 2 pi R of every integral is in ShapeData::JxW);
   *  - 3d: F as it is.
   */
  enum class MechanicsGeometry
  {
    plane_strain,
    axisymmetric,
    three_dimensional
  };

  /** "plane strain", "axisymmetric" or "3d", for the log. */
  inline const char *
  geometry_name(const MechanicsGeometry geometry)
  {
    return geometry == MechanicsGeometry::plane_strain ? "plane strain" :
           geometry == MechanicsGeometry::axisymmetric ? "axisymmetric" :
                                                         "3d";
  }

  /**
   * The 3x3 deformation gradient F = I + Grad u of a point from the in-plane
   * displacement gradient @p grad_u (grad_u[i][j] = d u_i / d X_j) and, for
   * axisymmetry, the radial displacement @p u_r at reference radius @p R.
   */
  template <int dim>
  dealii::Tensor<2, 3>
  embedded_deformation_gradient(MechanicsGeometry              geometry,
                                const dealii::Tensor<2, dim> &grad_u,
                                double                         u_r,
                                double                         R);

  /**
   * The smallest in-plane principal stretch of @p F: the square root of the
   * smallest eigenvalue of the dim x dim block of C = F^T F. Computed in a
   * form that stays real when C is (nearly) isotropic, where
   * dealii::eigenvalues' characteristic-polynomial discriminant can come out
   * negative by round-off and give NaN.
   */
  template <int dim>
  double
  smallest_principal_stretch(const dealii::Tensor<2, 3> &F);

  /**
   * The largest principal stretch of @p K (all three directions): the square
   * root of the largest eigenvalue of K^T K. The cut correction's size.
   */
  double
  largest_principal_stretch(const dealii::Tensor<2, 3> &K);

  /**
   * The mean-dilatation (F-bar) treatment of volumetric locking over one cell
   * (de Souza Neto, Peric, Dutko & Owen, Int. J. Solids Struct. 33 (1996)
   * 3277, with the volume average of J in place of its centre value, the
   * "mean dilatation" of Nagtegaal, Parks & Rice 1974).
   *
   * The material sees Fbar_q = (Jbar / J_q)^(1/3) F_q, Jbar the cell's
   * average of J. To keep the discrete equations the exact variation of the
   * stored energy (so that energy is conserved), the stress that multiplies
   * grad w at point q is not P(Fbar_q) but the effective stress returned by
   * effective_stresses():
   *
   *   P_eff_q = a_q Pbar_q - (s_q / 3) F_q^-T + (S / 3) (J_q / sum_p W_p J_p) F_q^-T,
   *
   * a_q = (Jbar / J_q)^(1/3), s_q = Pbar_q : Fbar_q, S = sum_p W_p s_p, W the
   * reference weights. It follows from Pbar : dFbar = a Pbar : dF + (s / 3)
   * (dJbar / Jbar - dJ / J). For a homogeneous deformation P_eff = P.
   */
  struct MeanDilatation
  {
    /** The modified deformation gradients @p F_bar of the points, from F and the weights. */
    static void
    modified_gradients(const std::vector<dealii::Tensor<2, 3>> &F,
                       const std::vector<double> &              weights,
                       unsigned int                             m,
                       std::vector<dealii::Tensor<2, 3>> &      F_bar);

    /** Overwrite @p P (holding P(Fbar_q)) with the effective stresses. */
    static void
    effective_stresses(const std::vector<dealii::Tensor<2, 3>> &F,
                       const std::vector<dealii::Tensor<2, 3>> &F_bar,
                       const std::vector<double> &              weights,
                       unsigned int                             m,
                       std::vector<dealii::Tensor<2, 3>> &      P);
  };
} // namespace ember
