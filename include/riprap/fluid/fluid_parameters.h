#pragma once

#include <riprap/core/parameter_file.h>

#include <optional>
#include <string>
#include <vector>

namespace riprap {
  /// The `fluid` subsection: material, initial state, discretisation and solvers.
  struct FluidParameters
  {
    static void declare_parameters(dealii::ParameterHandler &prm);
    void        parse_parameters(const ParameterFile &file, unsigned int dim);

    double              density   = 1;
    double              viscosity = 1e-3;
    std::vector<double> gravity;
    std::string         body_force;
    std::string         initial_velocity;
    std::string         initial_pressure;
    unsigned int        velocity_degree       = 2;
    bool                rotational            = true;
    double              linear_tolerance      = 1e-8;
    unsigned int        max_linear_iterations = 3000;
    enum class MomentumPreconditioner
    {
      automatic, ///< chosen by the scene (see .cc)
      amg,
      ilu,
      jacobi,
      matrix_free ///< Jacobi, no matrix (MomentumOperator)
    };
    MomentumPreconditioner momentum_preconditioner = MomentumPreconditioner::automatic;
    unsigned int           momentum_rebuild        = 10;
    /// Stabilisation of the momentum step; grad_div empty: chosen by the scene (see
    /// .cc).
    std::optional<double> grad_div;
    /// Whether the grad-div term acts in the denser phase outside the surface's band
    /// too; else, where the density varies, only in the band and the lighter phase.
    /// Empty: chosen by the scene (see .cc).
    std::optional<bool> grad_div_in_heavy_phase;
    double              entropy_viscosity = 0;
    double              entropy_residual  = 1;
    enum class NoSlipWalls
    {
      automatic, ///< chosen by the scene (see .cc)
      strong,
      weak
    };
    NoSlipWalls no_slip_walls = NoSlipWalls::automatic;
    double      wall_penalty  = 2;
  };
} // namespace riprap
