// Interface advection in a prescribed velocity, the two classic tests of a VoF
// transport: Zalesak's slotted disk after one rotation and the Rider-Kothe reversed
// single vortex (T = 8), each on three meshes. Asserted: the water volume to 1e-8
// relative (the transport conserves it to round-off; for the disk, whose box is open,
// counting what left through the boundary), alpha within [-1e-6, 1 + 1e-6],
// and an observed order >= 1 of the L1 shape error against the initial shape, to which
// both flows return. The velocity is a Q2 interpolant, as the flow solver's would be,
// so the per-cell divergence correction is part of what is tested.
#include "../phase_field_alone.h"
#include "../riprap_harness.h"

#include <iomanip>
#include <map>
#include <sstream>

using namespace dealii;

namespace {
  struct Outcome
  {
    double       volume_error = 0, lowest = 0, highest = 0, shape_error = 0;
    unsigned int steps = 0;
  };

  // Rigid rotation about (0.5, 0.5), one turn per unit time.
  class Rotation : public Function<2>
  {
  public:
    Rotation()
        : Function<2>(2)
    {}
    double value(const Point<2> &p, const unsigned int c) const override
    {
      const double w = 2 * numbers::PI;
      return c == 0 ? -w * (p[1] - 0.5) : w * (p[0] - 0.5);
    }
  };

  // Stream function sin^2(pi x) sin^2(pi y) cos(pi t / 8) / pi.
  class ReversedVortex : public Function<2>
  {
  public:
    ReversedVortex()
        : Function<2>(2)
    {}
    double value(const Point<2> &p, const unsigned int c) const override
    {
      const double x = numbers::PI * p[0], y = numbers::PI * p[1];
      const double s = std::cos(numbers::PI * this->get_time() / 8);
      return c == 0 ? -std::sin(x) * std::sin(x) * std::sin(2 * y) * s
                    : std::sin(2 * x) * std::sin(y) * std::sin(y) * s;
    }
  };

  bool slotted_disk(const Point<2> &p)
  {
    const bool disk = p.distance(Point<2>(0.5, 0.75)) <= 0.15;
    const bool slot = std::abs(p[0] - 0.5) <= 0.025 && p[1] <= 0.85;
    return disk && !slot;
  }

  bool vortex_disk(const Point<2> &p)
  {
    return p.distance(Point<2>(0.5, 0.75)) <= 0.15;
  }

  Outcome advect(const unsigned int                           cells,
                 Function<2>                                 &velocity_function,
                 const double                                 end_time,
                 const std::function<bool(const Point<2> &)> &shape,
                 const std::string                           &condition)
  {
    riprap_tests::PhaseFieldAlone<2> scene(R"(
subsection mesh
  set box = 0, 0 : 1, 1
  set repetitions = )" + std::to_string(cells) +
                                           ", " + std::to_string(cells) + R"(
  subsection boundary 0
    set condition = )" + condition + R"(
  end
  subsection boundary 1
    set condition = )" + condition + R"(
  end
  subsection boundary 2
    set condition = )" + condition + R"(
  end
  subsection boundary 3
    set condition = )" + condition + R"(
  end
end
subsection phases
  set max courant = 0.5
  set surface tension = 0
end
)");
    auto                            &phase = *scene.phase;
    phase.set_initial_water(shape);
    const double             initial_volume = phase.diagnostics().water_volume;
    std::map<CellId, double> initial;
    for (const auto &cell : scene.triangulation.active_cell_iterators())
      if (cell->is_locally_owned())
        initial[cell->id()] = phase.fraction(cell);

    Outcome outcome;
    double  time   = 0;
    outcome.lowest = 1, outcome.highest = 0;
    while (time < end_time - 1e-12)
      {
        velocity_function.set_time(time);
        scene.prepare_fluxes(velocity_function);
        const double dt = std::min(phase.max_step(), end_time - time);
        time += dt;
        phase.advance(dt, time);
        outcome.lowest  = std::min(outcome.lowest, phase.diagnostics().min_fraction);
        outcome.highest = std::max(outcome.highest, phase.diagnostics().max_fraction);
        ++outcome.steps;
      }
    // What the open boundary let out (the diffused fringe of the disk) is accounted.
    outcome.volume_error = std::abs(phase.diagnostics().water_volume -
                                    phase.diagnostics().water_inflow - initial_volume) /
                           initial_volume;
    double shape_error = 0;
    for (const auto &cell : scene.triangulation.active_cell_iterators())
      if (cell->is_locally_owned())
        shape_error +=
          std::abs(phase.fraction(cell) - initial[cell->id()]) * cell->measure();
    outcome.shape_error = Utilities::MPI::sum(shape_error, MPI_COMM_WORLD);
    return outcome;
  }

  void run_case(riprap_tests::Harness                       &harness,
                const std::string                           &name,
                Function<2>                                 &velocity,
                const double                                 end_time,
                const std::function<bool(const Point<2> &)> &shape,
                const std::string                           &condition,
                const std::vector<unsigned int>             &meshes)
  {
    std::vector<double> errors;
    double              volume_error = 0, lowest = 1, highest = 0;
    for (const unsigned int cells : meshes)
      {
        const Outcome      outcome = advect(cells, velocity, end_time, shape, condition);
        std::ostringstream line;
        line << std::setprecision(4) << name << " " << cells << "^2: " << outcome.steps
             << " steps, L1 shape error " << outcome.shape_error << ", volume error "
             << outcome.volume_error << ", alpha in [" << outcome.lowest << ", "
             << outcome.highest << "]";
        if (!errors.empty())
          line << ", order " << riprap_tests::order(errors.back(), outcome.shape_error);
        harness.log(line.str());
        errors.push_back(outcome.shape_error);
        volume_error = std::max(volume_error, outcome.volume_error);
        lowest       = std::min(lowest, outcome.lowest);
        highest      = std::max(highest, outcome.highest);
      }
    harness.check(name + ": water volume conserved to 1e-8", volume_error < 1e-8);
    harness.check(name + ": alpha within [-1e-6, 1 + 1e-6]",
                  lowest >= -1e-6 && highest <= 1 + 1e-6);
    for (unsigned int i = 1; i < errors.size(); ++i)
      harness.check(name + ": L1 shape error falls with order >= 1 (mesh " +
                      std::to_string(i) + ")",
                    riprap_tests::order(errors[i - 1], errors[i]) >= 1);
  }
} // namespace

int main(int argc, char **argv)
{
  riprap_tests::Harness harness(argc, argv);
  Rotation              rotation;
  run_case(
    harness, "Zalesak slotted disk", rotation, 1.0, slotted_disk, "open", {50, 100, 200});
  ReversedVortex vortex;
  run_case(
    harness, "Rider-Kothe vortex", vortex, 8.0, vortex_disk, "wall", {32, 64, 128});
  return 0;
}
