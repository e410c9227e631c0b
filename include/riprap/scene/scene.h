#pragma once

#include <riprap/core/function_input.h>
#include <riprap/core/parameter_file.h>
#include <riprap/core/time_control.h>
#include <riprap/coupling/coupling_parameters.h>
#include <riprap/coupling/resolved_coupling.h>
#include <riprap/dem/particle_parameters.h>
#include <riprap/dem/particle_system.h>
#include <riprap/fluid/navier_stokes_projection.h>
#include <riprap/io/csv_series.h>
#include <riprap/io/field_output.h>
#include <riprap/io/point_output.h>
#include <riprap/mesh/adaptive_refinement.h>
#include <riprap/mesh/mesh_parameters.h>
#include <riprap/scene/pile_envelope.h>
#include <riprap/scene/quantities_of_interest.h>
#include <riprap/scene/run_control.h>
#include <riprap/scene/run_summary.h>
#include <riprap/two_phase/phase_field.h>

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/timer.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/fe/mapping_q.h>

#include <limits>
#include <memory>
#include <set>
#include <string>

namespace riprap {
  /// Declare every parameter of every module; @p opened lists the subsections a file
  /// opens (empty when documenting).
  void declare_scene_parameters(dealii::ParameterHandler    &prm,
                                const std::set<std::string> &opened);

  /// Read a parameter file with all of riprap's parameters declared, then apply
  /// @p overrides ("path/key = value").
  ParameterFile read_scene_file(const std::string              &file_name,
                                const std::vector<std::string> &overrides = {});
  ParameterFile read_scene_text(const std::string &name, const std::string &text);

  /// The `dimension` of a scene file.
  unsigned int scene_dimension(const ParameterFile &file);

  /**
   * What the `.prm` describes, wired together: builds only the modules the scene
   * needs, owns the time loop, output, checkpoints and the end-of-run checks.
   */
  template <int dim>
  class Scene
  {
  public:
    /// Read and check all parameters and build the mesh; no computation yet.
    Scene(const ParameterFile &file, MPI_Comm communicator);

    /// Run to the end time (or the steady state) and write the run's summary; the
    /// exit code: 0, 2 if a quantity of interest or a check is outside its tolerance,
    /// 3 if stopped by a signal (a checkpoint was written).
    int run();

    const NavierStokesProjection<dim> &fluid() const;
    /// The phase field; null in a single-phase scene.
    const PhaseField<dim> *phase_field() const;
    const CsvSeries       &time_series() const;
    const TimeControl     &time() const;

  private:
    int run_steps();
    /// What the summary says of the run so far, with @p status.
    RunOutcome outcome(const std::string &status) const;
    void       parse_parameters(const ParameterFile &file);
    void       parse_particles(const ParameterFile &file);
    void       setup();
    void       restart();
    void       write_checkpoint();
    /// The fictitious fluid inside the clumps takes the phase around them.
    void give_clumps_local_phase();
    void refine_mesh();
    void write_fields();
    void add_csv_row(
      double                                                      wall_per_step,
      const typename NavierStokesProjection<dim>::StepStatistics &statistics);
    void print_progress(bool force);

    const ParameterFile                              &file;
    MPI_Comm                                          communicator;
    dealii::ConditionalOStream                        pcout;
    RunSummary                                        summary;
    std::unique_ptr<dealii::TimerOutput>              timer;
    dealii::parallel::distributed::Triangulation<dim> triangulation;
    std::unique_ptr<dealii::MappingQ<dim>>            mapping;

    MeshParameters          mesh;
    FluidParameters         fluid_parameters;
    PhaseParameters         phase_parameters;
    bool                    two_phase = false;
    TimeControl             time_control;
    AdaptiveRefinement<dim> refinement;

    std::unique_ptr<NavierStokesProjection<dim>> flow;
    std::unique_ptr<PhaseField<dim>>             phase; ///< two-phase scenes only
    dem::ParticleParameters                      particle_parameters;
    CouplingParameters                           coupling_parameters;
    double                                       dem_step = 0;
    std::unique_ptr<dem::ParticleSystem>   particles; ///< scenes with particles only
    std::unique_ptr<ResolvedCoupling<dim>> coupling;
    /// The pile's initial envelope (`pile profile bins`), for its pores' phases.
    std::unique_ptr<PileEnvelope>     pile_envelope;
    std::unique_ptr<PointOutput>      clump_output, sphere_output;
    std::unique_ptr<FieldOutput<dim>> field_output;
    std::unique_ptr<CsvSeries>        series;

    RunControl                              control;
    typename FieldOutput<dim>::Format       output_format = FieldOutput<dim>::Format::vtu;
    double                                  next_output_time = 0;
    double                                  steady_tolerance = 0;
    std::vector<dealii::types::boundary_id> force_boundaries;
    double                                  force_scale = 1;
    std::vector<std::pair<dealii::Point<dim>, dealii::Point<dim>>> pressure_pairs;
    std::unique_ptr<dealii::FunctionParser<dim>> exact_velocity, exact_pressure;
    QuantitiesOfInterest                         quantities;
    std::vector<std::string>                     csv_columns;

    dealii::Timer wall_clock;
    double        last_progress  = -1;
    double        run_start_time = 0;
  };

  /// The executable's work: read @p file_name with @p overrides, run the scene it
  /// describes, print a message and return 1 on bad input.
  int run_scene_file(const std::string              &file_name,
                     const std::vector<std::string> &overrides,
                     MPI_Comm                        communicator);
} // namespace riprap
