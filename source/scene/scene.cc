#include <riprap/core/function_input.h>
#include <riprap/core/stop_request.h>
#include <riprap/io/checkpoint_store.h>
#include <riprap/mesh/create_mesh.h>
#include <riprap/scene/dem_scene.h>
#include <riprap/scene/scene.h>
#include <riprap/two_phase/mixture.h>

#include <deal.II/base/utilities.h>
#include <deal.II/numerics/data_out.h>

#include <cmath>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <numeric>
#include <sstream>

namespace riprap {
  using namespace dealii;

  namespace {
    const std::string scene_key_dimension = "dimension";

    void declare_own_parameters(ParameterHandler &prm)
    {
      using namespace Patterns;
      prm.declare_entry(
        scene_key_dimension, "2", Integer(2, 3), "Space dimension of the scene, 2 or 3.");
      {
        ScopedSubsection section(prm, "simulation");
        prm.declare_entry("resume",
                          "false",
                          Bool(),
                          "Continue from the latest checkpoint in the output directory.");
        prm.declare_entry(
          "checkpoint every",
          "0",
          Integer(0),
          "Write a checkpoint every this many steps (0: only when stopped "
          "by SIGINT or SIGTERM).");
        prm.declare_entry("interrupt after steps",
                          "0",
                          Integer(0),
                          "Stop as a signal would after this many steps of this run, "
                          "writing a checkpoint (0: never); for testing restarts.");
        prm.declare_entry(
          "steady tolerance",
          "0",
          Double(0),
          "Stop before the end time once |u^(n+1) - u^n| / (dt |u|) falls "
          "below this [1/s] (0: never).");
      }
      {
        ScopedSubsection section(prm, "output");
        prm.declare_entry("directory",
                          "results",
                          Anything(),
                          "Folder for fields, the CSV time series and checkpoints.");
        prm.declare_entry(
          "every",
          "0",
          Double(0),
          "Write fields every this much simulated time, and at the end [s]; "
          "0 writes none.");
        prm.declare_entry(
          "format",
          "vtu",
          Selection("vtu|hdf5"),
          "Field files: VTU pieces with PVTU records listed in solution.pvd, "
          "or one HDF5 file per time listed in solution.xdmf.");
      }
      {
        ScopedSubsection section(prm, "quantities of interest");
        prm.declare_entry("force boundaries",
                          "",
                          List(Integer(0)),
                          "Boundary ids whose fluid force goes into the CSV "
                          "(columns force_<id>_x, ...).");
        prm.declare_entry(
          "force scale",
          "1",
          Double(),
          "Factor applied to those forces, e.g. 2 / (rho U^2 D) to report "
          "drag and lift coefficients.");
        prm.declare_entry(
          "pressure differences",
          "",
          Anything(),
          "Pairs of points 'x, y[, z] : x, y[, z]' separated by ';'; the "
          "pressure difference of each pair goes into the CSV (dp_0, ...).");
        prm.declare_entry(
          "exact velocity",
          "",
          Anything(),
          "A known solution, expressions of x, y, z, t per component; when "
          "given, the CSV has its L2 error (velocity_error).");
        prm.declare_entry(
          "exact pressure",
          "",
          Anything(),
          "A known pressure p_rgh, an expression; when given, the CSV has "
          "its L2 error (pressure_error; means removed without an open "
          "boundary).");
      }
    }
  } // namespace

  void declare_scene_parameters(ParameterHandler            &prm,
                                const std::set<std::string> &opened)
  {
    declare_own_parameters(prm);
    TimeControl::declare_parameters(prm);
    MeshParameters::declare_parameters(prm, opened);
    AdaptiveRefinement<2>::declare_parameters(prm);
    FluidParameters::declare_parameters(prm);
    PhaseParameters::declare_parameters(prm);
    QuantitiesOfInterest::declare_parameters(prm, opened);
    dem::ParticleParameters::declare_parameters(prm, opened);
    CouplingParameters::declare_parameters(prm);
    DemScene::declare_parameters(prm);
  }

  ParameterFile read_scene_file(const std::string              &file_name,
                                const std::vector<std::string> &overrides)
  {
    return ParameterFile(file_name, declare_scene_parameters, overrides);
  }

  ParameterFile read_scene_text(const std::string &name, const std::string &text)
  {
    return ParameterFile(name, text, declare_scene_parameters);
  }

  unsigned int scene_dimension(const ParameterFile &file)
  {
    return file.handler().get_integer(scene_key_dimension);
  }

  template <int dim>
  Scene<dim>::Scene(const ParameterFile &file, const MPI_Comm communicator)
      : file(file)
      , communicator(communicator)
      , pcout(std::cout, Utilities::MPI::this_mpi_process(communicator) == 0)
      , summary(file)
      , triangulation(communicator,
                      // Not eliminate_refined_*_islands: the band around a clump
                      // smaller than a coarse cell is such an island.
                      typename Triangulation<dim>::MeshSmoothing(
                        Triangulation<dim>::smoothing_on_refinement |
                        Triangulation<dim>::do_not_produce_unrefined_islands))
  {
    parse_parameters(file);
    create_mesh(triangulation, mesh, file, control.resume);
    const unsigned int degree = mesh.mapping_degree > 0 ? mesh.mapping_degree
                                : has_curved_geometry(triangulation)
                                  ? fluid_parameters.velocity_degree
                                  : 1;
    mapping                   = std::make_unique<MappingQ<dim>>(degree);
    refinement.check_indicators(file);
  }

  template <int dim>
  void Scene<dim>::parse_parameters(const ParameterFile &file)
  {
    auto &prm = file.handler();
    time_control.parse_parameters(file);
    mesh.parse_parameters(file, dim);
    refinement.parse_parameters(file);

    if (file.subsections().count("fluid") == 0)
      file.fail("fluid",
                "the scene has no 'subsection fluid' and no other module: nothing to "
                "simulate");
    fluid_parameters.parse_parameters(file, dim);
    two_phase = file.subsections().count("phases") > 0;
    if (two_phase)
      {
        phase_parameters.parse_parameters(file, dim);
        for (const char *key : {"fluid/density", "fluid/viscosity"})
          if (file.is_set(key))
            file.fail(key,
                      "a two-phase scene takes density and viscosity from 'water' and "
                      "'air' in subsection phases");
        if (mesh.has_boundary_type(BoundaryType::periodic))
          file.fail("phases", "two-phase scenes do not support periodic boundaries yet");
      }
    if (file.subsections().count("particles") > 0)
      parse_particles(file);
    refinement.add_indicator("kelly velocity", [this](Vector<float> &indicator) {
      flow->estimate_velocity_error(indicator);
    });
    if (two_phase)
      refinement.add_band("free surface",
                          refinement.free_surface_band(),
                          [this](const unsigned int cells,
                                 const unsigned int level,
                                 const double       lookahead,
                                 Vector<float>     &band) {
                            phase->free_surface_band(cells, level, lookahead, band);
                          });
    if (particles)
      {
        refinement.add_band("particle surface",
                            refinement.particle_band(),
                            [this](const unsigned int cells,
                                   const unsigned int level,
                                   const double       lookahead,
                                   Vector<float>     &band) {
                              coupling->surface_band(cells, level, lookahead, band);
                            });
        refinement.add_band(
          "particle wake",
          refinement.particle_wake(),
          [this](const unsigned int cells,
                 const unsigned int level,
                 const double       lookahead,
                 Vector<float>     &band) {
            coupling->wake_band(
              refinement.particle_wake_length(), cells, level, lookahead, band);
          });
      }

    control.parse_parameters(file);
    {
      ScopedSubsection section(prm, "simulation");
      steady_tolerance = prm.get_double("steady tolerance");
    }
    {
      ScopedSubsection section(prm, "output");
      output_format = prm.get("format") == "vtu" ? FieldOutput<dim>::Format::vtu
                                                 : FieldOutput<dim>::Format::hdf5;
    }
    {
      ScopedSubsection section(prm, "quantities of interest");
      force_boundaries.clear();
      for (const auto &id : split_list(prm.get("force boundaries"), ','))
        {
          force_boundaries.push_back(std::stoul(id));
          if (mesh.boundaries.count(force_boundaries.back()) == 0)
            file.fail("quantities of interest/force boundaries",
                      "there is no boundary " + id);
        }
      force_scale = prm.get_double("force scale");
      if (const unsigned int bins = prm.get_integer("pile profile bins"); bins > 0)
        {
          if (!particles || !two_phase)
            file.fail("quantities of interest/pile profile bins",
                      "a scene with a fluid measures a pile's pores only with particles "
                      "and two phases");
          pile_envelope = std::make_unique<PileEnvelope>(
            *particles, mesh.box_lower[0], mesh.box_upper[0], bins, mesh.box_lower[2]);
        }

      const std::string pairs_key = "quantities of interest/pressure differences";
      for (const auto &pair : split_list(prm.get("pressure differences"), ';'))
        {
          const auto          points = split_list(pair, ':');
          std::vector<double> a, b;
          try
            {
              if (points.size() != 2)
                throw std::invalid_argument("a pair needs two points separated by ':'");
              a = parse_numbers(points[0]);
              b = parse_numbers(points[1]);
            }
          catch (const std::invalid_argument &error)
            {
              file.fail(pairs_key, error.what());
            }
          if (a.size() != dim || b.size() != dim)
            file.fail(pairs_key, "points need " + std::to_string(dim) + " coordinates");
          Point<dim> first, second;
          for (unsigned int d = 0; d < dim; ++d)
            {
              first[d]  = a[d];
              second[d] = b[d];
            }
          pressure_pairs.emplace_back(first, second);
        }

      const std::string velocity_text = prm.get("exact velocity");
      const std::string pressure_text = prm.get("exact pressure");
      if (velocity_text.empty() != pressure_text.empty())
        file.fail("quantities of interest/exact pressure",
                  "give both the exact velocity and the exact pressure, or neither");
      if (!velocity_text.empty())
        {
          exact_velocity = make_function<dim>(
            file, "quantities of interest/exact velocity", velocity_text, dim);
          exact_pressure = make_function<dim>(
            file, "quantities of interest/exact pressure", pressure_text, 1);
        }
    }

    csv_columns = {"step",
                   "time",
                   "dt",
                   "cfl",
                   "kinetic_energy",
                   "divergence_l2",
                   "cells",
                   "dofs",
                   "momentum_iterations",
                   "pressure_iterations",
                   "projection_iterations",
                   "max_speed",
                   "wall_per_step"};
    for (unsigned int d = 0; d < dim; ++d)
      csv_columns.push_back("mean_velocity_" + std::string(1, 'x' + d));
    if (two_phase)
      for (const char *column : {"water_volume",
                                 "water_inflow",
                                 "volume_balance",
                                 "min_fraction",
                                 "max_fraction",
                                 "phase_courant",
                                 "phase_substeps",
                                 "drag_share",
                                 "surface_front",
                                 "water_front",
                                 "coarse_surface_cells",
                                 "particle_water"})
        csv_columns.emplace_back(column);
    if (pile_envelope)
      for (const char *column : {"pore_water", "pore_air"})
        csv_columns.emplace_back(column);
    for (const auto id : force_boundaries)
      for (unsigned int d = 0; d < dim; ++d)
        csv_columns.push_back("force_" + std::to_string(id) + "_" +
                              std::string(1, 'x' + d));
    for (unsigned int i = 0; i < pressure_pairs.size(); ++i)
      csv_columns.push_back("dp_" + std::to_string(i));
    if (exact_velocity)
      {
        csv_columns.push_back("velocity_error");
        csv_columns.push_back("pressure_error");
      }
    if (particles)
      for (const auto &column : ResolvedCoupling<dim>::csv_columns(std::min<unsigned int>(
             coupling_parameters.time_series_clumps, particles->clumps().size())))
        csv_columns.push_back(column);
    quantities.parse_parameters(file, csv_columns);
  }

  template <int dim>
  void Scene<dim>::parse_particles(const ParameterFile &file)
  {
    if (dim != 3)
      file.fail("dimension",
                "particles in a fluid need a three-dimensional scene (dimension = 3)");
    if (mesh.type != MeshParameters::Type::box)
      file.fail(
        "mesh/type",
        "particles in a fluid need a box domain (its faces are the clumps' walls)");
    particle_parameters.parse_parameters(file);
    coupling_parameters.parse_parameters(file);
    // One gravity moves the fluid and weighs the clumps.
    Eigen::Vector3d gravity = Eigen::Vector3d::Zero();
    for (unsigned int d = 0; d < dim; ++d)
      gravity[d] = fluid_parameters.gravity[d];
    if (file.is_set("particles/gravity") &&
        (particle_parameters.gravity - gravity).norm() > 1e-12 * (1 + gravity.norm()))
      file.fail("particles/gravity",
                "with a fluid the clumps take their gravity from fluid/gravity; set it "
                "there only");
    particle_parameters.gravity = gravity;
    particles                   = std::make_unique<dem::ParticleSystem>(
      dem::build_particle_system(particle_parameters,
                                 walls_of_box(mesh),
                                 domain_of_box(mesh),
                                 file,
                                 time_control.current_time(),
                                 communicator));
    check_clumps_clear_of_periodic_faces(mesh, *particles, file);
    dem_step = dem_time_step(particle_parameters, *particles, file);
  }

  template <int dim>
  void Scene<dim>::setup()
  {
    const bool root = Utilities::MPI::this_mpi_process(communicator) == 0;
    if (root)
      std::filesystem::create_directories(control.output_directory);
    MPI_Barrier(communicator);

    pcout << "riprap: " << dim << "D scene from " << file.file_name() << " on "
          << Utilities::MPI::n_mpi_processes(communicator) << " MPI rank(s)\n"
          << "  modules: fluid (subsection fluid); "
          << (two_phase ? "two-phase on (subsection phases)"
                        : "two-phase off (no subsection phases)")
          << (particles ? "; particles on (subsection particles: " +
                            std::to_string(particles->clumps().size()) + " clumps, " +
                            std::to_string(particles->n_spheres()) +
                            " sub-spheres, resolved coupling)"
                        : std::string("; particles off (no subsection particles)"))
          << "\n";
    if (particles)
      pcout << "  DEM step " << format_number(dem_step) << " s = " << std::setprecision(3)
            << dem_step / particles->rayleigh_time_step() << " of the Rayleigh step\n";

    timer = std::make_unique<TimerOutput>(
      communicator, pcout, TimerOutput::never, TimerOutput::wall_times);
    flow = std::make_unique<NavierStokesProjection<dim>>(
      triangulation, *mapping, fluid_parameters, mesh, *timer);
    std::shared_ptr<Function<dim>> body_force;
    if (!is_zero_function(fluid_parameters.body_force))
      body_force = make_function<dim>(fluid_parameters.body_force, dim);
    Tensor<1, dim> gravity;
    for (unsigned int d = 0; d < dim; ++d)
      gravity[d] = fluid_parameters.gravity[d];
    std::shared_ptr<const FluidCoefficients<dim>> coefficients;
    if (two_phase)
      {
        phase = std::make_unique<PhaseField<dim>>(
          triangulation, *mapping, phase_parameters, mesh, *timer);
        coefficients = std::make_shared<Mixture<dim>>(*phase, gravity, body_force);
      }
    else
      coefficients = std::make_shared<UniformFluid<dim>>(
        fluid_parameters.density, fluid_parameters.viscosity, body_force);
    if (particles)
      {
        coupling = std::make_unique<ResolvedCoupling<dim>>(
          coupling_parameters,
          *particles,
          dem_step,
          triangulation,
          *mapping,
          fluid_parameters.velocity_degree,
          gravity,
          two_phase ? phase_parameters.air_density : fluid_parameters.density,
          two_phase
            ? std::max(phase_parameters.water_density, phase_parameters.air_density)
            : fluid_parameters.density,
          two_phase
            ? std::max(phase_parameters.water_viscosity, phase_parameters.air_viscosity)
            : fluid_parameters.viscosity,
          *timer);
        coefficients = coupling->coefficients(coefficients);
        clump_output = std::make_unique<PointOutput>(control.output_directory, "clumps");
        sphere_output =
          std::make_unique<PointOutput>(control.output_directory, "spheres");
      }
    flow->set_coefficients(coefficients);

    // Uniform cost per cell for now; modules with per-cell work (particles) will add.
    triangulation.signals.weight.connect(
      [](const typename Triangulation<dim>::cell_iterator &,
         const typename Triangulation<dim>::CellStatus) -> unsigned int {
        return 1000;
      });

    field_output = std::make_unique<FieldOutput<dim>>(
      control.output_directory, "solution", output_format, communicator);
    const std::string csv_name = control.output_directory + "/time_series.csv";

    if (control.resume)
      {
        restart();
        return;
      }
    if (phase || coupling)
      {
        // The initial water is sampled again on each mesh, so that the band starts at
        // the finest level with exact cell fractions; the clumps are found again.
        const auto is_water = water_indicator<dim>(phase_parameters.initial_water);
        for (unsigned int i = 0; i <= refinement.initial_adaptations(); ++i)
          {
            if (i > 0)
              {
                refinement.mark_cells(
                  triangulation, 0, AdaptiveRefinement<dim>::Indicators::bands_only);
                triangulation.execute_coarsening_and_refinement();
              }
            if (coupling)
              coupling->locate();
            if (phase)
              {
                phase->setup_dofs();
                phase->set_initial_water(is_water);
              }
          }
      }
    flow->setup_dofs();
    auto velocity = make_function<dim>(fluid_parameters.initial_velocity, dim);
    auto pressure = make_function<dim>(fluid_parameters.initial_pressure, 1);
    velocity->set_time(time_control.current_time());
    pressure->set_time(time_control.current_time());
    flow->set_initial_conditions(*velocity, *pressure, time_control.current_time());
    if (coupling)
      coupling->compute_loads(*flow, time_control.current_time(), 0);
    series           = std::make_unique<CsvSeries>(csv_name, csv_columns, communicator);
    next_output_time = time_control.current_time();
  }

  template <int dim>
  void Scene<dim>::restart()
  {
    CheckpointStore store(control.output_directory, communicator);
    if (!store.exists())
      file.fail("simulation/resume",
                "there is no checkpoint in " + control.output_directory);
    const auto values = store.latest_values();
    const auto number = [&](const std::string &key) {
      return std::stod(values.at(key));
    };

    triangulation.load(store.latest_mesh_prefix());
    if (particles)
      {
        load_particle_state(*particles,
                            store.latest_mesh_prefix(),
                            control.output_directory,
                            file,
                            communicator);
        coupling->restore_history(numbers_of(values.at("coupling history")));
        // The fluid may evaluate its coefficients as it takes the mesh back.
        coupling->locate();
      }
    const std::vector<double> history = numbers_of(values.at("fluid history"));
    if (phase)
      {
        phase->finish_restart();
        phase->restore_balance(number("initial water volume"),
                               number("water inflow"),
                               values.count("particle water") ? number("particle water")
                                                              : 0.0);
      }
    flow->restore_history(history);
    flow->finish_restart();
    time_control.restore(
      number("time"), static_cast<unsigned int>(number("step")), number("previous step"));
    next_output_time = number("next output time");
    // Checkpoints of earlier versions did not count the wall time.
    if (values.count("wall time") > 0)
      summary.add_earlier_wall_time(number("wall time"));

    field_output->restore_records(output_records_from_text(values.at("output records")));

    series = std::make_unique<CsvSeries>(control.output_directory + "/time_series.csv",
                                         csv_columns,
                                         communicator,
                                         static_cast<unsigned int>(number("csv rows")),
                                         true);
    pcout << "  resumed from the checkpoint at t = " << time_control.current_time()
          << " (step " << time_control.step_number() << ")\n";
  }

  template <int dim>
  void Scene<dim>::write_checkpoint()
  {
    TimerOutput::Scope scope(*timer, "checkpoint");
    CheckpointStore    store(control.output_directory, communicator);
    const std::string  prefix = store.begin();
    // Attached in the order in which restart() takes them back.
    if (phase)
      phase->prepare_for_checkpoint();
    flow->prepare_for_checkpoint();
    triangulation.save(prefix);
    flow->finish_checkpoint();
    if (phase)
      phase->finish_checkpoint();

    std::map<std::string, std::string> values;
    values["time"]             = exact_text(time_control.current_time());
    values["step"]             = exact_text(time_control.step_number());
    values["previous step"]    = exact_text(time_control.previous_step());
    values["next output time"] = exact_text(next_output_time);
    values["csv rows"]         = exact_text(series->n_rows());
    values["wall time"]        = exact_text(summary.wall_time());
    if (phase)
      {
        values["water inflow"]         = exact_text(phase->diagnostics().water_inflow);
        values["particle water"]       = exact_text(phase->diagnostics().particle_water);
        values["initial water volume"] = exact_text(phase->diagnostics().initial_volume);
      }
    values["fluid history"] = numbers_text(flow->history());
    if (particles)
      {
        save_particle_state(*particles, prefix, communicator);
        values["coupling history"] = numbers_text(coupling->history());
      }
    values["output records"] = output_records_text(field_output->records());
    store.commit(time_control.step_number(), values);
  }

  template <int dim>
  void Scene<dim>::give_clumps_local_phase()
  {
    TimerOutput::Scope scope(*timer, "coupling: cells around the clumps");
    // The shell of 3 cells that the phase field fits its plane in, and the cells inside.
    std::vector<typename PhaseField<dim>::SolidCell> cells;
    coupling->visit_cells_around(
      3,
      [&](const auto        &cell,
          const unsigned int clump,
          const double       distance,
          const double       edge,
          const double       solid_fraction) {
        cells.push_back({cell, clump, distance, edge, solid_fraction});
      });
    phase->take_local_phase(cells, coupling->centroids());
  }

  template <int dim>
  void Scene<dim>::refine_mesh()
  {
    TimerOutput::Scope scope(*timer, "mesh: refine");
    refinement.mark_cells(triangulation, time_control.previous_step());
    triangulation.prepare_coarsening_and_refinement();
    // The phase first: the flow evaluates the mixture when it takes its new mesh.
    if (phase)
      phase->prepare_for_mesh_change();
    flow->prepare_for_mesh_change();
    triangulation.execute_coarsening_and_refinement();
    // The clumps first: the flow evaluates the penalisation when it takes its new mesh.
    if (coupling)
      coupling->locate();
    if (phase)
      phase->finish_mesh_change();
    flow->finish_mesh_change();
  }

  template <int dim>
  void Scene<dim>::write_fields()
  {
    TimerOutput::Scope scope(*timer, "output");
    DataOut<dim>       data_out;
    data_out.attach_triangulation(triangulation);
    flow->add_output_fields(data_out);
    if (phase)
      phase->add_output_fields(data_out);
    if (coupling)
      coupling->add_output_fields(data_out);
    field_output->write(data_out,
                        triangulation,
                        *mapping,
                        fluid_parameters.velocity_degree,
                        time_control.current_time());
    if (particles && Utilities::MPI::this_mpi_process(communicator) == 0)
      write_particle_points(*particles, *clump_output, *sphere_output);
  }

  template <int dim>
  void Scene<dim>::add_csv_row(
    const double                                                wall_per_step,
    const typename NavierStokesProjection<dim>::StepStatistics &statistics)
  {
    const auto         &diagnostics = flow->diagnostics();
    std::vector<double> row{static_cast<double>(time_control.step_number()),
                            time_control.current_time(),
                            time_control.previous_step(),
                            time_control.previous_step() * diagnostics.cfl_rate,
                            diagnostics.kinetic_energy,
                            diagnostics.divergence_l2,
                            static_cast<double>(triangulation.n_global_active_cells()),
                            static_cast<double>(flow->n_dofs()),
                            static_cast<double>(statistics.momentum_iterations),
                            static_cast<double>(statistics.pressure_iterations),
                            static_cast<double>(statistics.projection_iterations),
                            diagnostics.max_speed,
                            wall_per_step};
    for (unsigned int d = 0; d < dim; ++d)
      row.push_back(diagnostics.mean_velocity[d]);
    if (phase)
      {
        const auto &phase_diagnostics = phase->diagnostics();
        row.insert(row.end(),
                   {phase_diagnostics.water_volume,
                    phase_diagnostics.water_inflow,
                    phase_diagnostics.volume_balance,
                    phase_diagnostics.min_fraction,
                    phase_diagnostics.max_fraction,
                    phase_diagnostics.courant,
                    static_cast<double>(phase_diagnostics.substeps),
                    statistics.drag_share,
                    phase_diagnostics.surface_front,
                    phase_diagnostics.water_front,
                    static_cast<double>(phase_diagnostics.coarse_surface_cells),
                    phase_diagnostics.particle_water});
      }
    if (pile_envelope)
      {
        const auto pores = pile_envelope->pore_volumes<dim>(
          triangulation,
          [this](const auto &cell) {
            return phase->fraction(cell);
          },
          coupling->cell_solid_fractions());
        row.insert(row.end(), {pores.water, pores.air});
      }
    for (const auto id : force_boundaries)
      {
        const Tensor<1, dim> force = flow->boundary_force(id);
        for (unsigned int d = 0; d < dim; ++d)
          row.push_back(force_scale * force[d]);
      }
    for (const auto &[first, second] : pressure_pairs)
      row.push_back(flow->pressure_at(first) - flow->pressure_at(second));
    if (exact_velocity)
      {
        exact_velocity->set_time(time_control.current_time());
        exact_pressure->set_time(time_control.current_time());
        const auto [velocity_error, pressure_error] =
          flow->errors(*exact_velocity, *exact_pressure);
        row.push_back(velocity_error);
        row.push_back(pressure_error);
      }
    if (coupling)
      coupling->add_csv_values(row);
    series->add_row(row);
  }

  template <int dim>
  void Scene<dim>::print_progress(const bool force)
  {
    const double now = wall_clock.wall_time();
    if (!force && now - last_progress < 1.0)
      return;
    last_progress = now;

    const double t = time_control.current_time();
    // Progress of this run (a resumed run starts part-way).
    const double fraction =
      (t - run_start_time) / std::max(time_control.end() - run_start_time, 1e-300);
    const unsigned int left =
      fraction > 0 ? static_cast<unsigned int>(now * (1 - fraction) / fraction) : 0;
    char eta[32];
    std::snprintf(
      eta, sizeof(eta), "%u:%02u:%02u", left / 3600, left / 60 % 60, left % 60);
    const auto &d = flow->diagnostics();
    pcout << "  step " << std::setw(6) << time_control.step_number()
          << "  t = " << std::setprecision(5) << std::setw(10) << t << " / "
          << time_control.end() << "  dt = " << std::setprecision(3)
          << time_control.previous_step() << "  CFL = " << std::setprecision(3)
          << time_control.previous_step() * d.cfl_rate
          << "  cells = " << triangulation.n_global_active_cells() << "  left ~ " << eta
          << std::endl;
  }

  template <int dim>
  int Scene<dim>::run()
  {
    try
      {
        return run_steps();
      }
    catch (const std::exception &error)
      {
        summary.write_failure(outcome(""), error, control.output_directory, communicator);
        throw;
      }
  }

  template <int dim>
  RunOutcome Scene<dim>::outcome(const std::string &status) const
  {
    RunOutcome outcome;
    outcome.status = status;
    outcome.steps  = time_control.step_number();
    outcome.series = series.get();
    if (timer)
      outcome.sections = timer->get_summary_data(TimerOutput::total_wall_time);
    return outcome;
  }

  template <int dim>
  int Scene<dim>::run_steps()
  {
    setup();
    pcout << "  mesh: " << triangulation.n_global_active_cells() << " cells, "
          << flow->n_dofs() << " DoFs, mapping degree " << mapping->get_degree() << "\n";

    typename NavierStokesProjection<dim>::StepStatistics statistics;
    if (!control.resume)
      add_csv_row(0, statistics);
    if (!control.resume && control.output_interval > 0)
      {
        write_fields();
        next_output_time += control.output_interval;
      }

    run_start_time              = time_control.current_time();
    unsigned int steps_this_run = 0;
    bool         stopped        = false;
    bool         steady         = false;
    while (!time_control.finished())
      {
        Timer step_timer;
        // The phase moves first (with u^n), so that the momentum step sees the density
        // and surface tension of t^(n+1).
        if (phase)
          phase->prepare_fluxes(flow->velocity_dof_handler(), flow->velocity());
        const double dt = time_control.next_step(
          flow->diagnostics().cfl_rate,
          std::min(phase ? phase->max_step() : std::numeric_limits<double>::max(),
                   coupling ? coupling->max_step() : std::numeric_limits<double>::max()),
          flow->diagnostics().dense_cfl_rate);
        if (coupling)
          {
            coupling->move_particles(dt);
            stop_at_periodic_faces(mesh, *particles, time_control.current_time() + dt);
            stop_when_a_clump_leaves(mesh, *particles, time_control.current_time() + dt);
          }
        if (phase && coupling && coupling->takes_local_phase())
          give_clumps_local_phase();
        if (phase)
          phase->advance(dt, time_control.current_time() + dt);
        statistics = flow->advance(time_control.current_time() + dt, dt);
        if (coupling)
          coupling->compute_loads(*flow, time_control.current_time() + dt, dt);
        time_control.advance(dt);
        ++steps_this_run;
        add_csv_row(step_timer.wall_time(), statistics);

        steady =
          steady_tolerance > 0 && flow->diagnostics().change_rate < steady_tolerance;
        if (control.output_interval > 0 &&
            (time_control.current_time() >=
               next_output_time - 1e-12 * control.output_interval ||
             time_control.finished() || steady))
          {
            write_fields();
            while (next_output_time <=
                   time_control.current_time() + 1e-12 * control.output_interval)
              next_output_time += control.output_interval;
          }
        if (refinement.due(time_control.step_number()) && !time_control.finished())
          refine_mesh();

        stopped = control.stop_requested(steps_this_run, communicator);
        if (stopped || control.checkpoint_due(time_control.step_number()))
          write_checkpoint();
        print_progress(stopped || steady || time_control.finished());
        if (stopped || steady)
          break;
      }

    if (stopped)
      pcout << "  stopped (signal or 'interrupt after steps') at t = "
            << time_control.current_time() << "; resume with 'set resume = true'\n";
    if (steady)
      pcout << "  steady state reached at t = " << time_control.current_time() << "\n";
    timer->print_wall_time_statistics(communicator);
    if (particles)
      write_final_clump_state(*particles, control.output_directory, communicator);
    if (stopped)
      {
        summary.write(outcome("stopped"), control.output_directory, communicator, true);
        return 3;
      }
    return summary.finish(
      quantities, outcome(""), pcout, control.output_directory, communicator);
  }

  template <int dim>
  const NavierStokesProjection<dim> &Scene<dim>::fluid() const
  {
    return *flow;
  }

  template <int dim>
  const PhaseField<dim> *Scene<dim>::phase_field() const
  {
    return phase.get();
  }

  template <int dim>
  const CsvSeries &Scene<dim>::time_series() const
  {
    return *series;
  }

  template <int dim>
  const TimeControl &Scene<dim>::time() const
  {
    return time_control;
  }

  int run_scene_file(const std::string              &file_name,
                     const std::vector<std::string> &overrides,
                     const MPI_Comm                  communicator)
  {
    install_stop_handlers();
    try
      {
        const ParameterFile file = read_scene_file(file_name, overrides);
        if (is_particle_only_scene(file))
          {
            DemScene scene(file, communicator);
            return scene.run();
          }
        if (scene_dimension(file) == 2)
          {
            Scene<2> scene(file, communicator);
            return scene.run();
          }
        Scene<3> scene(file, communicator);
        return scene.run();
      }
    catch (const InputError &error)
      {
        if (Utilities::MPI::this_mpi_process(communicator) == 0)
          std::cerr << "riprap: error: " << error.what() << std::endl;
        return 1;
      }
  }

  template class Scene<2>;
  template class Scene<3>;
} // namespace riprap
