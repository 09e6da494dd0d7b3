//! What a checkpoint holds, for `sluice info`: the kind of run, its time and steps, the
//! models (grid and interface scheme, particle count, coupling), the scene that wrote
//! it and the program version.

use std::fmt;
use std::path::{Path, PathBuf};

use sluice_io::checkpoint::{Checkpoint, CheckpointError};

use super::scene::{SceneRecord, read_scene};
use super::{FORMAT, KINDS, RunKind, SCHEMES};

/// A summary of a checkpoint file.
#[derive(Clone, Debug, PartialEq)]
pub struct CheckpointInfo {
    /// The file.
    pub path: PathBuf,
    /// The records' format.
    pub format: u64,
    /// What the run is made of, in words.
    pub kind: &'static str,
    /// The run's time (s): the fluid's, or a DEM-only run's clock.
    pub time: f64,
    /// The output time the checkpoint follows (s).
    pub output_time: f64,
    /// Fluid steps (`None` without a fluid).
    pub fluid_steps: Option<u64>,
    /// Fluid cells along x, y, z (`None` without a fluid).
    pub cells: Option<[u64; 3]>,
    /// Interface scheme (`"algebraic"`, `"geometric"` or one fluid).
    pub scheme: Option<&'static str>,
    /// DEM steps and particle count (`None` without particles).
    pub particles: Option<(u64, usize)>,
    /// The step of the DEM clock (s): the DEM step of a DEM-only run, the fluid step it
    /// sub-cycles within in a coupled one.
    pub dem_dt: Option<f64>,
    /// The scene and program that wrote it (`None` if not recorded).
    pub scene: Option<SceneRecord>,
}

impl CheckpointInfo {
    /// Reads the summary of the checkpoint at `path`; errors name the file and the
    /// record that is missing or torn.
    pub fn read(path: &Path) -> Result<CheckpointInfo, CheckpointError> {
        let c = Checkpoint::read(path)?;
        let format = c.integer("format")?;
        let kind = if format == 1 {
            RunKind::Fluid
        } else {
            let code = c.integer("run.kind")? as usize;
            KINDS
                .get(code)
                .map(|k| k.0)
                .ok_or_else(|| CheckpointError::Record(format!("run.kind {code} is unknown")))?
        };
        let fluid = kind.has_fluid();
        let time = if fluid {
            c.real("time")?
        } else {
            super::particles::saved_time(&c)?
        };
        let output_time = if format >= FORMAT {
            c.real("run.output_time")?
        } else {
            time
        };
        let (fluid_steps, cells, scheme) = if fluid {
            let n = |a: &str| c.integer(&format!("cells.{a}"));
            let code = c.integer("interface")? as usize;
            (
                Some(c.integer("steps")?),
                Some([n("x")?, n("y")?, n("z")?]),
                Some(SCHEMES.get(code).copied().unwrap_or("unknown")),
            )
        } else {
            (None, None, None)
        };
        let (particles, dem_dt) = if kind == RunKind::Fluid {
            (None, None)
        } else {
            let steps = c.integers("particles.counters")?.first().copied();
            let count = c.integers("particles.id")?.len();
            (
                Some((steps.unwrap_or(0), count)),
                Some(c.array("particles.clock", 2)?[1]),
            )
        };
        Ok(CheckpointInfo {
            path: path.to_path_buf(),
            format,
            kind: kind.name(),
            time,
            output_time,
            fluid_steps,
            cells,
            scheme,
            particles,
            dem_dt,
            scene: read_scene(&c)?,
        })
    }

    /// The scene's `description`, if the checkpoint records the scene.
    pub fn description(&self) -> Option<String> {
        let s = self.scene.as_ref()?;
        let v: serde_json::Value = serde_json::from_str(&s.json).ok()?;
        v.get("description")?.as_str().map(str::to_string)
    }

    /// The scene's `end_time` (s), if the checkpoint records the scene.
    pub fn end_time(&self) -> Option<f64> {
        let s = self.scene.as_ref()?;
        let v: serde_json::Value = serde_json::from_str(&s.json).ok()?;
        v.get("end_time")?.as_f64()
    }
}

impl fmt::Display for CheckpointInfo {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "{}: a sluice checkpoint (format {})",
            self.path.display(),
            self.format
        )?;
        writeln!(f, "  run        {}", self.kind)?;
        writeln!(
            f,
            "  time       {} s (after the output at {} s)",
            self.time, self.output_time
        )?;
        if let (Some(steps), Some(cells), Some(scheme)) =
            (self.fluid_steps, self.cells, self.scheme)
        {
            writeln!(
                f,
                "  fluid      {steps} steps on {} × {} × {} cells, interface: {scheme}",
                cells[0], cells[1], cells[2]
            )?;
        }
        if let (Some((steps, n)), Some(dt)) = (self.particles, self.dem_dt) {
            writeln!(
                f,
                "  particles  {n}, {steps} DEM steps, clock step {dt:.3e} s"
            )?;
        }
        match &self.scene {
            Some(s) => {
                let desc = self.description().unwrap_or_default();
                let end = self.end_time().map_or("?".into(), |t| t.to_string());
                writeln!(
                    f,
                    "  scene      \"{desc}\", end_time {end} s, hash {:016x}",
                    s.hash
                )?;
                write!(f, "  written by sluice {}", s.version)
            }
            None => write!(f, "  scene      not recorded (an older checkpoint)"),
        }
    }
}
