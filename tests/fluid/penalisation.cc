// The implicit penalisation of FluidCoefficients (the entry point of the particles'
// rigid-body constraint): with kappa (u_s - u) over a periodic box and u_s a vortex
// array, the velocity must follow u_s up to the mesh's approximation error, and the
// solutions for kappa = 1e3, 1e4, 1e5 must approach their limit as 1 / kappa (their
// successive differences fall by about 10).
#include "../riprap_tests.h"

#include <riprap/mesh/create_mesh.h>

#include <deal.II/fe/mapping_q.h>
#include <deal.II/numerics/vector_tools_integrate_difference.h>

using namespace dealii;

namespace {
  // u_s = (sin 2 pi x cos 2 pi y, -cos 2 pi x sin 2 pi y), periodic and divergence-free.
  class PenalisedBox : public riprap::FluidCoefficients<2>
  {
  public:
    explicit PenalisedBox(const double kappa)
        : kappa(kappa)
    {}

    void evaluate(const Triangulation<2>::active_cell_iterator &,
                  const Quadrature<2> &,
                  const std::vector<Point<2>> &points,
                  double,
                  Values &values) const override
    {
      values.resize(points.size());
      for (unsigned int q = 0; q < points.size(); ++q)
        {
          values.density[q]          = 1;
          values.viscosity[q]        = 0.01;
          values.body_force[q]       = Tensor<1, 2>();
          values.penalty[q]          = kappa;
          values.penalty_velocity[q] = target(points[q]);
        }
    }

    double reference_density() const override
    {
      return 1;
    }

    static Tensor<1, 2> target(const Point<2> &p)
    {
      const double a = 2 * M_PI * p[0], b = 2 * M_PI * p[1];
      return Tensor<1, 2>({std::sin(a) * std::cos(b), -std::cos(a) * std::sin(b)});
    }

  private:
    const double kappa;
  };

  class Target : public Function<2>
  {
  public:
    Target()
        : Function<2>(2)
    {}
    double value(const Point<2> &p, const unsigned int c) const override
    {
      return PenalisedBox::target(p)[c];
    }
  };
} // namespace

int main(int argc, char **argv)
{
  riprap_tests::Harness   harness(argc, argv);
  const auto              file = riprap::read_scene_text("penalisation", R"(
subsection mesh
  set box = 0, 0 : 1, 1
  set repetitions = 8, 8
)" + riprap_tests::periodic_square_boundaries() + R"(end
subsection fluid
  set linear tolerance = 1e-11
end
)");
  riprap::MeshParameters  mesh;
  riprap::FluidParameters fluid;
  mesh.parse_parameters(file, 2);
  fluid.parse_parameters(file, 2);

  std::vector<double>                                     mismatch;
  std::vector<LinearAlgebra::distributed::Vector<double>> solutions;
  for (const double kappa : {1e4, 1e5, 1e6})
    {
      parallel::distributed::Triangulation<2> triangulation(MPI_COMM_WORLD);
      riprap::create_mesh(triangulation, mesh, file);
      const MappingQ<2> mapping(1);
      TimerOutput       timer(
        MPI_COMM_WORLD, std::cout, TimerOutput::never, TimerOutput::wall_times);
      riprap::NavierStokesProjection<2> flow(triangulation, mapping, fluid, mesh, timer);
      flow.set_coefficients(std::make_shared<PenalisedBox>(kappa));
      flow.setup_dofs();
      flow.set_initial_conditions(
        Functions::ZeroFunction<2>(2), Functions::ZeroFunction<2>(), 0);
      const double dt = 0.01;
      for (unsigned int step = 1; step <= 20; ++step)
        flow.advance(step * dt, dt);

      Vector<double> cellwise(triangulation.n_active_cells());
      VectorTools::integrate_difference(mapping,
                                        flow.velocity_dof_handler(),
                                        flow.velocity(),
                                        Target(),
                                        cellwise,
                                        QGauss<2>(4),
                                        VectorTools::L2_norm);
      const double error =
        VectorTools::compute_global_error(triangulation, cellwise, VectorTools::L2_norm);
      mismatch.push_back(error / std::sqrt(0.5)); // |u_s|_L2 = sqrt(1/2)
      solutions.push_back(flow.velocity());
      harness.log("kappa " + std::to_string(kappa) + ": relative mismatch " +
                  std::to_string(mismatch.back()) + ", kinetic energy " +
                  std::to_string(flow.diagnostics().kinetic_energy));
    }
  harness.check("the velocity follows the target to 1e-2", mismatch[0] < 1e-2);
  std::vector<double> differences;
  for (unsigned int i = 1; i < solutions.size(); ++i)
    {
      auto difference = solutions[i - 1];
      difference.zero_out_ghost_values();
      difference -= solutions[i];
      differences.push_back(difference.l2_norm() / solutions[i].l2_norm());
      harness.log("|u(kappa) - u(10 kappa)| / |u| = " +
                  std::to_string(differences.back()));
    }
  const double ratio = differences[0] / differences[1];
  harness.log("ratio " + std::to_string(ratio));
  harness.check("the solutions approach their limit as 1 / kappa",
                ratio > 7 && ratio < 13);
  return 0;
}
