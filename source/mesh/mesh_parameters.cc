#include <riprap/core/function_input.h>
#include <riprap/mesh/mesh_parameters.h>

namespace riprap {
  namespace {
    const std::string boundary_prefix = "mesh/boundary ";

    // Ids of the `boundary <id>` subsections that the file opens.
    std::vector<unsigned int> boundary_ids_in(const std::set<std::string> &opened)
    {
      std::vector<unsigned int> ids;
      for (const auto &path : opened)
        if (path.rfind(boundary_prefix, 0) == 0)
          {
            const std::string id = path.substr(boundary_prefix.size());
            if (!id.empty() && id.find('/') == std::string::npos &&
                id.find_first_not_of("0123456789") == std::string::npos)
              ids.push_back(std::stoul(id));
          }
      return ids;
    }
  } // namespace

  void MeshParameters::declare_parameters(dealii::ParameterHandler    &prm,
                                          const std::set<std::string> &opened)
  {
    using namespace dealii::Patterns;
    ScopedSubsection section(prm, "mesh");
    prm.declare_entry(
      "type",
      "box",
      Selection("box|channel with cylinder|gmsh"),
      "Coarse mesh: a subdivided box, deal.II's channel with a cylinder "
      "(Schaefer-Turek geometry, ids 0 inlet, 1 outlet, 2 cylinder, 3 walls), "
      "or a Gmsh .msh file.");
    prm.declare_entry("box",
                      "0, 0 : 1, 1",
                      Anything(),
                      "Box corners 'x0, y0[, z0] : x1, y1[, z1]'; boundary ids 0..5 are "
                      "the faces x-, x+, y-, y+, z-, z+. Not set: the unit square or "
                      "cube.");
    prm.declare_entry("repetitions",
                      "1, 1",
                      List(Integer(1), 2, 3),
                      "Coarse cells of the box along each axis. Not set: one per axis.");
    prm.declare_entry(
      "file",
      "",
      Anything(),
      "Gmsh .msh file (relative paths start at the parameter file's folder); "
      "physical ids become boundary ids.");
    prm.declare_entry("initial refinement",
                      "0",
                      Integer(0, 12),
                      "Global refinements of the coarse mesh before the run.");
    prm.declare_entry(
      "mapping degree",
      "0",
      Integer(0, 4),
      "Polynomial degree of the cell mapping; 0 chooses the velocity degree "
      "for meshes with curved boundaries and 1 for the others.");

    std::vector<unsigned int> ids = boundary_ids_in(opened);
    if (ids.empty())
      ids.push_back(0); // documents the layout of a boundary subsection
    for (const unsigned int id : ids)
      {
        ScopedSubsection boundary(prm, "boundary " + std::to_string(id));
        prm.declare_entry(
          "condition",
          "wall",
          Selection("wall|slip|inlet|open|periodic"),
          "Condition on this boundary id: no-slip wall, free slip, velocity "
          "inlet, open (prescribed total pressure, in- and outflow), periodic.");
        prm.declare_entry(
          "velocity",
          "0; 0",
          Anything(),
          "Inlet velocity, one muParser expression of x, y, z, t per component, "
          "separated by ';' [m/s].");
        prm.declare_entry(
          "total pressure",
          "0",
          Double(),
          "Open boundary: static pressure where fluid leaves, total pressure "
          "p + rho |u|^2 / 2 where it enters [Pa].");
        prm.declare_entry("periodic partner",
                          "-1",
                          Integer(-1),
                          "Periodic: the boundary id this one is identified with.");
        prm.declare_entry("periodic direction",
                          "auto",
                          Selection("auto|x|y|z"),
                          "Periodic: the axis along which the partner is a translate; "
                          "auto: on a box the axis of the two faces (ids 2i and 2i+1 "
                          "lie on axis i), on other meshes x.");
      }
  }

  void MeshParameters::parse_parameters(const ParameterFile &file, const unsigned int dim)
  {
    auto            &prm = file.handler();
    ScopedSubsection section(prm, "mesh");

    const std::string type_name = prm.get("type");
    type                        = type_name == "box"                     ? Type::box
                                  : type_name == "channel with cylinder" ? Type::channel_with_cylinder
                                                                         : Type::gmsh;

    if (type == Type::box)
      {
        // The declared defaults are written for 2D; a file that sets neither key gets
        // the unit box of its own dimension.
        const bool three_d_default = dim == 3 && !file.is_set("mesh/box");
        const auto corners =
          split_list(three_d_default ? "0, 0, 0 : 1, 1, 1" : prm.get("box"), ':');
        try
          {
            if (corners.size() != 2)
              throw std::invalid_argument("expected two corners separated by ':'");
            box_lower = parse_numbers(corners[0]);
            box_upper = parse_numbers(corners[1]);
          }
        catch (const std::invalid_argument &error)
          {
            file.fail("mesh/box", error.what());
          }
        if (box_lower.size() != dim || box_upper.size() != dim)
          file.fail("mesh/box",
                    "each corner needs " + std::to_string(dim) + " coordinates");
        for (unsigned int d = 0; d < dim; ++d)
          if (box_lower[d] >= box_upper[d])
            file.fail("mesh/box",
                      "the first corner must be below the second on every axis");

        repetitions.clear();
        const bool default_repetitions = dim == 3 && !file.is_set("mesh/repetitions");
        for (const auto &count :
             split_list(default_repetitions ? "1, 1, 1" : prm.get("repetitions"), ','))
          repetitions.push_back(std::stoul(count));
        if (repetitions.size() != dim)
          file.fail("mesh/repetitions", "needs " + std::to_string(dim) + " numbers");
      }

    if (type == Type::gmsh)
      {
        file_name = file.file_beside("mesh/file", prm.get("file"), "mesh file");
      }

    initial_refinement = prm.get_integer("initial refinement");
    mapping_degree     = prm.get_integer("mapping degree");

    boundaries.clear();
    for (const unsigned int id : boundary_ids_in(file.subsections()))
      {
        const std::string path = "boundary " + std::to_string(id);
        ScopedSubsection  boundary(prm, path);
        BoundaryCondition condition;
        condition.key_path     = "mesh/" + path;
        const std::string kind = prm.get("condition");
        condition.type         = kind == "wall"    ? BoundaryType::wall
                                 : kind == "slip"  ? BoundaryType::slip
                                 : kind == "inlet" ? BoundaryType::inlet
                                 : kind == "open"  ? BoundaryType::open
                                                   : BoundaryType::periodic;
        if (condition.type == BoundaryType::inlet)
          {
            condition.velocity = vector_function_text(
              file, condition.key_path + "/velocity", prm.get("velocity"), dim);
          }
        condition.total_pressure = prm.get_double("total pressure");
        if (condition.type == BoundaryType::periodic)
          {
            const int partner = prm.get_integer("periodic partner");
            if (partner < 0 || static_cast<unsigned int>(partner) == id)
              file.fail(condition.key_path + "/periodic partner",
                        "a periodic boundary needs another boundary id as its partner");
            condition.periodic_partner   = partner;
            const std::string direction  = prm.get("periodic direction");
            condition.periodic_direction = direction != "auto" ? direction[0] - 'x'
                                           : type == Type::box
                                             ? std::min<unsigned int>(id, partner) / 2
                                             : 0;
            if (condition.periodic_direction >= dim)
              file.fail(condition.key_path + "/periodic direction",
                        "there is no axis " +
                          std::string(1, 'x' + condition.periodic_direction) + " in " +
                          std::to_string(dim) + "D");
          }
        boundaries[id] = condition;
      }

    for (const auto &[id, condition] : boundaries)
      if (condition.type == BoundaryType::periodic)
        {
          const auto partner = boundaries.find(condition.periodic_partner);
          if (partner == boundaries.end() ||
              partner->second.type != BoundaryType::periodic ||
              partner->second.periodic_partner != id ||
              partner->second.periodic_direction != condition.periodic_direction)
            file.fail(condition.key_path + "/periodic partner",
                      "boundary " + std::to_string(condition.periodic_partner) +
                        " must be periodic with partner " + std::to_string(id) +
                        " along the same axis");
        }
  }

  bool MeshParameters::is_impermeable(const dealii::types::boundary_id id) const
  {
    const BoundaryType type = boundaries.at(id).type;
    return type == BoundaryType::wall || type == BoundaryType::slip;
  }

  bool MeshParameters::has_boundary_type(const BoundaryType wanted) const
  {
    for (const auto &entry : boundaries)
      if (entry.second.type == wanted)
        return true;
    return false;
  }
} // namespace riprap
