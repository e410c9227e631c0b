#pragma once

#include <riprap/dem/particle_system.h>

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include <string>
#include <vector>

namespace riprap::dem {
  /**
   * One clump as a clump state file holds it: a CSV line
   * `template,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz` (the template's name, the centroid
   * [m], the unit quaternion that turns the template's frame into space, the velocity
   * [m/s] and the angular velocity [rad/s]).
   */
  struct ClumpRecord
  {
    std::string        template_name;
    Eigen::Vector3d    centroid;
    Eigen::Quaterniond orientation;
    Eigen::Vector3d    velocity;
    Eigen::Vector3d    angular_velocity;
    unsigned int       line = 0; // in its file, for messages
  };

  /// The header line of a clump state file.
  extern const char *const clump_state_header;

  /**
   * Write every clump of @p system to @p file_name (comment lines with `#` first, then
   * the header, then a line per clump), with round-trip precision, so that a scene
   * started from the file starts from this state exactly.
   */
  void write_clump_state(const ParticleSystem &system, const std::string &file_name);

  /**
   * Read a clump state file. Throws InputError naming the file and the line for a line
   * that is not a clump (wrong count of fields, a field that is not a finite number, a
   * zero quaternion), and for a file that cannot be opened or holds no clump.
   */
  std::vector<ClumpRecord> read_clump_state(const std::string &file_name);
} // namespace riprap::dem
