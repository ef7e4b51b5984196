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
                                  const double                    distance,
                                  const bool                      axisymmetric)
    : sites(std::move(sites_in))
    , spacing(std::move(spacing_in))
    , piece(sites.size(), 0)
    , distance_factor(distance)
    , axisymmetric(axisymmetric)
  {
    double mean = 0, largest = 0;
    for (const double h : spacing)
      {
        mean += h / spacing.size();
        largest = std::max(largest, h);
      }
    stiffness    = stiffness_factor * modulus * std::pow(mean, dim - 2);
    // Bins reach the stable-step probe's pairs, out to 1.5 d0.
    bin_size     = 1.5 * distance_factor * largest;
    mean_spacing = mean;
  }

  template <int dim>
  std::array<long, dim>
  PieceContact<dim>::bin_of(const dealii::Point<dim> &p) const
  {
    std::array<long, dim> b;
    for (unsigned int d = 0; d < dim; ++d)
      b[d] = static_cast<long>(std::floor(p[d] / bin_size));
    return b;
  }

  template <int dim>
  std::map<std::array<long, dim>, std::vector<unsigned int>>
  PieceContact<dim>::bin_positions(const std::vector<dealii::Tensor<1, dim>> &displacement,
                                   std::vector<dealii::Point<dim>> &          x) const
  {
    // Bins of side 1.5 times the largest contact distance: a particle's
    // partners are in its bin or the neighbouring ones.
    std::map<std::array<long, dim>, std::vector<unsigned int>> bins;
    x.resize(sites.size());
    for (unsigned int I = 0; I < sites.size(); ++I)
      {
        x[I] = sites[I] + displacement[I];
        bins[bin_of(x[I])].push_back(I);
      }
    return bins;
  }

  template <int dim>
  template <typename Visit>
  void
  PieceContact<dim>::for_each_nearby(const std::map<std::array<long, dim>, std::vector<unsigned int>> &bins,
                                     const std::array<long, dim> &                                       home,
                                     const Visit &                                                       visit) const
  {
    std::array<long, dim> b;
    const unsigned int    n_neighbours = dim == 2 ? 9 : 27;
    for (unsigned int m = 0; m < n_neighbours; ++m)
      {
        unsigned int rest = m;
        for (unsigned int d = 0; d < dim; ++d, rest /= 3)
          b[d] = home[d] + static_cast<long>(rest % 3) - 1;
        const auto bin = bins.find(b);
        if (bin != bins.end())
          for (const unsigned int J : bin->second)
            visit(J);
      }
  }

  template <int dim>
  double
  PieceContact<dim>::contact_distance(const unsigned int I, const unsigned int J) const
  {
    return distance_factor * 0.5 * (spacing[I] + spacing[J]);
  }

  template <int dim>
  double
  PieceContact<dim>::pair_stiffness(const unsigned int I, const unsigned int J) const
  {
    if (!axisymmetric)
      return stiffness;
    // A ring's mass grows as 2 pi r: the spring of a pair of rings too, so
    // that its frequency is the plane one's. The reference radius keeps the
    // force conservative; near the axis a particle's mass is that of its
    // nodal domain, about h / 4 out.
    const double radius = std::max(0.5 * (sites[I][0] + sites[J][0]), 0.25 * mean_spacing);
    return 2 * M_PI * radius * stiffness;
  }

  template <int dim>
  void
  PieceContact<dim>::set_pieces(std::vector<unsigned int> piece_of, const std::vector<dealii::Tensor<1, dim>> &displacement)
  {
    // Every rank looks at every pair, so that all hold the same records.
    std::vector<dealii::Point<dim>> x;
    const auto                      bins = bin_positions(displacement, x);
    for (unsigned int I = 0; I < sites.size(); ++I)
      for_each_nearby(bins, bin_of(x[I]), [&](const unsigned int J) {
        if (I < J && piece[I] == piece[J] && piece_of[I] != piece_of[J])
          if (const double d = x[I].distance(x[J]); d < contact_distance(I, J))
            separated[{I, J}] = d;
      });
    piece = std::move(piece_of);
  }

  template <int dim>
  std::vector<double>
  PieceContact<dim>::separated_pairs() const
  {
    std::vector<double> values;
    for (const auto &[pair, d] : separated)
      values.insert(values.end(), {double(pair.first), double(pair.second), d});
    return values;
  }

  template <int dim>
  void
  PieceContact<dim>::set_separated_pairs(const std::vector<double> &values)
  {
    separated.clear();
    for (std::size_t k = 0; k + 2 < values.size(); k += 3)
      separated[{static_cast<unsigned int>(values[k]), static_cast<unsigned int>(values[k + 1])}] = values[k + 2];
  }

  template <int dim>
  double
  PieceContact<dim>::add_forces(const std::vector<dealii::Tensor<1, dim>> &displacement,
                                const std::vector<unsigned int> &          owned,
                                std::array<std::vector<double>, dim> &     force)
  {
    std::vector<dealii::Point<dim>> x;
    const auto                      bins   = bin_positions(displacement, x);
    double                          energy = 0;
    for (unsigned int k = 0; k < owned.size(); ++k)
      {
        const unsigned int I = owned[k];
        for_each_nearby(bins, bin_of(x[I]), [&](const unsigned int J) {
          if (piece[J] == piece[I])
            return;
          const dealii::Tensor<1, dim> gap = x[I] - x[J];
          const double                 d   = gap.norm();
          double                       d0  = contact_distance(I, J);
          // A pair that separated closer than d0 acts from its separation
          // distance, which follows the pair out while it does not act. (The
          // owners of I and of J see the pair alike: bins are symmetric.)
          if (const auto pair = separated.find({std::min(I, J), std::max(I, J)}); pair != separated.end())
            {
              if (d >= pair->second)
                {
                  if (d >= d0)
                    separated.erase(pair);
                  else
                    pair->second = d;
                  return;
                }
              d0 = pair->second;
            }
          if (!(d < d0) || d == 0)
            return;
          const double k_IJ = pair_stiffness(I, J);
          for (unsigned int c = 0; c < dim; ++c)
            force[c][k] += k_IJ * (d0 - d) * gap[c] / d;
          if (I < J)
            energy += 0.5 * k_IJ * (d0 - d) * (d0 - d);
          overlap = std::max(overlap, (d0 - d) / d0);
        });
      }
    return energy;
  }

  template <int dim>
  void
  PieceContact<dim>::add_probe_forces(const std::vector<dealii::Tensor<1, dim>> &displacement,
                                      const std::vector<unsigned int> &          owned,
                                      std::array<std::vector<double>, dim> &     force) const
  {
    std::vector<dealii::Point<dim>> x;
    const auto                      bins = bin_positions(displacement, x);
    for (unsigned int k = 0; k < owned.size(); ++k)
      {
        const unsigned int I = owned[k];
        for_each_nearby(bins, bin_of(x[I]), [&](const unsigned int J) {
          if (piece[J] != piece[I] && x[I].distance(x[J]) < 1.5 * contact_distance(I, J))
            for (unsigned int c = 0; c < dim; ++c)
              force[c][k] -= pair_stiffness(I, J) * (x[I][c] - x[J][c]);
        });
      }
  }

  template class PieceContact<2>;
  template class PieceContact<3>;
} // namespace ember
