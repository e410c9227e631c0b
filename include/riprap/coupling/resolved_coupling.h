#pragma once

#include <riprap/coupling/coupling_parameters.h>
#include <riprap/coupling/hydrodynamic_loads.h>
#include <riprap/coupling/rigid_body_penalty.h>
#include <riprap/coupling/solid_fraction.h>
#include <riprap/dem/particle_system.h>
#include <riprap/fluid/navier_stokes_projection.h>

#include <deal.II/base/timer.h>
#include <deal.II/lac/vector.h>
#include <deal.II/numerics/data_out.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace riprap {
  /**
   * Clumps in the flow, resolved (DESIGN.md, "The time step"): in each fluid step the
   * DEM moves the clumps over n sub-steps with the fluid's force and torque of the
   * last step held (steps 1-2), the solid fraction and the clumps' velocity are found
   * at the quadrature points (step 2) and penalise the momentum step (step 4), and
   * after the step the fluid's force and torque on each clump are integrated from the
   * same data (step 6).
   */
  template <int dim>
  class ResolvedCoupling
  {
  public:
    /// @p dem_step: the DEM's step; @p reference_density: the density whose
    /// hydrostatic pressure p_rgh leaves out; @p densest_fluid: the density of the
    /// virtual mass; @p viscosity: the largest fluid viscosity. move_particles()
    /// gives the clumps their added inertia. Times its parts as "coupling: DEM",
    /// "coupling: solid fraction" and "coupling: forces".
    ResolvedCoupling(
      const CouplingParameters                                &parameters,
      dem::ParticleSystem                                     &particles,
      double                                                   dem_step,
      const dealii::parallel::distributed::Triangulation<dim> &triangulation,
      const dealii::Mapping<dim>                              &mapping,
      unsigned int                                             velocity_degree,
      const dealii::Tensor<1, dim>                            &gravity,
      double                                                   reference_density,
      double                                                   densest_fluid,
      double                                                   viscosity,
      dealii::TimerOutput                                     &timer);

    /// The fluid's own coefficients with the penalisation added, for the fluid solver.
    std::shared_ptr<const FluidCoefficients<dim>> coefficients(
      std::shared_ptr<const FluidCoefficients<dim>> fluid);

    /// Find the clumps on the mesh (at the start and after every mesh change).
    void locate();

    /// Steps 1-2 for a fluid step of length @p dt: the fluid's loads held, with the
    /// virtual mass's force and the virtual moment's torque from the clumps'
    /// acceleration over the last step; the moment grows by k pi mu d^3 dt
    /// (`viscous virtual moment`), which keeps the explicit viscous torque stable at
    /// the step's own frequency, where it is stiffer than the rotational bound of
    /// max_step() assumes.
    void move_particles(double dt);

    /// Step 6, after the fluid step that ended at @p time; also at the start (the
    /// loads of the fluid at rest, buoyancy, for the first DEM step).
    void compute_loads(const NavierStokesProjection<dim> &flow, double time, double dt);

    /**
     * The longest fluid step the explicit coupling allows: the fluid's force is held
     * over the step, so its drag, -c U, is stable only while c dt < 2 (m + m_v); this
     * takes c dt <= m + m_v with the Stokes drag and the Schiller-Naumann factor at
     * the clump's speed, c = 3 pi mu d (1 + 0.15 Re^0.687) for the volume-equivalent
     * diameter d, and likewise for rotation with pi mu d^3. A light clump in a
     * viscous fluid (a sphere of 630 kg/m^3 in glycerol) responds faster than the
     * flow's CFL step.
     */
    double max_step() const;

    /// DEM steps per fluid step of length @p dt.
    unsigned int substeps(double dt) const;

    /// The band of the refinement indicator 'particle surface'.
    void surface_band(unsigned int           cells,
                      unsigned int           level,
                      double                 lookahead,
                      dealii::Vector<float> &band) const;

    /// The band of the refinement indicator 'particle wake'.
    void wake_band(double                 diameters,
                   unsigned int           cells,
                   unsigned int           level,
                   double                 lookahead,
                   dealii::Vector<float> &band) const;

    /// The cell-averaged solid fraction, for output (kept until the next call).
    void add_output_fields(dealii::DataOut<dim> &data_out);

    /// The cell-averaged solid fraction of each active cell (kept until the next call).
    const dealii::Vector<float> &cell_solid_fractions();

    /// Whether the fluid inside the clumps takes the phase around them.
    bool takes_local_phase() const;
    using CellVisitor = std::function<void(
      const typename dealii::Triangulation<dim>::active_cell_iterator &cell,
      unsigned int                                                     clump,
      double                                                           distance,
      double                                                           edge,
      double                                                           solid_fraction)>;
    /// SolidFraction::visit_cells_around with the cell's mean solid fraction.
    void visit_cells_around(double cells, const CellVisitor &visit);
    /// The clumps' centroids.
    std::vector<dealii::Point<dim>> centroids() const;

    /// CSV columns: for each of the first @p n_clumps clumps its position, velocity,
    /// angular velocity and both forms of force and torque; then the cells near clumps,
    /// the largest error of a clump's integrated volume, the sub-sphere contacts, and
    /// over all clumps: the mean magnitude of the fluid's force on a clump (the form
    /// the DEM takes; Shen et al. 2022, Eq. 46) and the magnitude of the mean force,
    /// the mean magnitude of a sub-sphere contact's force (Eq. 47) and of a clump's
    /// summed contact force, the largest clump speed, the number of clumps that have
    /// moved more than their circumscribed radius from where they started, and the
    /// DEM steps of the last fluid step.
    static std::vector<std::string> csv_columns(unsigned int n_clumps);
    /// The values of csv_columns(parameters.time_series_clumps, clamped).
    void add_csv_values(std::vector<double> &row) const;

    /// The loads, the fluid momentum inside the clumps and their last velocities,
    /// for a checkpoint.
    std::vector<double> history() const;
    void                restore_history(const std::vector<double> &values);

  private:
    const CouplingParameters                                 parameters;
    dem::ParticleSystem                                     &particles;
    const double                                             dem_step;
    const dealii::parallel::distributed::Triangulation<dim> &triangulation;
    const dealii::QGauss<dim>                                quadrature;
    SolidFraction<dim>                                       solids;
    std::shared_ptr<RigidBodyPenalty<dim>>                   penalty;
    std::unique_ptr<HydrodynamicLoads<dim>>                  loads;
    const dealii::Tensor<1, dim>                             gravity;
    const double                                             reference_density;
    const double                                             densest_fluid;
    const double                                             viscosity;
    dealii::TimerOutput                                     &timer;
    dealii::Vector<float>                                    cell_fraction;
    /// The virtual mass and moment of each clump, its steady Stokes torque coefficient
    /// pi mu d^3 (the rotational bound of max_step(); `viscous virtual moment` times
    /// it is the moment a fluid step adds per unit of its length), and its velocity
    /// and angular velocity at the start of the last fluid step, of length previous_dt.
    std::vector<double>          virtual_mass, virtual_moment, turning_coefficient;
    std::vector<Eigen::Vector3d> previous_velocity, previous_omega;
    double                       previous_dt = 0;
    /// Where each clump's centroid was when the scene was set up.
    std::vector<Eigen::Vector3d> initial_positions;

    /// The form of the fluid's loads that the DEM takes (`force`).
    const typename HydrodynamicLoads<dim>::Loads &acting_loads() const;
  };
} // namespace riprap
