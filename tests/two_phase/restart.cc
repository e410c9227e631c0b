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
subsection mesh
  set box = 0, 0 : 0.2, 0.125
  set repetitions = 8, 5
  subsection boundary 0
    set condition = wall
  end
  subsection boundary 1
    set condition = wall
  end
  subsection boundary 2
    set condition = wall
  end
  subsection boundary 3
    set condition = open
  end
end
subsection refinement
  set every = 5
  set max level = 2
  set indicators = free surface
end
subsection fluid
  set gravity = 0, -9.81
  set linear tolerance = 1e-12
end
subsection phases
  set initial water = box 0, 0 : 0.05, 0.1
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

  riprap_tests::SceneRun<2> full(scene("results_full", ""));
  {
    riprap_tests::SceneRun<2> interrupted(
      scene("results_restart", "  set interrupt after steps = 12"));
    harness.check("the interrupted run stops with exit code 3",
                  interrupted.exit_code == 3);
  }
  riprap_tests::SceneRun<2> resumed(scene("results_restart", "  set resume = true"));
  harness.check("the resumed run finishes", resumed.exit_code == 0);
  harness.check("both runs end after the same number of steps",
                full.scene.time().step_number() == resumed.scene.time().step_number());
  harness.check(
    "the CSV rows of both runs agree",
    riprap_tests::same_csv_rows(
      harness, "results_full/time_series.csv", "results_restart/time_series.csv", 1e-7));
  return 0;
}
