// Two-phase scenes as a user runs them. (1) A single-phase scene builds no phase
// field. (2) The first 0.06 s of a 2D dam break (a water column a x 2a, a = 5 cm, open
// top) give the same water volume and kinetic energy on one and on two
// MPI ranks; the same expected output, rounded to 7 digits, serves both rank counts.
// (3) The dam break with two transport steps per flow step, (4) with the drag limited
// over the domain, (5) with the entropy viscosity.
#include "../riprap_tests.h"

#include <algorithm>
#include <iomanip>
#include <sstream>

namespace {
  /// The dam break to t = 0.06 s at @p max_cfl, with @p subsections added (settings
  /// beyond the tank's).
  std::string dam_break_scene(const std::string &max_cfl,
                              const std::string &subsections = "")
  {
    return R"(
set dimension = 2
subsection simulation
  set end time = 0.06
  set max cfl = )" +
           max_cfl + R"(
  set initial time step = 1e-4
end
)" + riprap_tests::dam_break_tank("32, 20") +
           subsections;
  }
} // namespace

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

  riprap_tests::SceneRun<2> dam_break(dam_break_scene("0.5"), "dam_break");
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

  // (3) Four times the flow's step with two transport steps in each: the transport stays
  // within its Courant number, bounded and conservative, and the flow close to (2). The
  // momentum step is BDF2 where the density does not change in the step: the kinetic
  // energy moved by 0.2 %, against 1.3 % when the step was BDF1 wherever the density
  // varied.
  riprap_tests::SceneRun<2> substepped(
    dam_break_scene("2", "subsection phases\n  set max substeps = 2\nend\n"),
    "dam_break_substeps");
  const auto  &substep_phase  = substepped.scene.phase_field()->diagnostics();
  const auto  &substep_series = substepped.scene.time_series();
  const auto  &substeps       = substep_series.column("phase_substeps");
  const auto  &courant        = substep_series.column("phase_courant");
  const double energy         = dam_break.scene.fluid().diagnostics().kinetic_energy;
  const double substep_energy = substepped.scene.fluid().diagnostics().kinetic_energy;
  harness.log("substeps: " + std::to_string(substep_series.n_rows()) + " rows, " +
              std::to_string(std::count(substeps.begin(), substeps.end(), 2.0)) +
              " with two transport steps, largest phase Courant number " +
              std::to_string(*std::max_element(courant.begin(), courant.end())) +
              ", kinetic energy " + std::to_string(substep_energy));
  harness.check("with max substeps = 2 some flow steps take two transport steps",
                std::count(substeps.begin(), substeps.end(), 2.0) > 0);
  harness.check("each transport step stays within max courant",
                *std::max_element(courant.begin(), courant.end()) <= 0.5 + 1e-12);
  harness.check("substeps: alpha within [-1e-6, 1 + 1e-6]",
                substep_phase.min_fraction >= -1e-6 &&
                  substep_phase.max_fraction <= 1 + 1e-6);
  harness.check("substeps: the water volume is conserved to 1e-12",
                std::abs(substep_phase.water_volume - 0.005) < 1e-12 * 0.005);
  harness.check("substeps: the kinetic energy within 0.5 % of one transport step's",
                std::abs(substep_energy - energy) < 0.005 * energy);

  // (4) The drag limited over the whole domain rather than per cell: less of it, so
  // more kinetic energy, but not much more this early.
  riprap_tests::SceneRun<2> domain_drag(
    dam_break_scene("0.5", "subsection phases\n  set momentum drag = domain\nend\n"),
    "dam_break_domain_drag");
  const auto  &shares        = domain_drag.scene.time_series().column("drag_share");
  const double domain_energy = domain_drag.scene.fluid().diagnostics().kinetic_energy;
  harness.log("domain drag: kinetic energy " + std::to_string(domain_energy) +
              ", largest share " +
              std::to_string(*std::max_element(shares.begin(), shares.end())));
  harness.check("the domain's drag share acts at some step",
                *std::max_element(shares.begin(), shares.end()) > 0);
  harness.check("the domain's share leaves more kinetic energy, by less than 5 %",
                domain_energy > energy && domain_energy < 1.05 * energy);
  harness.check("domain drag: the water volume is conserved to 1e-12",
                std::abs(domain_drag.scene.phase_field()->diagnostics().water_volume -
                         0.005) < 1e-12 * 0.005);

  // (5) The entropy viscosity damps grid-scale noise in the volume and stays out of the
  // walls' Nitsche terms: there its penalty, of order rho nu_E / h, held the water at
  // the floor (4.3 % less kinetic energy at 0.06 s, the front 1.3 mm behind; now 0.5 %
  // and 0.03 mm; doc/method.md, "What grows into the jets").
  riprap_tests::SceneRun<2> entropy(
    dam_break_scene("0.5", "subsection fluid\n  set entropy viscosity = 0.02\nend\n"),
    "dam_break_entropy_viscosity");
  const double entropy_energy = entropy.scene.fluid().diagnostics().kinetic_energy;
  const double entropy_front_shift =
    entropy.scene.time_series().column("water_front").back() -
    series.column("water_front").back();
  harness.log("entropy viscosity: kinetic energy " + std::to_string(entropy_energy) +
              ", front " + std::to_string(1000 * entropy_front_shift) +
              " mm from the run without");
  harness.check("the entropy viscosity takes less than 1.5 % of the kinetic energy",
                entropy_energy < energy && entropy_energy > 0.985 * energy);
  harness.check("the entropy viscosity moves the front by less than 0.5 mm",
                std::abs(entropy_front_shift) < 5e-4);
  return 0;
}
