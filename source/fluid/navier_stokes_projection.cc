#include <riprap/core/function_input.h>
#include <riprap/fluid/momentum_operator.h>
#include <riprap/fluid/navier_stokes_projection.h>

#include <algorithm>
#include <utility>

#include <deal.II/base/qprojector.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/lac/diagonal_matrix.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/solver_gmres.h>
#include <deal.II/lac/trilinos_sparsity_pattern.h>
#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/data_postprocessor.h>
#include <deal.II/numerics/error_estimator.h>
#include <deal.II/numerics/vector_tools_boundary.h>
#include <deal.II/numerics/vector_tools_constraints.h>
#include <deal.II/numerics/vector_tools_integrate_difference.h>
#include <deal.II/numerics/vector_tools_interpolate.h>
#include <deal.II/numerics/vector_tools_point_value.h>

#include <array>
#include <optional>

namespace riprap {
  using namespace dealii;

  namespace {
    /// The lowest and the highest density at the points of @p values, at the step's
    /// start and end.
    template <int dim>
    std::pair<double, double> density_range(
      const typename FluidCoefficients<dim>::Values &values)
    {
      const auto [low, high] =
        std::minmax_element(values.density.begin(), values.density.end());
      const auto [low_before, high_before] = std::minmax_element(
        values.previous_density.begin(), values.previous_density.end());
      return {std::min(*low, *low_before), std::max(*high, *high_before)};
    }

    /// The share s of the drag where R > 0 that makes the growth G of the kinetic
    /// energy (from the points with R > 0) no more than the decay D: (1 - s) G <= D.
    double energy_neutral_share(const double growth, const double decay)
    {
      return growth > 0 ? std::max(0.0, 1 - decay / growth) : 0;
    }

    /// Vorticity from the velocity gradient: a scalar in 2D, a vector in 3D.
    template <int dim>
    class VorticityPostprocessor : public DataPostprocessor<dim>
    {
    public:
      void evaluate_vector_field(const DataPostprocessorInputs::Vector<dim> &inputs,
                                 std::vector<Vector<double>> &computed) const override
      {
        for (unsigned int q = 0; q < inputs.solution_gradients.size(); ++q)
          {
            const auto &g = inputs.solution_gradients[q];
            if (dim == 2)
              computed[q](0) = g[1][0] - g[0][1];
            else
              {
                computed[q](0) = g[2][1] - g[1][2];
                computed[q](1) = g[0][2] - g[2][0];
                computed[q](2) = g[1][0] - g[0][1];
              }
          }
      }

      std::vector<std::string> get_names() const override
      {
        return std::vector<std::string>(dim == 2 ? 1 : dim, "vorticity");
      }

      std::vector<DataComponentInterpretation::DataComponentInterpretation>
      get_data_component_interpretation() const override
      {
        return std::vector<DataComponentInterpretation::DataComponentInterpretation>(
          dim == 2 ? 1 : dim,
          dim == 2 ? DataComponentInterpretation::component_is_scalar
                   : DataComponentInterpretation::component_is_part_of_vector);
      }

      UpdateFlags get_needed_update_flags() const override
      {
        return update_gradients;
      }
    };

    /// The owned values of @p from in @p to, a vector of @p op's layout: both hold the
    /// same owned DoFs in the same order.
    template <int dim>
    void copy_to_operator_layout(const MomentumOperator<dim>            &op,
                                 const TrilinosWrappers::MPI::Vector    &from,
                                 typename MomentumOperator<dim>::Vector &to)
    {
      op.initialize_dof_vector(to);
      AssertDimension(from.locally_owned_size(), to.locally_owned_size());
      std::copy(from.begin(), from.end(), to.begin());
    }

    /// @p from in @p to, a vector of @p op's layout with its ghost values, for
    /// MomentumOperator::evaluate().
    template <int dim>
    void copy_to_operator_field(const MomentumOperator<dim>            &op,
                                const TrilinosWrappers::MPI::Vector    &from,
                                typename MomentumOperator<dim>::Vector &to)
    {
      copy_to_operator_layout(op, from, to);
      to.update_ghost_values();
    }

    /// Local DoF index of each (component, scalar base function) of a vector FE_Q.
    template <int dim>
    std::vector<std::array<unsigned int, dim>> component_dofs(
      const FiniteElement<dim> &fe)
    {
      std::vector<std::array<unsigned int, dim>> dofs(
        fe.base_element(0).n_dofs_per_cell());
      for (unsigned int i = 0; i < fe.n_dofs_per_cell(); ++i)
        {
          const auto [component, base] = fe.system_to_component_index(i);
          dofs[base][component]        = i;
        }
      return dofs;
    }

    /// matrix += sum_k left_k right_k^T for an n x n row-major matrix, with the vectors
    /// left_k, right_k stored one after the other; @p upper: only the entries j >= i
    /// (of a symmetric sum). Flat loops that the compiler vectorises: the cell
    /// matrices of Q2 in 3D are the largest part of the momentum assembly. Compiled
    /// also for AVX2 (4 doubles at a time, chosen at load time where the CPU has it),
    /// without FMA, so that every product and sum is rounded as in the plain version.
    __attribute__((target_clones("avx2", "default"))) void add_outer_products(
      const std::size_t n,
      const std::size_t terms,
      const double     *left,
      const double     *right,
      double           *matrix,
      const bool        upper)
    {
      for (std::size_t i = 0; i < n; ++i)
        {
          const std::size_t first = upper ? i : 0;
          double *__restrict row  = matrix + i * n;
          for (std::size_t k = 0; k < terms; ++k)
            {
              const double a                   = left[k * n + i];
              const double *__restrict right_k = right + k * n;
              for (std::size_t j = first; j < n; ++j)
                row[j] += a * right_k[j];
            }
        }
    }

    void check_convergence(const SolverControl &control, const std::string &what)
    {
      AssertThrow(control.last_check() == SolverControl::success,
                  ExcMessage(what + " did not converge in " +
                             std::to_string(control.last_step()) + " iterations"));
    }
  } // namespace

  template <int dim>
  NavierStokesProjection<dim>::NavierStokesProjection(
    const parallel::distributed::Triangulation<dim> &triangulation,
    const Mapping<dim>                              &mapping,
    const FluidParameters                           &parameters,
    const MeshParameters                            &mesh,
    TimerOutput                                     &timer)
      : triangulation(triangulation)
      , mapping(mapping)
      , parameters(parameters)
      , mesh(mesh)
      , timer(timer)
      , communicator(triangulation.get_communicator())
      , velocity_fe(FE_Q<dim>(parameters.velocity_degree), dim)
      , pressure_fe(std::make_unique<FE_Q<dim>>(parameters.velocity_degree - 1))
      , velocity_dofs(triangulation)
      , pressure_dofs(triangulation)
  {
    for (const auto &[id, condition] : mesh.boundaries)
      if (condition.type == BoundaryType::inlet)
        inlet_velocity[id] =
          make_function<dim>(condition.velocity, dim); // checked on input
    pressure_has_dirichlet = mesh.has_boundary_type(BoundaryType::open);
  }

  template <int dim>
  NavierStokesProjection<dim>::~NavierStokesProjection() = default;

  template <int dim>
  void NavierStokesProjection<dim>::set_coefficients(
    std::shared_ptr<const FluidCoefficients<dim>> new_coefficients)
  {
    coefficients = std::move(new_coefficients);
    // Where the density varies the momentum step needs the grad-div term
    // (doc/method.md).
    const bool varying   = !coefficients->uniform_density();
    grad_div_coefficient = parameters.grad_div.value_or(varying ? 0.02 : 0.0);
    // Without clumps the denser phase has no reason to go without the term, which cut
    // the dam-break channel's momentum iterations by a third (doc/method.md).
    grad_div_in_heavy_phase =
      parameters.grad_div_in_heavy_phase.value_or(!coefficients->penalises());
    entropy_viscosity_limit = parameters.entropy_viscosity;
    using Walls             = FluidParameters::NoSlipWalls;
    weak_walls              = parameters.no_slip_walls == Walls::weak ||
                 (parameters.no_slip_walls == Walls::automatic && varying);
    // Where the density varies the mass term dominates the operator. Around clumps the
    // band moves the mesh every few steps and the step changes, so that an AMG
    // hierarchy is rebuilt nearly every step: Jacobi without a matrix took a sixth to a
    // seventh of its time for a settling sphere, in water and in glycerol
    // (doc/method.md).
    using Choice                 = FluidParameters::MomentumPreconditioner;
    momentum_preconditioner_kind = parameters.momentum_preconditioner != Choice::automatic
                                     ? parameters.momentum_preconditioner
                                   : varying || coefficients->penalises()
                                     ? Choice::matrix_free
                                     : Choice::amg;
  }

  template <int dim>
  void NavierStokesProjection<dim>::make_velocity_constraints(const double time)
  {
    velocity_constraints.clear();
    velocity_constraints.reinit(velocity_relevant);
    velocity_constraints.merge(velocity_hanging_constraints);

    std::set<types::boundary_id> slip_ids;
    for (const auto &[id, condition] : mesh.boundaries)
      if (condition.type == BoundaryType::slip ||
          (condition.type == BoundaryType::wall && weak_walls))
        slip_ids.insert(id);
      else if (condition.type == BoundaryType::wall)
        VectorTools::interpolate_boundary_values(mapping,
                                                 velocity_dofs,
                                                 id,
                                                 Functions::ZeroFunction<dim>(dim),
                                                 velocity_constraints);
      else if (condition.type == BoundaryType::inlet)
        {
          inlet_velocity.at(id)->set_time(time);
          VectorTools::interpolate_boundary_values(
            mapping, velocity_dofs, id, *inlet_velocity.at(id), velocity_constraints);
        }
    if (!slip_ids.empty())
      VectorTools::compute_no_normal_flux_constraints(
        velocity_dofs, 0, slip_ids, velocity_constraints, mapping);
    velocity_constraints.close();
  }

  template <int dim>
  void NavierStokesProjection<dim>::setup_dofs()
  {
    TimerOutput::Scope scope(timer, "fluid: setup");
    predictor_current = false;

    velocity_dofs.distribute_dofs(velocity_fe);
    pressure_dofs.distribute_dofs(*pressure_fe);
    velocity_owned = velocity_dofs.locally_owned_dofs();
    pressure_owned = pressure_dofs.locally_owned_dofs();
    DoFTools::extract_locally_relevant_dofs(velocity_dofs, velocity_relevant);
    DoFTools::extract_locally_relevant_dofs(pressure_dofs, pressure_relevant);
    velocity_layout.reinit(velocity_owned, velocity_relevant, communicator);
    pressure_layout.reinit(pressure_owned, pressure_relevant, communicator);

    const auto make_hanging = [&](const DoFHandler<dim>     &dofs,
                                  const IndexSet            &relevant,
                                  AffineConstraints<double> &constraints) {
      constraints.clear();
      constraints.reinit(relevant);
      DoFTools::make_hanging_node_constraints(dofs, constraints);
      for (const auto &[id, condition] : mesh.boundaries)
        if (condition.type == BoundaryType::periodic && id < condition.periodic_partner)
          DoFTools::make_periodicity_constraints(dofs,
                                                 id,
                                                 condition.periodic_partner,
                                                 condition.periodic_direction,
                                                 constraints);
      constraints.close();
    };
    make_hanging(velocity_dofs, velocity_relevant, velocity_hanging_constraints);
    make_hanging(pressure_dofs, pressure_relevant, pressure_constraints);
    make_velocity_constraints(current_time);

    increment_constraints.clear();
    increment_constraints.reinit(pressure_relevant);
    increment_constraints.merge(pressure_constraints);
    if (pressure_has_dirichlet)
      {
        for (const auto &[id, condition] : mesh.boundaries)
          if (condition.type == BoundaryType::open)
            VectorTools::interpolate_boundary_values(mapping,
                                                     pressure_dofs,
                                                     id,
                                                     Functions::ZeroFunction<dim>(),
                                                     increment_constraints);
      }
    else
      {
        // Pure Neumann problem: pin the increment at one unconstrained DoF, chosen on
        // rank 0 and known to every rank that sees it.
        types::global_dof_index pinned = numbers::invalid_dof_index;
        for (const auto i : pressure_owned)
          if (!pressure_constraints.is_constrained(i))
            {
              pinned = i;
              break;
            }
        pinned = Utilities::MPI::min(Utilities::MPI::this_mpi_process(communicator) == 0
                                       ? pinned
                                       : numbers::invalid_dof_index,
                                     communicator);
        if (pressure_relevant.is_element(pinned))
          increment_constraints.add_line(pinned);
      }
    increment_constraints.close();

    const unsigned int rank = Utilities::MPI::this_mpi_process(communicator);
    momentum_preconditioner.reset();
    boundary_markers.clear();
    if (uses_momentum_operator())
      {
        std::set<types::boundary_id> face_term_ids;
        for (const auto &[id, condition] : mesh.boundaries)
          if (condition.type == BoundaryType::open ||
              (condition.type == BoundaryType::wall && weak_walls))
            face_term_ids.insert(id);
        if (!momentum_operator)
          momentum_operator = std::make_unique<MomentumOperator<dim>>();
        momentum_operator->reinit(mapping,
                                  velocity_dofs,
                                  velocity_constraints,
                                  velocity_fe.degree + 1,
                                  face_term_ids);
        momentum_matrix.clear();
        velocity_layout.make_owned(momentum_diagonal);
        owned_velocity_cells = momentum_operator->cells_in_batch_order();
      }
    else
      {
        // The components never couple in the matrix: what couples them is explicit
        // (assemble_momentum()).
        Table<2, DoFTools::Coupling> coupling(dim, dim);
        for (unsigned int c = 0; c < dim; ++c)
          for (unsigned int d = 0; d < dim; ++d)
            coupling[c][d] = c == d ? DoFTools::always : DoFTools::none;
        TrilinosWrappers::SparsityPattern pattern(
          velocity_owned, velocity_owned, velocity_relevant, communicator);
        DoFTools::make_sparsity_pattern(
          velocity_dofs, coupling, pattern, velocity_constraints, false, rank);
        pattern.compress();
        momentum_matrix.reinit(pattern);
        owned_velocity_cells.clear();
        for (const auto &cell : velocity_dofs.active_cell_iterators())
          if (cell->is_locally_owned())
            owned_velocity_cells.push_back(cell);
      }
    const auto make_pressure_matrix = [&](const AffineConstraints<double> &constraints,
                                          TrilinosWrappers::SparseMatrix  &matrix) {
      TrilinosWrappers::SparsityPattern pattern(
        pressure_owned, pressure_owned, pressure_relevant, communicator);
      DoFTools::make_sparsity_pattern(pressure_dofs, pattern, constraints, false, rank);
      pattern.compress();
      matrix.reinit(pattern);
    };
    // One Poisson operator: the constant Laplacian, or where the density varies the
    // one assembled with each step's density.
    if (coefficients->uniform_density())
      make_pressure_matrix(increment_constraints, pressure_laplace);
    else
      {
        pressure_laplace.clear();
        make_pressure_matrix(increment_constraints, density_laplace);
      }
    make_pressure_matrix(pressure_constraints, pressure_mass);

    for (Vector *owned : {&velocity_new,
                          &velocity_old,
                          &velocity_older,
                          &velocity_rate,
                          &extrapolated_velocity,
                          &initial_guess,
                          &momentum_rhs})
      velocity_layout.make_owned(*owned);
    for (Vector *ghosted : {&velocity_old_ghosted,
                            &velocity_older_ghosted,
                            &velocity_rate_ghosted,
                            &extrapolated_velocity_ghosted,
                            &velocity_history_ghosted})
      velocity_layout.make_ghosted(*ghosted);
    for (Vector *owned : {&pressure_old,
                          &increment_old,
                          &increment_older,
                          &divergence_rhs,
                          &rotational_rhs,
                          &unit_integrals})
      pressure_layout.make_owned(*owned);
    for (Vector *ghosted :
         {&pressure_old_ghosted, &increment_old_ghosted, &increment_older_ghosted})
      pressure_layout.make_ghosted(*ghosted);

    domain_volume = GridTools::volume(triangulation, mapping);
    assemble_pressure_operators();
  }

  template <int dim>
  void NavierStokesProjection<dim>::assemble_pressure_operators()
  {
    const QGauss<dim>                    quadrature(pressure_fe->degree + 1);
    FEValues<dim>                        fe_values(mapping,
                            *pressure_fe,
                            quadrature,
                            update_values | update_gradients | update_JxW_values);
    const unsigned int                   n_dofs = pressure_fe->n_dofs_per_cell();
    FullMatrix<double>                   laplace(n_dofs, n_dofs), mass(n_dofs, n_dofs);
    dealii::Vector<double>               units(n_dofs);
    std::vector<types::global_dof_index> dof_indices(n_dofs);
    // Where the density varies the Poisson operator is density_laplace instead,
    // assembled with the divergence at each step.
    const bool constant_laplacian = coefficients->uniform_density();

    if (constant_laplacian)
      pressure_laplace = 0;
    pressure_mass  = 0;
    unit_integrals = 0;
    for (const auto &cell : pressure_dofs.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fe_values.reinit(cell);
          laplace = 0;
          mass    = 0;
          units   = 0;
          for (const unsigned int q : fe_values.quadrature_point_indices())
            for (unsigned int i = 0; i < n_dofs; ++i)
              {
                const double phi_i = fe_values.shape_value(i, q) * fe_values.JxW(q);
                units(i) += phi_i;
                for (unsigned int j = 0; j < n_dofs; ++j)
                  {
                    if (constant_laplacian)
                      laplace(i, j) += fe_values.shape_grad(i, q) *
                                       fe_values.shape_grad(j, q) * fe_values.JxW(q);
                    mass(i, j) += phi_i * fe_values.shape_value(j, q);
                  }
              }
          cell->get_dof_indices(dof_indices);
          if (constant_laplacian)
            increment_constraints.distribute_local_to_global(
              laplace, units, dof_indices, pressure_laplace, unit_integrals);
          else
            increment_constraints.distribute_local_to_global(
              units, dof_indices, unit_integrals);
          pressure_constraints.distribute_local_to_global(
            mass, dof_indices, pressure_mass);
        }
    pressure_mass.compress(VectorOperation::add);
    unit_integrals.compress(VectorOperation::add);
    if (constant_laplacian)
      {
        pressure_laplace.compress(VectorOperation::add);
        laplace_preconditioner.initialize(pressure_laplace, poisson_amg_data());
      }
    mass_preconditioner.initialize(pressure_mass);
  }

  template <int dim>
  TrilinosWrappers::PreconditionAMG::AdditionalData
  NavierStokesProjection<dim>::poisson_amg_data() const
  {
    TrilinosWrappers::PreconditionAMG::AdditionalData amg;
    amg.elliptic              = true;
    amg.higher_order_elements = pressure_fe->degree > 1;
    amg.smoother_sweeps       = 2;
    amg.aggregation_threshold = 0.02;
    return amg;
  }

  template <int dim>
  void NavierStokesProjection<dim>::set_initial_conditions(const Function<dim> &velocity,
                                                           const Function<dim> &pressure,
                                                           const double         time)
  {
    current_time = time;
    make_velocity_constraints(time);
    VectorTools::interpolate(mapping, velocity_dofs, velocity, velocity_old);
    velocity_layout.distribute(velocity_hanging_constraints, velocity_old);
    velocity_older = velocity_old;
    velocity_rate  = 0;
    VectorTools::interpolate(mapping, pressure_dofs, pressure, pressure_old);
    pressure_layout.distribute(pressure_constraints, pressure_old);
    increment_old       = 0;
    increment_older     = 0;
    steps_taken         = 0;
    previous_dt         = 0;
    increment_scale     = 0;
    old_increment_scale = 0;
    domain_drag_share   = 0;
    update_ghosts();
    velocity_new = velocity_old;
    assemble_divergence(0, false);
  }

  template <int dim>
  void NavierStokesProjection<dim>::update_ghosts()
  {
    // What is read every step; the rest of the time levels get their ghosts only for
    // a transfer (ghosted_time_levels()).
    velocity_layout.copy_with_ghosts(velocity_old, velocity_values);
    velocity_layout.copy_with_ghosts(velocity_rate, velocity_rate_ghosted);
    pressure_layout.copy_with_ghosts(pressure_old, pressure_old_ghosted);
    // The assembly with a matrix reads u^(n-1) for the entropy viscosity.
    if (!uses_momentum_operator())
      velocity_layout.copy_with_ghosts(velocity_older, velocity_older_ghosted);
  }

  template <int dim>
  typename NavierStokesProjection<dim>::StepStatistics
  NavierStokesProjection<dim>::advance(const double new_time, const double dt)
  {
    Assert(coefficients, ExcMessage("set_coefficients() must come first"));
    StepStatistics statistics;

    // BDF coefficients a0 u^(n+1) + a1 u^n + a2 u^(n-1) for a step ratio omega.
    double     a0 = 1, a1 = -1, a2 = 0, extrapolation = 0;
    const bool second_order = coefficients->uniform_density() || momentum_balances_mass();
    if (steps_taken > 0 && second_order)
      {
        const double omega = dt / previous_dt;
        a0                 = (1 + 2 * omega) / (1 + omega);
        a1                 = -(1 + omega);
        a2                 = omega * omega / (1 + omega);
        extrapolation      = omega;
      }

    // The linear extrapolation (1 + omega) u^n - omega u^(n-1) starts the momentum
    // solve; it is u* where the scheme is BDF2, else u* = u^n. History term
    // -(a1 u^n + a2 u^(n-1)) / dt.
    initial_guess = velocity_old;
    if (steps_taken > 0)
      initial_guess.sadd(1 + dt / previous_dt, -dt / previous_dt, velocity_older);
    extrapolated_velocity = extrapolation > 0 ? initial_guess : velocity_old;
    velocity_layout.copy_with_ghosts(extrapolated_velocity,
                                     extrapolated_velocity_ghosted);
    velocity_rate = velocity_old;
    velocity_rate.sadd(-a1 / dt, -a2 / dt, velocity_older);
    // The matrix-free assembly reads the history from the operator's layout.
    if (!uses_momentum_operator())
      velocity_layout.copy_with_ghosts(velocity_rate, velocity_history_ghosted);

    // p# = p^n + the pressure gradients that the BDF history of the projected
    // velocity would have carried: -(a1 / dt) dt_n/a0_n phi^n - (a2 / dt) ... phi^(n-1).
    {
      Vector predictor = pressure_old;
      predictor.add(-a1 / dt * increment_scale, increment_old);
      predictor.add(-a2 / dt * old_increment_scale, increment_older);
      pressure_layout.copy_with_ghosts(predictor, pressure_predictor_values);
    }

    statistics.drag_share = domain_drag_share;
    {
      TimerOutput::Scope scope(timer, "fluid: assemble momentum");
      // Only inlet values change with time; the rest is rebuilt with the mesh.
      if (!inlet_velocity.empty())
        make_velocity_constraints(new_time);
      assemble_momentum(new_time, a0 / dt, 1 / dt);
    }
    {
      TimerOutput::Scope scope(timer, "fluid: solve momentum");
      statistics.momentum_iterations = solve_momentum(a0 / dt);
    }

    // Pressure increment: -lap phi = -(a0 chi / dt) div u.
    Vector increment;
    pressure_layout.make_owned(increment);
    {
      TimerOutput::Scope scope(timer, "fluid: pressure");
      assemble_divergence(-a0 * coefficients->reference_density() / dt);
      const bool variable_density = !coefficients->uniform_density();
      if (variable_density)
        {
          TimerOutput::Scope setup(timer, "fluid: pressure preconditioner setup");
          density_laplace_preconditioner.initialize(density_laplace, poisson_amg_data());
        }
      SolverControl control(parameters.max_linear_iterations,
                            parameters.linear_tolerance * divergence_rhs.l2_norm());
      if (divergence_rhs.l2_norm() > 0)
        {
          SolverCG<Vector> cg(control);
          if (variable_density)
            cg.solve(
              density_laplace, increment, divergence_rhs, density_laplace_preconditioner);
          else
            cg.solve(pressure_laplace, increment, divergence_rhs, laplace_preconditioner);
          check_convergence(control, "the pressure Poisson solve");
          statistics.pressure_iterations = control.last_step();
        }
      pressure_layout.distribute(increment_constraints, increment);
    }

    // p^(n+1) = p^n + phi [- Pi(mu div u)].
    {
      TimerOutput::Scope scope(timer, "fluid: projection");
      pressure_old += increment;
      if (parameters.rotational && rotational_rhs.l2_norm() > 0)
        {
          Vector correction;
          pressure_layout.make_owned(correction);
          SolverControl    control(parameters.max_linear_iterations,
                                parameters.linear_tolerance * rotational_rhs.l2_norm());
          SolverCG<Vector> cg(control);
          cg.solve(pressure_mass, correction, rotational_rhs, mass_preconditioner);
          check_convergence(control, "the rotational correction");
          pressure_layout.distribute(pressure_constraints, correction);
          pressure_old -= correction;
          statistics.projection_iterations = control.last_step();
        }
    }

    {
      Vector change = velocity_new;
      change -= velocity_old;
      const double size               = velocity_new.l2_norm();
      current_diagnostics.change_rate = size > 0 ? change.l2_norm() / (dt * size) : 0;
    }

    // Shift the time levels.
    velocity_rate = velocity_new;
    velocity_rate.sadd(a0 / dt, a1 / dt, velocity_old);
    velocity_rate.add(a2 / dt, velocity_older);
    velocity_older      = velocity_old;
    velocity_old        = velocity_new;
    increment_older     = increment_old;
    increment_old       = increment;
    old_increment_scale = increment_scale;
    increment_scale     = dt / a0;
    previous_dt         = dt;
    current_time        = new_time;
    ++steps_taken;
    predictor_current = true;
    update_ghosts();
    return statistics;
  }

  template <int dim>
  void NavierStokesProjection<dim>::assemble_momentum(const double time,
                                                      const double mass_coefficient,
                                                      const double step_rate)
  {
    const QGauss<dim>     quadrature(velocity_fe.degree + 1);
    const QGauss<dim - 1> face_quadrature(velocity_fe.degree + 1);
    // FEValues of the vector element copies the shape functions into each component
    // at every cell: it only reads the velocities where there is no operator (below).
    // The shape functions come from the scalar element, the same for each component.
    FEValues<dim> fe_values(
      mapping, velocity_fe, quadrature, update_values | update_gradients);
    // Without a matrix the operator integrates (MomentumOperator::integrate() and
    // add_cell_diagonal()): the scalar shape functions are needed with a matrix only.
    const bool    without_matrix = uses_momentum_operator();
    FEValues<dim> base_values(
      mapping,
      velocity_fe.base_element(0),
      quadrature,
      (without_matrix ? update_default : update_values | update_gradients) |
        update_JxW_values | update_quadrature_points);
    FEValues<dim>     pressure_values(mapping, *pressure_fe, quadrature, update_values);
    FEFaceValues<dim> face_values(mapping,
                                  velocity_fe,
                                  face_quadrature,
                                  update_values | update_normal_vectors |
                                    update_JxW_values | update_quadrature_points);
    // The weak walls' terms need the scalar shape functions only.
    FEFaceValues<dim> wall_values(mapping,
                                  velocity_fe.base_element(0),
                                  face_quadrature,
                                  update_values | update_normal_vectors |
                                    update_JxW_values | update_quadrature_points |
                                    update_gradients);

    const FEValuesExtractors::Vector velocities(0);
    const auto                       dofs_of = component_dofs(velocity_fe);
    const unsigned int               n_base  = dofs_of.size();
    const unsigned int               n_dofs  = velocity_fe.n_dofs_per_cell();
    const unsigned int               n_q     = quadrature.size();

    FullMatrix<double>                   scalar_matrix(n_base, n_base);
    FullMatrix<double>                   local_matrix(n_dofs, n_dofs);
    dealii::Vector<double>               local_rhs(n_dofs);
    std::vector<types::global_dof_index> dof_indices(n_dofs);
    std::vector<Tensor<1, dim>>          advecting(n_q), history(n_q);
    std::vector<double>                  advecting_divergence(n_q), predictor(n_q);
    std::vector<double>                  phi(n_base);
    std::vector<Tensor<1, dim>>          grad_phi(n_base);
    // The symmetric part of the scalar cell matrix at one point is a sum of outer
    // products, mass and viscosity: sum_k left_k right_k^T; the convection is one more.
    constexpr unsigned int n_terms = 1 + dim;
    std::vector<double>    left(n_terms * n_base), right(n_terms * n_base);
    std::vector<double>    advection(n_base), penalty_left(n_base);
    std::vector<double>    face_phi(n_base), normal_derivative(n_base);
    FullMatrix<double> symmetric_part(n_base, n_base), convective_part(n_base, n_base);
    std::vector<Tensor<1, dim>>             face_advecting(face_quadrature.size());
    typename FluidCoefficients<dim>::Values values, face_coefficients;

    // The face quadratures in the cell's reference coordinates, for the coefficients.
    std::vector<Quadrature<dim>> face_points;
    for (const unsigned int f : GeometryInfo<dim>::face_indices())
      face_points.push_back(QProjector<dim>::project_to_face(
        ReferenceCells::get_hypercube<dim>(), face_quadrature, f));

    const bool full_stress      = !coefficients->uniform_viscosity();
    const bool variable_density = !coefficients->uniform_density();
    // What couples the velocity components, the transpose part of mu (grad u + grad
    // u^T) and the grad-div penalty, is lagged to u^n, so that the matrix holds no
    // coupling between components: a third of the entries of the coupled matrix, and
    // a cheaper preconditioner (doc/method.md, "Momentum step").
    // The convection: rho u*.grad u . v, or its skew-symmetric form where the density
    // varies (below).
    const double forward = variable_density ? 0.5 : 1, backward = 1 - forward;
    // With a continuous density the mass balance at the points decides the drag of the
    // energy-consistent form (below).
    const bool balances_mass = momentum_balances_mass();
    // The surface's band: the cells across which, or over whose step, the density
    // changes by more than interface_density_change of the phases' jump. Outside it,
    // the denser phase: above the mean of the two densities.
    const double band_tolerance =
      interface_density_change * coefficients->density_contrast();
    const double heavy_density =
      coefficients->reference_density() + 0.5 * coefficients->density_contrast();
    const DragLimit drag_limit =
      balances_mass ? coefficients->drag_limit() : DragLimit::none;
    double                              domain_growth = 0, domain_decay = 0;
    std::vector<double>                 mass_residual(n_q), transport_divergence(n_q);
    const bool                          grad_div        = grad_div_coefficient > 0;
    const bool                          lagged_coupling = full_stress || grad_div;
    std::array<FullMatrix<double>, dim> directional_penalty;
    for (auto &matrix : directional_penalty)
      matrix.reinit(grad_div ? n_base : 0, grad_div ? n_base : 0);

    // Without a matrix, the coefficients at the points go to momentum_operator, and
    // the cell's diagonal to momentum_diagonal: the operator's cell terms and, per
    // scalar shape function, the face terms assembled here.
    std::vector<double> point_reaction(n_q), point_viscosity(n_q), point_grad_div(n_q);
    std::vector<Tensor<1, dim>> point_convection(n_q);
    std::vector<double>         face_penalty(face_quadrature.size()),
      face_viscosity(face_quadrature.size());
    std::vector<double>    base_diagonal(n_base);
    dealii::Vector<double> local_diagonal(n_dofs), volume_terms(n_dofs);
    // The right-hand side's volume terms at the points, integrated by the operator:
    // per volume, tested with v and with grad v.
    std::vector<Tensor<1, dim>> point_force(n_q);
    std::vector<Tensor<2, dim>> point_stress(n_q);

    // Entropy viscosity (Guermond, Pasquetti & Popov 2011) from the residual of the
    // kinetic energy equation dE/dt + u.grad E, E = |u|^2/2, over the last step: large
    // where the flow is under-resolved, of the order of the truncation error elsewhere.
    std::vector<Tensor<1, dim>> now(n_q), before(n_q);
    std::vector<Tensor<2, dim>> now_gradient(n_q); // of u^n, also for the lagged terms
    const double                energy_scale =
      current_diagnostics.max_speed * current_diagnostics.max_speed;
    const auto entropy_viscosity = [&](const double node_spacing) {
      double speed = 0, residual = 0;
      for (unsigned int q = 0; q < n_q; ++q)
        speed = std::max(speed, advecting[q].norm());
      const double limit = entropy_viscosity_limit * node_spacing * speed;
      if (previous_dt == 0 || energy_scale == 0)
        return 0.0;
      for (unsigned int q = 0; q < n_q; ++q)
        {
          const Tensor<1, dim> energy_gradient = transpose(now_gradient[q]) * now[q];
          residual =
            std::max(residual,
                     std::abs(0.5 * (now[q].norm_square() - before[q].norm_square()) /
                                previous_dt +
                              now[q] * energy_gradient));
        }
      return std::min(limit,
                      parameters.entropy_residual * node_spacing * node_spacing *
                        residual / energy_scale);
    };

    // The velocities at the points: without a matrix from the operator (vectors of
    // its layout, read by local index), else by FEValues of the vector element.
    const bool needs_old_gradient = lagged_coupling || entropy_viscosity_limit > 0;
    typename MomentumOperator<dim>::Vector extrapolated_field, history_field, old_field,
      older_field;
    std::vector<Tensor<2, dim>> advecting_gradient(n_q);
    if (without_matrix)
      {
        momentum_operator->set_convection_split(forward);
        copy_to_operator_field(
          *momentum_operator, extrapolated_velocity, extrapolated_field);
        copy_to_operator_field(*momentum_operator, velocity_rate, history_field);
        if (needs_old_gradient)
          copy_to_operator_field(*momentum_operator, velocity_old, old_field);
        if (entropy_viscosity_limit > 0)
          copy_to_operator_field(*momentum_operator, velocity_older, older_field);
      }
    else
      momentum_matrix = 0;
    const auto read_velocities = [&](const auto &cell) {
      if (without_matrix)
        {
          momentum_operator->evaluate(
            cell, extrapolated_field, advecting.data(), advecting_gradient.data());
          for (unsigned int q = 0; q < n_q; ++q)
            advecting_divergence[q] = trace(advecting_gradient[q]);
          momentum_operator->evaluate(cell, history_field, history.data(), nullptr);
          if (needs_old_gradient)
            momentum_operator->evaluate(cell, old_field, now.data(), now_gradient.data());
          if (entropy_viscosity_limit > 0)
            momentum_operator->evaluate(cell, older_field, before.data(), nullptr);
          return;
        }
      fe_values.reinit(cell);
      fe_values[velocities].get_function_values(extrapolated_velocity_ghosted, advecting);
      fe_values[velocities].get_function_divergences(extrapolated_velocity_ghosted,
                                                     advecting_divergence);
      fe_values[velocities].get_function_values(velocity_history_ghosted, history);
      if (needs_old_gradient)
        fe_values[velocities].get_function_gradients(velocity_values, now_gradient);
      if (entropy_viscosity_limit > 0)
        {
          fe_values[velocities].get_function_values(velocity_values, now);
          fe_values[velocities].get_function_values(velocity_older_ghosted, before);
        }
    };

    // The sums over the cells, with their off-process entries (VectorLayout).
    VectorLayout::RelevantVector rhs_sum, diagonal_sum;
    velocity_layout.make_relevant(rhs_sum);
    if (without_matrix)
      velocity_layout.make_relevant(diagonal_sum);
    // In the operator's batch order, each batch's velocities evaluated once.
    std::optional<typename MomentumOperator<dim>::Sweep> sweep;
    if (without_matrix)
      sweep.emplace(*momentum_operator);
    for (const auto &cell : owned_velocity_cells)
      {
        base_values.reinit(typename Triangulation<dim>::active_cell_iterator(cell));
        pressure_values.reinit(typename DoFHandler<dim>::active_cell_iterator(
          &triangulation, cell->level(), cell->index(), &pressure_dofs));
        read_velocities(cell);
        pressure_values.get_function_values(pressure_predictor_values, predictor);
        coefficients->evaluate(
          cell, quadrature, base_values.get_quadrature_points(), time, values);
        const double h = cell->minimum_vertex_distance();
        const double artificial_viscosity =
          entropy_viscosity_limit > 0 ? entropy_viscosity(h / velocity_fe.degree) : 0;
        local_rhs = 0;
        if (without_matrix)
          std::fill(base_diagonal.begin(), base_diagonal.end(), 0.0);
        else
          {
            symmetric_part  = 0;
            convective_part = 0;
            for (auto &matrix : directional_penalty)
              matrix = 0;
          }
        const auto [lowest_density, highest_density] =
          variable_density ? density_range<dim>(values) : std::pair(0.0, 0.0);
        const bool in_band = highest_density - lowest_density > band_tolerance;
        // Where the density varies the grad-div term acts in the band, where the
        // pressure has its kink, and in the lighter phase, where the Taylor-Hood
        // velocity's error from the pressure's is largest (it scales with 1/rho)
        // and without it the air by the surface reached twice the speeds. In the
        // denser phase it resisted the momentum velocity's divergence round
        // penalised clumps and held a sphere in water at Re 100 back by 1.5 %
        // (doc/method.md).
        const bool heavy =
          variable_density && !in_band && highest_density > heavy_density;
        const double cell_grad_div =
          grad_div_in_heavy_phase || !heavy ? grad_div_coefficient : 0.0;
        // The mass balance R = (rho^(n+1) - rho^n) / dt + div(rho_m u*) at the points.
        // The energy-consistent form (below) is the advective form plus a drag
        // R/2 u^(n+1); the advective form, here with the BDF2 difference,
        // rho^n (a0 u^(n+1) + a1 u^n + a2 u^(n-1))/dt + rho_m u*.grad u^(n+1),
        // lets the kinetic energy grow by about (R |u^(n+1)|^2, 1)/2. The drag is
        // kept, on the points where R > 0, in the share s that makes the cell's
        // growth with u* in place of u^(n+1) no more than zero:
        // (R - s max(R, 0), |u*|^2)_K <= 0. The convection is assembled in the skew
        // form less div(rho_m u*)/2 rather than as the advective form itself, so that
        // the energy balance holds at the quadrature points exactly, as the sums
        // above see it. s per cell holds back a surge front, where R > 0 in a layer
        // one cell wide, by a force per area of order rho |u|^2 that does not vanish
        // with h; the share of the whole domain does not (doc/method.md). rho^n on
        // the BDF2 difference is one order short where the density changes in the
        // step, within the interface's band; everywhere else the step is BDF2.
        // Outside the band the whole drag R/2 u acts, of either sign: the form is then
        // the skew-symmetric convection of a uniform fluid, neutral at each point.
        // Limited there too, a cell where the momentum velocity converges (R < 0
        // outweighing R > 0) lost energy to the missing drag: round a penalised
        // sphere in water at Re 100, 2 % of its speed (doc/method.md).
        const bool whole_drag = balances_mass && !in_band;
        double     drag_share = 0;
        if (balances_mass)
          {
            double growth = 0, decay = 0;
            for (unsigned int q = 0; q < n_q; ++q)
              {
                transport_divergence[q] =
                  advecting[q] * values.density_gradient[q] +
                  0.5 * (values.density[q] + values.previous_density[q]) *
                    advecting_divergence[q];
                mass_residual[q] =
                  (values.density[q] - values.previous_density[q]) * step_rate +
                  transport_divergence[q];
                if (whole_drag)
                  continue;
                const double rate =
                  mass_residual[q] * advecting[q].norm_square() * base_values.JxW(q);
                (rate > 0 ? growth : decay) += std::abs(rate);
              }
            if (drag_limit == DragLimit::cell)
              drag_share = energy_neutral_share(growth, decay);
            else if (drag_limit == DragLimit::domain)
              {
                drag_share = domain_drag_share;
                domain_growth += growth;
                domain_decay += decay;
              }
          }
        for (unsigned int q = 0; q < n_q; ++q)
          {
            if (!without_matrix)
              for (unsigned int b = 0; b < n_base; ++b)
                {
                  phi[b]      = base_values.shape_value(b, q);
                  grad_phi[b] = base_values.shape_grad(b, q);
                }
            const double rho = values.density[q];
            const double JxW = base_values.JxW(q);
            // With the full stress a share theta of mu grad u is implicit twice over
            // and lagged once (below), theta = min(1, nu dt / h_n^2), h_n the node
            // spacing: where the viscous term is stiff.
            const double node_spacing = h / velocity_fe.degree;
            const double theta        = full_stress
                                          ? std::min(1.0,
                                              values.viscosity[q] / rho /
                                                (step_rate * node_spacing * node_spacing))
                                          : 0;
            const double mu =
              (1 + theta) * values.viscosity[q] + rho * artificial_viscosity;
            const double mu_JxW = mu * JxW;
            // A varying density takes the form of Guermond & Quartapelle (2000), first
            // order: the mass rho_m = (rho^n + rho^(n+1)) / 2 on u^(n+1) against rho^n
            // on u^n, and the skew-symmetric convection rho_m/2 (u*.grad u . v -
            // u*.grad v . u), so that a cell whose density grows does not gain kinetic
            // energy from nowhere. rho_m in the convection is the density the fluxes
            // of alpha_1 (Heun's two stages) carried: with cell densities and
            // rho^(n+1) the jump of rho that the skew form holds on faces sits one
            // cell ahead of the water and pushes the air there. With a continuous
            // density the form's drag is limited and the step is BDF2, as above
            // (doc/method.md).
            const double mass =
              variable_density ? 0.5 * (rho + values.previous_density[q]) : rho;
            const Tensor<1, dim> transport  = mass * advecting[q];
            const Tensor<1, dim> convection = transport * JxW;
            // With the domain's share, a point where the form without drag would more
            // than double its kinetic energy in the step, dt R > rho_m (air next to
            // the surface), keeps the drag beyond that.
            const double point_share =
              drag_limit == DragLimit::domain && mass_residual[q] > 0
                ? std::max(drag_share, 1 - mass * step_rate / mass_residual[q])
                : drag_share;
            const double drag = whole_drag
                                  ? mass_residual[q]
                                  : point_share * std::max(mass_residual[q], 0.0);
            const double time_and_drag =
              balances_mass
                ? values.previous_density[q] * mass_coefficient +
                    0.5 * (drag - transport_divergence[q])
                : mass * mass_coefficient +
                    (variable_density ? 0 : 0.5 * rho * advecting_divergence[q]);
            const double reaction_density = time_and_drag + values.penalty[q];
            const double reaction         = reaction_density * JxW;
            // The grad-div penalty g(u, v) = gamma (div u, div v), gamma = c rho h^2
            // a0/dt, as D(u^(n+1), v) - (D - g)(u^n, v) with the part that does not
            // couple the components, D(u, v) = gamma dim sum_c (d_c u_c, d_c v_c):
            // D - g >= 0 (Cauchy-Schwarz) keeps the lag stable.
            const double gamma_density = cell_grad_div * mass * mass_coefficient * h * h;
            const double gamma         = gamma_density * JxW;
            if (without_matrix)
              {
                point_reaction[q]   = reaction_density;
                point_viscosity[q]  = mu;
                point_convection[q] = transport;
                point_grad_div[q]   = gamma_density * dim;
              }
            else
              {
                // reaction phi_i phi_j + mu grad phi_i . grad phi_j (symmetric), and
                // phi_i (c . grad phi_j), which enters as forward P_ij - backward P_ji.
                for (unsigned int b = 0; b < n_base; ++b)
                  {
                    advection[b] = convection * grad_phi[b];
                    left[b]      = reaction * phi[b];
                    right[b]     = phi[b];
                    for (unsigned int d = 0; d < dim; ++d)
                      {
                        left[(1 + d) * n_base + b]  = mu_JxW * grad_phi[b][d];
                        right[(1 + d) * n_base + b] = grad_phi[b][d];
                      }
                  }
                add_outer_products(n_base,
                                   n_terms,
                                   left.data(),
                                   right.data(),
                                   &symmetric_part(0, 0),
                                   true);
                add_outer_products(
                  n_base, 1, phi.data(), advection.data(), &convective_part(0, 0), false);
                if (grad_div)
                  for (unsigned int c = 0; c < dim; ++c)
                    {
                      for (unsigned int b = 0; b < n_base; ++b)
                        penalty_left[b] = gamma * dim * grad_phi[b][c];
                      add_outer_products(n_base,
                                         1,
                                         penalty_left.data(),
                                         &right[(1 + c) * n_base],
                                         &directional_penalty[c](0, 0),
                                         true);
                    }
              }

            const double history_density =
              variable_density ? values.previous_density[q] : rho;
            const Tensor<1, dim> force = history_density * history[q] +
                                         values.body_force[q] +
                                         values.penalty[q] * values.penalty_velocity[q];
            // Tested with grad v: the pressure predictor and, lagged, (mu (theta grad
            // u - grad u^T), grad v) and (D - g)(u^n, v) per test component. With A =
            // (mu grad u, grad v) and B its transpose part, the step holds (1 + theta)
            // A u^(n+1) - (theta A - B) u^n: lagging B alone left u^(n+1) = -(B/A) u^n
            // for the modes where B = A at steps far above h^2/nu, which grew into a
            // checkerboard of 1 m/s in glycerol around a settling sphere (dt 4e-3 s,
            // h^2/nu 3e-4 s); the factor (theta A - B)/((1 + theta) A) stays within
            // (-1, 1] (Douglas & Dupont 1970). The lag costs theta A (u^(n+1) - u^n),
            // first order: theta = 1 slowed a sphere at Re 100 in a box of water by 1.1
            // %.
            Tensor<2, dim> stress;
            for (unsigned int c = 0; c < dim; ++c)
              stress[c][c] = predictor[q];
            if (lagged_coupling)
              {
                const Tensor<2, dim> &gradient = now_gradient[q];
                if (full_stress)
                  stress +=
                    values.viscosity[q] * (theta * gradient - transpose(gradient));
                const double divergence = trace(gradient);
                for (unsigned int c = 0; c < dim; ++c)
                  stress[c][c] += gamma_density * (dim * gradient[c][c] - divergence);
              }
            if (without_matrix)
              {
                point_force[q]  = force;
                point_stress[q] = stress;
              }
            else
              for (unsigned int b = 0; b < n_base; ++b)
                {
                  const Tensor<1, dim> traction = stress * grad_phi[b];
                  for (unsigned int c = 0; c < dim; ++c)
                    local_rhs(dofs_of[b][c]) += (force[c] * phi[b] + traction[c]) * JxW;
                }
          }
        if (!without_matrix)
          for (unsigned int i = 0; i < n_base; ++i)
            for (unsigned int j = 0; j < n_base; ++j)
              scalar_matrix(i, j) = symmetric_part(std::min(i, j), std::max(i, j)) +
                                    forward * convective_part(i, j) -
                                    backward * convective_part(j, i);

        // Weak walls (Nitsche): -(mu d_n u, v) - (mu d_n v, u) + (C k^2 mu / h) (u, v)
        // on each component; the normal one is constrained to zero as well.
        if (weak_walls)
          for (const auto f : cell->face_indices())
            if (cell->at_boundary(f) &&
                mesh.boundaries.at(cell->face(f)->boundary_id()).type ==
                  BoundaryType::wall)
              {
                wall_values.reinit(
                  typename Triangulation<dim>::active_cell_iterator(cell), f);
                coefficients->evaluate(cell,
                                       face_points[f],
                                       wall_values.get_quadrature_points(),
                                       time,
                                       face_coefficients);
                const double normal_size =
                  cell->extent_in_direction(GeometryInfo<dim>::unit_normal_direction[f]);
                const double degree = velocity_fe.degree;
                for (const unsigned int q : wall_values.quadrature_point_indices())
                  {
                    // The fluid's viscosity only: the artificial one is there
                    // to damp grid-scale noise in the volume, and at the wall it
                    // would add its own wall drag (rho nu_E through the penalty)
                    // and hold back a surge; its traction there is left free.
                    const double mu  = face_coefficients.viscosity[q];
                    const double JxW = wall_values.JxW(q);
                    const double penalty =
                      parameters.wall_penalty * degree * degree * mu / normal_size;
                    const Tensor<1, dim> normal = wall_values.normal_vector(q);
                    for (unsigned int b = 0; b < n_base; ++b)
                      {
                        face_phi[b]          = wall_values.shape_value(b, q);
                        normal_derivative[b] = wall_values.shape_grad(b, q) * normal;
                      }
                    if (without_matrix)
                      {
                        face_penalty[q]   = penalty;
                        face_viscosity[q] = mu;
                        for (unsigned int b = 0; b < n_base; ++b)
                          base_diagonal[b] +=
                            (penalty * face_phi[b] - 2 * mu * normal_derivative[b]) *
                            face_phi[b] * JxW;
                      }
                    else
                      for (unsigned int b = 0; b < n_base; ++b)
                        for (unsigned int j = 0; j < n_base; ++j)
                          scalar_matrix(b, j) +=
                            (penalty * face_phi[b] * face_phi[j] -
                             mu * (normal_derivative[j] * face_phi[b] +
                                   normal_derivative[b] * face_phi[j])) *
                            JxW;
                  }
                if (without_matrix)
                  momentum_operator->set_face(
                    cell, f, face_penalty.data(), face_viscosity.data());
              }

        // Open boundaries: the prescribed pressure as a normal traction, and the
        // inflow part of the convective flux made dissipative (backflow stability).
        for (const auto f : cell->face_indices())
          if (cell->at_boundary(f) &&
              mesh.boundaries.at(cell->face(f)->boundary_id()).type == BoundaryType::open)
            {
              const auto &condition = mesh.boundaries.at(cell->face(f)->boundary_id());
              face_values.reinit(cell, f);
              face_values[velocities].get_function_values(extrapolated_velocity_ghosted,
                                                          face_advecting);
              coefficients->evaluate(cell,
                                     face_points[f],
                                     face_values.get_quadrature_points(),
                                     time,
                                     face_coefficients);
              for (const unsigned int q : face_values.quadrature_point_indices())
                {
                  const Tensor<1, dim> normal = face_values.normal_vector(q);
                  const double         rho    = face_coefficients.density[q];
                  const double         flux   = face_advecting[q] * normal;
                  const double         inflow = std::max(0.0, -flux);
                  const double         pressure =
                    condition.total_pressure -
                    (flux < 0 ? 0.5 * rho * face_advecting[q].norm_square() : 0.0);
                  const double JxW = face_values.JxW(q);
                  // The skew form's boundary term rho/2 (u*.n) adds to it.
                  const double boundary_flux =
                    variable_density ? 0.5 * rho * (inflow + flux) : 0.5 * rho * inflow;
                  face_penalty[q]   = boundary_flux;
                  face_viscosity[q] = 0;
                  for (unsigned int b = 0; b < n_base; ++b)
                    {
                      const double phi_b = face_values.shape_value(dofs_of[b][0], q);
                      for (unsigned int c = 0; c < dim; ++c)
                        local_rhs(dofs_of[b][c]) -= pressure * normal[c] * phi_b * JxW;
                      if (without_matrix)
                        base_diagonal[b] += boundary_flux * phi_b * phi_b * JxW;
                      else
                        for (unsigned int j = 0; j < n_base; ++j)
                          scalar_matrix(b, j) +=
                            boundary_flux * phi_b *
                            face_values.shape_value(dofs_of[j][0], q) * JxW;
                    }
                }
              if (without_matrix)
                momentum_operator->set_face(
                  cell, f, face_penalty.data(), face_viscosity.data());
            }

        cell->get_dof_indices(dof_indices);
        if (without_matrix)
          {
            momentum_operator->set_cell(cell,
                                        point_reaction.data(),
                                        point_viscosity.data(),
                                        point_convection.data(),
                                        point_grad_div.data());
            for (unsigned int b = 0; b < n_base; ++b)
              for (unsigned int c = 0; c < dim; ++c)
                local_diagonal(dofs_of[b][c]) = base_diagonal[b];
            momentum_operator->add_cell_diagonal(cell, local_diagonal.data());
            // The face terms are in local_rhs already.
            momentum_operator->integrate(
              cell, point_force.data(), point_stress.data(), volume_terms.data());
            local_rhs += volume_terms;
            velocity_constraints.distribute_local_to_global(
              local_rhs, dof_indices, rhs_sum);
            velocity_constraints.distribute_local_to_global(
              local_diagonal, dof_indices, diagonal_sum);
            continue;
          }

        local_matrix = 0;
        for (unsigned int i = 0; i < n_base; ++i)
          for (unsigned int j = 0; j < n_base; ++j)
            for (unsigned int c = 0; c < dim; ++c)
              local_matrix(dofs_of[i][c], dofs_of[j][c]) =
                scalar_matrix(i, j) +
                (grad_div ? directional_penalty[c](std::min(i, j), std::max(i, j)) : 0.0);
        velocity_constraints.distribute_local_to_global(
          local_matrix, local_rhs, dof_indices, momentum_matrix, rhs_sum);
      }
    if (without_matrix)
      velocity_layout.finish_assembly(diagonal_sum, momentum_diagonal);
    else
      momentum_matrix.compress(VectorOperation::add);
    velocity_layout.finish_assembly(rhs_sum, momentum_rhs);
    if (drag_limit == DragLimit::domain)
      {
        const double growth = Utilities::MPI::sum(domain_growth, communicator);
        const double decay  = Utilities::MPI::sum(domain_decay, communicator);
        domain_drag_share   = energy_neutral_share(growth, decay);
      }
  }

  template <int dim>
  void NavierStokesProjection<dim>::build_momentum_preconditioner(
    const double mass_coefficient)
  {
    // Part of "solve momentum"; timed apart because its share decides how often to
    // rebuild.
    TimerOutput::Scope scope(timer, "fluid: momentum preconditioner setup");
    using Choice = FluidParameters::MomentumPreconditioner;
    if (momentum_preconditioner_kind == Choice::amg)
      {
        TrilinosWrappers::PreconditionAMG::AdditionalData amg;
        // The symmetric (elliptic) setup with Chebyshev smoothing is robust for this
        // mass- and viscosity-dominated matrix, where the non-symmetric one stalls.
        amg.elliptic              = true;
        amg.higher_order_elements = true;
        amg.smoother_sweeps       = 2;
        amg.aggregation_threshold = 0.02;
        DoFTools::extract_constant_modes(
          velocity_dofs, ComponentMask(dim, true), amg.constant_modes);
        auto preconditioner = std::make_unique<TrilinosWrappers::PreconditionAMG>();
        preconditioner->initialize(momentum_matrix, amg);
        momentum_preconditioner = std::move(preconditioner);
      }
    else if (momentum_preconditioner_kind == Choice::ilu)
      {
        auto preconditioner = std::make_unique<TrilinosWrappers::PreconditionILU>();
        preconditioner->initialize(momentum_matrix);
        momentum_preconditioner = std::move(preconditioner);
      }
    else
      {
        auto preconditioner = std::make_unique<TrilinosWrappers::PreconditionJacobi>();
        preconditioner->initialize(momentum_matrix);
        momentum_preconditioner = std::move(preconditioner);
      }
    steps_since_preconditioner_build      = 0;
    iterations_after_preconditioner_build = numbers::invalid_unsigned_int;
    preconditioner_mass_coefficient       = mass_coefficient;
  }

  template <int dim>
  unsigned int NavierStokesProjection<dim>::solve_momentum(const double mass_coefficient)
  {
    if (momentum_operator)
      return solve_momentum_without_matrix();
    velocity_new = initial_guess;
    velocity_constraints.set_zero(velocity_new);
    const double tolerance = parameters.linear_tolerance * momentum_rhs.l2_norm();
    const SolverGMRES<Vector>::AdditionalData restart(50, true);
    SolverControl control(parameters.max_linear_iterations, tolerance);

    // A preconditioner is costly to build and the matrix changes little from step to
    // step: it is kept for `momentum preconditioner rebuild` steps unless the
    // iterations have doubled or the mass term (the bulk of the diagonal, whose growth
    // the Chebyshev smoother's eigenvalue bound does not follow) changed by more than
    // 10 %. A kept one that fails within 50 iterations is rebuilt and the solve
    // repeated. Jacobi costs nothing to build: it is built every step.
    const bool stale =
      !momentum_preconditioner ||
      momentum_preconditioner_kind == FluidParameters::MomentumPreconditioner::jacobi ||
      steps_since_preconditioner_build >= parameters.momentum_rebuild ||
      last_momentum_iterations > 2 * iterations_after_preconditioner_build + 2 ||
      std::abs(mass_coefficient / preconditioner_mass_coefficient - 1) > 0.1;
    bool solved = false;
    if (stale)
      build_momentum_preconditioner(mass_coefficient);
    else
      try
        {
          SolverControl trial(50, tolerance);
          SolverGMRES<Vector>(trial, restart)
            .solve(momentum_matrix, velocity_new, momentum_rhs, *momentum_preconditioner);
          control.check(trial.last_step(), trial.last_value());
          solved = true;
        }
      catch (const SolverControl::NoConvergence &)
        {
          build_momentum_preconditioner(mass_coefficient);
          velocity_new = initial_guess;
          velocity_constraints.set_zero(velocity_new);
        }
    if (!solved)
      SolverGMRES<Vector>(control, restart)
        .solve(momentum_matrix, velocity_new, momentum_rhs, *momentum_preconditioner);
    check_convergence(control, "the momentum solve");
    ++steps_since_preconditioner_build;
    last_momentum_iterations = control.last_step();
    iterations_after_preconditioner_build =
      std::min(iterations_after_preconditioner_build, control.last_step());
    velocity_layout.distribute(velocity_constraints, velocity_new);
    return control.last_step();
  }

  template <int dim>
  unsigned int NavierStokesProjection<dim>::solve_momentum_without_matrix()
  {
    using OperatorVector   = typename MomentumOperator<dim>::Vector;
    const auto to_operator = [&](const Vector &from, OperatorVector &to) {
      copy_to_operator_layout(*momentum_operator, from, to);
    };
    OperatorVector rhs, solution;
    to_operator(momentum_rhs, rhs);
    if (velocity_constraints.has_inhomogeneities())
      {
        Vector constrained_values;
        velocity_layout.make_owned(constrained_values);
        velocity_layout.distribute(velocity_constraints, constrained_values);
        OperatorVector constrained;
        to_operator(constrained_values, constrained);
        momentum_operator->subtract_constrained_values(rhs, constrained);
      }
    velocity_new = initial_guess;
    velocity_constraints.set_zero(velocity_new);
    to_operator(velocity_new, solution);

    DiagonalMatrix<OperatorVector> jacobi;
    to_operator(momentum_diagonal, jacobi.get_vector());
    for (const unsigned int i : momentum_operator->constrained_dofs())
      jacobi.get_vector().local_element(i) = 1;
    for (double &entry : jacobi.get_vector())
      entry = 1 / entry;

    SolverControl control(parameters.max_linear_iterations,
                          parameters.linear_tolerance * rhs.l2_norm());
    SolverGMRES<OperatorVector>(
      control, typename SolverGMRES<OperatorVector>::AdditionalData(50, true))
      .solve(*momentum_operator, solution, rhs, jacobi);
    check_convergence(control, "the momentum solve");
    std::copy(solution.begin(), solution.end(), velocity_new.begin());
    velocity_layout.distribute(velocity_constraints, velocity_new);
    return control.last_step();
  }

  template <int dim>
  void NavierStokesProjection<dim>::assemble_divergence(
    const double increment_coefficient, const bool with_poisson_operator)
  {
    const QGauss<dim> quadrature(velocity_fe.degree + 1);
    // The velocity at the points: from the matrix-free operator where there is one
    // (as in assemble_momentum), else by FEValues of the vector element.
    const bool                             through_operator = uses_momentum_operator();
    Vector                                 velocity_ghosted;
    typename MomentumOperator<dim>::Vector velocity_field;
    if (through_operator)
      {
        copy_to_operator_field(*momentum_operator, velocity_new, velocity_field);
      }
    else
      {
        velocity_layout.copy_with_ghosts(velocity_new, velocity_ghosted);
      }
    FEValues<dim> fe_values(
      mapping, velocity_fe, quadrature, update_values | update_gradients);
    FEValues<dim>               base_values(mapping,
                              velocity_fe.base_element(0),
                              quadrature,
                              update_JxW_values | update_quadrature_points);
    std::vector<Tensor<2, dim>> gradient(through_operator ? quadrature.size() : 0);
    // Where the density varies, the operator -div((chi/rho) grad phi) of this step is
    // assembled here too: it needs the same cells and coefficients.
    const bool density_laplacian =
      with_poisson_operator && !coefficients->uniform_density();
    FEValues<dim> pressure_values(
      mapping,
      *pressure_fe,
      quadrature,
      update_values | (density_laplacian ? update_gradients : update_default));
    const FEValuesExtractors::Vector velocities(0);
    const unsigned int               n_dofs = pressure_fe->n_dofs_per_cell();
    const unsigned int               n_q    = quadrature.size();
    std::vector<Tensor<1, dim>>      u(n_q);
    std::vector<double>              divergence(n_q);
    dealii::Vector<double>           local_divergence(n_dofs), local_rotational(n_dofs);
    FullMatrix<double>               local_laplace(n_dofs, n_dofs);
    const double                     chi = coefficients->reference_density();
    std::vector<types::global_dof_index>    dof_indices(n_dofs);
    typename FluidCoefficients<dim>::Values values;

    double energy = 0, divergence_squared = 0, total_divergence = 0, cfl_rate = 0,
           dense_cfl_rate = 0, largest_speed = 0;
    const double   light_bound = chi + 0.1 * coefficients->density_contrast();
    Tensor<1, dim> velocity_integral;
    VectorLayout::RelevantVector divergence_sum, rotational_sum;
    pressure_layout.make_relevant(divergence_sum);
    pressure_layout.make_relevant(rotational_sum);
    if (density_laplacian)
      density_laplace = 0;
    std::optional<typename MomentumOperator<dim>::Sweep> sweep;
    if (through_operator)
      sweep.emplace(*momentum_operator);
    for (const auto &cell : owned_velocity_cells)
      {
        base_values.reinit(typename Triangulation<dim>::active_cell_iterator(cell));
        typename DoFHandler<dim>::active_cell_iterator pressure_cell(
          &triangulation, cell->level(), cell->index(), &pressure_dofs);
        pressure_values.reinit(pressure_cell);
        if (through_operator)
          {
            momentum_operator->evaluate(cell, velocity_field, u.data(), gradient.data());
            for (unsigned int q = 0; q < n_q; ++q)
              divergence[q] = trace(gradient[q]);
          }
        else
          {
            fe_values.reinit(cell);
            fe_values[velocities].get_function_values(velocity_ghosted, u);
            fe_values[velocities].get_function_divergences(velocity_ghosted, divergence);
          }
        coefficients->evaluate(
          cell, quadrature, base_values.get_quadrature_points(), current_time, values);

        local_divergence = 0;
        local_rotational = 0;
        local_laplace    = 0;
        double max_speed = 0, dense_speed = 0;
        for (unsigned int q = 0; q < n_q; ++q)
          {
            const double JxW   = base_values.JxW(q);
            const double speed = u[q].norm();
            max_speed          = std::max(max_speed, speed);
            if (values.density[q] >= light_bound)
              dense_speed = std::max(dense_speed, speed);
            if (density_laplacian)
              for (unsigned int i = 0; i < n_dofs; ++i)
                for (unsigned int j = 0; j < n_dofs; ++j)
                  local_laplace(i, j) += chi / values.density[q] *
                                         (pressure_values.shape_grad(i, q) *
                                          pressure_values.shape_grad(j, q)) *
                                         JxW;
            energy += 0.5 * values.density[q] * u[q].norm_square() * JxW;
            velocity_integral += u[q] * JxW;
            divergence_squared += divergence[q] * divergence[q] * JxW;
            total_divergence += divergence[q] * JxW;
            for (unsigned int i = 0; i < n_dofs; ++i)
              {
                const double q_i = pressure_values.shape_value(i, q) * JxW;
                local_divergence(i) += increment_coefficient * divergence[q] * q_i;
                local_rotational(i) += values.viscosity[q] * divergence[q] * q_i;
              }
          }
        // Nodes of Q_k are about h/k apart: that spacing is what the flow crosses.
        const double edge = cell->minimum_vertex_distance();
        cfl_rate          = std::max(cfl_rate, max_speed * velocity_fe.degree / edge);
        dense_cfl_rate =
          std::max(dense_cfl_rate, dense_speed * velocity_fe.degree / edge);
        largest_speed = std::max(largest_speed, max_speed);

        pressure_cell->get_dof_indices(dof_indices);
        increment_constraints.distribute_local_to_global(
          local_divergence, dof_indices, divergence_sum);
        pressure_constraints.distribute_local_to_global(
          local_rotational, dof_indices, rotational_sum);
        if (density_laplacian)
          increment_constraints.distribute_local_to_global(
            local_laplace, dof_indices, density_laplace);
      }
    pressure_layout.finish_assembly(divergence_sum, divergence_rhs);
    pressure_layout.finish_assembly(rotational_sum, rotational_rhs);
    if (density_laplacian)
      density_laplace.compress(VectorOperation::add);

    current_diagnostics.kinetic_energy = Utilities::MPI::sum(energy, communicator);
    current_diagnostics.mean_velocity =
      Utilities::MPI::sum(velocity_integral, communicator) / domain_volume;
    current_diagnostics.divergence_l2 =
      std::sqrt(Utilities::MPI::sum(divergence_squared, communicator));
    current_diagnostics.cfl_rate = Utilities::MPI::max(cfl_rate, communicator);
    current_diagnostics.dense_cfl_rate =
      Utilities::MPI::max(dense_cfl_rate, communicator);
    current_diagnostics.max_speed = Utilities::MPI::max(largest_speed, communicator);

    // Without a pressure Dirichlet boundary the Poisson problem is solvable only for a
    // right-hand side of zero mean: remove the mean divergence.
    if (!pressure_has_dirichlet)
      divergence_rhs.add(-increment_coefficient *
                           Utilities::MPI::sum(total_divergence, communicator) /
                           domain_volume,
                         unit_integrals);
  }

  template <int dim>
  const typename NavierStokesProjection<dim>::Diagnostics &
  NavierStokesProjection<dim>::diagnostics() const
  {
    return current_diagnostics;
  }

  template <int dim>
  void NavierStokesProjection<dim>::estimate_velocity_error(
    dealii::Vector<float> &indicator) const
  {
    KellyErrorEstimator<dim>::estimate(
      mapping,
      velocity_dofs,
      QGauss<dim - 1>(velocity_fe.degree + 1),
      std::map<types::boundary_id, const Function<dim> *>(),
      velocity_values,
      indicator,
      ComponentMask(),
      nullptr,
      numbers::invalid_unsigned_int,
      triangulation.locally_owned_subdomain());
  }

  template <int dim>
  void NavierStokesProjection<dim>::create_transfers()
  {
    using Transfer    = parallel::distributed::SolutionTransfer<dim, Vector>;
    velocity_transfer = std::make_unique<Transfer>(velocity_dofs);
    pressure_transfer = std::make_unique<Transfer>(pressure_dofs);
  }

  template <int dim>
  std::pair<std::vector<const typename NavierStokesProjection<dim>::Vector *>,
            std::vector<const typename NavierStokesProjection<dim>::Vector *>>
  NavierStokesProjection<dim>::ghosted_time_levels()
  {
    velocity_layout.copy_with_ghosts(velocity_old, velocity_old_ghosted);
    velocity_layout.copy_with_ghosts(velocity_older, velocity_older_ghosted);
    pressure_layout.copy_with_ghosts(increment_old, increment_old_ghosted);
    pressure_layout.copy_with_ghosts(increment_older, increment_older_ghosted);
    return {{&velocity_old_ghosted, &velocity_older_ghosted},
            {&pressure_old_ghosted, &increment_old_ghosted, &increment_older_ghosted}};
  }

  template <int dim>
  void NavierStokesProjection<dim>::receive_time_levels(const bool from_checkpoint)
  {
    std::vector<Vector *> velocities{&velocity_old, &velocity_older};
    std::vector<Vector *> pressures{&pressure_old, &increment_old, &increment_older};
    if (from_checkpoint)
      {
        velocity_transfer->deserialize(velocities);
        pressure_transfer->deserialize(pressures);
      }
    else
      {
        velocity_transfer->interpolate(velocities);
        pressure_transfer->interpolate(pressures);
      }
    for (Vector *v : velocities)
      velocity_layout.distribute(velocity_hanging_constraints, *v);
    for (Vector *p : pressures)
      pressure_layout.distribute(pressure_constraints, *p);
    velocity_transfer.reset();
    pressure_transfer.reset();
    velocity_new  = velocity_old;
    velocity_rate = 0;
    update_ghosts();
    // The diagnostics on the new mesh (the CFL rate decides the next step); the next
    // step assembles the rest.
    assemble_divergence(0, false);
  }

  template <int dim>
  void NavierStokesProjection<dim>::prepare_for_mesh_change()
  {
    create_transfers();
    const auto [velocities, pressures] = ghosted_time_levels();
    velocity_transfer->prepare_for_coarsening_and_refinement(velocities);
    pressure_transfer->prepare_for_coarsening_and_refinement(pressures);
  }

  template <int dim>
  void NavierStokesProjection<dim>::finish_mesh_change()
  {
    setup_dofs();
    receive_time_levels(false);
  }

  template <int dim>
  void NavierStokesProjection<dim>::prepare_for_checkpoint()
  {
    create_transfers();
    const auto [velocities, pressures] = ghosted_time_levels();
    velocity_transfer->prepare_for_serialization(velocities);
    pressure_transfer->prepare_for_serialization(pressures);
  }

  template <int dim>
  void NavierStokesProjection<dim>::finish_checkpoint()
  {
    velocity_transfer.reset();
    pressure_transfer.reset();
  }

  template <int dim>
  void NavierStokesProjection<dim>::finish_restart()
  {
    setup_dofs();
    create_transfers();
    receive_time_levels(true);
  }

  template <int dim>
  std::vector<double> NavierStokesProjection<dim>::history() const
  {
    return {static_cast<double>(steps_taken),
            previous_dt,
            increment_scale,
            old_increment_scale,
            current_time,
            domain_drag_share};
  }

  template <int dim>
  void NavierStokesProjection<dim>::restore_history(const std::vector<double> &values)
  {
    AssertThrow(values.size() == 6,
                ExcMessage("the checkpoint's fluid history is damaged or from an "
                           "earlier version of riprap"));
    steps_taken         = static_cast<unsigned int>(values[0]);
    previous_dt         = values[1];
    increment_scale     = values[2];
    old_increment_scale = values[3];
    current_time        = values[4];
    domain_drag_share   = values[5];
  }

  template <int dim>
  void NavierStokesProjection<dim>::add_output_fields(DataOut<dim, dim> &data_out) const
  {
    static const VorticityPostprocessor<dim> vorticity;
    data_out.add_data_vector(
      velocity_dofs,
      velocity_values,
      std::vector<std::string>(dim, "velocity"),
      std::vector<DataComponentInterpretation::DataComponentInterpretation>(
        dim, DataComponentInterpretation::component_is_part_of_vector));
    data_out.add_data_vector(velocity_dofs, velocity_values, vorticity);
    data_out.add_data_vector(pressure_dofs, pressure_old_ghosted, "pressure");
  }

  template <int dim>
  const typename NavierStokesProjection<dim>::Vector &
  NavierStokesProjection<dim>::boundary_marker(const types::boundary_id id) const
  {
    // 1 at every velocity DoF on the boundary, each component; built once per mesh.
    auto cached = boundary_markers.find(id);
    if (cached != boundary_markers.end())
      return cached->second;

    std::vector<types::global_dof_index> dof_indices(velocity_fe.n_dofs_per_cell());
    Vector                               marker;
    marker.reinit(velocity_owned, velocity_relevant, communicator, true);
    for (const auto &cell : velocity_dofs.active_cell_iterators())
      if (cell->is_locally_owned())
        for (const auto f : cell->face_indices())
          if (cell->at_boundary(f) && cell->face(f)->boundary_id() == id)
            {
              cell->get_dof_indices(dof_indices);
              for (unsigned int i = 0; i < dof_indices.size(); ++i)
                if (velocity_fe.has_support_on_face(i, f))
                  marker[dof_indices[i]] = 1;
            }
    marker.compress(VectorOperation::insert);
    Vector &ghosted = boundary_markers[id];
    ghosted.reinit(velocity_owned, velocity_relevant, communicator);
    ghosted = marker;
    return ghosted;
  }

  template <int dim>
  Tensor<1, dim> NavierStokesProjection<dim>::boundary_force(
    const types::boundary_id id) const
  {
    const QGauss<dim> quadrature(velocity_fe.degree + 1);
    FEValues<dim>     fe_values(mapping,
                            velocity_fe,
                            quadrature,
                            update_values | update_gradients | update_JxW_values |
                              update_quadrature_points);
    FEValues<dim>     pressure_values(mapping, *pressure_fe, quadrature, update_values);
    const FEValuesExtractors::Vector        velocities(0);
    const unsigned int                      n_q    = quadrature.size();
    const unsigned int                      n_dofs = velocity_fe.n_dofs_per_cell();
    std::vector<Tensor<1, dim>>             u(n_q), rate(n_q);
    std::vector<Tensor<2, dim>>             grad_u(n_q);
    std::vector<double>                     p(n_q);
    std::vector<types::global_dof_index>    dof_indices(n_dofs);
    typename FluidCoefficients<dim>::Values values;

    const Vector &marker_ghosted = boundary_marker(id);
    const bool    full_stress    = !coefficients->uniform_viscosity();

    Tensor<1, dim> force;
    for (const auto &cell : velocity_dofs.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          cell->get_dof_indices(dof_indices);
          bool touches = false;
          for (const auto i : dof_indices)
            touches = touches || marker_ghosted[i] != 0;
          if (!touches)
            continue;
          fe_values.reinit(cell);
          pressure_values.reinit(typename DoFHandler<dim>::active_cell_iterator(
            &triangulation, cell->level(), cell->index(), &pressure_dofs));
          fe_values[velocities].get_function_values(velocity_values, u);
          fe_values[velocities].get_function_gradients(velocity_values, grad_u);
          fe_values[velocities].get_function_values(velocity_rate_ghosted, rate);
          pressure_values.get_function_values(pressure_old_ghosted, p);
          coefficients->evaluate(
            cell, quadrature, fe_values.get_quadrature_points(), current_time, values);
          for (unsigned int q = 0; q < n_q; ++q)
            {
              const Tensor<1, dim> momentum =
                values.density[q] * (rate[q] + grad_u[q] * u[q]) - values.body_force[q] -
                values.penalty[q] * (values.penalty_velocity[q] - u[q]);
              for (unsigned int i = 0; i < n_dofs; ++i)
                if (marker_ghosted[dof_indices[i]] != 0)
                  {
                    const unsigned int c = velocity_fe.system_to_component_index(i).first;
                    const double       w = fe_values.shape_value(i, q);
                    const Tensor<1, dim> grad_w = fe_values.shape_grad(i, q);
                    const Tensor<1, dim> stress_row =
                      full_stress ? grad_u[q][c] + transpose(grad_u[q])[c] : grad_u[q][c];
                    force[c] -=
                      (momentum[c] * w + values.viscosity[q] * (stress_row * grad_w) -
                       p[q] * grad_w[c]) *
                      fe_values.JxW(q);
                  }
            }
        }
    return Utilities::MPI::sum(force, communicator);
  }

  template <int dim>
  void NavierStokesProjection<dim>::visit_fields(
    const std::vector<typename Triangulation<dim>::active_cell_iterator> &cells,
    const Quadrature<dim>                                                &quadrature,
    const FieldVisitor                                                   &visit) const
  {
    FEValues<dim> fe_values(mapping,
                            velocity_fe,
                            quadrature,
                            update_values | update_gradients | update_JxW_values |
                              update_quadrature_points);
    FEValues<dim> pressure_values(mapping, *pressure_fe, quadrature, update_values);
    const FEValuesExtractors::Vector velocities(0);
    PointFields                      fields;
    fields.velocity.resize(quadrature.size());
    fields.velocity_gradient.resize(quadrature.size());
    fields.pressure.resize(quadrature.size());
    fields.momentum_step_pressure.resize(quadrature.size());
    for (const auto &cell : cells)
      {
        fe_values.reinit(typename DoFHandler<dim>::active_cell_iterator(
          &triangulation, cell->level(), cell->index(), &velocity_dofs));
        pressure_values.reinit(typename DoFHandler<dim>::active_cell_iterator(
          &triangulation, cell->level(), cell->index(), &pressure_dofs));
        fe_values[velocities].get_function_values(velocity_values, fields.velocity);
        fe_values[velocities].get_function_gradients(velocity_values,
                                                     fields.velocity_gradient);
        pressure_values.get_function_values(pressure_old_ghosted, fields.pressure);
        if (predictor_current)
          pressure_values.get_function_values(pressure_predictor_values,
                                              fields.momentum_step_pressure);
        else
          fields.momentum_step_pressure = fields.pressure;
        visit(cell, fe_values, fields);
      }
  }

  template <int dim>
  double NavierStokesProjection<dim>::pressure_at(const Point<dim> &point) const
  {
    double value = 0, found = 0;
    try
      {
        value =
          VectorTools::point_value(mapping, pressure_dofs, pressure_old_ghosted, point);
        found = 1;
      }
    catch (const std::exception &)
      {}
    found = Utilities::MPI::sum(found, communicator);
    AssertThrow(found > 0, ExcMessage("the point lies outside the mesh"));
    return Utilities::MPI::sum(value, communicator) / found;
  }

  template <int dim>
  std::pair<double, double> NavierStokesProjection<dim>::errors(
    const Function<dim> &velocity, const Function<dim> &pressure) const
  {
    const QGauss<dim>      quadrature(velocity_fe.degree + 2);
    dealii::Vector<double> cellwise(triangulation.n_active_cells());
    VectorTools::integrate_difference(mapping,
                                      velocity_dofs,
                                      velocity_values,
                                      velocity,
                                      cellwise,
                                      quadrature,
                                      VectorTools::L2_norm);
    const double velocity_error =
      VectorTools::compute_global_error(triangulation, cellwise, VectorTools::L2_norm);

    VectorTools::integrate_difference(mapping,
                                      pressure_dofs,
                                      pressure_old_ghosted,
                                      pressure,
                                      cellwise,
                                      quadrature,
                                      VectorTools::L2_norm);
    double pressure_error =
      VectorTools::compute_global_error(triangulation, cellwise, VectorTools::L2_norm);
    if (!pressure_has_dirichlet)
      {
        VectorTools::integrate_difference(mapping,
                                          pressure_dofs,
                                          pressure_old_ghosted,
                                          pressure,
                                          cellwise,
                                          quadrature,
                                          VectorTools::mean);
        const double mean_difference =
          VectorTools::compute_global_error(triangulation, cellwise, VectorTools::mean);
        pressure_error =
          std::sqrt(std::max(0.0,
                             pressure_error * pressure_error -
                               mean_difference * mean_difference / domain_volume));
      }
    return {velocity_error, pressure_error};
  }

  template <int dim>
  types::global_dof_index NavierStokesProjection<dim>::n_dofs() const
  {
    return velocity_dofs.n_dofs() + pressure_dofs.n_dofs();
  }

  template <int dim>
  const DoFHandler<dim> &NavierStokesProjection<dim>::velocity_dof_handler() const
  {
    return velocity_dofs;
  }

  template <int dim>
  const VectorLayout::RelevantVector &NavierStokesProjection<dim>::velocity() const
  {
    return velocity_values;
  }

  template class NavierStokesProjection<2>;
  template class NavierStokesProjection<3>;
} // namespace riprap
