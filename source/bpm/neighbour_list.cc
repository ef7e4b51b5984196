#include <ember/bpm/bonds.h>
#include <ember/bpm/neighbour_list.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace ember::bpm
{
  template <int dim>
  NeighbourList<dim>::NeighbourList(const double skin)
    : skin(skin)
  {}

  template <int dim>
  double
  NeighbourList<dim>::largest_displacement(const Particles<dim> &particles) const
  {
    if (builds == 0 || position_at_build.size() != particles.n_owned)
      return std::numeric_limits<double>::infinity();
    double largest = 0;
    for (std::size_t i = 0; i < particles.n_owned; ++i)
      largest = std::max(largest, (particles.position[i] - position_at_build[i]).norm_square());
    return std::sqrt(largest);
  }

  template <int dim>
  void
  NeighbourList<dim>::build(const Particles<dim> &particles, const Bonds<dim> &bonds)
  {
    const auto &      x = particles.position;
    const std::size_t n = particles.size();
    ++builds;
    position_at_build.assign(x.begin(), x.begin() + particles.n_owned);
    first_neighbour.assign(particles.n_owned + 1, 0);
    neighbour.clear();
    added.clear();
    if (n == 0)
      return;

    // Bins at least one cutoff wide, so touching pairs are in neighbouring bins.
    const double cutoff = 2 * *std::max_element(particles.radius.begin(), particles.radius.end()) + skin;
    dealii::Tensor<1, dim> low = x[0], high = x[0];
    for (const auto &p : x)
      for (unsigned int d = 0; d < dim; ++d)
        {
          low[d]  = std::min(low[d], p[d]);
          high[d] = std::max(high[d], p[d]);
        }
    double width = cutoff;
    std::array<unsigned int, dim> n_bins;
    // A sparse cloud gets wider bins rather than many empty ones.
    for (;; width *= 2)
      {
        double total = 1;
        for (unsigned int d = 0; d < dim; ++d)
          {
            n_bins[d] = 1 + static_cast<unsigned int>((high[d] - low[d]) / width);
            total *= n_bins[d];
          }
        if (total <= 4.0 * n + 64)
          break;
      }
    const auto bin_coordinates = [&](const dealii::Tensor<1, dim> &p) {
      std::array<unsigned int, dim> c;
      for (unsigned int d = 0; d < dim; ++d)
        c[d] = std::min(n_bins[d] - 1, static_cast<unsigned int>((p[d] - low[d]) / width));
      return c;
    };
    const auto bin_index = [&](const std::array<unsigned int, dim> &c) {
      unsigned int index = 0;
      for (int d = dim - 1; d >= 0; --d)
        index = index * n_bins[d] + c[d];
      return index;
    };

    // Counting sort of the particles by bin.
    unsigned int total_bins = 1;
    for (unsigned int d = 0; d < dim; ++d)
      total_bins *= n_bins[d];
    bin_start.assign(total_bins + 1, 0);
    bin_of.resize(n);
    for (std::size_t i = 0; i < n; ++i)
      {
        bin_of[i] = bin_index(bin_coordinates(x[i]));
        ++bin_start[bin_of[i] + 1];
      }
    for (unsigned int b = 0; b < total_bins; ++b)
      bin_start[b + 1] += bin_start[b];
    by_bin.resize(n);
    {
      std::vector<unsigned int> filled(bin_start.begin(), bin_start.end() - 1);
      for (std::size_t i = 0; i < n; ++i)
        by_bin[filled[bin_of[i]]++] = i;
    }

    const std::size_t n_owned = particles.n_owned;
    for (std::size_t i = 0; i < n_owned; ++i)
      {
        const auto c = bin_coordinates(x[i]);
        std::array<int, dim> offset;
        offset.fill(-1);
        // Every bin within one of i's, in each direction.
        for (;;)
          {
            bool inside = true;
            std::array<unsigned int, dim> other;
            for (unsigned int d = 0; d < dim; ++d)
              {
                const int o = int(c[d]) + offset[d];
                inside      = inside && o >= 0 && o < int(n_bins[d]);
                other[d]    = static_cast<unsigned int>(std::max(o, 0));
              }
            if (inside)
              {
                const unsigned int b = bin_index(other);
                for (unsigned int k = bin_start[b]; k < bin_start[b + 1]; ++k)
                  {
                    const unsigned int j = by_bin[k];
                    // Owned pairs once; an owned particle with every ghost.
                    if (j <= i)
                      continue;
                    const double reach = particles.radius[i] + particles.radius[j] + skin;
                    if ((x[j] - x[i]).norm_square() > reach * reach)
                      continue;
                    const auto &partners = bonds.partners(i);
                    if (std::find(partners.begin(), partners.end(), particles.global_id[j]) == partners.end())
                      neighbour.push_back(j);
                  }
              }
            unsigned int d = 0;
            for (; d < dim && offset[d] == 1; ++d)
              offset[d] = -1;
            if (d == dim)
              break;
            ++offset[d];
          }
        first_neighbour[i + 1] = neighbour.size();
      }
  }

  template class NeighbourList<2>;
  template class NeighbourList<3>;
} // namespace ember::bpm
