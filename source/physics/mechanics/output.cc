// What explicit dynamics reports: fields for the output, particle clouds,
// monitored values and summary.json's results (energies, the deformed
// extent of an impact).

#include <deal.II/base/quadrature_lib.h>

#include <ember/discretization/discretization.h>
#include <ember/discretization/kernel_cuts.h>
#include <ember/geometry/domain.h>
#include <ember/io/probes.h>
#include <ember/physics/mechanics/mechanics.h>
#include <ember/physics/mechanics/particle_plane_contact.h>
#include <ember/physics/mechanics/piece_contact.h>

#include <algorithm>
#include <limits>

namespace ember
{
  namespace
  {
    const char *component_names[] = {"x", "y", "z"};
  }

  template <int dim>
  void
  Mechanics<dim>::add_output(dealii::DataOut<dim> &data_out) const
  {
    last_output_time = time_now;
    for (unsigned int c = 0; c < dim; ++c)
      {
        basis().add_to_output(data_out, displacement[c], std::string("displacement_") + component_names[c]);
        owned_work_vector[c].set(owned_indices, v[c]);
        owned_work_vector[c].compress(dealii::VectorOperation::insert);
        velocity_output[c] = owned_work_vector[c];
        basis().add_to_output(data_out, velocity_output[c], std::string("velocity_") + component_names[c]);
      }
    // The largest equivalent plastic strain (and damage, for a material that
    // fails) of each cell's points, as cell data.
    const bool any_damage = materials->any_damage();
    cell_plastic_strain.reinit(context.domain.triangulation().n_active_cells());
    cell_damage.reinit(any_damage ? context.domain.triangulation().n_active_cells() : 0);
    for (const auto &cell : context.domain.triangulation().active_cell_iterators())
      if (cell->is_locally_owned())
        for (unsigned int q = 0; q < cell_shape(cell).n_points(); ++q)
          {
            const unsigned int index = cell->active_cell_index();
            const int          damage = material(cell).damage_index();
            cell_plastic_strain[index] =
              std::max<float>(cell_plastic_strain[index], points.at(cell, q).equivalent_plastic_strain);
            if (damage >= 0)
              cell_damage[index] = std::max<float>(cell_damage[index], material_state.at(cell, q)[damage]);
          }
    if (any_damage)
      data_out.add_data_vector(cell_damage, "damage", dealii::DataOut<dim>::type_cell_data);
    data_out.add_data_vector(cell_plastic_strain, "plastic_strain", dealii::DataOut<dim>::type_cell_data);
  }

  template <int dim>
  void
  Mechanics<dim>::add_particle_fields(NamedCoefficients &fields) const
  {
    for (unsigned int c = 0; c < dim; ++c)
      fields.emplace_back(std::string("displacement_") + component_names[c], &displacement[c]);
  }

  template <int dim>
  std::pair<dealii::Point<dim>, dealii::Tensor<1, dim>>
  Mechanics<dim>::impact_axis() const
  {
    dealii::Point<dim>     origin;
    dealii::Tensor<1, dim> direction;
    direction[dim - 1] = 1;
    if constexpr (dim == 3)
      {
        // Along the wall normal, through the impact face's reference centroid.
        if (!contact_ids.empty())
          direction = wall.normal / wall.normal.norm();
        double             area = 0;
        dealii::Point<dim> moment;
        for (const auto &cell : context.domain.triangulation().active_cell_iterators())
          if (cell->is_locally_owned())
            for (const unsigned int face : cell->face_indices())
              if (cell->face(face)->at_boundary() && impact_face_ids.count(cell->face(face)->boundary_id()) > 0)
                {
                  area += cell->face(face)->measure();
                  moment += cell->face(face)->measure() * cell->face(face)->center();
                }
        const MPI_Comm comm = context.domain.communicator();
        area                = dealii::Utilities::MPI::sum(area, comm);
        for (unsigned int d = 0; d < dim; ++d)
          origin[d] = dealii::Utilities::MPI::sum(moment[d], comm) / area;
        // A part of a body cut by symmetry planes (a half or quarter bar) has
        // its axis where the planes along the impact direction meet, not
        // through the part's own centroid.
        for (const auto id : symmetry_ids)
          {
            const auto [point, normal] = boundary_plane(id);
            if (std::abs(normal * direction) < 1e-6)
              origin -= ((origin - point) * normal) * normal;
          }
      }
    return {origin, direction};
  }

  template <int dim>
  std::pair<dealii::Point<dim>, dealii::Tensor<1, dim>>
  Mechanics<dim>::boundary_plane(const dealii::types::boundary_id id) const
  {
    // Area-weighted centroid and mean unit normal of the boundary's faces.
    double                 area = 0;
    dealii::Tensor<1, dim> moment, normal;
    for (const auto &cell : context.domain.triangulation().active_cell_iterators())
      if (cell->is_locally_owned())
        for (const unsigned int face : cell->face_indices())
          if (cell->face(face)->at_boundary() && cell->face(face)->boundary_id() == id)
            {
              const ShapeData<dim> &data = face_shape(cell, face);
              for (unsigned int q = 0; q < data.n_points(); ++q)
                {
                  area += data.mesh_JxW[q];
                  moment += data.mesh_JxW[q] * data.points[q];
                  normal += data.mesh_JxW[q] * data.normals[q];
                }
            }
    const MPI_Comm comm = context.domain.communicator();
    area                = dealii::Utilities::MPI::sum(area, comm);
    dealii::Point<dim> centroid;
    for (unsigned int d = 0; d < dim; ++d)
      {
        centroid[d] = dealii::Utilities::MPI::sum(moment[d], comm) / area;
        normal[d]   = dealii::Utilities::MPI::sum(normal[d], comm);
      }
    return {centroid, normal / normal.norm()};
  }

  template <int dim>
  void
  Mechanics<dim>::deformed_extent(double &length, double &impact_radius) const
  {
    const MPI_Comm                comm = context.domain.communicator();
    const dealii::QTrapezoid<dim> vertices;
    ShapeData<dim>                data;
    const unsigned int            n_faces     = dealii::GeometryInfo<dim>::faces_per_cell;
    const auto [origin, axis]                  = impact_axis();
    double top = -std::numeric_limits<double>::max(), bottom = -top, radius = 0;
    for (const auto &cell : context.domain.triangulation().active_cell_iterators())
      if (cell->is_locally_owned())
        {
          basis().reinit(cell, vertices, data);
          std::vector<dealii::Point<dim>> on_impact_face;
          for (unsigned int face = 0; face < n_faces; ++face)
            if (cell->face(face)->at_boundary() && impact_face_ids.count(cell->face(face)->boundary_id()) > 0)
              for (unsigned int v = 0; v < dealii::GeometryInfo<dim>::vertices_per_face; ++v)
                on_impact_face.push_back(cell->face(face)->vertex(v));
          for (unsigned int q = 0; q < data.n_points(); ++q)
            {
              dealii::Point<dim> x = data.points[q];
              for (unsigned int i = 0; i < data.n_dofs(); ++i)
                for (unsigned int c = 0; c < dim; ++c)
                  x[c] += data.values(i, q) * displacement[c](data.dof_indices[i]);
              const double along = (x - origin) * axis;
              top                = std::max(top, along);
              bottom             = std::min(bottom, along);
              const bool impact_face_vertex =
                std::any_of(on_impact_face.begin(), on_impact_face.end(), [&](const dealii::Point<dim> &p) {
                  return p.distance(data.points[q]) < 1e-10 * cell->diameter();
                });
              if (impact_face_vertex)
                radius = std::max(radius, ((x - origin) - along * axis).norm());
            }
        }
    length        = dealii::Utilities::MPI::max(top, comm) - dealii::Utilities::MPI::min(bottom, comm);
    impact_radius = dealii::Utilities::MPI::max(radius, comm);
  }

  template <int dim>
  std::vector<MonitoredValue>
  Mechanics<dim>::monitored_values(const Probes<dim> *probes) const
  {
    std::vector<MonitoredValue> values;
    last_output_time = time_now;
    if (probes != nullptr && probes->size() > 0)
      {
        // Plastic models also report the equivalent plastic strain at each
        // probe: that of the nearest quadrature point of the cell around it.
        // The peak over the body may sit where the solution is not smooth; a
        // fixed material point can be followed under refinement.
        std::array<std::vector<double>, dim> u_at;
        for (unsigned int c = 0; c < dim; ++c)
          u_at[c] = probes->field_values(displacement[c]);
        const bool          plastic = materials->any_plastic();
        std::vector<double> eps_p;
        if (plastic)
          eps_p = probes->point_values([&](const cell_iterator &cell, const unsigned int q) {
            return points.at(cell, q).equivalent_plastic_strain;
          });
        for (unsigned int p = 0; p < probes->size(); ++p)
          {
            for (unsigned int c = 0; c < dim; ++c)
              values.emplace_back(std::string("u_") + component_names[c] + "(p" + std::to_string(p + 1) + ")",
                                  u_at[c][p], "m");
            if (plastic)
              values.emplace_back("eps_p(p" + std::to_string(p + 1) + ")", eps_p[p], "1");
          }
      }
    add_region_means(values);
    // Plane strain: a slice of unit thickness.
    const std::string joule = geometry == MechanicsGeometry::plane_strain ? "J/m" : "J";
    values.emplace_back("kinetic_energy", energy.kinetic, joule);
    values.emplace_back("stored_energy", energy.stored, joule);
    values.emplace_back("dissipated_energy", energy.dissipated, joule);
    values.emplace_back("external_work", energy.external_work, joule);
    values.emplace_back("energy_balance_error", energy.relative_balance_error(), "1");
    values.emplace_back("max_plastic_strain", max_plastic_strain, "1");
    values.emplace_back("mechanics_substeps", double(n_substeps), "1", MonitoredValue::Kind::counter);
    if (materials->any_splits_heat())
      {
        const auto heats = heating_split();
        values.emplace_back("material_viscous_heat", heats[0], joule);
        values.emplace_back("crack_heat", heats[1], joule);
        values.emplace_back("plastic_work", heats[2], joule);
      }
    return values;
  }

  template <int dim>
  std::array<double, 3>
  Mechanics<dim>::heating_split() const
  {
    // The material's own viscous and crack heat, and the plastic rest (dissipation less all that heats
    // fully, the bulk viscosity's work included).
    double heats[3] = {0, 0, 0};
    for (const auto &cell : context.domain.triangulation().active_cell_iterators())
      if (cell->is_locally_owned())
        {
          const ShapeData<dim> &data = cell_shape(cell);
          for (unsigned int q = 0; q < data.n_points(); ++q)
            {
              const MechanicsPoint &point = points.at(cell, q);
              heats[0] += data.JxW[q] * point.material_viscous_heat_density;
              heats[1] += data.JxW[q] * point.crack_heat_density;
              heats[2] += data.JxW[q] * (point.dissipated_energy_density - point.viscous_energy_density);
            }
        }
    double everywhere[3];
    dealii::Utilities::MPI::sum(heats, context.domain.communicator(), everywhere);
    return {{everywhere[0], everywhere[1], everywhere[2]}};
  }

  template <int dim>
  void
  Mechanics<dim>::write_results(JsonValue &results) const
  {
    const MPI_Comm comm                   = context.domain.communicator();
    results["mechanics_unknowns"]         = static_cast<unsigned long>(n_unknowns());
    results["mechanics_substeps"]         = n_substeps;
    results["mechanics_smallest_substep"] = smallest_step;
    if (eigenvalue_step)
      {
        // The critical step 2 / omega_max over the spacing bound: what the
        // basis and the boundary terms make of min(length / wave speed).
        results["mechanics_critical_step_ratio"] = step_calibration;
        results["mechanics_eigenvalue_estimates"] = n_eigenvalue_estimates;
      }
    results["max_energy_balance_error"]   = max_energy_error;
    // The temperature the points see (K): their adiabatic update, or the field's.
    // And the part of the dissipated energy that the bulk viscosity did.
    double T_max = -std::numeric_limits<double>::max(), viscous = 0;
    for (const auto &cell : context.domain.triangulation().active_cell_iterators())
      if (cell->is_locally_owned())
        {
          const ShapeData<dim> &data = cell_shape(cell);
          for (unsigned int q = 0; q < data.n_points(); ++q)
            {
              T_max = std::max(T_max, points.at(cell, q).temperature);
              viscous += data.JxW[q] * points.at(cell, q).viscous_energy_density;
            }
        }
    if (materials->any_splits_heat())
      {
        const auto heats                 = heating_split();
        results["material_viscous_heat"] = heats[0];
        results["crack_heat"]            = heats[1];
        results["plastic_work"]          = heats[2];
      }
    results["max_point_temperature"] = dealii::Utilities::MPI::max(T_max, comm);
    if (materials->any_damage())
      results["failed_points"] = static_cast<unsigned long>(count_failed_points());
    if (cuts || piece_contact)
      write_fragments(results);
    if (cuts)
      results["kernel_cuts"] = n_kernel_cuts;
    if (piece_contact)
      results["piece_contact_overlap"] = piece_contact->largest_overlap();
    results["viscous_dissipation"]   = dealii::Utilities::MPI::sum(viscous, comm);
    if (!impact_face_ids.empty())
      {
        double length, radius;
        deformed_extent(length, radius);
        results["final_length"]    = length;
        results["mushroom_radius"] = radius;
      }
    if (!contact_ids.empty())
      results["max_contact_penetration"] = max_contact_penetration;
    if (particle_contact)
      {
        results["particle_contact_penetration"] =
          dealii::Utilities::MPI::max(particle_contact->deepest_penetration(), comm) / particle_contact->spacing();
        results["particles_behind_planes_by_0.1h"] = static_cast<unsigned long>(
          dealii::Utilities::MPI::sum(particle_contact->count_behind(u), comm));
      }
    if (profile.enabled)
      {
        // The slowest rank's time of each part (the others wait for it).
        JsonValue &seconds = results["force_profile"];
        for (unsigned int part = 0; part < ForceProfile::n_parts; ++part)
          seconds[ForceProfile::names[part]] = dealii::Utilities::MPI::max(profile.seconds[part], comm);
      }
  }

  template <int dim>
  void
  Mechanics<dim>::add_region_means(std::vector<MonitoredValue> &values) const
  {
    // Each region's volume averages over the reference volume of the first
    // Piola stress's and the deformation gradient's diagonal: a specimen's
    // own engineering stress and strain, F_aa - 1, from the last force
    // evaluation (a split Hopkinson bar's check on the bar analysis).
    const MPI_Comm comm = context.domain.communicator();
    for (unsigned int m = 1; m < materials->size(); ++m)
      {
        std::vector<double> sums(region_sums[m].size());
        dealii::Utilities::MPI::sum(dealii::make_array_view(region_sums[m]), comm, dealii::make_array_view(sums));
        const std::string         section = materials->section(m);
        const std::string         label   = "region" + section.substr(section.find_last_of(' ') + 1);
        // Before the first force evaluation the body is at rest: zero stress and strain.
        const double volume = sums[0];
        for (unsigned int a = 0; a < dim; ++a)
          {
            const std::string aa = std::string(component_names[a]) + component_names[a];
            values.emplace_back("mean_P_" + aa + "(" + label + ")", volume > 0 ? sums[1 + a] / volume : 0.0, "Pa");
            values.emplace_back("mean_strain_" + aa + "(" + label + ")",
                                volume > 0 ? sums[1 + dim + a] / volume - 1 : 0.0, "1");
          }
      }
  }

  template <int dim>
  unsigned int
  Mechanics<dim>::count_failed_points() const
  {
    unsigned int failed = 0;
    for (const auto &cell : context.domain.triangulation().active_cell_iterators())
      if (cell->is_locally_owned())
        for (unsigned int q = 0; q < cell_shape(cell).n_points(); ++q)
          failed += material(cell).failed(material_state.at(cell, q)) ? 1 : 0;
    return dealii::Utilities::MPI::sum(failed, context.domain.communicator());
  }

#define EMBER_INSTANTIATE_OUTPUT(dim)                                                                            \
  template void Mechanics<dim>::add_output(dealii::DataOut<dim> &) const;                                        \
  template void Mechanics<dim>::add_particle_fields(NamedCoefficients &) const;                                 \
  template void Mechanics<dim>::deformed_extent(double &, double &) const;                                       \
  template std::pair<dealii::Point<dim>, dealii::Tensor<1, dim>> Mechanics<dim>::impact_axis() const;             \
  template std::pair<dealii::Point<dim>, dealii::Tensor<1, dim>> Mechanics<dim>::boundary_plane(                 \
    dealii::types::boundary_id) const;                                                                            \
  template std::vector<MonitoredValue> Mechanics<dim>::monitored_values(const Probes<dim> *) const; \
  template void Mechanics<dim>::write_results(JsonValue &) const;                                                 \
  template unsigned int Mechanics<dim>::count_failed_points() const;                                             \
  template void Mechanics<dim>::add_region_means(std::vector<MonitoredValue> &) const;                                             \
  template std::array<double, 3> Mechanics<dim>::heating_split() const;

  EMBER_INSTANTIATE_OUTPUT(2)
  EMBER_INSTANTIATE_OUTPUT(3)
#undef EMBER_INSTANTIATE_OUTPUT
} // namespace ember
