#include <riprap/coupling/eigen_vectors.h>
#include <riprap/coupling/hydrodynamic_loads.h>

#include <deal.II/base/mpi.h>

namespace riprap {
  namespace {
    /// The sum over the ranks of every vector of @p vectors, in place.
    void sum_over_ranks(std::vector<std::vector<Eigen::Vector3d> *> vectors,
                        const MPI_Comm                              communicator)
    {
      std::vector<double> buffer;
      append_vectors({vectors.begin(), vectors.end()}, buffer);
      dealii::Utilities::MPI::sum(buffer, communicator, buffer);
      read_vectors(buffer, 0, vectors.front()->size(), vectors);
    }
  } // namespace

  template <int dim>
  HydrodynamicLoads<dim>::HydrodynamicLoads(const SolidFraction<dim>      &solids,
                                            const RigidBodyPenalty<dim>   &penalty,
                                            const dealii::Quadrature<dim> &quadrature,
                                            const dealii::Tensor<1, dim>  &gravity,
                                            const double reference_density)
      : solids(solids)
      , penalty(penalty)
      , quadrature(quadrature)
      , gravity(to_eigen(gravity))
      , reference_density(reference_density)
  {}

  template <int dim>
  void HydrodynamicLoads<dim>::compute(const NavierStokesProjection<dim> &flow,
                                       const double                       time,
                                       const double                       dt)
  {
    const unsigned int n = solids.n_clumps();
    for (Loads *loads : {&exchange, &stress})
      {
        loads->force.assign(n, Eigen::Vector3d::Zero());
        loads->torque.assign(n, Eigen::Vector3d::Zero());
      }
    // Per clump: int alpha_s rho u, int alpha_s rho r x u, int alpha_s (in the first
    // component, to be summed with the rest) and int alpha_s r.
    std::vector<Eigen::Vector3d> momentum(n, Eigen::Vector3d::Zero()),
      angular_momentum(n, Eigen::Vector3d::Zero()), volumes(n, Eigen::Vector3d::Zero()),
      moment(n, Eigen::Vector3d::Zero());

    typename FluidCoefficients<dim>::Values                      values;
    std::vector<std::vector<typename SolidFraction<dim>::Share>> shares;
    flow.visit_fields(
      solids.cells_with_shares(true),
      quadrature,
      [&](const typename dealii::Triangulation<dim>::active_cell_iterator &cell,
          const dealii::FEValues<dim>                                     &fe_values,
          const typename NavierStokesProjection<dim>::PointFields         &fields) {
        const auto &points = fe_values.get_quadrature_points();
        solids.evaluate(cell, points, shares, true);
        penalty.evaluate_with(cell, quadrature, points, time, shares, values);
        for (unsigned int q = 0; q < points.size(); ++q)
          {
            double mask = 0;
            for (const auto &share : shares[q])
              mask += share.mask;
            const double                  JxW    = fe_values.JxW(q);
            const dealii::Tensor<2, dim> &grad_u = fields.velocity_gradient[q];
            const dealii::Tensor<2, dim>  tau =
              values.viscosity[q] * (grad_u + dealii::transpose(grad_u));
            const Eigen::Vector3d u = to_eigen(fields.velocity[q]);
            const Eigen::Vector3d exchange_density =
              values.penalty[q] * (u - to_eigen(values.penalty_velocity[q]));
            const Eigen::Vector3d body_force = to_eigen(values.body_force[q]);
            for (const auto &share : shares[q])
              {
                const unsigned int    k = share.clump;
                const Eigen::Vector3d r = to_eigen(points[q] - solids.centroid(k));
                const Eigen::Vector3d t =
                  to_eigen(fields.pressure[q] * share.traction_gradient -
                           tau * share.traction_gradient) *
                  JxW;
                stress.force[k] += t;
                stress.torque[k] += r.cross(t);

                // The penalisation held the fluid against the pressure that the
                // momentum solve saw, p#; the clump feels the end of the step's p, so
                // add int alpha_s grad(p# - p) = -int (p# - p) grad alpha_s (by parts).
                const Eigen::Vector3d e =
                  ((mask > 0 ? share.mask / mask : 0.0) * exchange_density -
                   share.fraction * body_force -
                   to_eigen((fields.momentum_step_pressure[q] - fields.pressure[q]) *
                            share.gradient)) *
                  JxW;
                exchange.force[k] += e;
                exchange.torque[k] += r.cross(e);

                const Eigen::Vector3d p = share.fraction * values.density[q] * u * JxW;
                momentum[k] += p;
                angular_momentum[k] += r.cross(p);
                volumes[k][0] += share.fraction * JxW;
                moment[k] += share.fraction * r * JxW;
              }
          }
      });
    sum_over_ranks({&exchange.force,
                    &exchange.torque,
                    &stress.force,
                    &stress.torque,
                    &momentum,
                    &angular_momentum,
                    &volumes,
                    &moment},
                   flow.velocity_dof_handler().get_communicator());

    // The hydrostatic pressure of rho_ref: -rho_ref g int alpha_s, and its torque
    // -rho_ref int alpha_s r x g; the change of the inner momentum.
    const bool has_history = inner_momentum.size() == n && dt > 0;
    for (unsigned int k = 0; k < n; ++k)
      {
        for (Loads *loads : {&exchange, &stress})
          {
            loads->force[k] -= reference_density * volumes[k][0] * gravity;
            loads->torque[k] -= reference_density * moment[k].cross(gravity);
          }
        if (has_history)
          {
            exchange.force[k] += (momentum[k] - inner_momentum[k]) / dt;
            // About the moving centroid: d/dt int alpha_s rho (x - X) x u + U x P.
            const Eigen::Vector3d U =
              to_eigen(solids.rigid_velocity(k, solids.centroid(k)));
            exchange.torque[k] += (angular_momentum[k] - inner_angular_momentum[k]) / dt +
                                  U.cross(momentum[k]);
          }
      }
    inner_momentum         = momentum;
    inner_angular_momentum = angular_momentum;
  }

  template <int dim>
  const typename HydrodynamicLoads<dim>::Loads &
  HydrodynamicLoads<dim>::momentum_exchange() const
  {
    return exchange;
  }

  template <int dim>
  const typename HydrodynamicLoads<dim>::Loads &
  HydrodynamicLoads<dim>::stress_divergence() const
  {
    return stress;
  }

  template <int dim>
  std::vector<double> HydrodynamicLoads<dim>::history() const
  {
    std::vector<double> values;
    append_vectors({&exchange.force,
                    &exchange.torque,
                    &stress.force,
                    &stress.torque,
                    &inner_momentum,
                    &inner_angular_momentum},
                   values);
    return values;
  }

  template <int dim>
  void HydrodynamicLoads<dim>::restore_history(const std::vector<double> &values)
  {
    const unsigned int n = values.size() / 18;
    AssertThrow(values.size() == 18 * n,
                dealii::ExcMessage("the checkpoint's clump loads are incomplete"));
    read_vectors(values,
                 0,
                 n,
                 {&exchange.force,
                  &exchange.torque,
                  &stress.force,
                  &stress.torque,
                  &inner_momentum,
                  &inner_angular_momentum});
  }

  template class HydrodynamicLoads<2>;
  template class HydrodynamicLoads<3>;
} // namespace riprap
