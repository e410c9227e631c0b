// The mesh, velocity space and coefficients of the momentum operator's tests: a box
// refined once and again where x < 0.4 (hanging nodes), then bent so that the
// Jacobian varies from point to point; coefficients that vary over the points.
#pragma once

#include <deal.II/base/function.h>
#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/numerics/vector_tools_boundary.h>

#include <cmath>
#include <set>
#include <vector>

namespace riprap_tests {
  /// Boundary ids by face: 2d, 2d + 1 the low and high faces normal to direction d.
  inline void make_bent_box(
    dealii::parallel::distributed::Triangulation<3> &triangulation,
    const std::vector<unsigned int>                 &repetitions,
    const dealii::Point<3>                          &far_corner)
  {
    using namespace dealii;
    GridGenerator::subdivided_hyper_rectangle(
      triangulation, repetitions, Point<3>(0, 0, 0), far_corner, true);
    triangulation.refine_global(1);
    for (const auto &cell : triangulation.active_cell_iterators())
      if (cell->is_locally_owned() && cell->center()[0] < 0.4)
        cell->set_refine_flag();
    triangulation.execute_coarsening_and_refinement();
    GridTools::transform(
      [](const Point<3> &p) {
        return Point<3>(p[0] + 0.1 * std::sin(2 * p[1]),
                        p[1] + 0.05 * p[0] * p[2],
                        p[2] * (1 + 0.2 * p[0]));
      },
      triangulation);
  }

  /// The Q2 velocity on a mesh, with its hanging-node constraints and zero values on
  /// the boundary ids @p zero_ids.
  struct BentBoxVelocity
  {
    BentBoxVelocity(const dealii::Triangulation<3>             &triangulation,
                    const std::set<dealii::types::boundary_id> &zero_ids = {})
        : fe(dealii::FE_Q<3>(2), 3)
        , dofs(triangulation)
    {
      using namespace dealii;
      dofs.distribute_dofs(fe);
      IndexSet relevant;
      DoFTools::extract_locally_relevant_dofs(dofs, relevant);
      constraints.reinit(relevant);
      DoFTools::make_hanging_node_constraints(dofs, constraints);
      for (const auto id : zero_ids)
        VectorTools::interpolate_boundary_values(
          dofs, id, Functions::ZeroFunction<3>(3), constraints);
      constraints.close();
    }
    dealii::FESystem<3>               fe;
    dealii::DoFHandler<3>             dofs;
    dealii::AffineConstraints<double> constraints;
  };

  /// The operator's coefficients at the points of a cell, varying over them.
  struct CellCoefficients
  {
    void at_points(const std::vector<dealii::Point<3>> &points)
    {
      reaction.clear();
      viscosity.clear();
      grad_div.clear();
      convection.clear();
      for (const auto &x : points)
        {
          reaction.push_back(1 + x[0] * x[1]);
          viscosity.push_back(0.1 + x[2]);
          grad_div.push_back(0.3 + std::sin(x[0] + x[2]));
          convection.push_back(dealii::Tensor<1, 3>({x[1], -x[0], 0.5 + x[2]}));
        }
    }
    std::vector<double>               reaction, viscosity, grad_div;
    std::vector<dealii::Tensor<1, 3>> convection;
  };
} // namespace riprap_tests
