//! Overlapping spheres among any number, found with a hashed cell list: cells of edge
//! the largest diameter, so that any two touching spheres lie in neighbouring cells
//! (the cell-linked list of Allen & Tildesley 1987, §5.3), keyed by a hash map
//! (spatial hashing, Teschner et al. 2003, VMV'03) rather than a dense grid over the
//! spheres' bounding box, so that a sphere far from the rest costs no empty cells and a
//! cluster does not fall into one cell. The work is O(n) for spheres that do not
//! overlap (each cell of edge d_max holds a bounded number of them) and stops at the
//! reporting limit when they do.

use std::collections::HashMap;

/// One overlapping pair: `later` overlaps `earlier` (indices into the input,
/// `earlier < later`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Overlap {
    /// The later sphere.
    pub later: usize,
    /// The earlier sphere.
    pub earlier: usize,
    /// Centre distance (m).
    pub distance: f64,
    /// Sum of the radii (m).
    pub contact: f64,
}

/// The pairs among `spheres` (`(centre, diameter)`, finite centres and positive finite
/// diameters) that overlap by more than `depth` times the smaller diameter, sorted by
/// `(later, earlier)`; at most `limit` of them, and whether there were more.
pub(crate) fn overlaps(
    spheres: &[([f64; 3], f64)],
    depth: f64,
    limit: usize,
) -> (Vec<Overlap>, bool) {
    let d_max = spheres.iter().map(|s| s.1).fold(0.0, f64::max);
    if spheres.len() < 2 || !(d_max.is_finite() && d_max > 0.0) {
        return (Vec::new(), false);
    }
    let key = |p: &[f64; 3]| p.map(|x| (x / d_max).floor() as i64);
    let mut cells: HashMap<[i64; 3], Vec<u32>> = HashMap::new();
    let mut found = Vec::new();
    let mut more = false;
    'all: for (i, (p, d)) in spheres.iter().enumerate() {
        let k = key(p);
        for dz in -1..=1 {
            for dy in -1..=1 {
                for dx in -1..=1 {
                    let near = [
                        k[0].saturating_add(dx),
                        k[1].saturating_add(dy),
                        k[2].saturating_add(dz),
                    ];
                    let Some(list) = cells.get(&near) else {
                        continue;
                    };
                    for &j in list {
                        let (q, e) = &spheres[j as usize];
                        let contact = 0.5 * (d + e);
                        let distance = (0..3).map(|a| (p[a] - q[a]).powi(2)).sum::<f64>().sqrt();
                        if contact - distance > depth * d.min(*e) {
                            if found.len() == limit {
                                more = true;
                                break 'all;
                            }
                            found.push(Overlap {
                                later: i,
                                earlier: j as usize,
                                distance,
                                contact,
                            });
                        }
                    }
                }
            }
        }
        cells.entry(k).or_default().push(i as u32);
    }
    found.sort_by_key(|o| (o.later, o.earlier));
    (found, more)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A brute-force O(n²) count of the same pairs.
    fn brute(spheres: &[([f64; 3], f64)], depth: f64) -> Vec<(usize, usize)> {
        let mut v = Vec::new();
        for i in 0..spheres.len() {
            for j in 0..i {
                let (p, d) = spheres[i];
                let (q, e) = spheres[j];
                let dist = (0..3).map(|a| (p[a] - q[a]).powi(2)).sum::<f64>().sqrt();
                if 0.5 * (d + e) - dist > depth * d.min(e) {
                    v.push((i, j));
                }
            }
        }
        v
    }

    #[test]
    fn finds_the_pairs_brute_force_finds() {
        // A jittered lattice of mixed sizes (a linear congruential generator keeps it
        // reproducible), some pairs pushed into each other, and one sphere far away.
        let mut seed = 12345u64;
        let mut rand = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut s = Vec::new();
        for n in 0..3000 {
            let c = [(n % 15) as f64, ((n / 15) % 15) as f64, (n / 225) as f64];
            let d = 0.5 + 0.6 * rand();
            s.push((c.map(|x| x + 0.3 * (rand() - 0.5)), d));
        }
        s.push(([1e9, -1e9, 3e8], 1.0));
        for depth in [1e-9, 0.01, 0.2] {
            let (found, more) = overlaps(&s, depth, usize::MAX);
            let pairs: Vec<_> = found.iter().map(|o| (o.later, o.earlier)).collect();
            assert!(!more);
            assert_eq!(pairs, brute(&s, depth), "depth {depth}");
            assert!(!pairs.is_empty());
        }
        let (found, more) = overlaps(&s, 1e-9, 5);
        assert_eq!((found.len(), more), (5, true));
    }
}
