#pragma once

#include <riprap/core/parameter_file.h>

#include <deal.II/base/types.h>

#include <map>
#include <string>
#include <vector>

namespace riprap {
  /// What the flow sees at a boundary id.
  enum class BoundaryType
  {
    wall,    ///< no slip, u = 0
    slip,    ///< free slip, u.n = 0 and no tangential stress
    inlet,   ///< prescribed velocity (muParser function of x, y, z, t)
    open,    ///< prescribed total pressure; fluid may leave or enter
    periodic ///< paired with another id by a translation along an axis
  };

  struct BoundaryCondition
  {
    BoundaryType               type = BoundaryType::wall;
    std::string                velocity; // inlet: dim expressions, ';'-separated
    double                     total_pressure     = 0; // open
    dealii::types::boundary_id periodic_partner   = dealii::numbers::invalid_boundary_id;
    unsigned int               periodic_direction = 0;
    std::string                key_path; // "mesh/boundary 3", for messages
  };

  /**
   * The `mesh` subsection: which coarse mesh, how it is refined at the start, how
   * curved cells are mapped, and the condition on every boundary id (one
   * `subsection boundary <id>` each).
   */
  struct MeshParameters
  {
    enum class Type
    {
      box,
      channel_with_cylinder,
      gmsh
    };

    /// @p opened: subsections the file opens; a `boundary <id>` is declared for each
    /// id used (and `boundary 0` when documenting the parameters).
    static void declare_parameters(dealii::ParameterHandler    &prm,
                                   const std::set<std::string> &opened);
    void        parse_parameters(const ParameterFile &file, unsigned int dim);

    bool has_boundary_type(BoundaryType type) const;

    /// Whether nothing crosses the boundary @p id (a wall or a slip wall).
    bool is_impermeable(dealii::types::boundary_id id) const;

    Type                                                    type = Type::box;
    std::vector<double>                                     box_lower;
    std::vector<double>                                     box_upper;
    std::vector<unsigned int>                               repetitions;
    std::string                                             file_name;
    unsigned int                                            initial_refinement = 0;
    unsigned int                                            mapping_degree     = 0;
    std::map<dealii::types::boundary_id, BoundaryCondition> boundaries;
  };
} // namespace riprap
