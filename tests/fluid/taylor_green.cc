// 2D Taylor-Green vortex on a periodic square, an exact solution of the Navier-Stokes
// equations. Asserts the observed orders of the L2 errors with Q2/Q1: in space
// (velocity >= 2.8, pressure >= 1.8 on three meshes, small steps) and in time (BDF2:
// >= 1.8 from the differences of runs with halved steps on one mesh, which cancels
// the spatial error).
#include "../riprap_tests.h"

#include <deal.II/base/function.h>
#include <deal.II/numerics/vector_tools_integrate_difference.h>

using namespace dealii;

namespace {
  constexpr double nu = 0.1;

  class ExactVelocity : public Function<2>
  {
  public:
    ExactVelocity()
        : Function<2>(2)
    {}
    double value(const Point<2> &p, const unsigned int c) const override
    {
      const double decay = std::exp(-2 * nu * get_time());
      return c == 0 ? std::sin(p[0]) * std::cos(p[1]) * decay
                    : -std::cos(p[0]) * std::sin(p[1]) * decay;
    }
  };

  class ExactPressure : public Function<2>
  {
  public:
    double value(const Point<2> &p, const unsigned int) const override
    {
      return 0.25 * (std::cos(2 * p[0]) + std::cos(2 * p[1])) *
             std::exp(-4 * nu * get_time());
    }
  };

  std::string scene(const unsigned int refinement, const double dt, const double end_time)
  {
    return R"(
set dimension = 2
subsection simulation
  set end time = )" +
           std::to_string(end_time) + R"(
  set time step = )" +
           std::to_string(dt) + R"(
end
subsection mesh
  set type = box
  set box = 0, 0 : 6.283185307179586, 6.283185307179586
  set repetitions = 4, 4
  set initial refinement = )" +
           std::to_string(refinement) + R"(
)" + riprap_tests::periodic_square_boundaries() +
           R"(end
subsection fluid
  set density = 1
  set viscosity = 0.1
  set linear tolerance = 1e-11
  set initial velocity = sin(x)*cos(y); -cos(x)*sin(y)
  set initial pressure = 0.25*(cos(2*x)+cos(2*y))
end
subsection output
  set directory = results_)" +
           std::to_string(refinement) + "_" + std::to_string(dt) + R"(
end
)";
  }
} // namespace

int main(int argc, char **argv)
{
  riprap_tests::Harness harness(argc, argv);

  // Space: three meshes, steps small enough that the time error is negligible.
  std::vector<std::pair<double, double>> spatial;
  for (unsigned int refinement = 1; refinement <= 3; ++refinement)
    {
      riprap_tests::SceneRun<2> run(scene(refinement, 0.0025, 0.05));
      ExactVelocity             velocity;
      ExactPressure             pressure;
      velocity.set_time(0.05);
      pressure.set_time(0.05);
      spatial.push_back(run.scene.fluid().errors(velocity, pressure));
      harness.log("cells " + std::to_string(16 << (2 * refinement)) +
                  ": velocity error " + std::to_string(spatial.back().first) +
                  ", pressure error " + std::to_string(spatial.back().second));
    }
  for (unsigned int i = 1; i < spatial.size(); ++i)
    {
      const double velocity_order =
        riprap_tests::order(spatial[i - 1].first, spatial[i].first);
      const double pressure_order =
        riprap_tests::order(spatial[i - 1].second, spatial[i].second);
      harness.log("spatial orders: velocity " + std::to_string(velocity_order) +
                  ", pressure " + std::to_string(pressure_order));
      if (i == spatial.size() - 1)
        {
          harness.check("spatial order of the velocity >= 2.8", velocity_order >= 2.8);
          harness.check("spatial order of the pressure >= 1.8", pressure_order >= 1.8);
        }
    }

  // Time: one mesh, halved steps; differences of successive solutions.
  std::vector<std::unique_ptr<riprap_tests::SceneRun<2>>> runs;
  for (const double dt : {0.1, 0.05, 0.025, 0.0125})
    runs.push_back(std::make_unique<riprap_tests::SceneRun<2>>(scene(3, dt, 1.0)));
  std::vector<double> differences;
  for (unsigned int i = 1; i < runs.size(); ++i)
    {
      const auto &coarse = runs[i - 1]->scene.fluid();
      const auto &fine   = runs[i]->scene.fluid();
      // The same mesh and numbering: the owned values subtract, then the ghosts.
      auto difference = coarse.velocity();
      difference.zero_out_ghost_values();
      difference -= fine.velocity();
      difference.update_ghost_values();
      Vector<double> cellwise(
        coarse.velocity_dof_handler().get_triangulation().n_active_cells());
      VectorTools::integrate_difference(coarse.velocity_dof_handler(),
                                        difference,
                                        Functions::ZeroFunction<2>(2),
                                        cellwise,
                                        QGauss<2>(4),
                                        VectorTools::L2_norm);
      differences.push_back(VectorTools::compute_global_error(
        coarse.velocity_dof_handler().get_triangulation(),
        cellwise,
        VectorTools::L2_norm));
      harness.log("|u(dt) - u(dt/2)| = " + std::to_string(differences.back()));
    }
  for (unsigned int i = 1; i < differences.size(); ++i)
    {
      const double temporal_order =
        riprap_tests::order(differences[i - 1], differences[i]);
      harness.log("temporal order " + std::to_string(temporal_order));
      if (i == differences.size() - 1)
        harness.check("temporal order of the velocity (BDF2) >= 1.8",
                      temporal_order >= 1.8);
    }
  return 0;
}
