#pragma once

#include <deal.II/base/aligned_vector.h>
#include <deal.II/base/tensor.h>
#include <deal.II/base/vectorization.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/mapping.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/la_parallel_vector.h>
#include <deal.II/matrix_free/matrix_free.h>

#include <memory>
#include <set>
#include <vector>

namespace riprap {
  /**
   * The momentum step's operator applied without a matrix, cell by cell with sum
   * factorisation (deal.II's MatrixFree), on a vector Q_k space whose components it
   * does not couple:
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

    MomentumOperator();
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

  private:
    using Number = dealii::VectorizedArray<double>;

    void apply(Vector &dst, const Vector &src, bool plain) const;
    template <int degree, int n_q_points_1d>
    void apply_with_degree(Vector &dst, const Vector &src, bool plain) const;
    /// add_cell_diagonal() with the number of one-dimensional shape functions and
    /// points known to the compiler (0: read at run time).
    template <int n_shapes_fixed, int n_points_fixed>
    void add_cell_diagonal_with_sizes(const cell_iterator &cell, double *local) const;

    dealii::MatrixFree<dim, double>      data;
    std::set<dealii::types::boundary_id> face_term_ids;
    unsigned int                         n_cell_points = 0, n_face_points = 0;
    double                               forward = 1;
    dealii::AlignedVector<Number>        reaction, viscosity, grad_div;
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
    /// The cell evaluator of evaluate(), built once per reinit() rather than per cell.
    struct PointEvaluator;
    std::unique_ptr<PointEvaluator> point_evaluator;
  };
} // namespace riprap
