//! A run's series of VTK files plus its `.pvd` collection.

use std::path::{Path, PathBuf};

use sluice_mesh::Grid;

use super::{
    FieldData, OutputError, ParticleData, PvdCollection, WriteHook, write_fields_vti_hooked,
    write_particles_vtp_hooked,
};

/// Numbered VTK files `stem_000000.vti` (or `.vtp`) in a directory, listed with their
/// times in `stem.pvd`, which is rewritten atomically after each file. Use one series
/// for fields and another for particles.
#[derive(Debug)]
pub struct VtkSeries {
    dir: PathBuf,
    stem: String,
    compress: bool,
    pvd: PvdCollection,
    extension: Option<&'static str>,
    hook: WriteHook,
}

impl VtkSeries {
    /// A series in `dir` (created if needed) named `stem`, zlib-compressed when
    /// `compress`. An existing `stem.pvd` is re-opened, keeping entries up to
    /// `restart_time` (s; pass `f64::NEG_INFINITY` to start afresh).
    pub fn new(
        dir: impl AsRef<Path>,
        stem: &str,
        compress: bool,
        restart_time: f64,
    ) -> Result<VtkSeries, OutputError> {
        let dir = dir.as_ref().to_path_buf();
        std::fs::create_dir_all(&dir).map_err(OutputError::io(&dir))?;
        let pvd = PvdCollection::reopen(dir.join(format!("{stem}.pvd")), restart_time)?;
        let extension = pvd.entries().first().and_then(|e| {
            if e.1.ends_with(".vti") {
                Some("vti")
            } else if e.1.ends_with(".vtp") {
                Some("vtp")
            } else {
                None
            }
        });
        Ok(VtkSeries {
            dir,
            stem: stem.to_string(),
            compress,
            pvd,
            extension,
            hook: WriteHook::none(),
        })
    }

    /// Every later write of the series (its VTK files and its `.pvd`) is admitted
    /// first by `hook`.
    pub fn set_hook(&mut self, hook: WriteHook) {
        self.pvd.set_hook(hook.clone());
        self.hook = hook;
    }

    /// The collection.
    pub fn pvd(&self) -> &PvdCollection {
        &self.pvd
    }

    fn next_path(&mut self, ext: &'static str) -> Result<(PathBuf, String), OutputError> {
        if let Some(e) = self.extension {
            if e != ext {
                return Err(OutputError::Csv {
                    path: self.pvd.path().to_path_buf(),
                    message: format!(
                        "this series holds .{e} files; expected one kind per series, not .{ext}"
                    ),
                });
            }
        }
        self.extension = Some(ext);
        let name = format!("{}_{:06}.{ext}", self.stem, self.pvd.entries().len());
        Ok((self.dir.join(&name), name))
    }

    /// Writes the next field file at `time` (s) and adds it to the collection.
    pub fn write_fields(
        &mut self,
        time: f64,
        grid: &Grid,
        fields: &[(&str, FieldData<'_>)],
    ) -> Result<PathBuf, OutputError> {
        let (path, name) = self.next_path("vti")?;
        write_fields_vti_hooked(&path, grid, fields, self.compress, &self.hook)?;
        self.pvd.add(time, name)?;
        Ok(path)
    }

    /// Writes the next particle file at `time` (s) and adds it to the collection.
    pub fn write_particles(
        &mut self,
        time: f64,
        data: &ParticleData<'_>,
    ) -> Result<PathBuf, OutputError> {
        let (path, name) = self.next_path("vtp")?;
        write_particles_vtp_hooked(&path, data, self.compress, &self.hook)?;
        self.pvd.add(time, name)?;
        Ok(path)
    }
}
