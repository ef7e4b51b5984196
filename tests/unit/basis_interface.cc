// The contract of Basis<dim> as the weak forms use it, checked on every
// implementation, FE and CRK (Gauss and VCI, regular and jittered particles,
// Euclidean and graph distances): at every quadrature point the shape values
// sum to one and the gradients to zero (partition of unity), the
// reconstructed field of data that is linear is that linear function with its
// gradient (CRK: the particles' values of it, which a linear basis
// reproduces), face normals are unit and outward, and the quadrature weights
// add up to the domain's measure. Also the discrete divergence identity
//   int grad~v_i dV = int_G v_i n dS
// of the test functions as assembled: exact for FE, exact with VCI, and the
// error VCI removes for CRK with plain Gauss quadrature.
// Also: the summary.json writer and the parameter-path helper.

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/lac/petsc_vector.h>

#include <ember/base/json_writer.h>
#include <ember/base/scene.h>
#include <ember/discretization/basis.h>
#include <ember/geometry/domain.h>
#include <ember/io/particle_output.h>
#include <ember/simulation.h>
#include <ember/simulation/parameters.h>

#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>

using namespace ember;

template <int dim>
void
check_basis(const std::string &generator,
            const std::string &arguments,
            const std::string &discretization,
            const std::string &label = "")
{
  // One rank writes the scene, then all read it.
  if (dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
  {
    std::ofstream prm("scene.prm");
    prm << "set Dimension = " << dim << "\nsubsection Geometry\n  set Generator = " << generator
        << "\n  set Generator arguments = " << arguments
        << "\n  set Global refinement = 2\nend\nsubsection Discretization\n" << discretization << "end\n";
  }
  MPI_Barrier(MPI_COMM_WORLD);
  dealii::ParameterHandler prm;
  declare_all_parameters(prm);
  const Scene       scene(prm, "scene.prm", {});
  const Domain<dim> domain(scene, MPI_COMM_WORLD, 0, ".");
  const auto        basis = create_basis<dim>(scene, domain);

  // Interpolate the linear field 1 + x - 2 y (+ 3 z).
  dealii::Tensor<1, dim> slope;
  for (unsigned int d = 0; d < dim; ++d)
    slope[d] = (d == 0 ? 1. : (d == 1 ? -2. : 3.));
  struct Linear : dealii::Function<dim>
  {
    dealii::Tensor<1, dim> a;
    double
    value(const dealii::Point<dim> &p, unsigned int) const override
    {
      return 1 + a * p;
    }
  } linear;
  linear.a = slope;
  dealii::PETScWrappers::MPI::Vector owned(basis->locally_owned_dofs(), MPI_COMM_WORLD);
  basis->interpolate(linear, owned);
  dealii::PETScWrappers::MPI::Vector ghosted(basis->locally_owned_dofs(),
                                             basis->locally_relevant_dofs(),
                                             MPI_COMM_WORLD);
  ghosted = owned;

  double         unity = 0, gradient_sum = 0, value_error = 0, gradient_error = 0, measure = 0;
  double         normal_error = 0, outward = 1;
  ShapeData<dim> data;
  // int grad~v_i dV - int_G v_i n dS, per unknown and direction.
  std::vector<double> divergence_identity(basis->n_dofs() * dim, 0.0);
  for (const auto &cell : domain.triangulation().active_cell_iterators())
    if (cell->is_locally_owned())
      {
        basis->reinit(cell, data);
        for (unsigned int q = 0; q < data.n_points(); ++q)
          {
            double                 sum = 0, u = 0;
            dealii::Tensor<1, dim> grad_sum, grad_u;
            for (unsigned int i = 0; i < data.n_dofs(); ++i)
              {
                sum += data.values(i, q);
                grad_sum += data.gradients(i, q);
                const double c = ghosted(data.dof_indices[i]);
                u += c * data.values(i, q);
                grad_u += c * data.gradients(i, q);
              }
            unity          = std::max(unity, std::abs(sum - 1));
            gradient_sum   = std::max(gradient_sum, grad_sum.norm());
            value_error    = std::max(value_error, std::abs(u - linear.value(data.points[q], 0)));
            gradient_error = std::max(gradient_error, (grad_u - slope).norm());
            measure += data.JxW[q];
            for (unsigned int i = 0; i < data.n_dofs(); ++i)
              for (unsigned int d = 0; d < dim; ++d)
                divergence_identity[data.dof_indices[i] * dim + d] += data.test_gradient(i, q)[d] * data.JxW[q];
          }
        for (unsigned int f = 0; f < cell->n_faces(); ++f)
          if (cell->face(f)->at_boundary())
            {
              basis->reinit_face(cell, f, data);
              for (unsigned int q = 0; q < data.n_points(); ++q)
                {
                  normal_error = std::max(normal_error, std::abs(data.normals[q].norm() - 1));
                  // Outward: the normal points away from the cell's centre.
                  outward = std::min(outward, data.normals[q] * (data.points[q] - cell->center()));
                  for (unsigned int i = 0; i < data.n_dofs(); ++i)
                    for (unsigned int d = 0; d < dim; ++d)
                      divergence_identity[data.dof_indices[i] * dim + d] -=
                        data.values(i, q) * data.normals[q][d] * data.JxW[q];
                }
            }
      }
  const MPI_Comm comm = MPI_COMM_WORLD;
  dealii::Utilities::MPI::sum(divergence_identity, comm, divergence_identity);
  double identity_error = 0;
  for (const double e : divergence_identity)
    identity_error = std::max(identity_error, std::abs(e));
  const auto report = [&](const char *what, const double local, const bool maximum) {
    const double global = maximum ? dealii::Utilities::MPI::max(local, comm) :
                                    dealii::Utilities::MPI::sum(local, comm);
    if (dealii::Utilities::MPI::this_mpi_process(comm) == 0)
      std::cout << "  " << std::left << std::setw(38) << what << std::scientific
                << std::setprecision(3) << (std::abs(global) < 1e-12 ? 0.0 : global) << "\n";
  };
  if (dealii::Utilities::MPI::this_mpi_process(comm) == 0)
    std::cout << dim << "d " << generator << label << ", " << basis->description() << ":\n";
  // The particle view of a field (CRK): every particle written once, u^h
  // reproducing the linear field at each; a mesh basis has none.
  ParticleOutput<dim> particles;
  basis->add_particles(particles, {{"u", &ghosted}});
  double particle_error = 0, n_particles = 0;
  if (particles.has_particles())
    {
      const auto &u = particles.field("u");
      for (unsigned int k = 0; k < u.size(); ++k)
        particle_error = std::max(particle_error, std::abs(u[k] - linear.value(particles.particle_positions()[k], 0)));
      n_particles = u.size();
    }

  report("max |sum_i phi_i - 1|", unity, true);
  report("max |sum_i grad phi_i|", gradient_sum, true);
  report("max |u_h - u| (linear u)", value_error, true);
  report("max |grad u_h - grad u| (linear u)", gradient_error, true);
  report("max ||n| - 1| on faces", normal_error, true);
  report("min n . (x - cell centre) > 0", dealii::Utilities::MPI::min(outward, comm) > 0 ? 1.0 : 0.0, true);
  report("sum of JxW (domain measure)", measure, false);
  report("particles written (0: a mesh basis)", n_particles, false);
  report("max |u_h - u| at the particles", particle_error, true);
  report("max |int grad~v_i - int_G v_i n|", identity_error, true);
}

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const bool root = dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;

  const std::string crk_linear = "  set Method = crk\n";
  const std::string vci        = "  subsection CRK\n    set Integration = vci\n  end\n";
  check_basis<2>("hyper_cube", "0 : 2 : false", "  set FE degree = 1\n"); // measure 4
  check_basis<2>("hyper_ball", "0, 0 : 1 : false", "  set FE degree = 2\n"); // measure close to pi
  check_basis<3>("hyper_cube", "0 : 1 : false", "  set FE degree = 2\n"); // measure 1
  check_basis<2>("hyper_cube", "0 : 2 : false", crk_linear);
  check_basis<2>("hyper_cube", "0 : 2 : false", crk_linear + vci);
  check_basis<2>("hyper_cube",
                 "0 : 2 : false",
                 crk_linear + "  subsection CRK\n    set Integration = vci\n    set Jitter = 0.3\n  end\n",
                 " (particles jittered by 0.3 h)");
  check_basis<2>("hyper_ball",
                 "0, 0 : 1 : false",
                 crk_linear + "  subsection CRK\n    set Basis degree = 2\n    set Integration = vci\n  end\n");
  check_basis<2>("hyper_L",
                 "-1 : 1 : false",
                 crk_linear + "  subsection CRK\n    set Kernel distance = graph\n    set Integration = vci\n  end\n");
  check_basis<3>("hyper_cube", "0 : 1 : false", crk_linear);

  if (root)
    {
      JsonValue json          = JsonValue::object();
      json["name"]            = "a \"quoted\" name";
      json["count"]           = 3;
      json["ratio"]           = 0.25;
      json["not a number"]    = std::nan("");
      json["list"]            = std::vector<double>{1.5, 2.5};
      json["nested"]["flag"]  = true;
      std::cout << "JSON:\n";
      json.write(std::cout);
      std::cout << "\n";

      const auto [sections, name] = split_parameter_path("Heat/Linear solver/ Solver ");
      std::cout << "path: " << sections.size() << " sections, " << sections[0] << " | "
                << sections[1] << " | name '" << name << "'\n";
    }
  return 0;
}
