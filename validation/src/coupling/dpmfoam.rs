//! OpenFOAM's DPMFoam (v1912, the Debian package `openfoam`) on sluice's spout bed, for
//! `cargo xtask bench coupling/dpmfoam`: writes the case — the box and cells of sluice's
//! bench, air through a velocity inlet at z = 0 and a pressure outlet at the top, one
//! parcel of one bead at each of sluice's bead positions (`manualInjection`,
//! `parcelBasisType fixed`, `nParticle 1`), the `pairCollision` DEM with Hertz normal
//! springs and Tsuji dashpots (`pairSpringSliderDashpot`, `wallSpringSliderDashpot`:
//! F_n = k_n δ^{3/2} − α √(m* k_n) δ^{1/4} v_n, k_n = (4/3) E* √R*, the form of sluice's
//! contact law, Tsuji, Tanaka & Ishida 1992) with sluice's E, ν, μ and α(e), and the
//! Ergun / Wen & Yu drag (Gidaspow 1994) — runs `blockMesh` and `DPMFoam` serially, and
//! reads back, step by step, the parcels, the collision sub-cycles and the CPU time.
//!
//! DPMFoam sub-cycles its move–collide loop so that a Hertz collision of the smallest
//! bead at twice the fastest parcel's speed takes `collisionResolutionSteps` steps (12,
//! its tutorials'; `PairSpringSliderDashpot::nSubCycles`); sluice sub-cycles at its own
//! stable step. Each code is counted at its own DEM steps.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use sluice_dem::{Vec3, World};

use crate::foam::{self, block_mesh_dict, foam_file};

/// The spout bed as DPMFoam is to run it.
pub struct SpoutBed<'a> {
    /// The DEM world whose beads (positions, one diameter) and materials (bead 0, wall 1)
    /// are copied; its velocities are not (the parcels start at rest).
    pub world: &'a World,
    /// The box's upper corner (m); the lower one is the origin.
    pub extent: [f64; 3],
    /// Cells along x, y, z.
    pub cells: [usize; 3],
    /// Air density (kg/m³).
    pub density: f64,
    /// Air dynamic viscosity (Pa·s).
    pub viscosity: f64,
    /// Air speed through the inlet at z = 0 (m/s, upwards).
    pub inlet_speed: f64,
    /// Gravity (m/s²).
    pub gravity: [f64; 3],
    /// The fluid time step (s).
    pub dt: f64,
    /// Steps run before the timed ones (the first injects the parcels and builds the
    /// interaction lists).
    pub warm_steps: usize,
    /// Timed steps.
    pub steps: usize,
}

/// What a DPMFoam run gave over its timed steps.
pub struct DpmRun {
    /// Parcels (one bead each) in the last step.
    pub parcels: usize,
    /// Move–collide sub-cycles of each timed step.
    pub subcycles: Vec<usize>,
    /// Σ over the timed steps of parcels × sub-cycles.
    pub particle_steps: f64,
    /// CPU seconds of the timed steps (`ExecutionTime` at their end less that at the end
    /// of the warm-up steps).
    pub seconds: f64,
}

/// The `DPMFoam` binary, or `None` when it is not installed (or `DPMFOAM` names one).
pub fn find() -> Option<String> {
    foam::find("DPMFOAM", "DPMFoam")
}

/// Runs DPMFoam on `bed` in a scratch folder, removed afterwards.
pub fn run(exe: &str, bed: &SpoutBed) -> Result<DpmRun, String> {
    let dir = foam::scratch_dir("sluice-dpmfoam");
    let result = write_case(&dir, bed).and_then(|beads| run_case(exe, &dir, bed, beads));
    let _ = std::fs::remove_dir_all(&dir);
    result
}

/// One OpenFOAM vector `(x y z)`.
fn vector(v: [f64; 3]) -> String {
    format!("({:e} {:e} {:e})", v[0], v[1], v[2])
}

/// Writes the case; returns the number of beads.
fn write_case(dir: &Path, bed: &SpoutBed) -> Result<usize, String> {
    let w = bed.world;
    let radii = w.particles().radii();
    let r = radii.first().copied().ok_or("the world has no beads")?;
    if radii.iter().any(|&x| (x - r).abs() > 1e-12 * r) {
        return Err("DPMFoam's fixedValue size distribution needs beads of one diameter".into());
    }
    let bead = w
        .materials()
        .material(0)
        .ok_or("the world has no bead material 0")?;
    let wall = w
        .materials()
        .material(1)
        .ok_or("the world has no wall material 1")?;
    let (pair, wall_pair) = (w.materials().pair(0, 0), w.materials().pair(0, 1));
    // OpenFOAM reads no infinity: a rigid wall is one 1e20 times stiffer than the beads,
    // whose E* = 1/((1 − ν²)/E + (1 − ν_w²)/E_w) it then meets to 1e-20.
    let wall_e = if wall.youngs_modulus.is_finite() {
        wall.youngs_modulus
    } else {
        1e20 * bead.youngs_modulus
    };
    let mut files: Vec<(PathBuf, String)> = Vec::new();
    let mut add = |rel: &str, text: String| files.push((dir.join(rel), text));
    // The inlet is a `wall` patch, which the wall collision model sees: the beads rest on
    // it as on sluice's DEM floor, while the air comes through it. The outlet is a plain
    // patch (a bead reaching it leaves; none comes near in the steps run).
    add(
        "system/blockMeshDict",
        block_mesh_dict(
            bed.extent,
            bed.cells,
            " inlet { type wall; faces ((0 3 2 1)); }\n \
             outlet { type patch; faces ((4 5 6 7)); }\n \
             walls { type wall; faces ((0 4 7 3) (1 2 6 5) (0 1 5 4) (3 7 6 2)); }\n",
        ),
    );
    let end = (bed.warm_steps + bed.steps) as f64 * bed.dt;
    add(
        "system/controlDict",
        foam_file(
            "dictionary",
            "controlDict",
            &format!(
                "application DPMFoam;\nstartFrom startTime;\nstartTime 0;\nstopAt endTime;\n\
                 endTime {end:e};\ndeltaT {:e};\nwriteControl timeStep;\n\
                 writeInterval {};\npurgeWrite 0;\nwriteFormat ascii;\nwritePrecision 8;\n\
                 writeCompression off;\ntimeFormat general;\ntimePrecision 8;\n\
                 runTimeModifiable no;\nadjustTimeStep no;\n",
                bed.dt,
                // Past the end: nothing is written, as sluice's bench writes nothing.
                bed.warm_steps + bed.steps + 1
            ),
        ),
    );
    // The numerics of DPMFoam's Goldschmidt tutorial.
    add(
        "system/fvSchemes",
        foam_file(
            "dictionary",
            "fvSchemes",
            "ddtSchemes { default Euler; }\ngradSchemes { default Gauss linear; }\n\
             divSchemes\n{\n default none;\n div(alphaPhi.air,U.air) Gauss linearUpwindV unlimited;\n \
             div(((alpha.air*nuEff.air)*dev2(T(grad(U.air))))) Gauss linear;\n}\n\
             laplacianSchemes { default Gauss linear corrected; }\n\
             interpolationSchemes { default linear; }\nsnGradSchemes { default corrected; }\n",
        ),
    );
    add(
        "system/fvSolution",
        foam_file(
            "dictionary",
            "fvSolution",
            "solvers\n{\n p { solver GAMG; tolerance 1e-6; relTol 0.01; smoother GaussSeidel; }\n \
             pFinal { solver GAMG; tolerance 1e-6; relTol 0; smoother GaussSeidel; }\n \
             \"U.air.*\" { solver smoothSolver; smoother symGaussSeidel; tolerance 1e-5; relTol 0; }\n}\n\
             PIMPLE\n{\n nOuterCorrectors 1;\n nCorrectors 2;\n momentumPredictor yes;\n \
             nNonOrthogonalCorrectors 0;\n pRefCell 0;\n pRefValue 0;\n}\n\
             relaxationFactors {}\n",
        ),
    );
    add(
        "constant/g",
        foam_file(
            "uniformDimensionedVectorField",
            "g",
            &format!(
                "dimensions [0 1 -2 0 0 0 0];\nvalue {};\n",
                vector(bed.gravity)
            ),
        ),
    );
    add(
        "constant/transportProperties",
        foam_file(
            "dictionary",
            "transportProperties",
            &format!(
                "continuousPhase air;\nrho.air {:e};\ntransportModel Newtonian;\nnu {:e};\n",
                bed.density,
                bed.viscosity / bed.density
            ),
        ),
    );
    add(
        "constant/turbulenceProperties.air",
        foam_file(
            "dictionary",
            "turbulenceProperties.air",
            "simulationType laminar;\n",
        ),
    );
    // One dashpot α(e) and friction μ per pair kind, as sluice's table derived them.
    let springs = |alpha: f64, mu: f64| {
        format!(
            "useEquivalentSize no; alpha {alpha:e}; b 1.5; mu {mu:e}; \
             cohesionEnergyDensity 0; collisionResolutionSteps 12;"
        )
    };
    add(
        "constant/kinematicCloudProperties",
        foam_file(
            "dictionary",
            "kinematicCloudProperties",
            &format!(
                "solution\n{{\n active true;\n coupled true;\n transient yes;\n \
                 cellValueSourceCorrection off;\n \
                 interpolationSchemes {{ rho.air cell; U.air cellPoint; mu.air cell; DUcDt cell; }}\n \
                 integrationSchemes {{ U Euler; }}\n \
                 sourceTerms {{ schemes {{ U semiImplicit 1; }} }}\n}}\n\
                 constantProperties\n{{\n parcelTypeId 1;\n rhoMin 1e-15;\n minParcelMass 1e-15;\n \
                 rho0 {rho:e};\n youngsModulus {e:e};\n poissonsRatio {nu};\n \
                 constantVolume false;\n alphaMax 0.99;\n}}\n\
                 subModels\n{{\n \
                 particleForces\n {{\n  ErgunWenYuDrag {{ alphac alpha.air; }}\n  gravity;\n  \
                 pressureGradient {{ U U.air; }}\n }}\n \
                 injectionModels\n {{\n  bed\n  {{\n   type manualInjection;\n   massTotal 0;\n   \
                 parcelBasisType fixed;\n   nParticle 1;\n   SOI 0;\n   \
                 positionsFile \"kinematicCloudPositions\";\n   U0 (0 0 0);\n   \
                 sizeDistribution {{ type fixedValue; fixedValueDistribution {{ value {d:e}; }} }}\n  \
                 }}\n }}\n \
                 dispersionModel none;\n patchInteractionModel standardWallInteraction;\n \
                 standardWallInteractionCoeffs {{ type rebound; e {e_wall}; mu {mu_wall:e}; }}\n \
                 surfaceFilmModel none;\n stochasticCollisionModel none;\n \
                 collisionModel pairCollision;\n \
                 pairCollisionCoeffs\n {{\n  maxInteractionDistance {d:e};\n  \
                 writeReferredParticleCloud no;\n  pairModel pairSpringSliderDashpot;\n  \
                 pairSpringSliderDashpotCoeffs {{ {pair} }}\n  \
                 wallModel wallSpringSliderDashpot;\n  \
                 wallSpringSliderDashpotCoeffs {{ {wall} youngsModulus {wall_e:e}; poissonsRatio {nu_wall}; }}\n  \
                 U U.air;\n }}\n}}\ncloudFunctions {{}}\n",
                rho = bead.density,
                e = bead.youngs_modulus,
                nu = bead.poisson_ratio,
                d = 2.0 * r,
                e_wall = wall_pair.restitution,
                mu_wall = wall_pair.sliding_friction,
                pair = springs(pair.damping, pair.sliding_friction),
                wall = springs(wall_pair.damping, wall_pair.sliding_friction),
                nu_wall = wall.poisson_ratio,
            ),
        ),
    );
    let positions: &[Vec3] = w.particles().positions();
    let mut list = format!("{}\n(\n", positions.len());
    for p in positions {
        let _ = writeln!(list, "({:.9e} {:.9e} {:.9e})", p.x, p.y, p.z);
    }
    list.push_str(")\n");
    add(
        "constant/kinematicCloudPositions",
        foam_file("vectorField", "kinematicCloudPositions", &list),
    );
    add(
        "0/U.air",
        foam_file(
            "volVectorField",
            "U.air",
            &format!(
                "dimensions [0 1 -1 0 0 0 0];\ninternalField uniform (0 0 0);\nboundaryField\n{{\n \
                 inlet {{ type fixedValue; value uniform (0 0 {}); }}\n \
                 outlet {{ type pressureInletOutletVelocity; phi phi.air; \
                 inletValue uniform (0 0 0); value uniform (0 0 0); }}\n \
                 walls {{ type noSlip; }}\n}}\n",
                bed.inlet_speed
            ),
        ),
    );
    add(
        "0/p",
        foam_file(
            "volScalarField",
            "p",
            "dimensions [0 2 -2 0 0 0 0];\ninternalField uniform 0;\nboundaryField\n{\n \
             inlet { type fixedFluxPressure; value uniform 0; }\n \
             outlet { type fixedValue; value uniform 0; }\n \
             walls { type fixedFluxPressure; value uniform 0; }\n}\n",
        ),
    );
    foam::write_files(files)?;
    Ok(positions.len())
}

/// The parcels and move–collide sub-cycles of one step's log block (one sub-cycle when
/// DPMFoam prints none: it prints the count only above 1).
fn step_counts(block: &str) -> Result<(usize, usize), String> {
    let parcels = block
        .lines()
        .find_map(|l| l.trim().strip_prefix("Current number of parcels"))
        .and_then(|l| l.trim_start_matches([' ', '=']).trim().parse().ok())
        .ok_or("no 'Current number of parcels' in a step of the DPMFoam log")?;
    let sub = block
        .lines()
        .find_map(|l| l.trim().strip_suffix("move-collide subCycles"))
        .map_or(Ok(1), |n| n.trim().parse::<usize>())
        .map_err(|e| format!("DPMFoam's sub-cycle count: {e}"))?;
    Ok((parcels, sub))
}

fn run_case(exe: &str, dir: &Path, bed: &SpoutBed, beads: usize) -> Result<DpmRun, String> {
    foam::block_mesh(exe, dir)?;
    let log = foam::tool(exe, dir)?;
    let blocks = foam::step_blocks(&log);
    if blocks.len() != bed.warm_steps + bed.steps || bed.warm_steps == 0 {
        return Err(format!(
            "{exe}: {} steps in its log, {} + {} asked for",
            blocks.len(),
            bed.warm_steps,
            bed.steps
        ));
    }
    let at_end = |b: &str| {
        foam::execution_times(b)
            .last()
            .copied()
            .ok_or_else(|| format!("{exe}: a step without ExecutionTime in its log"))
    };
    let start = at_end(blocks[bed.warm_steps - 1])?;
    let (mut subcycles, mut particle_steps, mut parcels) = (Vec::new(), 0.0, 0);
    let mut stop = start;
    for b in &blocks[bed.warm_steps..] {
        let (n, sub) = step_counts(b)?;
        if n != beads {
            return Err(format!("{exe} holds {n} of the {beads} beads"));
        }
        subcycles.push(sub);
        particle_steps += (n * sub) as f64;
        parcels = n;
        stop = at_end(b)?;
    }
    Ok(DpmRun {
        parcels,
        subcycles,
        particle_steps,
        seconds: stop - start,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_step_without_a_sub_cycle_line_is_one_sub_cycle() {
        let many = "Time = 0.0003\n    9 move-collide subCycles\nCloud: kinematicCloud\n    Current number of parcels       = 24500\n";
        assert_eq!(step_counts(many), Ok((24500, 9)));
        let one =
            "Time = 0.0001\nCloud: kinematicCloud\n    Current number of parcels       = 12\n";
        assert_eq!(step_counts(one), Ok((12, 1)));
        assert!(step_counts("Time = 0.0001\n").is_err());
    }
}
