// The refinement band of a clump's wake (SolidFraction::wake_band): a sphere of
// diameter 0.25 at (0.5, 0.5, 0.3) in the unit cube of 32^3 cells, moving down at 1 m/s,
// its wake 2 diameters long and 1 cell wider than the sphere:
// - every cell whose centre lies within the sphere's radius of the axis behind it, up
//   to 2 diameters, is in the band;
// - no cell ahead of the sphere beyond the cell that touches it, and none farther from
//   the axis than the radius, one cell and a cell's half-diagonal, is in it;
// - the band holds between the volume of that cylinder and of one a cell wider, in
//   cells;
// - a sphere at rest has no wake;
// - all of it on 1 and on 2 ranks.
#include "../riprap_harness.h"

#include <riprap/coupling/solid_fraction.h>
#include <riprap/dem/mass_properties.h>

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/grid/grid_generator.h>

#include <sstream>

using namespace dealii;

int main(int argc, char **argv)
{
  riprap_tests::Harness                   harness(argc, argv);
  const double                            d = 0.25, R = d / 2, h = 1.0 / 32;
  const Point<3>                          centre(0.5, 0.5, 0.3);
  parallel::distributed::Triangulation<3> triangulation(MPI_COMM_WORLD);
  GridGenerator::subdivided_hyper_cube(triangulation, 32, 0, 1);
  const MappingQ<3> mapping(1);
  const QGauss<3>   quadrature(2);
  const auto        sphere = riprap::dem::shapes::sphere(d);

  const auto band_of = [&](const Eigen::Vector3d &velocity) {
    riprap::dem::ParticleSystem system(
      MPI_COMM_WORLD, {riprap::dem::Material()}, riprap::dem::RollingModel::none, 0.5);
    const unsigned int type = system.add_type(
      {"ball", sphere, 0}, riprap::dem::union_mass_properties(sphere, 2700));
    system.add_clump(type,
                     Eigen::Vector3d(centre[0], centre[1], centre[2]),
                     Eigen::Quaterniond::Identity(),
                     velocity,
                     Eigen::Vector3d::Zero());
    riprap::SolidFraction<3> solids(triangulation, mapping, quadrature, 1.0, 1.0, false);
    solids.update(system);
    Vector<float> band;
    solids.wake_band(2, 1, 0, 0, band);
    return band;
  };

  const auto   band = band_of(Eigen::Vector3d(0, 0, -1));
  unsigned int in = 0, missing = 0, stray = 0;
  const double length = 2 * d;
  for (const auto &cell : triangulation.active_cell_iterators())
    if (cell->is_locally_owned())
      {
        const Point<3> x        = cell->center();
        const double   behind   = x[2] - centre[2];
        const double   off_axis = std::hypot(x[0] - centre[0], x[1] - centre[1]);
        const bool     marked   = band[cell->active_cell_index()] > 0;
        in += marked;
        if (!marked && behind >= 0 && behind <= length && off_axis <= R)
          ++missing;
        const double half_diagonal = std::sqrt(3.0) * h / 2;
        if (marked &&
            (behind < -(R + h + half_diagonal) || off_axis > R + h + half_diagonal))
          ++stray;
      }
  const auto sum = [](const unsigned int n) {
    return Utilities::MPI::sum(n, MPI_COMM_WORLD);
  };
  in                       = sum(in);
  const auto capsule_cells = [&](const double radius) {
    return (M_PI * radius * radius * length + 4.0 / 3.0 * M_PI * std::pow(radius, 3)) /
           (h * h * h);
  };
  std::ostringstream line;
  line << in << " cells in the wake band (cylinders of " << capsule_cells(R + h)
       << " and " << capsule_cells(R + 2 * h) << " cells), " << sum(missing)
       << " missing, " << sum(stray) << " beyond it";
  harness.log(line.str());
  harness.check("the cells behind the sphere are in the band", sum(missing) == 0);
  harness.check("no cell ahead of it or off the cylinder", sum(stray) == 0);
  harness.check("the band holds the cylinder's cells, less than one cell wider",
                in >= capsule_cells(R + h) && in <= capsule_cells(R + 2 * h));

  const auto at_rest = band_of(Eigen::Vector3d::Zero());
  harness.check("a sphere at rest has no wake",
                Utilities::MPI::sum(at_rest.l1_norm(), MPI_COMM_WORLD) == 0);
  return 0;
}
