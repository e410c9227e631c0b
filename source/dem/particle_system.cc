#include <riprap/core/binary_io.h>
#include <riprap/dem/hertz_mindlin.h>
#include <riprap/dem/particle_system.h>

#include <chrono>
#include <cmath>
#include <istream>
#include <map>
#include <ostream>
#include <stdexcept>

namespace riprap::dem {
  namespace {
    double seconds_since(const std::chrono::steady_clock::time_point start)
    {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
        .count();
    }

    /// Rotate the body about its principal axis @p axis by 2 atan(angle / 2), which is
    /// angle to third order (the Cayley form: one square root instead of two sines and
    /// cosines). The orientation turns, the space-frame angular momentum does not, so
    /// its body components turn the other way. Each turn is still the exact flow of a
    /// function of the angular momentum component alone, so the splitting keeps the
    /// angular momentum exactly and the energy without drift.
    void rotate_about_body_axis(Eigen::Quaterniond &orientation,
                                Eigen::Vector3d    &body_momentum,
                                const unsigned int  axis,
                                const double        angle)
    {
      const double       t = 0.5 * angle, norm = 1 + t * t;
      const double       half_cos = 1 / std::sqrt(norm), half_sin = t * half_cos;
      Eigen::Quaterniond turn(half_cos, 0, 0, 0);
      turn.vec()[axis] = half_sin;
      orientation      = orientation * turn;
      // The body components turn by -2 atan(t): cos = (1 - t^2) / (1 + t^2),
      // sin = 2 t / (1 + t^2).
      const double       c = (1 - t * t) / norm, s = -2 * t / norm;
      const unsigned int i = (axis + 1) % 3, j = (axis + 2) % 3;
      const double       bi = body_momentum[i], bj = body_momentum[j];
      body_momentum[i] = c * bi - s * bj;
      body_momentum[j] = s * bi + c * bj;
    }

    unsigned int rank_in(const MPI_Comm communicator)
    {
      int rank;
      MPI_Comm_rank(communicator, &rank);
      return rank;
    }

    unsigned int size_of(const MPI_Comm communicator)
    {
      int size;
      MPI_Comm_size(communicator, &size);
      return size;
    }
  } // namespace

  double rayleigh_time_step(const double radius, const Material &material)
  {
    const double shear_modulus =
      material.youngs_modulus / (2 * (1 + material.poisson_ratio));
    return M_PI * radius / (0.1631 * material.poisson_ratio + 0.8766) *
           std::sqrt(material.density / shear_modulus);
  }

  ParticleSystem::ParticleSystem(MPI_Comm              communicator,
                                 std::vector<Material> materials,
                                 const RollingModel    rolling_model,
                                 const double          skin)
      : communicator(communicator)
      , rank(rank_in(communicator))
      , n_ranks(size_of(communicator))
      , material_list(std::move(materials))
      , rolling_model(rolling_model)
      , search(rank, n_ranks, skin)
  {
    const std::size_t m = material_list.size();
    pair_properties.resize(m * m);
    for (std::size_t i = 0; i < m; ++i)
      for (std::size_t j = 0; j < m; ++j)
        pair_properties[i * m + j] = combine(material_list[i], material_list[j]);
  }

  unsigned int ParticleSystem::add_type(const ClumpTemplate  &clump_template,
                                        const MassProperties &properties)
  {
    if (clump_template.material >= material_list.size())
      throw std::invalid_argument("clump template '" + clump_template.name +
                                  "' names an unknown material");
    const double density = material_list[clump_template.material].density;
    if (std::abs(properties.mass - density * properties.volume) > 1e-12 * properties.mass)
      throw std::invalid_argument("mass properties of '" + clump_template.name +
                                  "' were computed with another density");
    ClumpType t;
    t.name              = clump_template.name;
    t.principal_moments = properties.principal_moments;
    t.isotropic = properties.principal_moments[2] - properties.principal_moments[0] <=
                  1e-9 * properties.principal_moments[2];
    t.mass                  = properties.mass;
    t.volume                = properties.volume;
    t.volume_standard_error = properties.volume_standard_error;
    t.circumscribed_radius  = properties.circumscribed_radius;
    t.material              = clump_template.material;
    t.template_centroid     = properties.centroid;
    t.template_to_body =
      Eigen::Quaterniond(properties.principal_axes.transpose()).normalized();
    for (const auto &s : clump_template.spheres)
      t.body_spheres.push_back(
        {properties.principal_axes.transpose() * (s.centre - properties.centroid),
         s.radius});
    types.push_back(t);
    return types.size() - 1;
  }

  unsigned int ParticleSystem::add_clump(const unsigned int        type_index,
                                         const Eigen::Vector3d    &template_origin,
                                         const Eigen::Quaterniond &template_orientation,
                                         const Eigen::Vector3d    &velocity,
                                         const Eigen::Vector3d    &angular_velocity,
                                         const Motion              motion)
  {
    const ClumpType &t = types.at(type_index);
    Clump            c;
    c.type        = type_index;
    c.motion      = motion;
    c.position    = template_origin + template_orientation * t.template_centroid;
    c.velocity    = motion == Motion::fixed ? Eigen::Vector3d::Zero() : velocity;
    c.orientation = (template_orientation * t.template_to_body.conjugate()).normalized();
    const Eigen::Matrix3d rotation = c.orientation.toRotationMatrix();
    const Eigen::Vector3d omega =
      motion == Motion::fixed ? Eigen::Vector3d::Zero() : angular_velocity;
    c.angular_momentum =
      rotation * t.principal_moments.cwiseProduct(rotation.transpose() * omega);
    c.angular_velocity = omega;
    c.contact_force = c.contact_torque = Eigen::Vector3d::Zero();
    c.external_force = c.external_torque = Eigen::Vector3d::Zero();
    clump_list.push_back(c);
    added_mass.push_back(0);
    added_moment.push_back(0);
    prescribed.emplace_back();
    clump_is_free.push_back(motion == Motion::free);
    for (unsigned int k = 0; k < t.body_spheres.size(); ++k)
      {
        positions.emplace_back(c.position + rotation * t.body_spheres[k].centre);
        radii.push_back(t.body_spheres[k].radius);
        clump_of_sphere.push_back(clump_list.size() - 1);
        body_sphere_of.push_back(k);
      }
    forces_current = false;
    return clump_list.size() - 1;
  }

  void ParticleSystem::set_prescribed_motion(const unsigned int clump,
                                             PrescribedMotion   motion)
  {
    if (clump_list.at(clump).motion != Motion::prescribed)
      throw std::invalid_argument("only a prescribed clump takes a motion");
    prescribed[clump] = std::move(motion);
  }

  void ParticleSystem::add_wall(const Wall &wall)
  {
    if (wall.material >= material_list.size())
      throw std::invalid_argument("a wall names an unknown material");
    Wall w   = wall;
    w.normal = wall.normal.normalized();
    walls.push_back(w);
    forces_current = false;
  }

  void ParticleSystem::set_gravity(const Eigen::Vector3d &g)
  {
    gravity = g;
  }

  void ParticleSystem::update_sphere_positions()
  {
    for (std::size_t s = 0; s < positions.size();)
      {
        const unsigned int    c        = clump_of_sphere[s];
        const Clump          &clump    = clump_list[c];
        const ClumpType      &t        = types[clump.type];
        const Eigen::Matrix3d rotation = clump.orientation.toRotationMatrix();
        for (; s < positions.size() && clump_of_sphere[s] == c; ++s)
          positions[s] =
            clump.position + rotation * t.body_spheres[body_sphere_of[s]].centre;
      }
  }

  void ParticleSystem::set_added_inertia(const unsigned int clump,
                                         const double       mass,
                                         const double       moment)
  {
    added_mass[clump]   = mass;
    added_moment[clump] = moment;
    // The angular velocity stays; the angular momentum the integrator carries is that
    // of the moments with the added one.
    Clump                &c        = clump_list[clump];
    const Eigen::Matrix3d rotation = c.orientation.toRotationMatrix();
    c.angular_momentum = rotation * moments_of(clump).cwiseProduct(rotation.transpose() *
                                                                   c.angular_velocity);
  }

  double ParticleSystem::mass_of(const unsigned int clump) const
  {
    return types[clump_list[clump].type].mass + added_mass[clump];
  }

  Eigen::Vector3d ParticleSystem::moments_of(const unsigned int clump) const
  {
    return types[clump_list[clump].type].principal_moments +
           Eigen::Vector3d::Constant(added_moment[clump]);
  }

  void ParticleSystem::update_angular_velocity(const unsigned int c)
  {
    Clump &clump = clump_list[c];
    if (clump.motion != Motion::free)
      return;
    const Eigen::Vector3d moments = moments_of(c);
    if (types[clump.type].isotropic)
      {
        clump.angular_velocity = clump.angular_momentum / moments[0];
        return;
      }
    const Eigen::Matrix3d rotation = clump.orientation.toRotationMatrix();
    clump.angular_velocity =
      rotation * (rotation.transpose() * clump.angular_momentum).cwiseQuotient(moments);
  }

  void ParticleSystem::compute_forces()
  {
    const auto        start    = std::chrono::steady_clock::now();
    const std::size_t n_clumps = clump_list.size();
    // Per clump: force (3) and torque (3).
    reduction_buffer.assign(6 * n_clumps, 0.0);
    const double      dt          = last_dt;
    const std::size_t n_materials = material_list.size();

    const auto add = [&](const unsigned int     c,
                         const Eigen::Vector3d &force,
                         const Eigen::Vector3d &torque) {
      double *slot = &reduction_buffer[6 * c];
      for (unsigned int d = 0; d < 3; ++d)
        {
          slot[d] += force[d];
          slot[3 + d] += torque[d];
        }
    };

    for (auto &pair : search.sphere_pairs())
      {
        const unsigned int    a = pair.first, b = pair.second;
        const Eigen::Vector3d d                = positions[b] - positions[a];
        const double          reach            = radii[a] + radii[b];
        const double          distance_squared = d.squaredNorm();
        if (distance_squared >= reach * reach)
          {
            pair.history = ContactHistory();
            pair.force.setZero();
            continue;
          }
        const double      distance = std::sqrt(distance_squared);
        const Clump      &A        = clump_list[clump_of_sphere[a]];
        const Clump      &B        = clump_list[clump_of_sphere[b]];
        const ClumpType  &type_a   = types[A.type];
        const ClumpType  &type_b   = types[B.type];
        ContactKinematics k;
        k.normal           = d / distance;
        k.overlap          = reach - distance;
        k.effective_radius = radii[a] * radii[b] / reach;
        const bool free_a = A.motion == Motion::free, free_b = B.motion == Motion::free;
        k.effective_mass = free_a && free_b
                             ? type_a.mass * type_b.mass / (type_a.mass + type_b.mass)
                             : (free_a ? type_a.mass : type_b.mass);
        const Eigen::Vector3d point =
          positions[a] + (radii[a] - 0.5 * k.overlap) * k.normal;
        const Eigen::Vector3d arm_a = point - A.position, arm_b = point - B.position;
        k.relative_velocity = (A.velocity + A.angular_velocity.cross(arm_a)) -
                              (B.velocity + B.angular_velocity.cross(arm_b));
        k.relative_angular_velocity = A.angular_velocity - B.angular_velocity;
        const ContactForce f =
          hertz_mindlin(pair_properties[type_a.material * n_materials + type_b.material],
                        rolling_model,
                        k,
                        dt,
                        pair.history);
        add(clump_of_sphere[a], f.force, arm_a.cross(f.force) + f.rolling_torque);
        add(clump_of_sphere[b], -f.force, -arm_b.cross(f.force) - f.rolling_torque);
        pair.force = f.force;
      }

    for (auto &pair : search.wall_pairs())
      {
        const unsigned int a        = pair.sphere;
        const Wall        &wall     = walls[pair.wall];
        const double       distance = (positions[a] - wall.point).dot(wall.normal);
        if (distance >= radii[a])
          {
            pair.history = ContactHistory();
            pair.force.setZero();
            continue;
          }
        const Clump      &A      = clump_list[clump_of_sphere[a]];
        const ClumpType  &type_a = types[A.type];
        ContactKinematics k;
        k.normal           = -wall.normal;
        k.overlap          = radii[a] - distance;
        k.effective_radius = radii[a];
        k.effective_mass   = type_a.mass;
        const Eigen::Vector3d point =
          positions[a] + (radii[a] - 0.5 * k.overlap) * k.normal;
        const Eigen::Vector3d arm   = point - A.position;
        k.relative_velocity         = A.velocity + A.angular_velocity.cross(arm);
        k.relative_angular_velocity = A.angular_velocity;
        const ContactForce f =
          hertz_mindlin(pair_properties[type_a.material * n_materials + wall.material],
                        rolling_model,
                        k,
                        dt,
                        pair.history);
        add(clump_of_sphere[a], f.force, arm.cross(f.force) + f.rolling_torque);
        pair.force = f.force;
      }

    if (n_ranks > 1)
      {
        MPI_Allreduce(MPI_IN_PLACE,
                      reduction_buffer.data(),
                      reduction_buffer.size(),
                      MPI_DOUBLE,
                      MPI_SUM,
                      communicator);
      }

    for (std::size_t c = 0; c < n_clumps; ++c)
      {
        Clump &clump         = clump_list[c];
        clump.contact_force  = Eigen::Vector3d(reduction_buffer[6 * c],
                                              reduction_buffer[6 * c + 1],
                                              reduction_buffer[6 * c + 2]);
        clump.contact_torque = Eigen::Vector3d(reduction_buffer[6 * c + 3],
                                               reduction_buffer[6 * c + 4],
                                               reduction_buffer[6 * c + 5]);
      }
    time_spent.contacts += seconds_since(start);
  }

  void ParticleSystem::kick(const double half_dt)
  {
    for (std::size_t c = 0; c < clump_list.size(); ++c)
      if (Clump &clump = clump_list[c]; clump.motion == Motion::free)
        {
          // Gravity weighs the clump's own mass; an added mass only slows the response.
          const double own_mass = types[clump.type].mass;
          const double mass     = mass_of(c);
          clump.velocity +=
            half_dt * ((clump.contact_force + clump.external_force) / mass +
                       (own_mass / mass) * gravity);
          clump.angular_momentum +=
            half_dt * (clump.contact_torque + clump.external_torque);
        }
  }

  void ParticleSystem::drift(const double dt)
  {
    for (std::size_t c = 0; c < clump_list.size(); ++c)
      {
        Clump &clump = clump_list[c];
        if (clump.motion == Motion::fixed)
          continue;
        if (clump.motion == Motion::prescribed)
          {
            if (prescribed[c])
              prescribed[c](
                current_time + 0.5 * dt, clump.velocity, clump.angular_velocity);
            clump.position += dt * clump.velocity;
            const double rate = clump.angular_velocity.norm();
            if (rate > 0)
              clump.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(
                                    rate * dt, clump.angular_velocity / rate)) *
                                  clump.orientation;
            clump.orientation.normalize();
            continue;
          }
        clump.position += dt * clump.velocity;
        const ClumpType &t = types[clump.type];
        if (t.isotropic)
          {
            // L = I omega is constant, so the rotation is exact in one turn.
            const double rate = clump.angular_momentum.norm() / moments_of(c)[0];
            if (rate > 0)
              clump.orientation = (Eigen::Quaterniond(Eigen::AngleAxisd(
                                     rate * dt, clump.angular_momentum.normalized())) *
                                   clump.orientation)
                                    .normalized();
            continue;
          }
        // Symmetric splitting of the free rotation into turns about the principal
        // axes: 1/2, 2/2, 3, 2/2, 1/2.
        const Eigen::Vector3d moments = moments_of(c);
        Eigen::Vector3d body = clump.orientation.conjugate() * clump.angular_momentum;
        const auto      turn = [&](const unsigned int axis, const double h) {
          rotate_about_body_axis(
            clump.orientation, body, axis, h * body[axis] / moments[axis]);
        };
        turn(0, 0.5 * dt);
        turn(1, 0.5 * dt);
        turn(2, dt);
        turn(1, 0.5 * dt);
        turn(0, 0.5 * dt);
        clump.orientation.normalize();
      }
  }

  void ParticleSystem::step(const double dt)
  {
    if (!forces_current)
      {
        // The first forces: no time has passed, so no tangential displacement accrues.
        last_dt = 0;
        update_sphere_positions();
        const auto start = std::chrono::steady_clock::now();
        search.update(positions, radii, clump_of_sphere, clump_is_free, walls, true);
        time_spent.search += seconds_since(start);
        compute_forces();
        forces_current = true;
      }
    last_dt    = dt;
    auto start = std::chrono::steady_clock::now();
    kick(0.5 * dt);
    drift(dt);
    current_time += dt;
    update_sphere_positions();
    time_spent.integration += seconds_since(start);

    start = std::chrono::steady_clock::now();
    search.update(positions, radii, clump_of_sphere, clump_is_free, walls, false);
    time_spent.search += seconds_since(start);

    compute_forces();

    start = std::chrono::steady_clock::now();
    kick(0.5 * dt);
    for (std::size_t c = 0; c < clump_list.size(); ++c)
      update_angular_velocity(c);
    time_spent.integration += seconds_since(start);
  }

  void ParticleSystem::advance(const double dt, const unsigned int n_substeps)
  {
    for (unsigned int i = 0; i < n_substeps; ++i)
      step(dt / n_substeps);
  }

  double ParticleSystem::rayleigh_time_step() const
  {
    double smallest = std::numeric_limits<double>::max();
    for (const auto &t : types)
      for (const auto &s : t.body_spheres)
        smallest = std::min(smallest,
                            dem::rayleigh_time_step(s.radius, material_list[t.material]));
    return smallest;
  }

  void ParticleSystem::save(std::ostream &out) const
  {
    write_binary(out, n_ranks);
    write_binary(out, current_time);
    write_binary(out, last_dt);
    write_binary(out, forces_current);
    write_binary(out, clump_list.size());
    for (const auto &clump : clump_list)
      write_binary(out, clump);
    search.save(out);
  }

  void ParticleSystem::load(std::istream &in)
  {
    unsigned int saved_ranks;
    std::size_t  saved_clumps;
    read_binary(in, saved_ranks);
    if (saved_ranks != n_ranks)
      throw std::runtime_error("the DEM checkpoint was written by " +
                               std::to_string(saved_ranks) + " ranks, not " +
                               std::to_string(n_ranks) +
                               "; resume on as many ranks as wrote it");
    read_binary(in, current_time);
    read_binary(in, last_dt);
    read_binary(in, forces_current);
    read_binary(in, saved_clumps);
    if (saved_clumps != clump_list.size())
      throw std::runtime_error(
        "the DEM checkpoint holds " + std::to_string(saved_clumps) +
        " clumps, the scene inserts " + std::to_string(clump_list.size()));
    for (auto &clump : clump_list)
      {
        const unsigned int type = clump.type;
        read_binary(in, clump);
        if (clump.type != type)
          throw std::runtime_error("the DEM checkpoint's clumps are of other templates");
      }
    search.load(in);
    update_sphere_positions();
  }

  void ParticleSystem::set_time(const double t)
  {
    current_time = t;
  }

  double ParticleSystem::time() const
  {
    return current_time;
  }

  const std::vector<Clump> &ParticleSystem::clumps() const
  {
    return clump_list;
  }

  std::vector<Clump> &ParticleSystem::clumps()
  {
    return clump_list;
  }

  const ClumpType &ParticleSystem::type(const unsigned int t) const
  {
    return types.at(t);
  }

  unsigned int ParticleSystem::n_types() const
  {
    return types.size();
  }

  unsigned int ParticleSystem::n_spheres() const
  {
    return positions.size();
  }

  const std::vector<Eigen::Vector3d> &ParticleSystem::sphere_positions() const
  {
    return positions;
  }

  const std::vector<double> &ParticleSystem::sphere_radii() const
  {
    return radii;
  }

  const std::vector<unsigned int> &ParticleSystem::sphere_clumps() const
  {
    return clump_of_sphere;
  }

  const NeighbourSearch &ParticleSystem::neighbours() const
  {
    return search;
  }

  const ParticleSystem::Timings &ParticleSystem::timings() const
  {
    return time_spent;
  }

  double ParticleSystem::kinetic_energy() const
  {
    // The clumps' own: the angular momentum carried includes an added moment.
    double energy = 0;
    for (std::size_t c = 0; c < clump_list.size(); ++c)
      {
        const Clump &clump = clump_list[c];
        energy +=
          0.5 * types[clump.type].mass * clump.velocity.squaredNorm() +
          0.5 * clump.angular_velocity.dot(clump.angular_momentum -
                                           added_moment[c] * clump.angular_velocity);
      }
    return energy;
  }

  ContactStatistics ParticleSystem::contact_statistics() const
  {
    // Per sub-sphere contact: count, sum and maximum of |F|. Per touching pair of
    // clumps (or clump and wall), the sum of its sub-sphere forces, keyed by
    // first clump * (n_clumps + n_walls) + second clump, or n_clumps + wall.
    const double                      n_partners = clump_list.size() + walls.size();
    std::map<double, Eigen::Vector3d> by_pair;
    double                            local[2] = {0, 0}, max_force = 0;
    const auto add = [&](const double key, const Eigen::Vector3d &force) {
      local[0] += 1;
      local[1] += force.norm();
      max_force = std::max(max_force, force.norm());
      by_pair.try_emplace(key, Eigen::Vector3d::Zero()).first->second += force;
    };
    for (const auto &pair : search.sphere_pairs())
      if (pair.force.squaredNorm() > 0)
        {
          const unsigned int a = clump_of_sphere[pair.first],
                             b = clump_of_sphere[pair.second];
          add(std::min(a, b) * n_partners + std::max(a, b),
              a < b ? pair.force : Eigen::Vector3d(-pair.force));
        }
    for (const auto &pair : search.wall_pairs())
      if (pair.force.squaredNorm() > 0)
        add(clump_of_sphere[pair.sphere] * n_partners + clump_list.size() + pair.wall,
            pair.force);

    std::vector<double> mine;
    for (const auto &[key, force] : by_pair)
      mine.insert(mine.end(), {key, force[0], force[1], force[2]});
    std::vector<double> all = mine;
    if (n_ranks > 1)
      {
        MPI_Allreduce(MPI_IN_PLACE, local, 2, MPI_DOUBLE, MPI_SUM, communicator);
        MPI_Allreduce(MPI_IN_PLACE, &max_force, 1, MPI_DOUBLE, MPI_MAX, communicator);
        int              size = mine.size();
        std::vector<int> sizes(n_ranks), offsets(n_ranks, 0);
        MPI_Allgather(&size, 1, MPI_INT, sizes.data(), 1, MPI_INT, communicator);
        for (unsigned int r = 1; r < n_ranks; ++r)
          offsets[r] = offsets[r - 1] + sizes[r - 1];
        all.resize(offsets.back() + sizes.back());
        MPI_Allgatherv(mine.data(),
                       size,
                       MPI_DOUBLE,
                       all.data(),
                       sizes.data(),
                       offsets.data(),
                       MPI_DOUBLE,
                       communicator);
      }
    std::map<double, Eigen::Vector3d> merged;
    for (std::size_t i = 0; i < all.size(); i += 4)
      merged.try_emplace(all[i], Eigen::Vector3d::Zero()).first->second +=
        Eigen::Vector3d(all[i + 1], all[i + 2], all[i + 3]);

    ContactStatistics statistics;
    statistics.sphere_contacts = static_cast<unsigned int>(local[0]);
    statistics.mean_force      = local[0] > 0 ? local[1] / local[0] : 0;
    statistics.max_force       = max_force;
    for (const auto &[key, force] : merged)
      statistics.mean_pair_force += force.norm() / merged.size();
    unsigned int free_clumps = 0;
    for (const auto &clump : clump_list)
      free_clumps += clump.motion == Motion::free;
    for (const auto &clump : clump_list)
      if (clump.motion == Motion::free)
        statistics.mean_clump_force += clump.contact_force.norm() / free_clumps;
    return statistics;
  }

  Eigen::Vector3d ParticleSystem::angular_momentum() const
  {
    Eigen::Vector3d total = Eigen::Vector3d::Zero();
    for (std::size_t c = 0; c < clump_list.size(); ++c)
      {
        const Clump &clump = clump_list[c];
        total += clump.angular_momentum - added_moment[c] * clump.angular_velocity +
                 types[clump.type].mass * clump.position.cross(clump.velocity);
      }
    return total;
  }
} // namespace riprap::dem
