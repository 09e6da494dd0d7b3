//! sluice-dem and sluice-mesh used from a project of its own, through their public APIs.
//!
//! 1. An oblique impact sweep: an aluminium-oxide sphere (Chung & Ooi 2011, *Granular
//!    Matter* 13:643, Test 4: R = 2.5 mm, |v| = 3.9 m/s, μ = 0.092, e = 0.98) hits a rigid
//!    plane at incident angles 0–85° from the normal; the rebound angle of its centre,
//!    its tangential restitution and its spin are printed against the rigid-body Coulomb
//!    theory (Maw, Barber & Fawcett 1976, *Wear* 38:101; Thornton, Cummins & Cleary
//!    2013, *Powder Technology* 233:30): above tan θ* = (7/2) μ (1 + e) the contact slides
//!    throughout, v_t' = v_t − μ (1 + e) v_n and ω R = (5/2) μ (1 + e) v_n; below it,
//!    sliding stops and rigid theory gives v_t' = ω R = (5/7) v_t, which Mindlin's
//!    tangential compliance changes (the sphere rebounds with some of its tangential
//!    spring), so only the sliding angles are held to theory, within 2 %.
//! 2. A sluice-mesh grid and the exact sphere–cell overlap volumes of a sphere that
//!    straddles cell faces, summed against 4/3 π r³.
//!
//! `cargo run --release --manifest-path examples/library-use/Cargo.toml`; exits with an
//! error when a figure leaves its window.

use sluice_dem::{
    ContactLaw, DemError, Material, MaterialTable, ParticleSpec, SubCycling, Vec3, Wall, World,
    WorldParams,
};
use sluice_mesh::Grid;
use std::time::Instant;

/// The rigid-body theory's table (`validation/oblique_impact_rigid_body_theory.csv` of the
/// sluice repository, a copy kept with sluice-dem's tests).
const THEORY: &str =
    include_str!("../../../crates/dem/tests/data/oblique_impact_rigid_body_theory.csv");

const RADIUS: f64 = 2.5e-3;
const SPEED: f64 = 3.9;
const FRICTION: f64 = 0.092;
const RESTITUTION: f64 = 0.98;

/// The DEM's rebound of one impact at `theta_deg` from the normal.
struct Rebound {
    /// Tangential restitution v_t'/v_t of the centre (1).
    tangential_restitution: f64,
    /// Spin about the axis normal to the plane of incidence (rad/s).
    spin: f64,
    /// Rebound angle of the centre from the normal (deg).
    angle_deg: f64,
}

/// One row of the theory table.
struct Theory {
    angle_deg: f64,
    sliding: bool,
    tangential_restitution: f64,
    spin: f64,
    rebound_deg: f64,
}

fn theory_rows() -> Result<Vec<Theory>, String> {
    let mut rows = Vec::new();
    for line in THEORY
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .skip(1)
    {
        let f: Vec<&str> = line.split(',').map(str::trim).collect();
        let num = |k: usize| -> Result<f64, String> {
            f.get(k)
                .ok_or(format!("short row `{line}`"))?
                .parse()
                .map_err(|e| format!("`{line}`: {e}"))
        };
        rows.push(Theory {
            angle_deg: num(0)?,
            sliding: f.get(1) == Some(&"sliding"),
            tangential_restitution: num(2)?,
            spin: num(3)?,
            rebound_deg: num(4)?,
        });
    }
    Ok(rows)
}

/// The material table of the sweep, built once: each world gets a clone, which keeps the
/// damping coefficient solved for e = 0.98 (solving it is the costly part of a table).
fn materials(law: &ContactLaw) -> Result<MaterialTable, DemError> {
    let alumina = Material {
        youngs_modulus: 3.8e11,
        poisson_ratio: 0.23,
        density: 4000.0,
        restitution: RESTITUTION,
        sliding_friction: FRICTION,
        rolling_friction: 0.0,
    };
    let rigid = Material {
        youngs_modulus: f64::INFINITY,
        ..alumina
    };
    MaterialTable::for_law(vec![alumina, rigid], law)
}

fn impact(table: &MaterialTable, law: ContactLaw, theta_deg: f64) -> Result<Rebound, DemError> {
    let params = WorldParams {
        gravity: Vec3::zeros(),
        ..WorldParams::default()
    };
    let mut world = World::new(table.clone(), law, params)?;
    world.add_wall(Wall::plane(Vec3::zeros(), Vec3::z(), 1)?)?;
    let th = theta_deg.to_radians();
    let v_in = Vec3::new(SPEED * th.sin(), 0.0, -SPEED * th.cos());
    let start = Vec3::new(0.0, 0.0, RADIUS + 1e-7);
    let id = world.add_particle(ParticleSpec::at_rest(start, RADIUS, 0).with_velocity(v_in))?;
    // The impact speed is 3.9 m/s, not the policy's default 1 m/s; 400 steps a contact
    // resolve the tangential spring's reversal at the steeper angles.
    let mut policy = world.params().time_step;
    policy.max_impact_speed = SPEED;
    policy.contact_fraction = 1.0 / 400.0;
    world.set_time_step_policy(policy)?;
    let dt = world.step_limits().stable;
    world.set_time_step(dt, SubCycling::Refuse)?;
    // Step until the sphere has touched the plane and left it again.
    let mut touched = false;
    for _ in 0..20_000 {
        world.step()?;
        let touching = world.wall_contacts()[0].count > 0;
        touched |= touching;
        if touched && !touching {
            break;
        }
    }
    let p = world.particles();
    let i = p.index_of(id).expect("no particle is removed");
    let (v, omega) = (p.velocities()[i], p.angular_velocities()[i]);
    Ok(Rebound {
        tangential_restitution: if v_in.x != 0.0 {
            v.x / v_in.x
        } else {
            f64::NAN
        },
        spin: omega.y,
        angle_deg: (v.x / v.z).atan().to_degrees(),
    })
}

/// The oblique sweep; returns how many sliding angles left the 2 % window.
fn sweep() -> Result<usize, String> {
    let law = ContactLaw::hertz_mindlin();
    let t = Instant::now();
    let table = materials(&law).map_err(|e| e.to_string())?;
    println!(
        "material table (α solved for e = {RESTITUTION}): {:.0} ms",
        t.elapsed().as_secs_f64() * 1e3
    );
    let theta_star = (3.5 * FRICTION * (1.0 + RESTITUTION)).atan().to_degrees();
    println!("oblique impact, |v| = {SPEED} m/s, transition angle θ* = {theta_star:.2}°");
    println!(
        "  θ (°)  regime   e_t DEM / theory    ω (rad/s) DEM / theory   rebound (°) DEM / theory"
    );
    let t = Instant::now();
    let mut outside = 0;
    for row in theory_rows()? {
        let r = impact(&table, law, row.angle_deg).map_err(|e| e.to_string())?;
        let off = |got: f64, want: f64| (got - want).abs() > 0.02 * want.abs();
        let miss = row.sliding
            && (off(r.tangential_restitution, row.tangential_restitution)
                || off(r.spin, row.spin)
                || off(r.angle_deg, row.rebound_deg));
        outside += usize::from(miss);
        println!(
            "  {:5.1}  {:7}  {:7.4} / {:7.4}   {:8.2} / {:8.2}   {:7.3} / {:7.3}{}",
            row.angle_deg,
            if row.sliding { "sliding" } else { "sticks" },
            r.tangential_restitution,
            row.tangential_restitution,
            r.spin,
            row.spin,
            r.angle_deg,
            row.rebound_deg,
            if miss { "  <- outside 2 %" } else { "" }
        );
    }
    println!("sweep: {:.2} s", t.elapsed().as_secs_f64());
    Ok(outside)
}

/// The overlap volumes of a sphere on a grid sum to its volume; returns the relative
/// error.
fn overlap() -> Result<f64, String> {
    // 1 cm cells; a sphere of radius 1.3 cm centred off the cell corners, so that it
    // straddles cell faces on every axis and most of the cells it touches hold only part
    // of it.
    let grid =
        Grid::from_extent([0.0; 3], [0.1, 0.1, 0.1], [10, 10, 10]).map_err(|e| e.to_string())?;
    let (centre, r) = (sluice_mesh::Vec3::new(0.0512, 0.0487, 0.0503), 0.013);
    let (mut total, mut cells) = (0.0, 0);
    grid.sphere_overlaps(centre, r, |_cell, v| {
        total += v;
        cells += 1;
    })
    .map_err(|e| e.to_string())?;
    let exact = 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
    let rel = (total - exact).abs() / exact;
    println!(
        "sphere–cell overlap: {cells} cells hold {total:.6e} m³ of 4/3 π r³ = {exact:.6e} m³ (relative error {rel:.1e})"
    );
    Ok(rel)
}

fn main() -> Result<(), String> {
    let outside = sweep()?;
    let rel = overlap()?;
    // The overlap volumes are closed-form (Strobl et al. 2016): their sum is the sphere's
    // volume to round-off, 1e-12 leaving room for the sum over the cells.
    if rel > 1e-12 {
        return Err(format!("overlap volumes sum off by {rel:e}"));
    }
    if outside > 0 {
        return Err(format!(
            "{outside} sliding angles outside 2 % of rigid-body theory"
        ));
    }
    Ok(())
}
