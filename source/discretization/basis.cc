#include <deal.II/base/parameter_handler.h>

#include <ember/base/scene.h>
#include <ember/discretization/basis.h>
#include <ember/discretization/crk_basis.h>
#include <ember/discretization/fe_basis.h>
#include <ember/geometry/domain.h>

namespace ember
{
  void
  declare_discretization_parameters(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Discretization");
    prm.declare_entry("Method",
                      "fe",
                      dealii::Patterns::Selection("fe|crk"),
                      "The basis of every field: fe (Lagrange finite elements FE_Q) or crk "
                      "(conforming reproducing kernel particles, see the CRK subsection).");
    prm.declare_entry("FE degree",
                      "1",
                      dealii::Patterns::Integer(1, 6),
                      "Polynomial degree of the FE_Q elements (and of the geometry mapping).");
    prm.declare_entry("Quadrature points",
                      "0",
                      dealii::Patterns::Integer(0, 12),
                      "Gauss points per direction of the cell quadrature; 0 picks FE degree + 1, "
                      "or CRK basis degree + 2.");
    CRKBasis<2>::declare_parameters(prm);
    prm.leave_subsection();
  }

  template <int dim>
  std::unique_ptr<Basis<dim>>
  create_basis(const Scene &scene, const Domain<dim> &domain)
  {
    const std::string method = scene.get("Discretization/Method");
    const auto degree = static_cast<unsigned int>(scene.get_integer("Discretization/FE degree"));
    const auto points =
      static_cast<unsigned int>(scene.get_integer("Discretization/Quadrature points"));
    if (method == "fe")
      return std::make_unique<FEBasis<dim>>(domain, degree, points);
    if (method == "crk")
      return std::make_unique<CRKBasis<dim>>(scene, domain);
    scene.fail("Discretization/Method", "no such method");
  }

  template std::unique_ptr<Basis<2>>
  create_basis<2>(const Scene &, const Domain<2> &);
  template std::unique_ptr<Basis<3>>
  create_basis<3>(const Scene &, const Domain<3> &);
} // namespace ember
