// Checkpoint and restart of a two-phase scene: a 2D dam break on the adaptive band
// mesh, interrupted after 12 steps (as by SIGTERM: it writes a checkpoint and stops)
// and resumed, must give the CSV rows of the uninterrupted run (water volume and its
// balance, the bounds of alpha, the surface front, the kinetic energy), across the
// mesh changes every 5 steps.
#include "../riprap_tests.h"

namespace {
  std::string scene(const std::string &directory, const std::string &extra)
  {
    return R"(
set dimension = 2
subsection simulation
  set end time = 0.05
  set max cfl = 0.5
  set initial time step = 1e-3
  set checkpoint every = 10
)" + extra +
           R"(
end
)" + riprap_tests::dam_break_tank("8, 5") +
           R"(
subsection refinement
  set every = 5
  set max level = 2
  set indicators = free surface
end
subsection output
  set directory = )" +
           directory + R"(
end
)";
  }
} // namespace

int main(int argc, char **argv)
{
  riprap_tests::Harness harness(argc, argv);

  const riprap_tests::RestartPair<2> runs(harness, scene);
  harness.check("the CSV rows of both runs agree", runs.same_rows(harness, 1e-7));
  return 0;
}
