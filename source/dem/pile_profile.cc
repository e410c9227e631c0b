#include <riprap/dem/pile_profile.h>

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace riprap::dem {
  std::vector<double> surface_profile(const ParticleSystem &system,
                                      const double          x_low,
                                      const double          x_high,
                                      const unsigned int    bins,
                                      const double          floor)
  {
    const double        width = (x_high - x_low) / bins;
    std::vector<double> top(bins, 0.0);
    const auto         &x = system.sphere_positions();
    const auto         &r = system.sphere_radii();
    for (std::size_t s = 0; s < x.size(); ++s)
      {
        const int bin = static_cast<int>(std::floor((x[s][0] - x_low) / width));
        if (bin >= 0 && bin < static_cast<int>(bins))
          top[bin] = std::max(top[bin], x[s][2] + r[s] - floor);
      }
    return top;
  }

  PileProfile measure_pile(const ParticleSystem &system,
                           const double          x_low,
                           const double          x_high,
                           const unsigned int    bins,
                           const double          floor,
                           const double          y_low,
                           const double          y_high)
  {
    const double              width = (x_high - x_low) / bins;
    const std::vector<double> top   = surface_profile(system, x_low, x_high, bins, floor);
    const auto               &x     = system.sphere_positions();
    const auto               &r     = system.sphere_radii();
    PileProfile               pile;
    pile.height = *std::max_element(top.begin(), top.end());

    // Spheres hashed into cells of the largest diameter, to test sample points.
    double largest_radius = 0, skin = 0;
    for (const double radius : r)
      largest_radius = std::max(largest_radius, radius);
    for (unsigned int t = 0; t < system.n_types(); ++t)
      skin = std::max(skin, system.type(t).circumscribed_radius);
    const double cell = 2 * largest_radius;
    const auto   key  = [cell](const double x, const double y, const double z) {
      const auto c = [cell](const double v) {
        return static_cast<long>(std::floor(v / cell)) & 0x1fffff;
      };
      return (c(x) << 42) | (c(y) << 21) | c(z);
    };
    std::unordered_map<long, std::vector<unsigned int>> cells;
    for (std::size_t s = 0; s < x.size(); ++s)
      cells[key(x[s][0], x[s][1], x[s][2])].push_back(s);
    const auto inside = [&](const Eigen::Vector3d &p) {
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dz = -1; dz <= 1; ++dz)
            {
              const auto found =
                cells.find(key(p[0] + dx * cell, p[1] + dy * cell, p[2] + dz * cell));
              if (found != cells.end())
                for (const unsigned int s : found->second)
                  if ((p - x[s]).squaredNorm() < r[s] * r[s])
                    return true;
            }
      return false;
    };
    const double  spacing = 0.5 * largest_radius;
    unsigned long samples = 0, solid = 0;
    for (unsigned int b = 0; b < bins; ++b)
      for (double px = x_low + (b + 0.25) * width; px < x_low + (b + 1) * width;
           px += 0.5 * width)
        for (double py = y_low + 0.5 * spacing; py < y_high; py += spacing)
          for (double pz = floor + 0.5 * spacing; pz < floor + top[b] - skin;
               pz += spacing)
            {
              ++samples;
              solid += inside(Eigen::Vector3d(px, py, pz));
            }
    pile.porosity = samples > 0 ? 1 - static_cast<double>(solid) / samples : 0;

    double       s_x = 0, s_h = 0, s_xx = 0, s_xh = 0;
    unsigned int n = 0;
    for (unsigned int b = 0; b < bins; ++b)
      if (top[b] >= 0.2 * pile.height && top[b] <= 0.8 * pile.height)
        {
          const double xb = x_low + (b + 0.5) * width;
          s_x += xb;
          s_h += top[b];
          s_xx += xb * xb;
          s_xh += xb * top[b];
          ++n;
        }
    if (n >= 2 && n * s_xx - s_x * s_x > 0)
      {
        const double rise = (n * s_xh - s_x * s_h) / (n * s_xx - s_x * s_x);
        pile.slope        = std::atan(std::abs(rise)) * 180 / M_PI;
        if (rise != 0)
          {
            // The fitted flank meets the floor at its toe; the heap leans on the wall
            // the flank rises towards.
            const double toe = -(s_h - rise * s_x) / n / rise;
            pile.length      = rise > 0 ? x_high - toe : toe - x_low;
          }
      }
    return pile;
  }
} // namespace riprap::dem
