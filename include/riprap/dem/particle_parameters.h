#pragma once

#include <riprap/core/parameter_file.h>
#include <riprap/dem/clump_state_file.h>
#include <riprap/dem/clump_template.h>
#include <riprap/dem/material.h>
#include <riprap/dem/particle_system.h>

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include <set>
#include <string>
#include <vector>

namespace riprap::dem {
  /// Where and how a group of clumps of one template enters the scene.
  struct Insertion
  {
    enum class Method
    {
      lattice,
      random,
      list,
      file
    };
    std::string                  name;
    unsigned int                 template_index;
    Method                       method;
    Eigen::Vector3d              region_low, region_high;
    unsigned int                 count;   // 0: as many as fit (lattice)
    double                       spacing; // lattice; 0: 1.05 circumscribed diameters
    unsigned int                 seed;
    bool                         random_orientation;
    Eigen::Quaterniond           orientation; // without random orientation
    Eigen::Vector3d              velocity;
    std::vector<Eigen::Vector3d> positions; // list
    /// For method = file: the state file, its clumps and the index of each clump's
    /// template.
    std::string               state_file;
    std::vector<ClumpRecord>  records;
    std::vector<unsigned int> record_templates;
    Motion                    motion;
    /// Prescribed motion: velocity and angular velocity as functions of t.
    std::string prescribed_velocity, prescribed_angular_velocity;
    std::string key_path; // for messages
  };

  /**
   * The `particles` subsection: materials (`subsection material <name>`), clump
   * templates (`subsection template <name>`), insertions (`subsection insertion
   * <name>`), gravity, the contact model options and the DEM time step.
   */
  struct ParticleParameters
  {
    static void declare_parameters(dealii::ParameterHandler    &prm,
                                   const std::set<std::string> &opened);
    void        parse_parameters(const ParameterFile &file);

    std::vector<Material>      materials;
    std::vector<ClumpTemplate> templates;
    std::vector<Insertion>     insertions;
    unsigned int               wall_material = 0;
    Eigen::Vector3d            gravity       = Eigen::Vector3d::Zero();
    RollingModel               rolling_model = RollingModel::none;
    double                     skin_fraction = 0.5; // of the largest sub-sphere radius
    double                     time_step     = 0;   // 0: rayleigh fraction
    double                     rayleigh_fraction     = 0.2;
    double                     max_rayleigh_fraction = 0.5;
    bool                       monte_carlo           = false;
    unsigned long              monte_carlo_samples   = 1000000;
    unsigned int               mass_seed             = 1;
    unsigned int               cells_per_edge        = 256;
  };

  /// How far a clump of a state file may reach into a wall, in sub-sphere radii (the
  /// formed rock pile at rest reaches 0.02 at most).
  constexpr double wall_overlap_tolerance = 0.05;

  /**
   * The particle system a scene describes at @p start_time: mass properties computed
   * (deterministic or Monte Carlo, as chosen), walls added, clumps inserted. Throws
   * InputError when an insertion cannot place its clumps, and when a clump of a state
   * file has its centroid outside @p domain or reaches into a wall by more than
   * `wall_overlap_tolerance` of a sub-sphere's radius.
   */
  ParticleSystem build_particle_system(const ParticleParameters  &parameters,
                                       const std::vector<Wall>   &walls,
                                       const Eigen::AlignedBox3d &domain,
                                       const ParameterFile       &file,
                                       double                     start_time,
                                       MPI_Comm                   communicator);
} // namespace riprap::dem
