// The refit after a cut restores the refitted coefficients' lumped momentum
// and kinetic energy (restore_momentum_and_kinetic_energy, Mechanics/Cut
// refit): after it, sum m v and sum m v^2 / 2 over the entries are those
// before the refit, on one rank and split over two; the entries left out
// (held components, other unknowns) do not change; a spread the cap cannot
// restore reports the energy it leaves, and a new spread of zero leaves the
// old mean velocity with the whole old spread energy unrestored.

#include <deal.II/base/mpi.h>

#include <ember/physics/mechanics/refit_balance.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <vector>

using namespace ember;

namespace
{
  /** This rank's share of a global set of 40 unknowns, the refitted ones every third from 1. */
  struct Share
  {
    std::vector<double>       mass, before, v;
    std::vector<unsigned int> entries;
    std::vector<double>       before_of_entries;
  };

  /** @p after(j) the refit's velocity of global unknown j. */
  template <typename After>
  Share
  make_share(const MPI_Comm comm, const After &after)
  {
    const unsigned int rank = dealii::Utilities::MPI::this_mpi_process(comm);
    const unsigned int size = dealii::Utilities::MPI::n_mpi_processes(comm);
    Share              s;
    for (unsigned int j = rank; j < 40; j += size)
      {
        const double old = 300 + 200 * std::sin(0.7 * j);
        s.mass.push_back(1e-3 * (1 + 0.5 * std::cos(1.3 * j)));
        s.before.push_back(old);
        s.v.push_back(j % 3 == 1 ? after(j, old) : old);
        if (j % 3 == 1)
          {
            s.entries.push_back(s.mass.size() - 1);
            s.before_of_entries.push_back(old);
          }
      }
    return s;
  }

  /** Sum over ranks of m v and m v^2 / 2 of @p v, and the largest change of an unknown outside the entries. */
  std::array<double, 3>
  totals(const MPI_Comm comm, const Share &s, const std::vector<double> &v)
  {
    std::array<double, 2> sums{};
    double                others_change = 0;
    for (std::size_t k = 0; k < v.size(); ++k)
      {
        sums[0] += s.mass[k] * v[k];
        sums[1] += 0.5 * s.mass[k] * v[k] * v[k];
        if (std::find(s.entries.begin(), s.entries.end(), k) == s.entries.end())
          others_change = std::max(others_change, std::abs(v[k] - s.before[k]));
      }
    MPI_Allreduce(MPI_IN_PLACE, sums.data(), sums.size(), MPI_DOUBLE, MPI_SUM, comm);
    return {{sums[0], sums[1], dealii::Utilities::MPI::max(others_change, comm)}};
  }

  template <typename After>
  void
  check(const MPI_Comm comm, const std::string &label, const After &after)
  {
    Share                       s        = make_share(comm, after);
    const std::array<double, 3> old      = totals(comm, s, s.before);
    const std::array<double, 3> refitted = totals(comm, s, s.v);
    const RefitBalance balance = restore_momentum_and_kinetic_energy(comm, s.mass, s.entries, s.before_of_entries, s.v, 2);
    const std::array<double, 3> restored = totals(comm, s, s.v);
    if (dealii::Utilities::MPI::this_mpi_process(comm) != 0)
      return;
    const auto relative = [](const double a, const double b) { return std::abs(a - b) / std::abs(b); };
    std::cout << label << ":\n"
              << std::setprecision(4) << std::scientific
              << "  refit alone: momentum change " << relative(refitted[0], old[0]) << ", energy change "
              << (refitted[1] - old[1]) << " J\n"
              << "  restored momentum within 1e-13               " << (relative(restored[0], old[0]) < 1e-13) << "\n"
              << "  restored energy (+ unrestored) within 1e-13  "
              << (relative(restored[1] - balance.unrestored, old[1]) < 1e-13) << "\n"
              << std::fixed << std::setprecision(6) << "  scale                                         " << balance.scale
              << "\n  unrestored (J)                                " << std::scientific << std::setprecision(4)
              << balance.unrestored << "\n  others unchanged                              " << (restored[2] == 0) << "\n";
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const MPI_Comm                           comm = MPI_COMM_WORLD;
  std::cout << std::boolalpha;
  check(comm, "collocation with a little noise and a drift", [](unsigned int j, double old) {
    return old + 5 + 20 * std::cos(2.1 * j);
  });
  check(comm, "collocation that damps the spread", [](unsigned int, double old) {
    return 300 + 0.8 * (old - 300);
  });
  check(comm, "a spread too small to restore within the cap", [](unsigned int, double old) {
    return 300 + 0.1 * (old - 300);
  });
  check(comm, "no spread left", [](unsigned int, double) { return 280.0; });
}
