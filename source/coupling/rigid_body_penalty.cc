#include <riprap/coupling/rigid_body_penalty.h>

namespace riprap {
  template <int dim>
  RigidBodyPenalty<dim>::RigidBodyPenalty(
    std::shared_ptr<const FluidCoefficients<dim>> fluid,
    const SolidFraction<dim>                     &solids,
    const double                                  relaxation)
      : fluid(std::move(fluid))
      , solids(solids)
      , relaxation(relaxation)
  {}

  template <int dim>
  void RigidBodyPenalty<dim>::set_time_step(const double dt)
  {
    step_rate = 1 / dt;
  }

  template <int dim>
  void RigidBodyPenalty<dim>::evaluate(
    const typename dealii::Triangulation<dim>::active_cell_iterator &cell,
    const dealii::Quadrature<dim>                                   &unit_points,
    const std::vector<dealii::Point<dim>>                           &points,
    const double                                                     time,
    typename FluidCoefficients<dim>::Values                         &values) const
  {
    fluid->evaluate(cell, unit_points, points, time, values);
    if (!solids.near_clump(cell))
      return;
    solids.evaluate(cell, points, shares);
    for (unsigned int q = 0; q < points.size(); ++q)
      {
        double                 fraction = 0;
        dealii::Tensor<1, dim> velocity;
        for (const auto &share : shares[q])
          {
            fraction += share.fraction;
            velocity += share.fraction * solids.rigid_velocity(share.clump, points[q]);
          }
        if (fraction == 0)
          continue;
        const double blend         = relaxation * std::min(fraction, 1.0);
        values.penalty[q]          = values.density[q] * step_rate * blend / (1 - blend);
        values.penalty_velocity[q] = velocity / fraction;
      }
  }

  template <int dim>
  bool RigidBodyPenalty<dim>::uniform_viscosity() const
  {
    return fluid->uniform_viscosity();
  }

  template <int dim>
  bool RigidBodyPenalty<dim>::uniform_density() const
  {
    return fluid->uniform_density();
  }

  template <int dim>
  bool RigidBodyPenalty<dim>::continuous_density() const
  {
    return fluid->continuous_density();
  }

  template <int dim>
  DragLimit RigidBodyPenalty<dim>::drag_limit() const
  {
    return fluid->drag_limit();
  }

  template <int dim>
  double RigidBodyPenalty<dim>::reference_density() const
  {
    return fluid->reference_density();
  }

  template class RigidBodyPenalty<2>;
  template class RigidBodyPenalty<3>;
} // namespace riprap
