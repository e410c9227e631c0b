#include <riprap/core/function_input.h>
#include <riprap/core/input_error.h>
#include <riprap/dem/mass_properties.h>
#include <riprap/dem/particle_parameters.h>

#include <algorithm>
#include <map>
#include <memory>
#include <random>

namespace riprap::dem {
  using namespace dealii::Patterns;

  namespace {
    const std::string section = "particles";

    /// Names of the `<kind> <name>` subsections of `particles` that the file opens.
    std::vector<std::string> names_in(const std::set<std::string> &opened,
                                      const std::string           &kind)
    {
      return named_subsections(opened, section + "/" + kind + " ");
    }

    Eigen::Vector3d parse_vector(const ParameterFile &file,
                                 const std::string   &key_path,
                                 const std::string   &text)
    {
      std::vector<double> v;
      try
        {
          v = parse_numbers(text);
        }
      catch (const std::exception &)
        {
          file.fail(key_path, "expected three finite numbers 'x, y, z'");
        }
      if (v.size() != 3)
        file.fail(key_path, "expected three finite numbers 'x, y, z'");
      return Eigen::Vector3d(v[0], v[1], v[2]);
    }

    /// 'angle [degrees], axis x, y, z' as a rotation.
    Eigen::Quaterniond parse_orientation(const ParameterFile &file,
                                         const std::string   &key_path,
                                         const std::string   &text)
    {
      const std::string   expected = "expected 'angle [degrees], axis x, y, z'";
      std::vector<double> v;
      try
        {
          v = parse_numbers(text);
        }
      catch (const std::exception &)
        {
          file.fail(key_path, expected);
        }
      if (v.size() != 4)
        file.fail(key_path, expected);
      const Eigen::Vector3d axis(v[1], v[2], v[3]);
      if (axis.norm() == 0)
        file.fail(key_path, "the axis of the turn must not be zero");
      return Eigen::Quaterniond(Eigen::AngleAxisd(v[0] * M_PI / 180, axis.normalized()));
    }

    /// The clumps of a state file, each where the file puts it, refused when its
    /// centroid lies outside the domain or it reaches into a wall.
    void insert_from_state_file(const Insertion           &insertion,
                                const std::vector<Wall>   &walls,
                                const Eigen::AlignedBox3d &domain,
                                ParticleSystem            &system)
    {
      for (std::size_t k = 0; k < insertion.records.size(); ++k)
        {
          const ClumpRecord &record = insertion.records[k];
          const auto         fail   = [&](const std::string &message) {
            throw InputError(insertion.state_file, record.line, "", message);
          };
          if (!domain.contains(record.centroid))
            fail("the clump's centroid " + format_number(record.centroid[0]) + ", " +
                 format_number(record.centroid[1]) + ", " +
                 format_number(record.centroid[2]) + " lies outside the domain");
          const unsigned int t    = insertion.record_templates[k];
          const ClumpType   &type = system.type(t);
          system.add_clump(t,
                           record.centroid - record.orientation * type.template_centroid,
                           record.orientation,
                           record.velocity,
                           record.angular_velocity,
                           insertion.motion);
          const auto &x = system.sphere_positions();
          const auto &r = system.sphere_radii();
          for (std::size_t s = x.size() - type.body_spheres.size(); s < x.size(); ++s)
            for (const Wall &wall : walls)
              {
                const double overlap =
                  r[s] - (x[s] - wall.point).dot(wall.normal.normalized());
                if (overlap > wall_overlap_tolerance * r[s])
                  fail("the clump reaches " + format_number(overlap) + " m into wall " +
                       std::to_string(wall.id) + " (more than " +
                       format_number(wall_overlap_tolerance) +
                       " of its sub-sphere's radius)");
              }
        }
    }

    Eigen::Quaterniond random_orientation(std::mt19937 &generator)
    {
      std::normal_distribution<double> normal(0, 1);
      Eigen::Quaterniond               q(
        normal(generator), normal(generator), normal(generator), normal(generator));
      return q.normalized();
    }
  } // namespace

  void ParticleParameters::declare_parameters(dealii::ParameterHandler    &prm,
                                              const std::set<std::string> &opened)
  {
    ScopedSubsection particles(prm, section);
    prm.declare_entry(
      "gravity",
      "0, 0, -9.81",
      Anything(),
      "Gravitational acceleration acting on the clumps 'gx, gy, gz' [m/s^2].");
    prm.declare_entry("time step",
                      "0",
                      Double(0),
                      "DEM time step [s]; 0 takes 'rayleigh fraction' of the Rayleigh "
                      "critical step.");
    prm.declare_entry(
      "rayleigh fraction",
      "0.2",
      Double(0, 1),
      "The DEM step as a fraction of the Rayleigh step when 'time step' is 0.");
    prm.declare_entry("max rayleigh fraction",
                      "0.5",
                      Double(0, 1),
                      "A DEM step above this fraction of the Rayleigh step is refused.");
    prm.declare_entry(
      "skin",
      "0.5",
      Double(0),
      "Verlet skin of the neighbour lists, in units of the largest "
      "sub-sphere radius; lists are rebuilt when a sphere has moved half of it.");
    prm.declare_entry(
      "rolling model",
      "none",
      Selection("none|constant torque|epsd"),
      "Rolling resistance: none, a constant torque mu_roll R* F_n, or the "
      "elastic-plastic spring-dashpot (EPSD) capped at that torque.");
    prm.declare_entry(
      "wall material",
      "",
      Anything(),
      "The material of the domain's walls (a 'material <name>' subsection); "
      "empty: the first material.");
    prm.declare_entry(
      "mass properties",
      "octree",
      Selection("octree|monte carlo"),
      "How volume, centroid and inertia of a clump (the union of its "
      "sub-spheres) are integrated: deterministic octree, or Monte Carlo.");
    prm.declare_entry("monte carlo samples",
                      "1000000",
                      Integer(100),
                      "Samples per clump template for Monte Carlo mass properties.");
    prm.declare_entry(
      "monte carlo seed", "1", Integer(0), "Seed of the Monte Carlo sampling.");
    prm.declare_entry(
      "octree cells",
      "256",
      Integer(8),
      "Resolution of the octree integration across a clump's bounding cube.");

    for (const auto &name : names_in(opened, "material"))
      {
        ScopedSubsection material(prm, "material " + name);
        prm.declare_entry("density", "2700", Double(0), "Density [kg/m^3].");
        prm.declare_entry("youngs modulus", "1e8", Double(0), "Young's modulus E [Pa].");
        prm.declare_entry("poisson ratio", "0.3", Double(0, 0.5), "Poisson's ratio.");
        prm.declare_entry(
          "restitution",
          "0.5",
          Double(0, 1),
          "Normal coefficient of restitution, met exactly by the Hertzian "
          "dashpot (pairs: geometric mean).");
        prm.declare_entry(
          "friction",
          "0.5",
          Double(0),
          "Coulomb sliding friction coefficient (pairs: geometric mean).");
        prm.declare_entry(
          "rolling friction",
          "0",
          Double(0),
          "Rolling resistance coefficient mu_roll (pairs: geometric mean).");
      }
    for (const auto &name : names_in(opened, "template"))
      {
        ScopedSubsection clump(prm, "template " + name);
        prm.declare_entry("shape",
                          "sphere",
                          Selection("sphere|sphere54|disk|rock14|random|spheres|file"),
                          "sphere; sphere54 (54 sub-spheres); disk (2 x 69 sub-spheres, "
                          "thickness 0.3 d); rock14 (irregular, 14 sub-spheres); random "
                          "(seeded irregular rock); spheres (the 'spheres' list); file "
                          "(a clump file, 'x y z r' per line).");
        prm.declare_entry("diameter",
                          "0.01",
                          Double(0),
                          "Size [m]: the diameter of the sphere of equal volume (sphere, "
                          "sphere54, rock14, random), or of the disk.");
        prm.declare_entry("spheres",
                          "",
                          Anything(),
                          "For shape = spheres: 'x y z r' of each sub-sphere [m], "
                          "separated by ';'.");
        prm.declare_entry("file", "", Anything(), "For shape = file: the clump file.");
        prm.declare_entry(
          "sub-spheres", "14", Integer(1), "For shape = random: number of sub-spheres.");
        prm.declare_entry(
          "seed", "1", Integer(0), "For shape = random: the rock's seed.");
        prm.declare_entry(
          "material",
          "",
          Anything(),
          "Its material (a 'material <name>' subsection); empty: the first.");
      }
    for (const auto &name : names_in(opened, "insertion"))
      {
        ScopedSubsection insertion(prm, "insertion " + name);
        prm.declare_entry("template",
                          "",
                          Anything(),
                          "The clump template to insert (not for method = file, whose "
                          "lines name their templates).");
        prm.declare_entry("method",
                          "lattice",
                          Selection("lattice|random|list|file"),
                          "lattice: a cubic lattice filling the region from its lower "
                          "corner; random: random positions without overlap; list: the "
                          "'positions' given; file: the clumps of a clump state file "
                          "('file'), as a scene of particles writes it at its end.");
        prm.declare_entry(
          "file",
          "",
          Anything(),
          "For method = file: a clump state file (relative to the scene file), a CSV "
          "line per clump 'template,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz': the name of a "
          "template of this scene, the centroid [m], the unit quaternion turning the "
          "template's frame into space, velocity [m/s] and angular velocity [rad/s]; "
          "lines starting with '#' and the header are skipped. 'region', 'count', "
          "'orientation' and 'velocity' do not apply.");
        prm.declare_entry(
          "region",
          "0, 0, 0 : 1, 1, 1",
          Anything(),
          "Box 'x0, y0, z0 : x1, y1, z1' that holds the inserted clumps [m].");
        prm.declare_entry("count",
                          "0",
                          Integer(0),
                          "Number of clumps; 0 fills the lattice (lattice only).");
        prm.declare_entry("spacing",
                          "0",
                          Double(0),
                          "Lattice spacing [m]; 0: 1.05 circumscribed diameters.");
        prm.declare_entry(
          "seed", "1", Integer(0), "Seed of random positions and orientations.");
        prm.declare_entry("random orientation",
                          "true",
                          Bool(),
                          "Turn each clump to a random orientation (otherwise to "
                          "'orientation').");
        prm.declare_entry("orientation",
                          "0, 0, 0, 1",
                          Anything(),
                          "With random orientation = false: the turn of each clump from "
                          "its template's frame, 'angle [degrees], axis x, y, z'.");
        prm.declare_entry("velocity", "0, 0, 0", Anything(), "Initial velocity [m/s].");
        prm.declare_entry("positions",
                          "",
                          Anything(),
                          "For method = list: 'x, y, z' of each clump's template origin, "
                          "separated by ';' [m].");
        prm.declare_entry("motion",
                          "free",
                          Selection("free|fixed|prescribed"),
                          "free: Newton-Euler; fixed: never moves (an obstacle); "
                          "prescribed: moves with the prescribed velocities whatever "
                          "the forces (a paddle, a moving gate).");
        prm.declare_entry("prescribed velocity",
                          "0; 0; 0",
                          Anything(),
                          "For motion = prescribed: the centroid's velocity, three "
                          "expressions of t separated by ';' [m/s].");
        prm.declare_entry("prescribed angular velocity",
                          "0; 0; 0",
                          Anything(),
                          "For motion = prescribed: the angular velocity, three "
                          "expressions of t separated by ';' [rad/s].");
      }
  }

  void ParticleParameters::parse_parameters(const ParameterFile &file)
  {
    dealii::ParameterHandler &prm    = file.handler();
    const auto                opened = file.subsections();

    std::map<std::string, unsigned int> material_index;
    for (const auto &name : names_in(opened, "material"))
      {
        ScopedSubsection s(prm, section + "/material " + name);
        Material         m;
        m.name                 = name;
        m.density              = prm.get_double("density");
        m.youngs_modulus       = prm.get_double("youngs modulus");
        m.poisson_ratio        = prm.get_double("poisson ratio");
        m.restitution          = prm.get_double("restitution");
        m.friction             = prm.get_double("friction");
        m.rolling_friction     = prm.get_double("rolling friction");
        const std::string path = section + "/material " + name;
        if (!(m.density > 0))
          file.fail(path + "/density", "the density must be positive");
        if (!(m.youngs_modulus > 0))
          file.fail(path + "/youngs modulus", "Young's modulus must be positive");
        if (!(m.restitution > 0))
          file.fail(path + "/restitution", "the restitution must be positive");
        material_index[name] = materials.size();
        materials.push_back(m);
      }
    if (materials.empty())
      {
        materials.push_back(Material());
        materials.back().name     = "default";
        material_index["default"] = 0;
      }
    const auto find_material = [&](const std::string &key_path, const std::string &name) {
      if (name.empty())
        return 0u;
      const auto found = material_index.find(name);
      if (found == material_index.end())
        file.fail(key_path, "there is no 'subsection material " + name + "'");
      return found->second;
    };

    ScopedSubsection particles(prm, section);
    gravity               = parse_vector(file, section + "/gravity", prm.get("gravity"));
    time_step             = prm.get_double("time step");
    rayleigh_fraction     = prm.get_double("rayleigh fraction");
    max_rayleigh_fraction = prm.get_double("max rayleigh fraction");
    skin_fraction         = prm.get_double("skin");
    const std::string rolling = prm.get("rolling model");
    rolling_model             = rolling == "epsd"              ? RollingModel::epsd
                                : rolling == "constant torque" ? RollingModel::constant_torque
                                                               : RollingModel::none;
    wall_material = find_material(section + "/wall material", prm.get("wall material"));
    monte_carlo   = prm.get("mass properties") == "monte carlo";
    monte_carlo_samples = prm.get_integer("monte carlo samples");
    mass_seed           = prm.get_integer("monte carlo seed");
    cells_per_edge      = prm.get_integer("octree cells");

    std::map<std::string, unsigned int> template_index;
    for (const auto &name : names_in(opened, "template"))
      {
        const std::string path = section + "/template " + name;
        ScopedSubsection  s(prm, "template " + name);
        ClumpTemplate     t;
        t.name                  = name;
        t.material              = find_material(path + "/material", prm.get("material"));
        const std::string shape = prm.get("shape");
        const double      d     = prm.get_double("diameter");
        if (!(d > 0) && shape != "spheres" && shape != "file")
          file.fail(path + "/diameter", "the diameter must be positive");
        if (shape == "sphere")
          t.spheres = shapes::sphere(d);
        else if (shape == "sphere54")
          t.spheres = shapes::sphere54(d);
        else if (shape == "disk")
          t.spheres = shapes::disk(d);
        else if (shape == "rock14")
          t.spheres = shapes::rock14(d);
        else if (shape == "random")
          t.spheres = shapes::random_rock(
            d, prm.get_integer("sub-spheres"), prm.get_integer("seed"));
        else if (shape == "spheres")
          {
            std::string text = prm.get("spheres");
            for (auto &c : text)
              if (c == ';')
                c = '\n';
            try
              {
                t.spheres = parse_sub_spheres(text, "sphere");
              }
            catch (const InputError &error)
              {
                file.fail(path + "/spheres", error.message);
              }
          }
        else
          {
            t.spheres = read_clump_file(
              file.file_beside(path + "/file", prm.get("file"), "clump file"));
          }
        template_index[name] = templates.size();
        templates.push_back(t);
      }

    for (const auto &name : names_in(opened, "insertion"))
      {
        const std::string path = section + "/insertion " + name;
        ScopedSubsection  s(prm, "insertion " + name);
        Insertion         insertion;
        insertion.name           = name;
        insertion.key_path       = path;
        const std::string method = prm.get("method");
        insertion.method         = method == "lattice"  ? Insertion::Method::lattice
                                   : method == "random" ? Insertion::Method::random
                                   : method == "list"   ? Insertion::Method::list
                                                        : Insertion::Method::file;
        if (insertion.method == Insertion::Method::file)
          {
            insertion.state_file =
              file.file_beside(path + "/file", prm.get("file"), "clump state file");
            insertion.records = read_clump_state(insertion.state_file);
            for (const auto &record : insertion.records)
              {
                const auto named = template_index.find(record.template_name);
                if (named == template_index.end())
                  throw InputError(insertion.state_file,
                                   record.line,
                                   "",
                                   "there is no 'subsection template " +
                                     record.template_name + "' in the scene " +
                                     file.file_name());
                insertion.record_templates.push_back(named->second);
              }
            insertion.template_index = insertion.record_templates.front();
          }
        else
          {
            const auto found = template_index.find(prm.get("template"));
            if (found == template_index.end())
              file.fail(path + "/template",
                        "there is no 'subsection template " + prm.get("template") + "'");
            insertion.template_index = found->second;
          }
        const auto corners = split_list(prm.get("region"), ':');
        if (corners.size() != 2)
          file.fail(path + "/region", "expected 'x0, y0, z0 : x1, y1, z1'");
        insertion.region_low  = parse_vector(file, path + "/region", corners[0]);
        insertion.region_high = parse_vector(file, path + "/region", corners[1]);
        if ((insertion.region_high.array() <= insertion.region_low.array()).any())
          file.fail(path + "/region", "the upper corner must lie above the lower one");
        insertion.count              = prm.get_integer("count");
        insertion.spacing            = prm.get_double("spacing");
        insertion.seed               = prm.get_integer("seed");
        insertion.random_orientation = prm.get_bool("random orientation");
        insertion.orientation =
          parse_orientation(file, path + "/orientation", prm.get("orientation"));
        insertion.velocity = parse_vector(file, path + "/velocity", prm.get("velocity"));
        const std::string motion              = prm.get("motion");
        insertion.motion                      = motion == "fixed"        ? Motion::fixed
                                                : motion == "prescribed" ? Motion::prescribed
                                                                         : Motion::free;
        insertion.prescribed_velocity         = prm.get("prescribed velocity");
        insertion.prescribed_angular_velocity = prm.get("prescribed angular velocity");
        for (const auto &[key, text] :
             {std::pair<std::string, std::string>{"prescribed velocity",
                                                  insertion.prescribed_velocity},
              {"prescribed angular velocity", insertion.prescribed_angular_velocity}})
          check_function(file, path + "/" + key, text, 3, 3);
        for (const auto &point : split_list(prm.get("positions"), ';'))
          if (!point.empty())
            insertion.positions.push_back(parse_vector(file, path + "/positions", point));
        if (insertion.method == Insertion::Method::list && insertion.positions.empty())
          file.fail(path + "/positions", "method = list needs positions");
        if (insertion.method == Insertion::Method::random && insertion.count == 0)
          file.fail(path + "/count", "method = random needs a count");
        insertions.push_back(insertion);
      }
  }

  ParticleSystem build_particle_system(const ParticleParameters  &parameters,
                                       const std::vector<Wall>   &walls,
                                       const Eigen::AlignedBox3d &domain,
                                       const ParameterFile       &file,
                                       const double               start_time,
                                       const MPI_Comm             communicator)
  {
    double largest_radius = 0;
    for (const auto &t : parameters.templates)
      for (const auto &s : t.spheres)
        largest_radius = std::max(largest_radius, s.radius);
    ParticleSystem system(communicator,
                          parameters.materials,
                          parameters.rolling_model,
                          parameters.skin_fraction * largest_radius);
    system.set_gravity(parameters.gravity);
    system.set_time(start_time);
    for (const auto &wall : walls)
      system.add_wall({wall.id, wall.point, wall.normal, parameters.wall_material});
    for (const auto &t : parameters.templates)
      {
        const double density = parameters.materials[t.material].density;
        system.add_type(
          t,
          parameters.monte_carlo
            ? monte_carlo_mass_properties(
                t.spheres, density, parameters.monte_carlo_samples, parameters.mass_seed)
            : union_mass_properties(t.spheres, density, parameters.cells_per_edge));
      }

    for (const auto &insertion : parameters.insertions)
      {
        const ClumpType &type   = system.type(insertion.template_index);
        const double     radius = type.circumscribed_radius;
        std::mt19937     generator(insertion.seed);
        // Prescribed velocities as functions of t (evaluated at the origin).
        ParticleSystem::PrescribedMotion prescribed;
        if (insertion.motion == Motion::prescribed)
          {
            std::shared_ptr<dealii::FunctionParser<3>> velocity =
              make_function<3>(insertion.prescribed_velocity, 3);
            std::shared_ptr<dealii::FunctionParser<3>> omega =
              make_function<3>(insertion.prescribed_angular_velocity, 3);
            prescribed = [velocity,
                          omega](const double t, Eigen::Vector3d &v, Eigen::Vector3d &w) {
              velocity->set_time(t);
              omega->set_time(t);
              const dealii::Point<3> origin;
              for (unsigned int d = 0; d < 3; ++d)
                {
                  v[d] = velocity->value(origin, d);
                  w[d] = omega->value(origin, d);
                }
            };
          }
        const auto place = [&](const Eigen::Vector3d &centroid) {
          const Eigen::Quaterniond orientation = insertion.random_orientation
                                                   ? random_orientation(generator)
                                                   : insertion.orientation;
          Eigen::Vector3d velocity = insertion.velocity, omega = Eigen::Vector3d::Zero();
          if (prescribed)
            prescribed(system.time(), velocity, omega);
          // The given point is where the clump's centroid goes.
          const unsigned int clump =
            system.add_clump(insertion.template_index,
                             centroid - orientation * type.template_centroid,
                             orientation,
                             velocity,
                             omega,
                             insertion.motion);
          if (prescribed)
            system.set_prescribed_motion(clump, prescribed);
        };
        const Eigen::Vector3d low =
          insertion.region_low + Eigen::Vector3d::Constant(radius);
        const Eigen::Vector3d high =
          insertion.region_high - Eigen::Vector3d::Constant(radius);
        if ((insertion.method == Insertion::Method::lattice ||
             insertion.method == Insertion::Method::random) &&
            (high.array() < low.array()).any())
          file.fail(insertion.key_path + "/region",
                    "the region is smaller than one clump (circumscribed diameter " +
                      format_number(2 * radius) + " m)");
        if (insertion.method == Insertion::Method::file)
          insert_from_state_file(insertion, walls, domain, system);
        else if (insertion.method == Insertion::Method::list)
          for (const auto &p : insertion.positions)
            place(p);
        else if (insertion.method == Insertion::Method::lattice)
          {
            const double spacing =
              insertion.spacing > 0 ? insertion.spacing : 2.1 * radius;
            Eigen::Array3i n;
            for (unsigned int d = 0; d < 3; ++d)
              n[d] =
                static_cast<int>(std::floor((high[d] - low[d]) / spacing + 1e-9)) + 1;
            const unsigned int capacity = n.prod();
            if (insertion.count > capacity)
              file.fail(insertion.key_path + "/count",
                        std::to_string(insertion.count) +
                          " clumps do not fit: the lattice has " +
                          std::to_string(capacity) + " places");
            const unsigned int count = insertion.count > 0 ? insertion.count : capacity;
            for (unsigned int k = 0; k < count; ++k)
              {
                const int i = k % n[0], j = (k / n[0]) % n[1], l = k / (n[0] * n[1]);
                place(low + spacing * Eigen::Vector3d(i, j, l));
              }
          }
        else
          {
            // Rejection sampling: the new circumscribed sphere must miss those of all
            // clumps already in the system (this and earlier insertions).
            std::uniform_real_distribution<double> unit(0, 1);
            unsigned int                           placed   = 0;
            unsigned long                          attempts = 0;
            while (placed < insertion.count)
              {
                if (++attempts > 1000ul * insertion.count + 10000)
                  file.fail(insertion.key_path + "/count",
                            "placed only " + std::to_string(placed) + " of " +
                              std::to_string(insertion.count) +
                              " clumps without overlap; enlarge the region");
                const Eigen::Vector3d p(low[0] + unit(generator) * (high[0] - low[0]),
                                        low[1] + unit(generator) * (high[1] - low[1]),
                                        low[2] + unit(generator) * (high[2] - low[2]));
                const auto           &clumps = system.clumps();
                if (std::any_of(clumps.begin(), clumps.end(), [&](const Clump &q) {
                      const double reach =
                        radius + system.type(q.type).circumscribed_radius;
                      return (p - q.position).squaredNorm() < reach * reach;
                    }))
                  continue;
                ++placed;
                place(p);
              }
          }
      }
    return system;
  }
} // namespace riprap::dem
