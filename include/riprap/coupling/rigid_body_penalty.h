#pragma once

#include <riprap/coupling/solid_fraction.h>
#include <riprap/fluid/fluid_coefficients.h>

#include <memory>
#include <vector>

namespace riprap {
  /**
   * The rigid-body constraint (Shen et al. 2022, Eq. 21-23) as an implicit
   * penalisation of the momentum step: the coefficients of the fluid around the
   * clumps, plus kappa = alpha_s rho c_v / ((1 - c_v) dt) driving u to the clumps'
   * velocity u_s = U + omega x r, where alpha_s is the solid fraction (the clumps'
   * sum, at most 1) and u_s their fraction-weighted mean. Where alpha_s = 1 one step
   * removes the share c_v of the difference u - u_s that the step would otherwise
   * leave; the paper's velocity correction u = alpha_f u_hat + alpha_s u_s (Eq. 23)
   * is the explicit form of the same blend. Inside the momentum solve the projection
   * that follows sees the constrained velocity (doc/method.md, "Particles in the
   * flow").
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

    /// kappa per unit solid fraction and density, c_v / ((1 - c_v) dt) [1/s].
    double rate() const;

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
    double                                        penalty_rate = 0;
    /// Scratch of evaluate(), which the fluid calls cell by cell from one thread.
    mutable std::vector<std::vector<typename SolidFraction<dim>::Share>> shares;
  };
} // namespace riprap
