// Penalty contact between particles of different pieces, binned in the
// current configuration.

#include <ember/physics/mechanics/piece_contact.h>

#include <algorithm>
#include <cmath>

namespace ember
{
  template <int dim>
  PieceContact<dim>::PieceContact(std::vector<dealii::Point<dim>> sites_in,
                                  std::vector<double>             spacing_in,
                                  const double                    modulus,
                                  const double                    stiffness_factor,
                                  const double                    distance)
    : sites(std::move(sites_in))
    , spacing(std::move(spacing_in))
    , piece(sites.size(), 0)
    , distance_factor(distance)
  {
    double mean = 0, largest = 0;
    for (const double h : spacing)
      {
        mean += h / spacing.size();
        largest = std::max(largest, h);
      }
    stiffness = stiffness_factor * modulus * std::pow(mean, dim - 2);
    bin_size  = distance_factor * largest;
  }

  template <int dim>
  void
  PieceContact<dim>::set_pieces(std::vector<unsigned int> piece_of)
  {
    piece = std::move(piece_of);
  }

  template <int dim>
  double
  PieceContact<dim>::add_forces(const std::vector<dealii::Tensor<1, dim>> &displacement,
                                const std::vector<unsigned int> &          owned,
                                std::array<std::vector<double>, dim> &     force)
  {
    // Bins of the current positions, of side the largest contact distance:
    // a particle's partners are in its bin or the neighbouring ones.
    const unsigned int              N = sites.size();
    std::vector<dealii::Point<dim>> x(N);
    std::map<std::array<long, dim>, std::vector<unsigned int>> bins;
    const auto                                                 bin_of = [&](const dealii::Point<dim> &p) {
      std::array<long, dim> b;
      for (unsigned int d = 0; d < dim; ++d)
        b[d] = static_cast<long>(std::floor(p[d] / bin_size));
      return b;
    };
    for (unsigned int I = 0; I < N; ++I)
      {
        x[I] = sites[I] + displacement[I];
        bins[bin_of(x[I])].push_back(I);
      }
    double energy = 0;
    for (unsigned int k = 0; k < owned.size(); ++k)
      {
        const unsigned int          I    = owned[k];
        const std::array<long, dim> home = bin_of(x[I]);
        std::array<long, dim>       b;
        const unsigned int          n_neighbours = dim == 2 ? 9 : 27;
        for (unsigned int m = 0; m < n_neighbours; ++m)
          {
            unsigned int rest = m;
            for (unsigned int d = 0; d < dim; ++d, rest /= 3)
              b[d] = home[d] + static_cast<long>(rest % 3) - 1;
            const auto bin = bins.find(b);
            if (bin == bins.end())
              continue;
            for (const unsigned int J : bin->second)
              {
                if (piece[J] == piece[I])
                  continue;
                const double                 d0  = distance_factor * 0.5 * (spacing[I] + spacing[J]);
                const dealii::Tensor<1, dim> gap = x[I] - x[J];
                const double                 d   = gap.norm();
                if (!(d < d0) || d == 0)
                  continue;
                for (unsigned int c = 0; c < dim; ++c)
                  force[c][k] += stiffness * (d0 - d) * gap[c] / d;
                if (I < J)
                  energy += 0.5 * stiffness * (d0 - d) * (d0 - d);
                overlap = std::max(overlap, (d0 - d) / d0);
              }
          }
      }
    return energy;
  }

  template class PieceContact<2>;
  template class PieceContact<3>;
} // namespace ember
