#pragma once

#include <riprap/coupling/rigid_body_penalty.h>
#include <riprap/coupling/solid_fraction.h>
#include <riprap/fluid/navier_stokes_projection.h>

#include <Eigen/Dense>

#include <vector>

namespace riprap {
  /**
   * The fluid's force and torque (about the centroid) on each clump, in two forms
   * from the same quadrature data, summed over the ranks.
   *
   * Stress divergence (Shen et al. 2022, Eq. 19-20): F = int H (-grad p + div tau),
   * by parts int (p I - tau) grad H, the smoothed surface traction, plus the buoyancy
   * -rho_ref V g of the hydrostatic part that p_rgh leaves out. H is alpha_s moved
   * out onto the mask's outer edge (SolidFraction::Share::traction_gradient): within
   * that edge the penalisation holds the fluid rigid, and a rigid motion has no
   * viscous stress (with H = alpha_s and the mask a quarter of the way in, a sphere's
   * settling force fell to 0.80 of its weight; doc/method.md).
   *
   * Momentum exchange: what the penalisation takes from the fluid, int kappa (u - u_s),
   * plus the change over the step of the momentum of the fluid inside the clump,
   * d/dt int alpha_s rho u (from the fluid's own velocity, as Kempe & Froehlich 2012,
   * rather than the clump's), less the body force the fluid inside carries,
   * int alpha_s f, and the same -rho_ref V g. What the fluid loses the clump gains.
   * The penalisation balances the pressure the momentum solve saw, p^n extrapolated
   * by the BDF history of the increments; the force takes the end of the step's
   * pressure in its place, int alpha_s grad(p# - p^(n+1)), so that the pressure's
   * share of the added mass acts in the step that accelerates the clump instead of
   * through the extrapolated increments a step later, which swung a light clump's
   * speed with a period of 4 steps (doc/method.md, "Force and torque").
   * (The fluid's own BDF2 derivative, int alpha_s rho (du/dt + grad u u), in place of
   * the first-order difference made a sphere of half the fluid's density unstable.)
   */
  template <int dim>
  class HydrodynamicLoads
  {
  public:
    /// @p reference_density: the density whose hydrostatic pressure p_rgh leaves out.
    HydrodynamicLoads(const SolidFraction<dim>      &solids,
                      const RigidBodyPenalty<dim>   &penalty,
                      const dealii::Quadrature<dim> &quadrature,
                      const dealii::Tensor<1, dim>  &gravity,
                      double                         reference_density);

    /// After the fluid step that ended at @p time, of length @p dt (0 at the start: no
    /// change of the inner momentum yet); collective.
    void compute(const NavierStokesProjection<dim> &flow, double time, double dt);

    struct Loads
    {
      std::vector<Eigen::Vector3d> force, torque;
    };
    const Loads &momentum_exchange() const;
    const Loads &stress_divergence() const;

    /// Both loads and the inner momentum of each clump, for a checkpoint.
    std::vector<double> history() const;
    void                restore_history(const std::vector<double> &values);

  private:
    const SolidFraction<dim>     &solids;
    const RigidBodyPenalty<dim>  &penalty;
    const dealii::Quadrature<dim> quadrature;
    const Eigen::Vector3d         gravity;
    const double                  reference_density;
    Loads                         exchange, stress;
    /// int alpha_s rho u and int alpha_s rho r x u of each clump after the last step.
    std::vector<Eigen::Vector3d> inner_momentum, inner_angular_momentum;
  };
} // namespace riprap
