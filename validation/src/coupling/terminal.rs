//! Glass beads held in a uniform up-flow of water or air, two-way: the slip speed
//! against Schiller–Naumann's terminal speed, cells of 2 to 5 bead sizes.

use super::*;

/// One bead of diameter `d` (density `rho_p`) held by a uniform up-flow at `speed` in a
/// column of cells `cell`, free-slip sides: the bead's velocity after 8 relaxation
/// times `tau`. Galilean invariance makes `speed − v_p` its settling speed.
#[allow(clippy::too_many_arguments)]
pub(super) fn hover(
    law: Box<dyn DragLaw>,
    fluid: Fluid,
    rho_p: f64,
    d: f64,
    cell: f64,
    speed: f64,
    tau: f64,
) -> Result<f64, String> {
    let (nx, nz) = (5, 24);
    let w = nx as f64 * cell;
    let g = Grid::from_extent([0.0; 3], [w, w, nz as f64 * cell], [nx, nx, nz]).map_err(e)?;
    let b = up_flow_column(
        &g,
        PatchKind::FreeSlipWall,
        TimeFunction::Constant(speed),
        1.0,
    )?;
    let fp = FlowParams {
        gravity: [0.0, 0.0, -9.81],
        ..FlowParams::default()
    };
    let mut flow = FlowModel::new(&g, b, fluid, fp).map_err(e)?;
    // Start from the uniform stream.
    let u0 = sluice_mesh::FaceVelocity::from_fn(&g, |_| Vec3::new(0.0, 0.0, speed));
    flow.set_velocity(&u0).map_err(e)?;
    let mut beads = world(rho_p, Vec3::new(0.0, 0.0, -9.81))?;
    let start = Vec3::new(
        0.5 * w + 0.1 * cell,
        0.5 * w - 0.1 * cell,
        0.5 * nz as f64 * cell,
    );
    beads
        .add_particle(ParticleSpec::at_rest(start, 0.5 * d, 0))
        .map_err(e)?;
    let view = FluidView {
        flow: &flow,
        liquid_fraction: None,
    };
    let mut coupler = UnresolvedCoupler::new(params(law), view).map_err(e)?;
    let dt = (0.4 * cell / speed).min(tau / 20.0);
    let steps = (8.0 * tau / dt).ceil() as usize;
    for _ in 0..steps {
        step_flow(&mut coupler, &mut flow, &mut beads, dt).map_err(e)?;
        let z = beads.particles().positions()[0].z;
        if !(2.0 * cell..(nz as f64 - 3.0) * cell).contains(&z) {
            return Err(format!("the bead left the column's middle at z = {z} m"));
        }
    }
    Ok(beads.particles().velocities()[0].z)
}

pub(super) fn terminal(mode: Mode) -> Result<Outcome, String> {
    let mut out = Outcome::default();
    let table = terminal_table()?;
    let wanted: &[&str] = match mode {
        Mode::Quick => &["glass_2.0mm_water"],
        Mode::Full => &[
            "glass_1.0mm_water",
            "glass_2.0mm_water",
            "glass_2.7mm_water",
            "glass_0.5mm_air",
            "glass_2.5mm_air",
        ],
    };
    let cells: &[f64] = match mode {
        Mode::Quick => &[3.0],
        Mode::Full => &[2.0, 3.0, 5.0],
    };
    for row in table.rows().iter().filter(|r| wanted.contains(&r[0])) {
        let num = |i: usize| table.number(row, i);
        let (d, rho_p, rho_f, mu, u_t) = (num(1)?, num(2)?, num(3)?, num(4)?, num(6)?);
        let fluid = Fluid {
            density: rho_f,
            viscosity: mu,
        };
        let input = DragInput {
            void_fraction: 1.0,
            density: rho_f,
            viscosity: mu,
            diameter: d,
            slip: u_t,
        };
        // Relaxation time at the terminal state, (m + m_a)/c.
        let vp = std::f64::consts::PI / 6.0 * d.powi(3);
        let tau = (rho_p + 0.5 * rho_f) * vp / SchillerNaumann.coefficient(&input);
        for &c in cells {
            let laws: [Box<dyn DragLaw>; 3] = [
                Box::new(SchillerNaumann),
                Box::new(DuPlessisMasliyahWenYu),
                Box::new(DuPlessisMasliyah),
            ];
            for law in laws {
                let name = law.name();
                let single =
                    terminal_velocity(law.as_ref(), rho_p, 9.81, DragInput { slip: 0.0, ..input });
                let v = hover(law, fluid, rho_p, d, c * d, u_t, tau)?;
                let settling = u_t - v;
                let label = format!("{}, cells {c} d, {name}", row[0]);
                let rel = settling / u_t - 1.0;
                let m = Metric::new(
                    Kind::Reference,
                    format!("{label}: settling speed error"),
                    rel,
                    "1",
                    "Schiller–Naumann terminal velocity (validation/single_particle_terminal_velocity_and_umf.csv)",
                )
                .reference(0.0);
                out.metrics.push(if name == "DuPlessisMasliyah" {
                    // The porous-media law's known error for a lone bead, reported.
                    Metric::info(
                        format!("{label}: settling speed error (its own ε → 1 speed {:.4} m/s)", single),
                        rel,
                        "1",
                        "Du Plessis–Masliyah against Schiller–Naumann (DESIGN.md: a known weakness)",
                    )
                } else {
                    // 3 %: the blend's ε^−2.65 at the bead's own cell ε (0.935 at 2 d)
                    // slows it ≈ 1.5 %, and the two-way self-induced slip of a cell's
                    // fluid dragged along adds up to ≈ 0.25 % (tests/coupled.rs).
                    m.lower(-0.03).upper(0.03)
                });
            }
        }
    }
    Ok(out)
}
