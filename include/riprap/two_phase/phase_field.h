#pragma once

#include <riprap/core/vector_layout.h>
#include <riprap/mesh/mesh_parameters.h>
#include <riprap/two_phase/cell_faces.h>
#include <riprap/two_phase/face_fluxes.h>
#include <riprap/two_phase/phase_parameters.h>

#include <deal.II/base/function.h>
#include <deal.II/base/quadrature.h>
#include <deal.II/base/timer.h>
#include <deal.II/distributed/solution_transfer.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_dgq.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/la_parallel_vector.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>

#include <functional>
#include <limits>
#include <memory>
#include <vector>

namespace dealii {
  template <int dim, int spacedim>
  class DataOut;
}

namespace riprap {
  /**
   * The water fraction alpha_1, one value per cell, transported conservatively:
   *   d alpha/dt + div(alpha u) + div(alpha (1 - alpha) u_c) = 0   (paper Eq. 11-12)
   * by an explicit finite-volume step with flux-corrected transport (Zalesak 1979):
   * the upwind flux, bounded for a phase Courant number up to 1, plus the antidiffusive
   * difference to the central flux with the interface compression, limited so that no
   * cell leaves the range of its neighbours (and [0, 1]). The fluxes come from the
   * flow's velocity made exactly divergence-free per cell (FaceFluxes), so the water
   * volume is conserved to round-off and alpha stays bounded.
   *
   * From alpha two continuous fields (Q1) are derived. alpha_s, the lumped L2
   * projection (the volume-weighted mean of the cells around each node), is as sharp as
   * alpha and carries the surface tension's delta function, grad alpha_s. a, the
   * solution of (a - eps^2 lap a, w) = (alpha, w) with eps = `interface smoothing`
   * finest cells, is smooth over many cells: its profile across a flat surface is
   * 1 - e^(-d/eps) / 2 on the water side and e^(d/eps) / 2 on the air side, so
   *   phi = -eps ln(2 (1 - a)) (a > 1/2),   phi = eps ln(2 a) (a < 1/2)
   * is the signed distance d (positive in the water) over a band of many eps, and
   * n = grad a / |grad a| = grad phi / |grad phi| is a smooth normal wherever the
   * delta function is not zero. The curvature kappa = -div n is its weak divergence
   * (Q1, lumped); at walls its boundary term n.nu is the cosine of the contact angle.
   * The natural boundary condition of a (no flux) is itself the 90 degree angle.
   */
  template <int dim>
  class PhaseField
  {
  public:
    using CellVector    = dealii::LinearAlgebra::distributed::Vector<double>;
    using NodalVector   = dealii::TrilinosWrappers::MPI::Vector;
    using WaterFunction = std::function<bool(const dealii::Point<dim> &)>;

    PhaseField(const dealii::parallel::distributed::Triangulation<dim> &triangulation,
               const dealii::Mapping<dim>                              &mapping,
               const PhaseParameters                                   &parameters,
               const MeshParameters                                    &mesh,
               dealii::TimerOutput                                     &timer);

    /// Distribute DoFs and build the face list and the flux correction for the mesh.
    void setup_dofs();

    /// Cell fractions of the water region (sampled, 8 points per direction in 2D, 5
    /// in 3D), then the derived fields.
    void set_initial_water(const WaterFunction &is_water);

    /**
     * Face fluxes of the velocity that will carry alpha over the next step; returns
     * the rate r such that the phase Courant number is dt * r.
     */
    double prepare_fluxes(
      const dealii::DoFHandler<dim>                            &velocity_dofs,
      const dealii::LinearAlgebra::distributed::Vector<double> &velocity);

    /// Largest step the transport allows with the fluxes of prepare_fluxes(), and the
    /// capillary limit where there is surface tension.
    double max_step() const;

    /// Advance alpha by @p dt with the prepared fluxes; @p time is the new time (for
    /// the inflow fraction).
    void advance(double dt, double time);

    /// The mean alpha in @p cell (locally owned or ghost), clipped to [0, 1].
    double fraction(
      const typename dealii::Triangulation<dim>::active_cell_iterator &cell) const;

    /// The phase in a cell as the momentum equation sees it.
    struct PointValues
    {
      /// alpha_1: the cell's mean, with traces of less than 1e-6 of one phase in a
      /// cell of the other taken as pure; now and before the last step.
      double water          = 0;
      double previous_water = 0;
      /// At the points, with surface tension only (empty without).
      std::vector<double>                 curvature;
      std::vector<dealii::Tensor<1, dim>> gradient; ///< grad alpha_s, the CSF delta
      /// alpha_s at the points, now and before the last step, traces cut as above,
      /// and the gradient of their mean; only with
      /// PhaseParameters::nodal_momentum_density (empty without).
      std::vector<double>                 nodal_water;
      std::vector<double>                 previous_nodal_water;
      std::vector<dealii::Tensor<1, dim>> mean_nodal_gradient;
    };

    /**
     * The phase in @p cell, curvature and delta at its points @p unit_points. The
     * traces are cut because of what a still tank showed during development: with a
     * surface on cell faces, the first trace of water that a round-off velocity
     * carries across a face makes the cell of air above heavier, and at density ratio
     * 833 the flow this drives carried more water across, growing by 1 to 2.4 % per
     * step whatever the time scheme, pressure form or compression. Below the
     * threshold that loop has no gain; the mass the momentum equation misses is below
     * 1e-6 of a cell.
     */
    void point_values(
      const typename dealii::Triangulation<dim>::active_cell_iterator &cell,
      const dealii::Quadrature<dim>                                   &unit_points,
      PointValues                                                     &values) const;

    /**
     * 1 for the active cells within @p cells cells of @p level (the finest) of the
     * surface phi = 0, or cut by it, now or at any time over the next @p lookahead
     * seconds as the surface moves with the last step's face fluxes: the free-surface
     * refinement band, covering where the surface goes before the next adaptation.
     */
    void free_surface_band(unsigned int           cells,
                           unsigned int           level,
                           double                 lookahead,
                           dealii::Vector<float> &band) const;

    /// A cell at a solid body (a clump), as the phase inside the bodies needs it.
    struct SolidCell
    {
      typename dealii::Triangulation<dim>::active_cell_iterator cell;
      unsigned int                                              body;
      double distance;       ///< of the cell's centre to the body's surface, < 0 inside
      double edge;           ///< the cell's edge
      double solid_fraction; ///< the cell's mean
    };

    /**
     * The fictitious fluid inside solid bodies takes the phase around them, before a
     * step: for each body the plane phi = a + g.(x - c) fitted by least squares to
     * the level set at the centres of its shell, the cells of @p cells 1 to 3 edges
     * outside its surface, where |phi| is below 3 edges (the surface passes there);
     * each cell with a solid fraction s then takes alpha = s alpha_b + (1 - s) alpha,
     * alpha_b its fraction below the plane (a linear ramp over the cell's width along
     * g); the shell's mean alpha where the surface does not reach the shell or wraps
     * the body (no plane fits), the carried alpha where it grazes the shell. @p
     * centres: the bodies' centroids (c). What this adds to the water counts in the
     * balance as `particle_water`; the diagnostics and the derived fields are those
     * of the step that follows (advance()).
     */
    void take_local_phase(const std::vector<SolidCell>          &cells,
                          const std::vector<dealii::Point<dim>> &centres);

    struct Diagnostics
    {
      double water_volume   = 0;
      double min_fraction   = 0;
      double max_fraction   = 0;
      double water_inflow   = 0; ///< through the boundary since the start
      double initial_volume = 0; ///< of the initial water
      /// Given to the fictitious fluid inside solid bodies since the start.
      double particle_water = 0;
      /// (water_volume - initial_volume - water_inflow - particle_water) /
      /// initial_volume: 0 up to round-off, the conservation of the transport and of
      /// the mesh changes.
      double       volume_balance = 0;
      double       courant        = 0; ///< of the last transport step
      unsigned int substeps       = 1; ///< transport steps in the last flow step
      /// Largest x of the surface alpha_1 = 1/2 (level set zero); NaN without one.
      double surface_front = 0;
      /// Largest x the water reaches by its cells: x_c + (alpha_1 - 1/2) h_x over the
      /// cells with alpha_1 >= 1/2, as a finite-volume code measures its surface. The
      /// level-set zero of the smoothed field falls behind it at a thin tongue.
      double water_front = 0;
      /// Cells holding both phases (alpha_1 in (0.01, 0.99)) coarser than the mesh's
      /// finest cells: 0 while a refinement band at max level keeps up with the
      /// surface (with `free surface max level` below it, the surface's cells).
      unsigned int coarse_surface_cells  = 0;
      unsigned int correction_iterations = 0;
    };
    const Diagnostics &diagnostics() const;

    /// Before the triangulation executes refinement / after it.
    void prepare_for_mesh_change();
    void finish_mesh_change();
    /// Before the triangulation is saved / after / after it has been loaded.
    void prepare_for_checkpoint();
    void finish_checkpoint();
    void finish_restart();

    /// water_fraction (cells), level_set and, with surface tension, curvature (nodal).
    void add_output_fields(dealii::DataOut<dim, dim> &data_out) const;

    /// The initial volume, the inflow and the particles' water since the start, from
    /// a checkpoint.
    void restore_balance(double initial_volume, double inflow, double particle_water);

    const PhaseParameters &parameters() const;

  private:
    typename dealii::DoFHandler<dim>::active_cell_iterator cell_of(
      const typename dealii::Triangulation<dim>::active_cell_iterator &cell) const;
    /// One explicit flux-corrected step of alpha; returns the water that entered.
    double transport_stage(double                                     dt,
                           const std::vector<dealii::Tensor<1, dim>> &centre_gradient);
    void   update_derived_fields();
    /// The derived fields of alpha as it is, with no step behind it: the fields
    /// "before the last step" equal the present ones (new water, new mesh).
    void start_without_history();
    /// After a transfer into alpha: ghosts, derived fields, diagnostics.
    void take_transferred_fraction();
    void update_diagnostics();

    const dealii::parallel::distributed::Triangulation<dim> &triangulation;
    const dealii::Mapping<dim>                              &mapping;
    const PhaseParameters                                    phase_parameters;
    const MeshParameters                                     mesh;
    dealii::TimerOutput                                     &timer;
    MPI_Comm                                                 communicator;

    dealii::FE_DGQ<dim>               cell_fe;
    dealii::FE_Q<dim>                 nodal_fe;
    dealii::DoFHandler<dim>           cell_dofs;
    dealii::DoFHandler<dim>           nodal_dofs;
    dealii::IndexSet                  nodal_owned, nodal_relevant;
    dealii::AffineConstraints<double> nodal_constraints;

    CellFaces<dim>      faces;
    FaceFluxes<dim>     face_fluxes;
    std::vector<double> flux;
    double              flux_rate   = 0;
    double              finest_cell = 0; ///< smallest vertex distance
    /// Smallest vertex distance of the cells in which alpha_s varies by more than 1 %:
    /// the capillary step's length (infinite without a surface).
    double finest_surface_cell = std::numeric_limits<double>::infinity();
    std::unique_ptr<dealii::Function<dim>> inflow_fraction;

    CellVector   alpha, previous_alpha, substep_start;
    VectorLayout nodal_layout; ///< shared by the nodal vectors
    // With their ghosts:
    VectorLayout::RelevantVector              smoothed, diffused, curvature, level_set;
    VectorLayout::RelevantVector              previous_smoothed; // before the step
    NodalVector                               lumped_mass;       // owned
    dealii::TrilinosWrappers::SparseMatrix    smoothing_matrix;  // M + eps^2 K
    dealii::TrilinosWrappers::PreconditionAMG smoothing_preconditioner;
    double                                    smoothing_length = 0; // eps

    Diagnostics current_diagnostics;

    mutable std::vector<
      std::pair<dealii::Quadrature<dim>, std::unique_ptr<dealii::FEValues<dim>>>>
                                                evaluators;
    mutable std::vector<dealii::Tensor<1, dim>> previous_gradient; // point_values()

    std::unique_ptr<dealii::parallel::distributed::SolutionTransfer<dim, CellVector>>
      transfer;
  };
} // namespace riprap
