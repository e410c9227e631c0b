#include <riprap/core/function_input.h>
#include <riprap/two_phase/phase_parameters.h>

#include <deal.II/base/function_parser.h>

#include <memory>

namespace riprap {
  namespace {
    /// "a, b : c, d" as two lists of numbers; std::invalid_argument when malformed.
    std::pair<std::vector<double>, std::vector<double>> parse_pair(
      const std::string &text)
    {
      const auto parts = split_list(text, ':');
      if (parts.size() != 2)
        throw std::invalid_argument("needs two parts separated by ':'");
      return {parse_numbers(parts[0]), parse_numbers(parts[1])};
    }

    std::pair<double, double> parse_fluid(const ParameterFile &file,
                                          const std::string   &name)
    {
      const auto        values = parse_numbers(file.handler().get(name));
      const std::string key    = "phases/" + name;
      if (values.size() != 2)
        file.fail(key, "needs density and dynamic viscosity, e.g. 1000, 1e-3");
      if (values[0] <= 0)
        file.fail(key, "the density must be positive");
      if (values[1] <= 0)
        file.fail(key, "the viscosity must be positive");
      return {values[0], values[1]};
    }
  } // namespace

  void PhaseParameters::declare_parameters(dealii::ParameterHandler &prm)
  {
    using namespace dealii::Patterns;
    ScopedSubsection section(prm, "phases");
    prm.declare_entry("water",
                      "1000, 1e-3",
                      List(Double(), 2, 2),
                      "Density [kg/m^3] and dynamic viscosity [Pa s] of the heavier "
                      "phase, alpha_1 = 1.");
    prm.declare_entry("air",
                      "1.2, 1.8e-5",
                      List(Double(), 2, 2),
                      "Density [kg/m^3] and dynamic viscosity [Pa s] of the lighter "
                      "phase, alpha_1 = 0.");
    prm.declare_entry("surface tension",
                      "0.07",
                      Double(0),
                      "Surface tension coefficient sigma [N/m]; 0 switches it off.");
    prm.declare_entry(
      "initial water",
      "",
      Anything(),
      "The water at the start, a union of pieces separated by ';': 'box x0, y0[, z0] : "
      "x1, y1[, z1]', 'sphere cx, cy[, cz] : r', 'half space nx, ny[, nz] : c' (water "
      "where n.x <= c), 'function <expression of x, y, z>' (water where it is "
      "positive). Empty: all air.");
    prm.declare_entry("inflow water fraction",
                      "0",
                      Anything(),
                      "Water fraction of the fluid entering through open boundaries and "
                      "inlets, an expression of x, y, z, t.");
    prm.declare_entry("compression",
                      "1",
                      Double(0, 4),
                      "Interface compression coefficient c of the compressive flux "
                      "alpha_1 (1 - alpha_1) u_c, |u_c| = c |u| (paper Eq. 11-12); 0: "
                      "none.");
    prm.declare_entry("max courant",
                      "0.5",
                      Double(0, 1),
                      "Largest phase Courant number dt * (outflow of a cell) / (cell "
                      "volume); the explicit transport is bounded up to 1.");
    prm.declare_entry("max substeps",
                      "1",
                      Integer(1, 16),
                      "Transport steps per flow step, at most, each within 'max "
                      "courant' with the flow's velocity of the step's start: the flow's "
                      "step may reach this many times the phase's limit.");
    prm.declare_entry("interface smoothing",
                      "2",
                      Double(0.5, 10),
                      "Length eps, in finest cells, of the smoothing of alpha_1 from "
                      "which the level set, the normal and the curvature come.");
    prm.declare_entry("contact angle",
                      "90",
                      Double(0, 180),
                      "Contact angle at walls [degrees], measured in the water.");
    prm.declare_entry(
      "momentum density",
      "nodal",
      Selection("nodal|cell"),
      "The density of the momentum equation's mass and convection: 'nodal' from "
      "alpha_s, the volume-weighted mean of alpha_1 over the cells around each node "
      "(continuous; the drag of the energy-consistent form is then limited by the mass "
      "balance at the points, and the step is BDF2); 'cell' from the cell's alpha_1, "
      "with the energy-consistent form whole, first order in time. Gravity always "
      "takes the cell's alpha_1.");
    prm.declare_entry(
      "momentum drag",
      "cell",
      Selection("domain|cell|none"),
      "With the nodal momentum density, the share of the drag R/2 u of the "
      "energy-consistent form kept where R > 0 (R the mass balance of that density at "
      "the points; doc/method.md): 'cell' the share that keeps each cell's kinetic "
      "energy from growing (robust; slows a surge front by an amount that does not "
      "vanish with h), 'domain' the share that keeps the whole domain's from growing "
      "(from the step before), and at each point what keeps its energy from doubling "
      "in the step (the front of interFoam, but faster air), 'none' the advective "
      "form (not energy-stable).");
  }

  void PhaseParameters::parse_parameters(const ParameterFile &file,
                                         const unsigned int   dim)
  {
    auto            &prm = file.handler();
    ScopedSubsection section(prm, "phases");
    std::tie(water_density, water_viscosity) = parse_fluid(file, "water");
    std::tie(air_density, air_viscosity)     = parse_fluid(file, "air");
    if (air_density > water_density)
      file.fail("phases/air", "the air must be the lighter phase (alpha_1 = 0)");
    surface_tension = prm.get_double("surface tension");
    compression     = prm.get_double("compression");
    max_courant     = prm.get_double("max courant");
    max_substeps    = prm.get_integer("max substeps");
    if (max_courant <= 0)
      file.fail("phases/max courant", "must be positive");
    contact_angle          = prm.get_double("contact angle");
    smoothing_cells        = prm.get_double("interface smoothing");
    nodal_momentum_density = prm.get("momentum density") == "nodal";
    const std::string drag = prm.get("momentum drag");
    momentum_drag          = drag == "domain" ? DragLimit::domain
                             : drag == "none" ? DragLimit::none
                                              : DragLimit::cell;

    inflow_water_fraction = prm.get("inflow water fraction");
    check_function(file, "phases/inflow water fraction", inflow_water_fraction, dim, 1);

    const std::string key = "phases/initial water";
    initial_water.clear();
    for (const auto &piece : split_list(prm.get("initial water"), ';'))
      {
        if (piece.empty())
          continue;
        const auto  blank = piece.find(' ');
        std::string word  = piece.substr(0, blank);
        std::string rest  = blank == std::string::npos ? "" : piece.substr(blank + 1);
        if (word == "half" && rest.compare(0, 6, "space ") == 0)
          {
            word = "half space";
            rest = rest.substr(6);
          }
        WaterRegion region;
        try
          {
            if (word == "function")
              {
                region.kind       = WaterRegion::Kind::function;
                region.expression = rest;
                check_function(file, key, rest, dim, 1);
              }
            else if (word == "box" || word == "sphere" || word == "half space")
              {
                const auto [first, second] = parse_pair(rest);
                region.first               = first;
                region.second              = second;
                if (first.size() != dim)
                  throw std::invalid_argument("'" + word + "' needs " +
                                              std::to_string(dim) + " coordinates first");
                if (word == "box")
                  {
                    region.kind = WaterRegion::Kind::box;
                    if (second.size() != dim)
                      throw std::invalid_argument("'box' needs two corners");
                  }
                else
                  {
                    region.kind = word == "sphere" ? WaterRegion::Kind::sphere
                                                   : WaterRegion::Kind::half_space;
                    if (second.size() != 1)
                      throw std::invalid_argument("'" + word +
                                                  "' needs one number after ':'");
                    region.value = second[0];
                    if (region.kind == WaterRegion::Kind::sphere && region.value <= 0)
                      throw std::invalid_argument("the radius must be positive");
                  }
              }
            else
              throw std::invalid_argument(
                "'" + word +
                "' is not a piece of water (box, sphere, half space, function)");
          }
        catch (const std::invalid_argument &error)
          {
            file.fail(key, "'" + piece + "': " + error.what());
          }
        initial_water.push_back(region);
      }
  }

  template <int dim>
  std::function<bool(const dealii::Point<dim> &)> water_indicator(
    const std::vector<WaterRegion> &regions)
  {
    std::vector<std::function<bool(const dealii::Point<dim> &)>> tests;
    for (const auto &region : regions)
      {
        dealii::Point<dim> a, b;
        for (unsigned int d = 0; d < dim; ++d)
          {
            a[d] = region.first.size() == dim ? region.first[d] : 0;
            b[d] = region.second.size() == dim ? region.second[d] : 0;
          }
        switch (region.kind)
          {
            case WaterRegion::Kind::box:
              tests.emplace_back([a, b](const dealii::Point<dim> &x) {
                for (unsigned int d = 0; d < dim; ++d)
                  if (x[d] < std::min(a[d], b[d]) || x[d] > std::max(a[d], b[d]))
                    return false;
                return true;
              });
              break;
            case WaterRegion::Kind::sphere:
              tests.emplace_back([a, r = region.value](const dealii::Point<dim> &x) {
                return x.distance(a) <= r;
              });
              break;
            case WaterRegion::Kind::half_space:
              tests.emplace_back([n = dealii::Tensor<1, dim>(a),
                                  c = region.value](const dealii::Point<dim> &x) {
                return n * x <= c;
              });
              break;
            case WaterRegion::Kind::function:
              {
                std::shared_ptr<dealii::FunctionParser<dim>> function =
                  make_function<dim>(region.expression, 1);
                tests.emplace_back([function](const dealii::Point<dim> &x) {
                  return function->value(x) > 0;
                });
                break;
              }
          }
      }
    return [tests](const dealii::Point<dim> &x) {
      for (const auto &test : tests)
        if (test(x))
          return true;
      return false;
    };
  }

  template std::function<bool(const dealii::Point<2> &)> water_indicator<2>(
    const std::vector<WaterRegion> &);
  template std::function<bool(const dealii::Point<3> &)> water_indicator<3>(
    const std::vector<WaterRegion> &);
} // namespace riprap
