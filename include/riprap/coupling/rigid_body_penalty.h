#pragma once

#include <riprap/coupling/solid_fraction.h>
#include <riprap/fluid/fluid_coefficients.h>

#include <memory>
#include <vector>

namespace riprap {
  /**
   * The rigid-body constraint (Shen et al. 2022, Eq. 21-23) as an implicit
   * penalisation of the momentum step: the coefficients of the fluid around the
   * clumps, plus kappa = (rho / dt) c_v alpha_s / (1 - c_v alpha_s) driving u to the
   * clumps' velocity u_s = U + omega x r, where alpha_s is the solid fraction (the
   * clumps' sum, at most 1) and u_s their fraction-weighted mean. A first-order step
   * then ends at u = (1 - c_v alpha_s) u_hat + c_v alpha_s u_s, with u_hat the
   * velocity it would reach without the clumps: the paper's velocity correction
   * (Eq. 23, c_v = 1) done inside the momentum solve, so that the projection that
   * follows sees the constrained velocity (doc/method.md, "Particles in the flow").
   * A stiffer kappa at small alpha_s would drag the fluid of the whole smoothing
   * zone along and add its mass to the clump's.
   */
  template <int dim>
  class RigidBodyPenalty : public FluidCoefficients<dim>
  {
  public:
    RigidBodyPenalty(std::shared_ptr<const FluidCoefficients<dim>> fluid,
                     const SolidFraction<dim>                     &solids,
                     double                                        relaxation);

    /// The length of the step about to be taken.
    void set_time_step(double dt);

    void evaluate(const typename dealii::Triangulation<dim>::active_cell_iterator &cell,
                  const dealii::Quadrature<dim>           &unit_points,
                  const std::vector<dealii::Point<dim>>   &points,
                  double                                   time,
                  typename FluidCoefficients<dim>::Values &values) const override;

    bool      uniform_viscosity() const override;
    bool      uniform_density() const override;
    bool      continuous_density() const override;
    DragLimit drag_limit() const override;
    double    reference_density() const override;

  private:
    std::shared_ptr<const FluidCoefficients<dim>> fluid;
    const SolidFraction<dim>                     &solids;
    const double                                  relaxation;
    double                                        step_rate = 0; ///< 1 / dt
    /// Scratch of evaluate(), which the fluid calls cell by cell from one thread.
    mutable std::vector<std::vector<typename SolidFraction<dim>::Share>> shares;
  };
} // namespace riprap
