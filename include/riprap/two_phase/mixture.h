#pragma once

#include <riprap/fluid/fluid_coefficients.h>
#include <riprap/two_phase/phase_field.h>

#include <deal.II/base/function.h>
#include <deal.II/base/tensor.h>

#include <memory>

namespace riprap {
  /**
   * The water-air mixture as the flow solver sees it (paper Eq. 3-5, 8):
   *   rho = alpha rho_1 + (1 - alpha) rho_2,  mu = alpha mu_1 + (1 - alpha) mu_2,
   * with alpha the cell's water fraction (PhaseField::point_values()), and the body
   * force
   *   (rho - rho_2) g + sigma kappa grad alpha_s  [+ a given force].
   * The density of the momentum's mass and convection is, with `momentum density =
   * nodal`, the same mixture of alpha_s, continuous across faces, so that its change
   * over a step and its transport by the velocity meet at the same points
   * (continuous_density(); doc/method.md).
   * Gravity enters with the air's hydrostatic part removed, so the pressure solved for
   * is p_rgh = p - rho_2 g.x: a constant reference density instead of the paper's
   * mixture density in Eq. 6 keeps p_rgh continuous, which a continuous pressure
   * space needs. With alpha constant in each cell, (rho - rho_2) g at rest is the
   * gradient of a pressure the Taylor-Hood pair represents on meshes layered along g,
   * so a still tank stays still. The surface tension is grad(sigma kappa alpha_s)
   * where kappa is uniform, with alpha_s in the pressure space: balanced the same way.
   */
  template <int dim>
  class Mixture : public FluidCoefficients<dim>
  {
  public:
    Mixture(const PhaseField<dim>                 &phase,
            const dealii::Tensor<1, dim>          &gravity,
            std::shared_ptr<dealii::Function<dim>> body_force);

    void evaluate(const typename dealii::Triangulation<dim>::active_cell_iterator &cell,
                  const dealii::Quadrature<dim>           &unit_points,
                  const std::vector<dealii::Point<dim>>   &points,
                  double                                   time,
                  typename FluidCoefficients<dim>::Values &values) const override;

    double    reference_density() const override;
    double    density_contrast() const override;
    bool      uniform_viscosity() const override;
    bool      uniform_density() const override;
    bool      continuous_density() const override;
    DragLimit drag_limit() const override;

  private:
    const PhaseField<dim>                        &phase;
    const PhaseParameters                        &parameters;
    const dealii::Tensor<1, dim>                  gravity;
    std::shared_ptr<dealii::Function<dim>>        body_force;
    mutable typename PhaseField<dim>::PointValues phase_values;
  };
} // namespace riprap
