// The solid fraction of clumps at the quadrature points (coupling/solid_fraction.h):
// - a sphere's smoothed volume exceeds the sphere's by (1 - 6/pi^2) (h/d)^2, the second
//   moment of the smoothed delta, at 4, 8 and 16 cells per diameter (order 2);
// - two overlapping sub-spheres count their lens once (the union's volume, not the
//   sum of the spheres');
// - the volume correction brings both to the clump's volume to 1e-9;
// - only cells near the clump are visited;
// - all of it on 1 and on 2 ranks.
#include "../riprap_harness.h"

#include <riprap/coupling/solid_fraction.h>
#include <riprap/dem/mass_properties.h>

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/grid/grid_generator.h>

#include <iomanip>
#include <sstream>

using namespace dealii;

namespace {
  riprap::dem::ParticleSystem one_clump(
    const std::vector<riprap::dem::SubSphere> &spheres, const Eigen::Vector3d &at)
  {
    riprap::dem::ParticleSystem system(
      MPI_COMM_WORLD, {riprap::dem::Material()}, riprap::dem::RollingModel::none, 0.5);
    const unsigned int type = system.add_type(
      {"clump", spheres, 0}, riprap::dem::union_mass_properties(spheres, 2700));
    system.add_clump(type,
                     at,
                     Eigen::Quaterniond::Identity(),
                     Eigen::Vector3d::Zero(),
                     Eigen::Vector3d::Zero());
    return system;
  }

  struct Measured
  {
    double       raw_error, corrected_error;
    unsigned int near_cells, cells;
  };

  /// The relative volume errors of a clump on a uniform mesh of @p cells_per_edge in
  /// the unit cube, without and with the correction.
  Measured measure(const std::vector<riprap::dem::SubSphere> &spheres,
                   const unsigned int                         cells_per_edge)
  {
    parallel::distributed::Triangulation<3> triangulation(MPI_COMM_WORLD);
    GridGenerator::subdivided_hyper_cube(triangulation, cells_per_edge, 0, 1);
    const MappingQ<3> mapping(1);
    const QGauss<3>   quadrature(3);
    // Off the mesh's symmetry, so that no cell face halves the clump.
    const auto system = one_clump(spheres, Eigen::Vector3d(0.503, 0.491, 0.517));
    Measured   measured{};
    for (const bool correct : {false, true})
      {
        riprap::SolidFraction<3> solids(
          triangulation, mapping, quadrature, 1.0, 1.0, correct);
        solids.update(system);
        const double error =
          std::abs(solids.integrated_volumes()[0] / solids.clump_volumes()[0] - 1);
        (correct ? measured.corrected_error : measured.raw_error) = error;
        measured.near_cells =
          Utilities::MPI::sum<unsigned int>(solids.cells().size(), MPI_COMM_WORLD);
      }
    measured.cells = triangulation.n_global_active_cells();
    return measured;
  }
} // namespace

int main(int argc, char **argv)
{
  riprap_tests::Harness harness(argc, argv);
  const double          d = 0.25;

  std::vector<double> sphere_errors;
  bool                corrected = true, few_cells = true;
  for (const unsigned int cells_per_diameter : {4u, 8u, 16u})
    {
      const double       h        = d / cells_per_diameter;
      const auto         measured = measure(riprap::dem::shapes::sphere(d),
                                    static_cast<unsigned int>(std::lround(1 / h)));
      const double       expected = (1 - 6 / (M_PI * M_PI)) * (h / d) * (h / d);
      std::ostringstream line;
      line << std::setprecision(4) << "sphere, " << cells_per_diameter
           << " cells per diameter: volume error " << measured.raw_error << " (smoothing "
           << expected << "), corrected " << measured.corrected_error << ", "
           << measured.near_cells << " of " << measured.cells << " cells visited";
      harness.log(line.str());
      sphere_errors.push_back(measured.raw_error);
      corrected = corrected && measured.corrected_error < 1e-9;
      // The cells within R + h of the centre, with the cells the sphere's bounding
      // box clips: at most the volume of a ball of radius R + 2 h in cells, doubled.
      const double reach = d / 2 + 2 * h;
      few_cells = few_cells && measured.near_cells < 2 * 4.19 * std::pow(reach / h, 3);
      harness.check("sphere, " + std::to_string(cells_per_diameter) +
                      " cells per diameter: the smoothing's volume to 10 %",
                    std::abs(measured.raw_error / expected - 1) < 0.1);
    }
  const double order = riprap_tests::order(sphere_errors[1], sphere_errors[2]);
  harness.log("order of the volume error " + std::to_string(order));
  harness.check("sphere volume error of order 2 (1.8 to 2.2)",
                order > 1.8 && order < 2.2);

  // Two spheres of radius R whose centres lie R apart: the lens they share is 18.5 %
  // of the union.
  const double                              R = d / 2;
  const std::vector<riprap::dem::SubSphere> pair{{Eigen::Vector3d(-R / 2, 0, 0), R},
                                                 {Eigen::Vector3d(R / 2, 0, 0), R}};
  const double                              union_volume =
    2 * 4.0 / 3.0 * M_PI * R * R * R - M_PI * (4 * R + R) * R * R / 12;
  const double type_volume = riprap::dem::union_mass_properties(pair, 2700).volume;
  harness.log("pair: union " + std::to_string(union_volume) + ", the DEM's " +
              std::to_string(type_volume));
  const auto pair_measured = measure(pair, 64);
  harness.log("pair, 16 cells per sphere diameter: volume error " +
              std::to_string(pair_measured.raw_error) + ", corrected " +
              std::to_string(pair_measured.corrected_error));
  harness.check("pair: the lens counted once (volume within 0.5 %)",
                pair_measured.raw_error < 5e-3);
  corrected = corrected && pair_measured.corrected_error < 1e-9;
  harness.check("corrected volumes within 1e-9", corrected);
  harness.check("only cells near the clump visited", few_cells);
  return 0;
}
