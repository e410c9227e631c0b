// Face fluxes on a 3D box with hanging nodes over two ranks: those taken from the
// reference-face integrals of the shape functions (degree-1 mapping, parallelepiped
// cells) equal those integrated by quadrature (the same cells under a degree-2
// mapping), and after the correction every cell's outflow vanishes.
#include "../riprap_harness.h"

#include <riprap/two_phase/cell_faces.h>
#include <riprap/two_phase/face_fluxes.h>

#include <deal.II/base/function.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_dgq.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/numerics/vector_tools_interpolate.h>

#include <algorithm>
#include <iomanip>
#include <sstream>

using namespace dealii;

namespace {
  /// A velocity that is neither polynomial nor divergence-free.
  class Swirl : public Function<3>
  {
  public:
    Swirl()
        : Function<3>(3)
    {}
    double value(const Point<3> &p, const unsigned int component) const override
    {
      switch (component)
        {
          case 0:
            return std::sin(3 * p[1]) + p[0] * p[2];
          case 1:
            return std::cos(2 * p[2] + p[0]);
          default:
            return std::exp(p[0]) * p[1];
        }
    }
  };
} // namespace

int main(int argc, char **argv)
{
  riprap_tests::Harness                   test(argc, argv);
  parallel::distributed::Triangulation<3> triangulation(MPI_COMM_WORLD);
  GridGenerator::subdivided_hyper_rectangle(
    triangulation, {3, 2, 2}, Point<3>(0, 0, 0), Point<3>(1.5, 0.8, 1), true);
  triangulation.refine_global(1);
  for (const auto &cell : triangulation.active_cell_iterators())
    if (cell->is_locally_owned() && cell->center()[0] < 0.6)
      cell->set_refine_flag();
  triangulation.execute_coarsening_and_refinement();

  // Walls all round but an open top (z = 1, id 5) and an open end (x = 1.5, id 1).
  riprap::MeshParameters mesh;
  for (types::boundary_id id = 0; id < 6; ++id)
    mesh.boundaries[id].type =
      id == 1 || id == 5 ? riprap::BoundaryType::open : riprap::BoundaryType::wall;

  const FESystem<3> velocity_fe(FE_Q<3>(2), 3);
  DoFHandler<3>     velocity_dofs(triangulation);
  velocity_dofs.distribute_dofs(velocity_fe);
  IndexSet relevant;
  DoFTools::extract_locally_relevant_dofs(velocity_dofs, relevant);
  AffineConstraints<double> hanging(relevant);
  DoFTools::make_hanging_node_constraints(velocity_dofs, hanging);
  hanging.close();
  LinearAlgebra::distributed::Vector<double> velocity(
    velocity_dofs.locally_owned_dofs(), relevant, MPI_COMM_WORLD);
  VectorTools::interpolate(velocity_dofs, Swirl(), velocity);
  hanging.distribute(velocity);
  velocity.update_ghost_values();

  const FE_DGQ<3> cell_fe(0);
  DoFHandler<3>   cell_dofs(triangulation);
  cell_dofs.distribute_dofs(cell_fe);

  const auto fluxes = [&](const Mapping<3>    &mapping,
                          std::vector<double> &flux,
                          unsigned int        &affine_faces,
                          unsigned int        &open_faces,
                          double              &largest_outflow) {
    riprap::CellFaces<3> faces;
    faces.reinit(cell_dofs, mapping);
    riprap::FaceFluxes<3> face_fluxes(mesh, 1e-12);
    face_fluxes.reinit(faces, MPI_COMM_WORLD);
    face_fluxes.compute(faces, mapping, velocity_dofs, velocity, flux);
    affine_faces = face_fluxes.n_affine_faces();
    open_faces =
      std::count_if(faces.faces.begin(), faces.faces.end(), [&](const auto &face) {
        return face.second != riprap::CellFaces<3>::no_cell ||
               !mesh.is_impermeable(face.boundary);
      });
    std::vector<double> outflow(faces.n_owned, 0.0);
    for (unsigned int k = 0; k < faces.faces.size(); ++k)
      {
        const auto &face = faces.faces[k];
        if (faces.is_owned(face.first))
          outflow[face.first] += flux[k];
        if (face.second != riprap::CellFaces<3>::no_cell && faces.is_owned(face.second))
          outflow[face.second] -= flux[k];
      }
    double largest = 0;
    for (unsigned int i = 0; i < faces.n_owned; ++i)
      largest = std::max(largest, std::abs(outflow[i]) / faces.volume[i]);
    largest_outflow = Utilities::MPI::max(largest, MPI_COMM_WORLD);
    return faces.faces.size();
  };

  std::vector<double> affine_flux, quadrature_flux;
  unsigned int        affine_faces = 0, quadrature_affine_faces = 0, open_faces = 0;
  double              affine_outflow = 0, quadrature_outflow = 0;
  const unsigned int  n_faces =
    fluxes(MappingQ<3>(1), affine_flux, affine_faces, open_faces, affine_outflow);
  fluxes(MappingQ<3>(2),
         quadrature_flux,
         quadrature_affine_faces,
         open_faces,
         quadrature_outflow);

  double gap = 0, largest = 0;
  for (unsigned int k = 0; k < n_faces; ++k)
    {
      gap     = std::max(gap, std::abs(affine_flux[k] - quadrature_flux[k]));
      largest = std::max(largest, std::abs(affine_flux[k]));
    }
  gap     = Utilities::MPI::max(gap, MPI_COMM_WORLD);
  largest = Utilities::MPI::max(largest, MPI_COMM_WORLD);
  std::ostringstream line;
  line << std::setprecision(3)
       << "faces: " << Utilities::MPI::sum(n_faces, MPI_COMM_WORLD)
       << ", from the reference integrals: "
       << Utilities::MPI::sum(affine_faces, MPI_COMM_WORLD)
       << " under the degree-1 mapping, "
       << Utilities::MPI::sum(quadrature_affine_faces, MPI_COMM_WORLD)
       << " under the degree-2 one; largest flux gap " << gap / largest
       << " of the largest flux; largest outflow per volume " << affine_outflow << " and "
       << quadrature_outflow;
  test.log(line.str());
  test.check("under a degree-1 mapping every face but the walls' takes the reference "
             "integrals, under a degree-2 one none",
             affine_faces == open_faces && affine_faces > 0 &&
               quadrature_affine_faces == 0);
  test.check("both give the same fluxes to 1e-12 of the largest", gap <= 1e-12 * largest);
  test.check("the corrected fluxes leave no cell with an outflow above 1e-9",
             affine_outflow < 1e-9 && quadrature_outflow < 1e-9);
}
