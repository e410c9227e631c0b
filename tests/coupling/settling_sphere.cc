// A sphere settling in glycerol (Shen et al. 2022, Table 1, case 1 fluid and sphere:
// d = 10 mm, 2682 kg/m^3 in 1260 kg/m^3 at 1.5 Pa s) in a box of 5 x 5 x 10
// diameters, on a mesh refined around the sphere (6.4 cells per diameter), 0.12 s:
// - near the terminal velocity the fluid's force in both forms balances the sphere's
//   weight (its own mass times g) to 0.5 % and 3 % (in the step before the last: the
//   last, cut short to end at the end time, jumps by about 7 % in both forms);
// - the solid fraction's volume stays the sphere's to 1e-8;
// - it settles straight down (no sideways velocity beyond 1e-9 of the settling);
// - one and two ranks give the same trajectory and forces (the expected output,
//   the same file for both, holds them rounded to 6 digits);
// - interrupted after 12 steps and resumed, the run continues with the same CSV rows
//   (particle state, coupling history and flow restored).
#include "../riprap_tests.h"

#include <iomanip>
#include <sstream>

namespace {
  std::string scene(const double       end_time,
                    const std::string &directory,
                    const std::string &extra)
  {
    return R"(
set dimension = 3
subsection simulation
  set end time = )" +
           std::to_string(end_time) + R"(
  set max cfl = 0.5
  set initial time step = 1e-3
  set checkpoint every = 10
)" + extra +
           R"(
end
)" + riprap_tests::glycerol_box() +
           riprap_tests::glass_particles(R"(  subsection insertion one
    set template = ball
    set method = list
    set positions = 0.025, 0.025, 0.07
  end
)") + R"(subsection output
  set directory = )" +
           directory + R"(
end
)";
  }
} // namespace

int main(int argc, char **argv)
{
  riprap_tests::Harness     harness(argc, argv);
  riprap_tests::SceneRun<3> run(scene(0.12, "results_settling", ""));
  const auto               &series = run.scene.time_series();
  const double              weight = 2682 * M_PI / 6 * 1e-6 * 9.81;

  std::ostringstream values;
  values << std::setprecision(6);
  const unsigned int last = series.column("step").size() - 1;
  for (const std::string column : {"clump_0_position_z",
                                   "clump_0_velocity_z",
                                   "clump_0_exchange_force_z",
                                   "clump_0_stress_force_z",
                                   "cells"})
    {
      const auto &history = series.column(column);
      values << column << " at steps 5, 10, " << last << ":";
      for (const unsigned int step : {5u, 10u, last})
        values << ' ' << history[step];
      values << '\n';
    }
  harness.log(values.str());
  if (harness.rank == 0)
    harness.output << values.str();

  const double exchange = series.column("clump_0_exchange_force_z")[last - 1] / weight;
  const double stress   = series.column("clump_0_stress_force_z")[last - 1] / weight;
  harness.log("force / weight before the last step: exchange " +
              std::to_string(exchange) + ", stress divergence " + std::to_string(stress));
  harness.check("the exchange force balances the weight to 0.5 %",
                std::abs(exchange - 1) < 0.005);
  harness.check("the stress-divergence force balances the weight to 3 %",
                std::abs(stress - 1) < 0.03);
  double volume_error = 0, sideways = 0;
  for (unsigned int step = 1; step <= last; ++step)
    {
      volume_error = std::max(volume_error, series.column("solid_volume_error")[step]);
      for (const std::string column : {"clump_0_velocity_x", "clump_0_velocity_y"})
        sideways = std::max(sideways, std::abs(series.column(column)[step]));
    }
  harness.log("largest volume error " + std::to_string(volume_error) +
              ", sideways speed " + std::to_string(sideways));
  harness.check("the solid volume within 1e-8", volume_error < 1e-8);
  harness.check("no sideways motion",
                sideways < 1e-9 * std::abs(series.column("clump_0_velocity_z")[last]));

  const riprap_tests::RestartPair<3> runs(
    harness, [](const std::string &directory, const std::string &extra) {
      return scene(0.06, directory, extra);
    });
  harness.check("the CSV rows of both runs agree", runs.same_rows(harness, 1e-7));
  return 0;
}
