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
      "that one momentum step removes where the solid fraction is 1; the penalisation "
      "is kappa = alpha_s rho c_v / ((1 - c_v) dt).");
    prm.declare_entry("volume correction",
                      "true",
                      Bool(),
                      "Offset each clump's surface so that its solid fraction, "
                      "integrated with the fluid's quadrature, has the clump's volume "
                      "(the smoothing alone adds about 0.6 % at 8 cells per diameter).");
  }

  void CouplingParameters::parse_parameters(const ParameterFile &file)
  {
    auto            &prm = file.handler();
    ScopedSubsection section(prm, "coupling");
    force           = prm.get("force") == "stress divergence" ? Force::stress_divergence
                                                              : Force::momentum_exchange;
    dem_substeps    = prm.get_integer("dem substeps");
    smoothing_cells = prm.get_double("smoothing width");
    relaxation      = prm.get_double("penalty relaxation");
    correct_volumes = prm.get_bool("volume correction");
    if (relaxation <= 0)
      file.fail("coupling/penalty relaxation", "must be above 0");
  }
} // namespace riprap
