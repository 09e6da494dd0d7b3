//! What the fuzzer feeds: the scene parser and checker (seeded from `examples/*.ron`
//! and `examples/bad/*.ron`), the packed-bed reader (plain and gzip CSV, seeded from
//! the heads of `examples/beds`) and the checkpoint reader (seeded from a checkpoint
//! holding every kind of record). Each input must end in a value or an error, never a
//! panic or a hang.

use std::io::{Read, Write};
use std::path::{Path, PathBuf};

use sluice_io::checkpoint::{Checkpoint, fnv1a};
use sluice_io::scene::read_packed_bed;

use super::mutate::{Rng, mutate};

/// A reader under test.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Target {
    /// `parse_scene` (RON and every check) and, for one input in eight, `load_scene`
    /// from a file (bytes that are not UTF-8, a byte-order mark, packed beds).
    Scene,
    /// `read_packed_bed`, half the inputs gzip-compressed (some corrupted after).
    Packed,
    /// `Checkpoint::read`, half the inputs with their checksum made again so that the
    /// mutation reaches the records, then every record read.
    Checkpoint,
}

impl Target {
    /// Every target, in the order they run.
    pub const ALL: [Target; 3] = [Target::Scene, Target::Packed, Target::Checkpoint];

    /// The name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Target::Scene => "scene",
            Target::Packed => "packed",
            Target::Checkpoint => "checkpoint",
        }
    }

    /// The seeds of the target, read from the workspace at `root`.
    pub fn seeds(self, root: &Path) -> Result<Vec<Vec<u8>>, String> {
        match self {
            Target::Scene => {
                let mut seeds = Vec::new();
                for dir in [root.join("examples"), root.join("examples/bad")] {
                    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
                        .map_err(|e| format!("{}: {e}", dir.display()))?
                        .filter_map(|e| e.ok().map(|e| e.path()))
                        .filter(|p| p.extension().is_some_and(|x| x == "ron"))
                        .collect();
                    files.sort();
                    for f in files {
                        seeds.push(std::fs::read(&f).map_err(|e| format!("{}: {e}", f.display()))?);
                    }
                }
                Ok(seeds)
            }
            Target::Packed => {
                let mut seeds = vec![b"id,x,y,z,d\n1,0.1,0.2,0.3,0.0025\n".to_vec()];
                for name in ["bed_E6e10.csv.gz", "dam_E6e10.csv.gz"] {
                    let path = root.join("examples/beds").join(name);
                    let file = std::fs::File::open(&path)
                        .map_err(|e| format!("{}: {e}", path.display()))?;
                    let mut head = Vec::new();
                    flate2::read::GzDecoder::new(file)
                        .take(4000)
                        .read_to_end(&mut head)
                        .map_err(|e| format!("{}: {e}", path.display()))?;
                    seeds.push(head);
                }
                Ok(seeds)
            }
            Target::Checkpoint => {
                let mut c = Checkpoint::new();
                c.set_integer("format", 2);
                c.set_integer("steps", 1200);
                c.set_real("time", 0.25);
                c.set_array("pressure", vec![1.0, -2.5, 3.0e5]);
                c.set_array("empty", Vec::new());
                c.set_integers("particles.id", vec![0, 1, 2]);
                let path = std::env::temp_dir()
                    .join(format!("sluice-fuzz-seed-{}.ckpt", std::process::id()));
                c.write(&path).map_err(|e| e.to_string())?;
                let bytes = std::fs::read(&path).map_err(|e| format!("{}: {e}", path.display()))?;
                let _ = std::fs::remove_file(&path);
                Ok(vec![bytes])
            }
        }
    }

    /// A mutated input from `seeds`, as the bytes that will be written to the file the
    /// reader opens.
    pub fn input(self, rng: &mut Rng, seeds: &[Vec<u8>]) -> Vec<u8> {
        let (a, b) = (rng.pick(seeds), rng.pick(seeds));
        let mut v = mutate(rng, a, b);
        match self {
            Target::Scene => v,
            Target::Packed => {
                if rng.below(2) == 0 {
                    let mut enc =
                        flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::fast());
                    let _ = enc.write_all(&v);
                    v = enc.finish().unwrap_or_default();
                    if rng.below(4) == 0 && !v.is_empty() {
                        let i = rng.below(v.len());
                        v[i] ^= 1 << rng.below(8);
                    }
                }
                v
            }
            Target::Checkpoint => {
                if rng.below(2) == 0 && v.len() >= 8 {
                    let body = v.len() - 8;
                    let sum = fnv1a(&v[..body]);
                    v[body..].copy_from_slice(&sum.to_le_bytes());
                }
                v
            }
        }
    }

    /// Feeds `input`, written to `file`, to the reader; `Ok` whether it was accepted or
    /// refused (both are answers), a description of what went wrong otherwise.
    pub fn run(self, input: &[u8], file: &Path, n: u64) -> Result<bool, String> {
        match self {
            Target::Scene => {
                let accepted = if n.is_multiple_of(8) {
                    std::fs::write(file, input).map_err(|e| e.to_string())?;
                    sluice_io::load_scene(file).is_ok()
                } else {
                    sluice_io::parse_scene(&String::from_utf8_lossy(input), "fuzz.ron").is_ok()
                };
                Ok(accepted)
            }
            Target::Packed => {
                std::fs::write(file, input).map_err(|e| e.to_string())?;
                Ok(read_packed_bed(file).is_ok())
            }
            Target::Checkpoint => {
                std::fs::write(file, input).map_err(|e| e.to_string())?;
                let Ok(c) = Checkpoint::read(file) else {
                    return Ok(false);
                };
                for (name, v) in c.arrays_under("") {
                    let _ = c.finite_array(name, v.len());
                    let _ = (c.integer(name), c.real(name), c.integers(name));
                }
                for (name, _) in c.integer_arrays_under("") {
                    let _ = (c.reals(name), c.array(name, 0));
                }
                Ok(true)
            }
        }
    }
}
