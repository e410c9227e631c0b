#pragma once

#include <deal.II/base/tensor.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/mapping.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/la_parallel_vector.h>

#include <memory>
#include <set>
#include <vector>

namespace riprap {
  /**
   * The momentum step's operator applied without a matrix, cell by cell with sum
   * factorisation (deal.II's MatrixFree, four cells at a time where the CPU allows),
   * on a vector Q_k space whose components it does not couple:
   *   (A u, v) = (r u, v) + (mu grad u, grad v) + f (c.grad u, v) - b (u, c.grad v)
   *            + sum_i (g d_i u_i, d_i v_i)
   *            + on the boundary faces that carry terms:
   *              (p u, v) - (mu d_n u, v) - (mu d_n v, u),
   * with r, mu, c, g given at the cell's quadrature points and p, mu at the face's by
   * the caller, f + b = 1. The points are those of QGauss(n_q_points_1d) and of its face
   * version, ordered as FEValues and FEFaceValues order them.
   *
   * Constrained DoFs (hanging nodes, Dirichlet values) are eliminated: A maps the
   * constrained space to itself, and is the identity on the constrained DoFs. The
   * contribution of inhomogeneous Dirichlet values goes to the right-hand side
   * through subtract_constrained_values().
   */
  template <int dim>
  class MomentumOperator
  {
  public:
    using Vector        = dealii::LinearAlgebra::distributed::Vector<double>;
    using cell_iterator = typename dealii::DoFHandler<dim>::active_cell_iterator;

    /// @p allow_simd false keeps the one-double kernel (to compare the two).
    explicit MomentumOperator(bool allow_simd = true);
    ~MomentumOperator();

    /// Rebuild for a new mesh or a new set of constrained DoFs; @p face_term_ids:
    /// the boundary ids whose faces carry terms.
    void reinit(const dealii::Mapping<dim>                 &mapping,
                const dealii::DoFHandler<dim>              &dofs,
                const dealii::AffineConstraints<double>    &constraints,
                unsigned int                                n_q_points_1d,
                const std::set<dealii::types::boundary_id> &face_term_ids);

    /// The share f of the convection in the form (c.grad u, v); b = 1 - f.
    void set_convection_split(double forward);

    /// The coefficients at the quadrature points of @p cell.
    void set_cell(const cell_iterator          &cell,
                  const double                 *reaction,
                  const double                 *viscosity,
                  const dealii::Tensor<1, dim> *convection,
                  const double                 *grad_div);

    /// The coefficients at the quadrature points of face @p face of @p cell, which
    /// lies on a boundary with terms.
    void set_face(const cell_iterator &cell,
                  unsigned int         face,
                  const double        *penalty,
                  const double        *viscosity);

    void vmult(Vector &dst, const Vector &src) const;

    /// rhs -= A u_D, where u_D holds the constrained values of @p constrained (hanging
    /// nodes included) and zero elsewhere.
    void subtract_constrained_values(Vector &rhs, const Vector &constrained) const;

    void initialize_dof_vector(Vector &vector) const;

    /// The values and, where @p gradients is not null, the gradients of @p field at
    /// the quadrature points of @p cell, in the order of set_cell(): a vector of this
    /// operator's layout, its ghost values updated and its constraints distributed.
    /// Reads by local index and sum factorisation, which costs a fraction of
    /// FEValues on a vector of global indices.
    void evaluate(const cell_iterator    &cell,
                  const Vector           &field,
                  dealii::Tensor<1, dim> *values,
                  dealii::Tensor<2, dim> *gradients) const;

    /**
     * The cell's share of a right-hand side, sum_q (values_q . v_i + gradients_q :
     * grad v_i) JxW_q for each DoF i of @p cell, into @p local in the element's
     * numbering of the cell's DoFs; values and gradients at the points of set_cell(),
     * gradients[q][c][d] the derivative along d of component c. Sum factorisation.
     */
    void integrate(const cell_iterator          &cell,
                   const dealii::Tensor<1, dim> *values,
                   const dealii::Tensor<2, dim> *gradients,
                   double                       *local) const;

    /**
     * The diagonal of the cell terms of the operator with the coefficients set_cell()
     * gave @p cell, added to @p local in the element's numbering of the cell's DoFs
     * (the face terms are not included). By sum factorisation over the squares and
     * products of the one-dimensional shape functions and their derivatives.
     */
    void add_cell_diagonal(const cell_iterator &cell, double *local) const;

    /// Local indices of the locally owned constrained DoFs.
    const std::vector<unsigned int> &constrained_dofs() const;

    /// This rank's cells, in the order of the operator's batches of cells.
    const std::vector<cell_iterator> &cells_in_batch_order() const;

    /**
     * While a Sweep lives, evaluate() computes each batch of cells once per field (a
     * batch takes the time of one cell, four-wide): a loop over cells_in_batch_order()
     * then evaluates every field once per batch. The fields must not change while it
     * lives.
     */
    class Sweep
    {
    public:
      explicit Sweep(const MomentumOperator &op);
      ~Sweep();
      Sweep(const Sweep &)            = delete;
      Sweep &operator=(const Sweep &) = delete;

    private:
      const MomentumOperator &op;
    };

    /// Cells per SIMD batch of the kernel in use: 4 where the CPU has AVX2 and FMA
    /// and the default degree is used, else 1 (Debian's deal.II is built without
    /// SIMD; riprap builds its own four-wide kernel for that case).
    unsigned int lanes_per_batch() const;

    /// What a kernel of one SIMD width provides (momentum_kernel.h).
    class Kernel
    {
    public:
      virtual ~Kernel() = default;
      virtual void reinit(const dealii::Mapping<dim>                 &mapping,
                          const dealii::DoFHandler<dim>              &dofs,
                          const dealii::AffineConstraints<double>    &constraints,
                          unsigned int                                n_q_points_1d,
                          const std::set<dealii::types::boundary_id> &face_term_ids) = 0;
      virtual void set_convection_split(double forward)                              = 0;
      virtual void set_cell(const cell_iterator          &cell,
                            const double                 *reaction,
                            const double                 *viscosity,
                            const dealii::Tensor<1, dim> *convection,
                            const double                 *grad_div)                                  = 0;
      virtual void set_face(const cell_iterator &cell,
                            unsigned int         face,
                            const double        *penalty,
                            const double        *viscosity)                                 = 0;
      /// dst = A src, with the constraints of src resolved, or with @p plain its
      /// constrained values taken as they are.
      virtual void apply(Vector &dst, const Vector &src, bool plain) const           = 0;
      virtual void initialize_dof_vector(Vector &vector) const                       = 0;
      virtual void evaluate(const cell_iterator    &cell,
                            const Vector           &field,
                            dealii::Tensor<1, dim> *values,
                            dealii::Tensor<2, dim> *gradients) const                 = 0;
      virtual void integrate(const cell_iterator          &cell,
                             const dealii::Tensor<1, dim> *values,
                             const dealii::Tensor<2, dim> *gradients,
                             double                       *local) const                                    = 0;
      virtual void add_cell_diagonal(const cell_iterator &cell, double *local) const = 0;
      virtual void begin_sweep() const                                               = 0;
      virtual void end_sweep() const                                                 = 0;
      virtual const std::vector<cell_iterator> &cells_in_batch_order() const         = 0;
      virtual const std::vector<unsigned int>  &constrained_dofs() const             = 0;
      virtual unsigned int                      lanes_per_batch() const              = 0;
    };

  private:
    /// Whether reinit() may choose the four-wide kernel.
    const bool              allow_simd;
    std::unique_ptr<Kernel> kernel;
  };
} // namespace riprap
