#include <riprap/coupling/coupling_parameters.h>

namespace riprap {
  void CouplingParameters::declare_parameters(dealii::ParameterHandler &prm)
  {
    using namespace dealii::Patterns;
    ScopedSubsection section(prm, "coupling");
    prm.declare_entry(
      "force",
      "momentum exchange",
      Selection("momentum exchange|stress divergence"),
      "The fluid's force and torque on each clump: 'momentum exchange' (what the "
      "penalisation takes from the fluid, plus the change of the momentum of the fluid "
      "inside the clump, less its weight) or 'stress divergence' (the paper's Eq. "
      "19-20: -grad p + div tau weighted by the solid fraction, by parts). Both are "
      "written to the CSV; this one moves the clumps.");
    prm.declare_entry("dem substeps",
                      "0",
                      Integer(0),
                      "DEM steps per fluid step, the fluid's force and torque held over "
                      "them; 0: the fewest that keep the DEM step within "
                      "'particles/time step' (or its Rayleigh fraction).");
    prm.declare_entry("smoothing width",
                      "1",
                      Double(0.1, 10),
                      "Width, in cells, over which the solid fraction goes from 0 to 1 "
                      "across a clump's surface.");
    prm.declare_entry(
      "penalty relaxation",
      "0.99",
      Double(0, 0.999999),
      "c_v: the share of the difference between the fluid's and the clump's velocity "
      "that one momentum step removes inside the clump; the penalisation is kappa = "
      "c_v / (1 - c_v) m (rho / dt + F mu / h^2) with m the clump's mask (see 'mask "
      "offset') and F the 'penalty viscous factor'.");
    prm.declare_entry(
      "penalty viscous factor",
      "256",
      Double(0),
      "F of the penalisation's viscous term F mu / h^2 (h the cell's edge). Large, so "
      "that in slow viscous flow too the penalisation outweighs the fluid's own terms "
      "out to the mask's outer edge, as rho / dt does in fast flow: the flow then sees "
      "the surface at the mask's edge whatever the ratio of the two. With 1 a fixed "
      "sphere at 8 cells per diameter saw a sphere smaller in Stokes flow and larger at "
      "Re 50, by up to a tenth of its radius (doc/validation.md).");
    prm.declare_entry(
      "fictitious phase",
      "local",
      Selection("local|carried"),
      "In two-phase scenes, the phase of the fictitious fluid inside the clumps: "
      "'local', each step the phase around the clump (below the plane fitted to the "
      "level set in the cells 1 to 3 cells outside it where the surface passes, else "
      "their mean water fraction), in each cell in proportion to its solid fraction, so "
      "that the surface passes through a clump crossing it; 'carried', what the rigid "
      "motion carries in, so that a clump entering the water stays wrapped in its air "
      "(a contact angle of 180 degrees).");
    prm.declare_entry(
      "mask offset",
      "1",
      Double(0, 1),
      "Where the penalisation's mask m, the smoothed Heaviside of the solid fraction, is "
      "centred, in smoothing half-widths inside the clump's surface: 1 holds it inside "
      "the surface (0 outside it, 1 deeper than one smoothing width), 0 centres it on "
      "the surface as the solid fraction is. The flow sees the surface about at the "
      "mask's outer edge, (1 - offset) eps outside the surface, where the penalisation "
      "outweighs the fluid's own terms (see 'penalty viscous factor'): with 1 on the "
      "surface (at 8 cells per diameter the Stokes drag of a periodic array of spheres "
      "within 0.1 %, the torque of a turning sphere within 0.2 %, doc/validation.md).");
    prm.declare_entry(
      "added mass coefficient",
      "1",
      Double(0),
      "C_V of the virtual mass that keeps light clumps stable (Schwarz, Kempe & "
      "Froehlich 2015): the DEM moves each clump with its mass plus C_V rho_f V and "
      "adds C_V rho_f V times its acceleration of the last fluid step to the fluid's "
      "force (likewise for rotation with C_V rho_f / rho_p times its largest principal "
      "moment); rho_f the densest fluid. 0: none.");
    prm.declare_entry(
      "viscous virtual moment",
      "1",
      Double(0),
      "k: each fluid step of length dt adds k pi mu d^3 dt to each clump's virtual "
      "moment, with the matching torque (d the clump's volume-equivalent diameter, mu "
      "the largest viscosity). The fluid's torque reaches the clump a step late; to a "
      "rotation that changes sign every step it responds with several times Stokes's "
      "pi mu d^3 (3.5 times at 8 cells per diameter, measured with the viscous factor 1 "
      "and the mask offset 0.25), which "
      "grows unless the coefficient stays below 2 I + 4 I_v over dt. This moment "
      "makes that bound 4 k pi mu d^3 higher at every step (doc/method.md). 0: none.");
    prm.declare_entry("volume correction",
                      "true",
                      Bool(),
                      "Offset each clump's surface so that its solid fraction, "
                      "integrated with the fluid's quadrature, has the clump's volume "
                      "(the smoothing alone adds about 0.6 % at 8 cells per diameter).");
    prm.declare_entry("time series clumps",
                      "10",
                      Integer(0),
                      "The first this many clumps each have columns in the CSV "
                      "(clump_<k>_position_x, ..._velocity_, ..._angular_velocity_, "
                      "..._exchange_force_, ..._stress_force_, ..._exchange_torque_, "
                      "..._stress_torque_, ..._contact_force_: the DEM's contact "
                      "force at the end of the step); the column contacts counts the "
                      "touching sub-sphere pairs, clump-clump and clump-wall. Every "
                      "scene with particles in a fluid also has, over all clumps: "
                      "mean_fluid_force (the mean magnitude of the fluid's force on a "
                      "clump, in the form 'force' gives the DEM; Shen et al. 2022, Eq. "
                      "46) and norm_of_mean_fluid_force (the magnitude of the mean), "
                      "mean_contact_force (the mean magnitude per sub-sphere contact, "
                      "Eq. 47), mean_clump_contact_force (the mean magnitude of a "
                      "clump's summed contact force: its weight less buoyancy at "
                      "rest), max_clump_speed, moved_clumps (the clumps farther than "
                      "their circumscribed radius from their start) and dem_substeps "
                      "(DEM steps in the last fluid step).");
  }

  void CouplingParameters::parse_parameters(const ParameterFile &file)
  {
    auto            &prm = file.handler();
    ScopedSubsection section(prm, "coupling");
    force           = prm.get("force") == "stress divergence" ? Force::stress_divergence
                                                              : Force::momentum_exchange;
    dem_substeps    = prm.get_integer("dem substeps");
    smoothing_cells = prm.get_double("smoothing width");
    mask_offset     = prm.get_double("mask offset");
    relaxation      = prm.get_double("penalty relaxation");
    viscous_factor  = prm.get_double("penalty viscous factor");
    correct_volumes = prm.get_bool("volume correction");
    time_series_clumps = prm.get_integer("time series clumps");
    added_mass         = prm.get_double("added mass coefficient");
    viscous_moment     = prm.get_double("viscous virtual moment");
    local_phase        = prm.get("fictitious phase") == "local";
    if (relaxation <= 0)
      file.fail("coupling/penalty relaxation", "must be above 0");
  }
} // namespace riprap
