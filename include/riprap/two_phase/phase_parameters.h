#pragma once

#include <riprap/core/parameter_file.h>
#include <riprap/fluid/drag_limit.h>

#include <deal.II/base/point.h>

#include <functional>
#include <string>
#include <vector>

namespace riprap {
  /// One piece of the initial water: the water is the union of all pieces.
  struct WaterRegion
  {
    enum class Kind
    {
      box,        ///< corners first, second
      sphere,     ///< centre first, radius value
      half_space, ///< n.x <= value with n = first
      function    ///< expression > 0
    };
    Kind                kind = Kind::box;
    std::vector<double> first, second;
    double              value = 0;
    std::string         expression;
  };

  /// The `phases` subsection: the two fluids, the initial water and the numerics of
  /// the phase transport. Its presence makes a scene two-phase.
  struct PhaseParameters
  {
    static void declare_parameters(dealii::ParameterHandler &prm);
    void        parse_parameters(const ParameterFile &file, unsigned int dim);

    double                   water_density   = 1000;
    double                   water_viscosity = 1e-3;
    double                   air_density     = 1.2;
    double                   air_viscosity   = 1.8e-5;
    double                   surface_tension = 0.07;
    std::vector<WaterRegion> initial_water;
    std::string              inflow_water_fraction = "0";
    double                   compression           = 1;
    double                   max_courant           = 0.5;
    /// Transport steps per flow step, at most; each within max_courant.
    unsigned int max_substeps    = 1;
    double       smoothing_cells = 2;
    double       contact_angle   = 90; ///< degrees, measured in the water
    /// The momentum's mass and convection take the density from alpha_s (continuous)
    /// rather than from the cell's alpha_1; gravity always from alpha_1.
    bool nodal_momentum_density = true;
    /// With the nodal density: how the drag of the energy-consistent form is limited.
    DragLimit momentum_drag = DragLimit::cell;
  };

  /// Whether a point lies in the initial water.
  template <int dim>
  std::function<bool(const dealii::Point<dim> &)> water_indicator(
    const std::vector<WaterRegion> &regions);
} // namespace riprap
