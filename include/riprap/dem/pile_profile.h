#pragma once

#include <riprap/dem/particle_system.h>

#include <vector>

namespace riprap::dem {
  /// The shape of a heap of clumps resting on a floor z = floor, seen along y.
  struct PileProfile
  {
    double height   = 0; // highest surface point above the floor [m]
    double slope    = 0; // angle of the flank between 20 % and 80 % of the height [deg]
    double porosity = 0; // void fraction below the surface profile, skin excluded
    double length   = 0; // from the flank's toe to the wall it rises towards [m]
  };

  /**
   * The highest sub-sphere top above @p floor in each of @p bins columns along x
   * between @p x_low and @p x_high (0 where a column holds no sphere).
   */
  std::vector<double> surface_profile(const ParticleSystem &system,
                                      double                x_low,
                                      double                x_high,
                                      unsigned int          bins,
                                      double                floor);

  /**
   * Measure a heap: the surface profile h(x) is the highest sub-sphere top in each of
   * @p bins columns between @p x_low and @p x_high; the slope is fitted (least squares)
   * to the columns whose height lies between 20 % and 80 % of the maximum; the bottom
   * length runs from the toe of that fitted line (where it meets the floor) to the
   * end of the range it rises towards (a heap against a wall, as a triangle). The
   * porosity is sampled on a grid below h(x) minus one circumscribed clump radius (so
   * that the rough surface layer does not count as void), over the channel's width
   * [@p y_low, @p y_high].
   */
  PileProfile measure_pile(const ParticleSystem &system,
                           double                x_low,
                           double                x_high,
                           unsigned int          bins,
                           double                floor,
                           double                y_low,
                           double                y_high);
} // namespace riprap::dem
