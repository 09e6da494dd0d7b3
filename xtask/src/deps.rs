//! The dependency direction of ARCHITECTURE.md, checked against `cargo metadata` so it
//! cannot drift:
//!
//! ```text
//! sluice → coupling → (vof, dem) ;  vof → mesh ;  io → (mesh, dem, vof) ;  dem → ∅
//! sluice → plot (optional) ;  validation → (coupling, vof, dem, mesh, plot)
//! xtask → (validation, plot, io) ;  plot → ∅
//! ```
//!
//! Every edge between the workspace's packages (normal, dev and build dependencies
//! alike) must point strictly downward. A crate may name a crate further down directly (coupling
//! uses the mesh), never one beside or above it.

use std::collections::BTreeMap;

/// The workspace's packages and the workspace packages each may depend on.
pub const ALLOWED: &[(&str, &[&str])] = &[
    ("sluice-mesh", &[]),
    ("sluice-plot", &[]),
    ("sluice-dem", &[]),
    ("sluice-vof", &["sluice-mesh"]),
    ("sluice-io", &["sluice-mesh", "sluice-dem", "sluice-vof"]),
    (
        "sluice-coupling",
        &["sluice-mesh", "sluice-vof", "sluice-dem"],
    ),
    (
        "sluice",
        &[
            "sluice-mesh",
            "sluice-vof",
            "sluice-dem",
            "sluice-coupling",
            "sluice-io",
            "sluice-plot",
        ],
    ),
    (
        "sluice-validation",
        &[
            "sluice-mesh",
            "sluice-vof",
            "sluice-dem",
            "sluice-coupling",
            "sluice-plot",
        ],
    ),
    ("xtask", &["sluice-validation", "sluice-plot", "sluice-io"]),
];

/// The dependency edges between the workspace's packages found in the metadata, per
/// package.
pub fn edges(metadata: &serde_json::Value) -> BTreeMap<String, Vec<(String, String)>> {
    let mut out = BTreeMap::new();
    let Some(packages) = metadata["packages"].as_array() else {
        return out;
    };
    for p in packages {
        let name = p["name"].as_str().unwrap_or_default().to_string();
        if !is_ours(&name) {
            continue;
        }
        let mut deps = Vec::new();
        for d in p["dependencies"].as_array().into_iter().flatten() {
            let dep = d["name"].as_str().unwrap_or_default();
            if is_ours(dep) {
                let kind = d["kind"].as_str().unwrap_or("normal").to_string();
                deps.push((dep.to_string(), kind));
            }
        }
        out.insert(name, deps);
    }
    out
}

/// The workspace's own packages: `sluice`, every `sluice-*` and `xtask`.
fn is_ours(name: &str) -> bool {
    name == "sluice" || name == "xtask" || name.starts_with("sluice-")
}

/// Every violation of [`ALLOWED`]: an edge not allowed, a workspace package not in the
/// table, or a package of the table missing from the workspace.
pub fn violations(metadata: &serde_json::Value) -> Vec<String> {
    let found = edges(metadata);
    let mut bad = Vec::new();
    for (name, _) in ALLOWED {
        if !found.contains_key(*name) {
            bad.push(format!(
                "package {name} of the design is missing from the workspace"
            ));
        }
    }
    for (name, deps) in &found {
        let Some((_, allowed)) = ALLOWED.iter().find(|(n, _)| n == name) else {
            bad.push(format!(
                "package {name} is not in the dependency table of xtask/src/deps.rs; add it with its place in the design"
            ));
            continue;
        };
        for (dep, kind) in deps {
            if !allowed.contains(&dep.as_str()) {
                bad.push(format!(
                    "{name} depends on {dep} ({kind}); the design allows {name} → {{{}}}",
                    allowed.join(", ")
                ));
            }
        }
    }
    bad
}

/// Crates named in ARCHITECTURE.md: each workspace package must appear there, so the
/// page cannot silently fall behind the tree.
pub fn architecture_gaps(page: &str) -> Vec<String> {
    ALLOWED
        .iter()
        .filter(|(name, _)| !page.contains(&format!("`{name}`")))
        .map(|(name, _)| format!("ARCHITECTURE.md does not mention `{name}`"))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn meta(edges: &[(&str, &[(&str, &str)])]) -> serde_json::Value {
        let packages: Vec<_> = edges
            .iter()
            .map(|(n, deps)| {
                serde_json::json!({
                    "name": n,
                    "dependencies": deps.iter().map(|(d, k)| serde_json::json!({"name": d, "kind": if *k == "normal" { serde_json::Value::Null } else { serde_json::json!(k) }})).collect::<Vec<_>>()
                })
            })
            .collect();
        serde_json::json!({ "packages": packages })
    }

    fn full(extra: (&'static str, &'static str, &'static str)) -> serde_json::Value {
        let mut table: Vec<(&str, Vec<(&str, &str)>)> =
            ALLOWED.iter().map(|(n, _)| (*n, Vec::new())).collect();
        for entry in &mut table {
            if entry.0 == extra.0 {
                entry.1.push((extra.1, extra.2));
            }
        }
        let borrowed: Vec<(&str, &[(&str, &str)])> =
            table.iter().map(|(n, d)| (*n, d.as_slice())).collect();
        meta(&borrowed)
    }

    #[test]
    fn upward_edge_is_reported() {
        let m = full(("sluice-dem", "sluice-mesh", "normal"));
        let v = violations(&m);
        assert_eq!(v.len(), 1, "{v:?}");
        assert!(
            v[0].contains("sluice-dem depends on sluice-mesh"),
            "{}",
            v[0]
        );
    }

    #[test]
    fn dev_dependency_counts_too() {
        let m = full(("sluice-vof", "sluice-coupling", "dev"));
        let v = violations(&m);
        assert_eq!(v.len(), 1, "{v:?}");
        assert!(v[0].contains("(dev)"), "{}", v[0]);
    }

    #[test]
    fn downward_edges_pass() {
        let m = full(("sluice-coupling", "sluice-mesh", "normal"));
        assert!(violations(&m).is_empty());
    }

    #[test]
    fn the_real_workspace_follows_the_design() {
        let m = crate::workspace::metadata().expect("cargo metadata");
        let v = violations(&m);
        assert!(
            v.is_empty(),
            "dependency direction broken:\n{}",
            v.join("\n")
        );
        let page = std::fs::read_to_string(crate::workspace::root().join("ARCHITECTURE.md"))
            .expect("ARCHITECTURE.md exists");
        let gaps = architecture_gaps(&page);
        assert!(gaps.is_empty(), "{}", gaps.join("\n"));
    }
}
