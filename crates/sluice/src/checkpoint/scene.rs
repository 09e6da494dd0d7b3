//! The scene and program a checkpoint was written by: the scene as canonical JSON
//! (every key, defaults included, so that writing a default out changes nothing), its
//! FNV-1a 64-bit hash, and the program version. A restart compares the scene key by key
//! and refuses any change but those a restart may make ([`RESTART_MAY_CHANGE`]).

use std::collections::BTreeMap;

use sluice_io::Scene;
use sluice_io::checkpoint::{Checkpoint, CheckpointError, fnv1a};

/// Scene keys a restart may change: when the run ends and how often and where it writes
/// output. Any other change would continue a state computed under other physics or on
/// another geometry.
pub const RESTART_MAY_CHANGE: [&str; 4] = [
    "end_time",
    "output.interval",
    "output.checkpoint_interval",
    "output.directory",
];

/// This program's version, as the checkpoint records it.
pub(crate) const VERSION: &str = env!("CARGO_PKG_VERSION");

/// What a checkpoint records of the scene and program that wrote it.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneRecord {
    /// The scene as canonical JSON.
    pub json: String,
    /// FNV-1a 64-bit hash of `json`.
    pub hash: u64,
    /// The version of the program that wrote the checkpoint.
    pub version: String,
}

/// The canonical JSON of `scene` (its base directory, a property of where the file
/// lies, is not part of it).
pub(crate) fn canonical(scene: &Scene) -> String {
    serde_json::to_string(scene).unwrap_or_default()
}

/// Sets the records of `scene` and this program in `c`: the JSON's bytes packed eight to
/// an integer (little-endian), its length and hash, and the version.
pub(crate) fn set_scene(c: &mut Checkpoint, scene: &Scene) {
    let json = canonical(scene);
    let words = json
        .as_bytes()
        .chunks(8)
        .map(|w| {
            let mut b = [0u8; 8];
            b[..w.len()].copy_from_slice(w);
            u64::from_le_bytes(b)
        })
        .collect();
    c.set_integers("scene.json", words);
    c.set_integer("scene.bytes", json.len() as u64);
    c.set_integer("scene.hash", fnv1a(json.as_bytes()));
    let version = VERSION.split('.').map(|p| p.parse().unwrap_or(0)).collect();
    c.set_integers("program.version", version);
}

/// The scene and program records of `c`, `None` for a checkpoint written before they
/// were recorded; errors name a torn record.
pub(crate) fn read_scene(c: &Checkpoint) -> Result<Option<SceneRecord>, CheckpointError> {
    if !c.has("scene.json") {
        return Ok(None);
    }
    let len = c.integer("scene.bytes")? as usize;
    let bytes: Vec<u8> = c
        .integers("scene.json")?
        .iter()
        .flat_map(|w| w.to_le_bytes())
        .take(len)
        .collect();
    let json = String::from_utf8(bytes)
        .map_err(|_| CheckpointError::Record("scene.json is not UTF-8".into()))?;
    let hash = c.integer("scene.hash")?;
    if fnv1a(json.as_bytes()) != hash {
        return Err(CheckpointError::Record(
            "scene.json does not match scene.hash (altered record)".into(),
        ));
    }
    let version = c
        .integers("program.version")?
        .iter()
        .map(u64::to_string)
        .collect::<Vec<_>>()
        .join(".");
    Ok(Some(SceneRecord {
        json,
        hash,
        version,
    }))
}

/// Every leaf of a JSON value by its key path (`output.interval`, `particles[0].seed`).
fn leaves(v: &serde_json::Value, path: String, out: &mut BTreeMap<String, String>) {
    let join = |k: &str| {
        if path.is_empty() {
            k.to_string()
        } else {
            format!("{path}.{k}")
        }
    };
    match v {
        serde_json::Value::Object(m) => {
            for (k, x) in m {
                leaves(x, join(k), out);
            }
        }
        serde_json::Value::Array(a) => {
            for (n, x) in a.iter().enumerate() {
                leaves(x, format!("{path}[{n}]"), out);
            }
            if a.is_empty() {
                out.insert(path, "[]".into());
            }
        }
        leaf => {
            out.insert(path, leaf.to_string());
        }
    }
}

/// The keys whose values differ between two canonical scenes (present in one only, or
/// with another value), in order; a list index that differs in length is named once by
/// its list.
pub(crate) fn changed_keys(written: &str, now: &str) -> Vec<String> {
    let parse = |s: &str| {
        let mut m = BTreeMap::new();
        if let Ok(v) = serde_json::from_str::<serde_json::Value>(s) {
            leaves(&v, String::new(), &mut m);
        }
        m
    };
    let (a, b) = (parse(written), parse(now));
    let mut keys: Vec<String> = a
        .keys()
        .chain(b.keys())
        .filter(|k| a.get(*k) != b.get(*k))
        .cloned()
        .collect();
    keys.sort();
    keys.dedup();
    // A section present in one scene only (`fluids.gas`: null, then a gas) is named by
    // the keys inside it.
    let inner = |k: &String, o: &String| {
        o.len() > k.len()
            && o.starts_with(k.as_str())
            && matches!(o.as_bytes()[k.len()], b'.' | b'[')
    };
    keys.iter()
        .filter(|k| !keys.iter().any(|o| inner(k, o)))
        .cloned()
        .collect()
}

/// The changed keys a restart may not make.
pub(crate) fn forbidden_changes(written: &str, scene: &Scene) -> Vec<String> {
    changed_keys(written, &canonical(scene))
        .into_iter()
        .filter(|k| !RESTART_MAY_CHANGE.contains(&k.as_str()))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv1a_matches_the_published_test_vectors() {
        // Test vectors of the FNV reference (Fowler–Noll–Vo, IETF draft
        // draft-eastlake-fnv, appendix): the empty string and "a".
        assert_eq!(fnv1a(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a(b"a"), 0xaf63_dc4c_8601_ec8c);
    }

    #[test]
    fn changed_keys_name_leaves_and_list_entries() {
        let a = r#"{"end_time":1.0,"fluids":{"liquid":{"density":998.2}},"fields":["A","B"]}"#;
        let b = r#"{"end_time":2.0,"fluids":{"liquid":{"density":13534.0}},"fields":["A"]}"#;
        assert_eq!(
            changed_keys(a, b),
            ["end_time", "fields[1]", "fluids.liquid.density"]
        );
        assert!(changed_keys(a, a).is_empty());
        let none = r#"{"fluids":{"gas":null}}"#;
        let gas = r#"{"fluids":{"gas":{"density":1.2}}}"#;
        assert_eq!(changed_keys(none, gas), ["fluids.gas.density"]);
    }
}
