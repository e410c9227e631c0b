#pragma once

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <Eigen/Dense>

#include <vector>

namespace riprap {
  /// A deal.II vector as the DEM's three components (zero beyond dim), and back.
  template <int dim>
  Eigen::Vector3d to_eigen(const dealii::Tensor<1, dim> &t)
  {
    Eigen::Vector3d x = Eigen::Vector3d::Zero();
    for (unsigned int d = 0; d < dim; ++d)
      x[d] = t[d];
    return x;
  }

  template <int dim>
  dealii::Tensor<1, dim> to_tensor(const Eigen::Vector3d &x)
  {
    dealii::Tensor<1, dim> t;
    for (unsigned int d = 0; d < dim; ++d)
      t[d] = x[d];
    return t;
  }

  /// The components of every vector of @p lists, list after list, at the end of
  /// @p values (for a reduction over the ranks or a checkpoint).
  inline void append_vectors(
    const std::vector<const std::vector<Eigen::Vector3d> *> &lists,
    std::vector<double>                                     &values)
  {
    for (const auto *list : lists)
      for (const auto &v : *list)
        values.insert(values.end(), {v[0], v[1], v[2]});
  }

  /// The reverse of append_vectors() from @p values[@p first]: each list gets @p n
  /// vectors; returns the index after the last value read.
  inline unsigned int read_vectors(
    const std::vector<double>                         &values,
    unsigned int                                       first,
    unsigned int                                       n,
    const std::vector<std::vector<Eigen::Vector3d> *> &lists)
  {
    for (auto *list : lists)
      {
        list->resize(n);
        for (auto &v : *list)
          {
            v = Eigen::Vector3d(values[first], values[first + 1], values[first + 2]);
            first += 3;
          }
      }
    return first;
  }
} // namespace riprap
