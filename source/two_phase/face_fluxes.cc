#include <riprap/two_phase/face_fluxes.h>

#include <deal.II/base/qprojector.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/lac/la_parallel_vector.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/trilinos_sparsity_pattern.h>

#include <algorithm>

namespace riprap {
  using namespace dealii;

  namespace {
    bool is_open(const MeshParameters &mesh, const types::boundary_id id)
    {
      return mesh.boundaries.at(id).type == BoundaryType::open;
    }

    /// Whether the cell's vertices span a parallelepiped (to round-off): a degree-1
    /// mapping is affine there. Vertices are numbered lexicographically.
    template <int dim>
    bool is_parallelepiped(const typename Triangulation<dim>::cell_iterator &cell)
    {
      const Point<dim> origin    = cell->vertex(0);
      const double     tolerance = 1e-12 * cell->diameter();
      for (const unsigned int v : cell->vertex_indices())
        {
          // v = sum over its set bits d of (vertex(2^d) - origin), from the origin.
          Tensor<1, dim> expected;
          for (unsigned int d = 0; d < dim; ++d)
            if (v & (1u << d))
              expected += cell->vertex(1u << d) - origin;
          if ((cell->vertex(v) - origin - expected).norm() > tolerance)
            return false;
        }
      return true;
    }
  } // namespace

  template <int dim>
  FaceFluxes<dim>::FaceFluxes(const MeshParameters &mesh, const double tolerance)
      : mesh(mesh)
      , tolerance(tolerance)
  {}

  template <int dim>
  void FaceFluxes<dim>::reinit(const CellFaces<dim> &faces,
                               const MPI_Comm        new_communicator)
  {
    communicator          = new_communicator;
    const auto &partition = *faces.partitioner;
    const auto  global    = [&](const unsigned int i) {
      return partition.local_to_global(i);
    };

    unsigned int open_faces = 0;
    for (const auto &face : faces.faces)
      if (face.second == CellFaces<dim>::no_cell && is_open(mesh, face.boundary))
        ++open_faces;
    // Without an open boundary psi is defined up to a constant: hold it in cell 0. The
    // boundary fluxes then sum to zero, so every cell's equation still holds.
    const bool pin = Utilities::MPI::sum(open_faces, communicator) == 0;

    TrilinosWrappers::SparsityPattern sparsity(
      partition.locally_owned_range(), communicator, 2 * dim + 1);
    const auto couple = [&](const unsigned int row, const unsigned int column) {
      if (faces.is_owned(row))
        {
          sparsity.add(global(row), global(row));
          if (column != CellFaces<dim>::no_cell)
            sparsity.add(global(row), global(column));
        }
    };
    for (const auto &face : faces.faces)
      {
        couple(face.first, face.second);
        if (face.second != CellFaces<dim>::no_cell)
          couple(face.second, face.first);
      }
    for (unsigned int i = 0; i < faces.n_owned; ++i)
      sparsity.add(global(i), global(i));
    sparsity.compress();

    laplacian.reinit(sparsity);
    const auto add =
      [&](const unsigned int row, const unsigned int column, const double value) {
        if (faces.is_owned(row))
          laplacian.add(global(row), global(column), value);
      };
    for (const auto &face : faces.faces)
      if (face.second != CellFaces<dim>::no_cell)
        {
          add(face.first, face.first, face.coefficient);
          add(face.first, face.second, -face.coefficient);
          add(face.second, face.second, face.coefficient);
          add(face.second, face.first, -face.coefficient);
        }
      else if (is_open(mesh, face.boundary))
        add(face.first, face.first, face.coefficient);
    if (pin && partition.in_local_range(0))
      laplacian.add(0, 0, faces.faces.empty() ? 1.0 : faces.faces.front().coefficient);
    laplacian.compress(VectorOperation::add);

    TrilinosWrappers::PreconditionAMG::AdditionalData amg;
    amg.elliptic              = true;
    amg.higher_order_elements = false;
    amg.smoother_sweeps       = 2;
    preconditioner.initialize(laplacian, amg);
    divergence_rhs.reinit(partition.locally_owned_range(), communicator);
    potential.reinit(divergence_rhs);
    indexed_layout = nullptr;
  }

  template <int dim>
  void FaceFluxes<dim>::index_affine_faces(
    const CellFaces<dim>                             &faces,
    const Mapping<dim>                               &mapping,
    const DoFHandler<dim>                            &velocity_dofs,
    const LinearAlgebra::distributed::Vector<double> &velocity)
  {
    const auto &fe = velocity_dofs.get_fe();
    affine_start.assign(faces.faces.size(), by_quadrature);
    affine_indices.clear();
    indexed_layout                 = velocity.get_partitioner().get();
    const auto *polynomial_mapping = dynamic_cast<const MappingQ<dim> *>(&mapping);
    if (polynomial_mapping == nullptr || polynomial_mapping->get_degree() != 1 ||
        !fe.is_primitive() || fe.n_base_elements() != 1 ||
        fe.element_multiplicity(0) != dim)
      return;

    const auto           &base = fe.base_element(0);
    const QGauss<dim - 1> quadrature(fe.degree + 1);
    face_dofs.assign(GeometryInfo<dim>::faces_per_cell, {});
    for (const unsigned int f : GeometryInfo<dim>::face_indices())
      {
        const Quadrature<dim> on_face = QProjector<dim>::project_to_face(
          ReferenceCells::get_hypercube<dim>(), quadrature, f);
        std::vector<double> integral(base.n_dofs_per_cell(), 0.0);
        for (unsigned int b = 0; b < base.n_dofs_per_cell(); ++b)
          for (unsigned int q = 0; q < on_face.size(); ++q)
            integral[b] += on_face.weight(q) * base.shape_value(b, on_face.point(q));
        for (unsigned int i = 0; i < fe.n_dofs_per_cell(); ++i)
          {
            const auto [component, b] = fe.system_to_component_index(i);
            if (std::abs(integral[b]) > 1e-14)
              face_dofs[f].push_back({i, component, integral[b]});
          }
      }

    const auto &triangulation = velocity_dofs.get_triangulation();
    const auto &layout        = *velocity.get_partitioner();
    std::vector<types::global_dof_index> dof_indices(fe.n_dofs_per_cell());
    for (unsigned int k = 0; k < faces.faces.size(); ++k)
      {
        const auto &face = faces.faces[k];
        if ((face.second == CellFaces<dim>::no_cell &&
             mesh.is_impermeable(face.boundary)) ||
            !is_parallelepiped<dim>(face.cell))
          continue;
        const typename DoFHandler<dim>::active_cell_iterator cell(
          &triangulation, face.cell->level(), face.cell->index(), &velocity_dofs);
        cell->get_dof_indices(dof_indices);
        affine_start[k] = affine_indices.size();
        for (const FaceDof &dof : face_dofs[face.face_no])
          affine_indices.push_back(layout.global_to_local(dof_indices[dof.cell_dof]));
      }
  }

  template <int dim>
  unsigned int FaceFluxes<dim>::compute(
    const CellFaces<dim>                             &faces,
    const Mapping<dim>                               &mapping,
    const DoFHandler<dim>                            &velocity_dofs,
    const LinearAlgebra::distributed::Vector<double> &velocity,
    std::vector<double>                              &flux)
  {
    const auto           &fe = velocity_dofs.get_fe();
    const QGauss<dim - 1> quadrature(fe.degree + 1);
    FEFaceValues<dim>     face_values(
      mapping, fe, quadrature, update_values | update_normal_vectors | update_JxW_values);
    const FEValuesExtractors::Vector velocities(0);
    std::vector<Tensor<1, dim>>      u(quadrature.size());
    const auto                      &triangulation = velocity_dofs.get_triangulation();

    if (indexed_layout != velocity.get_partitioner().get())
      index_affine_faces(faces, mapping, velocity_dofs, velocity);

    flux.assign(faces.faces.size(), 0.0);
    // The net outflow of each owned cell, in the partitioner's order of the owned cells.
    divergence_rhs     = 0;
    double *divergence = divergence_rhs.begin();
    for (unsigned int k = 0; k < faces.faces.size(); ++k)
      {
        const auto &face = faces.faces[k];
        if (face.second == CellFaces<dim>::no_cell && mesh.is_impermeable(face.boundary))
          continue;
        double sum = 0;
        if (affine_start[k] != by_quadrature)
          {
            const unsigned int *index = &affine_indices[affine_start[k]];
            for (const FaceDof &dof : face_dofs[face.face_no])
              sum +=
                dof.weight * face.area[dof.component] * velocity.local_element(*index++);
          }
        else
          {
            const typename DoFHandler<dim>::active_cell_iterator cell(
              &triangulation, face.cell->level(), face.cell->index(), &velocity_dofs);
            face_values.reinit(cell, face.face_no);
            face_values[velocities].get_function_values(velocity, u);
            for (const unsigned int q : face_values.quadrature_point_indices())
              sum += u[q] * face_values.normal_vector(q) * face_values.JxW(q);
          }
        flux[k] = sum;
        if (faces.is_owned(face.first))
          divergence[face.first] += sum;
        if (face.second != CellFaces<dim>::no_cell && faces.is_owned(face.second))
          divergence[face.second] -= sum;
      }

    const double norm = divergence_rhs.l2_norm();
    if (norm == 0)
      return 0;
    potential = 0;
    SolverControl                           control(1000, tolerance * norm);
    SolverCG<TrilinosWrappers::MPI::Vector> cg(control);
    cg.solve(laplacian, potential, divergence_rhs, preconditioner);

    LinearAlgebra::distributed::Vector<double> psi(faces.partitioner);
    std::copy(potential.begin(), potential.end(), psi.begin()); // the same order
    psi.update_ghost_values();
    for (unsigned int k = 0; k < faces.faces.size(); ++k)
      {
        const auto &face = faces.faces[k];
        if (face.second != CellFaces<dim>::no_cell)
          flux[k] -= face.coefficient *
                     (psi.local_element(face.first) - psi.local_element(face.second));
        else if (is_open(mesh, face.boundary))
          flux[k] -= face.coefficient * psi.local_element(face.first);
      }
    return control.last_step();
  }

  template <int dim>
  unsigned int FaceFluxes<dim>::n_affine_faces() const
  {
    return std::count_if(
      affine_start.begin(), affine_start.end(), [](const unsigned int start) {
        return start != by_quadrature;
      });
  }

  template class FaceFluxes<2>;
  template class FaceFluxes<3>;
} // namespace riprap
