#pragma once

#include <deal.II/base/partitioner.h>
#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/mapping.h>

#include <limits>
#include <memory>
#include <vector>

namespace riprap {
  /**
   * The finite-volume view of a distributed mesh with one value per cell (a DG0
   * DoFHandler): every face that touches a locally owned cell, once, with its
   * geometry. Cells are addressed by their local index in the DG0 vector layout
   * (owned cells first, then ghosts), so that cell data can be held in
   * LinearAlgebra::distributed::Vector and exchanged with update_ghost_values().
   *
   * Each face is described from one designated side, its "first" cell: the finer cell
   * at a hanging face, else the cell with the smaller CellId. Every rank that sees a
   * face designates the same side, so a flux computed from the first cell's data is
   * the same number on every rank, and what leaves one cell enters the other exactly.
   */
  template <int dim>
  class CellFaces
  {
  public:
    static constexpr unsigned int no_cell = std::numeric_limits<unsigned int>::max();

    struct Face
    {
      unsigned int first  = no_cell; ///< local index of the designated cell
      unsigned int second = no_cell; ///< the other cell; no_cell at the boundary
      dealii::types::boundary_id boundary = dealii::numbers::internal_face_boundary_id;
      /// Outward normal of the first cell times the face's area.
      dealii::Tensor<1, dim> area;
      dealii::Point<dim>     centre;
      /// |area| over the distance between the cell centres (to the face centre at the
      /// boundary): the two-point coefficient of a cell-centred Laplacian.
      double coefficient = 0;
      /// The first cell and its face number, for evaluating finite element fields.
      typename dealii::Triangulation<dim>::active_cell_iterator cell;
      unsigned int                                              face_no = 0;
    };

    /// Build the face list, the cell volumes and centres for the current mesh.
    void reinit(const dealii::DoFHandler<dim> &cell_dofs,
                const dealii::Mapping<dim>    &mapping);

    /// Local index of @p cell (active, locally owned or ghost).
    unsigned int index(
      const typename dealii::DoFHandler<dim>::active_cell_iterator &cell) const;

    bool is_owned(const unsigned int local_index) const
    {
      return local_index < n_owned;
    }

    std::vector<Face>               faces;
    std::vector<double>             volume; ///< per local cell index
    std::vector<dealii::Point<dim>> centre;
    unsigned int                    n_owned = 0;
    std::shared_ptr<const dealii::Utilities::MPI::Partitioner> partitioner;
  };
} // namespace riprap
