//! The particles of a run: the DEM world of `sluice-dem` built from the scene
//! ([`crate::build::dem_world`]) and restored from a checkpoint, its ParaView series of
//! particles, its diagnostics, and the check that every particle stays inside the
//! domain. The time loop that steps it is [`crate::Simulation`]'s.

use crate::RunError;
use crate::checkpoint::Restore;
use crate::checkpoint::particles::{restore_world, set_world};
use crate::dem_messages::{SetStarts, describe, wall_sides};
use sluice_dem::World;
use sluice_io::Scene;
use sluice_io::checkpoint::Checkpoint;
use sluice_io::output::{ParticleData, VtkSeries, WriteHook};
use std::path::Path;

/// Columns of the particle diagnostics, with units: the whole row of a DEM-only run
/// after `t` and `steps`, and the particle columns of a coupled one.
pub const PARTICLE_DIAGNOSTICS: [(&str, &str); 5] = [
    ("kinetic_energy", "J"),
    ("gravitational_energy", "J"),
    ("elastic_energy", "J"),
    ("contacts", "1"),
    ("max_speed", "m/s"),
];

/// The particles of a run (module docs).
pub struct ParticlePart {
    world: World,
    /// The first particle id of each set and the walls' sides, for messages.
    sets: SetStarts,
    walls: Vec<sluice_mesh::Side>,
    particles_out: Option<VtkSeries>,
    lo: [f64; 3],
    hi: [f64; 3],
}

impl ParticlePart {
    /// The particles of `scene`, restored from the checkpoint `restore` if given, output
    /// in `output_dir` (an earlier run's series there is replaced, or for a restart
    /// kept up to the checkpoint).
    pub(crate) fn build(
        scene: &Scene,
        origin: &str,
        output_dir: &Path,
        restore: Option<Restore<'_>>,
    ) -> Result<ParticlePart, RunError> {
        let (mut world, sets) = crate::build::dem_world_and_sets(scene, origin)?;
        if let Some(r) = restore {
            restore_world(r.checkpoint, &mut world).map_err(|e| r.failed(e))?;
        }
        let particles_out = if scene.output.particles {
            Some(VtkSeries::new(
                output_dir,
                "particles",
                scene.output.compress,
                restore.map_or(f64::NEG_INFINITY, |r| r.keep_until),
            )?)
        } else {
            None
        };
        let grid = scene.grid()?;
        Ok(ParticlePart {
            world,
            sets,
            walls: wall_sides(scene),
            particles_out,
            lo: grid.origin(),
            hi: grid.max_corner(),
        })
    }

    /// Every later write of the particle series is admitted first by `hook`.
    pub(crate) fn set_hook(&mut self, hook: &WriteHook) {
        if let Some(series) = &mut self.particles_out {
            series.set_hook(hook.clone());
        }
    }

    /// The DEM world.
    pub fn world(&self) -> &World {
        &self.world
    }

    /// Adds the particles' records (the world's state) to the checkpoint `c`.
    pub(crate) fn checkpoint_into(&self, c: &mut Checkpoint) {
        set_world(c, &self.world.save_state());
    }

    /// The DEM world, to step it.
    pub(crate) fn world_mut(&mut self) -> &mut World {
        &mut self.world
    }

    /// Steps the world once; a failure is reported with the DEM's message in the
    /// scene's terms ([`crate::dem_messages`]).
    pub(crate) fn step(
        &mut self,
        last_output: f64,
        last_checkpoint: Option<f64>,
    ) -> Result<(), RunError> {
        let stepped = self.world.step();
        stepped.map_err(|e| self.stopped(last_output, last_checkpoint, e))
    }

    /// The run's stop on the DEM error `e`.
    pub(crate) fn stopped(
        &self,
        last_output: f64,
        last_checkpoint: Option<f64>,
        e: sluice_dem::DemError,
    ) -> RunError {
        let detail = describe(&e, &self.walls, &self.sets);
        RunError::dem_stopped(&self.world, detail, last_output, last_checkpoint, e)
    }

    /// Errors with the first particle outside the domain: it left through an open side.
    pub(crate) fn check_inside(
        &self,
        last_output: f64,
        last_checkpoint: Option<f64>,
    ) -> Result<(), RunError> {
        let p = self.world.particles();
        for (n, x) in p.positions().iter().enumerate() {
            if (0..3).any(|a| x[a] < self.lo[a] || x[a] > self.hi[a]) {
                return Err(RunError::Escaped {
                    id: p.ids()[n],
                    time: self.world.time(),
                    step: self.world.steps(),
                    x: x.x,
                    y: x.y,
                    z: x.z,
                    last_output,
                    last_checkpoint,
                });
            }
        }
        Ok(())
    }

    /// Writes the particles at time `t`; returns the [`PARTICLE_DIAGNOSTICS`] row and
    /// the largest speed (m/s).
    pub(crate) fn write_output(&mut self, t: f64) -> Result<(Vec<f64>, f64), RunError> {
        let w = &self.world;
        let p = w.particles();
        if let Some(series) = &mut self.particles_out {
            let arr =
                |v: &[sluice_dem::Vec3]| v.iter().map(|x| [x.x, x.y, x.z]).collect::<Vec<_>>();
            let forces: Vec<[f64; 3]> = p
                .contact_forces()
                .iter()
                .zip(p.external_forces())
                .map(|(c, e)| [c.x + e.x, c.y + e.y, c.z + e.z])
                .collect();
            series.write_particles(
                t,
                &ParticleData {
                    ids: p.ids(),
                    positions: &arr(p.positions()),
                    radii: p.radii(),
                    velocities: &arr(p.velocities()),
                    angular_velocities: &arr(p.angular_velocities()),
                    forces: &forces,
                },
            )?;
        }
        let max_speed = p.velocities().iter().map(|v| v.norm()).fold(0.0, f64::max);
        let row = vec![
            w.kinetic_energy(),
            w.gravitational_energy(),
            w.elastic_energy(),
            w.contact_count() as f64,
            max_speed,
        ];
        Ok((row, max_speed))
    }
}
