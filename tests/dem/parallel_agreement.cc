// A scene of particles only run on 1 and 2 ranks: the contact work is split between
// the ranks and the per-clump sums reduced, so both give the same trajectories to
// round-off (the expected outputs of both runs are identical).
#include "../riprap_harness.h"

#include <riprap/scene/dem_scene.h>
#include <riprap/scene/scene.h>

#include <iomanip>

int main(int argc, char **argv)
{
  riprap_tests::Harness       test(argc, argv);
  const riprap::ParameterFile file =
    riprap::read_scene_file(RIPRAP_SOURCE_DIR "/tests/dem/falling_rocks.prm");
  riprap::DemScene scene(file, MPI_COMM_WORLD);
  test.check("scene runs", scene.run() == 0);
  const auto &clumps = scene.particles().clumps();
  // Collective: every rank takes part.
  const auto statistics = scene.particles().contact_statistics();
  if (test.rank == 0)
    {
      test.output << std::setprecision(8)
                  << "contacts at the end: " << statistics.sphere_contacts << "\n"
                  << "kinetic energy: " << scene.particles().kinetic_energy() << "\n";
      for (const unsigned int c : {0u, 17u, 39u})
        test.output << "clump " << c << " at " << clumps[c].position.transpose()
                    << ", angular velocity " << clumps[c].angular_velocity.transpose()
                    << "\n";
    }
}
