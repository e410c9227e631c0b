// The free-surface band looking ahead: a vertical surface x = 0.3 (water on the left)
// in a uniform flow u = (1, 0) on a 40 x 40 mesh of the unit square moves to x = 0.5
// over T = 0.2. The band of half-width 2 cells without looking ahead covers the cells
// within 2 cells of x = 0.3 only; looking ahead over T, every cell from 2 cells behind
// x = 0.3 to 2 cells ahead of x = 0.5, and none beyond a cell more on either side.
#include "../phase_field_alone.h"
#include "../riprap_harness.h"

#include <sstream>

using namespace dealii;

int main(int argc, char **argv)
{
  riprap_tests::Harness            test(argc, argv);
  riprap_tests::PhaseFieldAlone<2> scene(R"(
subsection mesh
  set box = 0, 0 : 1, 1
  set repetitions = 40, 40
  subsection boundary 0
    set condition = open
  end
  subsection boundary 1
    set condition = open
  end
  subsection boundary 2
    set condition = wall
  end
  subsection boundary 3
    set condition = wall
  end
end
subsection phases
  set surface tension = 0
end
)");
  auto                            &phase = *scene.phase;
  phase.set_initial_water([](const Point<2> &p) {
    return p[0] < 0.3;
  });
  scene.prepare_fluxes(Functions::ConstantFunction<2>(std::vector<double>{1, 0}));

  const double h = 1.0 / 40;
  // Whether the band of @p lookahead holds every cell with its centre in [from, to]
  // and none outside [from - h, to + h].
  const auto band_covers =
    [&](const double lookahead, const double from, const double to) {
      Vector<float> band(scene.triangulation.n_active_cells());
      phase.free_surface_band(2, 0, lookahead, band);
      unsigned int missing = 0, extra = 0;
      for (const auto &cell : scene.triangulation.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            const double x       = cell->center()[0];
            const bool   in_band = band[cell->active_cell_index()] > 0;
            missing += !in_band && x >= from && x <= to;
            extra += in_band && (x < from - h || x > to + h);
          }
      missing = Utilities::MPI::sum(missing, MPI_COMM_WORLD);
      extra   = Utilities::MPI::sum(extra, MPI_COMM_WORLD);
      std::ostringstream line;
      line << "lookahead " << lookahead << ": " << missing << " cells missing in ["
           << from << ", " << to << "], " << extra << " in the band outside it";
      test.log(line.str());
      return missing == 0 && extra == 0;
    };
  test.check("without looking ahead the band is the 2 cells either side of x = 0.3",
             band_covers(0, 0.3 - 2 * h, 0.3 + 2 * h));
  test.check("looking ahead 0.2 it reaches 2 cells past x = 0.5, where the surface goes",
             band_covers(0.2, 0.3 - 2 * h, 0.5 + 2 * h));
}
