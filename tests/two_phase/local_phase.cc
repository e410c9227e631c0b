// The fluid inside bodies taking the phase around them (PhaseField::take_local_phase)
// on 64 x 64 cells of the unit square, water below y = 0.5. Body A, a disk of radius
// 0.2 at (0.5, 0.5), crosses the surface and has carried air two cells deep below it,
// as a body moving down for a step does; body B, radius 0.08 at (0.5, 0.12), lies in
// the water with air inside. The solid fraction ramps over one cell across each
// surface. Afterwards the cells wholly inside A below y = 0.5 - h are water and those
// above y = 0.5 + h air (the plane fitted to the level set around A is the surface),
// the cells wholly inside B water (no surface near it: the shell's mean), and the
// water given to the bodies is what the balance counts after a phase step at rest.
// Body C, radius 0.03 at (0.15, 0.3) with air inside, has for its shell one row of cells
// just below the surface: points on a line, whose normal equations for the plane are
// singular (the wave on the rock pile stopped at such a matrix); it takes the shell's
// mean, water.
#include "../phase_field_alone.h"
#include "../riprap_harness.h"
#include "../riprap_tests.h"

#include <sstream>

using namespace dealii;

int main(int argc, char **argv)
{
  riprap_tests::Harness            test(argc, argv);
  riprap_tests::PhaseFieldAlone<2> scene(
    riprap_tests::open_top_box("0, 0 : 1, 1", "64, 64") + R"(
subsection phases
  set surface tension = 0
end
)");
  auto                       &phase = *scene.phase;
  const double                h     = 1.0 / 64;
  const std::vector<Point<2>> centres{
    Point<2>(0.5, 0.5), Point<2>(0.5, 0.12), Point<2>(0.15, 0.3)};
  const std::vector<double> radii{0.2, 0.08, 0.03};
  const auto                distance = [&](const Point<2> &p, const unsigned int body) {
    return p.distance(centres[body]) - radii[body];
  };
  phase.set_initial_water([&](const Point<2> &p) {
    if (distance(p, 1) < 0 || distance(p, 2) < 0)
      return false;
    return p[1] < (distance(p, 0) < 0 ? 0.5 - 2 * h : 0.5);
  });
  const double water_before = phase.diagnostics().water_volume;

  std::vector<riprap::PhaseField<2>::SolidCell> cells;
  for (const auto &cell : scene.triangulation.active_cell_iterators())
    if (cell->is_locally_owned())
      for (unsigned int body = 0; body < 2; ++body)
        {
          const double d = distance(cell->center(), body);
          if (d <= 3 * h)
            cells.push_back({cell, body, d, h, std::clamp(0.5 - d / h, 0.0, 1.0)});
        }
  for (const auto &cell : scene.triangulation.active_cell_iterators())
    if (cell->is_locally_owned())
      {
        const Point<2> centre = cell->center();
        const double   d      = distance(centre, 2);
        if (d <= h)
          cells.push_back({cell, 2, d, h, std::clamp(0.5 - d / h, 0.0, 1.0)});
        else if (std::abs(centre[1] - (0.5 - h / 2)) < h / 4 && centre[0] < 0.28)
          cells.push_back({cell, 2, 2 * h, h, 0.0});
      }
  phase.take_local_phase(cells, centres);
  // As in a scene, the phase step follows; at rest it moves no water.
  scene.prepare_fluxes(Functions::ZeroFunction<2>(2));
  phase.advance(1e-3, 1e-3);

  unsigned int wrong_below = 0, wrong_above = 0, wrong_deep = 0, wrong_line = 0;
  for (const auto &solid : cells)
    {
      if (solid.solid_fraction < 1)
        continue;
      const double a = phase.fraction(solid.cell);
      const double y = solid.cell->center()[1];
      if (solid.body == 0 && y < 0.5 - h)
        wrong_below += std::abs(a - 1) > 1e-12;
      if (solid.body == 0 && y > 0.5 + h)
        wrong_above += a > 1e-12;
      if (solid.body == 1)
        wrong_deep += std::abs(a - 1) > 1e-12;
      if (solid.body == 2)
        wrong_line += std::abs(a - 1) > 1e-12;
    }
  const auto sum = [](const unsigned int n) {
    return Utilities::MPI::sum(n, MPI_COMM_WORLD);
  };
  const auto  &diagnostics = phase.diagnostics();
  const double given       = diagnostics.particle_water;
  const double most_given =
    4 * h * radii[0] + numbers::PI * (radii[1] * radii[1] + radii[2] * radii[2]);
  std::ostringstream line;
  line << "inside A: " << sum(wrong_below) << " cells below the surface not water, "
       << sum(wrong_above) << " above it not air; inside B: " << sum(wrong_deep)
       << " not water; inside C: " << sum(wrong_line) << " not water; water given "
       << given << " (the air below the surface in A, B and C: at most " << most_given
       << "), water " << water_before << " -> " << diagnostics.water_volume
       << ", balance " << diagnostics.volume_balance;
  test.log(line.str());
  test.check("the cells wholly inside A below the surface are water",
             sum(wrong_below) == 0);
  test.check("the cells wholly inside A above the surface are air",
             sum(wrong_above) == 0);
  test.check("the cells wholly inside B are water", sum(wrong_deep) == 0);
  test.check("the cells wholly inside C are water (a singular plane fit left out)",
             sum(wrong_line) == 0);
  // B's and C's interiors, pi R^2 less their boundary cells' share, and A's air layer.
  test.check(
    "the water given lies between B's and C's wholly solid cells and all the air",
    given > numbers::PI * (std::pow(radii[1] - h, 2) + std::pow(radii[2] - h, 2)) &&
      given < most_given);
  test.check("the balance counts it",
             std::abs(diagnostics.water_volume - water_before - given) < 1e-14 &&
               std::abs(diagnostics.volume_balance) < 1e-12);
}
