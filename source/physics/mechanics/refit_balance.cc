#include <ember/physics/mechanics/refit_balance.h>

#include <array>
#include <cmath>
#include <limits>

namespace ember
{
  namespace
  {
    /** Sum over the entries and ranks of m (a - a_mean)^2 / 2 and of m (b - b_mean)^2 / 2. */
    std::array<double, 2>
    spread_energies(MPI_Comm                         comm,
                    const std::vector<double> &      mass,
                    const std::vector<unsigned int> &entries,
                    const std::vector<double> &      a,
                    const double                     a_mean,
                    const std::vector<double> &      b,
                    const double                     b_mean)
    {
      std::array<double, 2> spread{};
      for (std::size_t e = 0; e < entries.size(); ++e)
        {
          const double m = mass[entries[e]];
          spread[0] += 0.5 * m * (a[e] - a_mean) * (a[e] - a_mean);
          spread[1] += 0.5 * m * (b[e] - b_mean) * (b[e] - b_mean);
        }
      MPI_Allreduce(MPI_IN_PLACE, spread.data(), spread.size(), MPI_DOUBLE, MPI_SUM, comm);
      return spread;
    }
  } // namespace

  RefitBalance
  restore_momentum_and_kinetic_energy(MPI_Comm                         comm,
                                      const std::vector<double> &      mass,
                                      const std::vector<unsigned int> &entries,
                                      const std::vector<double> &      before,
                                      std::vector<double> &            v,
                                      const double                     max_scale)
  {
    std::vector<double> after(entries.size());
    // Mass, old and new momentum of the entries.
    std::array<double, 3> sums{};
    for (std::size_t e = 0; e < entries.size(); ++e)
      {
        const double m = mass[entries[e]];
        after[e]       = v[entries[e]];
        sums[0] += m;
        sums[1] += m * before[e];
        sums[2] += m * after[e];
      }
    MPI_Allreduce(MPI_IN_PLACE, sums.data(), sums.size(), MPI_DOUBLE, MPI_SUM, comm);
    RefitBalance balance;
    if (sums[0] <= 0)
      return balance;
    const double mean_before = sums[1] / sums[0], mean_after = sums[2] / sums[0];
    // The spreads are summed about their own means: the energy of the mean
    // motion and of the spread add, without the round-off of a difference.
    const auto [spread_before, spread_after] = spread_energies(comm, mass, entries, before, mean_before, after, mean_after);
    const double wanted = spread_after > 0 ? std::sqrt(spread_before / spread_after) : std::numeric_limits<double>::infinity();
    balance.scale       = std::min(wanted, max_scale);
    if (wanted > max_scale)
      balance.unrestored = (balance.scale * balance.scale) * spread_after - spread_before;
    for (std::size_t e = 0; e < entries.size(); ++e)
      v[entries[e]] = mean_before + balance.scale * (after[e] - mean_after);
    return balance;
  }
} // namespace ember
