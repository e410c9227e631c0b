#pragma once

#include <riprap/core/vector_layout.h>
#include <riprap/fluid/fluid_coefficients.h>
#include <riprap/fluid/fluid_parameters.h>
#include <riprap/mesh/mesh_parameters.h>

#include <deal.II/base/timer.h>
#include <deal.II/distributed/solution_transfer.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>
#include <deal.II/lac/vector.h>

#include <functional>
#include <map>
#include <memory>

namespace dealii {
  template <int dim, int spacedim>
  class DataOut;
}

namespace riprap {
  template <int dim>
  class MomentumOperator;

  /**
   * Incompressible Navier-Stokes by incremental pressure correction (Guermond, Minev &
   * Shen 2006), rotational or standard form, with BDF2 in time (BDF1 for the first step,
   * variable step sizes) and Taylor-Hood Q_k/Q_(k-1) elements on a distributed mesh.
   *
   * One step from t^n to t^(n+1):
   *  1. momentum, semi-implicit in the extrapolated velocity u*:
   *       rho (a0 u + a1 u^n + a2 u^(n-1)) / dt + rho u*.grad u + rho/2 div(u*) u
   *       - div(mu grad u) + kappa u + gamma D(u) = f + kappa u_s - grad p#
   *       + div(mu grad u^n^T) + gamma (D(u^n) - grad div u^n),
   *     where the viscosity varies the transpose term, and the grad-div penalty gamma
   *     (D its part within each component) lagged to u^n, so that the matrix does not
   *     couple the components;
   *     p# = p^n + pressure increments extrapolated from the last two steps;
   *  2. pressure increment, constant coefficient (Guermond & Salgado 2009):
   *       -lap phi = -(a0 chi / dt) div u,   chi = reference density,
   *     or -div((chi / rho) grad phi) on the left where the density varies;
   *  3. p^(n+1) = p^n + phi - [mu div u]  (bracket: rotational form only, L2-projected).
   * The Poisson matrix and its AMG preconditioner depend on the mesh only and are built
   * in setup_dofs(). Material values and forcing enter through FluidCoefficients.
   */
  template <int dim>
  class NavierStokesProjection
  {
  public:
    using Vector = dealii::TrilinosWrappers::MPI::Vector;

    struct StepStatistics
    {
      unsigned int momentum_iterations   = 0;
      unsigned int pressure_iterations   = 0;
      unsigned int projection_iterations = 0;
      /// The share of the drag kept where R > 0 with DragLimit::domain.
      double drag_share = 0;
    };

    /// Integral quantities of the current velocity.
    struct Diagnostics
    {
      double kinetic_energy = 0; ///< 1/2 int rho |u|^2
      double divergence_l2  = 0; ///< || div u ||_L2
      double cfl_rate       = 0; ///< max over cells of |u| k / h; CFL = dt * cfl_rate
      /// cfl_rate of the speeds at the points whose density is at least a tenth of the
      /// way from the lightest to the heaviest fluid (every point of a uniform density)
      double dense_cfl_rate = 0;
      double max_speed      = 0; ///< max |u| at the quadrature points
      double change_rate    = 0; ///< |u^(n+1) - u^n| / (dt |u^(n+1)|), DoF vectors
      /// int u / |domain|: in a periodic cell the superficial velocity (flow rate / area)
      dealii::Tensor<1, dim> mean_velocity;
    };

    NavierStokesProjection(
      const dealii::parallel::distributed::Triangulation<dim> &triangulation,
      const dealii::Mapping<dim>                              &mapping,
      const FluidParameters                                   &parameters,
      const MeshParameters                                    &mesh,
      dealii::TimerOutput                                     &timer);
    ~NavierStokesProjection();

    void set_coefficients(std::shared_ptr<const FluidCoefficients<dim>> coefficients);

    /// Distribute DoFs and build everything that depends on the mesh only.
    void setup_dofs();

    void set_initial_conditions(const dealii::Function<dim> &velocity,
                                const dealii::Function<dim> &pressure,
                                double                       time);

    /// Advance to @p new_time = t^n + @p dt.
    StepStatistics advance(double new_time, double dt);

    const Diagnostics &diagnostics() const;

    /// Kelly error estimate of the velocity, one value per active cell.
    void estimate_velocity_error(dealii::Vector<float> &indicator) const;

    /// Before the triangulation executes refinement: register all time levels.
    void prepare_for_mesh_change();
    /// After the triangulation has been refined: new DoFs, interpolated time levels.
    void finish_mesh_change();

    /// Before the triangulation is saved: attach all time levels.
    void prepare_for_checkpoint();
    /// After the triangulation has been saved.
    void finish_checkpoint();
    /// After the triangulation has been loaded: new DoFs, restored time levels.
    void finish_restart();
    /// Scalars of the scheme's history (step sizes, counters) for a checkpoint.
    std::vector<double> history() const;
    void                restore_history(const std::vector<double> &values);

    /// Velocity, pressure (p_rgh), vorticity for output.
    void add_output_fields(dealii::DataOut<dim, dim> &data_out) const;

    /// Force of the fluid on the boundary with @p id, from the residual of the
    /// momentum equation tested with a function that is 1 on that boundary (more
    /// accurate than integrating the surface traction).
    dealii::Tensor<1, dim> boundary_force(dealii::types::boundary_id id) const;

    /// The fields at the quadrature points of one cell (for the coupling's integrals).
    struct PointFields
    {
      std::vector<dealii::Tensor<1, dim>> velocity;
      std::vector<dealii::Tensor<2, dim>> velocity_gradient;
      std::vector<double>                 pressure; ///< p_rgh
      /// The p_rgh that the last step's momentum solve saw, p^n with the pressure
      /// gradients of the BDF history (advance()); p where no step was taken on this
      /// mesh.
      std::vector<double> momentum_step_pressure;
    };
    using FieldVisitor = std::function<void(
      const typename dealii::Triangulation<dim>::active_cell_iterator &,
      const dealii::FEValues<dim> &,
      const PointFields &)>;
    /// Call @p visit for each of @p cells (locally owned) with its FEValues on
    /// @p quadrature (points and JxW) and u^n, grad u^n, p^n and the last momentum
    /// solve's pressure there.
    void visit_fields(
      const std::vector<typename dealii::Triangulation<dim>::active_cell_iterator> &cells,
      const dealii::Quadrature<dim> &quadrature,
      const FieldVisitor            &visit) const;

    /// Pressure at a point anywhere in the domain (collective).
    double pressure_at(const dealii::Point<dim> &point) const;

    /// L2 errors of velocity and of pressure (both pressures with their means removed
    /// when the pressure is defined up to a constant).
    std::pair<double, double> errors(const dealii::Function<dim> &velocity,
                                     const dealii::Function<dim> &pressure) const;

    dealii::types::global_dof_index n_dofs() const;
    const dealii::DoFHandler<dim>  &velocity_dof_handler() const;
    /// u^n with its ghosts.
    const VectorLayout::RelevantVector &velocity() const;

  private:
    void make_velocity_constraints(double time);
    void assemble_pressure_operators();
    dealii::TrilinosWrappers::PreconditionAMG::AdditionalData poisson_amg_data() const;
    /// mass_coefficient = a0 / dt of the BDF step, step_rate = 1 / dt.
    void assemble_momentum(double time, double mass_coefficient, double step_rate);
    void build_momentum_preconditioner(double mass_coefficient);
    const Vector &boundary_marker(dealii::types::boundary_id id) const;
    unsigned int  solve_momentum(double mass_coefficient);
    unsigned int  solve_momentum_without_matrix();
    /// Whether the momentum step has no matrix: MomentumOperator applies it and reads
    /// the velocities at the points for the assemblies.
    bool uses_momentum_operator() const
    {
      return momentum_preconditioner_kind ==
             FluidParameters::MomentumPreconditioner::matrix_free;
    }
    /// Whether the momentum step balances the mass at the points (a density that
    /// varies, continuously): its energy-consistent form is then BDF2, as the step of
    /// a uniform density; the form for a density with jumps on the faces is first
    /// order (assemble_momentum()).
    bool momentum_balances_mass() const
    {
      return !coefficients->uniform_density() && coefficients->continuous_density();
    }
    /// Divergence terms for the pressure step and the diagnostics of the new velocity;
    /// with @p with_poisson_operator also the variable-density Poisson operator.
    void assemble_divergence(double increment_coefficient,
                             bool   with_poisson_operator = true);
    void update_ghosts();
    void create_transfers();
    /// The time levels the scheme needs, velocity and pressure side, their ghosts
    /// brought up to date for a transfer.
    std::pair<std::vector<const Vector *>, std::vector<const Vector *>>
         ghosted_time_levels();
    void receive_time_levels(bool from_checkpoint);

    const dealii::parallel::distributed::Triangulation<dim> &triangulation;
    const dealii::Mapping<dim>                              &mapping;
    const FluidParameters                                    parameters;
    const MeshParameters                                     mesh;
    dealii::TimerOutput                                     &timer;
    MPI_Comm                                                 communicator;
    std::shared_ptr<const FluidCoefficients<dim>>            coefficients;

    dealii::FESystem<dim>                       velocity_fe;
    std::unique_ptr<dealii::FiniteElement<dim>> pressure_fe;
    dealii::DoFHandler<dim>                     velocity_dofs;
    dealii::DoFHandler<dim>                     pressure_dofs;
    dealii::IndexSet                            velocity_owned, velocity_relevant;
    dealii::IndexSet                            pressure_owned, pressure_relevant;

    std::map<dealii::types::boundary_id, std::unique_ptr<dealii::Function<dim>>>
      inlet_velocity;

    dealii::AffineConstraints<double> velocity_hanging_constraints;
    dealii::AffineConstraints<double> velocity_constraints;
    dealii::AffineConstraints<double> pressure_constraints; // hanging nodes, periodicity
    dealii::AffineConstraints<double>
           increment_constraints; // + phi = 0 on open boundaries
    bool   pressure_has_dirichlet = false;
    double domain_volume          = 0;

    dealii::TrilinosWrappers::SparseMatrix    momentum_matrix;
    dealii::TrilinosWrappers::SparseMatrix    pressure_laplace;
    dealii::TrilinosWrappers::SparseMatrix    pressure_mass;
    dealii::TrilinosWrappers::PreconditionAMG laplace_preconditioner;
    // Where the density varies: -div(chi / rho grad phi), assembled with the divergence
    // in every step.
    dealii::TrilinosWrappers::SparseMatrix    density_laplace;
    dealii::TrilinosWrappers::PreconditionAMG density_laplace_preconditioner;
    std::unique_ptr<dealii::TrilinosWrappers::PreconditionBase> momentum_preconditioner;
    /// In place of momentum_matrix where the preconditioner is matrix-free, with the
    /// matrix's diagonal (hanging nodes taken with their weight, not its square).
    std::unique_ptr<MomentumOperator<dim>> momentum_operator;
    Vector                                 momentum_diagonal;
    /// This rank's velocity cells, in the momentum operator's batch order where there
    /// is one (the assembly loops then evaluate each batch once).
    std::vector<typename dealii::DoFHandler<dim>::active_cell_iterator>
                                                         owned_velocity_cells;
    mutable std::map<dealii::types::boundary_id, Vector> boundary_markers;
    double grad_div_coefficient    = 0;    ///< c of c rho h^2 (a0/dt) (div u, div v)
    bool   grad_div_in_heavy_phase = true; ///< outside the band where rho varies
    /// Where the density changes by more than this share of its contrast, across a
    /// cell or over the step, the cell is in the surface's band.
    static constexpr double interface_density_change = 1e-3;
    double entropy_viscosity_limit = 0; ///< c_max of the entropy viscosity
    /// Walls hold the tangential velocity by Nitsche's method, the normal one at the
    /// nodes (doc/method.md, "Boundaries").
    bool                                    weak_walls = false;
    FluidParameters::MomentumPreconditioner momentum_preconditioner_kind{};
    unsigned int                            steps_since_preconditioner_build      = 0;
    unsigned int                            iterations_after_preconditioner_build = 0;
    unsigned int                            last_momentum_iterations              = 0;
    double                                  preconditioner_mass_coefficient       = 0;
    dealii::TrilinosWrappers::PreconditionJacobi mass_preconditioner;

    /// The maps and ghost import shared by the vectors of each numbering.
    VectorLayout velocity_layout, pressure_layout;
    /// u^n with its ghosts in a deal.II vector, for all that reads it at points.
    VectorLayout::RelevantVector velocity_values;
    /// The pressure predictor p# with its ghosts, read at every cell's points by the
    /// momentum assembly: a deal.II vector finds its entries by an offset where Epetra's
    /// ghosted map needs a hash lookup.
    VectorLayout::RelevantVector pressure_predictor_values;
    /// Whether pressure_predictor_values is the last step's, on this mesh.
    bool predictor_current = false;
    // Time levels (owned) and their ghosted copies for assembly, output and the
    // transfers.
    Vector velocity_new, velocity_old, velocity_older, velocity_rate;
    Vector pressure_old, increment_old, increment_older;
    Vector velocity_old_ghosted, velocity_older_ghosted, velocity_rate_ghosted;
    Vector pressure_old_ghosted, increment_old_ghosted, increment_older_ghosted;
    Vector extrapolated_velocity, extrapolated_velocity_ghosted, initial_guess;
    Vector velocity_history_ghosted;
    Vector momentum_rhs, divergence_rhs, rotational_rhs, unit_integrals;

    // History of the scheme: steps taken, previous step, and dt / a0 of the steps
    // that produced the two stored pressure increments.
    unsigned int steps_taken         = 0;
    double       previous_dt         = 0;
    double       increment_scale     = 0;
    double       old_increment_scale = 0;
    double       current_time        = 0;
    /// The drag share that kept the domain's kinetic energy from growing at the last
    /// momentum step (DragLimit::domain), used at the next.
    double domain_drag_share = 0;

    Diagnostics current_diagnostics;

    std::unique_ptr<dealii::parallel::distributed::SolutionTransfer<dim, Vector>>
      velocity_transfer, pressure_transfer;
  };
} // namespace riprap
