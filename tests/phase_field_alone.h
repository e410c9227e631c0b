// A phase field driven by a velocity the test prescribes, without the flow solver: the
// set-up shared by the tests of the transport and of the refinement band.
#pragma once

#include <riprap/core/parameter_file.h>
#include <riprap/mesh/create_mesh.h>
#include <riprap/scene/scene.h>
#include <riprap/two_phase/phase_field.h>

#include <deal.II/base/function.h>
#include <deal.II/base/timer.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/lac/la_parallel_vector.h>
#include <deal.II/numerics/vector_tools_interpolate.h>

#include <iostream>
#include <memory>
#include <string>

namespace riprap_tests {
  /// The mesh and the phase field of a scene text (subsections mesh and phases), and a
  /// Q2 velocity on that mesh.
  template <int dim>
  struct PhaseFieldAlone
  {
    explicit PhaseFieldAlone(const std::string &text)
        : file(riprap::read_scene_text("phase field", text))
        , triangulation(MPI_COMM_WORLD)
        , mapping(1)
        , timer(MPI_COMM_WORLD,
                std::cout,
                dealii::TimerOutput::never,
                dealii::TimerOutput::wall_times)
        , velocity_fe(dealii::FE_Q<dim>(2), dim)
        , velocity_dofs(triangulation)
    {
      mesh.parse_parameters(file, dim);
      phases.parse_parameters(file, dim);
      riprap::create_mesh(triangulation, mesh, file);
      phase = std::make_unique<riprap::PhaseField<dim>>(
        triangulation, mapping, phases, mesh, timer);
      phase->setup_dofs();
      velocity_dofs.distribute_dofs(velocity_fe);
      dealii::IndexSet relevant;
      dealii::DoFTools::extract_locally_relevant_dofs(velocity_dofs, relevant);
      velocity.reinit(velocity_dofs.locally_owned_dofs(), relevant, MPI_COMM_WORLD);
    }

    /// The velocity interpolated from @p field, and the phase field's fluxes from it.
    void prepare_fluxes(const dealii::Function<dim> &field)
    {
      dealii::VectorTools::interpolate(mapping, velocity_dofs, field, velocity);
      velocity.update_ghost_values();
      phase->prepare_fluxes(velocity_dofs, velocity);
    }

    riprap::ParameterFile                              file;
    riprap::MeshParameters                             mesh;
    riprap::PhaseParameters                            phases;
    dealii::parallel::distributed::Triangulation<dim>  triangulation;
    const dealii::MappingQ<dim>                        mapping;
    dealii::TimerOutput                                timer;
    std::unique_ptr<riprap::PhaseField<dim>>           phase;
    const dealii::FESystem<dim>                        velocity_fe;
    dealii::DoFHandler<dim>                            velocity_dofs;
    dealii::LinearAlgebra::distributed::Vector<double> velocity;
  };
} // namespace riprap_tests
