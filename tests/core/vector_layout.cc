// VectorLayout against deal.II's own operations on a mesh with hanging nodes over two
// ranks: the ghost import, the constraints distributed with an inhomogeneity, and the
// assembly through a deal.II vector give the same values as the Trilinos vectors'
// assignment, AffineConstraints::distribute() and compress().
#include "../riprap_harness.h"

#include <riprap/core/vector_layout.h>

#include <deal.II/base/function_lib.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/numerics/vector_tools_boundary.h>
#include <deal.II/numerics/vector_tools_interpolate.h>

#include <algorithm>

using namespace dealii;

int main(int argc, char **argv)
{
  riprap_tests::Harness                   test(argc, argv);
  parallel::distributed::Triangulation<2> triangulation(MPI_COMM_WORLD);
  GridGenerator::hyper_cube(triangulation, 0, 1, true); // x = 1: boundary 1
  triangulation.refine_global(3);
  for (const auto &cell : triangulation.active_cell_iterators())
    if (cell->is_locally_owned() && cell->center()[0] < 0.3)
      cell->set_refine_flag();
  triangulation.execute_coarsening_and_refinement();

  const FE_Q<2> fe(2);
  DoFHandler<2> dofs(triangulation);
  dofs.distribute_dofs(fe);
  const IndexSet owned = dofs.locally_owned_dofs();
  IndexSet       relevant;
  DoFTools::extract_locally_relevant_dofs(dofs, relevant);
  AffineConstraints<double> constraints(relevant);
  DoFTools::make_hanging_node_constraints(dofs, constraints);
  VectorTools::interpolate_boundary_values(
    dofs, 1, Functions::ConstantFunction<2>(2.5), constraints);
  constraints.close();

  riprap::VectorLayout layout;
  layout.reinit(owned, relevant, MPI_COMM_WORLD);
  using Vector = riprap::VectorLayout::Vector;
  const Functions::CosineFunction<2> field;

  const auto largest_gap = [&](const auto &a, const auto &b) {
    double gap = 0;
    for (const auto i : relevant)
      gap = std::max(gap, std::abs(a(i) - b(i)));
    return Utilities::MPI::max(gap, MPI_COMM_WORLD);
  };

  // Ghosts: one import against deal.II's assignment, into both kinds of vector.
  Vector values;
  layout.make_owned(values);
  VectorTools::interpolate(dofs, field, values);
  Vector reference_ghosted(owned, relevant, MPI_COMM_WORLD);
  reference_ghosted = values;
  Vector                               ghosted;
  riprap::VectorLayout::RelevantVector relevant_values;
  layout.copy_with_ghosts(values, ghosted);
  layout.copy_with_ghosts(values, relevant_values);
  const double ghost_gap    = largest_gap(ghosted, reference_ghosted);
  const double relevant_gap = largest_gap(relevant_values, reference_ghosted);
  test.log("ghost values: largest gaps " + std::to_string(ghost_gap) + ", " +
           std::to_string(relevant_gap));
  test.check("ghost values as deal.II's assignment", ghost_gap == 0 && relevant_gap == 0);

  // Constraints: hanging nodes and the inhomogeneous boundary value.
  Vector reference = values;
  constraints.distribute(reference);
  layout.distribute(constraints, values);
  Vector reference_view(owned, relevant, MPI_COMM_WORLD), view(reference_view);
  reference_view              = reference;
  view                        = values;
  const double distribute_gap = largest_gap(view, reference_view);
  unsigned int constrained    = 0;
  for (const auto i : owned)
    constrained += constraints.is_constrained(i) ? 1 : 0;
  test.log(
    "distribute: " + std::to_string(Utilities::MPI::sum(constrained, MPI_COMM_WORLD)) +
    " constrained DoFs, largest gap " + std::to_string(distribute_gap));
  test.check("distributed constraints as AffineConstraints::distribute()",
             distribute_gap < 1e-14 && constraints.has_inhomogeneities());

  // Assembly: the integrals of the shape functions, whose sum is the area.
  riprap::VectorLayout::RelevantVector sums;
  layout.make_relevant(sums);
  Vector reference_sums;
  reference_sums.reinit(owned, relevant, MPI_COMM_WORLD, true);
  const QGauss<2>        quadrature(3);
  FEValues<2>            fe_values(fe, quadrature, update_values | update_JxW_values);
  dealii::Vector<double> local(fe.n_dofs_per_cell());
  std::vector<types::global_dof_index> indices(fe.n_dofs_per_cell());
  AffineConstraints<double>            hanging(relevant);
  DoFTools::make_hanging_node_constraints(dofs, hanging);
  hanging.close();
  for (const auto &cell : dofs.active_cell_iterators())
    if (cell->is_locally_owned())
      {
        fe_values.reinit(cell);
        local = 0;
        for (const unsigned int q : fe_values.quadrature_point_indices())
          for (const unsigned int i : fe_values.dof_indices())
            local(i) += fe_values.shape_value(i, q) * fe_values.JxW(q);
        cell->get_dof_indices(indices);
        hanging.distribute_local_to_global(local, indices, sums);
        hanging.distribute_local_to_global(local, indices, reference_sums);
      }
  reference_sums.compress(VectorOperation::add);
  Vector assembled;
  layout.finish_assembly(sums, assembled);
  double gap = 0;
  for (const auto i : owned)
    gap = std::max(gap, std::abs(assembled(i) - reference_sums(i)));
  gap               = Utilities::MPI::max(gap, MPI_COMM_WORLD);
  const double area = assembled.mean_value() * assembled.size();
  test.log("assembly: largest gap " + std::to_string(gap) + ", area " +
           std::to_string(area));
  test.check("assembled as compress()", gap < 1e-15);
  test.check("the integrals sum to the area", std::abs(area - 1) < 1e-12);
}
