#include <riprap/dem/pile_profile.h>
#include <riprap/scene/pile_envelope.h>

#include <deal.II/base/mpi.h>

#include <cmath>

namespace riprap {
  PileEnvelope::PileEnvelope(const dem::ParticleSystem &system,
                             const double               x_low,
                             const double               x_high,
                             const unsigned int         bins,
                             const double               floor)
      : x_low(x_low)
      , width((x_high - x_low) / bins)
      , floor(floor)
      , top(dem::surface_profile(system, x_low, x_high, bins, floor))
  {}

  template <int dim>
  bool PileEnvelope::contains(const dealii::Point<dim> &point) const
  {
    const int bin = static_cast<int>(std::floor((point[0] - x_low) / width));
    return bin >= 0 && bin < static_cast<int>(top.size()) && point[dim - 1] > floor &&
           point[dim - 1] < floor + top[bin];
  }

  template <int dim>
  PileEnvelope::PoreVolumes PileEnvelope::pore_volumes(
    const dealii::parallel::distributed::Triangulation<dim>               &triangulation,
    const std::function<double(
      const typename dealii::Triangulation<dim>::active_cell_iterator &)> &water_fraction,
    const dealii::Vector<float> &solid_fraction) const
  {
    PoreVolumes pores;
    for (const auto &cell : triangulation.active_cell_iterators())
      if (cell->is_locally_owned() && contains(cell->center()))
        {
          const double pore =
            (1 - solid_fraction[cell->active_cell_index()]) * cell->measure();
          const double alpha = water_fraction(cell);
          pores.water += alpha * pore;
          pores.air += (1 - alpha) * pore;
        }
    const MPI_Comm communicator = triangulation.get_communicator();
    pores.water                 = dealii::Utilities::MPI::sum(pores.water, communicator);
    pores.air                   = dealii::Utilities::MPI::sum(pores.air, communicator);
    return pores;
  }

  template bool PileEnvelope::contains(const dealii::Point<2> &) const;
  template bool PileEnvelope::contains(const dealii::Point<3> &) const;
  template PileEnvelope::PoreVolumes PileEnvelope::pore_volumes<2>(
    const dealii::parallel::distributed::Triangulation<2> &,
    const std::function<double(const dealii::Triangulation<2>::active_cell_iterator &)> &,
    const dealii::Vector<float> &) const;
  template PileEnvelope::PoreVolumes PileEnvelope::pore_volumes<3>(
    const dealii::parallel::distributed::Triangulation<3> &,
    const std::function<double(const dealii::Triangulation<3>::active_cell_iterator &)> &,
    const dealii::Vector<float> &) const;
} // namespace riprap
