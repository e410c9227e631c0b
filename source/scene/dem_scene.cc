#include <riprap/core/time_control.h>
#include <riprap/dem/pile_profile.h>
#include <riprap/io/checkpoint_store.h>
#include <riprap/mesh/mesh_parameters.h>
#include <riprap/scene/dem_scene.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/timer.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <optional>
#include <stdexcept>

namespace riprap {
  bool is_particle_only_scene(const ParameterFile &file)
  {
    const auto &opened = file.subsections();
    return opened.count("particles") > 0 && opened.count("fluid") == 0;
  }

  std::vector<dem::Wall> walls_of_box(const MeshParameters &mesh)
  {
    std::vector<dem::Wall> walls;
    for (unsigned int id = 0; id < 6; ++id)
      {
        const auto         found = mesh.boundaries.find(id);
        const BoundaryType type =
          found == mesh.boundaries.end() ? BoundaryType::wall : found->second.type;
        if (type == BoundaryType::open || type == BoundaryType::periodic)
          continue;
        const unsigned int axis  = id / 2;
        const bool         upper = id % 2 == 1;
        Eigen::Vector3d    point(mesh.box_lower[0], mesh.box_lower[1], mesh.box_lower[2]);
        if (upper)
          point[axis] = mesh.box_upper[axis];
        // The material is the particles' `wall material`, set when the system is built.
        walls.push_back(
          {id, point, (upper ? -1.0 : 1.0) * Eigen::Vector3d::Unit(axis), 0});
      }
    return walls;
  }

  Eigen::AlignedBox3d domain_of_box(const MeshParameters &mesh)
  {
    return Eigen::AlignedBox3d(
      Eigen::Vector3d(mesh.box_lower[0], mesh.box_lower[1], mesh.box_lower[2]),
      Eigen::Vector3d(mesh.box_upper[0], mesh.box_upper[1], mesh.box_upper[2]));
  }

  void write_final_clump_state(const dem::ParticleSystem &system,
                               const std::string         &directory,
                               const MPI_Comm             communicator)
  {
    if (dealii::Utilities::MPI::this_mpi_process(communicator) == 0)
      dem::write_clump_state(system, directory + "/" + final_clump_state_file);
  }

  namespace {
    /// A clump whose circumscribed sphere reaches across a periodic face of the box.
    struct ClumpAcrossFace
    {
      unsigned int clump, boundary;
      std::string  key_path; // of the boundary's subsection, for messages
    };

    std::optional<ClumpAcrossFace> clump_across_periodic_face(
      const MeshParameters &mesh, const dem::ParticleSystem &system)
    {
      for (const auto &[id, boundary] : mesh.boundaries)
        {
          if (boundary.type != BoundaryType::periodic || id >= 6)
            continue;
          const unsigned int axis = id / 2;
          const double face = id % 2 == 1 ? mesh.box_upper[axis] : mesh.box_lower[axis];
          for (unsigned int k = 0; k < system.clumps().size(); ++k)
            {
              const auto &clump = system.clumps()[k];
              if (std::abs(clump.position[axis] - face) <
                  system.type(clump.type).circumscribed_radius)
                return ClumpAcrossFace{k, id, boundary.key_path};
            }
        }
      return std::nullopt;
    }
  } // namespace

  void check_clumps_clear_of_periodic_faces(const MeshParameters      &mesh,
                                            const dem::ParticleSystem &system,
                                            const ParameterFile       &file)
  {
    if (const auto found = clump_across_periodic_face(mesh, system))
      file.fail(found->key_path + "/condition",
                "clump " + std::to_string(found->clump) +
                  " reaches across this periodic boundary; contacts and the solid "
                  "fraction do not wrap around");
  }

  void stop_at_periodic_faces(const MeshParameters      &mesh,
                              const dem::ParticleSystem &system,
                              const double               time)
  {
    if (const auto found = clump_across_periodic_face(mesh, system))
      throw std::runtime_error(
        "at t = " + format_number(time) + " clump " + std::to_string(found->clump) +
        " reached the periodic boundary " + std::to_string(found->boundary) +
        "; contacts and the solid fraction do not wrap around");
  }

  void stop_when_a_clump_leaves(const MeshParameters      &mesh,
                                const dem::ParticleSystem &system,
                                const double               time)
  {
    const Eigen::AlignedBox3d domain = domain_of_box(mesh);
    const auto               &clumps = system.clumps();
    for (unsigned int k = 0; k < clumps.size(); ++k)
      if (!domain.contains(clumps[k].position))
        throw std::runtime_error(
          "at t = " + format_number(time) + " clump " + std::to_string(k) +
          " left the domain (its centroid at " + format_number(clumps[k].position[0]) +
          ", " + format_number(clumps[k].position[1]) + ", " +
          format_number(clumps[k].position[2]) + ")");
  }

  double dem_time_step(const dem::ParticleParameters &parameters,
                       const dem::ParticleSystem     &system,
                       const ParameterFile           &file)
  {
    const double rayleigh = system.rayleigh_time_step();
    const double dt       = parameters.time_step > 0 ? parameters.time_step
                                                     : parameters.rayleigh_fraction * rayleigh;
    if (dt > parameters.max_rayleigh_fraction * rayleigh)
      file.fail("particles/time step",
                "the DEM step " + format_number(dt) + " s exceeds " +
                  format_number(parameters.max_rayleigh_fraction) +
                  " of the Rayleigh critical step " + format_number(rayleigh) + " s");
    return dt;
  }

  namespace {
    std::string particle_state_file(const std::string &prefix,
                                    const MPI_Comm     communicator)
    {
      return prefix + "-particles-" +
             std::to_string(dealii::Utilities::MPI::this_mpi_process(communicator));
    }
  } // namespace

  void save_particle_state(const dem::ParticleSystem &system,
                           const std::string         &prefix,
                           const MPI_Comm             communicator)
  {
    std::ofstream out(particle_state_file(prefix, communicator), std::ios::binary);
    system.save(out);
    if (!out)
      throw std::runtime_error("cannot write the particle checkpoint");
  }

  void load_particle_state(dem::ParticleSystem &system,
                           const std::string   &prefix,
                           const std::string   &directory,
                           const ParameterFile &file,
                           const MPI_Comm       communicator)
  {
    std::ifstream in(particle_state_file(prefix, communicator), std::ios::binary);
    if (!in)
      file.fail("simulation/resume",
                "the checkpoint in " + directory +
                  " has no particle state for this rank (written by fewer ranks?)");
    try
      {
        system.load(in);
      }
    catch (const std::runtime_error &error)
      {
        file.fail("simulation/resume", error.what());
      }
  }

  void write_particle_points(const dem::ParticleSystem &system,
                             PointOutput               &clump_output,
                             PointOutput               &sphere_output)
  {
    const auto                        &clumps = system.clumps();
    std::vector<std::array<double, 3>> points;
    PointOutput::Field                 id{"id", 1, {}}, type{"template", 1, {}},
      velocity{"velocity", 3, {}}, omega{"angular_velocity", 3, {}},
      orientation{"orientation", 4, {}}, force{"contact_force", 3, {}};
    for (unsigned int c = 0; c < clumps.size(); ++c)
      {
        const auto &clump = clumps[c];
        points.push_back({{clump.position[0], clump.position[1], clump.position[2]}});
        id.values.push_back(c);
        type.values.push_back(clump.type);
        for (unsigned int d = 0; d < 3; ++d)
          {
            velocity.values.push_back(clump.velocity[d]);
            omega.values.push_back(clump.angular_velocity[d]);
            force.values.push_back(clump.contact_force[d]);
          }
        for (const double q : {clump.orientation.w(),
                               clump.orientation.x(),
                               clump.orientation.y(),
                               clump.orientation.z()})
          orientation.values.push_back(q);
      }
    clump_output.write(
      system.time(), points, {id, type, velocity, omega, orientation, force});

    points.clear();
    PointOutput::Field radius{"radius", 1, {}}, clump_id{"clump", 1, {}},
      sphere_velocity{"velocity", 3, {}};
    const auto &x = system.sphere_positions();
    for (unsigned int s = 0; s < x.size(); ++s)
      {
        const auto &clump = clumps[system.sphere_clumps()[s]];
        points.push_back({{x[s][0], x[s][1], x[s][2]}});
        radius.values.push_back(system.sphere_radii()[s]);
        clump_id.values.push_back(system.sphere_clumps()[s]);
        const Eigen::Vector3d v =
          clump.velocity + clump.angular_velocity.cross(x[s] - clump.position);
        for (unsigned int d = 0; d < 3; ++d)
          sphere_velocity.values.push_back(v[d]);
      }
    sphere_output.write(system.time(), points, {radius, clump_id, sphere_velocity});
  }

  void DemScene::declare_parameters(dealii::ParameterHandler &prm)
  {
    {
      ScopedSubsection output(prm, "output");
      prm.declare_entry("time series every",
                        "0",
                        dealii::Patterns::Double(0),
                        "Scenes of particles only: a CSV row every this much simulated "
                        "time [s]; 0: every DEM step.");
    }
    {
      ScopedSubsection quantities(prm, "quantities of interest");
      prm.declare_entry(
        "pile profile bins",
        "0",
        dealii::Patterns::Integer(0),
        "Scenes of particles only: measure the heap on the box floor in this many "
        "columns along x (CSV pile_height, pile_slope_deg: the flank between 20 % and "
        "80 % of the height, pile_porosity: sampled below the surface profile less "
        "one clump radius, pile_length: from the toe of the fitted flank to the end of "
        "the range it rises towards). Two-phase scenes with particles: the heap's "
        "initial envelope, below its surface profile in these columns at the start, "
        "and the water and air in its pores (CSV pore_water, pore_air [m^3]: sums of "
        "alpha (1 - s) and (1 - alpha) (1 - s) times the volume over the cells whose "
        "centre lies in it, alpha the cell's water fraction, s its solid fraction). 0: "
        "off.");
    }
  }

  DemScene::DemScene(const ParameterFile &file, const MPI_Comm communicator)
      : file(file)
      , communicator(communicator)
      , pcout(std::cout, dealii::Utilities::MPI::this_mpi_process(communicator) == 0)
      , summary(file)
  {
    dealii::ParameterHandler &prm = file.handler();
    if (prm.get_integer("dimension") != 3)
      file.fail("dimension", "particles need a three-dimensional scene (dimension = 3)");
    TimeControl time;
    time.parse_parameters(file);
    end_time   = time.end();
    start_time = time.current_time();
    control.parse_parameters(file);
    {
      ScopedSubsection output(prm, "output");
      csv_interval = prm.get_double("time series every");
    }
    {
      ScopedSubsection quantities(prm, "quantities of interest");
      pile_bins = prm.get_integer("pile profile bins");
    }
    parameters.parse_parameters(file);

    mesh.parse_parameters(file, 3);
    if (mesh.type != MeshParameters::Type::box)
      file.fail("mesh/type", "a scene of particles only needs a box domain");
    for (unsigned int d = 0; d < 3; ++d)
      {
        box_low[d]  = mesh.box_lower[d];
        box_high[d] = mesh.box_upper[d];
      }
    const std::vector<dem::Wall> walls = walls_of_box(mesh);
    system = std::make_unique<dem::ParticleSystem>(dem::build_particle_system(
      parameters, walls, domain_of_box(mesh), file, start_time, communicator));
    check_clumps_clear_of_periodic_faces(mesh, *system, file);

    const double rayleigh = system->rayleigh_time_step();
    dt                    = dem_time_step(parameters, *system, file);
    csv_columns           = {"step",
                             "time",
                             "dt",
                             "kinetic_energy",
                             "contacts",
                             "mean_contact_force",
                             "max_contact_force",
                             "mean_clump_contact_force",
                             "mean_pair_contact_force",
                             "max_speed",
                             "neighbour_builds",
                             "wall_per_step"};
    if (pile_bins > 0)
      for (const std::string column :
           {"pile_height", "pile_slope_deg", "pile_porosity", "pile_length"})
        csv_columns.push_back(column);
    quantities.parse_parameters(file, csv_columns);

    pcout << "riprap: scene " << file.file_name() << "\n"
          << "  modules: DEM (" << system->clumps().size() << " clumps, "
          << system->n_spheres() << " sub-spheres, " << walls.size()
          << " walls); no fluid, no mesh (the scene has no 'fluid' subsection)\n"
          << "  DEM step " << format_number(dt) << " s = " << std::setprecision(3)
          << dt / rayleigh << " of the Rayleigh step " << format_number(rayleigh)
          << " s\n";
    for (unsigned int t = 0; t < system->n_types(); ++t)
      {
        const auto &type = system->type(t);
        pcout << "  template " << type.name << ": " << type.body_spheres.size()
              << " sub-spheres, volume " << std::setprecision(6) << type.volume
              << (type.volume_standard_error > 0
                    ? " (Monte Carlo standard error " +
                        format_number(type.volume_standard_error) + ")"
                    : std::string())
              << " m^3, mass " << type.mass << " kg, principal moments "
              << type.principal_moments.transpose() << " kg m^2\n";
      }
  }

  void DemScene::add_csv_row(const double wall_per_step)
  {
    const dem::ContactStatistics s = system->contact_statistics();
    last_contacts                  = s.sphere_contacts;
    double max_speed               = 0;
    for (const auto &clump : system->clumps())
      max_speed = std::max(max_speed, clump.velocity.norm());
    std::vector<double> row{static_cast<double>(steps),
                            system->time(),
                            dt,
                            system->kinetic_energy(),
                            static_cast<double>(s.sphere_contacts),
                            s.mean_force,
                            s.max_force,
                            s.mean_clump_force,
                            s.mean_pair_force,
                            max_speed,
                            static_cast<double>(system->neighbours().n_builds()),
                            wall_per_step};
    if (pile_bins > 0)
      {
        const dem::PileProfile pile = dem::measure_pile(*system,
                                                        box_low[0],
                                                        box_high[0],
                                                        pile_bins,
                                                        box_low[2],
                                                        box_low[1],
                                                        box_high[1]);
        row.insert(row.end(), {pile.height, pile.slope, pile.porosity, pile.length});
      }
    series->add_row(row);
  }

  void DemScene::write_points()
  {
    if (dealii::Utilities::MPI::this_mpi_process(communicator) == 0)
      write_particle_points(*system, *clump_output, *sphere_output);
  }

  void DemScene::print_progress(const bool force)
  {
    const double now = wall_clock.wall_time();
    if (!force && now - last_progress < 1.0)
      return;
    last_progress = now;
    const double fraction =
      (system->time() - start_time) / std::max(end_time - start_time, 1e-300);
    const unsigned int left =
      fraction > 0 ? static_cast<unsigned int>(now * (1 - fraction) / fraction) : 0;
    char eta[32];
    std::snprintf(
      eta, sizeof(eta), "%u:%02u:%02u", left / 3600, left / 60 % 60, left % 60);
    pcout << "  step " << std::setw(8) << steps << "  t = " << std::setprecision(5)
          << std::setw(10) << system->time() << " / " << end_time
          << "  contacts = " << last_contacts
          << "  kinetic energy = " << std::setprecision(4) << system->kinetic_energy()
          << " J  left ~ " << eta << std::endl;
  }

  int DemScene::run()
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

  RunOutcome DemScene::outcome(const std::string &status) const
  {
    RunOutcome outcome;
    outcome.status = status;
    outcome.steps  = steps;
    outcome.series = series.get();
    if (system)
      {
        const auto &spent = system->timings();
        outcome.sections  = {{"DEM: neighbour search", spent.search},
                             {"DEM: contacts", spent.contacts},
                             {"DEM: integration", spent.integration}};
      }
    return outcome;
  }

  int DemScene::run_steps()
  {
    if (dealii::Utilities::MPI::this_mpi_process(communicator) == 0)
      std::filesystem::create_directories(control.output_directory);
    MPI_Barrier(communicator);
    clump_output  = std::make_unique<PointOutput>(control.output_directory, "clumps");
    sphere_output = std::make_unique<PointOutput>(control.output_directory, "spheres");
    if (control.resume)
      restart();
    else
      {
        series = std::make_unique<CsvSeries>(
          control.output_directory + "/time_series.csv", csv_columns, communicator);
        system->step(0); // forces of the initial state, for the first row
        add_csv_row(0);
        if (control.output_interval > 0)
          {
            write_points();
            next_output_time = start_time + control.output_interval;
          }
        next_csv_time = start_time + csv_interval;
      }

    bool         stopped   = false;
    unsigned int since_row = 0, steps_this_run = 0;
    double       wall_at_row = wall_clock.wall_time();
    while (system->time() < end_time - 1e-9 * dt)
      {
        system->step(std::min(dt, end_time - system->time()));
        stop_at_periodic_faces(mesh, *system, system->time());
        stop_when_a_clump_leaves(mesh, *system, system->time());
        ++steps;
        ++since_row;
        ++steps_this_run;
        const bool last = system->time() >= end_time - 1e-9 * dt;
        if (system->time() >= next_csv_time - 1e-9 * dt || last)
          {
            const double now = wall_clock.wall_time();
            add_csv_row((now - wall_at_row) / since_row);
            wall_at_row = now;
            since_row   = 0;
            next_csv_time += csv_interval;
          }
        if (control.output_interval > 0 &&
            (system->time() >= next_output_time - 1e-9 * dt || last))
          {
            write_points();
            next_output_time += control.output_interval;
          }
        stopped = control.stop_requested(steps_this_run, communicator);
        if (!last && (stopped || control.checkpoint_due(steps)))
          write_checkpoint();
        print_progress(stopped || last);
        if (stopped && !last)
          break;
        stopped = false;
      }

    const auto  &spent = system->timings();
    const double total = spent.search + spent.contacts + spent.integration;
    pcout << "  DEM time: search " << std::setprecision(3) << 100 * spent.search / total
          << " %, contacts " << 100 * spent.contacts / total << " %, integration "
          << 100 * spent.integration / total << " % of " << total << " s; "
          << std::setprecision(4)
          << steps * static_cast<double>(system->n_spheres()) / wall_clock.wall_time() /
               dealii::Utilities::MPI::n_mpi_processes(communicator)
          << " sphere-steps per core-second\n";
    write_final_clump_state(*system, control.output_directory, communicator);
    if (stopped)
      {
        pcout << "  stopped (signal or 'interrupt after steps') at t = " << system->time()
              << "; resume with 'set resume = true'\n";
        summary.write(outcome("stopped"), control.output_directory, communicator, true);
        return 3;
      }
    return summary.finish(
      quantities, outcome(""), pcout, control.output_directory, communicator);
  }

  // The checkpoint: per rank, the particle state (every rank holds all clumps, but its
  // own contact histories); and the scene's counters and output records.
  void DemScene::write_checkpoint()
  {
    CheckpointStore   store(control.output_directory, communicator);
    const std::string prefix = store.begin();
    save_particle_state(*system, prefix, communicator);
    MPI_Barrier(communicator);
    std::map<std::string, std::string> values;
    values["time"]             = exact_text(system->time());
    values["step"]             = exact_text(steps);
    values["next output time"] = exact_text(next_output_time);
    values["next csv time"]    = exact_text(next_csv_time);
    values["csv rows"]         = exact_text(series->n_rows());
    values["wall time"]        = exact_text(summary.wall_time());
    values["clump records"]    = output_records_text(clump_output->records());
    values["sphere records"]   = output_records_text(sphere_output->records());
    store.commit(steps, values);
  }

  void DemScene::restart()
  {
    CheckpointStore store(control.output_directory, communicator);
    if (!store.exists())
      file.fail("simulation/resume",
                "there is no checkpoint in " + control.output_directory);
    const auto values = store.latest_values();
    load_particle_state(
      *system, store.latest_mesh_prefix(), control.output_directory, file, communicator);
    steps            = std::stoul(values.at("step"));
    next_output_time = std::stod(values.at("next output time"));
    next_csv_time    = std::stod(values.at("next csv time"));
    // Checkpoints of earlier versions did not count the wall time.
    if (values.count("wall time") > 0)
      summary.add_earlier_wall_time(std::stod(values.at("wall time")));
    clump_output->restore_records(output_records_from_text(values.at("clump records")));
    sphere_output->restore_records(output_records_from_text(values.at("sphere records")));
    series = std::make_unique<CsvSeries>(control.output_directory + "/time_series.csv",
                                         csv_columns,
                                         communicator,
                                         std::stoul(values.at("csv rows")),
                                         true);
    pcout << "  resumed from the checkpoint at t = " << system->time() << " (step "
          << steps << ")\n";
  }

  const dem::ParticleSystem &DemScene::particles() const
  {
    return *system;
  }

  const CsvSeries &DemScene::time_series() const
  {
    return *series;
  }
} // namespace riprap
