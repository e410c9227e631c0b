#pragma once

#include <riprap/dem/particle_system.h>

#include <deal.II/base/bounding_box.h>
#include <deal.II/base/quadrature.h>
#include <deal.II/base/tensor.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/fe/mapping.h>
#include <deal.II/grid/grid_tools_cache.h>
#include <deal.II/lac/vector.h>

#include <Eigen/Dense>
#include <boost/signals2/connection.hpp>

#include <functional>
#include <vector>

namespace riprap {
  /// The smoothed Heaviside of the solid fraction: 0 for s <= -eps, 1 for s >= eps,
  /// (1 + s/eps + sin(pi s/eps)/pi) / 2 between (continuous slope at both ends).
  double smoothed_heaviside(double s, double eps);
  /// Its derivative, (1 + cos(pi s/eps)) / (2 eps) for |s| < eps.
  double smoothed_delta(double s, double eps);

  /**
   * The solid fraction 1 - alpha_f of every clump at the quadrature points of the fluid
   * mesh: alpha_s = H_eps(-d), with d the signed distance to the union of the clump's
   * sub-spheres, min_i (|x - c_i| - r_i), so that a point inside several sub-spheres of
   * one clump counts once. eps is half the smoothing width times the edge of the cell
   * the point lies in.
   *
   * Only cells near a clump are visited: each clump's bounding sphere (circumscribed
   * radius plus the smoothing) is looked up in an R-tree of this rank's cell boxes, so
   * the cost grows with the cells touched, not with cells times clumps.
   *
   * Smoothing a sphere's surface adds about 0.39 eps^2 / R^2 of its volume (the second
   * moment of the smoothed delta), and the quadrature adds its own error: 0.6 % at 8
   * cells per diameter, which a density ratio of 1.01 turns into 60 % of the net
   * weight. With the volume correction each clump's distance is offset by delta,
   * Newton steps on V(delta) = V_clump with dV/ddelta the integral of |grad alpha_s|
   * until the integral of alpha_s over the quadrature the fluid uses holds the clump's
   * volume to 1e-12, so that buoyancy and the fluid inside agree with the DEM's mass.
   */
  template <int dim>
  class SolidFraction
  {
  public:
    using CellIterator = typename dealii::Triangulation<dim>::active_cell_iterator;

    /// One clump's part at one point.
    struct Share
    {
      unsigned int           clump;
      double                 fraction;
      dealii::Tensor<1, dim> gradient;
      /// The penalisation's mask: the same smoothed Heaviside centred `mask_offset`
      /// eps further in (with 1: 0 outside the surface and 1 deeper than 2 eps).
      double mask;
      /// The gradient of the same smoothed Heaviside centred one eps outside the mask's
      /// outer edge, (2 - mask_offset) eps outside the surface, so that it ends where
      /// the mask begins: the stress-divergence form weighs the fluid's traction with
      /// it, where the penalisation leaves the fluid free (from the mask's edge in, it
      /// holds it rigid, without viscous stress); zero unless evaluate() was asked for
      /// the traction.
      dealii::Tensor<1, dim> traction_gradient;
    };

    /// @p quadrature is the one the fluid assembles with.
    SolidFraction(const dealii::parallel::distributed::Triangulation<dim> &triangulation,
                  const dealii::Mapping<dim>                              &mapping,
                  const dealii::Quadrature<dim>                           &quadrature,
                  double smoothing_cells,
                  double mask_offset,
                  bool   correct_volumes);

    /// Find the cells near every clump at its current position and, with the volume
    /// correction, update the offsets (collective).
    void update(const dem::ParticleSystem &particles);

    /// The cells of this rank near a clump, as found by the last update().
    const std::vector<CellIterator> &cells() const;
    /// Of those, the cells in which evaluate() gives some point a share: where a
    /// clump's smoothing layer (and, with @p traction, the traction's) reaches.
    std::vector<CellIterator> cells_with_shares(bool traction) const;
    bool                      near_clump(const CellIterator &cell) const;

    /// The parts of the clumps near @p cell at @p points, one list per point holding
    /// the clumps whose fraction is positive there. With @p traction also those whose
    /// traction layer reaches the point, and each share's traction_gradient (only the
    /// loads need them; without, traction_gradient is zero).
    void evaluate(const CellIterator                    &cell,
                  const std::vector<dealii::Point<dim>> &points,
                  std::vector<std::vector<Share>>       &shares,
                  bool                                   traction = false) const;

    /// The edge length of @p cell as the smoothing sees it.
    double cell_edge(const CellIterator &cell) const;

    /// U + omega x (x - X) of @p clump at @p point.
    dealii::Tensor<1, dim> rigid_velocity(unsigned int              clump,
                                          const dealii::Point<dim> &point) const;
    /// The centroid of @p clump.
    dealii::Point<dim> centroid(unsigned int clump) const;
    unsigned int       n_clumps() const;

    /// The integral of each clump's fraction at the last update, over all ranks, and
    /// the volume of the clump.
    const std::vector<double> &integrated_volumes() const;
    const std::vector<double> &clump_volumes() const;

    /**
     * The refinement band around the clumps' surfaces as the last update() saw them:
     * 1 for this rank's active cells within @p cells cells of @p level of a surface
     * (or where it moves within @p lookahead seconds at the clump's velocity), 0
     * elsewhere; cells deep inside a clump are not in the band.
     */
    void surface_band(unsigned int           cells,
                      unsigned int           level,
                      double                 lookahead,
                      dealii::Vector<float> &band) const;

    /**
     * The refinement band of the clumps' wakes: 1 for this rank's active cells that
     * meet a cylinder with round ends trailing each moving clump, of the radius of
     * its circumscribed sphere widened by @p cells cells of @p level, from its
     * centre (or from where it moves within @p lookahead seconds) back against its
     * velocity over @p diameters of those spheres' diameters; 0 elsewhere and behind
     * clumps at rest.
     */
    void wake_band(double                 diameters,
                   unsigned int           cells,
                   unsigned int           level,
                   double                 lookahead,
                   dealii::Vector<float> &band) const;

    /// The cell averages of the total solid fraction (capped at 1), per active cell, as
    /// the last update() integrated them.
    void cell_averages(dealii::Vector<float> &averages) const;

    /// A cell of this rank at a clump: its centre inside the clump or within a number
    /// of the cell's edges outside its surface.
    using CellVisitor = std::function<void(
      const CellIterator &cell, unsigned int clump, double distance, double edge)>;
    /// Calls @p visit for each cell of this rank whose centre lies inside a clump or
    /// within @p cells of its own edges outside the clump's surface, with the signed
    /// distance of the centre to that surface (negative inside) and the cell's edge.
    void visit_cells_around(double cells, const CellVisitor &visit) const;

  private:
    /// A lower bound of the distance to @p clump's sub-spheres over @p box (without the
    /// clump's offset): their nearest approach to the box, less their radii.
    double box_distance_to_spheres(unsigned int                    clump,
                                   const dealii::BoundingBox<dim> &box) const;
    /// The signed distance to @p clump's surface and its gradient at @p x.
    double distance(unsigned int           clump,
                    const Eigen::Vector3d &x,
                    Eigen::Vector3d       &normal) const;
    /// distance() without the clump's offset: what the Newton steps of one update()
    /// share.
    double distance_to_spheres(unsigned int           clump,
                               const Eigen::Vector3d &x,
                               Eigen::Vector3d       &normal) const;
    /// The distance from a pair's cell box to its clump, less the clump's offset:
    /// box_distance_to_spheres() once per update().
    double        pair_box_distance(unsigned int                    pair,
                                    unsigned int                    clump,
                                    const dealii::BoundingBox<dim> &box) const;
    const double *quadrature_distances(
      unsigned int                           pair,
      unsigned int                           clump,
      const std::vector<dealii::Point<dim>> &points) const;
    void   compute_shares(const CellIterator                    &cell,
                          const std::vector<dealii::Point<dim>> &points,
                          std::vector<std::vector<Share>>       &shares,
                          bool                                   traction) const;
    double cell_epsilon(const CellIterator &cell) const;
    /// The shortest edge of @p cell's descendants at @p level (its own if coarser).
    double edge_at_level(const CellIterator &cell, unsigned int level) const;
    /// The largest edge_at_level() any cell of the mesh can have.
    double largest_edge_at_level(unsigned int level) const;
    /// The cells of this rank whose boxes meet a box of half-width @p margin about the
    /// centroid of @p clump.
    std::vector<std::pair<dealii::BoundingBox<dim>, CellIterator>> cells_around(
      unsigned int clump, double margin) const;
    /// The cells of this rank whose boxes meet the box from @p low to @p high.
    std::vector<std::pair<dealii::BoundingBox<dim>, CellIterator>> cells_in_box(
      const dealii::Point<dim> &low, const dealii::Point<dim> &high) const;
    /// The integrals of alpha_s and |grad alpha_s| of each clump at the offsets, and
    /// the near cells' averages of the total solid fraction (capped at 1).
    void integrate(std::vector<double> &volumes, std::vector<double> &areas);

    const dealii::parallel::distributed::Triangulation<dim> &triangulation;
    const dealii::Mapping<dim>                              &mapping;
    const dealii::Quadrature<dim>                            quadrature;
    const double                                             smoothing_cells;
    const double                                             mask_offset;
    /// Where the traction layer is centred, in eps outside the surface: one eps beyond
    /// the mask's outer edge, so that the layer ends where the mask begins.
    const double                       traction_offset;
    const bool                         correct_volumes;
    dealii::GridTools::Cache<dim>      cache;
    boost::signals2::scoped_connection mesh_connection;
    bool                               mesh_changed = true;
    double                             largest_edge = 0;
    /// The largest shortest edge over the cells, at the coarse mesh's level.
    double largest_coarse_edge = 0;

    // The clumps as the last update saw them.
    std::vector<Eigen::Vector3d> clump_position, clump_velocity, clump_omega;
    std::vector<double>          bounding_radius;
    std::vector<double>          offset;
    std::vector<double>          volume, integrated;
    std::vector<unsigned int> first_sphere; // spheres of clump k: [first[k], first[k+1])
    std::vector<Eigen::Vector3d> sphere_centre;
    std::vector<double>          sphere_radius;

    std::vector<CellIterator>              near_cells;
    std::vector<std::vector<unsigned int>> clumps_of_near_cell;
    std::vector<int>                       slot_of_cell; // by active cell index, -1: none
    /// By slot: the cell's average solid fraction, from the last integrate().
    std::vector<double> near_cell_average;

    // The geometry of this rank's cells, by active cell index, from the last mesh
    // change: the assemblies ask for it at every quadrature point's cell, every step.
    std::vector<double> owned_cell_measure, owned_cell_edge, owned_cell_shortest_edge;
    std::vector<dealii::Point<dim>> owned_cell_centre;

    // The sub-sphere distances and their normals at the points of `quadrature` for each
    // pair of a near cell and one of its clumps, from one update() to the next: its
    // Newton steps, the penalisation's and the loads' shares use them. The pairs of
    // slot i are [first_pair_of_slot[i], first_pair_of_slot[i + 1]); by pair, where
    // its distances begin (-1: not yet computed). slot_first_point tells the
    // quadrature's points from others.
    std::vector<unsigned int>            first_pair_of_slot;
    mutable std::vector<long>            pair_distance_start;
    mutable std::vector<double>          box_distance_of_pair; // NaN: not yet computed
    mutable std::vector<double>          sphere_distances;
    mutable std::vector<Eigen::Vector3d> sphere_normals;
    std::vector<dealii::Point<dim>>      slot_first_point;

    // The penalisation's shares (without traction) of each near cell at the points of
    // `quadrature`, until the next update(): the momentum step and the projection ask
    // for them several times a step. By slot, where its points' share ranges begin in
    // share_range_end (-1: not yet asked).
    mutable std::vector<long>         share_cache_start;
    mutable std::vector<unsigned int> share_range_end;
    mutable std::vector<Share>        cached_shares;
  };
} // namespace riprap
