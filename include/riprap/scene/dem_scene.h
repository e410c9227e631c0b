#pragma once

#include <riprap/core/parameter_file.h>
#include <riprap/dem/particle_parameters.h>
#include <riprap/dem/particle_system.h>
#include <riprap/io/csv_series.h>
#include <riprap/io/point_output.h>
#include <riprap/mesh/mesh_parameters.h>
#include <riprap/scene/quantities_of_interest.h>
#include <riprap/scene/run_control.h>
#include <riprap/scene/run_summary.h>

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/timer.h>

#include <memory>
#include <string>

namespace riprap {
  /**
   * A scene of particles only (a `particles` subsection and no `fluid` subsection):
   * no mesh and no flow solver are built. The domain's box gives the DEM its walls;
   * the run writes the clumps and their sub-spheres as point clouds, a CSV time series
   * and the end-of-run checks.
   */
  class DemScene
  {
  public:
    static void declare_parameters(dealii::ParameterHandler &prm);

    /// Read and check all parameters, build the particles; no computation yet.
    DemScene(const ParameterFile &file, MPI_Comm communicator);

    /// Run to the end time and write the run's summary; the exit code: 0, 2 if a
    /// quantity of interest or a check is outside its tolerance, 3 if stopped.
    int run();

    const dem::ParticleSystem &particles() const;
    const CsvSeries           &time_series() const;

  private:
    int run_steps();
    /// What the summary says of the run so far, with @p status.
    RunOutcome outcome(const std::string &status) const;
    void       add_csv_row(double wall_per_step);
    void       write_checkpoint();
    void       restart();
    void       write_points();
    void       print_progress(bool force);

    const ParameterFile                 &file;
    MPI_Comm                             communicator;
    dealii::ConditionalOStream           pcout;
    RunSummary                           summary;
    dem::ParticleParameters              parameters;
    std::unique_ptr<dem::ParticleSystem> system;
    std::unique_ptr<CsvSeries>           series;
    std::unique_ptr<PointOutput>         clump_output, sphere_output;
    QuantitiesOfInterest                 quantities;
    RunControl                           control;
    std::vector<std::string>             csv_columns;
    dealii::Timer                        wall_clock;
    double                               start_time = 0, end_time = 0, dt = 0;
    double                               next_output_time = 0;
    double                               csv_interval = 0, next_csv_time = 0;
    unsigned int                         steps         = 0;
    unsigned int                         pile_bins     = 0;
    unsigned int                         last_contacts = 0; // at the last CSV row
    MeshParameters                       mesh; // the box and its boundary conditions
    Eigen::Vector3d                      box_low, box_high;
    double                               last_progress = -1;
  };

  /// The DEM's walls of a box domain: every face that is neither open nor periodic.
  std::vector<dem::Wall> walls_of_box(const MeshParameters &mesh);

  /// The box domain itself, where the clumps of a state file must have their centroids.
  Eigen::AlignedBox3d domain_of_box(const MeshParameters &mesh);

  /// The name of the clump state file a scene of particles writes at its end (and when
  /// stopped), in its output directory: what `insertion method = file` reads.
  constexpr const char *final_clump_state_file = "clump_state.csv";

  /// Write the clumps' state to @p directory / final_clump_state_file (rank 0).
  void write_final_clump_state(const dem::ParticleSystem &system,
                               const std::string         &directory,
                               MPI_Comm                   communicator);

  /// Clumps may lie and move beside the periodic faces of the box (a bed in a laterally
  /// periodic cell) but not across them: neither the contacts nor the solid fraction
  /// wrap around. At the start: fails naming the face's key when a clump's
  /// circumscribed sphere reaches across one.
  void check_clumps_clear_of_periodic_faces(const MeshParameters      &mesh,
                                            const dem::ParticleSystem &system,
                                            const ParameterFile       &file);

  /// During a run: stops it (std::runtime_error) once a clump reaches a periodic face.
  void stop_at_periodic_faces(const MeshParameters      &mesh,
                              const dem::ParticleSystem &system,
                              double                     time);

  /// During a run: stops it (std::runtime_error) once a clump's centroid leaves the box
  /// (through an open face, or through a wall after a blow-up), naming the clump.
  void stop_when_a_clump_leaves(const MeshParameters      &mesh,
                                const dem::ParticleSystem &system,
                                double                     time);

  /// The DEM step a scene asks for (its own or a fraction of the Rayleigh step);
  /// fails when it exceeds `max rayleigh fraction` of the Rayleigh step.
  double dem_time_step(const dem::ParticleParameters &parameters,
                       const dem::ParticleSystem     &system,
                       const ParameterFile           &file);

  /// This rank's particle state beside a checkpoint's mesh files (@p prefix).
  void save_particle_state(const dem::ParticleSystem &system,
                           const std::string         &prefix,
                           MPI_Comm                   communicator);
  /// Read it back; an InputError about 'simulation/resume' when this rank's state is
  /// missing from the checkpoint in @p directory or does not fit the scene.
  void load_particle_state(dem::ParticleSystem &system,
                           const std::string   &prefix,
                           const std::string   &directory,
                           const ParameterFile &file,
                           MPI_Comm             communicator);

  /// The clumps and their sub-spheres as point clouds at the system's time (rank 0).
  void write_particle_points(const dem::ParticleSystem &system,
                             PointOutput               &clump_output,
                             PointOutput               &sphere_output);

  /// Whether a parsed scene describes particles without a fluid.
  bool is_particle_only_scene(const ParameterFile &file);
} // namespace riprap
