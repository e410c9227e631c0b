#include <riprap/coupling/eigen_vectors.h>
#include <riprap/coupling/solid_fraction.h>

#include <deal.II/base/bounding_box.h>
#include <deal.II/base/mpi.h>
#include <deal.II/fe/fe_nothing.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/numerics/rtree.h>

#include <boost/geometry/index/rtree.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace riprap {
  double smoothed_heaviside(const double s, const double eps)
  {
    if (s <= -eps)
      return 0;
    if (s >= eps)
      return 1;
    return 0.5 * (1 + s / eps + std::sin(M_PI * s / eps) / M_PI);
  }

  double smoothed_delta(const double s, const double eps)
  {
    if (std::abs(s) >= eps)
      return 0;
    return 0.5 * (1 + std::cos(M_PI * s / eps)) / eps;
  }

  namespace {
    /// The distance from @p x to the nearest point of @p box (0 inside).
    template <int dim>
    double distance_to_box(const Eigen::Vector3d &x, const dealii::BoundingBox<dim> &box)
    {
      double squared = 0;
      for (unsigned int d = 0; d < dim; ++d)
        {
          const double gap =
            std::max({box.lower_bound(d) - x[d], x[d] - box.upper_bound(d), 0.0});
          squared += gap * gap;
        }
      return std::sqrt(squared);
    }

    /// The distance from @p x to the farthest corner of @p box.
    template <int dim>
    double farthest_in_box(const Eigen::Vector3d &x, const dealii::BoundingBox<dim> &box)
    {
      double squared = 0;
      for (unsigned int d = 0; d < dim; ++d)
        {
          const double gap = std::max(std::abs(box.lower_bound(d) - x[d]),
                                      std::abs(box.upper_bound(d) - x[d]));
          squared += gap * gap;
        }
      return std::sqrt(squared);
    }
  } // namespace

  template <int dim>
  SolidFraction<dim>::SolidFraction(
    const dealii::parallel::distributed::Triangulation<dim> &triangulation,
    const dealii::Mapping<dim>                              &mapping,
    const dealii::Quadrature<dim>                           &quadrature,
    const double                                             smoothing_cells,
    const double                                             mask_offset,
    const bool                                               correct_volumes)
      : triangulation(triangulation)
      , mapping(mapping)
      , quadrature(quadrature)
      , smoothing_cells(smoothing_cells)
      , mask_offset(mask_offset)
      , traction_offset(2 - mask_offset)
      , correct_volumes(correct_volumes)
      , cache(triangulation, mapping)
  {
    mesh_connection = triangulation.signals.any_change.connect([this]() {
      mesh_changed = true;
    });
  }

  template <int dim>
  double SolidFraction<dim>::cell_epsilon(const CellIterator &cell) const
  {
    return 0.5 * smoothing_cells * cell_edge(cell);
  }

  template <int dim>
  double SolidFraction<dim>::edge_at_level(const CellIterator &cell,
                                           const unsigned int  level) const
  {
    const unsigned int index = cell->active_cell_index();
    const double       edge =
      index < owned_cell_shortest_edge.size() && owned_cell_shortest_edge[index] > 0
              ? owned_cell_shortest_edge[index]
              : cell->minimum_vertex_distance();
    return edge / std::pow(2.0, std::max(0, static_cast<int>(level) - cell->level()));
  }

  template <int dim>
  double SolidFraction<dim>::largest_edge_at_level(const unsigned int level) const
  {
    return largest_coarse_edge / std::pow(2.0, level);
  }

  template <int dim>
  double SolidFraction<dim>::cell_edge(const CellIterator &cell) const
  {
    const unsigned int index = cell->active_cell_index();
    if (index < owned_cell_edge.size() && owned_cell_edge[index] > 0)
      return owned_cell_edge[index];
    return std::pow(cell->measure(), 1.0 / dim);
  }

  template <int dim>
  double SolidFraction<dim>::distance(const unsigned int     clump,
                                      const Eigen::Vector3d &x,
                                      Eigen::Vector3d       &normal) const
  {
    return distance_to_spheres(clump, x, normal) - offset[clump];
  }

  template <int dim>
  double SolidFraction<dim>::distance_to_spheres(const unsigned int     clump,
                                                 const Eigen::Vector3d &x,
                                                 Eigen::Vector3d       &normal) const
  {
    double nearest = std::numeric_limits<double>::max();
    for (unsigned int s = first_sphere[clump]; s < first_sphere[clump + 1]; ++s)
      {
        const Eigen::Vector3d r      = x - sphere_centre[s];
        const double          length = r.norm();
        const double          d      = length - sphere_radius[s];
        if (d < nearest)
          {
            nearest = d;
            normal  = length > 0 ? Eigen::Vector3d(r / length) : Eigen::Vector3d::Zero();
          }
      }
    return nearest;
  }

  template <int dim>
  double SolidFraction<dim>::box_distance_to_spheres(
    const unsigned int clump, const dealii::BoundingBox<dim> &box) const
  {
    double nearest = std::numeric_limits<double>::max();
    for (unsigned int s = first_sphere[clump]; s < first_sphere[clump + 1]; ++s)
      nearest =
        std::min(nearest, distance_to_box(sphere_centre[s], box) - sphere_radius[s]);
    return nearest;
  }

  template <int dim>
  void SolidFraction<dim>::update(const dem::ParticleSystem &particles)
  {
    const auto        &clumps = particles.clumps();
    const unsigned int n      = clumps.size();
    clump_position.resize(n);
    clump_velocity.resize(n);
    clump_omega.resize(n);
    bounding_radius.resize(n);
    offset.resize(n, 0.0);
    volume.resize(n);
    for (unsigned int k = 0; k < n; ++k)
      {
        clump_position[k]  = clumps[k].position;
        clump_velocity[k]  = clumps[k].velocity;
        clump_omega[k]     = clumps[k].angular_velocity;
        const auto &type   = particles.type(clumps[k].type);
        bounding_radius[k] = type.circumscribed_radius;
        volume[k]          = type.volume;
      }
    sphere_centre = particles.sphere_positions();
    sphere_radius = particles.sphere_radii();
    first_sphere.assign(n + 1, 0);
    for (const unsigned int c : particles.sphere_clumps())
      ++first_sphere[c + 1];
    for (unsigned int k = 0; k < n; ++k)
      first_sphere[k + 1] += first_sphere[k];

    if (mesh_changed)
      {
        const unsigned int n_cells = triangulation.n_active_cells();
        slot_of_cell.assign(n_cells, -1);
        owned_cell_measure.assign(n_cells, 0.0);
        owned_cell_edge.assign(n_cells, 0.0);
        owned_cell_centre.assign(n_cells, dealii::Point<dim>());
        owned_cell_shortest_edge.assign(n_cells, 0.0);
        largest_edge        = 0;
        largest_coarse_edge = 0;
        for (const auto &cell : triangulation.active_cell_iterators())
          if (cell->is_locally_owned())
            {
              const unsigned int index  = cell->active_cell_index();
              owned_cell_measure[index] = cell->measure();
              owned_cell_edge[index]    = std::pow(owned_cell_measure[index], 1.0 / dim);
              owned_cell_centre[index]  = cell->center();
              owned_cell_shortest_edge[index] = cell->minimum_vertex_distance();
              largest_edge = std::max(largest_edge, owned_cell_edge[index]);
              largest_coarse_edge =
                std::max(largest_coarse_edge,
                         owned_cell_shortest_edge[index] * std::pow(2.0, cell->level()));
            }
        largest_edge =
          dealii::Utilities::MPI::max(largest_edge, triangulation.get_communicator());
        mesh_changed = false;
      }
    else
      for (const auto &cell : near_cells)
        slot_of_cell[cell->active_cell_index()] = -1;
    near_cells.clear();
    clumps_of_near_cell.clear();

    // The largest smoothing half-width at each clump bounds its volume correction.
    std::vector<double> smoothing_at_clump(n, 0.0);
    // The loads' traction layer reaches traction_offset eps beyond the fraction's.
    const double layers = 1 + traction_offset;
    for (unsigned int k = 0; k < n; ++k)
      {
        const double reach = bounding_radius[k] + std::max(offset[k], 0.0);
        const auto   found =
          cells_around(k, reach + layers * 0.5 * smoothing_cells * largest_edge);
        // A cell is near a clump when its box comes within the clump's bounding radius
        // plus the cell's own smoothing; the tree was asked with the largest smoothing.
        for (const auto &[box, cell] : found)
          {
            const double eps = cell_epsilon(cell);
            const double gap = distance_to_box(clump_position[k], box);
            if (gap > reach + layers * eps)
              continue;
            if (gap <= reach + eps)
              smoothing_at_clump[k] = std::max(smoothing_at_clump[k], eps);
            int &slot = slot_of_cell[cell->active_cell_index()];
            if (slot < 0)
              {
                slot = near_cells.size();
                near_cells.push_back(cell);
                clumps_of_near_cell.emplace_back();
              }
            clumps_of_near_cell[slot].push_back(k);
          }
      }

    first_pair_of_slot.assign(near_cells.size() + 1, 0);
    for (unsigned int slot = 0; slot < near_cells.size(); ++slot)
      first_pair_of_slot[slot + 1] =
        first_pair_of_slot[slot] + clumps_of_near_cell[slot].size();
    pair_distance_start.assign(first_pair_of_slot.back(), -1);
    box_distance_of_pair.assign(first_pair_of_slot.back(),
                                std::numeric_limits<double>::quiet_NaN());
    sphere_distances.clear();
    sphere_normals.clear();
    slot_first_point.assign(near_cells.size(), dealii::Point<dim>());
    share_cache_start.assign(near_cells.size(), -1);
    share_range_end.clear();
    cached_shares.clear();

    std::vector<double> areas;
    integrate(integrated, areas);
    if (!correct_volumes)
      return;
    // Newton steps until every clump's volume holds to 1e-12: from no offset a new
    // clump takes about four, a clump that moved by a fraction of a cell one. Only
    // clumps with more than 3 cells across their volume-equivalent diameter are
    // corrected: on a coarser mesh (before the first adaptations) the quadrature cannot
    // hold a clump's volume, and an offset found there would run away or, carried to
    // the next mesh, widen the band around it. Even resolved, the offset is a small
    // fraction of the smoothing half-width and kept within it.
    dealii::Utilities::MPI::max(
      smoothing_at_clump, triangulation.get_communicator(), smoothing_at_clump);
    std::vector<bool> resolved(n);
    bool              removed = false;
    for (unsigned int k = 0; k < n; ++k)
      {
        const double radius = std::cbrt(3 * volume[k] / (4 * dealii::numbers::PI));
        resolved[k]         = smoothing_at_clump[k] < radius / 3;
        if (!resolved[k] && offset[k] != 0)
          {
            offset[k] = 0;
            removed   = true;
          }
      }
    if (removed)
      integrate(integrated, areas);
    const auto converged = [&]() {
      for (unsigned int k = 0; k < n; ++k)
        if (resolved[k] && std::abs(integrated[k] - volume[k]) > 1e-12 * volume[k])
          return false;
      return true;
    };
    for (unsigned int step = 0; step < 8 && !converged(); ++step)
      {
        for (unsigned int k = 0; k < n; ++k)
          if (resolved[k] && areas[k] > 0)
            offset[k] = std::clamp(offset[k] + (volume[k] - integrated[k]) / areas[k],
                                   -smoothing_at_clump[k],
                                   smoothing_at_clump[k]);
        integrate(integrated, areas);
      }
  }

  template <int dim>
  std::vector<
    std::pair<dealii::BoundingBox<dim>, typename SolidFraction<dim>::CellIterator>>
  SolidFraction<dim>::cells_around(const unsigned int clump, const double margin) const
  {
    dealii::Point<dim> low, high;
    for (unsigned int d = 0; d < dim; ++d)
      {
        low[d]  = clump_position[clump][d] - margin;
        high[d] = clump_position[clump][d] + margin;
      }
    return cells_in_box(low, high);
  }

  template <int dim>
  std::vector<
    std::pair<dealii::BoundingBox<dim>, typename SolidFraction<dim>::CellIterator>>
  SolidFraction<dim>::cells_in_box(const dealii::Point<dim> &low,
                                   const dealii::Point<dim> &high) const
  {
    std::vector<std::pair<dealii::BoundingBox<dim>, CellIterator>> found;
    cache.get_locally_owned_cell_bounding_boxes_rtree().query(
      boost::geometry::index::intersects(
        dealii::BoundingBox<dim>(std::make_pair(low, high))),
      std::back_inserter(found));
    return found;
  }

  template <int dim>
  void SolidFraction<dim>::surface_band(const unsigned int     cells,
                                        const unsigned int     level,
                                        const double           lookahead,
                                        dealii::Vector<float> &band) const
  {
    band.reinit(triangulation.n_active_cells());
    for (unsigned int k = 0; k < clump_position.size(); ++k)
      {
        const double travel = lookahead * (clump_velocity[k].norm() +
                                           clump_omega[k].norm() * bounding_radius[k]);
        const double reach  = bounding_radius[k] + std::abs(offset[k]) + travel;
        for (const auto &[box, cell] :
             cells_around(k, reach + cells * largest_edge_at_level(level)))
          {
            const double width =
              cells * edge_at_level(cell, level) + travel + std::abs(offset[k]);
            // Every sub-sphere lies in the circumscribed sphere.
            if (distance_to_box(clump_position[k], box) - bounding_radius[k] > width)
              continue;
            bool near = false, inside = false;
            for (unsigned int s = first_sphere[k]; s < first_sphere[k + 1]; ++s)
              {
                near = near ||
                       distance_to_box(sphere_centre[s], box) - sphere_radius[s] <= width;
                inside = inside || farthest_in_box(sphere_centre[s], box) <
                                     sphere_radius[s] - width;
              }
            if (near && !inside)
              band[cell->active_cell_index()] = 1;
          }
      }
  }

  template <int dim>
  void SolidFraction<dim>::wake_band(const double           diameters,
                                     const unsigned int     cells,
                                     const unsigned int     level,
                                     const double           lookahead,
                                     dealii::Vector<float> &band) const
  {
    band.reinit(triangulation.n_active_cells());
    for (unsigned int k = 0; k < clump_position.size(); ++k)
      {
        const double speed = clump_velocity[k].norm();
        if (speed == 0)
          continue;
        const Eigen::Vector3d ahead = clump_position[k] + lookahead * clump_velocity[k];
        const Eigen::Vector3d behind =
          clump_position[k] -
          (diameters * 2 * bounding_radius[k] / speed) * clump_velocity[k];
        const Eigen::Vector3d axis = ahead - behind;
        const double          span = axis.squaredNorm();
        const double          reach =
          bounding_radius[k] + std::abs(offset[k]) + cells * largest_edge_at_level(level);
        dealii::Point<dim> low, high;
        for (unsigned int d = 0; d < dim; ++d)
          {
            low[d]  = std::min(ahead[d], behind[d]) - reach;
            high[d] = std::max(ahead[d], behind[d]) + reach;
          }
        for (const auto &[box, cell] : cells_in_box(low, high))
          {
            const double radius = bounding_radius[k] + std::abs(offset[k]) +
                                  cells * edge_at_level(cell, level);
            const Eigen::Vector3d centre = to_eigen(box.center());
            const auto &[lower, upper]   = box.get_boundary_points();
            const double half_diagonal   = 0.5 * lower.distance(upper);
            // The distance from the box's centre to the axis segment, less the box's
            // half-diagonal: a cell that may meet the cylinder counts.
            const double along =
              span > 0 ? std::clamp((centre - behind).dot(axis) / span, 0.0, 1.0) : 0.0;
            if ((centre - behind - along * axis).norm() - half_diagonal <= radius)
              band[cell->active_cell_index()] = 1;
          }
      }
  }

  template <int dim>
  void SolidFraction<dim>::integrate(std::vector<double> &volumes,
                                     std::vector<double> &areas)
  {
    const unsigned int n = clump_position.size();
    volumes.assign(n, 0.0);
    areas.assign(n, 0.0);
    near_cell_average.assign(near_cells.size(), 0.0);
    const dealii::FE_Nothing<dim> nothing;
    dealii::FEValues<dim>         geometry(mapping,
                                   nothing,
                                   quadrature,
                                   dealii::update_quadrature_points |
                                     dealii::update_JxW_values);
    std::vector<double>           total(quadrature.size());
    const unsigned int            n_q = quadrature.size();
    for (unsigned int slot = 0; slot < near_cells.size(); ++slot)
      {
        const auto &cell = near_cells[slot];
        geometry.reinit(cell);
        slot_first_point[slot] = geometry.quadrature_point(0);
        const double eps       = cell_epsilon(cell);
        std::fill(total.begin(), total.end(), 0.0);
        const auto                    &clumps = clumps_of_near_cell[slot];
        const dealii::BoundingBox<dim> box    = cell->bounding_box();
        for (unsigned int j = 0; j < clumps.size(); ++j)
          {
            const unsigned int k    = clumps[j];
            const unsigned int pair = first_pair_of_slot[slot] + j;
            if (pair_box_distance(pair, k, box) >= eps) // H and its gradient vanish
              continue;
            const double *distances =
              quadrature_distances(pair, k, geometry.get_quadrature_points());
            for (unsigned int q = 0; q < n_q; ++q)
              {
                const double s = offset[k] - distances[q];
                if (s <= -eps) // H and its gradient vanish
                  continue;
                const double fraction = smoothed_heaviside(s, eps);
                volumes[k] += fraction * geometry.JxW(q);
                areas[k] += smoothed_delta(s, eps) * geometry.JxW(q);
                total[q] += fraction;
              }
          }
        double solid = 0;
        for (unsigned int q = 0; q < n_q; ++q)
          solid += std::min(total[q], 1.0) * geometry.JxW(q);
        near_cell_average[slot] = solid / owned_cell_measure[cell->active_cell_index()];
      }
    const MPI_Comm communicator = triangulation.get_communicator();
    dealii::Utilities::MPI::sum(volumes, communicator, volumes);
    dealii::Utilities::MPI::sum(areas, communicator, areas);
  }

  template <int dim>
  const std::vector<typename SolidFraction<dim>::CellIterator>
    &SolidFraction<dim>::cells() const
  {
    return near_cells;
  }

  template <int dim>
  std::vector<typename SolidFraction<dim>::CellIterator>
  SolidFraction<dim>::cells_with_shares(const bool traction) const
  {
    std::vector<CellIterator> reached;
    for (unsigned int slot = 0; slot < near_cells.size(); ++slot)
      {
        const auto  &cell  = near_cells[slot];
        const double eps   = cell_epsilon(cell);
        const double reach = eps + (traction ? traction_offset * eps : 0.0);
        const dealii::BoundingBox<dim> box    = cell->bounding_box();
        const auto                    &clumps = clumps_of_near_cell[slot];
        for (unsigned int j = 0; j < clumps.size(); ++j)
          if (pair_box_distance(first_pair_of_slot[slot] + j, clumps[j], box) < reach)
            {
              reached.push_back(cell);
              break;
            }
      }
    return reached;
  }

  template <int dim>
  bool SolidFraction<dim>::near_clump(const CellIterator &cell) const
  {
    const unsigned int index = cell->active_cell_index();
    return index < slot_of_cell.size() && slot_of_cell[index] >= 0;
  }

  template <int dim>
  void SolidFraction<dim>::evaluate(const CellIterator                    &cell,
                                    const std::vector<dealii::Point<dim>> &points,
                                    std::vector<std::vector<Share>>       &shares,
                                    const bool                             traction) const
  {
    shares.resize(points.size());
    for (auto &list : shares)
      list.clear();
    if (!near_clump(cell))
      return;
    const unsigned int slot = slot_of_cell[cell->active_cell_index()];
    if (traction || points.size() != quadrature.size() ||
        points[0] != slot_first_point[slot])
      {
        compute_shares(cell, points, shares, traction);
        return;
      }
    long &start = share_cache_start[slot];
    if (start < 0)
      {
        compute_shares(cell, points, shares, false);
        start = share_range_end.size();
        for (const auto &list : shares)
          {
            cached_shares.insert(cached_shares.end(), list.begin(), list.end());
            share_range_end.push_back(cached_shares.size());
          }
        return;
      }
    unsigned int begin = start == 0 ? 0 : share_range_end[start - 1];
    for (unsigned int q = 0; q < points.size(); ++q)
      {
        const unsigned int end = share_range_end[start + q];
        shares[q].assign(cached_shares.begin() + begin, cached_shares.begin() + end);
        begin = end;
      }
  }

  template <int dim>
  double SolidFraction<dim>::pair_box_distance(const unsigned int              pair,
                                               const unsigned int              clump,
                                               const dealii::BoundingBox<dim> &box) const
  {
    double &to_spheres = box_distance_of_pair[pair];
    if (std::isnan(to_spheres))
      to_spheres = box_distance_to_spheres(clump, box);
    return to_spheres - offset[clump];
  }

  template <int dim>
  const double *SolidFraction<dim>::quadrature_distances(
    const unsigned int                     pair,
    const unsigned int                     clump,
    const std::vector<dealii::Point<dim>> &points) const
  {
    long &start = pair_distance_start[pair];
    if (start < 0)
      {
        start = sphere_distances.size();
        Eigen::Vector3d normal;
        for (const auto &point : points)
          {
            sphere_distances.push_back(
              distance_to_spheres(clump, to_eigen(point), normal));
            sphere_normals.push_back(normal);
          }
      }
    return &sphere_distances[start];
  }

  template <int dim>
  void SolidFraction<dim>::compute_shares(const CellIterator                    &cell,
                                          const std::vector<dealii::Point<dim>> &points,
                                          std::vector<std::vector<Share>>       &shares,
                                          const bool traction) const
  {
    const double       eps            = cell_epsilon(cell);
    const double       traction_shift = traction ? traction_offset * eps : 0.0;
    Eigen::Vector3d    normal;
    const unsigned int slot = slot_of_cell[cell->active_cell_index()];
    const bool         at_quadrature =
      points.size() == quadrature.size() && points[0] == slot_first_point[slot];
    // The points lie in the cell: a clump farther than the layers reach from its box
    // gives none of them a share.
    const dealii::BoundingBox<dim> box    = cell->bounding_box();
    const auto                    &clumps = clumps_of_near_cell[slot];
    for (unsigned int j = 0; j < clumps.size(); ++j)
      {
        const unsigned int k = clumps[j], pair = first_pair_of_slot[slot] + j;
        if (pair_box_distance(pair, k, box) >= eps + traction_shift)
          continue;
        const double *distances =
          at_quadrature ? quadrature_distances(pair, k, points) : nullptr;
        for (unsigned int q = 0; q < points.size(); ++q)
          {
            const double s = at_quadrature ? offset[k] - distances[q]
                                           : -distance(k, to_eigen(points[q]), normal);
            if (s + traction_shift <= -eps)
              continue;
            if (at_quadrature)
              normal = sphere_normals[pair_distance_start[pair] + q];
            const dealii::Tensor<1, dim> n = to_tensor<dim>(normal);
            shares[q].push_back({k,
                                 smoothed_heaviside(s, eps),
                                 -smoothed_delta(s, eps) * n,
                                 smoothed_heaviside(s - mask_offset * eps, eps),
                                 traction ? -smoothed_delta(s + traction_shift, eps) * n
                                          : dealii::Tensor<1, dim>()});
          }
      }
  }

  template <int dim>
  dealii::Tensor<1, dim> SolidFraction<dim>::rigid_velocity(
    const unsigned int clump, const dealii::Point<dim> &point) const
  {
    const Eigen::Vector3d r = to_eigen(point) - clump_position[clump];
    return to_tensor<dim>(clump_velocity[clump] + clump_omega[clump].cross(r));
  }

  template <int dim>
  dealii::Point<dim> SolidFraction<dim>::centroid(const unsigned int clump) const
  {
    return dealii::Point<dim>(to_tensor<dim>(clump_position[clump]));
  }

  template <int dim>
  unsigned int SolidFraction<dim>::n_clumps() const
  {
    return clump_position.size();
  }

  template <int dim>
  const std::vector<double> &SolidFraction<dim>::integrated_volumes() const
  {
    return integrated;
  }

  template <int dim>
  const std::vector<double> &SolidFraction<dim>::clump_volumes() const
  {
    return volume;
  }

  template <int dim>
  void SolidFraction<dim>::cell_averages(dealii::Vector<float> &averages) const
  {
    averages.reinit(triangulation.n_active_cells());
    for (unsigned int slot = 0; slot < near_cells.size(); ++slot)
      averages[near_cells[slot]->active_cell_index()] = near_cell_average[slot];
  }

  template <int dim>
  void SolidFraction<dim>::visit_cells_around(const double       cells,
                                              const CellVisitor &visit) const
  {
    for (unsigned int k = 0; k < clump_position.size(); ++k)
      for (const auto &[box, cell] : cells_around(
             k, bounding_radius[k] + std::abs(offset[k]) + cells * largest_edge))
        {
          const dealii::Point<dim> &centre = owned_cell_centre[cell->active_cell_index()];
          Eigen::Vector3d           x      = Eigen::Vector3d::Zero(), normal;
          for (unsigned int d = 0; d < dim; ++d)
            x[d] = centre[d];
          const double edge = cell_edge(cell);
          // Every sub-sphere lies in the circumscribed sphere: a centre farther from it
          // than the band is farther from the clump.
          if ((x - clump_position[k]).norm() - bounding_radius[k] - offset[k] >
              cells * edge)
            continue;
          const double d = distance(k, x, normal);
          if (d <= cells * edge)
            visit(cell, k, d, edge);
        }
  }

  template class SolidFraction<2>;
  template class SolidFraction<3>;
} // namespace riprap
