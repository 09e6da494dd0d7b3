//! `coupling/wet-restitution`: a 3 mm glass bead falling in a liquid onto the bottom wall,
//! fully coupled (two-way, drag, pressure gradient, added mass), at impact Stokes numbers
//! St = (ρ_p + ½ρ_f) U d/(9μ) of about 5 to 2,400 set by the liquid's viscosity: its
//! rebound over impact speed against the correlation e/e_dry = exp(−35/St) of Legendre,
//! Zenit, Daniel & Guiraud (2006, Chem. Eng. Sci. 61:3543), with the DEM's wet-collision
//! model on (gated for St ≥ 50) and off (reported: the dry contact rebounds at e_dry
//! whatever the liquid, since an unresolved coupling does not resolve the draining film
//! that damps an immersed impact).

use crate::coupling::{bead_world, e, params};
use crate::reference::Table;
use crate::{Case, Chart, Kind, Metric, Mode, Outcome, Series};
use sluice_coupling::drag::SchillerNaumann;
use sluice_coupling::{CouplingParams, UnresolvedCoupler, step_flow};
use sluice_dem::{Material, ParticleSpec, Vec3, Wall, WetCollisions};
use sluice_mesh::{Boundaries, Grid, PatchKind};
use sluice_vof::{FlowModel, FlowParams, Fluid};

/// `validation/wet_restitution_legendre_correlation.csv`: e/e_dry = exp(−35/St) tabulated
/// (Legendre et al. 2006).
const LEGENDRE: &str = include_str!("../../wet_restitution_legendre_correlation.csv");

/// The wet-collision cases.
pub fn cases() -> Vec<Case> {
    vec![Case {
        name: "coupling/wet-restitution",
        description: "a 3 mm glass bead falling onto the floor in liquids of 1.5e-4 to 2.5e-2 Pa s, two-way: rebound over impact speed against Legendre et al. (2006), wet-collision model on and off",
        quick: true,
        run: wet_restitution,
    }]
}

/// Bead diameter (m), the liquid's density (kg/m³).
const D: f64 = 3e-3;
const RHO_F: f64 = 1000.0;

/// The fluid step far from the floor and within half a diameter of it (s): near the
/// floor the step is short so that the speeds read before and after the contact are
/// within 2·10⁻⁵ s of it (gravity and drag change them by < 2·10⁻⁴ m/s there).
const DT_FAR: f64 = 1e-3;
const DT_NEAR: f64 = 2e-5;

/// The speeds of one bounce (m/s) and the Stokes number of the impact.
struct Bounce {
    impact: f64,
    rebound: f64,
    stokes: f64,
}

/// One bead released at rest 4.35 cm above the floor of a closed 3 × 3 × 5.4 cm box of
/// liquid of viscosity `mu` (cells of 2 d), coupled two-way with Schiller–Naumann drag:
/// the speed at the last step before the contact and at the first step after it (zero
/// if the bead has not left the floor 5 ms after touching it).
fn bounce(mu: f64, wet: bool) -> Result<Bounce, String> {
    let cell = 2.0 * D;
    let (nx, nz) = (5, 9);
    let w = nx as f64 * cell;
    let g = Grid::from_extent([0.0; 3], [w, w, nz as f64 * cell], [nx, nx, nz]).map_err(e)?;
    let sides: [PatchKind; 6] = std::array::from_fn(|_| PatchKind::NoSlipWall);
    let b = Boundaries::new(&g, sides, Vec::new()).map_err(e)?;
    let fluid = Fluid {
        density: RHO_F,
        viscosity: mu,
    };
    let fp = FlowParams {
        gravity: [0.0, 0.0, -9.81],
        ..FlowParams::default()
    };
    let mut flow = FlowModel::new(&g, b, fluid, fp).map_err(e)?;
    let glass = Material::glass();
    let mut beads = bead_world(glass, Vec3::new(0.0, 0.0, -9.81))?;
    // A glass floor: the bead–floor pair has e_dry = 0.97.
    beads
        .add_wall(Wall::plane(Vec3::zeros(), Vec3::z(), 0).map_err(e)?)
        .map_err(e)?;
    let r = 0.5 * D;
    let start = Vec3::new(0.5 * w + 0.1 * cell, 0.5 * w - 0.1 * cell, 4.5e-2);
    beads
        .add_particle(ParticleSpec::at_rest(start, r, 0))
        .map_err(e)?;
    let view = sluice_coupling::FluidView {
        flow: &flow,
        liquid_fraction: None,
    };
    let cp = CouplingParams {
        wet_collisions: wet.then(WetCollisions::legendre_2006),
        ..params(Box::new(SchillerNaumann))
    };
    let mut coupler = UnresolvedCoupler::new(cp, view).map_err(e)?;
    let state = |beads: &sluice_dem::World| {
        let p = beads.particles();
        (p.positions()[0].z - r, p.velocities()[0].z)
    };
    let mut impact = None;
    let mut touched_at = None;
    let mut t = 0.0;
    while t < 1.0 {
        let (gap, vz) = state(&beads);
        if touched_at.is_none() && gap > 0.0 && vz < 0.0 {
            impact = Some(-vz);
        }
        let dt = if gap > 0.5 * D { DT_FAR } else { DT_NEAR };
        let dt = dt.min(flow.max_dt().min());
        step_flow(&mut coupler, &mut flow, &mut beads, dt).map_err(e)?;
        t += dt;
        let (gap, vz) = state(&beads);
        if touched_at.is_none() && (gap <= 0.0 || vz >= 0.0) {
            touched_at = Some(t);
        }
        if let (Some(t0), Some(u)) = (touched_at, impact) {
            let rebound = if gap > 0.0 && vz > 0.0 {
                Some(vz)
            } else if t - t0 > 5e-3 {
                Some(0.0)
            } else {
                None
            };
            if let Some(rebound) = rebound {
                let m_eff = WetCollisions::legendre_2006().effective_mass(
                    beads.particles().masses()[0],
                    r,
                    RHO_F,
                );
                return Ok(Bounce {
                    impact: u,
                    rebound,
                    stokes: WetCollisions::stokes(m_eff, r, u, mu),
                });
            }
        }
    }
    Err(format!("μ = {mu} Pa s: the bead did not bounce within 1 s"))
}

/// The (St, e/e_dry) rows of the correlation table.
fn table() -> Result<Vec<(f64, f64)>, String> {
    Table::parse("wet_restitution_legendre_correlation.csv", LEGENDRE)?.points()
}

fn wet_restitution(mode: Mode) -> Result<Outcome, String> {
    let mut out = Outcome::default();
    let model = WetCollisions::legendre_2006();
    let legendre = |st: f64| (-model.beta / st).exp();
    let rows = table()?;
    let worst = rows
        .iter()
        .map(|&(st, ratio)| (ratio - legendre(st)).abs())
        .fold(0.0, f64::max);
    out.metrics.push(
        Metric::new(
            Kind::Reference,
            "correlation table against exp(−35/St)",
            worst,
            "1",
            "validation/wet_restitution_legendre_correlation.csv, tabulated to 5 decimals",
        )
        .upper(5e-6),
    );
    let viscosities: &[f64] = match mode {
        Mode::Quick => &[1.5e-4, 1e-3, 3e-3, 6e-3, 2.5e-2],
        Mode::Full => &[
            1.5e-4, 3e-4, 6e-4, 1e-3, 2e-3, 3e-3, 4.5e-3, 6e-3, 1e-2, 1.5e-2, 2.5e-2,
        ],
    };
    let e_dry = Material::glass().restitution;
    let (mut on, mut off) = (Vec::new(), Vec::new());
    for &mu in viscosities {
        for wet in [true, false] {
            let b = bounce(mu, wet)?;
            let ratio = b.rebound / b.impact / e_dry;
            let st = b.stokes;
            let label = format!(
                "μ = {mu:.1e} Pa s, model {}",
                if wet { "on" } else { "off" }
            );
            out.metrics.push(Metric::info(
                format!("{label}: impact Stokes number"),
                st,
                "1",
                format!(
                    "(ρ_p + ½ρ_f) U d/(9μ) at the measured impact speed U = {:.4} m/s",
                    b.impact
                ),
            ));
            let source = "Legendre et al. (2006): e/e_dry = exp(−35/St)";
            if !wet {
                off.push((st.log10(), ratio));
                out.metrics.push(
                    Metric::info(format!("{label}: e/e_dry"), ratio, "1", source)
                        .reference(legendre(st)),
                );
                continue;
            }
            on.push((st.log10(), ratio));
            let m = Metric::new(
                Kind::Reference,
                format!("{label}: e/e_dry"),
                ratio,
                "1",
                source,
            );
            out.metrics.push(if st >= 50.0 {
                // ±0.1: the scatter of the measured e/e_dry about the correlation in the
                // sphere–wall data it was fitted to (Joseph et al. 2001; Gondret et al.
                // 2002); the DEM reproduces the correlation itself to 2·10⁻⁴
                // (crates/dem/tests/wet_restitution.rs).
                let r = legendre(st);
                m.reference(r).lower(r - 0.1).upper(r + 0.1)
            } else if st < model.critical_stokes {
                // No rebound: the dashpot's 1 % (NO_REBOUND_RESTITUTION) over e_dry, and
                // twice that for the drag and gravity between contact and reading.
                m.reference(0.0).upper(0.02 / e_dry)
            } else {
                Metric::info(m.name, ratio, "1", m.source).reference(legendre(st))
            });
        }
    }
    let mut curve = Vec::new();
    let mut st: f64 = 10.0;
    while st <= 5000.0 {
        curve.push((st.log10(), legendre(st)));
        st *= 1.05;
    }
    out.charts.push(Chart {
        name: "restitution".into(),
        title: "immersed bead–wall rebound: e/e_dry against the impact Stokes number".into(),
        x_label: "log₁₀ St, St = (ρ_p + ½ρ_f) U d/(9μ)".into(),
        y_label: "e/e_dry".into(),
        log: false,
        series: vec![
            Series {
                label: "Legendre et al. 2006, exp(−35/St)".into(),
                points: curve,
                line: true,
            },
            Series {
                label: "correlation table (validation/)".into(),
                points: rows.iter().map(|&(s, r)| (s.log10(), r)).collect(),
                line: false,
            },
            Series {
                label: "coupled, wet collisions on".into(),
                points: on,
                line: false,
            },
            Series {
                label: "coupled, wet collisions off".into(),
                points: off,
                line: false,
            },
        ],
    });
    Ok(out)
}
