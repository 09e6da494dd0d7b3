//! The state of a [`World`] that its next steps read, saved and restored as named arrays
//! ([`WorldState`]), so that a run stopped and continued from a checkpoint takes, bit
//! for bit, the steps it would have taken.
//!
//! A step reads more than the particles' positions and velocities: the opening half kick
//! uses the forces of the last sub-step; the force pass adds the pair forces in the
//! order of the storage and of the contact list, and the storage is re-sorted by cell
//! every `resort_interval` Verlet builds, when the skin tests say so; the tangential
//! springs of particle and wall contacts (and, with the wet-collision model, the damping
//! each contact took when it started) carry the contact history; the fluid terms,
//! external forces and surrounding fluid a coupling set are held; the step size and its
//! sub-steps, the clock.
//! A [`WorldState`] holds all of it, in storage order: the ids, the kinematics and
//! forces, the fluid terms and drag impulse, the Verlet and contact rows with their
//! springs and the skin tests' reference positions, drift and build counts, the wall
//! lists with their springs, the walls' displacement and velocity, and the clock. What
//! a scene fixes (materials, radii, masses, the contact law, the wall shapes, the
//! settings) is not saved: [`World::restore_state`] takes a world built from the same
//! scene and checks that its particles (by id, radius and material) and walls are those
//! of the state. The wet-collision model's parameters are saved when it is on, and
//! switched on in a restored world that does not have it yet (a coupling switches it
//! on at its first step, so a world built anew for a restart has it off).

use std::collections::BTreeMap;

use super::World;
use crate::contact::wet::{CoefficientTable, WetModel};
use crate::neighbour::{Bookkeeping, ContactList, NeighbourList};
use crate::timestep::SubCycling;
use crate::walls::WallLists;
use crate::{DemError, Vec3, WetCollisions};

/// The version of the arrays a [`WorldState`] holds (raised when their meaning changes).
pub const WORLD_STATE_FORMAT: u64 = 1;

/// The dynamic state of a [`World`] as named arrays of reals and of unsigned integers
/// (module docs); the bits of every real are kept, and no name is used by both kinds.
/// Filled by [`World::save_state`], read by [`World::restore_state`]; a writer copies
/// the arrays as they are.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct WorldState {
    reals: BTreeMap<String, Vec<f64>>,
    integers: BTreeMap<String, Vec<u64>>,
}

impl WorldState {
    /// An empty state, to be filled with [`WorldState::set_reals`] and
    /// [`WorldState::set_integers`] (by a reader of a saved file).
    pub fn new() -> WorldState {
        WorldState::default()
    }

    /// The arrays of reals, by name.
    pub fn reals(&self) -> impl Iterator<Item = (&str, &[f64])> {
        self.reals.iter().map(|(k, v)| (k.as_str(), v.as_slice()))
    }

    /// The arrays of integers, by name.
    pub fn integers(&self) -> impl Iterator<Item = (&str, &[u64])> {
        self.integers
            .iter()
            .map(|(k, v)| (k.as_str(), v.as_slice()))
    }

    /// Sets the array of reals `name`.
    pub fn set_reals(&mut self, name: &str, values: Vec<f64>) {
        self.reals.insert(name.into(), values);
    }

    /// Sets the array of integers `name`.
    pub fn set_integers(&mut self, name: &str, values: Vec<u64>) {
        self.integers.insert(name.into(), values);
    }

    /// The number of particles the state holds (`None` if it holds no ids).
    pub fn particle_count(&self) -> Option<usize> {
        self.integers.get("id").map(Vec::len)
    }

    fn real(&self, name: &str, len: Option<usize>) -> Result<&[f64], DemError> {
        let v = self
            .reals
            .get(name)
            .ok_or_else(|| mismatch(format!("no array '{name}'")))?;
        check_len(name, v.len(), len)?;
        Ok(v)
    }

    fn integer(&self, name: &str, len: Option<usize>) -> Result<&[u64], DemError> {
        let v = self
            .integers
            .get(name)
            .ok_or_else(|| mismatch(format!("no array '{name}'")))?;
        check_len(name, v.len(), len)?;
        Ok(v)
    }

    fn vectors(&self, name: &str, len: Option<usize>) -> Result<Vec<Vec3>, DemError> {
        let v = self.real(name, len.map(|n| 3 * n))?;
        if v.len() % 3 != 0 {
            return Err(mismatch(format!(
                "'{name}' holds {} reals, not a whole number of vectors",
                v.len()
            )));
        }
        Ok(v.chunks_exact(3)
            .map(|c| Vec3::new(c[0], c[1], c[2]))
            .collect())
    }

    fn set_vectors(&mut self, name: &str, v: &[Vec3]) {
        self.set_reals(name, v.iter().flat_map(|x| [x.x, x.y, x.z]).collect());
    }

    fn set_u32(&mut self, name: &str, v: &[u32]) {
        self.set_integers(name, v.iter().map(|&x| u64::from(x)).collect());
    }

    /// Compressed rows `(offsets, entries)` named `name.offsets` and `name.<entries>`:
    /// either empty (never built) or `rows + 1` offsets from 0, non-decreasing, ending at
    /// the entry count, with every entry below `bound`.
    fn rows(
        &self,
        name: &str,
        entries: &str,
        rows: usize,
        bound: usize,
    ) -> Result<(Vec<u32>, Vec<u32>), DemError> {
        let offsets = self.integer(&format!("{name}.offsets"), None)?;
        let list = self.integer(&format!("{name}.{entries}"), None)?;
        let bad = |what: &str| mismatch(format!("'{name}': {what}"));
        if offsets.is_empty() && list.is_empty() {
            return Ok((Vec::new(), Vec::new()));
        }
        if offsets.len() != rows + 1 {
            return Err(bad(&format!("{} offsets for {rows} rows", offsets.len())));
        }
        if offsets[0] != 0
            || offsets.windows(2).any(|w| w[1] < w[0])
            || offsets[rows] as usize != list.len()
        {
            return Err(bad("offsets are not the rows of its entries"));
        }
        if list.iter().any(|&j| j as usize >= bound) {
            return Err(bad(&format!("an entry is not below {bound}")));
        }
        let narrow = |v: &[u64]| v.iter().map(|&x| x as u32).collect::<Vec<u32>>();
        Ok((narrow(offsets), narrow(list)))
    }
}

fn mismatch(reason: String) -> DemError {
    DemError::StateMismatch(reason)
}

fn check_len(name: &str, got: usize, want: Option<usize>) -> Result<(), DemError> {
    match want {
        Some(n) if n != got => Err(mismatch(format!(
            "'{name}' has {got} entries; expected {n}"
        ))),
        _ => Ok(()),
    }
}

/// The wet damping slots `name` of `entries` contacts: one a contact, or none without
/// the wet model.
fn wet_slots(state: &WorldState, name: &str, entries: usize) -> Result<Vec<f64>, DemError> {
    let v = state.real(name, None)?;
    if !v.is_empty() && v.len() != entries {
        return Err(mismatch(format!(
            "'{name}' has {} entries; expected {entries} or none",
            v.len()
        )));
    }
    Ok(v.to_vec())
}

fn flag(b: bool) -> u64 {
    u64::from(b)
}

impl World {
    /// The state the next steps read (module docs), for a checkpoint.
    pub fn save_state(&self) -> WorldState {
        let mut s = WorldState::new();
        let p = &self.particles;
        s.set_integers("format", vec![WORLD_STATE_FORMAT]);
        s.set_integers(
            "counters",
            vec![
                self.step,
                self.substeps as u64,
                self.last_substeps as u64,
                flag(self.sub_cycling == SubCycling::Allow),
                flag(self.needs_init),
                flag(p.external),
                flag(p.fluid),
                flag(p.wet),
            ],
        );
        s.set_reals("clock", vec![self.time, self.dt]);
        s.set_integers("id", p.id.clone());
        s.set_u32("material", &p.material);
        s.set_reals("radius", p.radius.clone());
        for (name, v) in [
            ("position", &p.position),
            ("velocity", &p.velocity),
            ("angular_velocity", &p.omega),
            ("force", &p.force),
            ("torque", &p.torque),
            ("external_force", &p.ext_force),
            ("external_torque", &p.ext_torque),
        ] {
            s.set_vectors(name, v);
        }
        if p.fluid {
            s.set_reals("drag", p.drag.clone());
            s.set_reals("added_mass", p.added_mass.clone());
            s.set_vectors("fluid_velocity", &p.fluid_velocity);
            s.set_vectors("fluid_impulse", &p.fluid_impulse);
        }
        let nl = &self.nlist;
        let b = nl.bookkeeping();
        s.set_u32("list.offsets", &nl.offsets);
        s.set_u32("list.partner", &nl.partner);
        s.set_integers("list.builds", vec![b.builds, b.contact_builds]);
        s.set_reals(
            "list.skins",
            vec![b.skin, b.contact_skin, b.ref_margin, b.drift],
        );
        s.set_reals(
            "list.reference",
            b.ref_pos.iter().flat_map(|r| r.map(f64::from)).collect(),
        );
        s.set_u32("contacts.offsets", &nl.contacts.offsets);
        s.set_u32("contacts.partner", &nl.contacts.partner);
        s.set_vectors("contacts.spring", &nl.contacts.spring);
        s.set_reals("contacts.wet", nl.contacts.wet.clone());
        s.set_u32("walls.offsets", &self.wlists.offsets);
        s.set_u32("walls.wall", &self.wlists.wall);
        s.set_vectors("walls.history", &self.wlists.history);
        s.set_reals("walls.wet", self.wlists.wet.clone());
        if p.wet {
            s.set_reals("fluid_viscosity", p.fluid_viscosity.clone());
            s.set_reals("fluid_density", p.fluid_density.clone());
        }
        let disp: Vec<Vec3> = self.walls.iter().map(|w| w.displacement).collect();
        let vel: Vec<Vec3> = self.walls.iter().map(|w| w.velocity).collect();
        s.set_vectors("wall.displacement", &disp);
        s.set_vectors("wall.velocity", &vel);
        s.set_vectors("wall.displacement_at_build", &self.wall_disp_at_build);
        if let Some(ids) = &self.ids_at_build {
            s.set_integers("ids_at_build", ids.clone());
        }
        if let Some(w) = &self.wet {
            let p = &w.params;
            s.set_reals(
                "wet_model",
                vec![p.beta, p.critical_stokes, p.added_mass_coefficient],
            );
        }
        s
    }

    /// Continues from `state`, saved by [`World::save_state`] from a world built the same
    /// way (the same materials, contact law, walls, settings and particles): the steps
    /// that follow are those the saved world would have taken, bit for bit. Errors,
    /// leaving the world unchanged, on a state of another format, another particle set
    /// (count, or an id with another radius or material), another number of walls, or
    /// arrays that do not fit together.
    pub fn restore_state(&mut self, state: &WorldState) -> Result<(), DemError> {
        let format = state.integer("format", Some(1))?[0];
        if format != WORLD_STATE_FORMAT {
            return Err(mismatch(format!(
                "format {format}; this sluice-dem reads format {WORLD_STATE_FORMAT}"
            )));
        }
        let p = &self.particles;
        let n = p.len();
        let ids = state.integer("id", None)?;
        if ids.len() != n {
            return Err(mismatch(format!(
                "saved with {} particles; this world has {n}",
                ids.len()
            )));
        }
        let radius = state.real("radius", Some(n))?;
        let material = state.integer("material", Some(n))?;
        let mut order = Vec::with_capacity(n);
        let mut seen = vec![false; n];
        for (k, &id) in ids.iter().enumerate() {
            let i = p
                .index_of(id)
                .filter(|&i| !seen[i])
                .ok_or_else(|| mismatch(format!("particle {id} is not one of this world's")))?;
            seen[i] = true;
            if p.radius[i].to_bits() != radius[k].to_bits()
                || u64::from(p.material[i]) != material[k]
            {
                return Err(mismatch(format!(
                    "particle {id} was saved with radius {} m and material {}; this world has {} m and {}",
                    radius[k], material[k], p.radius[i], p.material[i]
                )));
            }
            order.push(i as u32);
        }
        let nw = self.walls.len();
        let saved_walls = state.real("wall.velocity", None)?.len() / 3;
        if saved_walls != nw {
            return Err(mismatch(format!(
                "saved with {saved_walls} walls; this world has {nw}"
            )));
        }
        let counters = state.integer("counters", Some(8))?;
        let times = state.real("clock", Some(2))?;
        let (external, fluid, wet) = (counters[5] != 0, counters[6] != 0, counters[7] != 0);
        let kin: Vec<Vec<Vec3>> = [
            "position",
            "velocity",
            "angular_velocity",
            "force",
            "torque",
            "external_force",
            "external_torque",
        ]
        .iter()
        .map(|name| state.vectors(name, Some(n)))
        .collect::<Result<_, _>>()?;
        let fluid_terms = if fluid {
            Some((
                state.real("drag", Some(n))?.to_vec(),
                state.real("added_mass", Some(n))?.to_vec(),
                state.vectors("fluid_velocity", Some(n))?,
                state.vectors("fluid_impulse", Some(n))?,
            ))
        } else {
            None
        };
        let wet_fluid = if wet {
            Some((
                state.real("fluid_viscosity", Some(n))?.to_vec(),
                state.real("fluid_density", Some(n))?.to_vec(),
            ))
        } else {
            None
        };
        let (offsets, partner) = state.rows("list", "partner", n, n)?;
        let (c_offsets, c_partner) = state.rows("contacts", "partner", n, n)?;
        let spring = state.vectors("contacts.spring", Some(c_partner.len()))?;
        let contact_wet = wet_slots(state, "contacts.wet", c_partner.len())?;
        let (w_offsets, w_wall) = state.rows("walls", "wall", n, nw)?;
        let history = state.vectors("walls.history", Some(w_wall.len()))?;
        let wall_wet = wet_slots(state, "walls.wet", w_wall.len())?;
        let builds = state.integer("list.builds", Some(2))?;
        let skins = state.real("list.skins", Some(4))?;
        let reference = state.real("list.reference", None)?;
        if reference.len() != 3 * n && !reference.is_empty() {
            return Err(mismatch(format!(
                "'list.reference' has {} entries; expected {} or none",
                reference.len(),
                3 * n
            )));
        }
        let displacement = state.vectors("wall.displacement", Some(nw))?;
        let wall_velocity = state.vectors("wall.velocity", Some(nw))?;
        let at_build = state.vectors("wall.displacement_at_build", None)?;
        if at_build.len() > nw {
            return Err(mismatch(format!(
                "{} wall displacements at the last build; this world has {nw} walls",
                at_build.len()
            )));
        }
        // A coupling switches the wet-collision model on at its first step; a world
        // restored before that step takes it from the state, so that switching it on
        // then is no change (and no re-initialisation the saved world did not make).
        let wet_model = match (&self.wet, state.reals.get("wet_model")) {
            (None, Some(v)) if v.len() == 3 => {
                let params = WetCollisions {
                    beta: v[0],
                    critical_stokes: v[1],
                    added_mass_coefficient: v[2],
                };
                params.validate()?;
                Some(WetModel {
                    params,
                    table: CoefficientTable::new(self.law.damping)?,
                })
            }
            (_, Some(v)) if v.len() != 3 => {
                return Err(mismatch(format!(
                    "'wet_model' has {} entries; expected 3",
                    v.len()
                )));
            }
            _ => None,
        };
        let ids_at_build = match state.integers.get("ids_at_build") {
            Some(v) if v.len() == n => Some(v.clone()),
            Some(v) => {
                return Err(mismatch(format!(
                    "'ids_at_build' has {} entries; expected {n}",
                    v.len()
                )));
            }
            None => None,
        };

        // Everything checked: the world takes the state.
        self.particles.permute(&order);
        let p = &mut self.particles;
        let [x, v, w, f, t, fe, te]: [Vec<Vec3>; 7] = kin.try_into().expect("seven arrays");
        (p.position, p.velocity, p.omega, p.force, p.torque) = (x, v, w, f, t);
        (p.ext_force, p.ext_torque, p.external) = (fe, te, external);
        match fluid_terms {
            Some((drag, added, uf, impulse)) => {
                (p.drag, p.added_mass, p.fluid_velocity, p.fluid_impulse) =
                    (drag, added, uf, impulse);
                p.fluid = true;
            }
            None => {
                (p.drag, p.added_mass) = (Vec::new(), Vec::new());
                (p.fluid_velocity, p.fluid_impulse) = (Vec::new(), Vec::new());
                p.fluid = false;
            }
        }
        match wet_fluid {
            Some((mu, rho)) => {
                (p.fluid_viscosity, p.fluid_density) = (mu, rho);
                p.wet = true;
            }
            None => {
                (p.fluid_viscosity, p.fluid_density) = (Vec::new(), Vec::new());
                p.wet = false;
            }
        }
        if wet_model.is_some() {
            self.wet = wet_model;
        }
        // The list carries wet slots when the world has the wet model, as a rebuild
        // would set it.
        let mut nlist = NeighbourList::default().with_wet(self.wet.is_some());
        nlist.offsets = offsets;
        nlist.partner = partner;
        nlist.contacts = ContactList {
            offsets: c_offsets,
            partner: c_partner,
            spring,
            wet: contact_wet,
        };
        nlist.set_bookkeeping(Bookkeeping {
            skin: skins[0],
            contact_skin: skins[1],
            ref_margin: skins[2],
            drift: skins[3],
            ref_pos: reference
                .chunks_exact(3)
                .map(|r| [r[0] as f32, r[1] as f32, r[2] as f32])
                .collect(),
            builds: builds[0],
            contact_builds: builds[1],
        });
        self.nlist = nlist;
        self.wlists = WallLists {
            offsets: w_offsets,
            wall: w_wall,
            history,
            wet: wall_wet,
        };
        for ((wall, d), u) in self.walls.iter_mut().zip(displacement).zip(wall_velocity) {
            wall.displacement = d;
            wall.velocity = u;
        }
        self.wall_disp_at_build = at_build;
        self.ids_at_build = ids_at_build;
        self.uniform_pair = self.uniform_pair_of();
        self.step = counters[0];
        self.substeps = counters[1].max(1) as usize;
        self.last_substeps = counters[2] as usize;
        self.sub_cycling = if counters[3] != 0 {
            SubCycling::Allow
        } else {
            SubCycling::Refuse
        };
        self.needs_init = counters[4] != 0;
        self.time = times[0];
        self.dt = times[1];
        Ok(())
    }
}
