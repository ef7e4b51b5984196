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

    /** Refuse a scene whose material data disagree (before anything is built). */
    static void
    check(const Scene &scene);

    /**
     * Read and check the scene's material: values given twice must agree.
     * Nothing is assumed: a property no entry gives is an error when a
     * physics asks for it (below), naming what needs it.
     */
    explicit MaterialDescription(const Scene &scene);

    /** rho (kg/m^3); @p needed_by says what needs it, for the message when it is not given. */
    double
    density(const std::string &needed_by) const;
    /** c (J/(kg K)). */
    double
    specific_heat(const std::string &needed_by) const;
    /** k (W/(m K)). */
    double
    conductivity(const std::string &needed_by) const;
    /** rho c (J/(m^3 K)). */
    double
    volumetric_heat_capacity(const std::string &needed_by) const;

    /** The mechanical model of Material/Model, with this density, every parameter checked. */
    std::unique_ptr<MaterialModel>
    create_mechanical_model() const;

  private:
    const Scene &scene;
    /** The values given; 0: none. */
    double rho;
    double c;
    double k;

    double
    required(double value, const std::string &name, const std::string &needed_by) const;
  };
} // namespace ember
