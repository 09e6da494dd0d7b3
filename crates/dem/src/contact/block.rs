//! The Hertz–Mindlin law of [`ContactLaw::hertz_mindlin`] evaluated for [`LANES`]
//! contacts at once, in structure-of-arrays form, so that the compiler issues its square
//! roots and divisions as vector instructions and the lanes' long dependency chains
//! overlap.
//!
//! The law is that of [`ContactLaw::evaluate`] for Hertz (F_n = (4/3) E* √R* δ^{3/2}),
//! the Tsuji dashpot c_n = α √(m* k_n) δ^{1/4} (Tsuji, Tanaka & Ishida 1992) and Mindlin
//! k_t = 8 G* √(R* δ) with the spring rotated into the contact plane and capped at μ F_n
//! (Mindlin & Deresiewicz 1953), rearranged to need 6 square roots and 5 divisions a
//! contact instead of 7 and 10 (√δ shared, reciprocals): each lane agrees with the scalar
//! law to round-off (a test). On x86-64 the block runs in a copy compiled for AVX2 when
//! the processor has it; without fused multiply–adds both copies round alike, so results
//! do not depend on the processor.

use super::{ContactLaw, DampingModel, NormalModel, RollingModel, TangentialModel};
use crate::PairProperties;

/// Contacts per block.
pub(crate) const LANES: usize = 8;

type Lanes = [f64; LANES];

/// One block of contacts: the inputs of each lane, the spring (advanced in place) and the
/// outputs, which are zero for a lane whose pair does not touch. Lanes past the block's
/// count hold stale values that are computed and ignored.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Block {
    /// x_i − x_j (m), by component.
    pub(crate) d: [Lanes; 3],
    /// |x_i − x_j|² (m²).
    pub(crate) dist2: Lanes,
    /// Radii (m).
    pub(crate) ri: Lanes,
    /// Radii (m).
    pub(crate) rj: Lanes,
    /// Masses (kg).
    pub(crate) mi: Lanes,
    /// Masses (kg).
    pub(crate) mj: Lanes,
    /// Velocities (m/s).
    pub(crate) vi: [Lanes; 3],
    /// Velocities (m/s).
    pub(crate) vj: [Lanes; 3],
    /// Angular velocities (rad/s).
    pub(crate) wi: [Lanes; 3],
    /// Angular velocities (rad/s).
    pub(crate) wj: [Lanes; 3],
    /// Pair E* (Pa).
    pub(crate) e_star: Lanes,
    /// Pair G* (Pa).
    pub(crate) g_star: Lanes,
    /// Pair sliding friction μ.
    pub(crate) mu: Lanes,
    /// Pair dashpot coefficient α (0 without damping).
    pub(crate) alpha: Lanes,
    /// Tangential spring (m): the old one in, the new one out.
    pub(crate) hist: [Lanes; 3],
    /// Force on body i (N).
    pub(crate) force: [Lanes; 3],
    /// Torque on body i (N m).
    pub(crate) torque_i: [Lanes; 3],
    /// Torque on body j (N m).
    pub(crate) torque_j: [Lanes; 3],
}

impl Block {
    /// Writes the pair properties of lane `l`.
    #[inline(always)]
    pub(crate) fn set_pair(&mut self, l: usize, p: &PairProperties, damped: bool) {
        self.e_star[l] = p.e_star;
        self.g_star[l] = p.g_star;
        self.mu[l] = p.sliding_friction;
        self.alpha[l] = if damped { p.damping } else { 0.0 };
    }
}

/// The block form of a law, when it has one: Hertz, Tsuji or no damping, Mindlin, no
/// rolling resistance. Returns whether the damping is on and the tangential damping
/// ratio c_t/c_n.
pub(crate) fn block_form(law: &ContactLaw) -> Option<(bool, f64)> {
    let damped = match law.damping {
        DampingModel::Tsuji => true,
        DampingModel::None => false,
        DampingModel::LinearViscous => return None,
    };
    match (law.normal, law.tangential, law.rolling) {
        (NormalModel::Hertz, TangentialModel::Mindlin { damping_ratio }, RollingModel::None) => {
            Some((damped, damping_ratio))
        }
        _ => None,
    }
}

/// Evaluates every lane of `b` with tangential damping ratio `ratio` and step `dt`.
#[inline]
pub(crate) fn evaluate(b: &mut Block, ratio: f64, dt: f64) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        avx2::evaluate(b, ratio, dt);
        return;
    }
    lanes(b, ratio, dt);
}

/// The block compiled for AVX2 (four lanes per instruction instead of SSE2's two),
/// chosen at run time.
#[cfg(target_arch = "x86_64")]
mod avx2 {
    use super::{Block, lanes};

    /// [`super::lanes`] compiled with AVX2 enabled.
    #[target_feature(enable = "avx2")]
    fn block(b: &mut Block, ratio: f64, dt: f64) {
        lanes(b, ratio, dt);
    }

    /// Runs the AVX2 copy; only called once the processor is known to have AVX2.
    #[inline]
    #[allow(unsafe_code)]
    pub(super) fn evaluate(b: &mut Block, ratio: f64, dt: f64) {
        debug_assert!(std::arch::is_x86_feature_detected!("avx2"));
        // SAFETY: the caller checked that the processor supports AVX2, the only
        // feature `block` is compiled for.
        unsafe { block(b, ratio, dt) }
    }
}

/// Lane-wise map: written this way (a fixed-length loop per operation), the compiler's
/// vectorizer turns each line into vector instructions.
#[inline(always)]
fn map(f: impl Fn(usize) -> f64) -> Lanes {
    std::array::from_fn(f)
}

#[inline(always)]
fn map3(f: impl Fn(usize, usize) -> f64) -> [Lanes; 3] {
    [map(|l| f(0, l)), map(|l| f(1, l)), map(|l| f(2, l))]
}

#[inline(always)]
fn cross(a: &[Lanes; 3], b: &[Lanes; 3]) -> [Lanes; 3] {
    [
        map(|l| a[1][l] * b[2][l] - a[2][l] * b[1][l]),
        map(|l| a[2][l] * b[0][l] - a[0][l] * b[2][l]),
        map(|l| a[0][l] * b[1][l] - a[1][l] * b[0][l]),
    ]
}

#[inline(always)]
fn dot(a: &[Lanes; 3], b: &[Lanes; 3]) -> Lanes {
    map(|l| a[0][l] * b[0][l] + a[1][l] * b[1][l] + a[2][l] * b[2][l])
}

/// The law, operation by operation over the lanes, with selects instead of branches.
#[inline(always)]
fn lanes(b: &mut Block, ratio: f64, dt: f64) {
    let rs = map(|l| b.ri[l] + b.rj[l]);
    let dist = map(|l| b.dist2[l].sqrt());
    let inv_dist = map(|l| 1.0 / dist[l]);
    let n = map3(|c, l| {
        if dist[l] > 0.0 {
            b.d[c][l] * inv_dist[l]
        } else if c == 2 {
            1.0
        } else {
            0.0
        }
    });
    let delta = map(|l| rs[l] - dist[l]);
    let li = map(|l| b.ri[l] - 0.5 * delta[l]);
    let lj = map(|l| b.rj[l] - 0.5 * delta[l]);
    let ci = cross(&b.wi, &n);
    let cj = cross(&b.wj, &n);
    let vc = map3(|c, l| (b.vi[c][l] - ci[c][l] * li[l]) - (b.vj[c][l] + cj[c][l] * lj[l]));
    // R* = r_i r_j / (r_i + r_j) and m* = m_i m_j / (m_i + m_j) from one division.
    let ms = map(|l| b.mi[l] + b.mj[l]);
    let inv = map(|l| 1.0 / (rs[l] * ms[l]));
    let r_star = map(|l| b.ri[l] * b.rj[l] * ms[l] * inv[l]);
    let m_star = map(|l| b.mi[l] * b.mj[l] * rs[l] * inv[l]);
    // Normal: Hertz k_n = (4/3) E* √R*, F_e = k_n δ √δ, the Tsuji dashpot
    // c_n = α √(m* k_n √δ) = α √(m* k_n) δ^{1/4}; the total clipped at zero.
    let sr = map(|l| r_star[l].sqrt());
    let k = map(|l| 4.0 / 3.0 * b.e_star[l] * sr[l]);
    let sd = map(|l| delta[l].max(0.0).sqrt());
    let f_e = map(|l| k[l] * delta[l].max(0.0) * sd[l]);
    let c_n = map(|l| b.alpha[l] * (m_star[l] * k[l] * sd[l]).sqrt());
    let vn = dot(&vc, &n);
    let f_n = map(|l| (f_e[l] - c_n[l] * vn[l]).max(0.0));
    // Tangential: Mindlin k_t = 8 G* √R* √δ, spring rotated into the contact plane
    // (length kept), Coulomb cap.
    let v_t = map3(|c, l| vc[c][l] - n[c][l] * vn[l]);
    let k_t = map(|l| 8.0 * b.g_star[l] * sr[l] * sd[l]);
    let c_t = map(|l| ratio * c_n[l]);
    let len2 = dot(&b.hist, &b.hist);
    let along = dot(&b.hist, &n);
    let rot = map3(|c, l| b.hist[c][l] - n[c][l] * along[l]);
    let r2 = dot(&rot, &rot);
    let s = map(|l| (len2[l] / r2[l]).sqrt());
    let h = map3(|c, l| {
        let h1 = if len2[l] > 0.0 && r2[l] > 0.0 {
            rot[c][l] * s[l]
        } else {
            rot[c][l]
        };
        h1 + v_t[c][l] * dt
    });
    let f0 = map3(|c, l| -(h[c][l] * k_t[l]) - v_t[c][l] * c_t[l]);
    let f_max = map(|l| b.mu[l] * f_n[l]);
    let f2 = dot(&f0, &f0);
    let slide = map(|l| {
        if f2[l] > f_max[l] * f_max[l] {
            1.0
        } else {
            0.0
        }
    });
    let cap = map(|l| f_max[l] / f2[l].sqrt());
    let f = map3(|c, l| {
        if slide[l] > 0.0 {
            f0[c][l] * cap[l]
        } else {
            f0[c][l]
        }
    });
    // Sliding: the spring that gives the capped force, −(F_t + c_t v_t)/k_t.
    let inv_kt = map(|l| if k_t[l] > 0.0 { -1.0 / k_t[l] } else { 0.0 });
    b.hist = map3(|c, l| {
        if slide[l] > 0.0 {
            (f[c][l] + v_t[c][l] * c_t[l]) * inv_kt[l]
        } else {
            h[c][l]
        }
    });
    let arm = cross(&n, &f);
    // Lanes whose pair does not touch give a zero spring, force and torques (+0.0, which
    // leaves every sum's bits unchanged).
    let touch = map(|l| if b.dist2[l] < rs[l] * rs[l] { 1.0 } else { 0.0 });
    let keep = |t: f64, x: f64| if t > 0.0 { x } else { 0.0 };
    b.hist = map3(|c, l| keep(touch[l], b.hist[c][l]));
    b.force = map3(|c, l| keep(touch[l], n[c][l] * f_n[l] + f[c][l]));
    b.torque_i = map3(|c, l| keep(touch[l], -arm[c][l] * li[l] + 0.0));
    b.torque_j = map3(|c, l| keep(touch[l], -arm[c][l] * lj[l] - 0.0));
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{ContactInput, Material, MaterialTable, Vec3};
    use rand::{Rng, SeedableRng};

    /// Every lane agrees with the scalar law to round-off (1e-12 of the vector's size),
    /// sticking and sliding, with and without an old spring, and both copies of the
    /// block agree bit for bit.
    #[test]
    fn lanes_match_the_scalar_law() {
        let law = ContactLaw {
            tangential: TangentialModel::Mindlin { damping_ratio: 0.3 },
            ..ContactLaw::hertz_mindlin()
        };
        let (damped, ratio) = block_form(&law).unwrap();
        let glass = Material::glass();
        let soft = Material {
            youngs_modulus: 1e7,
            ..glass
        };
        let table = MaterialTable::new(vec![glass, soft], law.damping).unwrap();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let dt = 1e-6;
        let (mut slid, mut stuck) = (0, 0);
        for round in 0..64 {
            let mut b = Block::default();
            let mut want = Vec::new();
            for l in 0..LANES {
                let u = |rng: &mut rand_chacha::ChaCha8Rng| rng.random::<f64>() - 0.5;
                let (ri, rj) = (
                    1e-3 * (1.0 + rng.random::<f64>()),
                    1e-3 * (1.0 + rng.random::<f64>()),
                );
                let dir = Vec3::new(u(&mut rng), u(&mut rng), u(&mut rng)).normalize();
                let d = dir * (ri + rj) * (1.0 - 1e-3 * rng.random::<f64>());
                let (mi, mj) = (
                    1e-5 * (1.0 + rng.random::<f64>()),
                    1e-5 * (1.0 + rng.random::<f64>()),
                );
                // Slow lanes stick, fast ones slide.
                let v = if (round / 3 + l) % 2 == 0 { 1e-4 } else { 1.0 };
                let vi = Vec3::new(u(&mut rng), u(&mut rng), u(&mut rng)) * v;
                let vj = Vec3::new(u(&mut rng), u(&mut rng), u(&mut rng)) * v;
                let wi = Vec3::new(u(&mut rng), u(&mut rng), u(&mut rng)) * (100.0 * v);
                let wj = Vec3::new(u(&mut rng), u(&mut rng), u(&mut rng)) * (100.0 * v);
                // Old springs of every size: none, small (sticks), large (slides).
                let scale = [0.0, 1e-9, 1e-5][(round + l) % 3];
                let hist = Vec3::new(u(&mut rng), u(&mut rng), u(&mut rng)) * scale;
                let pair = table.pair(l % 2, (l / 2) % 2);
                for c in 0..3 {
                    b.d[c][l] = d[c];
                    b.vi[c][l] = vi[c];
                    b.vj[c][l] = vj[c];
                    b.wi[c][l] = wi[c];
                    b.wj[c][l] = wj[c];
                    b.hist[c][l] = hist[c];
                }
                b.dist2[l] = d.norm_squared();
                (b.ri[l], b.rj[l], b.mi[l], b.mj[l]) = (ri, rj, mi, mj);
                b.set_pair(l, pair, damped);
                // The scalar law, as the pair pass feeds it.
                let dist = d.norm_squared().sqrt();
                let nrm = d / dist;
                let delta = ri + rj - dist;
                let (li, lj) = (ri - 0.5 * delta, rj - 0.5 * delta);
                let input = ContactInput {
                    normal: nrm,
                    overlap: delta,
                    relative_velocity: (vi - wi.cross(&nrm) * li) - (vj + wj.cross(&nrm) * lj),
                    relative_omega: wi - wj,
                    r_star: ri * rj / (ri + rj),
                    m_star: mi * mj / (mi + mj),
                    i_star: 0.0,
                    dt,
                };
                let mut h = hist;
                let o = law.evaluate(pair, &input, &mut h);
                let arm = nrm.cross(&o.tangential_force);
                if o.tangential_force.norm()
                    >= 0.999_999 * pair.sliding_friction * (o.force - o.tangential_force).norm()
                {
                    slid += 1;
                } else {
                    stuck += 1;
                }
                want.push((
                    o.force,
                    -arm * li + o.rolling_torque,
                    -arm * lj - o.rolling_torque,
                    h,
                ));
            }
            let mut b2 = b;
            evaluate(&mut b, ratio, dt);
            lanes(&mut b2, ratio, dt);
            let close = |got: Vec3, want: Vec3, what: &str, l: usize| {
                let tol = 1e-12 * want.norm() + 1e-300;
                assert!(
                    (got - want).norm() <= tol,
                    "{what}, lane {l}: {got:?} against {want:?}"
                );
            };
            let get = |v: &[[f64; LANES]; 3], l: usize| Vec3::new(v[0][l], v[1][l], v[2][l]);
            for (l, (f, ti, tj, h)) in want.iter().enumerate() {
                close(get(&b.force, l), *f, "force", l);
                close(get(&b.torque_i, l), *ti, "torque i", l);
                close(get(&b.torque_j, l), *tj, "torque j", l);
                close(get(&b.hist, l), *h, "spring", l);
                for c in 0..3 {
                    assert_eq!(b.force[c][l].to_bits(), b2.force[c][l].to_bits());
                    assert_eq!(b.torque_i[c][l].to_bits(), b2.torque_i[c][l].to_bits());
                    assert_eq!(b.torque_j[c][l].to_bits(), b2.torque_j[c][l].to_bits());
                    assert_eq!(b.hist[c][l].to_bits(), b2.hist[c][l].to_bits());
                }
            }
        }
        assert!(
            slid > 50 && stuck > 50,
            "both regimes covered: {slid} sliding, {stuck} sticking"
        );
    }
}
