#pragma once

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/tensor.h>

#include <ember/materials/failure_scatter.h>

#include <memory>
#include <string>

namespace ember
{
  class Scene;

  /**
   * What one material point returns for a deformation increment. Stresses are
   * always three-dimensional: plane strain and axisymmetric solvers embed
   * their deformation gradient in a 3x3 one (F_33 = 1, or F_33 = r / R for
   * the hoop direction), so every model is written once.
   */
  struct MaterialResponse
  {
    /** First Piola-Kirchhoff stress P (Pa): the total-Lagrangian weak form uses P : grad0 w. */
    dealii::Tensor<2, 3> first_piola_kirchhoff;
    /** Cauchy stress sigma = P F^T / J (Pa), for output and yield checks. */
    dealii::Tensor<2, 3> cauchy;
    /**
     * Plastic (and viscous) work dissipated in this increment per unit
     * reference volume (J/m^3): the integral of tau : d_p over the step, tau
     * the Kirchhoff stress. Zero for elastic models.
     */
    double dissipated_energy = 0;
    /**
     * The parts of dissipated_energy that are viscous (relaxing Maxwell
     * elements) and crack heat (ViscoSCRAM's growing cracks), J/m^3 of
     * reference volume; the rest is plastic work, which heats by the solver's
     * Taylor-Quinney fraction, these entirely.
     */
    double viscous_heat = 0, crack_heat = 0;
    /** Elastically stored energy per unit reference volume after the increment (J/m^3). */
    double stored_energy = 0;
    /**
     * Speed of the fastest wave at this point (m/s) in the current state,
     * sqrt((K + 4/3 G) / rho_current) or a bound of it, for the explicit
     * solver's CFL step.
     */
    double wave_speed = 0;
    /** Equivalent plastic strain after the increment (0 for elastic models). */
    double equivalent_plastic_strain = 0;
  };

  /**
   * A constitutive model at a material point (DESIGN.md: materials/). It
   * owns no state: the solver keeps n_state_variables() doubles per point
   * (in a QuadraturePointState) and hands them in.
   *
   * update() maps the state at the start of an increment and the deformation
   * gradient at its end to the state and stress at its end. It must be
   * objective (a rigid rotation of F rotates the stress and changes nothing
   * else) and must not throw for admissible input; an inadmissible F
   * (det F <= 0) throws RunError naming the model.
   */
  class MaterialModel
  {
  public:
    virtual ~MaterialModel() = default;

    /** The value of Material/Model ("neo-hookean", "j2", "drucker-prager"). */
    virtual std::string
    name() const = 0;

    /** Reference density rho0 (kg/m^3). */
    virtual double
    density() const = 0;

    /** Number of doubles of history each point keeps. */
    virtual unsigned int
    n_state_variables() const = 0;

    /** The state of a virgin point (no plastic strain, identity plastic deformation). */
    virtual void
    initialize_state(double *state) const = 0;

    /**
     * Advance one point over an increment of length @p time_step (s) ending
     * at deformation gradient @p F, at temperature @p temperature (K; used by
     * thermally softening models such as Johnson-Cook). @p state holds the
     * history at the start and is overwritten with the history at the end.
     */
    virtual MaterialResponse
    update(const dealii::Tensor<2, 3> &F, double time_step, double temperature, double *state) const = 0;

    /**
     * The first Piola-Kirchhoff stress at @p F were the increment from the
     * history @p state elastic: no plastic flow, no damage growth, @p state
     * left as it is. The explicit solver's stable-step probe differentiates
     * it, because the elastic tangent is the stiffest one: the return map's
     * algorithmic tangent softens as a point yields, and an estimate from it
     * would lengthen the sub-step past what the elastic waves allow once the
     * point unloads. Models with a return map override it; the default is
     * update() on a copy of the state.
     */
    virtual dealii::Tensor<2, 3>
    elastic_stress(const dealii::Tensor<2, 3> &F, double time_step, double temperature, const double *state) const;

    /** Index of the equivalent plastic strain in the state, or -1 (elastic models). */
    virtual int
    plastic_strain_index() const
    {
      return -1;
    }

    /**
     * Whether the model's dissipation has viscous and crack parts
     * (MaterialResponse::viscous_heat, crack_heat): mechanics then reports
     * the heating split.
     */
    virtual bool
    splits_heat() const
    {
      return false;
    }
    /** Index of the damage (0 virgin, 1 failed) in the state, or -1 (models that do not fail). */
    virtual int
    damage_index() const
    {
      return -1;
    }

    /**
     * Whether each point draws a strength of its own (Material/Failure/
     * Scatter): mechanics then calls draw_strength() once a point, after
     * initialize_state().
     */
    virtual bool
    draws_strength() const
    {
      return false;
    }
    /** Draw the strength of the point at @p site into its fresh @p state (models that draw_strength()). */
    virtual void
    draw_strength(double * /*state*/, const PointSite & /*site*/) const
    {}
    /** Whether the point whose history is @p state has failed (carries no shear and no tension). */
    virtual bool
    failed(const double * /*state*/) const
    {
      return false;
    }
  };

  /**
   * Declare the mechanical model's parameters (Model, elastic constants, the
   * J2 and Drucker-Prager subsections) in the current subsection: the
   * Material section, beside the density they share with the other physics.
   */
  void
  declare_mechanical_model_parameters(dealii::ParameterHandler &prm);

  /** The ViscoSCRAM subsection (PBX 9501's constants by default) in the current subsection. */
  void
  declare_viscoscram_parameters(dealii::ParameterHandler &prm);
  /** The Failure subsection (which failure law, its constants) in the current subsection. */
  void
  declare_failure_parameters(dealii::ParameterHandler &prm);

  /**
   * The model the scene names at @p section/Model, of reference density
   * @p density, every parameter checked (Scene::fail names the one at fault).
   */
  std::unique_ptr<MaterialModel>
  create_material(const Scene &scene, const std::string &section, double density);

  /**
   * The model called @p model, with its parameters read under @p section;
   * a name no model registers is an InputError that lists the known ones.
   */
  std::unique_ptr<MaterialModel>
  create_material_model(const std::string &model, const Scene &scene, const std::string &section, double density);

  /** The names of the known mechanical models, separated by '|' (the pattern of Material/Model). */
  std::string
  material_model_names();
} // namespace ember
