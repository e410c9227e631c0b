#pragma once

// The momentum operator's work with one SIMD width, as a template: included by the
// translation units that instantiate it (momentum_operator.cc for one double,
// momentum_kernel_avx2.cc for four), each with the vectorisation it is built for.
#include <riprap/fluid/momentum_operator.h>

#include <deal.II/base/aligned_vector.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/tensor.h>
#include <deal.II/base/vectorization.h>
#include <deal.II/matrix_free/fe_evaluation.h>
#include <deal.II/matrix_free/matrix_free.h>

#include <algorithm>
#include <functional>
#include <memory>
#include <utility>

namespace riprap {
  /**
   * MomentumOperator's kernel for cell batches of Number (a VectorizedArray<double> of
   * some width). fixed_degree -1 takes any velocity degree, the default one with its
   * loop bounds known to the compiler; fixed_degree k takes only degree k with k + 1
   * points, and needs none of the library's precompiled evaluators for cells.
   */
  template <int dim, typename Number, int fixed_degree>
  class MomentumKernel final : public MomentumOperator<dim>::Kernel
  {
  public:
    using Vector        = typename MomentumOperator<dim>::Vector;
    using cell_iterator = typename MomentumOperator<dim>::cell_iterator;

    void reinit(const dealii::Mapping<dim>                 &mapping,
                const dealii::DoFHandler<dim>              &dofs,
                const dealii::AffineConstraints<double>    &constraints,
                unsigned int                                n_q_points_1d,
                const std::set<dealii::types::boundary_id> &face_term_ids) override;
    void set_convection_split(double forward) override;
    void set_cell(const cell_iterator          &cell,
                  const double                 *reaction,
                  const double                 *viscosity,
                  const dealii::Tensor<1, dim> *convection,
                  const double                 *grad_div) override;
    void set_face(const cell_iterator &cell,
                  unsigned int         face,
                  const double        *penalty,
                  const double        *viscosity) override;
    void apply(Vector &dst, const Vector &src, bool plain) const override;
    void initialize_dof_vector(Vector &vector) const override;
    void evaluate(const cell_iterator    &cell,
                  const Vector           &field,
                  dealii::Tensor<1, dim> *values,
                  dealii::Tensor<2, dim> *gradients) const override;
    void integrate(const cell_iterator          &cell,
                   const dealii::Tensor<1, dim> *values,
                   const dealii::Tensor<2, dim> *gradients,
                   double                       *local) const override;
    void add_cell_diagonal(const cell_iterator &cell, double *local) const override;
    void begin_sweep() const override;
    void end_sweep() const override;
    const std::vector<cell_iterator> &cells_in_batch_order() const override;
    const std::vector<unsigned int>  &constrained_dofs() const override;
    unsigned int                      lanes_per_batch() const override;

  private:
    /// Cells and faces per batch: lane l of batch b holds its data at slot b * lanes + l.
    static constexpr unsigned int lanes = Number::size();
    /// The points per direction that go with fixed_degree (0: chosen at run time).
    static constexpr int fixed_points_1d = fixed_degree < 0 ? 0 : fixed_degree + 1;

    /// The first entry of the points of @p slot in arrays of @p n_points per batch,
    /// and its lane.
    static std::pair<std::size_t, unsigned int> first_entry_and_lane(
      unsigned int slot, unsigned int n_points)
    {
      Assert(slot != dealii::numbers::invalid_unsigned_int, dealii::ExcInternalError());
      return {std::size_t(slot / lanes) * n_points, slot % lanes};
    }

    template <int degree, int n_q_points_1d>
    void apply_with_degree(Vector &dst, const Vector &src, bool plain) const;
    /// add_cell_diagonal() with the number of one-dimensional shape functions and
    /// points known to the compiler (0: read at run time).
    template <int n_shapes_fixed, int n_points_fixed>
    void add_cell_diagonal_with_sizes(const cell_iterator &cell, double *local) const;

    dealii::MatrixFree<dim, double, Number> data;
    std::set<dealii::types::boundary_id>    face_term_ids;
    unsigned int                            n_cell_points = 0, n_face_points = 0;
    double                                  forward = 1;
    dealii::AlignedVector<Number>           reaction, viscosity, grad_div;
    dealii::AlignedVector<dealii::Tensor<1, dim, Number>> convection;
    dealii::AlignedVector<Number>                         face_penalty, face_viscosity;
    /// Batch * lanes + lane of each active cell, and of each (cell, face) on a
    /// boundary with terms (numbers::invalid_unsigned_int elsewhere).
    std::vector<unsigned int> cell_slot, face_slot;
    /// For entry i of the evaluators' DoF values (component by component, each
    /// lexicographic), the element's number of that DoF.
    std::vector<unsigned int> element_dof;
    /// phi_i^2, phi_i phi_i' and phi_i'^2 of the one-dimensional shape functions at the
    /// one-dimensional points q: entry i * n_points_1d + q.
    std::vector<double> squares_1d, products_1d, derivative_squares_1d;
    unsigned int        n_points_1d = 0;
    /// This rank's cells, batch by batch.
    std::vector<cell_iterator> batch_order;

    /// A field's values (and gradients) at the points of one batch.
    struct EvaluatedBatch
    {
      const Vector *field          = nullptr;
      unsigned int  batch          = dealii::numbers::invalid_unsigned_int;
      bool          with_gradients = false;
      dealii::AlignedVector<dealii::Tensor<1, dim, Number>> values;
      dealii::AlignedVector<dealii::Tensor<2, dim, Number>> gradients;
    };
    /// In a sweep (begin_sweep()), the batch each field was last evaluated on.
    mutable std::vector<EvaluatedBatch> swept;
    mutable bool                        sweeping = false;

    /// The cell evaluator of evaluate(), built once per reinit() rather than per cell.
    struct PointEvaluator;
    std::unique_ptr<PointEvaluator> point_evaluator;
  };

  /// The velocity degree of the four-wide kernel (the default), with degree + 1
  /// points per direction.
  constexpr int simd_kernel_degree = 2;

  /// The kernel four doubles wide, for simd_kernel_degree only
  /// (momentum_kernel_avx2.cc); for CPUs with AVX2 and FMA.
  template <int dim>
  std::unique_ptr<typename MomentumOperator<dim>::Kernel> make_avx2_momentum_kernel();

  // Only the kernels' translation units include this header.
  using namespace dealii;

  template <int dim, typename Number, int fixed_degree>
  struct MomentumKernel<dim, Number, fixed_degree>::PointEvaluator
  {
    explicit PointEvaluator(const MatrixFree<dim, double, Number> &data)
        : phi(data)
    {}

    // With the degree chosen at run time (fixed_degree -1), the library's precompiled
    // kernels do the work.
    FEEvaluation<dim, fixed_degree, fixed_points_1d, dim, double, Number> phi;
    // Scratch of add_cell_diagonal(), kept from cell to cell.
    std::vector<double> weight, buffer, scalar, component;
    // evaluate()'s results outside a sweep.
    EvaluatedBatch scratch;
  };

  template <int dim, typename Number, int fixed_degree>
  void MomentumKernel<dim, Number, fixed_degree>::reinit(
    const Mapping<dim>                 &mapping,
    const DoFHandler<dim>              &dofs,
    const AffineConstraints<double>    &constraints,
    const unsigned int                  n_q_points_1d,
    const std::set<types::boundary_id> &ids)
  {
    face_term_ids = ids;
    typename MatrixFree<dim, double, Number>::AdditionalData additional;
    additional.tasks_parallel_scheme =
      MatrixFree<dim, double, Number>::AdditionalData::none;
    additional.mapping_update_flags =
      update_values | update_gradients | update_JxW_values;
    if (!face_term_ids.empty())
      additional.mapping_update_flags_boundary_faces =
        update_values | update_gradients | update_JxW_values | update_normal_vectors;
    data.reinit(mapping, dofs, constraints, QGauss<1>(n_q_points_1d), additional);
    point_evaluator = std::make_unique<PointEvaluator>(data);

    const auto &shape_info = data.get_shape_info();
    element_dof.assign(shape_info.lexicographic_numbering.begin(),
                       shape_info.lexicographic_numbering.end());
    const auto &univariate       = shape_info.data.front();
    n_points_1d                  = n_q_points_1d;
    const unsigned int n_entries = univariate.shape_values.size();
    squares_1d.resize(n_entries);
    products_1d.resize(n_entries);
    derivative_squares_1d.resize(n_entries);
    for (unsigned int i = 0; i < n_entries; ++i)
      {
        const double value       = univariate.shape_values[i][0];
        const double derivative  = univariate.shape_gradients[i][0];
        squares_1d[i]            = value * value;
        products_1d[i]           = value * derivative;
        derivative_squares_1d[i] = derivative * derivative;
      }

    n_cell_points              = Utilities::pow(n_q_points_1d, dim);
    n_face_points              = Utilities::pow(n_q_points_1d, dim - 1);
    const unsigned int n_cells = dofs.get_triangulation().n_active_cells();
    cell_slot.assign(n_cells, numbers::invalid_unsigned_int);
    batch_order.clear();
    swept.clear();
    for (unsigned int batch = 0; batch < data.n_cell_batches(); ++batch)
      for (unsigned int lane = 0; lane < data.n_active_entries_per_cell_batch(batch);
           ++lane)
        {
          const cell_iterator cell             = data.get_cell_iterator(batch, lane);
          cell_slot[cell->active_cell_index()] = batch * lanes + lane;
          batch_order.push_back(cell);
        }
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

  template <int dim, typename Number, int fixed_degree>
  void MomentumKernel<dim, Number, fixed_degree>::set_convection_split(
    const double new_forward)
  {
    forward = new_forward;
  }

  template <int dim, typename Number, int fixed_degree>
  void MomentumKernel<dim, Number, fixed_degree>::set_cell(
    const cell_iterator  &cell,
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

  template <int dim, typename Number, int fixed_degree>
  void MomentumKernel<dim, Number, fixed_degree>::set_face(const cell_iterator &cell,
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

  template <int dim, typename Number, int fixed_degree>
  void MomentumKernel<dim, Number, fixed_degree>::apply(Vector       &dst,
                                                        const Vector &src,
                                                        const bool    plain) const
  {
    // The default degree with its loop bounds known to the compiler; the rest with
    // them chosen at run time, where this kernel takes any degree.
    if constexpr (fixed_degree >= 0)
      apply_with_degree<fixed_degree, fixed_degree + 1>(dst, src, plain);
    else if (data.get_dof_handler().get_fe().degree == 2)
      apply_with_degree<2, 3>(dst, src, plain);
    else
      apply_with_degree<-1, 0>(dst, src, plain);
  }

  template <int dim, typename Number, int fixed_degree>
  template <int degree, int n_q_points_1d>
  void MomentumKernel<dim, Number, fixed_degree>::apply_with_degree(
    Vector &dst, const Vector &src, const bool plain) const
  {
    using Range                 = std::pair<unsigned int, unsigned int>;
    using Worker                = std::function<void(
      const MatrixFree<dim, double, Number> &, Vector &, const Vector &, const Range &)>;
    const Number forward_share  = make_vectorized_array<double, lanes>(forward);
    const Number backward_share = make_vectorized_array<double, lanes>(1 - forward);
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
    const Worker cell_part = [&](const MatrixFree<dim, double, Number> &,
                                 Vector       &out,
                                 const Vector &in,
                                 const Range  &range) {
      FEEvaluation<dim, degree, n_q_points_1d, dim, double, Number> phi(data);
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
    const Worker no_inner_faces = [](const MatrixFree<dim, double, Number> &,
                                     Vector &,
                                     const Vector &,
                                     const Range &) {};
    const Worker boundary_part  = [&](const MatrixFree<dim, double, Number> &,
                                     Vector       &out,
                                     const Vector &in,
                                     const Range  &range) {
      FEFaceEvaluation<dim, degree, n_q_points_1d, dim, double, Number> phi(data, true);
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

  template <int dim, typename Number, int fixed_degree>
  void MomentumKernel<dim, Number, fixed_degree>::initialize_dof_vector(
    Vector &vector) const
  {
    data.initialize_dof_vector(vector);
  }

  template <int dim, typename Number, int fixed_degree>
  void MomentumKernel<dim, Number, fixed_degree>::evaluate(
    const cell_iterator &cell,
    const Vector        &field,
    Tensor<1, dim>      *values,
    Tensor<2, dim>      *gradients) const
  {
    const unsigned int slot = cell_slot[cell->active_cell_index()];
    Assert(slot != numbers::invalid_unsigned_int, ExcInternalError());
    const unsigned int batch = slot / lanes, lane = slot % lanes;
    // In a sweep, the batch this field was last evaluated on; else the scratch entry.
    EvaluatedBatch *entry = &point_evaluator->scratch;
    if (sweeping)
      {
        const auto known = std::find_if(swept.begin(), swept.end(), [&](const auto &e) {
          return e.field == &field;
        });
        entry            = known != swept.end() ? &*known : &swept.emplace_back();
        entry->field     = &field;
      }
    if (!sweeping || entry->batch != batch || (gradients && !entry->with_gradients))
      {
        auto &phi = point_evaluator->phi;
        phi.reinit(batch);
        phi.read_dof_values_plain(field);
        phi.evaluate(gradients ? EvaluationFlags::values | EvaluationFlags::gradients
                               : EvaluationFlags::values);
        entry->batch          = batch;
        entry->with_gradients = gradients != nullptr;
        entry->values.resize(n_cell_points);
        entry->gradients.resize(gradients ? n_cell_points : 0);
        for (unsigned int q = 0; q < n_cell_points; ++q)
          {
            entry->values[q] = phi.get_value(q);
            if (gradients)
              entry->gradients[q] = phi.get_gradient(q);
          }
      }
    for (unsigned int q = 0; q < n_cell_points; ++q)
      {
        for (unsigned int c = 0; c < dim; ++c)
          values[q][c] = entry->values[q][c][lane];
        if (gradients)
          for (unsigned int c = 0; c < dim; ++c)
            for (unsigned int d = 0; d < dim; ++d)
              gradients[q][c][d] = entry->gradients[q][c][d][lane];
      }
  }

  template <int dim, typename Number, int fixed_degree>
  void MomentumKernel<dim, Number, fixed_degree>::begin_sweep() const
  {
    swept.clear();
    sweeping = true;
  }

  template <int dim, typename Number, int fixed_degree>
  void MomentumKernel<dim, Number, fixed_degree>::end_sweep() const
  {
    swept.clear();
    sweeping = false;
  }

  template <int dim, typename Number, int fixed_degree>
  const std::vector<typename MomentumKernel<dim, Number, fixed_degree>::cell_iterator>
    &MomentumKernel<dim, Number, fixed_degree>::cells_in_batch_order() const
  {
    return batch_order;
  }

  template <int dim, typename Number, int fixed_degree>
  void MomentumKernel<dim, Number, fixed_degree>::integrate(
    const cell_iterator  &cell,
    const Tensor<1, dim> *values,
    const Tensor<2, dim> *gradients,
    double               *local) const
  {
    const unsigned int slot = cell_slot[cell->active_cell_index()];
    Assert(slot != numbers::invalid_unsigned_int, ExcInternalError());
    auto &phi = point_evaluator->phi;
    phi.reinit(slot / lanes);
    const unsigned int lane = slot % lanes;
    for (unsigned int q = 0; q < n_cell_points; ++q)
      {
        // Every lane the same: only this cell's lane is read back.
        Tensor<1, dim, Number> value;
        Tensor<2, dim, Number> gradient;
        for (unsigned int c = 0; c < dim; ++c)
          {
            value[c] = values[q][c];
            for (unsigned int d = 0; d < dim; ++d)
              gradient[c][d] = gradients[q][c][d];
          }
        phi.submit_value(value, q);
        phi.submit_gradient(gradient, q);
      }
    phi.integrate(EvaluationFlags::values | EvaluationFlags::gradients);
    for (unsigned int i = 0; i < element_dof.size(); ++i)
      local[element_dof[i]] = phi.begin_dof_values()[i][lane];
  }

  template <int dim, typename Number, int fixed_degree>
  void MomentumKernel<dim, Number, fixed_degree>::add_cell_diagonal(
    const cell_iterator &cell, double *local) const
  {
    if (n_points_1d == 3 && squares_1d.size() == 9)
      add_cell_diagonal_with_sizes<3, 3>(cell, local);
    else
      add_cell_diagonal_with_sizes<0, 0>(cell, local);
  }

  template <int dim, typename Number, int fixed_degree>
  template <int n_shapes_fixed, int n_points_fixed>
  void MomentumKernel<dim, Number, fixed_degree>::add_cell_diagonal_with_sizes(
    const cell_iterator &cell, double *local) const
  {
    // Sizes known to the compiler where given (the default degree), else at run time.
    const unsigned int n        = n_points_fixed > 0 ? n_points_fixed : n_points_1d;
    const unsigned int n_1d     = n_shapes_fixed > 0
                                    ? n_shapes_fixed
                                    : static_cast<unsigned int>(squares_1d.size() / n);
    const unsigned int n_scalar = Utilities::pow(n_1d, dim);
    const unsigned int slot     = cell_slot[cell->active_cell_index()];
    Assert(slot != numbers::invalid_unsigned_int, ExcInternalError());
    auto &scratch = *point_evaluator;
    auto &phi     = scratch.phi;
    phi.reinit(slot / lanes);
    const unsigned int lane  = slot % lanes;
    const std::size_t  first = std::size_t(slot / lanes) * n_cell_points;

    // With T = J^-T (T_ij = d xi_j / d x_i) a shape function's gradient is T grad_xi,
    // so each term of the diagonal is a sum over the points of a weight times a
    // product over the directions of one of phi^2, phi phi' and phi'^2 (a pattern):
    // reference directions (j, k), j <= k, are pattern j * dim + k, one direction j
    // (the convection) dim * dim + j, none (the reaction) the last. The grad-div term
    // of component c takes patterns (j, k) with its own weights.
    constexpr unsigned int n_pair_patterns = dim * dim;
    constexpr unsigned int n_patterns      = n_pair_patterns + dim + 1;
    constexpr unsigned int none            = n_patterns - 1;
    auto                  &weight          = scratch.weight;
    weight.assign((n_patterns + dim * n_pair_patterns) * n_cell_points, 0.0);
    const auto at = [&](const unsigned int pattern, const unsigned int q) -> double & {
      return weight[pattern * n_cell_points + q];
    };
    const auto directional_at = [&](const unsigned int c,
                                    const unsigned int pattern,
                                    const unsigned int q) -> double & {
      return weight[(n_patterns + c * n_pair_patterns + pattern) * n_cell_points + q];
    };
    const double convection_share = 2 * forward - 1;
    for (unsigned int q = 0; q < n_cell_points; ++q)
      {
        const Tensor<2, dim, Number> transform = phi.inverse_jacobian(q);
        Tensor<2, dim>               t;
        for (unsigned int i = 0; i < dim; ++i)
          for (unsigned int j = 0; j < dim; ++j)
            t[i][j] = transform[i][j][lane];
        const double JxW = phi.JxW(q)[lane];
        const double mu  = viscosity[first + q][lane] * JxW;
        const double g   = grad_div[first + q][lane] * JxW;
        at(none, q)      = reaction[first + q][lane] * JxW;
        for (unsigned int j = 0; j < dim; ++j)
          {
            double c_j = 0;
            for (unsigned int i = 0; i < dim; ++i)
              c_j += convection[first + q][i][lane] * t[i][j];
            at(n_pair_patterns + j, q) = convection_share * c_j * JxW;
            for (unsigned int k = j; k < dim; ++k)
              {
                const double symmetry = j == k ? 1 : 2;
                double       g_jk     = 0;
                for (unsigned int i = 0; i < dim; ++i)
                  g_jk += t[i][j] * t[i][k];
                at(j * dim + k, q) = symmetry * mu * g_jk;
                for (unsigned int c = 0; c < dim; ++c)
                  directional_at(c, j * dim + k, q) = symmetry * g * t[c][j] * t[c][k];
              }
          }
      }

    // The one-dimensional factor of direction d in a pattern.
    const auto factor = [&](const unsigned int pattern, const unsigned int d) {
      if (pattern == none)
        return squares_1d.data();
      if (pattern >= n_pair_patterns)
        return pattern - n_pair_patterns == d ? products_1d.data() : squares_1d.data();
      const unsigned int j = pattern / dim, k = pattern % dim;
      if (j == k)
        return j == d ? derivative_squares_1d.data() : squares_1d.data();
      return j == d || k == d ? products_1d.data() : squares_1d.data();
    };
    // result += sum_q w_q prod_d A_d(i_d, q_d), one direction at a time: the index of
    // the points along the lowest remaining direction becomes the shape functions'.
    auto &buffer = scratch.buffer;
    buffer.resize(2 * std::max(n_cell_points, n_scalar));
    double    *in = buffer.data(), *out = in + buffer.size() / 2;
    const auto contract =
      [&](const unsigned int pattern, const double *w, double *result) {
        bool zero = true;
        for (unsigned int q = 0; q < n_cell_points && zero; ++q)
          zero = w[q] == 0;
        if (zero) // e.g. the products of different directions on a Cartesian cell
          return;
        const double *from        = w;
        unsigned int  size_before = 1, size_after = Utilities::pow(n, dim - 1);
        for (unsigned int d = 0; d < dim; ++d)
          {
            const double *a = factor(pattern, d);
            for (unsigned int after = 0; after < size_after; ++after)
              for (unsigned int i = 0; i < n_1d; ++i)
                for (unsigned int before = 0; before < size_before; ++before)
                  {
                    double sum = 0;
                    for (unsigned int q = 0; q < n; ++q)
                      sum += a[i * n + q] * from[(after * n + q) * size_before + before];
                    out[(after * n_1d + i) * size_before + before] = sum;
                  }
            std::swap(in, out);
            from = in;
            size_before *= n_1d;
            size_after /= n;
          }
        for (unsigned int i = 0; i < n_scalar; ++i)
          result[i] += from[i];
      };

    auto &scalar = scratch.scalar;
    scalar.assign(n_scalar, 0.0);
    for (unsigned int p = 0; p < n_patterns; ++p)
      contract(p, &at(p, 0), scalar.data());
    auto &component = scratch.component;
    for (unsigned int c = 0; c < dim; ++c)
      {
        component = scalar;
        for (unsigned int p = 0; p < n_pair_patterns; ++p)
          contract(p, &directional_at(c, p, 0), component.data());
        for (unsigned int i = 0; i < n_scalar; ++i)
          local[element_dof[c * n_scalar + i]] += component[i];
      }
  }

  template <int dim, typename Number, int fixed_degree>
  const std::vector<unsigned int>
    &MomentumKernel<dim, Number, fixed_degree>::constrained_dofs() const
  {
    return data.get_constrained_dofs();
  }

  template <int dim, typename Number, int fixed_degree>
  unsigned int MomentumKernel<dim, Number, fixed_degree>::lanes_per_batch() const
  {
    return lanes;
  }
} // namespace riprap
