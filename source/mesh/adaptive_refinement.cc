#include <riprap/mesh/adaptive_refinement.h>

#include <deal.II/base/mpi.h>
#include <deal.II/distributed/grid_refinement.h>

#include <algorithm>
#include <limits>

namespace riprap {
  template <int dim>
  void AdaptiveRefinement<dim>::declare_parameters(dealii::ParameterHandler &prm)
  {
    using namespace dealii::Patterns;
    ScopedSubsection section(prm, "refinement");
    prm.declare_entry("every",
                      "0",
                      Integer(0),
                      "Adapt the mesh every this many time steps; 0 keeps it fixed.");
    prm.declare_entry("min level",
                      "0",
                      Integer(0, 20),
                      "Coarsest refinement level a cell may have (0: the coarse mesh).");
    prm.declare_entry(
      "max level", "0", Integer(0, 20), "Finest refinement level a cell may reach.");
    prm.declare_entry(
      "refine fraction",
      "0.3",
      Double(0, 1),
      "Fraction of the cells with the largest indicator refined each time.");
    prm.declare_entry(
      "coarsen fraction",
      "0.1",
      Double(0, 1),
      "Fraction of the cells with the smallest indicator coarsened each time.");
    prm.declare_entry("max cells",
                      "0",
                      Integer(0),
                      "Stop refining once the mesh would exceed about this many cells "
                      "(0: no limit).");
    prm.declare_entry(
      "indicators",
      "kelly velocity",
      List(Selection("kelly velocity|free surface|particle surface|particle wake")),
      "Refinement indicators: 'kelly velocity' (scaled to a maximum of "
      "1, summed with the other such indicators, the top and bottom "
      "fractions flagged) and the bands 'free surface' (cells near "
      "alpha_1 = 1/2, at free surface max level), 'particle "
      "surface' (cells near a clump's surface, at max level) and "
      "'particle wake' (cells behind each moving clump, at particle "
      "wake level), the rest coarsened unless another indicator "
      "keeps them.");
    prm.declare_entry("free surface band cells",
                      "3",
                      Integer(1, 100),
                      "Half-width of the free-surface band in cells of its level. "
                      "Without 'bands look ahead' it must exceed the distance the "
                      "surface travels between two adaptations ('every' steps at the "
                      "CFL number).");
    prm.declare_entry("free surface max level",
                      "-1",
                      Integer(-1, 20),
                      "Level of the cells of the free-surface band, between min level "
                      "and max level; -1: max level. Below it the surface lies in "
                      "cells coarser than the finest except where another band "
                      "refines them.");
    prm.declare_entry("particle band cells",
                      "3",
                      Integer(1, 100),
                      "Half-width of the band around the clumps' surfaces in cells of "
                      "max level. The band always covers where each clump moves, at its "
                      "velocity, until the next adaptation.");
    prm.declare_entry("particle wake length",
                      "4",
                      Double(0, 1000),
                      "With the indicator 'particle wake': how far the wake band trails "
                      "each clump against its velocity, in diameters of the clump's "
                      "circumscribed sphere; the band is that sphere, widened by "
                      "'particle band cells' cells of its level, swept back over this "
                      "length, so that the wake's vortices are resolved where they "
                      "form. Clumps at rest have none.");
    prm.declare_entry("particle wake level",
                      "-1",
                      Integer(-1, 20),
                      "Level of the cells of the wake band, between min level and max "
                      "level; -1: max level.");
    prm.declare_entry("bands look ahead",
                      "false",
                      Bool(),
                      "Widen the bands ahead of their moving surface by the distance it "
                      "travels in 'every' steps of the last step's length, so that it "
                      "stays a band's width from coarser cells until the next "
                      "adaptation.");
  }

  template <int dim>
  void AdaptiveRefinement<dim>::parse_parameters(const ParameterFile &file)
  {
    auto            &prm = file.handler();
    ScopedSubsection section(prm, "refinement");
    every                   = prm.get_integer("every");
    minimum_level           = prm.get_integer("min level");
    maximum_level           = prm.get_integer("max level");
    refine_fraction         = prm.get_double("refine fraction");
    coarsen_fraction        = prm.get_double("coarsen fraction");
    max_cells               = prm.get_integer("max cells");
    requested               = split_list(prm.get("indicators"), ',');
    free_surface_band_cells = prm.get_integer("free surface band cells");
    particle_band_cells     = prm.get_integer("particle band cells");
    bands_look_ahead        = prm.get_bool("bands look ahead");
    const int surface_level = prm.get_integer("free surface max level");
    free_surface_level      = surface_level < 0 ? maximum_level : surface_level;
    wake_length             = prm.get_double("particle wake length");
    const int level_of_wake = prm.get_integer("particle wake level");
    wake_level              = level_of_wake < 0 ? maximum_level : level_of_wake;
    if (minimum_level > maximum_level)
      file.fail("refinement/min level",
                "min level " + std::to_string(minimum_level) + " is above max level " +
                  std::to_string(maximum_level));
    for (const auto &[key, level] :
         {std::make_pair("free surface max level", free_surface_level),
          std::make_pair("particle wake level", wake_level)})
      if (level > maximum_level || level < minimum_level)
        file.fail(std::string("refinement/") + key,
                  std::string(key) + " " + std::to_string(level) +
                    " is outside min level " + std::to_string(minimum_level) +
                    " to max level " + std::to_string(maximum_level));
    if (refine_fraction + coarsen_fraction > 1)
      file.fail("refinement/coarsen fraction",
                "refine fraction + coarsen fraction must not exceed 1");
    if (every > 0 && requested.empty())
      file.fail("refinement/indicators", "adaptive refinement needs an indicator");
  }

  template <int dim>
  void AdaptiveRefinement<dim>::add_indicator(const std::string &name,
                                              const Indicator   &indicator)
  {
    if (std::find(requested.begin(), requested.end(), name) != requested.end())
      indicators.emplace_back(name, indicator);
  }

  template <int dim>
  typename AdaptiveRefinement<dim>::BandWidth AdaptiveRefinement<dim>::free_surface_band()
    const
  {
    return {free_surface_band_cells, free_surface_level, bands_look_ahead};
  }

  template <int dim>
  typename AdaptiveRefinement<dim>::BandWidth AdaptiveRefinement<dim>::particle_band()
    const
  {
    return {particle_band_cells, maximum_level, true};
  }

  template <int dim>
  typename AdaptiveRefinement<dim>::BandWidth AdaptiveRefinement<dim>::particle_wake()
    const
  {
    return {particle_band_cells, wake_level, true};
  }

  template <int dim>
  double AdaptiveRefinement<dim>::particle_wake_length() const
  {
    return wake_length;
  }

  template <int dim>
  void AdaptiveRefinement<dim>::add_band(const std::string &name,
                                         const BandWidth   &width,
                                         const Band        &band)
  {
    if (std::find(requested.begin(), requested.end(), name) != requested.end())
      bands.push_back({name, width, band});
  }

  template <int dim>
  void AdaptiveRefinement<dim>::check_indicators(const ParameterFile &file) const
  {
    if (every == 0)
      return;
    for (const auto &name : requested)
      if (std::none_of(indicators.begin(),
                       indicators.end(),
                       [&](const auto &entry) {
                         return entry.first == name;
                       }) &&
          std::none_of(bands.begin(), bands.end(), [&](const auto &entry) {
            return entry.name == name;
          }))
        file.fail("refinement/indicators",
                  "the indicator '" + name + "' needs a module this scene does not have");
  }

  template <int dim>
  bool AdaptiveRefinement<dim>::due(const unsigned int step) const
  {
    return every > 0 && step % every == 0;
  }

  template <int dim>
  unsigned int AdaptiveRefinement<dim>::initial_adaptations() const
  {
    return every > 0 && !bands.empty() ? maximum_level : 0;
  }

  template <int dim>
  void AdaptiveRefinement<dim>::mark_cells(
    dealii::parallel::distributed::Triangulation<dim> &triangulation,
    const double                                       time_step,
    const Indicators                                   asked) const
  {
    const bool with_indicators = asked == Indicators::all && !indicators.empty();
    if (with_indicators)
      {
        dealii::Vector<float> total(triangulation.n_active_cells());
        dealii::Vector<float> single(triangulation.n_active_cells());
        for (const auto &entry : indicators)
          {
            single = 0;
            entry.second(single);
            const double largest =
              dealii::Utilities::MPI::max(static_cast<double>(single.linfty_norm()),
                                          triangulation.get_communicator());
            if (largest > 0)
              total.add(1.0 / largest, single);
          }
        dealii::parallel::distributed::GridRefinement::refine_and_coarsen_fixed_number(
          triangulation,
          total,
          refine_fraction,
          coarsen_fraction,
          max_cells > 0 ? dealii::types::global_cell_index(max_cells)
                        : std::numeric_limits<dealii::types::global_cell_index>::max());
      }

    if (!bands.empty())
      {
        // Each cell's level as the bands want it, plus one: 0 outside every band.
        dealii::Vector<float> wanted(triangulation.n_active_cells());
        dealii::Vector<float> band(triangulation.n_active_cells());
        for (const auto &entry : bands)
          {
            band = 0;
            entry.band(entry.width.cells,
                       entry.width.level,
                       entry.width.always_looks_ahead ? every * time_step : 0,
                       band);
            for (unsigned int i = 0; i < band.size(); ++i)
              if (band[i] > 0)
                wanted[i] = std::max(wanted[i], entry.width.level + 1.0f);
          }
        for (const auto &cell : triangulation.active_cell_iterators())
          if (cell->is_locally_owned())
            {
              const int level = static_cast<int>(wanted[cell->active_cell_index()]) - 1;
              if (cell->level() <= level)
                {
                  cell->clear_coarsen_flag();
                  if (cell->level() < level)
                    cell->set_refine_flag();
                }
              else if (!with_indicators)
                cell->set_coarsen_flag();
            }
      }

    for (const auto &cell : triangulation.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          if (cell->level() >= static_cast<int>(maximum_level))
            cell->clear_refine_flag();
          if (cell->level() <= static_cast<int>(minimum_level))
            cell->clear_coarsen_flag();
          if (cell->level() < static_cast<int>(minimum_level))
            cell->set_refine_flag();
        }
  }

  template class AdaptiveRefinement<2>;
  template class AdaptiveRefinement<3>;
} // namespace riprap
