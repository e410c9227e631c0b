// Two-phase scenes as a user runs them. (1) A single-phase scene builds no phase
// field. (2) The first 0.06 s of a 2D dam break (a water column a x 2a, a = 5 cm, open
// top) give the same water volume and kinetic energy on one and on two
// MPI ranks; the same expected output, rounded to 7 digits, serves both rank counts.
#include "../riprap_tests.h"

#include <iomanip>
#include <sstream>

int main(int argc, char **argv)
{
  riprap_tests::Harness harness(argc, argv);
  {
    riprap_tests::SceneRun<2> single(R"(
set dimension = 2
subsection simulation
  set end time = 0.02
  set time step = 0.01
end
)" + riprap_tests::cylinder_channel_flow(),
                                     "single_phase");
    harness.check("a single-phase scene allocates no phase field",
                  single.scene.phase_field() == nullptr);
  }

  riprap_tests::SceneRun<2> dam_break(R"(
set dimension = 2
subsection simulation
  set end time = 0.06
  set max cfl = 0.5
  set initial time step = 1e-4
end
)" + riprap_tests::dam_break_tank("32, 20"),
                                      "dam_break");
  const auto               *phase = dam_break.scene.phase_field();
  harness.check("a two-phase scene has a phase field", phase != nullptr);
  const auto        &series = dam_break.scene.time_series();
  std::ostringstream line;
  line << std::setprecision(7) << "dam break at t = 0.06: water volume "
       << phase->diagnostics().water_volume << ", kinetic energy "
       << dam_break.scene.fluid().diagnostics().kinetic_energy;
  if (harness.rank == 0)
    harness.output << line.str() << std::endl;
  line << ", " << series.n_rows() << " rows, alpha in ["
       << phase->diagnostics().min_fraction << ", 1 + "
       << phase->diagnostics().max_fraction - 1 << "]";
  harness.log(line.str());
  harness.check("alpha within [-1e-6, 1 + 1e-6]",
                phase->diagnostics().min_fraction >= -1e-6 &&
                  phase->diagnostics().max_fraction <= 1 + 1e-6);
  harness.check("the water volume is conserved to 1e-12",
                std::abs(phase->diagnostics().water_volume - 0.005) < 1e-12 * 0.005);
  return 0;
}
