// Every parameter of Ember: the global sections here, each module's own
// where it is read (Domain, Discretization, Material, Output, every
// registered physics and coupling).

#include <deal.II/base/parameter_handler.h>

#include <ember/base/function_expression.h>
#include <ember/base/patterns.h>
#include <ember/coupling/registry.h>
#include <ember/discretization/basis.h>
#include <ember/geometry/domain.h>
#include <ember/io/checkpoint.h>
#include <ember/io/field_output.h>
#include <ember/io/time_series.h>
#include <ember/materials/material_description.h>
#include <ember/physics/registry.h>
#include <ember/simulation/parameters.h>

namespace ember
{
  namespace
  {
    void
    declare_clock(dealii::ParameterHandler &prm)
    {
      prm.enter_subsection("Time");
      prm.declare_entry("Start time", "0", dealii::Patterns::Double(), "Time at the start of the run (s).");
      prm.declare_entry("End time", "1", dealii::Patterns::Double(), "Time at the end of the run (s).");
      prm.declare_entry("Time step", "0.1", Patterns::Positive(), "Time step (s).");
      prm.leave_subsection();
    }

    void
    declare_verification(dealii::ParameterHandler &prm)
    {
      prm.enter_subsection("Verification");
      prm.declare_entry("Exact solution",
                        "",
                        dealii::Patterns::Anything(),
                        "Exact solution u(x, t) of the verified field; empty: no error computation.");
      prm.declare_entry("Exact gradient",
                        "",
                        dealii::Patterns::Anything(),
                        "Its gradient as comma-separated components; empty: fourth-order finite "
                        "differences of the exact solution (accurate to about 1e-11).");
      prm.declare_entry("Verified physics",
                        "heat",
                        dealii::Patterns::Selection(PhysicsRegistry::instance().names("|")),
                        "The physics whose primary field is compared with the exact solution.");
      prm.declare_entry("Refinement cycles",
                        "1",
                        dealii::Patterns::Integer(1, 20),
                        "Number of successive refinements in a convergence study.");
      prm.declare_entry("Refine mesh",
                        "true",
                        dealii::Patterns::Bool(),
                        "Refine the mesh once more each cycle (rates with respect to h).");
      prm.declare_entry("Refine time step",
                        "false",
                        dealii::Patterns::Bool(),
                        "Halve the time step each cycle; alone, rates are with respect to the time step.");
      prm.declare_entry("Expected rates",
                        "",
                        dealii::Patterns::Anything(),
                        "Rates the last cycle must show: 'L2=2, H1=1' are the rates theory promises, lower "
                        "bounds less the tolerance (a faster rate holds, and its surplus is reported), as "
                        "'H1>=1' is; 'L2<=0.1' is an upper bound plus the tolerance. The run fails otherwise.");
      prm.declare_entry("Rate tolerance",
                        "0.1",
                        dealii::Patterns::Double(0),
                        "Allowed deviation of a measured rate from its expected value.");
      prm.leave_subsection();
    }
  } // namespace

  void
  declare_all_parameters(dealii::ParameterHandler &prm)
  {
    prm.declare_entry("Dimension", "2", dealii::Patterns::Integer(2, 3), "Spatial dimension of the scene.");
    declare_function_constants(prm);

    prm.enter_subsection("Physics");
    prm.declare_entry("Enabled",
                      "heat",
                      dealii::Patterns::List(dealii::Patterns::Selection(PhysicsRegistry::instance().names("|"))),
                      "Comma-separated list of the physics to simulate (ember --help lists them). "
                      "Only these are built, allocate fields and take time steps; the order does "
                      "not matter (the time scheme, printed at the start, orders the steps).");
    prm.leave_subsection();

    declare_clock(prm);
    declare_verification(prm);
    Domain<2>::declare_parameters(prm);
    declare_discretization_parameters(prm);
    FieldOutput<2>::declare_parameters(prm);
    TimeSeries::declare_parameters(prm);
    CheckpointWriter::declare_parameters(prm);
    PhysicsRegistry::instance().declare_parameters(prm);
    CouplingRegistry::instance().declare_parameters(prm);
    MaterialDescription::declare_parameters(prm);
  }
} // namespace ember
