#include <riprap/two_phase/cell_faces.h>

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_values.h>

namespace riprap {
  using namespace dealii;

  template <int dim>
  unsigned int CellFaces<dim>::index(
    const typename DoFHandler<dim>::active_cell_iterator &cell) const
  {
    std::vector<types::global_dof_index> dof(1);
    cell->get_dof_indices(dof);
    return partitioner->global_to_local(dof[0]);
  }

  template <int dim>
  void CellFaces<dim>::reinit(const DoFHandler<dim> &cell_dofs,
                              const Mapping<dim>    &mapping)
  {
    Assert(cell_dofs.get_fe().n_dofs_per_cell() == 1, ExcMessage("needs a DG0 element"));
    IndexSet relevant;
    DoFTools::extract_locally_relevant_dofs(cell_dofs, relevant);
    partitioner = std::make_shared<Utilities::MPI::Partitioner>(
      cell_dofs.locally_owned_dofs(), relevant, cell_dofs.get_communicator());
    n_owned                    = partitioner->locally_owned_size();
    const unsigned int n_local = n_owned + partitioner->n_ghost_indices();

    volume.assign(n_local, 0.0);
    centre.assign(n_local, Point<dim>());
    const QGauss<dim> quadrature(2);
    FEValues<dim>     cell_values(mapping,
                              cell_dofs.get_fe(),
                              quadrature,
                              update_JxW_values | update_quadrature_points);
    for (const auto &cell : cell_dofs.active_cell_iterators())
      if (!cell->is_artificial())
        {
          cell_values.reinit(cell);
          const unsigned int i = index(cell);
          for (const unsigned int q : cell_values.quadrature_point_indices())
            {
              volume[i] += cell_values.JxW(q);
              centre[i] += cell_values.JxW(q) * cell_values.quadrature_point(q);
            }
          centre[i] /= volume[i];
        }

    const QGauss<dim - 1> face_quadrature(2);
    FEFaceValues<dim>     face_values(mapping,
                                  cell_dofs.get_fe(),
                                  face_quadrature,
                                  update_JxW_values | update_normal_vectors |
                                    update_quadrature_points);
    faces.clear();
    const auto add_face = [&](const typename DoFHandler<dim>::active_cell_iterator &first,
                              const unsigned int face_no,
                              const unsigned int second) {
      Face face;
      face.first   = index(first);
      face.second  = second;
      face.cell    = first;
      face.face_no = face_no;
      face_values.reinit(first, face_no);
      double area = 0;
      for (const unsigned int q : face_values.quadrature_point_indices())
        {
          area += face_values.JxW(q);
          face.area += face_values.JxW(q) * face_values.normal_vector(q);
          face.centre += face_values.JxW(q) * face_values.quadrature_point(q);
        }
      face.centre /= area;
      const Tensor<1, dim> unit_normal = face.area / face.area.norm();
      const Tensor<1, dim> offset      = (second == no_cell ? Tensor<1, dim>(face.centre)
                                                            : Tensor<1, dim>(centre[second])) -
                                    Tensor<1, dim>(centre[face.first]);
      // The normal distance; bounded below for skewed cells.
      const double distance =
        std::max(std::abs(offset * unit_normal), 0.1 * offset.norm());
      face.coefficient = area / distance;
      if (second == no_cell)
        face.boundary = first->face(face_no)->boundary_id();
      faces.push_back(face);
    };

    for (const auto &cell : cell_dofs.active_cell_iterators())
      if (cell->is_locally_owned())
        for (const unsigned int f : cell->face_indices())
          {
            if (cell->has_periodic_neighbor(f))
              AssertThrow(false,
                          ExcMessage("cell faces across periodic boundaries are not "
                                     "supported"));
            if (cell->at_boundary(f))
              add_face(cell, f, no_cell);
            else if (cell->neighbor_is_coarser(f))
              add_face(cell, f, index(cell->neighbor(f)));
            else if (cell->face(f)->has_children())
              {
                // The finer cells designate these faces; only ghosts need us to add them.
                for (unsigned int s = 0; s < cell->face(f)->n_active_descendants(); ++s)
                  {
                    const auto child = cell->neighbor_child_on_subface(f, s);
                    if (child->is_locally_owned())
                      continue;
                    for (const unsigned int child_face : child->face_indices())
                      if (!child->at_boundary(child_face) &&
                          child->neighbor_is_coarser(child_face) &&
                          child->neighbor(child_face) == cell)
                        add_face(child, child_face, index(cell));
                  }
              }
            else
              {
                const auto neighbor = cell->neighbor(f);
                if (cell->id() < neighbor->id())
                  add_face(cell, f, index(neighbor));
                else if (!neighbor->is_locally_owned())
                  add_face(neighbor, cell->neighbor_of_neighbor(f), index(cell));
              }
          }
  }

  template class CellFaces<2>;
  template class CellFaces<3>;
} // namespace riprap
