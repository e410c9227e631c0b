#pragma once

#include <riprap/fluid/drag_limit.h>

#include <deal.II/base/function.h>
#include <deal.II/base/point.h>
#include <deal.II/base/quadrature.h>
#include <deal.II/base/tensor.h>
#include <deal.II/grid/tria.h>

#include <memory>
#include <vector>

namespace riprap {
  /**
   * The one interface through which the rest of riprap acts on the flow: material
   * values and forcing at the quadrature points of a cell. The fluid solver knows
   * nothing of what produces them (a uniform fluid, the VoF mixture, the particles).
   *
   * The momentum equation solved is
   *   rho (du/dt + u.grad u) - div(mu (grad u + grad u^T)) + grad p
   *       = f + kappa (u_s - u),
   * with f the body force per unit volume and kappa >= 0 [kg/(m^3 s)] an implicit
   * penalisation that drives u to the target velocity u_s (the rigid-body constraint
   * of the particles; zero where there are none). The penalisation is treated
   * implicitly, so it may be stiff.
   */
  template <int dim>
  class FluidCoefficients
  {
  public:
    struct Values
    {
      void resize(unsigned int n_points);

      std::vector<double> density;
      std::vector<double> previous_density; ///< at the step's start
      /// grad (density + previous_density) / 2, where continuous_density() only.
      std::vector<dealii::Tensor<1, dim>> density_gradient;
      std::vector<double>                 viscosity;
      std::vector<dealii::Tensor<1, dim>> body_force;
      std::vector<double>                 penalty;
      std::vector<dealii::Tensor<1, dim>> penalty_velocity;
    };

    virtual ~FluidCoefficients() = default;

    /// Fill @p values at @p points, which lie in @p cell, at time @p time;
    /// @p unit_points are the same points in the cell's reference coordinates.
    virtual void evaluate(
      const typename dealii::Triangulation<dim>::active_cell_iterator &cell,
      const dealii::Quadrature<dim>                                   &unit_points,
      const std::vector<dealii::Point<dim>>                           &points,
      double                                                           time,
      Values                                                          &values) const = 0;

    /// Whether the viscosity is the same everywhere: then the viscous term
    /// div(mu (grad u + grad u^T)) reduces to mu lap u for a solenoidal u, and the
    /// momentum matrix is the same for every velocity component.
    virtual bool uniform_viscosity() const
    {
      return true;
    }

    /// Whether the density is the same everywhere and at all times (then
    /// previous_density need not be filled).
    virtual bool uniform_density() const
    {
      return true;
    }

    /// Whether the density is continuous across cell faces (then density_gradient is
    /// filled): the momentum step then balances the mass transport at the points
    /// (doc/method.md, "Momentum with a density that moves").
    virtual bool continuous_density() const
    {
      return false;
    }

    /// Whether some points carry an implicit penalisation (kappa > 0: the clumps).
    virtual bool penalises() const
    {
      return false;
    }

    /// With a continuous density: how the drag of the energy-consistent form is
    /// limited.
    virtual DragLimit drag_limit() const
    {
      return DragLimit::cell;
    }

    /// The largest difference of two densities of the fluid (the phases' jump); 0 at
    /// uniform density.
    virtual double density_contrast() const
    {
      return 0;
    }

    /// A lower bound of the density: the constant coefficient of the pressure
    /// Poisson equation (Guermond & Salgado 2009).
    virtual double reference_density() const = 0;
  };

  /// A single fluid of uniform density and viscosity with an optional body force
  /// (a null function: none, and nothing is evaluated at the quadrature points).
  template <int dim>
  class UniformFluid : public FluidCoefficients<dim>
  {
  public:
    UniformFluid(double                                 density,
                 double                                 viscosity,
                 std::shared_ptr<dealii::Function<dim>> body_force);

    void evaluate(const typename dealii::Triangulation<dim>::active_cell_iterator &cell,
                  const dealii::Quadrature<dim>           &unit_points,
                  const std::vector<dealii::Point<dim>>   &points,
                  double                                   time,
                  typename FluidCoefficients<dim>::Values &values) const override;

    double reference_density() const override;

  private:
    const double                           density;
    const double                           viscosity;
    std::shared_ptr<dealii::Function<dim>> body_force;
  };
} // namespace riprap
