#pragma once

#include <deal.II/base/tensor.h>

#include <vector>

namespace ember::bpm
{
  /** Which material a particle belongs to: a grain of the explosive crystal, or the binder between grains. */
  enum class Phase : unsigned char
  {
    grain  = 0,
    binder = 1
  };

  /**
   * The particles of a bonded particle model, stored as arrays (one entry a
   * particle) because every loop of a step runs over one or two of them:
   * discs of unit thickness in 2d, spheres in 3d.
   */
  template <int dim>
  struct Particles
  {
    using Vector = dealii::Tensor<1, dim>;

    std::vector<Vector> position;
    std::vector<Vector> velocity;
    /** The force of the latest evaluation. */
    std::vector<Vector> force;
    std::vector<double> mass;
    std::vector<double> inverse_mass;
    std::vector<double> radius;
    std::vector<Phase>  phase;
    /** The grain a particle belongs to (binder particles: the grain count, one past the last grain). */
    std::vector<unsigned int> grain;

    std::size_t
    size() const
    {
      return position.size();
    }

    /** A particle of @p radius and @p density (a disc's mass is per unit thickness). */
    void
    add(const Vector &x, const Vector &v, double radius, double density, Phase phase, unsigned int grain);

    /** The sum of m v^2 / 2. */
    double
    kinetic_energy() const;

    /** The largest |v|. */
    double
    largest_speed() const;
  };
} // namespace ember::bpm
