// Helpers shared by riprap's whole-scene tests.
#pragma once

#include "riprap_harness.h"

#include <riprap/scene/scene.h>

#include <deal.II/base/mpi.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <iostream>
#include <memory>
#include <string>

namespace riprap_tests {
  /// The mesh and fluid subsections of the 2D flow past a cylinder at Re = 100
  /// (Schaefer-Turek 2D-2 geometry and inflow, solvers to 1e-12) that several tests run
  /// for a short time.
  inline std::string cylinder_channel_flow()
  {
    return R"(
subsection mesh
  set type = channel with cylinder
  subsection boundary 0
    set condition = inlet
    set velocity = 4 * 1.5 * y * (0.41 - y) / 0.41^2; 0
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
subsection fluid
  set density = 1
  set viscosity = 1e-3
  set linear tolerance = 1e-12
end
)";
  }

  /// The boundary subsections of a 2D box periodic in x (ids 0, 1) and y (ids 2, 3).
  inline std::string periodic_square_boundaries()
  {
    return R"(
  subsection boundary 0
    set condition = periodic
    set periodic partner = 1
  end
  subsection boundary 1
    set condition = periodic
    set periodic partner = 0
  end
  subsection boundary 2
    set condition = periodic
    set periodic partner = 3
    set periodic direction = y
  end
  subsection boundary 3
    set condition = periodic
    set periodic partner = 2
    set periodic direction = y
  end
)";
  }

  /// The mesh subsection of a 2D box @p box ("x0, y0 : x1, y1") on @p repetitions
  /// ("nx, ny") coarse cells, walls at the sides and the bottom, the top open.
  inline std::string open_top_box(const std::string &box, const std::string &repetitions)
  {
    return R"(
subsection mesh
  set box = )" +
           box + R"(
  set repetitions = )" +
           repetitions + R"(
  subsection boundary 0
    set condition = wall
  end
  subsection boundary 1
    set condition = wall
  end
  subsection boundary 2
    set condition = wall
  end
  subsection boundary 3
    set condition = open
  end
end
)";
  }

  /// The 2D dam-break tank of the two-phase tests on @p repetitions ("nx, ny") coarse
  /// cells: 0.2 x 0.125 m, walls and an open top, gravity, the water column a x 2a
  /// (a = 5 cm) against the left wall.
  inline std::string dam_break_tank(const std::string &repetitions)
  {
    return open_top_box("0, 0 : 0.2, 0.125", repetitions) + R"(
subsection fluid
  set gravity = 0, -9.81
  set linear tolerance = 1e-12
end
subsection phases
  set initial water = box 0, 0 : 0.05, 0.1
end
)";
  }

  /// The closed glycerol box of the coupling tests (Shen et al. 2022, Table 1, case 1
  /// fluid: 1260 kg/m^3, 1.5 Pa s): 5 x 5 x 10 cm on 4 x 4 x 8 coarse cells with walls
  /// all round, refined 3 levels around the clumps (6.4 cells per 10 mm diameter).
  inline std::string glycerol_box()
  {
    std::string text = R"(
subsection mesh
  set box = 0, 0, 0 : 0.05, 0.05, 0.1
  set repetitions = 4, 4, 8
)";
    for (unsigned int id = 0; id < 6; ++id)
      text += "  subsection boundary " + std::to_string(id) +
              "\n    set condition = wall\n  end\n";
    return text + R"(end
subsection refinement
  set every = 2
  set max level = 3
  set indicators = particle surface
  set particle band cells = 2
end
subsection fluid
  set density = 1260
  set viscosity = 1.5
  set gravity = 0, 0, -9.81
  set linear tolerance = 1e-12
end
)";
  }

  /// The `particles` subsection of the glycerol box's scenes: the material glass
  /// (2682 kg/m^3), the template ball (a sphere of 10 mm) and @p more (further
  /// templates and the insertions).
  inline std::string glass_particles(const std::string &more)
  {
    return R"(
subsection particles
  subsection material glass
    set density = 2682
  end
  subsection template ball
    set shape = sphere
    set diameter = 0.01
    set material = glass
  end
)" + more + "end\n";
  }

  /// Whether two CSV time series have the same rows, each number to @p tolerance
  /// relative (absolute below 1); the wall time and the iteration counts, which
  /// depend on the machine and the partition, are left out. Differences are logged.
  inline bool same_csv_rows(Harness           &harness,
                            const std::string &first_file,
                            const std::string &second_file,
                            const double       tolerance)
  {
    const auto read = [](const std::string &file_name) {
      std::ifstream                         in(file_name);
      std::vector<std::vector<std::string>> rows;
      std::string                           line;
      while (std::getline(in, line))
        rows.push_back(riprap::split_list(line, ','));
      return rows;
    };
    const auto first = read(first_file), second = read(second_file);
    harness.log("CSV rows: " + std::to_string(first.size()) + " and " +
                std::to_string(second.size()));
    bool        agree  = first.size() == second.size() && first.size() > 1;
    const auto &header = first.front();
    for (unsigned int r = 1; agree && r < first.size(); ++r)
      for (unsigned int c = 0; c < header.size(); ++c)
        if (header[c] != "wall_per_step" &&
            header[c].find("iterations") == std::string::npos)
          {
            const double x = std::stod(first[r][c]), y = std::stod(second[r][c]);
            if (std::abs(x - y) > tolerance * std::max(1.0, std::abs(x)))
              {
                harness.log("row " + std::to_string(r) + " column " + header[c] + ": " +
                            first[r][c] + " vs " + second[r][c]);
                agree = false;
              }
          }
    return agree;
  }

  template <int dim>
  struct SceneRun
  {
    explicit SceneRun(const std::string &text, const std::string &name = "scene")
        : file(riprap::read_scene_text(name, text))
        , scene(file, MPI_COMM_WORLD)
    {
      exit_code = scene.run();
    }

    riprap::ParameterFile file;
    riprap::Scene<dim>    scene;
    int                   exit_code;
  };

  /// A scene run without a stop (into results_full) and the same scene interrupted
  /// after 12 steps, as by SIGTERM, and resumed (into results_restart). @p scene gives
  /// the text for an output directory and extra lines of `subsection simulation`.
  /// Checks the exit codes and that both runs take the same number of steps.
  template <int dim>
  struct RestartPair
  {
    RestartPair(
      Harness                                                                    &harness,
      const std::function<std::string(const std::string &, const std::string &)> &scene)
        : full(std::make_unique<SceneRun<dim>>(scene("results_full", "")))
    {
      {
        SceneRun<dim> interrupted(
          scene("results_restart", "  set interrupt after steps = 12"));
        harness.check("the interrupted run stops with exit code 3",
                      interrupted.exit_code == 3);
      }
      resumed =
        std::make_unique<SceneRun<dim>>(scene("results_restart", "  set resume = true"));
      harness.check("the resumed run finishes", resumed->exit_code == 0);
      harness.check("both runs end after the same number of steps",
                    full->scene.time().step_number() ==
                      resumed->scene.time().step_number());
    }

    /// Whether the CSV rows of both runs agree to @p tolerance (same_csv_rows()).
    bool same_rows(Harness &harness, const double tolerance) const
    {
      return same_csv_rows(harness,
                           "results_full/time_series.csv",
                           "results_restart/time_series.csv",
                           tolerance);
    }

    std::unique_ptr<SceneRun<dim>> full, resumed;
  };
} // namespace riprap_tests
