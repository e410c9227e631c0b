#pragma once

#include <riprap/core/parameter_file.h>

#include <deal.II/distributed/tria.h>
#include <deal.II/lac/vector.h>

#include <functional>
#include <string>
#include <vector>

namespace riprap {
  /**
   * Adaptive refinement between levels: every `every` steps the indicators that the
   * scene has plugged in are evaluated, each scaled to a maximum of 1 and summed, and
   * the top and bottom fractions of cells are flagged, within `min level` and
   * `max level`; bands (the free surface, the particles) then hold their cells at
   * their level (`max level`, or `free surface max level` for the free surface). The
   * indicators are functions filling one value per active cell, so that this module knows
   * no field (Kelly on velocity, the free-surface and particle-surface bands).
   */
  template <int dim>
  class AdaptiveRefinement
  {
  public:
    using Indicator = std::function<void(dealii::Vector<float> &)>;
    /// A band: fills 1 for the active cells that must be at the band's level, 0
    /// elsewhere, given the band's half-width in cells of that level, the level, and the
    /// time until the next adaptation, over which the band should also cover where its
    /// surface moves (0: where it is now).
    using Band = std::function<void(
      unsigned int cells, unsigned int level, double lookahead, dealii::Vector<float> &)>;

    static void declare_parameters(dealii::ParameterHandler &prm);
    void        parse_parameters(const ParameterFile &file);

    /// Indicators named in `indicators` that the scene can provide.
    void add_indicator(const std::string &name, const Indicator &indicator);

    /// How wide a band is, the level of its cells, and whether it always looks ahead
    /// (else only with `bands look ahead`).
    struct BandWidth
    {
      unsigned int cells;
      unsigned int level;
      bool         always_looks_ahead;
    };
    /// The widths of the bands riprap knows, as the file sets them.
    BandWidth free_surface_band() const;
    BandWidth particle_band() const;
    BandWidth particle_wake() const;
    /// How far the wake band trails each clump, in its circumscribed diameters.
    double particle_wake_length() const;

    /// A band named in `indicators` that the scene can provide: the cells in it are
    /// refined to the band's level and kept there; without a fraction-based indicator the
    /// cells outside every band are coarsened.
    void add_band(const std::string &name, const BandWidth &width, const Band &band);

    /// Check that every indicator asked for in the file was provided.
    void check_indicators(const ParameterFile &file) const;

    bool due(unsigned int step) const;

    /// Adaptations that bring a band from the coarse mesh to `max level`, for the
    /// initial state (0 without bands).
    unsigned int initial_adaptations() const;

    /// Which indicators mark_cells() asks: all of them, or only the bands, for the
    /// initial mesh on which the fields of the other indicators do not exist yet.
    enum class Indicators
    {
      all,
      bands_only
    };

    /// Set refine and coarsen flags on @p triangulation (execution is the caller's);
    /// @p time_step, the last one, sets how far ahead the bands look.
    void mark_cells(dealii::parallel::distributed::Triangulation<dim> &triangulation,
                    double                                             time_step = 0,
                    Indicators asked = Indicators::all) const;

  private:
    unsigned int                                   every            = 0;
    unsigned int                                   minimum_level    = 0;
    unsigned int                                   maximum_level    = 0;
    double                                         refine_fraction  = 0.3;
    double                                         coarsen_fraction = 0.1;
    unsigned int                                   max_cells        = 0;
    std::vector<std::string>                       requested;
    std::vector<std::pair<std::string, Indicator>> indicators;
    struct NamedBand
    {
      std::string name;
      BandWidth   width;
      Band        band;
    };
    std::vector<NamedBand> bands;
    unsigned int           free_surface_band_cells = 3;
    unsigned int           free_surface_level      = 0;
    unsigned int           particle_band_cells     = 3;
    double                 wake_length             = 0;
    unsigned int           wake_level              = 0;
    bool                   bands_look_ahead        = false;
  };
} // namespace riprap
