#pragma once

#include <deal.II/base/parameter_handler.h>

#include <ember/materials/material_model.h>

#include <memory>
#include <string>

namespace ember
{
  class Scene;

  /**
   * The one description of the body's material (the Material section), used
   * by every physics: heat's rho, c and k, chemistry's c, the mechanical
   * model and its density.
   *
   * Older scenes gave the thermal data inside the physics' own sections
   * (Heat/Density, Heat/Specific heat, Heat/Conductivity, Chemistry/Specific
   * heat, Mechanics/Specific heat). Those entries are still read: a value
   * given there counts as given, and every value given for one property,
   * here or there, must agree; a disagreement is refused, naming both.
   */
  class MaterialDescription
  {
  public:
    /** Declare the Material section and the older per-physics entries. */
    static void
    declare_parameters(dealii::ParameterHandler &prm);

    /** Read and check the scene's material. */
    explicit MaterialDescription(const Scene &scene);

    /** rho (kg/m^3). */
    double
    density() const;
    /** c (J/(kg K)). */
    double
    specific_heat() const;
    /** k (W/(m K)). */
    double
    conductivity() const;
    /** rho c (J/(m^3 K)). */
    double
    volumetric_heat_capacity() const;

    /** The mechanical model of Material/Model, with this density, every parameter checked. */
    std::unique_ptr<MaterialModel>
    create_mechanical_model() const;

  private:
    const Scene &scene;
    double       rho;
    double       c;
    double       k;
  };
} // namespace ember
