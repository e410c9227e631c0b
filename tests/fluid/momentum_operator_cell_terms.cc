// MomentumOperator's sum-factorised cell terms against FEValues on a curved 3D mesh
// with hanging nodes (so that the Jacobian varies from point to point): the diagonal
// of the cell terms, r phi_i^2 + mu |grad phi_i|^2 + (2f - 1) phi_i (c . grad phi_i)
// + g (d_c phi_i)^2 for component c, and the right-hand side sum_q (f . v_i + G :
// grad v_i) JxW, for coefficients and fields that vary over the points.
#include "../riprap_harness.h"
#include "bent_box.h"

#include <riprap/fluid/momentum_operator.h>

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

using namespace dealii;

int main(int argc, char **argv)
{
  riprap_tests::Harness                   test(argc, argv);
  parallel::distributed::Triangulation<3> triangulation(MPI_COMM_WORLD);
  riprap_tests::make_bent_box(triangulation, {2, 2, 1}, Point<3>(1, 1, 0.5));

  riprap_tests::BentBoxVelocity velocity(triangulation);
  const auto &[fe, dofs, constraints] = velocity;

  const MappingQ<3>           mapping(1);
  riprap::MomentumOperator<3> momentum;
  const double                forward = 0.8;
  momentum.reinit(mapping, dofs, constraints, 3, {});
  momentum.set_convection_split(forward);

  const QGauss<3>                quadrature(3);
  const unsigned int             n_q = quadrature.size();
  FEValues<3>                    values(mapping,
                     fe,
                     quadrature,
                     update_values | update_gradients | update_JxW_values |
                       update_quadrature_points);
  riprap_tests::CellCoefficients coefficients;
  std::vector<Tensor<1, 3>>      force(n_q);
  std::vector<Tensor<2, 3>>      stress(n_q);
  const unsigned int             n_dofs = fe.n_dofs_per_cell();
  std::vector<double>            diagonal(n_dofs), rhs(n_dofs);

  double diagonal_gap = 0, diagonal_size = 0, rhs_gap = 0, rhs_size = 0;
  for (const auto &cell : dofs.active_cell_iterators())
    if (cell->is_locally_owned())
      {
        values.reinit(cell);
        coefficients.at_points(values.get_quadrature_points());
        const auto &[reaction, viscosity, grad_div, convection] = coefficients;
        for (unsigned int q = 0; q < n_q; ++q)
          {
            const Point<3> &x = values.quadrature_point(q);
            force[q]          = Tensor<1, 3>({std::cos(x[0]), x[2], x[0] * x[1]});
            for (unsigned int c = 0; c < 3; ++c)
              for (unsigned int d = 0; d < 3; ++d)
                stress[q][c][d] = std::sin(c + 2 * d + x[c] - x[d] + x[0]);
          }
        momentum.set_cell(
          cell, reaction.data(), viscosity.data(), convection.data(), grad_div.data());
        std::fill(diagonal.begin(), diagonal.end(), 0.0);
        momentum.add_cell_diagonal(cell, diagonal.data());
        momentum.integrate(cell, force.data(), stress.data(), rhs.data());

        for (unsigned int i = 0; i < n_dofs; ++i)
          {
            const unsigned int c                 = fe.system_to_component_index(i).first;
            double             expected_diagonal = 0, expected_rhs = 0;
            for (unsigned int q = 0; q < n_q; ++q)
              {
                const double       phi  = values.shape_value_component(i, q, c);
                const Tensor<1, 3> grad = values.shape_grad_component(i, q, c);
                const double       JxW  = values.JxW(q);
                expected_diagonal +=
                  (reaction[q] * phi * phi + viscosity[q] * grad.norm_square() +
                   (2 * forward - 1) * phi * (convection[q] * grad) +
                   grad_div[q] * grad[c] * grad[c]) *
                  JxW;
                expected_rhs += (force[q][c] * phi + stress[q][c] * grad) * JxW;
              }
            diagonal_gap =
              std::max(diagonal_gap, std::abs(diagonal[i] - expected_diagonal));
            diagonal_size = std::max(diagonal_size, std::abs(expected_diagonal));
            rhs_gap       = std::max(rhs_gap, std::abs(rhs[i] - expected_rhs));
            rhs_size      = std::max(rhs_size, std::abs(expected_rhs));
          }
      }

  std::ostringstream line;
  line << std::setprecision(3) << "cells " << triangulation.n_global_active_cells()
       << ", largest diagonal gap " << diagonal_gap / diagonal_size
       << " of the largest entry, largest right-hand side gap " << rhs_gap / rhs_size;
  test.log(line.str());
  test.check("the diagonal of the cell terms is FEValues' to 1e-12",
             diagonal_gap <= 1e-12 * diagonal_size);
  test.check("the right-hand side of the cell terms is FEValues' to 1e-12",
             rhs_gap <= 1e-12 * rhs_size);
}
