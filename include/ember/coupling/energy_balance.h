#pragma once

#include <ember/base/json_writer.h>
#include <ember/physics/physics.h>

namespace ember
{
  class StateArchive;
  template <int dim>
  class ThermalField;

  /**
   * The energy account of the temperature field: what the field gained,
   * int rho c (T - T_0) dV, against what its ledger says entered it (the
   * heat each coupling handed over, heat's own sources and flux
   * boundaries). Conduction moves energy but makes none, and every hand-over
   * projects conservatively, so the two agree to round-off; a difference
   * above 1e-6 of the heat given fails the run. Not checked where heat
   * comes or goes unbooked (fixed temperatures, convection).
   */
  template <int dim>
  class EnergyBalance
  {
  public:
    explicit EnergyBalance(const SimulationContext<dim> &context);

    /** Record the field's content at the start (every physics initialized). */
    void
    initialize();

    /** Keep the field's content at the start in @p archive; read it back. */
    void
    save_state(StateArchive &archive) const;
    void
    load_state(const StateArchive &archive);

    /** Gain, ledger and relative difference into @p results and the log; fails when it does not close. */
    void
    write_results(JsonValue &results) const;

  private:
    const SimulationContext<dim> &context;
    const ThermalField<dim> *     temperature     = nullptr;
    double                        initial_content = 0;
  };
} // namespace ember
