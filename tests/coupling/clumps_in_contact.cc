// Two clumps in contact while the mesh follows them, on 1 and 2 ranks: a sphere
// (d = 10 mm, 2682 kg/m^3) released 0.5 mm above the floor of a glycerol box (1260
// kg/m^3, 1.5 Pa s; 5 x 5 x 10 diameters) and the irregular rock14 clump of the same
// volume and density released 1 mm above it and 2 mm to its side, 0.2 s:
// - the rock strikes the sphere and rebounds; from about 0.09 s the sphere rests on
//   the floor and the rock slides slowly (below 0.01 m/s) down its side: both touch
//   until the end, and the mesh is refined and coarsened around them while they do
//   (14 times);
// - the floor carries both clumps' weight less their buoyancy: the fluid's force
//   (momentum exchange) plus the contacts' balances the weights to 5 % (1.2 %);
// - no speed beyond the settling speed of either clump alone (0.04 m/s);
// - on 2 ranks both clumps lie on cells of both ranks at the end (the band around
//   them moves the partition with them);
// - one and two ranks give the same trajectories (the expected output, the same file
//   for both, holds them rounded to 5 digits).
#include "../riprap_tests.h"

#include <deal.II/base/mpi.h>

#include <iomanip>
#include <sstream>

namespace {
  std::string scene()
  {
    return R"(
set dimension = 3
subsection simulation
  set end time = 0.2
  set max cfl = 0.5
  set initial time step = 1e-3
end
)" + riprap_tests::glycerol_box() +
           riprap_tests::glass_particles(R"(  subsection template rock
    set shape = rock14
    set diameter = 0.01
    set material = glass
  end
  subsection insertion ball
    set template = ball
    set method = list
    set positions = 0.025, 0.025, 0.0055
  end
  subsection insertion rock
    set template = rock
    set method = list
    set positions = 0.027, 0.025, 0.0162
  end
)") + R"(subsection output
  set directory = results_contact
end
)";
  }

  /// Whether every rank owns a cell whose centre lies within the clump's radius.
  bool on_every_rank(const dealii::DoFHandler<3> &dofs, const dealii::Point<3> &centre)
  {
    unsigned int here = 0;
    for (const auto &cell : dofs.active_cell_iterators())
      if (cell->is_locally_owned() && cell->center().distance(centre) < 0.005)
        here = 1;
    return dealii::Utilities::MPI::min(here,
                                       dofs.get_triangulation().get_communicator()) == 1;
  }
} // namespace

int main(int argc, char **argv)
{
  riprap_tests::Harness     harness(argc, argv);
  riprap_tests::SceneRun<3> run(scene());
  harness.check("the run finishes", run.exit_code == 0);
  const auto        &series = run.scene.time_series();
  const unsigned int last   = series.column("step").size() - 1;
  const double       volume = M_PI / 6 * 1e-6;

  std::ostringstream values;
  values << std::setprecision(5);
  for (const std::string column : {"clump_0_position_z",
                                   "clump_1_position_x",
                                   "clump_1_position_z",
                                   "clump_1_angular_velocity_y",
                                   "contacts"})
    {
      values << column << " at steps 10, 30, " << last << ":";
      for (const unsigned int step : {10u, 30u, last})
        values << ' ' << series.column(column)[step];
      values << '\n';
    }
  harness.log(values.str());
  if (harness.rank == 0)
    harness.output << values.str();

  unsigned int touching_from = last + 1, mesh_changes_in_contact = 0;
  double       fastest = 0;
  for (unsigned int step = 1; step <= last; ++step)
    {
      if (series.column("contacts")[step] < 2)
        touching_from = last + 1;
      else if (touching_from > last)
        touching_from = step;
      if (series.column("contacts")[step] >= 2 &&
          series.column("cells")[step] != series.column("cells")[step - 1])
        ++mesh_changes_in_contact;
      for (const std::string clump : {"clump_0", "clump_1"})
        for (const char axis : {'x', 'y', 'z'})
          fastest =
            std::max(fastest, std::abs(series.column(clump + "_velocity_" + axis)[step]));
    }
  harness.log("both touching from step " + std::to_string(touching_from) + " of " +
              std::to_string(last) + ", mesh changes meanwhile " +
              std::to_string(mesh_changes_in_contact) + ", fastest clump " +
              std::to_string(fastest));
  harness.check("both clumps touch from before the last third to the end",
                3 * touching_from < 2 * last);
  harness.check("the mesh changes at least 3 times while they touch",
                mesh_changes_in_contact >= 3);
  harness.check("no clump faster than 0.04 m/s", fastest < 0.04);

  double carried = 0;
  for (const std::string clump : {"clump_0", "clump_1"})
    carried += series.column(clump + "_exchange_force_z")[last] +
               series.column(clump + "_contact_force_z")[last];
  const double weight = 2 * 2682 * volume * 9.81;
  harness.log("fluid and contact forces / weight at the end: " +
              std::to_string(carried / weight));
  harness.check("fluid and contact forces balance the weights to 5 %",
                std::abs(carried / weight - 1) < 0.05);

  const auto &dofs = run.scene.fluid().velocity_dof_handler();
  bool        both = true;
  for (const std::string clump : {"clump_0", "clump_1"})
    both = on_every_rank(dofs,
                         dealii::Point<3>(series.column(clump + "_position_x")[last],
                                          series.column(clump + "_position_y")[last],
                                          series.column(clump + "_position_z")[last])) &&
           both;
  harness.check("both clumps lie on cells of every rank at the end", both);
  return 0;
}
