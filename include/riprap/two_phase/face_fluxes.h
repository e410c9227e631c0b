#pragma once

#include <riprap/mesh/mesh_parameters.h>
#include <riprap/two_phase/cell_faces.h>

#include <deal.II/fe/mapping.h>
#include <deal.II/lac/la_parallel_vector.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>

#include <vector>

namespace riprap {
  /**
   * Volume fluxes through the cell faces from a finite element velocity, made exactly
   * divergence-free cell by cell. The projection leaves the velocity only weakly
   * divergence-free; a transported fraction needs fluxes whose sum over each cell is
   * zero, or a full cell would fill beyond 1. The correction is the gradient of a
   * cell-centred potential psi with two-point fluxes:
   *   F_f' = F_f - T_f (psi_P - psi_N),   sum over the faces of P of F_f' = 0,
   * a constant-coefficient Laplacian whose matrix and AMG depend on the mesh only.
   * Walls and slip walls carry no flux; open boundaries hold psi = 0; inlets keep
   * their flux.
   *
   * Where the mapping is affine (degree 1 on a parallelepiped cell) the flux of a face
   * is its area vector dotted with sum_i w_i u_i over the velocity's nodes on it, w_i
   * the integral of the scalar shape function i over the reference face, with the
   * local indices of those nodes found once per mesh: on the paper's channel the
   * fluxes with their correction take a sixth of the time of face quadrature.
   * Elsewhere the velocity is integrated by quadrature.
   */
  template <int dim>
  class FaceFluxes
  {
  public:
    FaceFluxes(const MeshParameters &mesh, double tolerance);

    /// Build the Laplacian and its preconditioner for the faces of the current mesh.
    void reinit(const CellFaces<dim> &faces, MPI_Comm communicator);

    /**
     * The corrected outward flux of every face of @p faces (from its first cell) for
     * the velocity @p velocity (ghosted) on @p velocity_dofs; returns the CG
     * iterations of the correction.
     */
    unsigned int compute(
      const CellFaces<dim>                                     &faces,
      const dealii::Mapping<dim>                               &mapping,
      const dealii::DoFHandler<dim>                            &velocity_dofs,
      const dealii::LinearAlgebra::distributed::Vector<double> &velocity,
      std::vector<double>                                      &flux);

    /// Faces whose flux the last compute() took from the reference-face integrals (walls
    /// carry none).
    unsigned int n_affine_faces() const;

  private:
    /// One velocity DoF of a cell that has a share in the flux through its face.
    struct FaceDof
    {
      unsigned int cell_dof;  ///< the DoF's index within the cell
      unsigned int component; ///< the velocity component it carries
      double       weight;    ///< its shape function's integral over the reference face
    };
    static constexpr unsigned int by_quadrature = static_cast<unsigned int>(-1);

    /// Find the faces of affinely mapped cells and the local indices (in @p velocity's
    /// layout) of the DoFs that carry their fluxes.
    void index_affine_faces(
      const CellFaces<dim>                                     &faces,
      const dealii::Mapping<dim>                               &mapping,
      const dealii::DoFHandler<dim>                            &velocity_dofs,
      const dealii::LinearAlgebra::distributed::Vector<double> &velocity);

    const MeshParameters                      mesh;
    const double                              tolerance;
    dealii::TrilinosWrappers::SparseMatrix    laplacian;
    dealii::TrilinosWrappers::PreconditionAMG preconditioner;
    /// The correction's right-hand side and potential, made with the matrix so that
    /// each solve reuses their map.
    dealii::TrilinosWrappers::MPI::Vector divergence_rhs, potential;
    MPI_Comm                              communicator = MPI_COMM_NULL;
    /// Per reference face number, the DoFs with a share in its flux.
    std::vector<std::vector<FaceDof>> face_dofs;
    /// Per face, where its local velocity indices start in affine_indices, or
    /// by_quadrature.
    std::vector<unsigned int> affine_start;
    std::vector<unsigned int> affine_indices;
    /// The velocity layout that affine_indices refer to; null until indexed for the
    /// current faces.
    const dealii::Utilities::MPI::Partitioner *indexed_layout = nullptr;
  };
} // namespace riprap
