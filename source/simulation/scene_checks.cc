// What a scene must satisfy before anything is built or written.

#include <ember/base/input_error.h>
#include <ember/base/scene.h>
#include <ember/coupling/registry.h>
#include <ember/materials/body_materials.h>
#include <ember/materials/material_description.h>
#include <ember/physics/registry.h>
#include <ember/simulation/scene_checks.h>

#include <algorithm>
#include <map>
#include <set>

namespace ember
{
  namespace
  {
    /** Every field one enabled physics needs must come from another; none may come from two. */
    void
    check_fields(const Scene &scene, const std::vector<std::string> &enabled)
    {
      const auto &registry = PhysicsRegistry::instance();
      std::map<std::string, std::string> provider;
      for (const auto &name : enabled)
        for (const auto &field : registry.entries().at(name).provided_fields)
          {
            if (provider.count(field) > 0)
              scene.fail("Physics/Enabled",
                         "the field '" + field + "' is provided by both " + provider[field] + " and " + name);
            provider[field] = name;
          }
      for (const auto &name : enabled)
        {
          std::set<std::string> of_others;
          for (const auto &[field, who] : provider)
            if (who != name)
              of_others.insert(field);
          for (const auto &needed : registry.entries().at(name).required_fields(of_others))
            scene.fail("Physics/Enabled",
                       name + " needs the field '" + needed.field + "', which no enabled physics provides (" +
                         needed.reason + "): enable " + registry.providers_of(needed.field));
        }
    }

    /**
     * Nodal integration is mechanics': heat and chemistry keep the cell
     * quadrature and exchange heat with mechanics cell by cell, so without
     * mechanics it has nothing to integrate.
     */
    void
    check_nodal_integration(const Scene &scene, const std::vector<std::string> &enabled)
    {
      const std::string rule = scene.get("Discretization/CRK/Integration");
      if (scene.get("Discretization/Method") != "crk" || (rule != "scni" && rule != "snni"))
        return;
      if (std::find(enabled.begin(), enabled.end(), "mechanics") == enabled.end())
        scene.fail("Discretization/CRK/Integration",
                   "nodal integration (" + rule + ") is mechanics'; heat and chemistry integrate at the cell "
                     "quadrature: enable mechanics, or use gauss or vci");
    }
  } // namespace

  std::vector<std::string>
  check_scene(const Scene &scene)
  {
    const auto &registry = PhysicsRegistry::instance();
    const auto  enabled  = scene.get_list("Physics/Enabled");
    if (enabled.empty())
      scene.fail("Physics/Enabled", "enable at least one physics (known: " + registry.names() + ")");
    for (const auto &name : enabled)
      {
        if (registry.entries().count(name) == 0)
          scene.fail("Physics/Enabled", "unknown physics '" + name + "' (known: " + registry.names() + ")");
        if (std::count(enabled.begin(), enabled.end(), name) > 1)
          scene.fail("Physics/Enabled", "'" + name + "' is enabled twice");
      }
    if (scene.get_double("Time/End time") < scene.get_double("Time/Start time"))
      scene.fail("Time/End time", "must not be before Time/Start time");
    scene.get_positive_double("Time/Time step");
    // Said before the run, not after the whole of it.
    if (!scene.get_list("Verification/Expected rates").empty() && scene.get_integer("Verification/Refinement cycles") < 2)
      scene.fail("Verification/Expected rates", "checking rates needs Verification/Refinement cycles >= 2");
    check_fields(scene, enabled);
    check_nodal_integration(scene, enabled);
    CouplingRegistry::instance().check_scene(scene, enabled);
    MaterialDescription::check(scene);
    BodyMaterials::check(scene, enabled);
    return enabled;
  }
} // namespace ember
