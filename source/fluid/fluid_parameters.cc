#include <riprap/core/function_input.h>
#include <riprap/fluid/fluid_parameters.h>

namespace riprap {
  void FluidParameters::declare_parameters(dealii::ParameterHandler &prm)
  {
    using namespace dealii::Patterns;
    ScopedSubsection section(prm, "fluid");
    prm.declare_entry(
      "density", "1000", Double(), "Fluid density rho [kg/m^3] of a single-phase scene.");
    prm.declare_entry("viscosity",
                      "1e-3",
                      Double(),
                      "Dynamic viscosity mu [Pa s] of a single-phase scene.");
    prm.declare_entry(
      "gravity",
      "0, 0",
      List(Double(), 2, 3),
      "Gravitational acceleration [m/s^2]. The pressure solved for is "
      "p_rgh = p - rho g.x (rho: the air's density in a two-phase scene), so "
      "gravity drives no flow at uniform density.");
    prm.declare_entry("body force",
                      "0; 0",
                      Anything(),
                      "Force per unit volume, muParser expressions of x, y, z, t per "
                      "component separated by ';' [N/m^3].");
    prm.declare_entry("initial velocity",
                      "0; 0",
                      Anything(),
                      "Velocity at the start time, expressions per component [m/s].");
    prm.declare_entry("initial pressure",
                      "0",
                      Anything(),
                      "Pressure p_rgh at the start time, an expression [Pa].");
    prm.declare_entry("velocity degree",
                      "2",
                      Integer(2, 4),
                      "Degree k of the Taylor-Hood pair Q_k / Q_(k-1).");
    prm.declare_entry(
      "pressure correction",
      "rotational",
      Selection("rotational|standard"),
      "Incremental pressure correction in rotational form (Guermond, Minev "
      "& Shen 2006) or the standard form.");
    prm.declare_entry("linear tolerance",
                      "1e-8",
                      Double(0),
                      "Relative residual at which the linear solvers stop.");
    prm.declare_entry("max linear iterations",
                      "3000",
                      Integer(1),
                      "Iterations after which a linear solve is a failure (a sphere of "
                      "4251 kg/m^3 just under glycerol's surface, air behind it, took "
                      "715 GMRES iterations of the momentum step).");
    prm.declare_entry(
      "momentum preconditioner",
      "auto",
      Selection("auto|amg|ilu|jacobi|matrix-free"),
      "Preconditioner of GMRES for the momentum step: Trilinos ML AMG, ILU(0) or "
      "Jacobi of the assembled matrix, or 'matrix-free': Jacobi, with the operator "
      "applied cell by cell by sum factorisation and no matrix built; 'auto': "
      "matrix-free where the density varies (the mass term dominates the operator at "
      "the steps the free surface allows) or clumps penalise it, AMG otherwise.");
    prm.declare_entry(
      "grad-div penalty",
      "auto",
      Anything(),
      "Coefficient c of the grad-div term c rho h^2 (a0/dt) (div u, div v) of the "
      "momentum step (h: the cell size), which keeps the velocity close to "
      "divergence-free where a large pressure gradient is hard to represent; 'auto': "
      "0.02 where the density varies, 0 at uniform density.");
    prm.declare_entry(
      "grad-div cells",
      "auto",
      Selection("auto|band and light phase|all"),
      "Where the density varies, the cells in which the grad-div term acts: 'band and "
      "light phase' those of the free surface's band (the density changing across the "
      "cell or the step) and those of the lighter phase, where the velocity's error "
      "from the pressure's is largest, left out of the denser phase, where it adds "
      "drag round penalised clumps (doc/method.md); 'all' every cell; 'auto' the "
      "first where clumps are in the scene, else the second (without the term in the "
      "denser phase the momentum solve of a dam break took 27 GMRES iterations a step "
      "against 18). At uniform density: every cell.");
    prm.declare_entry(
      "entropy viscosity",
      "0",
      Double(0),
      "Largest artificial viscosity c_max: nu = min(c_max h |u|, c_E h^2 |R| / "
      "|u|_max^2) per cell with R the residual of the kinetic energy equation "
      "(Guermond, Pasquetti & Popov 2011), h the node spacing; it damps grid-scale "
      "noise of under-resolved convection (the shear of walls at high Reynolds "
      "numbers) and stays out of the walls' terms (doc/method.md); 0: none.");
    prm.declare_entry(
      "entropy residual factor", "1", Double(0), "c_E of the entropy viscosity.");
    prm.declare_entry(
      "no-slip walls",
      "auto",
      Selection("auto|strong|weak"),
      "How walls impose u = 0: 'strong' at the nodes; 'weak' the normal component at "
      "the nodes and the tangential ones by Nitsche's method (Bazilevs & Hughes 2007), "
      "which on a mesh too coarse for the boundary layer lets the wall slip a little "
      "instead of holding the whole first cell back, and becomes no-slip as h falls; "
      "'auto': weak where the density varies, strong otherwise.");
    prm.declare_entry("wall penalty",
                      "2",
                      Double(1),
                      "Factor C of the Nitsche penalty C k^2 mu / h of weak walls (k the "
                      "velocity degree, h the cell's size normal to the wall); above 1 "
                      "for stability, large: closer to strong.");
    prm.declare_entry(
      "momentum preconditioner rebuild",
      "10",
      Integer(1),
      "Rebuild the momentum AMG or ILU every this many steps (and after a "
      "mesh change, or when its iterations have doubled); 1: every step.");
  }

  namespace {
    /// 'auto' (empty) or a number >= 0.
    std::optional<double> automatic_or_number(const ParameterFile &file,
                                              const std::string   &path)
    {
      const std::string text = file.handler().get(path.substr(path.find('/') + 1));
      if (text == "auto")
        return std::nullopt;
      try
        {
          std::size_t  end   = 0;
          const double value = std::stod(text, &end);
          if (end == text.size() && value >= 0)
            return value;
        }
      catch (const std::exception &)
        {}
      file.fail(path, "must be 'auto' or a number >= 0, not '" + text + "'");
    }
  } // namespace

  void FluidParameters::parse_parameters(const ParameterFile &file,
                                         const unsigned int   dim)
  {
    auto            &prm = file.handler();
    ScopedSubsection section(prm, "fluid");
    density   = prm.get_double("density");
    viscosity = prm.get_double("viscosity");
    if (density <= 0)
      file.fail("fluid/density", "the density must be positive");
    if (viscosity <= 0)
      file.fail("fluid/viscosity", "the viscosity must be positive");

    gravity = parse_numbers(prm.get("gravity"));
    if (!file.is_set("fluid/gravity"))
      gravity.assign(dim, 0.0);
    if (gravity.size() != dim)
      file.fail("fluid/gravity", "needs " + std::to_string(dim) + " components");

    body_force =
      vector_function_text(file, "fluid/body force", prm.get("body force"), dim);
    initial_velocity = vector_function_text(
      file, "fluid/initial velocity", prm.get("initial velocity"), dim);
    initial_pressure = prm.get("initial pressure");
    check_function(file, "fluid/initial pressure", initial_pressure, dim, 1);

    velocity_degree                  = prm.get_integer("velocity degree");
    rotational                       = prm.get("pressure correction") == "rotational";
    linear_tolerance                 = prm.get_double("linear tolerance");
    max_linear_iterations            = prm.get_integer("max linear iterations");
    const std::string preconditioner = prm.get("momentum preconditioner");
    momentum_preconditioner = preconditioner == "auto" ? MomentumPreconditioner::automatic
                              : preconditioner == "amg" ? MomentumPreconditioner::amg
                              : preconditioner == "ilu" ? MomentumPreconditioner::ilu
                              : preconditioner == "jacobi"
                                ? MomentumPreconditioner::jacobi
                                : MomentumPreconditioner::matrix_free;
    momentum_rebuild        = prm.get_integer("momentum preconditioner rebuild");
    grad_div                = automatic_or_number(file, "fluid/grad-div penalty");
    const std::string grad_div_cells = prm.get("grad-div cells");
    grad_div_in_heavy_phase =
      grad_div_cells == "auto" ? std::nullopt : std::optional(grad_div_cells == "all");
    entropy_viscosity       = prm.get_double("entropy viscosity");
    entropy_residual        = prm.get_double("entropy residual factor");
    const std::string walls = prm.get("no-slip walls");
    no_slip_walls           = walls == "auto"     ? NoSlipWalls::automatic
                              : walls == "strong" ? NoSlipWalls::strong
                                                  : NoSlipWalls::weak;
    wall_penalty            = prm.get_double("wall penalty");
  }
} // namespace riprap
