//! Checkpoints: a run's state as named records (unsigned integers, reals, arrays of
//! reals and arrays of unsigned integers) in one binary file, so that a run can restart
//! from it and continue bit for bit.
//!
//! The file is little-endian: the magic line `sluice checkpoint 2\n`, the record count
//! (u64), then each record as a kind byte (0 integer, 1 real, 2 real array, 3 integer
//! array), the name (u32 length and UTF-8 bytes) and the value (8 bytes, or a u64 count
//! and 8 bytes per entry), and last an FNV-1a 64-bit checksum of every byte before it.
//! Files of version 1 (`sluice checkpoint 1\n`, kinds 0–2 only) are read as well. It is written
//! to a temporary file and renamed ([`crate::output::write_atomic`]), so a run that
//! fails while writing, or fails later, leaves the last good checkpoint intact; a torn
//! or foreign file is refused on reading with the reason.
//!
//! ```
//! use sluice_io::checkpoint::Checkpoint;
//!
//! let mut c = Checkpoint::new();
//! c.set_integer("steps", 1200);
//! c.set_real("time", 0.25);
//! c.set_array("pressure", vec![1.0, 2.0, 3.0]);
//! let path = std::env::temp_dir().join(format!("sluice-ckpt-doc-{}", std::process::id()));
//! c.write(&path).unwrap();
//! let back = Checkpoint::read(&path).unwrap();
//! assert_eq!(back.integer("steps").unwrap(), 1200);
//! assert_eq!(back.array("pressure", 3).unwrap(), &[1.0, 2.0, 3.0]);
//! assert!(back.real("dt").unwrap_err().to_string().contains("no record 'dt'"));
//! # std::fs::remove_file(&path).unwrap();
//! ```

use std::collections::BTreeMap;
use std::io::Read;
use std::path::{Path, PathBuf};

use sluice_mesh::{Field, Location};

use crate::output::{OutputError, write_atomic};

const MAGIC: &[u8] = b"sluice checkpoint 2\n";

/// The magic line of version 1, which had no integer arrays; still read.
const MAGIC_V1: &[u8] = b"sluice checkpoint 1\n";

/// One value of a checkpoint.
#[derive(Clone, Debug, PartialEq)]
enum Record {
    Integer(u64),
    Real(f64),
    Array(Vec<f64>),
    Integers(Vec<u64>),
}

/// Why a checkpoint could not be read or used.
#[derive(Debug, thiserror::Error)]
pub enum CheckpointError {
    /// The file could not be read or written.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// The file is not a sluice checkpoint, is torn or fails its checksum.
    #[error("{}: {reason}", path.display())]
    Corrupt {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        reason: String,
    },
    /// A record is absent or of another kind or length than the run expects.
    #[error("checkpoint: {0}")]
    Record(String),
}

/// A run's state as named records; see the [module](self) for the file format.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Checkpoint {
    records: BTreeMap<String, Record>,
}

impl Checkpoint {
    /// An empty checkpoint.
    pub fn new() -> Checkpoint {
        Checkpoint::default()
    }

    /// Sets the integer record `name`.
    pub fn set_integer(&mut self, name: &str, value: u64) {
        self.records.insert(name.into(), Record::Integer(value));
    }

    /// Sets the real record `name`.
    pub fn set_real(&mut self, name: &str, value: f64) {
        self.records.insert(name.into(), Record::Real(value));
    }

    /// Sets the array record `name`.
    pub fn set_array(&mut self, name: &str, values: Vec<f64>) {
        self.records.insert(name.into(), Record::Array(values));
    }

    /// Sets the integer-array record `name`.
    pub fn set_integers(&mut self, name: &str, values: Vec<u64>) {
        self.records.insert(name.into(), Record::Integers(values));
    }

    /// Sets the array record `name` to the interior samples of `field` (in
    /// [`Field::for_each_interior`] order).
    pub fn set_field<L: Location>(&mut self, name: &str, field: &Field<L>) {
        let mut v = Vec::new();
        field.for_each_interior(|_, x| v.push(x));
        self.set_array(name, v);
    }

    fn get(&self, name: &str) -> Result<&Record, CheckpointError> {
        self.records
            .get(name)
            .ok_or_else(|| CheckpointError::Record(format!("no record '{name}'")))
    }

    /// The integer record `name`.
    pub fn integer(&self, name: &str) -> Result<u64, CheckpointError> {
        match self.get(name)? {
            Record::Integer(v) => Ok(*v),
            _ => Err(CheckpointError::Record(format!(
                "'{name}' is not an integer record"
            ))),
        }
    }

    /// The real record `name`.
    pub fn real(&self, name: &str) -> Result<f64, CheckpointError> {
        match self.get(name)? {
            Record::Real(v) => Ok(*v),
            _ => Err(CheckpointError::Record(format!(
                "'{name}' is not a real record"
            ))),
        }
    }

    /// The array record `name`, which must hold `len` entries.
    pub fn array(&self, name: &str, len: usize) -> Result<&[f64], CheckpointError> {
        match self.get(name)? {
            Record::Array(v) if v.len() == len => Ok(v),
            Record::Array(v) => Err(CheckpointError::Record(format!(
                "'{name}' has {} entries; expected {len} (was the checkpoint written for another grid?)",
                v.len()
            ))),
            _ => Err(CheckpointError::Record(format!(
                "'{name}' is not an array record"
            ))),
        }
    }

    /// The array record `name`, of any length.
    pub fn reals(&self, name: &str) -> Result<&[f64], CheckpointError> {
        match self.get(name)? {
            Record::Array(v) => Ok(v),
            _ => Err(CheckpointError::Record(format!(
                "'{name}' is not an array record"
            ))),
        }
    }

    /// The integer-array record `name`, of any length.
    pub fn integers(&self, name: &str) -> Result<&[u64], CheckpointError> {
        match self.get(name)? {
            Record::Integers(v) => Ok(v),
            _ => Err(CheckpointError::Record(format!(
                "'{name}' is not an integer-array record"
            ))),
        }
    }

    /// Whether the checkpoint holds a record `name`.
    pub fn has(&self, name: &str) -> bool {
        self.records.contains_key(name)
    }

    /// The array records whose names start with `prefix`, each with its name less the
    /// prefix, in name order.
    pub fn arrays_under<'a>(
        &'a self,
        prefix: &'a str,
    ) -> impl Iterator<Item = (&'a str, &'a [f64])> {
        self.under(prefix).filter_map(|(n, r)| match r {
            Record::Array(v) => Some((n, v.as_slice())),
            _ => None,
        })
    }

    /// The integer-array records whose names start with `prefix`, each with its name
    /// less the prefix, in name order.
    pub fn integer_arrays_under<'a>(
        &'a self,
        prefix: &'a str,
    ) -> impl Iterator<Item = (&'a str, &'a [u64])> {
        self.under(prefix).filter_map(|(n, r)| match r {
            Record::Integers(v) => Some((n, v.as_slice())),
            _ => None,
        })
    }

    fn under<'a>(&'a self, prefix: &'a str) -> impl Iterator<Item = (&'a str, &'a Record)> {
        self.records
            .range::<str, _>((
                std::ops::Bound::Included(prefix),
                std::ops::Bound::Unbounded,
            ))
            .map_while(move |(n, r)| n.strip_prefix(prefix).map(|rest| (rest, r)))
    }

    /// Sets the interior samples of `field` from the array record `name` (in
    /// [`Field::for_each_interior`] order); ghosts are left for the caller to fill.
    pub fn field_into<L: Location>(
        &self,
        name: &str,
        field: &mut Field<L>,
    ) -> Result<(), CheckpointError> {
        self.fill_field(name, field, false)
    }

    /// As [`Checkpoint::field_into`], refusing a record with an entry that is not
    /// finite (naming the record and the index, as [`Checkpoint::finite_array`]).
    pub fn finite_field_into<L: Location>(
        &self,
        name: &str,
        field: &mut Field<L>,
    ) -> Result<(), CheckpointError> {
        self.fill_field(name, field, true)
    }

    fn fill_field<L: Location>(
        &self,
        name: &str,
        field: &mut Field<L>,
        finite: bool,
    ) -> Result<(), CheckpointError> {
        let mut ijk = Vec::new();
        field.for_each_interior(|i, _| ijk.push(i));
        let values = if finite {
            self.finite_array(name, ijk.len())?
        } else {
            self.array(name, ijk.len())?
        };
        for (i, v) in ijk.iter().zip(values) {
            field.set(i[0], i[1], i[2], *v);
        }
        Ok(())
    }

    /// The bytes [`Checkpoint::write`] writes (records, then their FNV-1a checksum).
    pub fn encode(&self) -> Vec<u8> {
        let mut b = MAGIC.to_vec();
        b.extend((self.records.len() as u64).to_le_bytes());
        for (name, r) in &self.records {
            let kind: u8 = match r {
                Record::Integer(_) => 0,
                Record::Real(_) => 1,
                Record::Array(_) => 2,
                Record::Integers(_) => 3,
            };
            b.push(kind);
            b.extend((name.len() as u32).to_le_bytes());
            b.extend(name.as_bytes());
            match r {
                Record::Integer(v) => b.extend(v.to_le_bytes()),
                Record::Real(v) => b.extend(v.to_le_bytes()),
                Record::Array(v) => {
                    b.extend((v.len() as u64).to_le_bytes());
                    for x in v {
                        b.extend(x.to_le_bytes());
                    }
                }
                Record::Integers(v) => {
                    b.extend((v.len() as u64).to_le_bytes());
                    for x in v {
                        b.extend(x.to_le_bytes());
                    }
                }
            }
        }
        let sum = fnv1a(&b);
        b.extend(sum.to_le_bytes());
        b
    }

    /// Writes the checkpoint to `path`, atomically (a temporary file renamed over it),
    /// creating its directory if needed.
    pub fn write(&self, path: impl AsRef<Path>) -> Result<(), CheckpointError> {
        let path = path.as_ref();
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(|source| OutputError::Io {
                path: dir.to_path_buf(),
                source,
            })?;
        }
        let bytes = self.encode();
        write_atomic(path, |w| {
            w.write_all(&bytes).map_err(|source| OutputError::Io {
                path: path.to_path_buf(),
                source,
            })
        })?;
        Ok(())
    }

    /// Reads the checkpoint at `path`: a regular file (its length known before reading,
    /// so that a device such as `/dev/zero` is refused rather than read without end),
    /// read to its stated length.
    pub fn read(path: impl AsRef<Path>) -> Result<Checkpoint, CheckpointError> {
        let path = path.as_ref();
        let io = |source| OutputError::Io {
            path: path.to_path_buf(),
            source,
        };
        let corrupt = |reason: String| CheckpointError::Corrupt {
            path: path.to_path_buf(),
            reason,
        };
        let file = std::fs::File::open(path).map_err(io)?;
        let meta = file.metadata().map_err(io)?;
        if !meta.is_file() {
            return Err(corrupt(
                "not a regular file (a device, pipe or directory); expected a checkpoint file"
                    .into(),
            ));
        }
        let mut bytes = Vec::new();
        file.take(meta.len()).read_to_end(&mut bytes).map_err(io)?;
        decode(&bytes).map_err(corrupt)
    }

    /// The array record `name` of `len` entries, each finite: a state the run would
    /// step from. An entry that is not is refused with the record and its index.
    pub fn finite_array(&self, name: &str, len: usize) -> Result<&[f64], CheckpointError> {
        let v = self.array(name, len)?;
        match v.iter().position(|x| !x.is_finite()) {
            Some(k) => Err(CheckpointError::Record(format!(
                "'{name}'[{k}] is {}; expected a finite value",
                v[k]
            ))),
            None => Ok(v),
        }
    }

    /// The real record `name`, which must be finite.
    pub fn finite_real(&self, name: &str) -> Result<f64, CheckpointError> {
        let v = self.real(name)?;
        if v.is_finite() {
            Ok(v)
        } else {
            Err(CheckpointError::Record(format!(
                "'{name}' is {v}; expected a finite value"
            )))
        }
    }
}

/// The FNV-1a 64-bit hash (Fowler, Noll & Vo; offset basis 0xcbf29ce484222325, prime
/// 0x100000001b3) of `bytes`: the checksum that ends a checkpoint file.
pub fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

fn decode(bytes: &[u8]) -> Result<Checkpoint, String> {
    let v1 = bytes.starts_with(MAGIC_V1);
    if !(bytes.starts_with(MAGIC) || v1) {
        return Err(
            "not a sluice checkpoint (its first line is not 'sluice checkpoint 2' or 1)".into(),
        );
    }
    if bytes.len() < MAGIC.len() + 16 {
        return Err(format!("{} bytes: too short (torn file?)", bytes.len()));
    }
    let (body, sum) = bytes.split_at(bytes.len() - 8);
    let stored = u64::from_le_bytes(sum.try_into().map_err(|_| "short checksum")?);
    if fnv1a(body) != stored {
        return Err("checksum mismatch (torn or altered file)".into());
    }
    let mut at = MAGIC.len();
    let mut take = |n: usize| -> Result<&[u8], String> {
        let s = at
            .checked_add(n)
            .and_then(|end| body.get(at..end))
            .ok_or_else(|| format!("ends inside a record at byte {at}"))?;
        at += n;
        Ok(s)
    };
    let u64_of = |s: &[u8]| u64::from_le_bytes(s.try_into().expect("8 bytes"));
    let count = u64_of(take(8)?);
    let mut c = Checkpoint::new();
    for _ in 0..count {
        let kind = take(1)?[0];
        let len = u32::from_le_bytes(take(4)?.try_into().expect("4 bytes")) as usize;
        let name = std::str::from_utf8(take(len)?)
            .map_err(|_| "a record name is not UTF-8".to_string())?
            .to_string();
        let record = match kind {
            0 => Record::Integer(u64_of(take(8)?)),
            1 => Record::Real(f64::from_bits(u64_of(take(8)?))),
            2 | 3 if !(kind == 3 && v1) => {
                let n = u64_of(take(8)?) as usize;
                let raw = take(n.checked_mul(8).ok_or("array too long")?)?;
                let words = raw.chunks_exact(8).map(u64_of);
                if kind == 2 {
                    Record::Array(words.map(f64::from_bits).collect())
                } else {
                    Record::Integers(words.collect())
                }
            }
            k => return Err(format!("record '{name}' has unknown kind {k}")),
        };
        if c.records.insert(name.clone(), record).is_some() {
            return Err(format!("record '{name}' appears twice"));
        }
    }
    if at != body.len() {
        return Err(format!("{} bytes after the last record", body.len() - at));
    }
    Ok(c)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Checkpoint {
        let mut c = Checkpoint::new();
        c.set_integer("steps", u64::MAX - 3);
        c.set_real("time", -0.0);
        c.set_real("nan", f64::NAN);
        c.set_array("a", vec![1.5, f64::MIN_POSITIVE, -2.0e300]);
        c.set_array("empty", Vec::new());
        c.set_integers("world.id", vec![7, u64::MAX, 0]);
        c.set_array("world.x", vec![0.5]);
        c
    }

    /// `bytes` with the magic line of version 1 and the checksum made again.
    fn as_version_1(bytes: &[u8]) -> Vec<u8> {
        let mut b = MAGIC_V1.to_vec();
        b.extend(&bytes[MAGIC.len()..bytes.len() - 8]);
        let sum = fnv1a(&b);
        b.extend(sum.to_le_bytes());
        b
    }

    #[test]
    fn round_trip_is_bitwise() {
        let c = sample();
        let back = decode(&c.encode()).unwrap();
        assert_eq!(back.integer("steps").unwrap(), u64::MAX - 3);
        assert_eq!(back.real("time").unwrap().to_bits(), (-0.0f64).to_bits());
        assert!(back.real("nan").unwrap().is_nan());
        assert_eq!(
            back.array("a", 3).unwrap(),
            &[1.5, f64::MIN_POSITIVE, -2.0e300]
        );
        assert_eq!(back.array("empty", 0).unwrap(), &[] as &[f64]);
        assert_eq!(back.integers("world.id").unwrap(), &[7, u64::MAX, 0]);
        let reals: Vec<_> = back.arrays_under("world.").collect();
        assert_eq!(reals, [("x", &[0.5][..])]);
        let ints: Vec<_> = back.integer_arrays_under("world.").collect();
        assert_eq!(ints, [("id", &[7, u64::MAX, 0][..])]);
        assert!(back.has("time") && !back.has("world"));
    }

    #[test]
    fn version_1_files_are_read_without_integer_arrays() {
        let mut c = sample();
        c.records.retain(|_, r| !matches!(r, Record::Integers(_)));
        let back = decode(&as_version_1(&c.encode())).unwrap();
        // Compared as bytes: the NaN record is not equal to itself.
        assert_eq!(back.encode(), c.encode());
        // An integer array is not a record of version 1.
        let e = decode(&as_version_1(&sample().encode())).unwrap_err();
        assert!(e.contains("unknown kind 3"), "{e}");
    }

    #[test]
    fn torn_altered_and_foreign_files_are_refused() {
        let bytes = sample().encode();
        for cut in [0, 10, MAGIC.len() + 3, bytes.len() - 1] {
            assert!(decode(&bytes[..cut]).is_err(), "cut at {cut}");
        }
        let mut flipped = bytes.clone();
        flipped[MAGIC.len() + 20] ^= 1;
        assert!(decode(&flipped).unwrap_err().contains("checksum"));
        assert!(
            decode(b"(domain: ...)")
                .unwrap_err()
                .contains("not a sluice checkpoint")
        );
    }

    #[test]
    fn missing_or_mismatched_records_name_the_record() {
        let c = sample();
        assert!(
            c.integer("time")
                .unwrap_err()
                .to_string()
                .contains("'time' is not an integer")
        );
        let e = c.array("a", 4).unwrap_err().to_string();
        assert!(e.contains("'a' has 3 entries; expected 4"), "{e}");
        assert!(
            c.real("dt")
                .unwrap_err()
                .to_string()
                .contains("no record 'dt'")
        );
    }
}
