//! Normal damping that gives a chosen restitution e.
//!
//! - **Tsuji** (Tsuji, Tanaka & Ishida 1992, Powder Technol. 71:239, eq. 12): for Hertz,
//!   F_d = −α(e) √(m* k_n) δ^{1/4} v_n with k_n = (4/3) E* √R*. With δ = L x and
//!   t = T τ, L/T = v₀, T = √(m*/k_n) L^{−1/4}, the impact obeys the parameter-free
//!   oscillator x″ = −x^{3/2} − α x^{1/4} x′, x(0) = 0, x′(0) = 1, so e depends on α only.
//!   This module integrates that ODE (classical RK4, step 5·10⁻⁵, end point located by
//!   linear interpolation; ≈ 5 ms an integration in a release build) and inverts e(α)
//!   by a 40-step bisection, whose decisions an Illinois regula falsi makes for all but
//!   a few midpoints, so a solve costs about ten integrations (≈ 50 ms): the *exact* α,
//!   not the common √5 |ln e|/√(π² + ln² e) approximation. Because the total normal force
//!   is clipped at zero (no attraction), the contact ends when the force vanishes, and α
//!   is solved for that (the "noattr" column of `tests/data/dem_damping_vs_restitution.csv`
//!   in this crate).
//! - **Linear dashpot** for the linear spring: F_d = −2ζ √(m* k) v_n. The textbook
//!   ζ = −ln e / √(π² + ln² e) ([`linear_zeta`]) is exact only for the *unclipped*
//!   oscillator; with the force clipped at zero the contact ends early and e comes out
//!   higher (0.397 for a chosen 0.3, 0.632 for 0.6). As for Tsuji, ζ is therefore solved
//!   for the clipped oscillator x″ = −x − 2ζ x′ ([`linear_restitution`],
//!   [`linear_zeta_noattr`]), which is what the contact law uses.
//!
//! Units: α, ζ dimensionless; the force is in N.

use crate::DemError;

/// The normal damping sub-model.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DampingModel {
    /// No damping (e = 1 whatever the materials say).
    None,
    /// Tsuji et al. (1992) Hertzian dashpot with exact α(e).
    Tsuji,
    /// Linear viscous dashpot with ζ(e), for the linear spring.
    LinearViscous,
}

/// Keywords accepted by [`DampingModel::from_keyword`].
pub const DAMPING_KEYWORDS: &str = "none, tsuji, linear";

impl DampingModel {
    /// Builds the model from its keyword.
    pub fn from_keyword(keyword: &str) -> Result<DampingModel, DemError> {
        match keyword {
            "none" => Ok(DampingModel::None),
            "tsuji" => Ok(DampingModel::Tsuji),
            "linear" => Ok(DampingModel::LinearViscous),
            _ => Err(DemError::UnknownKeyword {
                kind: "damping",
                keyword: keyword.into(),
                expected: DAMPING_KEYWORDS,
            }),
        }
    }

    /// The coefficient (α or ζ) that gives restitution `e` ∈ (0, 1].
    pub fn coefficient(&self, e: f64) -> Result<f64, DemError> {
        if !(e > 0.0 && e <= 1.0) {
            return Err(DemError::InvalidParameter {
                name: "restitution",
                value: e,
                reason: "must be in (0, 1]",
            });
        }
        Ok(match self {
            DampingModel::None => 0.0,
            DampingModel::Tsuji => tsuji_alpha(e),
            DampingModel::LinearViscous => linear_zeta_noattr(e),
        })
    }

    /// Damping coefficient c (N s/m) so that F_d = c δ̇ (δ̇ > 0 approaching):
    /// α √(m* k) δ^{1/4} (Tsuji) or 2ζ √(m* k) (linear); `k` is the normal stiffness
    /// constant of [`crate::contact::NormalModel::stiffness`].
    #[inline]
    pub fn dashpot(&self, coefficient: f64, m_star: f64, k: f64, delta: f64) -> f64 {
        match self {
            DampingModel::None => 0.0,
            DampingModel::Tsuji => coefficient * (m_star * k).sqrt() * delta.max(0.0).sqrt().sqrt(),
            DampingModel::LinearViscous => 2.0 * coefficient * (m_star * k).sqrt(),
        }
    }
}

/// ζ(e) = −ln e / √(π² + ln² e) of the linear spring–dashpot.
pub fn linear_zeta(e: f64) -> f64 {
    let l = e.ln();
    -l / (std::f64::consts::PI.powi(2) + l * l).sqrt()
}

/// Restitution of the dimensionless Tsuji oscillator x″ = −x^{3/2} − α x^{1/4} x′ with the
/// force clipped at zero: the exit speed over the entry speed.
pub fn tsuji_restitution(alpha: f64) -> f64 {
    // Force of the dimensionless oscillator (unclipped).
    clipped_restitution(|x: f64, v: f64| {
        let xp = x.max(0.0);
        -(xp * xp.sqrt()) - alpha * xp.sqrt().sqrt() * v
    })
}

/// Restitution of the dimensionless linear spring–dashpot x″ = −x − 2ζ x′ (x(0) = 0,
/// x′(0) = 1, time in units of √(m*/k)) with the force clipped at zero.
pub fn linear_restitution(zeta: f64) -> f64 {
    clipped_restitution(|x: f64, v: f64| -x.max(0.0) - 2.0 * zeta * v)
}

/// The ζ that gives restitution `e` ∈ (0, 1] with the force clipped at zero, by
/// bisection on [`linear_restitution`] (monotone decreasing in ζ).
pub fn linear_zeta_noattr(e: f64) -> f64 {
    bisect_decreasing(e, linear_restitution)
}

/// Integrates x″ = acc(x, x′) from x = 0, x′ = 1 until the (unclipped) force turns
/// non-negative while separating, or the overlap closes; returns the exit speed.
fn clipped_restitution(acc: impl Fn(f64, f64) -> f64) -> f64 {
    let h = 5e-5;
    let (mut x, mut v) = (0.0f64, 1.0f64);
    let mut f_prev = acc(x, v);
    // The contact lasts about 3.2 time units; 10⁶ steps is a generous bound.
    for _ in 0..1_000_000 {
        let (k1x, k1v) = (v, acc(x, v));
        let (k2x, k2v) = (v + 0.5 * h * k1v, acc(x + 0.5 * h * k1x, v + 0.5 * h * k1v));
        let (k3x, k3v) = (v + 0.5 * h * k2v, acc(x + 0.5 * h * k2x, v + 0.5 * h * k2v));
        let (k4x, k4v) = (v + h * k3v, acc(x + h * k3x, v + h * k3v));
        let xn = x + h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
        let vn = v + h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        let f = acc(xn, vn);
        if vn < 0.0 && (f >= 0.0 || xn <= 0.0) {
            // The contact ended inside this step: the force changed sign (clipping) or
            // the overlap closed. Interpolate the exit speed linearly.
            let s = if f >= 0.0 && f_prev < 0.0 {
                -f_prev / (f - f_prev)
            } else if xn <= 0.0 && x > 0.0 {
                x / (x - xn)
            } else {
                1.0
            };
            return -(v + s * (vn - v));
        }
        x = xn;
        v = vn;
        f_prev = f;
    }
    0.0
}

/// The exact Tsuji α for restitution `e` ∈ (0, 1], by bisection on [`tsuji_restitution`]
/// (monotone decreasing in α).
pub fn tsuji_alpha(e: f64) -> f64 {
    bisect_decreasing(e, tsuji_restitution)
}

/// Bisection steps on the bracket: the result lies within 2⁻⁴¹ of the bracket's width
/// (4.5·10⁻¹³ for [0, 1]) of the root of the computed e(c).
const BISECTION_STEPS: usize = 40;

/// The coefficient c ≥ 0 with `restitution(c)` = `e`, for a restitution decreasing in c.
///
/// The result is defined as that of [`BISECTION_STEPS`] bisection steps on the bracket
/// [2^(k−1), 2^k] (or [0, 1]) that holds the root: the midpoint of the last interval.
/// Each bisection step only needs the sign of `restitution(mid) − e`, so an
/// Illinois regula falsi (Dowell & Jarratt 1971, BIT 11:168) first closes a bracket
/// [a, b] round the root, with `restitution(a) > e ≥ restitution(b)`, in about 10
/// integrations; the bisection steps are then replayed, deciding every midpoint outside
/// (a, b) from the bracket (e(c) decreases) and integrating only those inside it. The
/// decisions, hence the result, are those of the plain bisection bit for bit wherever the
/// computed e(c) is monotone, at about a quarter of its 40 integrations (a test compares
/// the two).
fn bisect_decreasing(e: f64, restitution: fn(f64) -> f64) -> f64 {
    if e >= 1.0 {
        return 0.0;
    }
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    // e(0) = 1: the undamped oscillator rebounds at its entry speed.
    let (mut f_lo, mut f_hi) = (1.0, restitution(hi));
    while f_hi > e && hi < 1e3 {
        (lo, f_lo) = (hi, f_hi);
        hi *= 2.0;
        f_hi = restitution(hi);
    }
    // Narrower than the last bisection interval, the bracket leaves at most a couple of
    // midpoints to integrate.
    let resolution = (hi - lo) * 0.5f64.powi(BISECTION_STEPS as i32 + 1);
    let (mut a, mut b) =
        illinois_bracket(e, restitution, (lo, f_lo - e), (hi, f_hi - e), resolution);
    for _ in 0..BISECTION_STEPS {
        let mid = 0.5 * (lo + hi);
        let above = if mid <= a {
            true
        } else if mid >= b {
            false
        } else {
            let above = restitution(mid) > e;
            if above {
                a = mid;
            } else {
                b = mid;
            }
            above
        };
        if above {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Narrows the bracket (a, b) of e(c) = `e`, given the residuals e(a) − e > 0 ≥
/// e(b) − e (`ga`, `gb`), by the Illinois variant of regula falsi, which halves the
/// residual of an end point kept twice in a row and so converges superlinearly (order
/// ≈ 1.44) without stalling; stops once the bracket is narrower than `width` or after 30
/// integrations, and returns the narrowed (a, b), still with e(a) > e ≥ e(b).
fn illinois_bracket(
    e: f64,
    restitution: fn(f64) -> f64,
    (mut a, mut ga): (f64, f64),
    (mut b, mut gb): (f64, f64),
    width: f64,
) -> (f64, f64) {
    // Which end the last step moved: 1 for a, −1 for b.
    let mut side = 0i8;
    for _ in 0..30 {
        if b - a <= width {
            break;
        }
        let mut c = b - gb * (b - a) / (gb - ga);
        if !(c > a && c < b) {
            c = 0.5 * (a + b);
        }
        let gc = restitution(c) - e;
        if gc > 0.0 {
            (a, ga) = (c, gc);
            if side == 1 {
                gb *= 0.5;
            }
            side = 1;
        } else {
            (b, gb) = (c, gc);
            if side == -1 {
                ga *= 0.5;
            }
            side = -1;
        }
    }
    (a, b)
}
