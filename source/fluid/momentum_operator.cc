#include <riprap/fluid/momentum_kernel.h>

namespace riprap {
  namespace {
    /// Whether the four-wide kernel was built and this CPU can run it.
    bool simd_kernel_runs_here()
    {
#ifdef RIPRAP_WITH_AVX2_KERNEL
      return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#else
      return false;
#endif
    }

    /// The four-wide kernel where @p simd (only where simd_kernel_runs_here()), else
    /// the one-cell kernel.
    template <int dim>
    std::unique_ptr<typename MomentumOperator<dim>::Kernel> make_kernel(const bool simd)
    {
#ifdef RIPRAP_WITH_AVX2_KERNEL
      if (simd)
        return make_avx2_momentum_kernel<dim>();
#endif
      (void)simd;
      return std::make_unique<MomentumKernel<dim, VectorizedArray<double, 1>, -1>>();
    }
  } // namespace

  template <int dim>
  MomentumOperator<dim>::MomentumOperator(const bool allow_simd)
      : allow_simd(allow_simd)
  {}

  template <int dim>
  MomentumOperator<dim>::~MomentumOperator() = default;

  template <int dim>
  void MomentumOperator<dim>::reinit(const Mapping<dim>                 &mapping,
                                     const DoFHandler<dim>              &dofs,
                                     const AffineConstraints<double>    &constraints,
                                     const unsigned int                  n_q_points_1d,
                                     const std::set<types::boundary_id> &ids)
  {
    // The four-wide kernel is built for one degree only: the library's evaluators for
    // the others exist for one double.
    const bool simd = allow_simd && dofs.get_fe().degree == simd_kernel_degree &&
                      n_q_points_1d == simd_kernel_degree + 1 && simd_kernel_runs_here();
    if (!kernel || simd != (kernel->lanes_per_batch() > 1))
      kernel = make_kernel<dim>(simd);
    kernel->reinit(mapping, dofs, constraints, n_q_points_1d, ids);
  }

  template <int dim>
  void MomentumOperator<dim>::set_convection_split(const double forward)
  {
    kernel->set_convection_split(forward);
  }

  template <int dim>
  void MomentumOperator<dim>::set_cell(const cell_iterator  &cell,
                                       const double         *reaction,
                                       const double         *viscosity,
                                       const Tensor<1, dim> *convection,
                                       const double         *grad_div)
  {
    kernel->set_cell(cell, reaction, viscosity, convection, grad_div);
  }

  template <int dim>
  void MomentumOperator<dim>::set_face(const cell_iterator &cell,
                                       const unsigned int   face,
                                       const double        *penalty,
                                       const double        *viscosity)
  {
    kernel->set_face(cell, face, penalty, viscosity);
  }

  template <int dim>
  void MomentumOperator<dim>::vmult(Vector &dst, const Vector &src) const
  {
    kernel->apply(dst, src, false);
    for (const unsigned int i : kernel->constrained_dofs())
      dst.local_element(i) = src.local_element(i);
  }

  template <int dim>
  void MomentumOperator<dim>::subtract_constrained_values(Vector       &rhs,
                                                          const Vector &constrained) const
  {
    Vector product;
    initialize_dof_vector(product);
    kernel->apply(product, constrained, true);
    rhs -= product;
  }

  template <int dim>
  void MomentumOperator<dim>::initialize_dof_vector(Vector &vector) const
  {
    kernel->initialize_dof_vector(vector);
  }

  template <int dim>
  void MomentumOperator<dim>::evaluate(const cell_iterator &cell,
                                       const Vector        &field,
                                       Tensor<1, dim>      *values,
                                       Tensor<2, dim>      *gradients) const
  {
    kernel->evaluate(cell, field, values, gradients);
  }

  template <int dim>
  void MomentumOperator<dim>::integrate(const cell_iterator  &cell,
                                        const Tensor<1, dim> *values,
                                        const Tensor<2, dim> *gradients,
                                        double               *local) const
  {
    kernel->integrate(cell, values, gradients, local);
  }

  template <int dim>
  void MomentumOperator<dim>::add_cell_diagonal(const cell_iterator &cell,
                                                double              *local) const
  {
    kernel->add_cell_diagonal(cell, local);
  }

  template <int dim>
  const std::vector<unsigned int> &MomentumOperator<dim>::constrained_dofs() const
  {
    return kernel->constrained_dofs();
  }

  template <int dim>
  const std::vector<typename MomentumOperator<dim>::cell_iterator>
    &MomentumOperator<dim>::cells_in_batch_order() const
  {
    return kernel->cells_in_batch_order();
  }

  template <int dim>
  MomentumOperator<dim>::Sweep::Sweep(const MomentumOperator &op)
      : op(op)
  {
    op.kernel->begin_sweep();
  }

  template <int dim>
  MomentumOperator<dim>::Sweep::~Sweep()
  {
    op.kernel->end_sweep();
  }

  template <int dim>
  unsigned int MomentumOperator<dim>::lanes_per_batch() const
  {
    return kernel->lanes_per_batch();
  }

  template class MomentumOperator<2>;
  template class MomentumOperator<3>;
} // namespace riprap
