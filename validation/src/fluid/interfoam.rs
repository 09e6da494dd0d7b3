//! OpenFOAM's interFoam on the Martin & Moyce (1952) dam break, for `cargo xtask bench
//! fluid`: writes the case (the settings of interFoam's `laminar/damBreak` tutorial of
//! OpenFOAM v1912 — MULES with `cAlpha` 1, PIMPLE with 3 pressure correctors, PCG/DIC,
//! `maxCo` = `maxAlphaCo` = 1, or another Courant number — on sluice's tank 8a × 2.5a
//! without the tutorial's obstacle, water 998.2 kg/m³, air 1.2 kg/m³, σ 0.0728 N/m as in
//! sluice's case, where the tutorial has 0.07), runs `blockMesh` and
//! `interFoam` serially, and reads back the step count, the CPU time and the surge front
//! on the floor row of every written time.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use crate::fluid::{DAM_A, WATER_AIR_SIGMA, floor_front};
use crate::foam::{self, block_mesh_dict, foam_file};

/// What an interFoam run gave.
pub struct FoamRun {
    /// Cells of the mesh.
    pub cells: usize,
    /// Time steps taken.
    pub steps: usize,
    /// CPU seconds of the time loop (`ExecutionTime` of the last step less that of the
    /// first, which holds the start-up).
    pub seconds: f64,
    /// Front Z = x/a against T = t√(2g/a), at every written time.
    pub front: Vec<(f64, f64)>,
}

/// The `interFoam` binary, or `None` when it is not installed (or `INTERFOAM` names one).
pub fn find() -> Option<String> {
    foam::find("INTERFOAM", "interFoam")
}

/// Runs interFoam on the dam break with `cells_per_a` cells across the column, to
/// `t_end` seconds, at `maxCo` = `maxAlphaCo` = `max_co` (the tutorial's is 1), writing γ
/// every `write_interval` seconds.
pub fn run(
    exe: &str,
    cells_per_a: usize,
    t_end: f64,
    write_interval: f64,
    max_co: f64,
) -> Result<FoamRun, String> {
    let dir = foam::scratch_dir(&format!("sluice-interfoam-{cells_per_a}"));
    let result = write_case(&dir, cells_per_a, t_end, write_interval, max_co)
        .and_then(|cells| run_case(exe, &dir, cells_per_a, cells));
    let _ = std::fs::remove_dir_all(&dir);
    result
}

fn write_case(
    dir: &Path,
    c: usize,
    t_end: f64,
    write_interval: f64,
    max_co: f64,
) -> Result<usize, String> {
    let h = DAM_A / c as f64;
    let (nx, ny) = (8 * c, (2.5 * c as f64).round() as usize);
    let (lx, ly) = (nx as f64 * h, ny as f64 * h);
    let mut files: Vec<(PathBuf, String)> = Vec::new();
    let mut add = |rel: &str, text: String| files.push((dir.join(rel), text));
    add(
        "system/blockMeshDict",
        block_mesh_dict(
            [lx, ly, h],
            [nx, ny, 1],
            " leftWall { type wall; faces ((0 4 7 3)); }\n \
             rightWall { type wall; faces ((2 6 5 1)); }\n \
             lowerWall { type wall; faces ((1 5 4 0)); }\n \
             atmosphere { type patch; faces ((3 7 6 2)); }\n \
             frontAndBack { type empty; faces ((0 3 2 1) (4 5 6 7)); }\n",
        ),
    );
    add(
        "system/controlDict",
        foam_file(
            "dictionary",
            "controlDict",
            &format!(
                "application interFoam;\nstartFrom startTime;\nstartTime 0;\nstopAt endTime;\n\
                 endTime {t_end};\ndeltaT 1e-4;\nwriteControl adjustable;\n\
                 writeInterval {write_interval};\npurgeWrite 0;\nwriteFormat ascii;\n\
                 writePrecision 8;\nwriteCompression off;\ntimeFormat general;\n\
                 timePrecision 8;\nrunTimeModifiable no;\nadjustTimeStep yes;\nmaxCo {max_co};\n\
                 maxAlphaCo {max_co};\nmaxDeltaT 1;\n"
            ),
        ),
    );
    add(
        "system/fvSchemes",
        foam_file(
            "dictionary",
            "fvSchemes",
            "ddtSchemes { default Euler; }\ngradSchemes { default Gauss linear; }\n\
             divSchemes\n{\n div(rhoPhi,U) Gauss linearUpwind grad(U);\n \
             div(phi,alpha) Gauss vanLeer;\n div(phirb,alpha) Gauss linear;\n \
             div(((rho*nuEff)*dev2(T(grad(U))))) Gauss linear;\n}\n\
             laplacianSchemes { default Gauss linear corrected; }\n\
             interpolationSchemes { default linear; }\nsnGradSchemes { default corrected; }\n",
        ),
    );
    add(
        "system/fvSolution",
        foam_file(
            "dictionary",
            "fvSolution",
            "solvers\n{\n \"alpha.water.*\"\n {\n  nAlphaCorr 2;\n  nAlphaSubCycles 1;\n  \
             cAlpha 1;\n  MULESCorr yes;\n  nLimiterIter 5;\n  solver smoothSolver;\n  \
             smoother symGaussSeidel;\n  tolerance 1e-8;\n  relTol 0;\n }\n \
             \"pcorr.*\" { solver PCG; preconditioner DIC; tolerance 1e-5; relTol 0; }\n \
             p_rgh { solver PCG; preconditioner DIC; tolerance 1e-07; relTol 0.05; }\n \
             p_rghFinal { solver PCG; preconditioner DIC; tolerance 1e-07; relTol 0; }\n \
             U { solver smoothSolver; smoother symGaussSeidel; tolerance 1e-06; relTol 0; }\n}\n\
             PIMPLE\n{\n momentumPredictor no;\n nOuterCorrectors 1;\n nCorrectors 3;\n \
             nNonOrthogonalCorrectors 0;\n}\n\
             relaxationFactors { equations { \".*\" 1; } }\n",
        ),
    );
    add(
        "constant/g",
        foam_file(
            "uniformDimensionedVectorField",
            "g",
            "dimensions [0 1 -2 0 0 0 0];\nvalue (0 -9.81 0);\n",
        ),
    );
    add(
        "constant/transportProperties",
        foam_file(
            "dictionary",
            "transportProperties",
            &format!(
                "phases (water air);\n\
                 water {{ transportModel Newtonian; nu {}; rho 998.2; }}\n\
                 air {{ transportModel Newtonian; nu {}; rho 1.2; }}\nsigma {};\n",
                1.0e-3 / 998.2,
                1.85e-5 / 1.2,
                WATER_AIR_SIGMA
            ),
        ),
    );
    add(
        "constant/turbulenceProperties",
        foam_file(
            "dictionary",
            "turbulenceProperties",
            "simulationType laminar;\n",
        ),
    );
    let walls = |wall: &str| {
        format!(
            " leftWall {{ {wall} }}\n rightWall {{ {wall} }}\n lowerWall {{ {wall} }}\n \
             frontAndBack {{ type empty; }}\n"
        )
    };
    add(
        "0/U",
        foam_file(
            "volVectorField",
            "U",
            &format!(
                "dimensions [0 1 -1 0 0 0 0];\ninternalField uniform (0 0 0);\nboundaryField\n{{\n{}\
                 atmosphere {{ type pressureInletOutletVelocity; value uniform (0 0 0); }}\n}}\n",
                walls("type noSlip;")
            ),
        ),
    );
    add(
        "0/p_rgh",
        foam_file(
            "volScalarField",
            "p_rgh",
            &format!(
                "dimensions [1 -1 -2 0 0 0 0];\ninternalField uniform 0;\nboundaryField\n{{\n{}\
                 atmosphere {{ type totalPressure; p0 uniform 0; }}\n}}\n",
                walls("type fixedFluxPressure; value uniform 0;")
            ),
        ),
    );
    // γ = 1 in the column x < a, y < 2a; cells in blockMesh order (x fastest).
    let mut alpha = format!("{}\n(\n", nx * ny);
    for j in 0..ny {
        for i in 0..nx {
            let water = i < c && j < 2 * c;
            alpha.push_str(if water { "1\n" } else { "0\n" });
        }
    }
    alpha.push_str(")\n");
    let mut body = String::new();
    let _ = write!(
        body,
        "dimensions [0 0 0 0 0 0 0];\ninternalField nonuniform List<scalar> {alpha};\n\
         boundaryField\n{{\n{}\
         atmosphere {{ type inletOutlet; inletValue uniform 0; value uniform 0; }}\n}}\n",
        walls("type zeroGradient;")
    );
    add(
        "0/alpha.water",
        foam_file("volScalarField", "alpha.water", &body),
    );
    foam::write_files(files)?;
    Ok(nx * ny)
}

fn run_case(exe: &str, dir: &Path, c: usize, cells: usize) -> Result<FoamRun, String> {
    foam::block_mesh(exe, dir)?;
    let log = foam::tool(exe, dir)?;
    let steps = foam::step_blocks(&log).len();
    let exec = foam::execution_times(&log);
    let (Some(first), Some(last)) = (exec.first(), exec.last()) else {
        return Err(format!("{exe}: no ExecutionTime in its log"));
    };
    if steps < 2 {
        return Err(format!("{exe}: only {steps} steps in its log"));
    }
    let h = DAM_A / c as f64;
    let nx = 8 * c;
    let t_scale = (2.0 * 9.81 / DAM_A).sqrt();
    let mut front = vec![(0.0, 1.0)];
    let mut times: Vec<(f64, PathBuf)> = std::fs::read_dir(dir)
        .map_err(|e| format!("{}: {e}", dir.display()))?
        .filter_map(|e| e.ok())
        .filter_map(|e| {
            let t: f64 = e.file_name().to_str()?.parse().ok()?;
            (t > 0.0).then(|| (t, e.path()))
        })
        .collect();
    times.sort_by(|a, b| a.0.total_cmp(&b.0));
    for (t, path) in times {
        let alpha = read_internal_field(&path.join("alpha.water"), cells)?;
        front.push((t * t_scale, floor_front(nx, h, |i| alpha[i]) / DAM_A));
    }
    Ok(FoamRun {
        cells,
        steps,
        seconds: last - first,
        front,
    })
}

/// The cell values of an ASCII OpenFOAM scalar field file (`uniform v` or
/// `nonuniform List<scalar> n ( … )`).
fn read_internal_field(path: &Path, cells: usize) -> Result<Vec<f64>, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let bad = |what: &str| format!("{}: {what}", path.display());
    let rest = text
        .split_once("internalField")
        .ok_or_else(|| bad("no internalField"))?
        .1
        .trim_start();
    if let Some(u) = rest.strip_prefix("uniform") {
        let v: f64 = u
            .trim_start()
            .split(';')
            .next()
            .and_then(|s| s.trim().parse().ok())
            .ok_or_else(|| bad("bad uniform value"))?;
        return Ok(vec![v; cells]);
    }
    let list = rest
        .split_once('(')
        .ok_or_else(|| bad("no value list"))?
        .1
        .split_once(')')
        .ok_or_else(|| bad("unterminated value list"))?
        .0;
    let values: Vec<f64> = list
        .split_whitespace()
        .map(|s| s.parse().map_err(|e| bad(&format!("value {s}: {e}"))))
        .collect::<Result<_, _>>()?;
    if values.len() != cells {
        return Err(bad(&format!("{} values for {cells} cells", values.len())));
    }
    Ok(values)
}
