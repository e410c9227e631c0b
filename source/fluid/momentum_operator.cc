#include <riprap/fluid/momentum_operator.h>

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/matrix_free/fe_evaluation.h>

#include <functional>

namespace riprap {
  using namespace dealii;

  namespace {
    /// Cells and faces per batch: lane l of batch b holds its data at slot b * lanes + l.
    constexpr unsigned int lanes = VectorizedArray<double>::size();

    /// The first entry of the points of @p slot in arrays of @p n_points per batch,
    /// and its lane.
    std::pair<std::size_t, unsigned int> first_entry_and_lane(const unsigned int slot,
                                                              const unsigned int n_points)
    {
      Assert(slot != numbers::invalid_unsigned_int, ExcInternalError());
      return {std::size_t(slot / lanes) * n_points, slot % lanes};
    }
  } // namespace

  template <int dim>
  struct MomentumOperator<dim>::PointEvaluator
  {
    // The degree chosen at run time: the library's precompiled kernels do the work.
    FEEvaluation<dim, -1, 0, dim, double> phi;
  };

  template <int dim>
  MomentumOperator<dim>::MomentumOperator() = default;

  template <int dim>
  MomentumOperator<dim>::~MomentumOperator() = default;

  template <int dim>
  void MomentumOperator<dim>::reinit(const Mapping<dim>                 &mapping,
                                     const DoFHandler<dim>              &dofs,
                                     const AffineConstraints<double>    &constraints,
                                     const unsigned int                  n_q_points_1d,
                                     const std::set<types::boundary_id> &ids)
  {
    face_term_ids = ids;
    typename MatrixFree<dim, double>::AdditionalData additional;
    additional.tasks_parallel_scheme = MatrixFree<dim, double>::AdditionalData::none;
    additional.mapping_update_flags =
      update_values | update_gradients | update_JxW_values;
    if (!face_term_ids.empty())
      additional.mapping_update_flags_boundary_faces =
        update_values | update_gradients | update_JxW_values | update_normal_vectors;
    data.reinit(mapping, dofs, constraints, QGauss<1>(n_q_points_1d), additional);
    point_evaluator = std::make_unique<PointEvaluator>(PointEvaluator{{data}});

    n_cell_points              = Utilities::pow(n_q_points_1d, dim);
    n_face_points              = Utilities::pow(n_q_points_1d, dim - 1);
    const unsigned int n_cells = dofs.get_triangulation().n_active_cells();
    cell_slot.assign(n_cells, numbers::invalid_unsigned_int);
    for (unsigned int batch = 0; batch < data.n_cell_batches(); ++batch)
      for (unsigned int lane = 0; lane < data.n_active_entries_per_cell_batch(batch);
           ++lane)
        cell_slot[data.get_cell_iterator(batch, lane)->active_cell_index()] =
          batch * lanes + lane;
    const std::size_t cell_entries = data.n_cell_batches() * n_cell_points;
    reaction.resize(cell_entries);
    viscosity.resize(cell_entries);
    grad_div.resize(cell_entries);
    convection.resize(cell_entries);

    const unsigned int first_face = data.n_inner_face_batches();
    const unsigned int n_faces    = data.n_boundary_face_batches();
    face_slot.assign(n_cells * GeometryInfo<dim>::faces_per_cell,
                     numbers::invalid_unsigned_int);
    for (unsigned int batch = 0; batch < n_faces; ++batch)
      if (face_term_ids.count(data.get_boundary_id(first_face + batch)))
        for (unsigned int lane = 0;
             lane < data.n_active_entries_per_face_batch(first_face + batch);
             ++lane)
          {
            const auto [cell, face] = data.get_face_iterator(first_face + batch, lane);
            face_slot[cell->active_cell_index() * GeometryInfo<dim>::faces_per_cell +
                      face]         = batch * lanes + lane;
          }
    face_penalty.resize(n_faces * n_face_points);
    face_viscosity.resize(n_faces * n_face_points);
  }

  template <int dim>
  void MomentumOperator<dim>::set_convection_split(const double new_forward)
  {
    forward = new_forward;
  }

  template <int dim>
  void MomentumOperator<dim>::set_cell(const cell_iterator  &cell,
                                       const double         *cell_reaction,
                                       const double         *cell_viscosity,
                                       const Tensor<1, dim> *cell_convection,
                                       const double         *cell_grad_div)
  {
    const auto [first, lane] =
      first_entry_and_lane(cell_slot[cell->active_cell_index()], n_cell_points);
    for (unsigned int q = 0; q < n_cell_points; ++q)
      {
        reaction[first + q][lane]  = cell_reaction[q];
        viscosity[first + q][lane] = cell_viscosity[q];
        grad_div[first + q][lane]  = cell_grad_div[q];
        for (unsigned int d = 0; d < dim; ++d)
          convection[first + q][d][lane] = cell_convection[q][d];
      }
  }

  template <int dim>
  void MomentumOperator<dim>::set_face(const cell_iterator &cell,
                                       const unsigned int   face,
                                       const double        *penalty,
                                       const double        *face_mu)
  {
    const auto [first, lane] = first_entry_and_lane(
      face_slot[cell->active_cell_index() * GeometryInfo<dim>::faces_per_cell + face],
      n_face_points);
    for (unsigned int q = 0; q < n_face_points; ++q)
      {
        face_penalty[first + q][lane]   = penalty[q];
        face_viscosity[first + q][lane] = face_mu[q];
      }
  }

  template <int dim>
  void MomentumOperator<dim>::apply(Vector       &dst,
                                    const Vector &src,
                                    const bool    plain) const
  {
    // The default degree with its loop bounds known to the compiler; the rest with
    // them chosen at run time.
    if (data.get_dof_handler().get_fe().degree == 2)
      apply_with_degree<2, 3>(dst, src, plain);
    else
      apply_with_degree<-1, 0>(dst, src, plain);
  }

  template <int dim>
  template <int degree, int n_q_points_1d>
  void MomentumOperator<dim>::apply_with_degree(Vector       &dst,
                                                const Vector &src,
                                                const bool    plain) const
  {
    using Range                 = std::pair<unsigned int, unsigned int>;
    using Worker                = std::function<void(
      const MatrixFree<dim, double> &, Vector &, const Vector &, const Range &)>;
    const Number forward_share  = make_vectorized_array(forward);
    const Number backward_share = make_vectorized_array(1 - forward);
    // On cells and faces alike: u and grad u at the points from the DoFs (the plain
    // ones, constrained values included, or with the constraints resolved), and back.
    const auto read_and_evaluate = [plain](auto &phi, const Vector &in) {
      if (plain)
        phi.read_dof_values_plain(in);
      else
        phi.read_dof_values(in);
      phi.evaluate(EvaluationFlags::values | EvaluationFlags::gradients);
    };
    const auto integrate_and_add = [](auto &phi, Vector &out) {
      phi.integrate(EvaluationFlags::values | EvaluationFlags::gradients);
      phi.distribute_local_to_global(out);
    };
    const Worker cell_part = [&](const MatrixFree<dim, double> &,
                                 Vector       &out,
                                 const Vector &in,
                                 const Range  &range) {
      FEEvaluation<dim, degree, n_q_points_1d, dim, double> phi(data);
      for (unsigned int batch = range.first; batch < range.second; ++batch)
        {
          phi.reinit(batch);
          read_and_evaluate(phi, in);
          const std::size_t first = batch * n_cell_points;
          for (unsigned int q = 0; q < n_cell_points; ++q)
            {
              const Tensor<1, dim, Number>  u        = phi.get_value(q);
              const Tensor<2, dim, Number>  gradient = phi.get_gradient(q);
              const Tensor<1, dim, Number> &c        = convection[first + q];
              Tensor<1, dim, Number>        value =
                reaction[first + q] * u + forward_share * (gradient * c);
              Tensor<2, dim, Number> flux =
                viscosity[first + q] * gradient - backward_share * outer_product(u, c);
              for (unsigned int i = 0; i < dim; ++i)
                flux[i][i] += grad_div[first + q] * gradient[i][i];
              phi.submit_value(value, q);
              phi.submit_gradient(flux, q);
            }
          integrate_and_add(phi, out);
        }
    };
    const Worker no_inner_faces =
      [](const MatrixFree<dim, double> &, Vector &, const Vector &, const Range &) {};
    const Worker boundary_part = [&](const MatrixFree<dim, double> &,
                                     Vector       &out,
                                     const Vector &in,
                                     const Range  &range) {
      FEFaceEvaluation<dim, degree, n_q_points_1d, dim, double> phi(data, true);
      for (unsigned int face = range.first; face < range.second; ++face)
        {
          if (!face_term_ids.count(data.get_boundary_id(face)))
            continue;
          phi.reinit(face);
          read_and_evaluate(phi, in);
          const std::size_t first = (face - data.n_inner_face_batches()) * n_face_points;
          for (unsigned int q = 0; q < n_face_points; ++q)
            {
              const Tensor<1, dim, Number> u  = phi.get_value(q);
              const Number                &mu = face_viscosity[first + q];
              phi.submit_value(
                face_penalty[first + q] * u - mu * phi.get_normal_derivative(q), q);
              phi.submit_normal_derivative(-mu * u, q);
            }
          integrate_and_add(phi, out);
        }
    };
    if (face_term_ids.empty())
      data.cell_loop(cell_part, dst, src, true);
    else
      data.loop(cell_part, no_inner_faces, boundary_part, dst, src, true);
  }

  template <int dim>
  void MomentumOperator<dim>::vmult(Vector &dst, const Vector &src) const
  {
    apply(dst, src, false);
    for (const unsigned int i : data.get_constrained_dofs())
      dst.local_element(i) = src.local_element(i);
  }

  template <int dim>
  void MomentumOperator<dim>::subtract_constrained_values(Vector       &rhs,
                                                          const Vector &constrained) const
  {
    Vector product;
    initialize_dof_vector(product);
    apply(product, constrained, true);
    rhs -= product;
  }

  template <int dim>
  void MomentumOperator<dim>::initialize_dof_vector(Vector &vector) const
  {
    data.initialize_dof_vector(vector);
  }

  template <int dim>
  void MomentumOperator<dim>::evaluate(const cell_iterator &cell,
                                       const Vector        &field,
                                       Tensor<1, dim>      *values,
                                       Tensor<2, dim>      *gradients) const
  {
    const unsigned int slot = cell_slot[cell->active_cell_index()];
    Assert(slot != numbers::invalid_unsigned_int, ExcInternalError());
    auto &phi = point_evaluator->phi;
    phi.reinit(slot / lanes);
    phi.read_dof_values_plain(field);
    phi.evaluate(gradients ? EvaluationFlags::values | EvaluationFlags::gradients
                           : EvaluationFlags::values);
    const unsigned int lane = slot % lanes;
    for (unsigned int q = 0; q < n_cell_points; ++q)
      {
        const Tensor<1, dim, Number> value = phi.get_value(q);
        for (unsigned int c = 0; c < dim; ++c)
          values[q][c] = value[c][lane];
        if (gradients)
          {
            const Tensor<2, dim, Number> gradient = phi.get_gradient(q);
            for (unsigned int c = 0; c < dim; ++c)
              for (unsigned int d = 0; d < dim; ++d)
                gradients[q][c][d] = gradient[c][d][lane];
          }
      }
  }

  template <int dim>
  const std::vector<unsigned int> &MomentumOperator<dim>::constrained_dofs() const
  {
    return data.get_constrained_dofs();
  }

  template class MomentumOperator<2>;
  template class MomentumOperator<3>;
} // namespace riprap
