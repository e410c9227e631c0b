// The free-surface band held below max level: a surface y = 1 (water below) in the
// square [0, 2]^2 of 8 x 8 coarse cells, `free surface max level = 1`, `max level = 3`,
// and a second band, standing in for a clump's, that holds the cells within 0.1 of
// (0.5, 1) at max level. After the adaptations the surface's cells away from that
// point are at level 1, not finer and not coarser, the point's at level 3, and the
// cells far from both at level 0; a further adaptation changes nothing.
#include "../phase_field_alone.h"
#include "../riprap_harness.h"
#include "../riprap_tests.h"

#include <riprap/mesh/adaptive_refinement.h>

#include <sstream>

using namespace dealii;

int main(int argc, char **argv)
{
  riprap_tests::Harness            test(argc, argv);
  riprap_tests::PhaseFieldAlone<2> scene(
    riprap_tests::open_top_box("0, 0 : 2, 2", "8, 8") + R"(
subsection refinement
  set every = 1
  set max level = 3
  set free surface max level = 1
  set free surface band cells = 1
  set particle band cells = 1
  set indicators = free surface, particle surface
end
subsection phases
  set surface tension = 0
end
)");
  auto &phase = *scene.phase;
  auto &tria  = scene.triangulation;
  phase.set_initial_water([](const Point<2> &p) {
    return p[1] < 1;
  });

  riprap::AdaptiveRefinement<2> refinement;
  refinement.parse_parameters(scene.file);
  refinement.add_band("free surface",
                      refinement.free_surface_band(),
                      [&](const unsigned int     cells,
                          const unsigned int     level,
                          const double           lookahead,
                          dealii::Vector<float> &band) {
                        phase.free_surface_band(cells, level, lookahead, band);
                      });
  const Point<2> point(0.5, 1);
  refinement.add_band("particle surface",
                      refinement.particle_band(),
                      [&](unsigned int, unsigned int, double, Vector<float> &band) {
                        for (const auto &cell : tria.active_cell_iterators())
                          if (cell->is_locally_owned() &&
                              cell->center().distance(point) < 0.1 + cell->diameter() / 2)
                            band[cell->active_cell_index()] = 1;
                      });

  const auto adapt = [&]() {
    refinement.mark_cells(tria);
    tria.prepare_coarsening_and_refinement();
    phase.prepare_for_mesh_change();
    tria.execute_coarsening_and_refinement();
    phase.finish_mesh_change();
  };
  for (unsigned int i = 0; i < refinement.initial_adaptations() + 1; ++i)
    adapt();

  // Cells of the surface (their centre within a cell of y = 1) far from the point,
  // near the point, and far from both.
  unsigned int surface_wrong = 0, surface_cells = 0, point_wrong = 0, far_wrong = 0;
  for (const auto &cell : tria.active_cell_iterators())
    if (cell->is_locally_owned())
      {
        const double height   = std::abs(cell->center()[1] - 1);
        const double distance = cell->center().distance(point);
        if (height < cell->extent_in_direction(1) && distance > 0.8)
          {
            ++surface_cells;
            surface_wrong += cell->level() != 1;
          }
        if (distance < 0.1)
          point_wrong += cell->level() != 3;
        if (height > 0.6 && distance > 0.8)
          far_wrong += cell->level() != 0;
      }
  const auto sum = [](const unsigned int n) {
    return Utilities::MPI::sum(n, MPI_COMM_WORLD);
  };
  std::ostringstream line;
  line << sum(surface_cells) << " surface cells away from the point, "
       << sum(surface_wrong) << " of them not at level 1; " << sum(point_wrong)
       << " cells near the point not at level 3; " << sum(far_wrong)
       << " far cells not at level 0";
  test.log(line.str());
  test.check("the surface away from the point is at level 1", sum(surface_wrong) == 0);
  test.check("the cells near the point are at level 3", sum(point_wrong) == 0);
  test.check("the cells far from both are at level 0", sum(far_wrong) == 0);

  const auto cells = tria.n_global_active_cells();
  adapt();
  test.check("another adaptation leaves the mesh as it is",
             tria.n_global_active_cells() == cells);
}
