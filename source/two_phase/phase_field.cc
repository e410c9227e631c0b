#include <riprap/core/function_input.h>
#include <riprap/two_phase/phase_field.h>

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/trilinos_sparsity_pattern.h>
#include <deal.II/numerics/data_out.h>

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>

namespace riprap {
  using namespace dealii;

  template <int dim>
  PhaseField<dim>::PhaseField(
    const parallel::distributed::Triangulation<dim> &triangulation,
    const Mapping<dim>                              &mapping,
    const PhaseParameters                           &parameters,
    const MeshParameters                            &mesh,
    TimerOutput                                     &timer)
      : triangulation(triangulation)
      , mapping(mapping)
      , phase_parameters(parameters)
      , mesh(mesh)
      , timer(timer)
      , communicator(triangulation.get_communicator())
      , cell_fe(0)
      , nodal_fe(1)
      , cell_dofs(triangulation)
      , nodal_dofs(triangulation)
      , face_fluxes(mesh, 1e-10)
      , inflow_fraction(make_function<dim>(parameters.inflow_water_fraction, 1))
  {}

  template <int dim>
  void PhaseField<dim>::setup_dofs()
  {
    cell_dofs.distribute_dofs(cell_fe);
    nodal_dofs.distribute_dofs(nodal_fe);
    faces.reinit(cell_dofs, mapping);
    face_fluxes.reinit(faces, communicator);
    alpha.reinit(faces.partitioner);
    previous_alpha.reinit(faces.partitioner);
    substep_start.reinit(faces.partitioner);
    flux.clear();
    flux_rate = 0;

    nodal_owned = nodal_dofs.locally_owned_dofs();
    DoFTools::extract_locally_relevant_dofs(nodal_dofs, nodal_relevant);
    nodal_constraints.clear();
    nodal_constraints.reinit(nodal_relevant);
    DoFTools::make_hanging_node_constraints(nodal_dofs, nodal_constraints);
    nodal_constraints.close();
    nodal_layout.reinit(nodal_owned, nodal_relevant, communicator);
    for (VectorLayout::RelevantVector *ghosted :
         {&smoothed, &previous_smoothed, &diffused, &curvature, &level_set})
      nodal_layout.make_relevant(*ghosted);
    nodal_layout.make_owned(lumped_mass);

    evaluators.clear();

    finest_cell = std::numeric_limits<double>::max();
    for (const auto &cell : triangulation.active_cell_iterators())
      if (cell->is_locally_owned())
        finest_cell = std::min(finest_cell, cell->minimum_vertex_distance());
    finest_cell = Utilities::MPI::min(finest_cell, communicator);

    smoothing_length = phase_parameters.smoothing_cells * finest_cell;
    {
      TrilinosWrappers::SparsityPattern pattern(
        nodal_owned, nodal_owned, nodal_relevant, communicator);
      DoFTools::make_sparsity_pattern(nodal_dofs,
                                      pattern,
                                      nodal_constraints,
                                      false,
                                      Utilities::MPI::this_mpi_process(communicator));
      pattern.compress();
      smoothing_matrix.reinit(pattern);
    }
    // The lumped mass (integrals of the shape functions) and M + eps^2 K in one pass.
    {
      std::vector<types::global_dof_index> dof_indices(nodal_fe.n_dofs_per_cell());
      dealii::Vector<double>               local(nodal_fe.n_dofs_per_cell());
      const QGauss<dim>                    quadrature(2);
      FEValues<dim>                        values(mapping,
                           nodal_fe,
                           quadrature,
                           update_values | update_gradients | update_JxW_values);
      const double                         eps2 = smoothing_length * smoothing_length;
      FullMatrix<double>                   local_matrix(nodal_fe.n_dofs_per_cell(),
                                      nodal_fe.n_dofs_per_cell());
      for (const auto &cell : nodal_dofs.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            values.reinit(cell);
            local_matrix = 0;
            local        = 0;
            for (const unsigned int q : values.quadrature_point_indices())
              for (const unsigned int i : values.dof_indices())
                {
                  local(i) += values.shape_value(i, q) * values.JxW(q);
                  for (const unsigned int j : values.dof_indices())
                    local_matrix(i, j) +=
                      (values.shape_value(i, q) * values.shape_value(j, q) +
                       eps2 * values.shape_grad(i, q) * values.shape_grad(j, q)) *
                      values.JxW(q);
                }
            cell->get_dof_indices(dof_indices);
            nodal_constraints.distribute_local_to_global(
              local_matrix, dof_indices, smoothing_matrix);
            nodal_constraints.distribute_local_to_global(local, dof_indices, lumped_mass);
          }
      smoothing_matrix.compress(VectorOperation::add);
      lumped_mass.compress(VectorOperation::add);
      TrilinosWrappers::PreconditionAMG::AdditionalData amg;
      amg.elliptic = true;
      smoothing_preconditioner.initialize(smoothing_matrix, amg);
    }
  }

  template <int dim>
  void PhaseField<dim>::set_initial_water(const WaterFunction &is_water)
  {
    const QIterated<dim> samples(QMidpoint<1>(), dim == 2 ? 8 : 5);
    FEValues<dim>        values(
      mapping, cell_fe, samples, update_quadrature_points | update_JxW_values);
    for (const auto &cell : cell_dofs.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          values.reinit(cell);
          double water = 0, total = 0;
          for (const unsigned int q : values.quadrature_point_indices())
            {
              total += values.JxW(q);
              if (is_water(values.quadrature_point(q)))
                water += values.JxW(q);
            }
          alpha.local_element(faces.index(cell)) = water / total;
        }
    alpha.update_ghost_values();
    start_without_history();
    current_diagnostics.water_inflow = 0;
    update_diagnostics();
    current_diagnostics.initial_volume = current_diagnostics.water_volume;
    current_diagnostics.volume_balance = 0;
  }

  template <int dim>
  double PhaseField<dim>::prepare_fluxes(
    const DoFHandler<dim>                            &velocity_dofs,
    const LinearAlgebra::distributed::Vector<double> &velocity)
  {
    TimerOutput::Scope scope(timer, "phase: fluxes");
    current_diagnostics.correction_iterations =
      face_fluxes.compute(faces, mapping, velocity_dofs, velocity, flux);

    std::vector<double> outflow(faces.n_owned, 0.0);
    for (unsigned int k = 0; k < faces.faces.size(); ++k)
      {
        const auto &face = faces.faces[k];
        if (faces.is_owned(face.first))
          outflow[face.first] += std::max(flux[k], 0.0);
        if (face.second != CellFaces<dim>::no_cell && faces.is_owned(face.second))
          outflow[face.second] += std::max(-flux[k], 0.0);
      }
    double rate = 0;
    for (unsigned int i = 0; i < faces.n_owned; ++i)
      rate = std::max(rate, outflow[i] / faces.volume[i]);
    flux_rate = Utilities::MPI::max(rate, communicator);
    return flux_rate;
  }

  template <int dim>
  double PhaseField<dim>::max_step() const
  {
    double step = flux_rate > 0 ? phase_parameters.max_substeps *
                                    phase_parameters.max_courant / flux_rate
                                : std::numeric_limits<double>::infinity();
    // Explicit surface tension resolves capillary waves of cells of size h only below
    // dt = sqrt((rho_1 + rho_2) h^3 / (4 pi sigma)) (Brackbill, Kothe & Zemach 1992),
    // h the smallest of the cells the surface lies in.
    if (phase_parameters.surface_tension > 0)
      step = std::min(
        step,
        std::sqrt((phase_parameters.water_density + phase_parameters.air_density) *
                  std::pow(finest_surface_cell, 3) /
                  (4 * numbers::PI * phase_parameters.surface_tension)));
    return step;
  }

  template <int dim>
  void PhaseField<dim>::advance(const double dt, const double time)
  {
    TimerOutput::Scope scope(timer, "phase: transport");
    Assert(flux.size() == faces.faces.size(), ExcMessage("prepare_fluxes() first"));
    const unsigned int n_owned = faces.n_owned;
    inflow_fraction->set_time(time);

    // The gradient of the smooth field a at cell centres gives the compression
    // direction.
    std::vector<Tensor<1, dim>> centre_gradient(faces.volume.size());
    {
      const QMidpoint<dim>        centre;
      FEValues<dim>               values(mapping, nodal_fe, centre, update_gradients);
      std::vector<Tensor<1, dim>> gradient(1);
      for (const auto &cell : nodal_dofs.active_cell_iterators())
        if (!cell->is_artificial())
          {
            values.reinit(cell);
            values.get_function_gradients(diffused, gradient);
            centre_gradient[faces.index(cell_of(cell))] = gradient[0];
          }
    }

    // Heun's method (SSP-RK2): each stage is bounded, so is their mean. On the
    // reversed vortex at 128^2 it lowered the shape error from 0.064 (one stage) to
    // 0.012 at the same Courant number. The substeps reuse the fluxes and the
    // compression direction of the step's start.
    const unsigned int substeps =
      std::clamp(static_cast<unsigned int>(std::ceil(
                   dt * flux_rate / phase_parameters.max_courant * (1 - 1e-12))),
                 1u,
                 phase_parameters.max_substeps);
    const double substep = dt / substeps;
    previous_alpha       = alpha;
    for (unsigned int s = 0; s < substeps; ++s)
      {
        substep_start = alpha;
        double inflow = transport_stage(substep, centre_gradient);
        inflow += transport_stage(substep, centre_gradient);
        for (unsigned int i = 0; i < n_owned; ++i)
          alpha.local_element(i) =
            0.5 * (substep_start.local_element(i) + alpha.local_element(i));
        alpha.update_ghost_values();
        current_diagnostics.water_inflow += 0.5 * inflow;
      }
    current_diagnostics.courant  = substep * flux_rate;
    current_diagnostics.substeps = substeps;
    previous_smoothed            = smoothed;
    update_derived_fields();
    update_diagnostics();
  }

  template <int dim>
  double PhaseField<dim>::transport_stage(
    const double dt, const std::vector<Tensor<1, dim>> &centre_gradient)
  {
    const unsigned int n_owned = faces.n_owned;
    // Low-order (upwind) and antidiffusive fluxes, outward from each face's first cell.
    std::vector<double> low(faces.faces.size()), anti(faces.faces.size(), 0.0);
    std::vector<double> lowest(n_owned), highest(n_owned);
    for (unsigned int i = 0; i < n_owned; ++i)
      lowest[i] = highest[i] = alpha.local_element(i);
    const auto widen = [&](const unsigned int i, const double value) {
      if (faces.is_owned(i))
        {
          lowest[i]  = std::min(lowest[i], value);
          highest[i] = std::max(highest[i], value);
        }
    };
    for (unsigned int k = 0; k < faces.faces.size(); ++k)
      {
        const auto  &face = faces.faces[k];
        const double F    = flux[k];
        const double a_P  = alpha.local_element(face.first);
        if (face.second == CellFaces<dim>::no_cell)
          {
            if (mesh.is_impermeable(face.boundary))
              low[k] = 0;
            else if (F >= 0)
              low[k] = F * a_P;
            else
              {
                const double inflow =
                  std::clamp(inflow_fraction->value(face.centre), 0.0, 1.0);
                low[k] = F * inflow;
                widen(face.first, inflow);
              }
            continue;
          }
        const double a_N = alpha.local_element(face.second);
        widen(face.first, a_N);
        widen(face.second, a_P);
        const double a_up = F >= 0 ? a_P : a_N, a_down = F >= 0 ? a_N : a_P;
        low[k] = F * a_up;
        // Lax-Wendroff: second order and, unlike the central flux, stable in an
        // explicit step, so its antidiffusion does not build up into terraces.
        const double courant =
          2 * dt * std::abs(F) / (faces.volume[face.first] + faces.volume[face.second]);
        const double         a_f = a_up + 0.5 * (1 - courant) * (a_down - a_up);
        const double         a_c = 0.5 * (a_P + a_N);
        const Tensor<1, dim> g =
          centre_gradient[face.first] + centre_gradient[face.second];
        const double size        = g.norm();
        double       compressive = 0;
        if (phase_parameters.compression > 0 && size > 0)
          compressive = phase_parameters.compression * std::abs(F) / face.area.norm() *
                        (g * face.area) / size * a_c * (1 - a_c);
        anti[k] = F * a_f + compressive - low[k];
      }

    // Zalesak's limiter: the antidiffusion a cell may take in and give away.
    std::vector<double> bounded(n_owned), gain(n_owned, 0.0), loss(n_owned, 0.0);
    for (unsigned int i = 0; i < n_owned; ++i)
      bounded[i] = alpha.local_element(i);
    for (unsigned int k = 0; k < faces.faces.size(); ++k)
      {
        const auto &face = faces.faces[k];
        if (faces.is_owned(face.first))
          {
            bounded[face.first] -= dt / faces.volume[face.first] * low[k];
            (anti[k] < 0 ? gain[face.first] : loss[face.first]) += std::abs(anti[k]);
          }
        if (face.second != CellFaces<dim>::no_cell && faces.is_owned(face.second))
          {
            bounded[face.second] += dt / faces.volume[face.second] * low[k];
            (anti[k] > 0 ? gain[face.second] : loss[face.second]) += std::abs(anti[k]);
          }
      }
    CellVector gain_ratio(faces.partitioner), loss_ratio(faces.partitioner);
    for (unsigned int i = 0; i < n_owned; ++i)
      {
        const double scale = faces.volume[i] / dt;
        const double room_up =
          std::max(0.0, (std::min(highest[i], 1.0) - bounded[i]) * scale);
        const double room_down =
          std::max(0.0, (bounded[i] - std::max(lowest[i], 0.0)) * scale);
        gain_ratio.local_element(i) =
          gain[i] > 0 ? std::min(1.0, room_up / gain[i]) : 1.0;
        loss_ratio.local_element(i) =
          loss[i] > 0 ? std::min(1.0, room_down / loss[i]) : 1.0;
      }
    gain_ratio.update_ghost_values();
    loss_ratio.update_ghost_values();

    for (unsigned int k = 0; k < faces.faces.size(); ++k)
      {
        const auto &face = faces.faces[k];
        if (face.second == CellFaces<dim>::no_cell || anti[k] == 0)
          continue;
        // A positive antidiffusive flux leaves the first cell and enters the second.
        const double limiter = anti[k] > 0
                                 ? std::min(loss_ratio.local_element(face.first),
                                            gain_ratio.local_element(face.second))
                                 : std::min(gain_ratio.local_element(face.first),
                                            loss_ratio.local_element(face.second));
        const double limited = limiter * anti[k];
        if (faces.is_owned(face.first))
          bounded[face.first] -= dt / faces.volume[face.first] * limited;
        if (faces.is_owned(face.second))
          bounded[face.second] += dt / faces.volume[face.second] * limited;
      }
    double inflow = 0;
    for (unsigned int k = 0; k < faces.faces.size(); ++k)
      if (faces.faces[k].second == CellFaces<dim>::no_cell)
        inflow -= dt * low[k];
    for (unsigned int i = 0; i < n_owned; ++i)
      alpha.local_element(i) = bounded[i];
    alpha.update_ghost_values();
    return Utilities::MPI::sum(inflow, communicator);
  }

  template <int dim>
  void PhaseField<dim>::take_local_phase(const std::vector<SolidCell>  &cells,
                                         const std::vector<Point<dim>> &centres)
  {
    TimerOutput::Scope scope(timer, "phase: inside the particles");
    // Per body: the normal equations of the plane (M, r), the shell's cells near the
    // surface, the shell's cells and the sum of their alpha.
    constexpr unsigned int n = dim + 1, rhs_at = n * n, near_at = rhs_at + n,
                           shell_at = near_at + 1, alpha_at = near_at + 2,
                           size     = near_at + 3;
    const unsigned int     n_bodies = centres.size();
    std::vector<double>    sums(n_bodies * size, 0.0);
    dealii::Vector<double> phi(nodal_fe.n_dofs_per_cell());
    const auto             level_set_at_centre = [&](const SolidCell &solid) {
      typename DoFHandler<dim>::active_cell_iterator(
        &triangulation, solid.cell->level(), solid.cell->index(), &nodal_dofs)
        ->get_dof_values(level_set, phi);
      return phi.mean_value();
    };
    for (const auto &solid : cells)
      if (solid.distance > solid.edge && solid.distance <= 3 * solid.edge)
        {
          double *body = &sums[solid.body * size];
          body[shell_at] += 1;
          body[alpha_at] += alpha.local_element(faces.index(cell_of(solid.cell)));
          const double value = level_set_at_centre(solid);
          if (std::abs(value) >= 3 * solid.edge)
            continue;
          std::array<double, n> x{{1}};
          for (unsigned int d = 0; d < dim; ++d)
            x[d + 1] = solid.cell->center()[d] - centres[solid.body][d];
          for (unsigned int i = 0; i < n; ++i)
            {
              for (unsigned int j = 0; j < n; ++j)
                body[i * n + j] += x[i] * x[j];
              body[rhs_at + i] += x[i] * value;
            }
          body[near_at] += 1;
        }
    Utilities::MPI::sum(sums, communicator, sums);

    // Each body's plane (a, g), or else the shell's mean alpha: where the surface does
    // not reach the shell, or wraps the body rather than crossing it. A surface that
    // only grazes the shell (fewer than 4 cells per unknown) leaves the carried phase.
    std::vector<std::optional<std::array<double, n>>> plane(n_bodies);
    std::vector<std::optional<double>>                shell_alpha(n_bodies);
    for (unsigned int k = 0; k < n_bodies; ++k)
      {
        const double *body = &sums[k * size];
        if (body[shell_at] == 0 || (body[near_at] > 0 && body[near_at] < 4 * n))
          continue;
        shell_alpha[k] = body[alpha_at] / body[shell_at];
        if (body[near_at] == 0)
          continue;
        Eigen::Matrix<double, n, n> normal;
        Eigen::Matrix<double, n, 1> rhs;
        for (unsigned int i = 0; i < n; ++i)
          {
            for (unsigned int j = 0; j < n; ++j)
              normal(i, j) = body[i * n + j];
            rhs(i) = body[rhs_at + i];
          }
        // Scaled by its diagonal, the normal matrix of points spread about the body
        // has a determinant of order 1; a flat or one-sided set has almost none (and
        // a zero diagonal makes it NaN). Eigen's determinant of a singular matrix is 0
        // where deal.II's LAPACK path throws (the wave on the rock pile stopped there at
        // 0.3 s).
        const Eigen::Matrix<double, n, 1> scale =
          normal.diagonal().cwiseSqrt().cwiseInverse();
        const Eigen::Matrix<double, n, n> scaled =
          scale.asDiagonal() * normal * scale.asDiagonal();
        if (!(scaled.determinant() >= 1e-6))
          continue;
        const Eigen::Matrix<double, n, 1> solution = normal.ldlt().solve(rhs);
        Tensor<1, dim>                    slope;
        for (unsigned int d = 0; d < dim; ++d)
          slope[d] = solution(d + 1);
        // phi is a distance: a slope far from 1 is no plane of the surface.
        if (slope.norm() < 0.5 || slope.norm() > 2)
          continue;
        plane[k].emplace();
        for (unsigned int i = 0; i < n; ++i)
          (*plane[k])[i] = solution(i);
      }

    double added = 0;
    for (const auto &solid : cells)
      {
        const unsigned int k = solid.body;
        if (solid.solid_fraction <= 0 || !(plane[k] || shell_alpha[k]))
          continue;
        double local = shell_alpha[k].value_or(0);
        if (plane[k])
          {
            const auto    &coefficients = *plane[k];
            Tensor<1, dim> slope;
            double         height = coefficients[0];
            for (unsigned int d = 0; d < dim; ++d)
              {
                slope[d] = coefficients[d + 1];
                height += slope[d] * (solid.cell->center()[d] - centres[k][d]);
              }
            // The fraction of the cell below the plane, as a ramp over the cell's
            // width along the plane's normal.
            double width = 0;
            for (unsigned int d = 0; d < dim; ++d)
              width += std::abs(slope[d]) / slope.norm() * solid.edge;
            local = std::clamp(0.5 + height / slope.norm() / width, 0.0, 1.0);
          }
        const unsigned int i      = faces.index(cell_of(solid.cell));
        const double       before = alpha.local_element(i);
        const double       s      = std::min(solid.solid_fraction, 1.0);
        alpha.local_element(i)    = s * local + (1 - s) * before;
        added += (alpha.local_element(i) - before) * faces.volume[i];
      }
    alpha.update_ghost_values();
    current_diagnostics.particle_water += Utilities::MPI::sum(added, communicator);
  }

  template <int dim>
  typename DoFHandler<dim>::active_cell_iterator PhaseField<dim>::cell_of(
    const typename Triangulation<dim>::active_cell_iterator &cell) const
  {
    return typename DoFHandler<dim>::active_cell_iterator(
      &triangulation, cell->level(), cell->index(), &cell_dofs);
  }

  template <int dim>
  double PhaseField<dim>::fraction(
    const typename Triangulation<dim>::active_cell_iterator &cell) const
  {
    return std::clamp(alpha.local_element(faces.index(cell_of(cell))), 0.0, 1.0);
  }

  template <int dim>
  void PhaseField<dim>::point_values(
    const typename Triangulation<dim>::active_cell_iterator &cell,
    const Quadrature<dim>                                   &unit_points,
    PointValues                                             &values) const
  {
    // Traces below 1e-6 of water in a cell of air (or of air in water) do not count.
    const double       trace = 1e-6;
    const unsigned int index = faces.index(cell_of(cell));
    const auto         seen  = [trace](const double a) {
      return std::clamp((a - trace) / (1 - 2 * trace), 0.0, 1.0);
    };
    values.water          = seen(alpha.local_element(index));
    values.previous_water = seen(previous_alpha.local_element(index));
    const bool capillary  = phase_parameters.surface_tension > 0;
    const bool nodal      = phase_parameters.nodal_momentum_density;
    if (!capillary)
      {
        values.curvature.clear();
        values.gradient.clear();
      }
    if (!nodal)
      {
        values.nodal_water.clear();
        values.previous_nodal_water.clear();
        values.mean_nodal_gradient.clear();
      }
    if (!capillary && !nodal)
      return;

    FEValues<dim> *evaluator = nullptr;
    for (auto &[quadrature, cached] : evaluators)
      if (quadrature == unit_points)
        evaluator = cached.get();
    if (evaluator == nullptr)
      {
        evaluators.emplace_back(
          unit_points,
          std::make_unique<FEValues<dim>>(
            mapping, nodal_fe, unit_points, update_values | update_gradients));
        evaluator = evaluators.back().second.get();
      }
    evaluator->reinit(typename DoFHandler<dim>::active_cell_iterator(
      &triangulation, cell->level(), cell->index(), &nodal_dofs));
    const unsigned int n = unit_points.size();
    if (capillary)
      {
        values.curvature.resize(n);
        values.gradient.resize(n);
        evaluator->get_function_values(curvature, values.curvature);
        evaluator->get_function_gradients(smoothed, values.gradient);
      }
    if (nodal)
      {
        values.nodal_water.resize(n);
        values.previous_nodal_water.resize(n);
        evaluator->get_function_values(smoothed, values.nodal_water);
        evaluator->get_function_values(previous_smoothed, values.previous_nodal_water);
        values.mean_nodal_gradient.resize(n);
        previous_gradient.resize(n);
        if (capillary)
          values.mean_nodal_gradient = values.gradient;
        else
          evaluator->get_function_gradients(smoothed, values.mean_nodal_gradient);
        evaluator->get_function_gradients(previous_smoothed, previous_gradient);
        for (unsigned int q = 0; q < n; ++q)
          {
            values.nodal_water[q]          = seen(values.nodal_water[q]);
            values.previous_nodal_water[q] = seen(values.previous_nodal_water[q]);
            values.mean_nodal_gradient[q] =
              0.5 * (values.mean_nodal_gradient[q] + previous_gradient[q]);
          }
      }
  }

  template <int dim>
  void PhaseField<dim>::free_surface_band(const unsigned int     cells,
                                          const unsigned int     level,
                                          const double           lookahead,
                                          dealii::Vector<float> &band) const
  {
    // Each cell's mean velocity from its face fluxes: sum_f F_f (x_f - x_c) / V, exact
    // for a uniform flow. Before the first step there are no fluxes: nothing moves.
    const bool moves = lookahead > 0 && flux.size() == faces.faces.size();
    std::vector<Tensor<1, dim>> velocity(moves ? faces.n_owned : 0);
    if (moves)
      {
        for (unsigned int k = 0; k < faces.faces.size(); ++k)
          {
            const auto &face = faces.faces[k];
            if (faces.is_owned(face.first))
              velocity[face.first] += flux[k] * (face.centre - faces.centre[face.first]);
            if (face.second != CellFaces<dim>::no_cell && faces.is_owned(face.second))
              velocity[face.second] -=
                flux[k] * (face.centre - faces.centre[face.second]);
          }
        for (unsigned int i = 0; i < faces.n_owned; ++i)
          velocity[i] /= faces.volume[i];
      }
    FEValues<dim> centre_values(mapping, nodal_fe, QMidpoint<dim>(), update_gradients);
    dealii::Vector<double> phi(nodal_fe.n_dofs_per_cell());
    for (const auto &cell : nodal_dofs.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          cell->get_dof_values(level_set, phi);
          const unsigned int index = faces.index(cell_of(cell));
          // phi at a node moves as d phi/dt = -u.grad phi: over the lookahead it
          // sweeps from phi to phi - lookahead u.grad phi.
          double shift = 0;
          if (moves)
            {
              // grad phi at the centre from the nodal values already read.
              centre_values.reinit(cell);
              Tensor<1, dim> gradient;
              for (const unsigned int i : centre_values.dof_indices())
                gradient += phi(i) * centre_values.shape_grad(i, 0);
              shift = lookahead * (velocity[index] * gradient);
            }
          double lowest  = std::numeric_limits<double>::max(),
                 highest = -std::numeric_limits<double>::max();
          for (const double value : phi)
            {
              lowest  = std::min({lowest, value, value - shift});
              highest = std::max({highest, value, value - shift});
            }
          const double finest =
            cell->minimum_vertex_distance() /
            std::pow(2.0, std::max(0, static_cast<int>(level) - cell->level()));
          // A cell that holds both phases is in the band even where the smoothed field
          // has no zero: on a coarse first mesh the smoothing length (two of its cells)
          // can exceed a drop's radius, and a 3D drop two coarse cells across left no
          // level-set zero at all, so the mesh was never refined.
          const double water = alpha.local_element(index);
          const bool   cut =
            (lowest <= 0 && highest >= 0) || (water > 1e-6 && water < 1 - 1e-6);
          const double nearest            = std::min(std::abs(lowest), std::abs(highest));
          band[cell->active_cell_index()] = cut || nearest < cells * finest ? 1 : 0;
        }
  }

  template <int dim>
  void PhaseField<dim>::update_derived_fields()
  {
    TimerOutput::Scope                   scope(timer, "phase: level set and curvature");
    const unsigned int                   n_dofs = nodal_fe.n_dofs_per_cell();
    std::vector<types::global_dof_index> dof_indices(n_dofs);
    dealii::Vector<double>               local(n_dofs);
    // The owned values of the layout's vectors, in the order of nodal_owned.
    const auto divide_by_mass = [&](NodalVector                  &sums,
                                    VectorLayout::RelevantVector &result) {
      auto mass = lumped_mass.begin();
      auto sum  = sums.begin();
      for (const auto i : nodal_owned)
        {
          if (!nodal_constraints.is_constrained(i))
            *sum /= *mass;
          ++sum;
          ++mass;
        }
      nodal_layout.distribute(nodal_constraints, sums);
      nodal_layout.copy_with_ghosts(sums, result);
    };
    NodalVector diffused_owned;

    // alpha_s: volume-weighted average of the cells around each node.
    {
      const QGauss<dim> quadrature(2);
      FEValues<dim>     values(
        mapping, nodal_fe, quadrature, update_values | update_JxW_values);
      VectorLayout::RelevantVector sums;
      nodal_layout.make_relevant(sums);
      for (const auto &cell : nodal_dofs.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            values.reinit(cell);
            const double a = alpha.local_element(faces.index(cell_of(cell)));
            local          = 0;
            for (const unsigned int q : values.quadrature_point_indices())
              for (const unsigned int i : values.dof_indices())
                local(i) += a * values.shape_value(i, q) * values.JxW(q);
            cell->get_dof_indices(dof_indices);
            nodal_constraints.distribute_local_to_global(local, dof_indices, sums);
          }
      NodalVector rhs;
      nodal_layout.finish_assembly(sums, rhs);
      nodal_layout.make_owned(diffused_owned);
      SolverControl         control(1000, 1e-10 * rhs.l2_norm());
      SolverCG<NodalVector> cg(control);
      cg.solve(smoothing_matrix, diffused_owned, rhs, smoothing_preconditioner);
      nodal_layout.distribute(nodal_constraints, diffused_owned);
      nodal_layout.copy_with_ghosts(diffused_owned, diffused);
      divide_by_mass(rhs, smoothed);
    }

    // kappa = -div n, tested: (kappa, w) = (n, grad w) - <n.nu, w>, lumped; only
    // surface tension needs it. At walls n.nu = cos(contact angle): the term acts
    // along the whole wall, but the force multiplies kappa by grad alpha_s, which is
    // zero away from the surface.
    if (phase_parameters.surface_tension > 0)
      {
        const QGauss<dim>     quadrature(2);
        const QGauss<dim - 1> face_quadrature(2);
        FEValues<dim>         values(mapping,
                             nodal_fe,
                             quadrature,
                             update_values | update_gradients | update_JxW_values);
        FEFaceValues<dim>     face_values(mapping,
                                      nodal_fe,
                                      face_quadrature,
                                      update_values | update_gradients |
                                        update_JxW_values | update_normal_vectors);
        const double          wall_cosine =
          std::cos(phase_parameters.contact_angle * numbers::PI / 180);
        std::vector<Tensor<1, dim>> gradient(quadrature.size()),
          face_gradient(face_quadrature.size());
        VectorLayout::RelevantVector sums;
        nodal_layout.make_relevant(sums);
        for (const auto &cell : nodal_dofs.active_cell_iterators())
          if (cell->is_locally_owned())
            {
              // Far from any interface a is flat to round-off: no normal there.
              const double threshold = 1e-12 / cell->diameter();
              const auto   normal    = [threshold](const Tensor<1, dim> &g) {
                const double size = g.norm();
                return size > threshold ? g / size : Tensor<1, dim>();
              };
              values.reinit(cell);
              values.get_function_gradients(diffused, gradient);
              local = 0;
              for (const unsigned int q : values.quadrature_point_indices())
                {
                  const Tensor<1, dim> n = normal(gradient[q]);
                  for (const unsigned int i : values.dof_indices())
                    local(i) += n * values.shape_grad(i, q) * values.JxW(q);
                }
              for (const unsigned int f : cell->face_indices())
                if (cell->at_boundary(f))
                  {
                    face_values.reinit(cell, f);
                    face_values.get_function_gradients(diffused, face_gradient);
                    const bool wall = mesh.is_impermeable(cell->face(f)->boundary_id());
                    for (const unsigned int q : face_values.quadrature_point_indices())
                      {
                        const Tensor<1, dim> n    = normal(face_gradient[q]);
                        const double         n_nu = wall ? wall_cosine * n.norm()
                                                         : n * face_values.normal_vector(q);
                        for (const unsigned int i : face_values.dof_indices())
                          local(i) -=
                            n_nu * face_values.shape_value(i, q) * face_values.JxW(q);
                      }
                  }
              cell->get_dof_indices(dof_indices);
              nodal_constraints.distribute_local_to_global(local, dof_indices, sums);
            }
        NodalVector owned_sums;
        nodal_layout.finish_assembly(sums, owned_sums);
        divide_by_mass(owned_sums, curvature);
      }

    // phi from the profile of a (see the class documentation).
    {
      NodalVector distance;
      nodal_layout.make_owned(distance);
      std::transform(diffused_owned.begin(),
                     diffused_owned.end(),
                     distance.begin(),
                     [this](const double value) {
                       const double a = std::clamp(value, 1e-300, 1 - 1e-16);
                       return a > 0.5 ? -smoothing_length * std::log(2 * (1 - a))
                                      : smoothing_length * std::log(2 * a);
                     });
      nodal_layout.copy_with_ghosts(distance, level_set);
    }

    if (phase_parameters.surface_tension > 0)
      {
        // The cells the surface force acts in: alpha_s varies across them.
        double                 finest = std::numeric_limits<double>::infinity();
        dealii::Vector<double> nodal(nodal_fe.n_dofs_per_cell());
        for (const auto &cell : nodal_dofs.active_cell_iterators())
          if (cell->is_locally_owned())
            {
              cell->get_dof_values(smoothed, nodal);
              const auto [lowest, highest] =
                std::minmax_element(nodal.begin(), nodal.end());
              if (*highest - *lowest > 0.01)
                finest = std::min(finest, cell->minimum_vertex_distance());
            }
        finest_surface_cell = Utilities::MPI::min(finest, communicator);
      }
  }

  template <int dim>
  void PhaseField<dim>::update_diagnostics()
  {
    double volume = 0, lowest = std::numeric_limits<double>::max(),
           highest = -std::numeric_limits<double>::max();
    for (unsigned int i = 0; i < faces.n_owned; ++i)
      {
        const double a = alpha.local_element(i);
        volume += a * faces.volume[i];
        lowest  = std::min(lowest, a);
        highest = std::max(highest, a);
      }
    // The surface's farthest reach along x: level-set zeros on the cells' edges.
    double                 front = -std::numeric_limits<double>::max();
    dealii::Vector<double> phi(nodal_fe.n_dofs_per_cell());
    for (const auto &cell : nodal_dofs.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          cell->get_dof_values(level_set, phi);
          for (const unsigned int line : cell->line_indices())
            {
              const unsigned int a = GeometryInfo<dim>::line_to_cell_vertices(line, 0);
              const unsigned int b = GeometryInfo<dim>::line_to_cell_vertices(line, 1);
              if ((phi[a] <= 0) != (phi[b] <= 0))
                {
                  const double t = phi[a] / (phi[a] - phi[b]);
                  front          = std::max(front,
                                   (1 - t) * cell->vertex(a)[0] + t * cell->vertex(b)[0]);
                }
            }
        }
    double       water_front  = -std::numeric_limits<double>::max();
    unsigned int coarse_mixed = 0;
    const int    finest_level = static_cast<int>(triangulation.n_global_levels()) - 1;
    for (const auto &cell : cell_dofs.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          const unsigned int i = faces.index(cell);
          const double       a = alpha.local_element(i);
          if (a >= 0.5)
            water_front = std::max(
              water_front, faces.centre[i][0] + (a - 0.5) * cell->extent_in_direction(0));
          if (a > 0.01 && a < 0.99 && cell->level() < finest_level)
            ++coarse_mixed;
        }
    current_diagnostics.coarse_surface_cells =
      Utilities::MPI::sum(coarse_mixed, communicator);
    water_front                       = Utilities::MPI::max(water_front, communicator);
    current_diagnostics.water_front   = water_front > -std::numeric_limits<double>::max()
                                          ? water_front
                                          : std::numeric_limits<double>::quiet_NaN();
    front                             = Utilities::MPI::max(front, communicator);
    current_diagnostics.surface_front = front > -std::numeric_limits<double>::max()
                                          ? front
                                          : std::numeric_limits<double>::quiet_NaN();
    current_diagnostics.water_volume  = Utilities::MPI::sum(volume, communicator);
    current_diagnostics.min_fraction  = Utilities::MPI::min(lowest, communicator);
    current_diagnostics.max_fraction  = Utilities::MPI::max(highest, communicator);
    const auto &d                     = current_diagnostics;
    current_diagnostics.volume_balance =
      d.initial_volume > 0
        ? (d.water_volume - d.initial_volume - d.water_inflow - d.particle_water) /
            d.initial_volume
        : 0;
  }

  template <int dim>
  const typename PhaseField<dim>::Diagnostics &PhaseField<dim>::diagnostics() const
  {
    return current_diagnostics;
  }

  template <int dim>
  void PhaseField<dim>::prepare_for_mesh_change()
  {
    transfer = std::make_unique<parallel::distributed::SolutionTransfer<dim, CellVector>>(
      cell_dofs);
    transfer->prepare_for_coarsening_and_refinement(alpha);
  }

  template <int dim>
  void PhaseField<dim>::finish_mesh_change()
  {
    setup_dofs();
    transfer->interpolate(alpha);
    take_transferred_fraction();
  }

  template <int dim>
  void PhaseField<dim>::take_transferred_fraction()
  {
    alpha.update_ghost_values();
    transfer.reset();
    start_without_history();
    update_diagnostics();
  }

  template <int dim>
  void PhaseField<dim>::start_without_history()
  {
    previous_alpha = alpha;
    update_derived_fields();
    previous_smoothed = smoothed;
  }

  template <int dim>
  void PhaseField<dim>::prepare_for_checkpoint()
  {
    transfer = std::make_unique<parallel::distributed::SolutionTransfer<dim, CellVector>>(
      cell_dofs);
    transfer->prepare_for_serialization(alpha);
  }

  template <int dim>
  void PhaseField<dim>::finish_checkpoint()
  {
    transfer.reset();
  }

  template <int dim>
  void PhaseField<dim>::finish_restart()
  {
    setup_dofs();
    transfer = std::make_unique<parallel::distributed::SolutionTransfer<dim, CellVector>>(
      cell_dofs);
    transfer->deserialize(alpha);
    take_transferred_fraction();
  }

  template <int dim>
  void PhaseField<dim>::add_output_fields(DataOut<dim, dim> &data_out) const
  {
    data_out.add_data_vector(cell_dofs, alpha, "water_fraction");
    data_out.add_data_vector(nodal_dofs, level_set, "level_set");
    if (phase_parameters.surface_tension > 0)
      data_out.add_data_vector(nodal_dofs, curvature, "curvature");
  }

  template <int dim>
  void PhaseField<dim>::restore_balance(const double initial_volume,
                                        const double inflow,
                                        const double particle_water)
  {
    current_diagnostics.initial_volume = initial_volume;
    current_diagnostics.water_inflow   = inflow;
    current_diagnostics.particle_water = particle_water;
    update_diagnostics();
  }

  template <int dim>
  const PhaseParameters &PhaseField<dim>::parameters() const
  {
    return phase_parameters;
  }

  template class PhaseField<2>;
  template class PhaseField<3>;
} // namespace riprap
