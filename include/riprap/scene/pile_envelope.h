#pragma once

#include <riprap/dem/particle_system.h>

#include <deal.II/distributed/tria.h>
#include <deal.II/lac/vector.h>

#include <functional>
#include <vector>

namespace riprap {
  /**
   * The region a heap of clumps filled at the start, seen along y: below its initial
   * surface profile (the highest sub-sphere top in each of a number of columns along
   * x, dem::surface_profile), over the whole width. It stays where it was when the
   * clumps move, so that what flows into it is seepage into the pile.
   */
  class PileEnvelope
  {
  public:
    PileEnvelope(const dem::ParticleSystem &system,
                 double                     x_low,
                 double                     x_high,
                 unsigned int               bins,
                 double                     floor);

    /// Whether a point (x, ..., z last) lies in the envelope.
    template <int dim>
    bool contains(const dealii::Point<dim> &point) const;

    /// The water and the air in the envelope's pores, outside the clumps.
    struct PoreVolumes
    {
      double water = 0, air = 0;
    };

    /**
     * The pores' water, sum of alpha (1 - s) |K| over the cells K whose centre lies in
     * the envelope, and their air, sum of (1 - alpha) (1 - s) |K|, from the cells'
     * water fraction alpha and solid fraction s (indexed by active cell); collective.
     */
    template <int dim>
    PoreVolumes pore_volumes(
      const dealii::parallel::distributed::Triangulation<dim> &triangulation,
      const std::function<
        double(const typename dealii::Triangulation<dim>::active_cell_iterator &)>
                                  &water_fraction,
      const dealii::Vector<float> &solid_fraction) const;

  private:
    double              x_low, width, floor;
    std::vector<double> top;
  };
} // namespace riprap
