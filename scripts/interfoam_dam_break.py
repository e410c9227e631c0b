"""OpenFOAM's interFoam (Debian package `openfoam`, laminar, MULES) on the dam break of a
water column in a box with walls and an open top, uniform mesh: the case, the run and
the surge front, measured as riprap measures it (CSV column water_front): the largest
x_c + (alpha - 1/2) h_x over the cells with alpha >= 1/2. Used by scripts/bench_twophase
and scripts/validate_dam_break.
"""
import glob
import os
import re
import subprocess
import time

FOAM_ENVIRONMENT = "/usr/share/openfoam/etc/bashrc"


def available():
    return os.path.exists(FOAM_ENVIRONMENT)


def foam_dictionary(path, kind, body):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    header = ("FoamFile\n{\n    version 2.0;\n    format ascii;\n    class %s;\n"
              "    object %s;\n}\n" % (kind, os.path.basename(path)))
    with open(path, "w") as f:
        f.write(header + body)


def write_case(case, size, cells, column, end_time, ranks, write_interval=0.02,
               courant=0.5):
    """The case folder of a water column column = (x, y, z) in the corner x = y = z = 0
    of a box size = (length, width, height) with walls and an open top, on the uniform
    mesh cells = (nx, ny, nz); ny = 1 makes it the plane problem (front and back empty).
    courant: interFoam's maxCo and maxAlphaCo.
    """
    length, width, height = size
    nx, ny, nz = cells
    side_walls, front_and_back = " (0 1 5 4) (3 7 6 2)", ""
    if ny == 1:
        side_walls = ""
        front_and_back = "\n    frontAndBack { type empty; faces ((0 1 5 4) (3 7 6 2)); }"
    empty_patch = "    frontAndBack { type empty; }\n" if ny == 1 else ""
    foam_dictionary(os.path.join(case, "system", "blockMeshDict"), "dictionary", f"""
convertToMeters 1;
vertices ((0 0 0) ({length} 0 0) ({length} {width} 0) (0 {width} 0)
          (0 0 {height}) ({length} 0 {height}) ({length} {width} {height}) (0 {width} {height}));
blocks (hex (0 1 2 3 4 5 6 7) ({nx} {ny} {nz}) simpleGrading (1 1 1));
boundary
(
    walls {{ type wall; faces ((0 4 7 3) (1 2 6 5) (0 3 2 1){side_walls}); }}
    atmosphere {{ type patch; faces ((4 5 6 7)); }}{front_and_back}
);
""")
    foam_dictionary(os.path.join(case, "system", "controlDict"), "dictionary", f"""
application interFoam;
startFrom startTime;
startTime 0;
stopAt endTime;
endTime {end_time};
deltaT 1e-4;
writeControl adjustableRunTime;
writeInterval {write_interval};
purgeWrite 0;
writeFormat ascii;
writePrecision 6;
writeCompression off;
timeFormat general;
timePrecision 6;
runTimeModifiable no;
adjustTimeStep yes;
maxCo {courant};
maxAlphaCo {courant};
maxDeltaT 1;
""")
    foam_dictionary(os.path.join(case, "system", "fvSchemes"), "dictionary", """
ddtSchemes { default Euler; }
gradSchemes { default Gauss linear; }
divSchemes
{
    div(rhoPhi,U) Gauss linearUpwind grad(U);
    div(phi,alpha) Gauss vanLeer;
    div(phirb,alpha) Gauss linear;
    div(((rho*nuEff)*dev2(T(grad(U))))) Gauss linear;
}
laplacianSchemes { default Gauss linear corrected; }
interpolationSchemes { default linear; }
snGradSchemes { default corrected; }
""")
    foam_dictionary(os.path.join(case, "system", "fvSolution"), "dictionary", """
solvers
{
    "alpha.water.*" { nAlphaCorr 2; nAlphaSubCycles 1; cAlpha 1; MULESCorr yes;
                      nLimiterIter 3; solver smoothSolver; smoother symGaussSeidel;
                      tolerance 1e-8; relTol 0; }
    "pcorr.*" { solver PCG; preconditioner DIC; tolerance 1e-5; relTol 0; }
    p_rgh { solver PCG; preconditioner DIC; tolerance 1e-7; relTol 0.05; }
    p_rghFinal { $p_rgh; relTol 0; }
    "(U|UFinal)" { solver smoothSolver; smoother symGaussSeidel; tolerance 1e-6;
                   relTol 0; }
}
PIMPLE { momentumPredictor no; nOuterCorrectors 1; nCorrectors 3;
         nNonOrthogonalCorrectors 0; }
relaxationFactors { equations { ".*" 1; } }
""")
    foam_dictionary(os.path.join(case, "system", "setFieldsDict"), "dictionary", f"""
defaultFieldValues ( volScalarFieldValue alpha.water 0 );
regions ( boxToCell {{ box (0 0 0) ({column[0]} {column[1]} {column[2]});
                      fieldValues ( volScalarFieldValue alpha.water 1 ); }} );
""")
    foam_dictionary(os.path.join(case, "system", "decomposeParDict"), "dictionary",
                    f"numberOfSubdomains {ranks};\nmethod simple;\n"
                    f"simpleCoeffs {{ n ({ranks} 1 1); delta 0.001; }}\n")
    foam_dictionary(os.path.join(case, "constant", "transportProperties"), "dictionary",
                    """
phases (water air);
water { transportModel Newtonian; nu 1e-06; rho 1000; }
air { transportModel Newtonian; nu 1.5e-05; rho 1.2; }
sigma 0.07;
""")
    foam_dictionary(os.path.join(case, "constant", "turbulenceProperties"), "dictionary",
                    "simulationType laminar;\n")
    foam_dictionary(os.path.join(case, "constant", "g"), "uniformDimensionedVectorField",
                    "dimensions [0 1 -2 0 0 0 0];\nvalue (0 0 -9.81);\n")
    foam_dictionary(os.path.join(case, "0", "U"), "volVectorField", """
dimensions [0 1 -1 0 0 0 0];
internalField uniform (0 0 0);
boundaryField
{
    walls { type noSlip; }
    atmosphere { type pressureInletOutletVelocity; value uniform (0 0 0); }
""" + empty_patch + """}
""")
    foam_dictionary(os.path.join(case, "0", "p_rgh"), "volScalarField", """
dimensions [1 -1 -2 0 0 0 0];
internalField uniform 0;
boundaryField
{
    walls { type fixedFluxPressure; value uniform 0; }
    atmosphere { type totalPressure; p0 uniform 0; }
""" + empty_patch + """}
""")
    foam_dictionary(os.path.join(case, "0", "alpha.water"), "volScalarField", """
dimensions [0 0 0 0 0 0 0];
internalField uniform 0;
boundaryField
{
    walls { type zeroGradient; }
    atmosphere { type inletOutlet; inletValue uniform 0; value uniform 0; }
""" + empty_patch + """}
""")


def read_internal_field(path):
    with open(path) as f:
        text = f.read()
    match = re.search(r"internalField\s+nonuniform\s+List<(\w+)>\s*(\d+)\s*\((.*?)\)\s*;",
                      text, re.S)
    if not match:
        return None
    kind, values = match.group(1), match.group(3)
    if kind == "scalar":
        return [float(v) for v in values.split()]
    return [tuple(float(c) for c in v.split())
            for v in re.findall(r"\(([^()]*)\)", values)]


def run(case, ranks, environment):
    """Mesh, initial water and interFoam on the written case; interFoam's wall time."""
    def tool(command, log):
        with open(os.path.join(case, log), "w") as out:
            subprocess.run(["bash", "-c", "source %s > /dev/null 2>&1; %s"
                            % (FOAM_ENVIRONMENT, command)], cwd=case, env=environment,
                           stdout=out, stderr=subprocess.STDOUT, check=True)

    tool("blockMesh", "log.blockMesh")
    tool("setFields", "log.setFields")
    if ranks > 1:
        tool("decomposePar", "log.decomposePar")
    start = time.perf_counter()
    tool("mpirun -np %d interFoam -parallel" % ranks if ranks > 1 else "interFoam",
         "log.interFoam")
    wall = time.perf_counter() - start
    if ranks > 1:
        tool("reconstructPar", "log.reconstructPar")
    tool("postProcess -func writeCellCentres -time 0", "log.centres")
    return wall


def steps(case):
    with open(os.path.join(case, "log.interFoam")) as f:
        return len(re.findall(r"^Time = ", f.read(), re.M))


def surge_front(case, cell_length):
    """(t, front) at the written times; cell_length: h_x of the uniform mesh."""
    centres = read_internal_field(os.path.join(case, "0", "C"))
    front = []
    for folder in sorted(glob.glob(os.path.join(case, "[0-9]*")), key=lambda p:
                         float(os.path.basename(p))):
        alpha = read_internal_field(os.path.join(folder, "alpha.water"))
        if alpha is None:
            continue
        # The surface between a cell with alpha >= 1/2 and its neighbour, interpolated.
        wet = [c[0] + (a - 0.5) * cell_length for c, a in zip(centres, alpha) if a >= 0.5]
        front.append((float(os.path.basename(folder)), max(wet)))
    return front
