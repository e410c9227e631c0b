#include <riprap/two_phase/face_fluxes.h>

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_values.h>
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

    flux.assign(faces.faces.size(), 0.0);
    // The net outflow of each owned cell, in the partitioner's order of the owned cells.
    divergence_rhs     = 0;
    double *divergence = divergence_rhs.begin();
    for (unsigned int k = 0; k < faces.faces.size(); ++k)
      {
        const auto &face = faces.faces[k];
        if (face.second == CellFaces<dim>::no_cell && mesh.is_impermeable(face.boundary))
          continue;
        const typename DoFHandler<dim>::active_cell_iterator cell(
          &triangulation, face.cell->level(), face.cell->index(), &velocity_dofs);
        face_values.reinit(cell, face.face_no);
        face_values[velocities].get_function_values(velocity, u);
        double sum = 0;
        for (const unsigned int q : face_values.quadrature_point_indices())
          sum += u[q] * face_values.normal_vector(q) * face_values.JxW(q);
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

  template class FaceFluxes<2>;
  template class FaceFluxes<3>;
} // namespace riprap
