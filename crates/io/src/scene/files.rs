//! The files a scene names, read and checked when the scene is loaded: each packed bed
//! ([`super::read_packed_bed`]) must hold at least one particle, every centre inside the
//! domain, and no two particles overlapping deeper than [`PACKED_OVERLAP`] of the
//! smaller diameter; a problem names the set's key, the bed file and its line.

use super::overlap::overlaps;
use super::{PackedError, ParticleSet, Scene, SceneError, read_packed_bed};

/// How deep two particles of a packed bed may overlap, as a fraction of the smaller
/// diameter. A settled bed touches at contacts, overlapping by the Hertz deflection of
/// its weight (8e-5 d in the spout bed of `examples/beds`, E = 6e10 Pa); an overlap of
/// 1 % of the diameter is past the small-deflection range δ ≪ R in which the Hertz law
/// holds (Johnson 1985, Contact Mechanics, §4.2) and would start the run with contact
/// forces no settled bed of these materials carries.
pub const PACKED_OVERLAP: f64 = 0.01;

/// Reads every packed bed of `scene` (paths against its directory) and checks its
/// contents; the first problem, with the set's key.
pub(crate) fn check_files(scene: &Scene) -> Result<(), SceneError> {
    for (n, set) in scene.particles.iter().enumerate() {
        let ParticleSet::Packed { file, .. } = set else {
            continue;
        };
        let key = format!("particles[{n}].file");
        let path = scene.resolve_path(file);
        let fail = |source| SceneError::PackedBed {
            key: key.clone(),
            source,
        };
        let at = |line: usize, message: String| {
            fail(PackedError::Format {
                path: path.clone(),
                line,
                message,
            })
        };
        let bed = read_packed_bed(&path).map_err(fail)?;
        if bed.is_empty() {
            return Err(at(
                1,
                "no particles after the header; expected at least one line id,x,y,z,d".into(),
            ));
        }
        let domain = &scene.domain;
        if let Some(p) = bed.iter().find(|p| !domain.contains(p.position)) {
            return Err(at(
                p.line,
                format!(
                    "particle {} at {:?} m is outside the domain {:?}..{:?} m; expected a packed bed inside the domain",
                    p.id,
                    p.position,
                    domain.origin,
                    domain.max_corner()
                ),
            ));
        }
        let spheres: Vec<_> = bed.iter().map(|p| (p.position, p.diameter)).collect();
        if let Some(o) = overlaps(&spheres, PACKED_OVERLAP, 1).0.first() {
            let (a, b) = (&bed[o.later], &bed[o.earlier]);
            return Err(at(
                a.line,
                format!(
                    "particle {} overlaps particle {} of line {} by {:.3e} m, more than {PACKED_OVERLAP} of the smaller diameter (centre distance {:.4e} m, sum of radii {:.4e} m); expected a settled bed whose particles only touch",
                    a.id,
                    b.id,
                    b.line,
                    o.contact - o.distance,
                    o.distance,
                    o.contact
                ),
            ));
        }
    }
    Ok(())
}
