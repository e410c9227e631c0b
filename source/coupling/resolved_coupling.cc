#include <riprap/coupling/eigen_vectors.h>
#include <riprap/coupling/resolved_coupling.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace riprap {
  template <int dim>
  ResolvedCoupling<dim>::ResolvedCoupling(
    const CouplingParameters                                &parameters,
    dem::ParticleSystem                                     &particles,
    const double                                             dem_step,
    const dealii::parallel::distributed::Triangulation<dim> &triangulation,
    const dealii::Mapping<dim>                              &mapping,
    const unsigned int                                       velocity_degree,
    const dealii::Tensor<1, dim>                            &gravity,
    const double                                             reference_density,
    const double                                             densest_fluid,
    const double                                             viscosity,
    dealii::TimerOutput                                     &timer)
      : parameters(parameters)
      , particles(particles)
      , dem_step(dem_step)
      , triangulation(triangulation)
      , quadrature(velocity_degree + 1)
      , solids(triangulation,
               mapping,
               quadrature,
               parameters.smoothing_cells,
               parameters.mask_offset,
               parameters.correct_volumes)
      , gravity(gravity)
      , reference_density(reference_density)
      , densest_fluid(densest_fluid)
      , viscosity(viscosity)
      , timer(timer)
  {
    const auto &clumps = particles.clumps();
    for (unsigned int k = 0; k < clumps.size(); ++k)
      {
        initial_positions.push_back(clumps[k].position);
        const auto  &type          = particles.type(clumps[k].type);
        const double solid_density = type.mass / type.volume;
        virtual_mass.push_back(parameters.added_mass * densest_fluid * type.volume);
        virtual_moment.push_back(parameters.added_mass * densest_fluid / solid_density *
                                 type.principal_moments.maxCoeff());
        // pi mu d^3 with the volume-equivalent diameter is 6 mu V.
        turning_coefficient.push_back(6 * viscosity * type.volume);
      }
  }

  template <int dim>
  std::shared_ptr<const FluidCoefficients<dim>> ResolvedCoupling<dim>::coefficients(
    std::shared_ptr<const FluidCoefficients<dim>> fluid)
  {
    penalty = std::make_shared<RigidBodyPenalty<dim>>(
      std::move(fluid), solids, parameters.relaxation, parameters.viscous_factor);
    loads = std::make_unique<HydrodynamicLoads<dim>>(
      solids, *penalty, quadrature, gravity, reference_density);
    return penalty;
  }

  template <int dim>
  void ResolvedCoupling<dim>::locate()
  {
    dealii::TimerOutput::Scope scope(timer, "coupling: solid fraction");
    solids.update(particles);
  }

  template <int dim>
  double ResolvedCoupling<dim>::max_step() const
  {
    double      step   = std::numeric_limits<double>::max();
    const auto &clumps = particles.clumps();
    for (unsigned int k = 0; k < clumps.size(); ++k)
      if (clumps[k].motion == dem::Motion::free)
        {
          const auto  &type     = particles.type(clumps[k].type);
          const double diameter = std::cbrt(6 * type.volume / M_PI);
          const double reynolds =
            densest_fluid * clumps[k].velocity.norm() * diameter / viscosity;
          const double drag =
            3 * M_PI * viscosity * diameter * (1 + 0.15 * std::pow(reynolds, 0.687));
          step = std::min({step,
                           (type.mass + virtual_mass[k]) / drag,
                           (type.principal_moments.minCoeff() + virtual_moment[k]) /
                             turning_coefficient[k]});
        }
    return step;
  }

  template <int dim>
  unsigned int ResolvedCoupling<dim>::substeps(const double dt) const
  {
    if (parameters.dem_substeps > 0)
      return parameters.dem_substeps;
    return std::max(1u,
                    static_cast<unsigned int>(std::ceil(dt / dem_step * (1 - 1e-12))));
  }

  template <int dim>
  void ResolvedCoupling<dim>::move_particles(const double dt)
  {
    const auto &acting     = acting_loads();
    auto       &clumps     = particles.clumps();
    const bool accelerated = previous_velocity.size() == clumps.size() && previous_dt > 0;
    previous_velocity.resize(clumps.size());
    previous_omega.resize(clumps.size());
    for (unsigned int k = 0; k < clumps.size(); ++k)
      {
        const double moment =
          virtual_moment[k] + parameters.viscous_moment * turning_coefficient[k] * dt;
        particles.set_added_inertia(k, virtual_mass[k], moment);
        clumps[k].external_force  = acting.force[k];
        clumps[k].external_torque = acting.torque[k];
        if (accelerated)
          {
            clumps[k].external_force +=
              virtual_mass[k] * (clumps[k].velocity - previous_velocity[k]) / previous_dt;
            clumps[k].external_torque +=
              moment * (clumps[k].angular_velocity - previous_omega[k]) / previous_dt;
          }
        previous_velocity[k] = clumps[k].velocity;
        previous_omega[k]    = clumps[k].angular_velocity;
      }
    previous_dt = dt;
    {
      dealii::TimerOutput::Scope scope(timer, "coupling: DEM");
      particles.advance(dt, substeps(dt));
    }
    locate();
    penalty->set_time_step(dt);
  }

  template <int dim>
  const typename HydrodynamicLoads<dim>::Loads &ResolvedCoupling<dim>::acting_loads()
    const
  {
    return parameters.force == CouplingParameters::Force::stress_divergence
             ? loads->stress_divergence()
             : loads->momentum_exchange();
  }

  template <int dim>
  void ResolvedCoupling<dim>::compute_loads(const NavierStokesProjection<dim> &flow,
                                            const double                       time,
                                            const double                       dt)
  {
    dealii::TimerOutput::Scope scope(timer, "coupling: forces");
    loads->compute(flow, time, dt);
  }

  template <int dim>
  void ResolvedCoupling<dim>::surface_band(const unsigned int     cells,
                                           const unsigned int     level,
                                           const double           lookahead,
                                           dealii::Vector<float> &band) const
  {
    solids.surface_band(cells, level, lookahead, band);
  }

  template <int dim>
  void ResolvedCoupling<dim>::wake_band(const double           diameters,
                                        const unsigned int     cells,
                                        const unsigned int     level,
                                        const double           lookahead,
                                        dealii::Vector<float> &band) const
  {
    solids.wake_band(diameters, cells, level, lookahead, band);
  }

  template <int dim>
  bool ResolvedCoupling<dim>::takes_local_phase() const
  {
    return parameters.local_phase;
  }

  template <int dim>
  void ResolvedCoupling<dim>::visit_cells_around(const double       cells,
                                                 const CellVisitor &visit)
  {
    cell_solid_fractions();
    solids.visit_cells_around(
      cells,
      [&](const auto        &cell,
          const unsigned int clump,
          const double       distance,
          const double       edge) {
        visit(cell, clump, distance, edge, cell_fraction[cell->active_cell_index()]);
      });
  }

  template <int dim>
  std::vector<dealii::Point<dim>> ResolvedCoupling<dim>::centroids() const
  {
    std::vector<dealii::Point<dim>> points(solids.n_clumps());
    for (unsigned int k = 0; k < points.size(); ++k)
      points[k] = solids.centroid(k);
    return points;
  }

  template <int dim>
  void ResolvedCoupling<dim>::add_output_fields(dealii::DataOut<dim> &data_out)
  {
    data_out.add_data_vector(
      cell_solid_fractions(), "solid_fraction", dealii::DataOut<dim>::type_cell_data);
  }

  template <int dim>
  const dealii::Vector<float> &ResolvedCoupling<dim>::cell_solid_fractions()
  {
    solids.cell_averages(cell_fraction);
    return cell_fraction;
  }

  template <int dim>
  std::vector<std::string> ResolvedCoupling<dim>::csv_columns(const unsigned int n_clumps)
  {
    std::vector<std::string> columns;
    for (unsigned int k = 0; k < n_clumps; ++k)
      for (const char *quantity : {"position",
                                   "velocity",
                                   "angular_velocity",
                                   "exchange_force",
                                   "stress_force",
                                   "exchange_torque",
                                   "stress_torque",
                                   "contact_force"})
        for (const char axis : {'x', 'y', 'z'})
          columns.push_back("clump_" + std::to_string(k) + "_" + quantity + "_" + axis);
    for (const char *column : {"solid_cells",
                               "solid_volume_error",
                               "contacts",
                               "mean_fluid_force",
                               "norm_of_mean_fluid_force",
                               "mean_contact_force",
                               "mean_clump_contact_force",
                               "max_clump_speed",
                               "moved_clumps",
                               "dem_substeps"})
      columns.emplace_back(column);
    return columns;
  }

  template <int dim>
  void ResolvedCoupling<dim>::add_csv_values(std::vector<double> &row) const
  {
    const auto        &clumps = particles.clumps();
    const unsigned int csv_clumps =
      std::min<unsigned int>(parameters.time_series_clumps, clumps.size());
    for (unsigned int k = 0; k < csv_clumps; ++k)
      {
        const auto &clump = clumps[k];
        for (const Eigen::Vector3d &v : {clump.position,
                                         clump.velocity,
                                         clump.angular_velocity,
                                         loads->momentum_exchange().force[k],
                                         loads->stress_divergence().force[k],
                                         loads->momentum_exchange().torque[k],
                                         loads->stress_divergence().torque[k],
                                         clump.contact_force})
          row.insert(row.end(), {v[0], v[1], v[2]});
      }
    row.push_back(dealii::Utilities::MPI::sum<double>(solids.cells().size(),
                                                      triangulation.get_communicator()));
    double worst = 0;
    for (unsigned int k = 0; k < solids.n_clumps(); ++k)
      worst = std::max(
        worst, std::abs(solids.integrated_volumes()[k] / solids.clump_volumes()[k] - 1));
    row.push_back(worst);
    // Collective: the contacts are counted over all ranks.
    const dem::ContactStatistics contacts = particles.contact_statistics();
    row.push_back(contacts.sphere_contacts);

    const auto     &fluid          = acting_loads().force;
    double          mean_magnitude = 0, fastest = 0;
    Eigen::Vector3d mean  = Eigen::Vector3d::Zero();
    unsigned int    moved = 0;
    for (unsigned int k = 0; k < clumps.size(); ++k)
      {
        mean_magnitude += fluid[k].norm() / clumps.size();
        mean += fluid[k] / clumps.size();
        fastest = std::max(fastest, clumps[k].velocity.norm());
        moved += (clumps[k].position - initial_positions[k]).norm() >
                 particles.type(clumps[k].type).circumscribed_radius;
      }
    row.insert(row.end(),
               {mean_magnitude,
                mean.norm(),
                contacts.mean_force,
                contacts.mean_clump_force,
                fastest,
                static_cast<double>(moved),
                static_cast<double>(previous_dt > 0 ? substeps(previous_dt) : 0)});
  }

  template <int dim>
  std::vector<double> ResolvedCoupling<dim>::history() const
  {
    std::vector<double> values{previous_dt};
    append_vectors({&previous_velocity, &previous_omega}, values);
    const auto of_loads = loads->history();
    values.insert(values.end(), of_loads.begin(), of_loads.end());
    return values;
  }

  template <int dim>
  void ResolvedCoupling<dim>::restore_history(const std::vector<double> &values)
  {
    const unsigned int n = particles.clumps().size();
    AssertThrow(values.size() >= 1 + 6 * n,
                dealii::ExcMessage("the checkpoint's coupling history is incomplete"));
    previous_dt = values[0];
    const unsigned int i =
      read_vectors(values, 1, n, {&previous_velocity, &previous_omega});
    loads->restore_history(std::vector<double>(values.begin() + i, values.end()));
  }

  template class ResolvedCoupling<2>;
  template class ResolvedCoupling<3>;
} // namespace riprap
