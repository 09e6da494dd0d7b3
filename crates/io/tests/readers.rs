//! Hostile input to the readers: files that never end, gzip bombs, byte-order marks,
//! text that is not UTF-8, packed beds and listed particles the run could not start
//! from, and checkpoints that are not regular files. Each is refused with the file,
//! the line (or record) and what was expected, after reading at most its bound.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

use sluice_io::checkpoint::Checkpoint;
use sluice_io::scene::{
    MAX_PACKED_BYTES, MAX_PACKED_LINE, PackedError, PackedLimits, read_packed_bed,
    read_packed_bed_with,
};
use sluice_io::{SceneError, load_scene, parse_scene};

/// A scratch directory unique to the test `name`.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("sluice-io-readers-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn gzip(text: &[u8]) -> Vec<u8> {
    let mut enc = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::fast());
    enc.write_all(text).unwrap();
    enc.finish().unwrap()
}

/// The scene of a 0.1 m box holding one packed bed of glass, `file`.
fn bed_scene(dir: &Path, file: &str) -> PathBuf {
    let path = dir.join("bed.ron");
    std::fs::write(
        &path,
        format!(
            "(domain: (size: (0.1, 0.1, 0.1), cells: (10, 10, 10)),
              materials: [(name: \"glass\", youngs_modulus: 6e10, poisson_ratio: 0.23, density: 2526.0, restitution: 0.97, sliding_friction: 0.09)],
              particles: [Packed(material: \"glass\", file: \"{file}\")],
              end_time: 1.0)"
        ),
    )
    .unwrap();
    path
}

#[test]
fn a_bed_that_never_ends_is_refused_at_the_line_cap() {
    let start = Instant::now();
    let err = read_packed_bed("/dev/zero").unwrap_err();
    let PackedError::Format { line, message, .. } = &err else {
        panic!("{err}")
    };
    assert_eq!(*line, 1, "{err}");
    assert!(
        message.contains(&format!("a line of more than {MAX_PACKED_LINE} bytes")),
        "{err}"
    );
    assert!(err.to_string().starts_with("/dev/zero:1: "), "{err}");
    // It stops after one line of 4 KiB, not after reading memory full: well under a
    // second on any machine that runs the test suite.
    assert!(start.elapsed().as_secs_f64() < 5.0);
}

#[test]
fn gzip_bombs_stop_at_the_inflated_size_cap() {
    let dir = scratch("bomb");
    // Valid particle lines inflating past a small cap: refused at the line that
    // passes it, with the cap named.
    let mut text = b"id,x,y,z,d\n".to_vec();
    for n in 0..10_000 {
        text.extend(format!("{n},0.05,0.05,0.05,0.001\n").as_bytes());
    }
    let bomb = dir.join("bomb.csv.gz");
    std::fs::write(&bomb, gzip(&text)).unwrap();
    let limits = PackedLimits {
        max_line: MAX_PACKED_LINE,
        max_bytes: 100_000,
    };
    let err = read_packed_bed_with(&bomb, limits).unwrap_err();
    let PackedError::Format { line, message, .. } = &err else {
        panic!("{err}")
    };
    // The header is 11 bytes, lines 2-11 are 23 bytes, 12-101 24, 102-1001 25 and the
    // rest 26: line 1,001 ends at byte 11 + 10·23 + 90·24 + 900·25 = 24,901 and line
    // 1,001 + k at 24,901 + 26 k, which first passes 100,000 at k = 2,889, line 3,890.
    assert_eq!(*line, 3890, "{err}");
    assert!(
        message.contains("passes 100000 bytes once inflated"),
        "{err}"
    );
    // Under the same cap the text read whole is accepted.
    let fits = PackedLimits {
        max_bytes: text.len() as u64,
        ..limits
    };
    assert_eq!(read_packed_bed_with(&bomb, fits).unwrap().len(), 10_000);

    // The default cap: a bomb of comment lines, 64 KiB compressed, inflating to one
    // byte past the cap, is refused once it passes the cap.
    let mut padded = b"id,x,y,z,d\n".to_vec();
    let comment = format!("#{}\n", "0".repeat(4000));
    while (padded.len() as u64) <= MAX_PACKED_BYTES {
        padded.extend(comment.as_bytes());
    }
    let packed = gzip(&padded);
    assert!(packed.len() < (1 << 20), "{} bytes", packed.len());
    std::fs::write(&bomb, packed).unwrap();
    let err = read_packed_bed(&bomb).unwrap_err().to_string();
    assert!(
        err.contains(&format!("passes {MAX_PACKED_BYTES} bytes once inflated")),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_byte_order_mark_is_accepted_in_scenes_and_beds() {
    let dir = scratch("bom");
    std::fs::write(
        dir.join("bed.csv"),
        "\u{feff}id,x,y,z,d\n1,0.05,0.05,0.05,0.002\n",
    )
    .unwrap();
    let scene = bed_scene(&dir, "bed.csv");
    let text = std::fs::read_to_string(&scene).unwrap();
    std::fs::write(&scene, format!("\u{feff}{text}")).unwrap();
    let loaded = load_scene(&scene).unwrap();
    assert_eq!(loaded.particles.len(), 1);
    assert_eq!(read_packed_bed(dir.join("bed.csv")).unwrap()[0].line, 2);
    // An error after a byte-order mark keeps the columns an editor shows.
    let err = parse_scene(
        "\u{feff}(domain: (size: (1.0, 1.0, 1.0), cells: (4, 4, 4)), end_time: -1.0)",
        "x.ron",
    )
    .unwrap_err();
    assert!(
        err.to_string().starts_with("x.ron:1:53: end_time: "),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn scenes_that_are_not_utf8_text_or_too_long_are_refused() {
    let dir = scratch("text");
    let path = dir.join("latin1.ron");
    std::fs::write(
        &path,
        b"(\n  description: \"caf\xe9\",\n  end_time: 1.0)\n".as_slice(),
    )
    .unwrap();
    let err = load_scene(&path).unwrap_err();
    let p = &err.problems()[0];
    assert_eq!((p.line, p.column), (2, 20), "{err}");
    assert!(p.message.contains("byte 0xe9 is not UTF-8"), "{err}");
    std::fs::write(&path, b"\xff\xfe(\x00").unwrap();
    let err = load_scene(&path).unwrap_err().to_string();
    assert!(
        err.contains("UTF-16 byte-order mark; expected UTF-8"),
        "{err}"
    );
    // A file that never ends stops at the size cap.
    let err = load_scene("/dev/zero").unwrap_err().to_string();
    assert!(err.contains("longer than 67108864 bytes"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn packed_beds_are_checked_on_loading_with_file_and_line() {
    let dir = scratch("contents");
    let scene = bed_scene(&dir, "bed.csv");
    let bed = dir.join("bed.csv");
    let load = |text: &str| {
        std::fs::write(&bed, text).unwrap();
        match load_scene(&scene) {
            Err(SceneError::PackedBed { key, source }) => {
                assert_eq!(key, "particles[0].file");
                source.to_string()
            }
            other => panic!("{other:?}"),
        }
    };
    let shown = bed.display().to_string();
    let e = load("id,x,y,z,d\n1,0.05,0.05,0.05,0.002\n\n2,0.05,0.05,0.15,0.002\n");
    assert!(e.starts_with(&format!("{shown}:4: particle 2 at")), "{e}");
    assert!(e.contains("outside the domain"), "{e}");
    // Two beads of 2 mm whose centres are 1.9 mm apart overlap by 5 % of a diameter,
    // past the 1 % a settled bed reaches; 1.99 mm (0.5 %) is a contact.
    let e = load("id,x,y,z,d\n1,0.05,0.05,0.05,0.002\n# a comment\n2,0.05,0.05,0.0519,0.002\n");
    assert!(
        e.starts_with(&format!(
            "{shown}:4: particle 2 overlaps particle 1 of line 2 by 1.000e-4 m"
        )),
        "{e}"
    );
    std::fs::write(
        &bed,
        "id,x,y,z,d\n1,0.05,0.05,0.05,0.002\n2,0.05,0.05,0.05199,0.002\n",
    )
    .unwrap();
    assert!(load_scene(&scene).is_ok());
    let e = load("id,x,y,z,d\n");
    assert!(e.contains(":1: no particles after the header"), "{e}");
    let e = load("");
    assert!(e.contains(":1: an empty file"), "{e}");
    // The paper's settled beds pass.
    let examples = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    for name in ["spout-fluid-bed.ron", "dam-break-particles.ron"] {
        load_scene(examples.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A list of `n` beads of 2 mm on a 3 mm lattice in a 0.3 m cube, the last one moved
/// into its predecessor.
fn listed(n: usize) -> String {
    let mut s = String::from(
        "(domain: (size: (0.3, 0.3, 0.3), cells: (10, 10, 10)),
          materials: [(name: \"glass\", youngs_modulus: 6e10, poisson_ratio: 0.23, density: 2526.0, restitution: 0.97, sliding_friction: 0.09)],
          particles: [List(material: \"glass\", particles: [\n",
    );
    let at = |k: usize| [k % 90, (k / 90) % 90, k / 8100].map(|i| 0.0015 + 0.003 * i as f64);
    for k in 0..n {
        let mut p = at(k);
        if k == n - 1 {
            p = at(k - 1);
            p[0] += 0.0015;
        }
        s.push_str(&format!(
            "(position: ({}, {}, {}), diameter: 0.002),\n",
            p[0], p[1], p[2]
        ));
    }
    s.push_str("])], end_time: 1.0)");
    s
}

#[test]
fn overlaps_are_found_in_lists_of_any_size() {
    for n in [10, 2_500, 20_000] {
        let err = parse_scene(&listed(n), "list.ron").unwrap_err();
        let p = err.problems();
        assert_eq!(p.len(), 1, "{err}");
        assert_eq!(
            p[0].path,
            format!("particles[0].particles[{}].position", n - 1)
        );
        assert!(
            p[0].message.contains(&format!(
                "overlaps particles[{}] (centre distance 1.5000e-3 m < 2.0000e-3 m",
                n - 2
            )),
            "{err}"
        );
        assert_eq!(p[0].line, n + 3, "{err}");
    }
}

#[test]
fn checkpoints_that_are_not_regular_files_are_refused() {
    let err = Checkpoint::read("/dev/zero").unwrap_err().to_string();
    assert!(err.starts_with("/dev/zero: not a regular file"), "{err}");
    let dir = scratch("ckpt");
    let err = Checkpoint::read(&dir).unwrap_err().to_string();
    assert!(err.contains("not a regular file"), "{err}");
    let mut c = Checkpoint::new();
    c.set_array("velocity.x", vec![0.0, 1.0, f64::NAN]);
    c.set_real("time", f64::INFINITY);
    let e = c.finite_array("velocity.x", 3).unwrap_err().to_string();
    assert_eq!(
        e,
        "checkpoint: 'velocity.x'[2] is NaN; expected a finite value"
    );
    let e = c.finite_real("time").unwrap_err().to_string();
    assert_eq!(e, "checkpoint: 'time' is inf; expected a finite value");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The bytes of a checkpoint holding one array record `a` of three entries, and the
/// offset of its length word (magic line, record count, kind byte, name length, name).
fn one_array_checkpoint(dir: &Path) -> (Vec<u8>, usize) {
    let mut c = Checkpoint::new();
    c.set_array("a", vec![1.0, 2.0, 3.0]);
    let path = dir.join("one.ckpt");
    c.write(&path).unwrap();
    let at = b"sluice checkpoint 2\n".len() + 8 + 1 + 4 + 1;
    (std::fs::read(&path).unwrap(), at)
}

#[test]
fn a_checkpoint_claiming_an_array_longer_than_memory_is_refused_without_panicking() {
    use sluice_io::checkpoint::fnv1a;
    let dir = scratch("length");
    let (mut bytes, at) = one_array_checkpoint(&dir);
    assert_eq!(bytes[at..at + 8], 3u64.to_le_bytes());
    // u64::MAX / 8 entries pass the multiplication by 8 but overflowed the end offset
    // of the record (a panic under overflow checks); with the checksum made again the
    // reader must refuse it by what is missing.
    for claim in [u64::MAX / 8, u64::MAX, 4] {
        bytes[at..at + 8].copy_from_slice(&claim.to_le_bytes());
        let body = bytes.len() - 8;
        let sum = fnv1a(&bytes[..body]);
        bytes[body..].copy_from_slice(&sum.to_le_bytes());
        let path = dir.join("forged.ckpt");
        std::fs::write(&path, &bytes).unwrap();
        let err = Checkpoint::read(&path).unwrap_err().to_string();
        assert!(
            err.contains("ends inside a record") || err.contains("array too long"),
            "{claim}: {err}"
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_record_name_given_twice_is_refused() {
    use sluice_io::checkpoint::fnv1a;
    let dir = scratch("twice");
    let (bytes, at) = one_array_checkpoint(&dir);
    // The record (kind, name, length, 3 entries) repeated, the count made 2.
    let record = bytes[at - 6..at + 8 + 24].to_vec();
    let mut forged = bytes[..at - 6].to_vec();
    forged[20..28].copy_from_slice(&2u64.to_le_bytes());
    forged.extend(&record);
    forged.extend(&record);
    let sum = fnv1a(&forged);
    forged.extend(sum.to_le_bytes());
    let path = dir.join("twice.ckpt");
    std::fs::write(&path, &forged).unwrap();
    let err = Checkpoint::read(&path).unwrap_err().to_string();
    assert!(err.ends_with("record 'a' appears twice"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}
