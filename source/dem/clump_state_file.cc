#include <riprap/core/input_error.h>
#include <riprap/core/parameter_file.h>
#include <riprap/dem/clump_state_file.h>

#include <fstream>
#include <iomanip>
#include <limits>
#include <stdexcept>

namespace riprap::dem {
  const char *const clump_state_header = "template,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz";

  void write_clump_state(const ParticleSystem &system, const std::string &file_name)
  {
    std::ofstream out(file_name);
    out << "# riprap clump state at t = "
        << std::setprecision(std::numeric_limits<double>::max_digits10) << system.time()
        << " s, " << system.clumps().size() << " clumps\n"
        << "# template: the clump template's name; x, y, z: centroid [m]; qw, qx, qy, "
           "qz: unit quaternion turning the template's frame into space; vx, vy, vz: "
           "velocity [m/s]; wx, wy, wz: angular velocity [rad/s]\n"
        << clump_state_header << "\n";
    for (const Clump &clump : system.clumps())
      {
        const ClumpType         &type = system.type(clump.type);
        const Eigen::Quaterniond q    = clump.orientation * type.template_to_body;
        out << type.name;
        for (const double v : {clump.position[0],
                               clump.position[1],
                               clump.position[2],
                               q.w(),
                               q.x(),
                               q.y(),
                               q.z(),
                               clump.velocity[0],
                               clump.velocity[1],
                               clump.velocity[2],
                               clump.angular_velocity[0],
                               clump.angular_velocity[1],
                               clump.angular_velocity[2]})
          out << ',' << v;
        out << '\n';
      }
    if (!out)
      throw std::runtime_error("cannot write the clump state file " + file_name);
  }

  std::vector<ClumpRecord> read_clump_state(const std::string &file_name)
  {
    std::ifstream in(file_name);
    if (!in)
      throw InputError(file_name, 0, "", "cannot open the clump state file");
    std::vector<ClumpRecord> records;
    std::string              line;
    unsigned int             number = 0;
    while (std::getline(in, line))
      {
        ++number;
        line = trim(line.substr(0, line.find('#')));
        if (line.empty() || line == clump_state_header)
          continue;
        const std::vector<std::string> fields = split_list(line, ',');
        if (fields.size() != 14)
          throw InputError(file_name,
                           number,
                           "",
                           "expected 14 fields '" + std::string(clump_state_header) +
                             "', found " + std::to_string(fields.size()));
        std::vector<double> values;
        try
          {
            values = parse_numbers(line.substr(line.find(',') + 1));
          }
        catch (const std::invalid_argument &error)
          {
            throw InputError(file_name, number, "", error.what());
          }
        ClumpRecord record;
        record.template_name = fields[0];
        record.centroid      = Eigen::Vector3d(values[0], values[1], values[2]);
        record.orientation =
          Eigen::Quaterniond(values[3], values[4], values[5], values[6]);
        if (!(record.orientation.norm() > 1e-6))
          throw InputError(file_name, number, "", "the quaternion must not be zero");
        record.orientation.normalize();
        record.velocity         = Eigen::Vector3d(values[7], values[8], values[9]);
        record.angular_velocity = Eigen::Vector3d(values[10], values[11], values[12]);
        record.line             = number;
        records.push_back(record);
      }
    if (records.empty())
      throw InputError(file_name, 0, "", "the clump state file holds no clump");
    return records;
  }
} // namespace riprap::dem
