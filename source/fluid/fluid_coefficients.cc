#include <riprap/fluid/fluid_coefficients.h>

namespace riprap {
  template <int dim>
  void FluidCoefficients<dim>::Values::resize(const unsigned int n_points)
  {
    density.resize(n_points);
    previous_density.resize(n_points);
    density_gradient.resize(n_points);
    viscosity.resize(n_points);
    body_force.resize(n_points);
    penalty.resize(n_points);
    penalty_velocity.resize(n_points);
  }

  template <int dim>
  UniformFluid<dim>::UniformFluid(const double                           density,
                                  const double                           viscosity,
                                  std::shared_ptr<dealii::Function<dim>> body_force)
      : density(density)
      , viscosity(viscosity)
      , body_force(std::move(body_force))
  {}

  template <int dim>
  void UniformFluid<dim>::evaluate(
    const typename dealii::Triangulation<dim>::active_cell_iterator &,
    const dealii::Quadrature<dim> &,
    const std::vector<dealii::Point<dim>>   &points,
    const double                             time,
    typename FluidCoefficients<dim>::Values &values) const
  {
    values.resize(points.size());
    if (body_force)
      body_force->set_time(time);
    for (unsigned int q = 0; q < points.size(); ++q)
      {
        values.density[q]          = density;
        values.viscosity[q]        = viscosity;
        values.penalty[q]          = 0;
        values.penalty_velocity[q] = dealii::Tensor<1, dim>();
        values.body_force[q]       = dealii::Tensor<1, dim>();
        if (body_force)
          for (unsigned int d = 0; d < dim; ++d)
            values.body_force[q][d] = body_force->value(points[q], d);
      }
  }

  template <int dim>
  double UniformFluid<dim>::reference_density() const
  {
    return density;
  }

  template class FluidCoefficients<2>;
  template class FluidCoefficients<3>;
  template class UniformFluid<2>;
  template class UniformFluid<3>;
} // namespace riprap
