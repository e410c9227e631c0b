// MomentumOperator's kernel four cells wide (AVX2, where the CPU has it) against the
// one-cell kernel, on two ranks, a curved 3D mesh with hanging nodes, a Dirichlet
// boundary and a boundary with face terms, coefficients that vary over the points:
// the product, the values and gradients at the points, the cell right-hand side and
// the diagonal agree to round-off. Without AVX2 both are the one-cell kernel.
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

namespace {
  /// The largest gap between @p a and @p b over this rank's entries, and the largest
  /// size of @p a, as a pair to be reduced.
  struct Gap
  {
    double gap = 0, size = 0;
    void   add(const double a, const double b)
    {
      gap  = std::max(gap, std::abs(a - b));
      size = std::max(size, std::abs(a));
    }
    double relative(const MPI_Comm communicator) const
    {
      return Utilities::MPI::max(gap, communicator) /
             Utilities::MPI::max(size, communicator);
    }
  };
} // namespace

int main(int argc, char **argv)
{
  riprap_tests::Harness                   test(argc, argv);
  const MPI_Comm                          communicator = MPI_COMM_WORLD;
  parallel::distributed::Triangulation<3> triangulation(communicator);
  riprap_tests::make_bent_box(triangulation, {3, 2, 2}, Point<3>(1.5, 1, 1));

  riprap_tests::BentBoxVelocity velocity(triangulation, {0});
  const auto &[fe, dofs, constraints] = velocity;

  const MappingQ<3>                  mapping(1);
  const std::set<types::boundary_id> face_ids{5};
  riprap::MomentumOperator<3>        wide, narrow(false);
  for (auto *op : {&wide, &narrow})
    {
      op->reinit(mapping, dofs, constraints, 3, face_ids);
      op->set_convection_split(0.8);
    }

  const QGauss<3>    quadrature(3);
  const QGauss<2>    face_quadrature(3);
  const unsigned int n_q = quadrature.size();
  FEValues<3>        values(mapping, fe, quadrature, update_quadrature_points);
  FEFaceValues<3>    face_values(mapping, fe, face_quadrature, update_quadrature_points);
  riprap_tests::CellCoefficients coefficients;
  std::vector<double> penalty(face_quadrature.size()), face_mu(face_quadrature.size());
  for (const auto &cell : dofs.active_cell_iterators())
    if (cell->is_locally_owned())
      {
        values.reinit(cell);
        coefficients.at_points(values.get_quadrature_points());
        for (auto *op : {&wide, &narrow})
          op->set_cell(cell,
                       coefficients.reaction.data(),
                       coefficients.viscosity.data(),
                       coefficients.convection.data(),
                       coefficients.grad_div.data());
        for (const unsigned int face : cell->face_indices())
          if (cell->at_boundary(face) && face_ids.count(cell->face(face)->boundary_id()))
            {
              face_values.reinit(cell, face);
              for (unsigned int q = 0; q < face_quadrature.size(); ++q)
                {
                  const Point<3> &x = face_values.quadrature_point(q);
                  penalty[q]        = 2 + x[0];
                  face_mu[q]        = 0.1 + x[1] * x[1];
                }
              for (auto *op : {&wide, &narrow})
                op->set_face(cell, face, penalty.data(), face_mu.data());
            }
      }

  // A field without structure: the product, and the evaluation at the points.
  riprap::MomentumOperator<3>::Vector field, wide_product, narrow_product;
  wide.initialize_dof_vector(field);
  wide.initialize_dof_vector(wide_product);
  narrow.initialize_dof_vector(narrow_product);
  for (unsigned int i = 0; i < field.locally_owned_size(); ++i)
    {
      const auto global      = field.get_partitioner()->local_to_global(i);
      field.local_element(i) = std::sin(0.37 * global) + 0.5 * std::cos(1.3 * global);
    }
  wide.vmult(wide_product, field);
  narrow.vmult(narrow_product, field);
  Gap product;
  for (unsigned int i = 0; i < field.locally_owned_size(); ++i)
    product.add(narrow_product.local_element(i), wide_product.local_element(i));

  field.update_ghost_values();
  const unsigned int        n_dofs = fe.n_dofs_per_cell();
  std::vector<Tensor<1, 3>> wide_values(n_q), narrow_values(n_q);
  std::vector<Tensor<2, 3>> wide_gradients(n_q), narrow_gradients(n_q);
  std::vector<double>       wide_local(n_dofs), narrow_local(n_dofs);
  Gap                       point_values, point_gradients, rhs, diagonal;
  // The wide operator in a sweep of its batch order (each batch evaluated once per
  // field, gradients added on the second call), the narrow one cell by cell.
  const riprap::MomentumOperator<3>::Sweep sweep(wide);
  unsigned int                             swept_cells = 0;
  for (const auto &cell : wide.cells_in_batch_order())
    {
      ++swept_cells;
      wide.evaluate(cell, field, wide_values.data(), nullptr);
      wide.evaluate(cell, field, wide_values.data(), wide_gradients.data());
      narrow.evaluate(cell, field, narrow_values.data(), narrow_gradients.data());
      for (unsigned int q = 0; q < n_q; ++q)
        for (unsigned int c = 0; c < 3; ++c)
          {
            point_values.add(narrow_values[q][c], wide_values[q][c]);
            for (unsigned int d = 0; d < 3; ++d)
              point_gradients.add(narrow_gradients[q][c][d], wide_gradients[q][c][d]);
          }
      wide.integrate(cell, wide_values.data(), wide_gradients.data(), wide_local.data());
      narrow.integrate(
        cell, wide_values.data(), wide_gradients.data(), narrow_local.data());
      for (unsigned int i = 0; i < n_dofs; ++i)
        rhs.add(narrow_local[i], wide_local[i]);
      std::fill(wide_local.begin(), wide_local.end(), 0.0);
      std::fill(narrow_local.begin(), narrow_local.end(), 0.0);
      wide.add_cell_diagonal(cell, wide_local.data());
      narrow.add_cell_diagonal(cell, narrow_local.data());
      for (unsigned int i = 0; i < n_dofs; ++i)
        diagonal.add(narrow_local[i], wide_local[i]);
    }

  const double       product_gap  = product.relative(communicator);
  const double       values_gap   = point_values.relative(communicator);
  const double       gradient_gap = point_gradients.relative(communicator);
  const double       rhs_gap      = rhs.relative(communicator);
  const double       diagonal_gap = diagonal.relative(communicator);
  std::ostringstream line;
  line << std::setprecision(3) << "cells " << triangulation.n_global_active_cells()
       << ", lanes " << wide.lanes_per_batch() << " against " << narrow.lanes_per_batch()
       << "; largest gaps, relative: product " << product_gap << ", values " << values_gap
       << ", gradients " << gradient_gap << ", right-hand side " << rhs_gap
       << ", diagonal " << diagonal_gap;
  test.log(line.str());
#if defined(__x86_64__)
  const unsigned int expected_lanes =
    __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") ? 4 : 1;
#else
  const unsigned int expected_lanes = 1;
#endif
  test.check("the kernel takes four cells a batch where the CPU has AVX2 and FMA",
             wide.lanes_per_batch() == expected_lanes);
  test.check("the one-cell kernel takes one cell per batch",
             narrow.lanes_per_batch() == 1);
  test.check("the batch order holds this rank's cells",
             Utilities::MPI::min(
               swept_cells == triangulation.n_locally_owned_active_cells() ? 1u : 0u,
               communicator) == 1);
  test.check("the products agree to 1e-13", product_gap <= 1e-13);
  test.check("the values and gradients at the points agree to 1e-13",
             values_gap <= 1e-13 && gradient_gap <= 1e-13);
  test.check("the cell right-hand sides and diagonals agree to 1e-13",
             rhs_gap <= 1e-13 && diagonal_gap <= 1e-13);
}
