// Checkpoint and restart: a run interrupted after 12 steps (as by SIGTERM: it writes a
// checkpoint and stops) and resumed must give the same fields and the same CSV rows as
// the uninterrupted run, including across adaptive mesh changes.
#include "../riprap_tests.h"

#include <deal.II/numerics/vector_tools_integrate_difference.h>

using namespace dealii;

namespace {
  std::string scene(const std::string &directory, const std::string &extra)
  {
    return R"(
set dimension = 2
subsection simulation
  set end time = 0.1
  set max cfl = 1
  set initial time step = 0.005
  set checkpoint every = 10
)" + extra +
           R"(
end
)" + riprap_tests::cylinder_channel_flow() +
           R"(
subsection refinement
  set every = 6
  set max level = 2
end
subsection output
  set directory = )" +
           directory + R"(
  set every = 0.04
end
subsection quantities of interest
  set force boundaries = 2
end
)";
  }

} // namespace

int main(int argc, char **argv)
{
  riprap_tests::Harness harness(argc, argv);

  const riprap_tests::RestartPair<2> runs(harness, scene);
  const auto                        &full = *runs.full, &resumed = *runs.resumed;

  harness.check("both runs end on the same mesh",
                full.scene.fluid().n_dofs() == resumed.scene.fluid().n_dofs() &&
                  full.scene.time_series().column("cells").back() ==
                    resumed.scene.time_series().column("cells").back());
  // DoF numbers may differ between the two meshes' partitions: compare the fields at
  // points instead.
  double largest_difference = 0, largest_value = 0;
  for (unsigned int i = 0; i < 12; ++i)
    {
      const Point<2> point(0.05 + 0.18 * i, 0.03 + 0.03 * i);
      const double   p_full    = full.scene.fluid().pressure_at(point);
      const double   p_resumed = resumed.scene.fluid().pressure_at(point);
      largest_difference = std::max(largest_difference, std::abs(p_full - p_resumed));
      largest_value      = std::max(largest_value, std::abs(p_full));
    }
  harness.log("largest pressure difference at 12 points " +
              std::to_string(largest_difference) + " (largest pressure " +
              std::to_string(largest_value) + ")");
  harness.check("final pressures agree to 1e-7 relative",
                largest_difference < 1e-7 * largest_value);

  harness.check("the CSV rows of both runs agree", runs.same_rows(harness, 1e-7));
  return 0;
}
