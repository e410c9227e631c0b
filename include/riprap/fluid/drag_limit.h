#pragma once

namespace riprap {
  /// With a continuous density, how much of the drag R/2 u of the energy-consistent
  /// form (R the mass balance at the points) the momentum step keeps where R > 0: the
  /// share that lets no cell's kinetic energy grow, the share that lets the whole
  /// domain's not grow (found at one step, used at the next) and no point's double in
  /// the step, or none (the advective form). doc/method.md, "Momentum with a density
  /// that moves".
  enum class DragLimit
  {
    cell,
    domain,
    none
  };
} // namespace riprap
