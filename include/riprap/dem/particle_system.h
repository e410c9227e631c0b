#pragma once

#include <riprap/dem/clump_template.h>
#include <riprap/dem/mass_properties.h>
#include <riprap/dem/material.h>
#include <riprap/dem/neighbour_search.h>

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <mpi.h>

#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

namespace riprap::dem {
  /// How a clump moves: by Newton–Euler, not at all, or as a function of time.
  enum class Motion
  {
    free,
    fixed,
    prescribed
  };

  /// A clump template prepared for simulation: sub-spheres in the principal frame.
  struct ClumpType
  {
    std::string            name;
    std::vector<SubSphere> body_spheres; // centroid at the origin, principal axes
    Eigen::Vector3d        principal_moments;
    /// Equal principal moments (a sphere): rotation is a single turn about omega.
    bool         isotropic;
    double       mass;
    double       volume;
    double       volume_standard_error; // Monte Carlo only, else 0
    double       circumscribed_radius;
    unsigned int material;
    /// Rotation from the frame the template was written in to the principal frame,
    /// and the template-frame centroid.
    Eigen::Quaterniond template_to_body;
    Eigen::Vector3d    template_centroid;
  };

  /// The state of one clump. Orientation maps body-frame vectors to space.
  struct Clump
  {
    // What the contact loop reads comes first, to share cache lines.
    unsigned int       type;
    Motion             motion;
    Eigen::Vector3d    position; // centroid
    Eigen::Vector3d    velocity;
    Eigen::Vector3d    angular_velocity; // space frame, derived
    Eigen::Quaterniond orientation;
    Eigen::Vector3d    angular_momentum; // space frame
    /// Sum of the contact forces and torques (about the centroid) of the last step.
    Eigen::Vector3d contact_force, contact_torque;
    /// Held over the sub-steps of one outer step (the fluid's force and torque).
    Eigen::Vector3d external_force, external_torque;
  };

  /// Contacts of the last step, over all ranks.
  struct ContactStatistics
  {
    unsigned int sphere_contacts  = 0; // sub-sphere pairs between clumps, and with walls
    double       mean_force       = 0; // mean |F| per sub-sphere contact
    double       max_force        = 0;
    double       mean_clump_force = 0; // mean over clumps of |sum of contact forces|
    double mean_pair_force = 0; // mean |F| per touching pair of clumps or clump-wall
  };

  /// The Rayleigh critical time step (Shen et al. 2022, Eq. 24) of a sphere.
  double rayleigh_time_step(double radius, const Material &material);

  /**
   * Multisphere clumps as rigid bodies with Hertz–Mindlin contacts between sub-spheres
   * of different clumps and with planar walls.
   *
   * Translation by velocity Verlet; rotation by the splitting of Dullweber, Leimkuhler
   * and McLachlan (1997): torque kicks of the space-frame angular momentum around exact
   * rotations about the body's principal axes, so that torque-free motion keeps the
   * angular momentum exactly and the energy without drift.
   *
   * The clump state is replicated on every rank and integrated identically; contact
   * work is split by sphere ownership (see NeighbourSearch) and per-clump sums are
   * reduced. This holds to about 10^5 clumps; beyond that the state would be
   * distributed by space with ghost clumps.
   */
  class ParticleSystem
  {
  public:
    ParticleSystem(MPI_Comm              communicator,
                   std::vector<Material> materials,
                   RollingModel          rolling_model,
                   double                skin);

    /// Prepare a template (mass properties computed by the caller's choice of method).
    unsigned int add_type(const ClumpTemplate  &clump_template,
                          const MassProperties &properties);

    /**
     * Insert a clump of @p type whose template frame is placed at @p template_origin
     * with @p template_orientation (template frame to space); velocities refer to the
     * centroid.
     */
    unsigned int add_clump(unsigned int              type,
                           const Eigen::Vector3d    &template_origin,
                           const Eigen::Quaterniond &template_orientation,
                           const Eigen::Vector3d    &velocity,
                           const Eigen::Vector3d    &angular_velocity,
                           Motion                    motion = Motion::free);

    /// The velocity and angular velocity of a prescribed clump as functions of time.
    using PrescribedMotion =
      std::function<void(double t, Eigen::Vector3d &velocity, Eigen::Vector3d &omega)>;
    void set_prescribed_motion(unsigned int clump, PrescribedMotion motion);

    /**
     * An added mass and an isotropic added moment of inertia that the integrator
     * puts beside the clump's own (a coupling's virtual mass, which adds the matching
     * force to the external one); gravity still weighs the own mass only. The angular
     * velocity is kept; the angular momentum carried then includes the added moment.
     */
    void set_added_inertia(unsigned int clump, double mass, double moment);

    void add_wall(const Wall &wall);
    void set_gravity(const Eigen::Vector3d &gravity);

    /// Set the simulated time (before the first step: a scene's start time).
    void set_time(double t);

    /// One step of length @p dt with the external forces held.
    void step(double dt);

    /// @p n_substeps equal steps covering @p dt: the coupling's entry point.
    void advance(double dt, unsigned int n_substeps);

    /// The smallest Rayleigh step over all sub-spheres and their materials.
    double rayleigh_time_step() const;

    double                              time() const;
    const std::vector<Clump>           &clumps() const;
    std::vector<Clump>                 &clumps();
    const ClumpType                    &type(unsigned int t) const;
    unsigned int                        n_types() const;
    unsigned int                        n_spheres() const;
    const std::vector<Eigen::Vector3d> &sphere_positions() const;
    const std::vector<double>          &sphere_radii() const;
    const std::vector<unsigned int>    &sphere_clumps() const;
    /**
     * The state for a checkpoint: every clump's motion and last forces, the time, and
     * this rank's contact lists with their histories (one stream per rank). load()
     * expects the same clumps (as inserted from the same scene) and the same number
     * of ranks; the run then continues exactly as if never stopped.
     */
    void save(std::ostream &out) const;
    void load(std::istream &in);

    /// Statistics of the contacts of the last step; collective over the ranks.
    ContactStatistics      contact_statistics() const;
    const NeighbourSearch &neighbours() const;

    /// Translational plus rotational kinetic energy of the clumps (without added
    /// inertia).
    double kinetic_energy() const;
    /// Total angular momentum about the origin (without added inertia).
    Eigen::Vector3d angular_momentum() const;

    /// Seconds spent so far in neighbour search, contacts and integration.
    struct Timings
    {
      double search = 0, contacts = 0, integration = 0;
    };
    const Timings &timings() const;

  private:
    void update_sphere_positions();
    void compute_forces();
    void kick(double half_dt);
    void drift(double dt);
    void update_angular_velocity(unsigned int clump);
    /// The mass and principal moments the integrator uses, with the added ones.
    double          mass_of(unsigned int clump) const;
    Eigen::Vector3d moments_of(unsigned int clump) const;

    MPI_Comm                       communicator;
    unsigned int                   rank, n_ranks;
    std::vector<Material>          material_list;
    std::vector<ContactProperties> pair_properties; // [m1 * n + m2]
    RollingModel                   rolling_model;
    std::vector<ClumpType>         types;
    std::vector<Clump>             clump_list;
    std::vector<double>            added_mass, added_moment; // per clump
    std::vector<PrescribedMotion>  prescribed;
    std::vector<Wall>              walls;
    Eigen::Vector3d                gravity        = Eigen::Vector3d::Zero();
    double                         current_time   = 0;
    double                         last_dt        = 0;
    bool                           forces_current = false;

    std::vector<Eigen::Vector3d> positions;
    std::vector<double>          radii;
    std::vector<unsigned int>    clump_of_sphere;
    std::vector<unsigned int>    body_sphere_of; // index into the type's body_spheres
    std::vector<bool>            clump_is_free;
    NeighbourSearch              search;
    Timings                      time_spent;
    std::vector<double>          reduction_buffer;
  };
} // namespace riprap::dem
