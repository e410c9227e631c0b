#include <riprap/two_phase/mixture.h>

#include <cmath>

namespace riprap {
  template <int dim>
  Mixture<dim>::Mixture(const PhaseField<dim>                 &phase,
                        const dealii::Tensor<1, dim>          &gravity,
                        std::shared_ptr<dealii::Function<dim>> body_force)
      : phase(phase)
      , parameters(phase.parameters())
      , gravity(gravity)
      , body_force(std::move(body_force))
  {}

  template <int dim>
  void Mixture<dim>::evaluate(
    const typename dealii::Triangulation<dim>::active_cell_iterator &cell,
    const dealii::Quadrature<dim>                                   &unit_points,
    const std::vector<dealii::Point<dim>>                           &points,
    const double                                                     time,
    typename FluidCoefficients<dim>::Values                         &values) const
  {
    const unsigned int n = points.size();
    values.resize(n);
    phase.point_values(cell, unit_points, phase_values);
    const auto mix = [](const double alpha, const double water, const double air) {
      return alpha * water + (1 - alpha) * air;
    };
    const double rho =
      mix(phase_values.water, parameters.water_density, parameters.air_density);
    const double previous_rho =
      mix(phase_values.previous_water, parameters.water_density, parameters.air_density);
    const double mu =
      mix(phase_values.water, parameters.water_viscosity, parameters.air_viscosity);
    const dealii::Tensor<1, dim> buoyancy  = (rho - parameters.air_density) * gravity;
    const bool                   capillary = !phase_values.curvature.empty();
    const bool                   nodal     = !phase_values.nodal_water.empty();
    if (body_force)
      body_force->set_time(time);
    for (unsigned int q = 0; q < n; ++q)
      {
        values.density[q]          = nodal ? mix(phase_values.nodal_water[q],
                                        parameters.water_density,
                                        parameters.air_density)
                                           : rho;
        values.previous_density[q] = nodal ? mix(phase_values.previous_nodal_water[q],
                                                 parameters.water_density,
                                                 parameters.air_density)
                                           : previous_rho;
        if (nodal)
          values.density_gradient[q] =
            (parameters.water_density - parameters.air_density) *
            phase_values.mean_nodal_gradient[q];
        values.viscosity[q]  = mu;
        values.body_force[q] = buoyancy;
        if (capillary)
          values.body_force[q] += parameters.surface_tension * phase_values.curvature[q] *
                                  phase_values.gradient[q];
        if (body_force)
          for (unsigned int d = 0; d < dim; ++d)
            values.body_force[q][d] += body_force->value(points[q], d);
        values.penalty[q] = 0;
      }
  }

  template <int dim>
  double Mixture<dim>::reference_density() const
  {
    return parameters.air_density;
  }

  template <int dim>
  double Mixture<dim>::density_contrast() const
  {
    return std::abs(parameters.water_density - parameters.air_density);
  }

  template <int dim>
  bool Mixture<dim>::uniform_viscosity() const
  {
    return parameters.water_viscosity == parameters.air_viscosity;
  }

  template <int dim>
  bool Mixture<dim>::continuous_density() const
  {
    return parameters.nodal_momentum_density;
  }

  template <int dim>
  DragLimit Mixture<dim>::drag_limit() const
  {
    return parameters.momentum_drag;
  }

  template <int dim>
  bool Mixture<dim>::uniform_density() const
  {
    return parameters.water_density == parameters.air_density;
  }

  template class Mixture<2>;
  template class Mixture<3>;
} // namespace riprap
