//! Boundary conditions: a kind per side of the domain box, and patches (rectangles
//! given in metres) that override it on part of a side.

use serde::{Deserialize, Serialize};
use sluice_mesh::{Axis, PatchKind, Side, TimeFunction};

use super::check::Checker;
use super::domain::Domain;

/// A side of the domain box as written in scene files.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum SideName {
    /// Lowest x.
    XMin,
    /// Highest x.
    XMax,
    /// Lowest y.
    YMin,
    /// Highest y.
    YMax,
    /// Bottom (lowest z).
    ZMin,
    /// Top (highest z).
    ZMax,
}

impl SideName {
    /// The mesh side.
    pub fn side(self) -> Side {
        match self {
            SideName::XMin => Side::XMin,
            SideName::XMax => Side::XMax,
            SideName::YMin => Side::YMin,
            SideName::YMax => Side::YMax,
            SideName::ZMin => Side::ZMin,
            SideName::ZMax => Side::ZMax,
        }
    }
}

/// Inlet speed along the inward normal as a function of time (m/s).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Speed {
    /// The same speed at all times (m/s).
    Constant(f64),
    /// `on` for `t0 ≤ t < t1`, `off` otherwise (m/s; times in s).
    Pulse {
        /// Start of the pulse (s).
        t0: f64,
        /// End of the pulse (s).
        t1: f64,
        /// Speed during the pulse (m/s).
        on: f64,
        /// Speed outside the pulse (m/s).
        off: f64,
    },
    /// Piecewise-linear `(t [s], speed [m/s])` points, strictly increasing in t, held
    /// constant outside.
    Table(Vec<(f64, f64)>),
}

impl Speed {
    /// The mesh time function.
    pub fn to_time_function(&self) -> TimeFunction {
        match self {
            Speed::Constant(v) => TimeFunction::Constant(*v),
            Speed::Pulse { t0, t1, on, off } => TimeFunction::Pulse {
                t0: *t0,
                t1: *t1,
                on: *on,
                off: *off,
            },
            Speed::Table(p) => TimeFunction::Table(p.clone()),
        }
    }
}

/// What a boundary does to the flow (see [`sluice_mesh::PatchKind`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum BoundaryKind {
    /// Velocity zero.
    NoSlipWall,
    /// Zero normal velocity, zero tangential stress.
    FreeSlipWall,
    /// Prescribed normal inflow speed.
    VelocityInlet {
        /// Superficial speed into the domain (m/s): the volume flux per area, also where
        /// particles lie on the inlet (the gas then enters their pores at speed / ε).
        speed: Speed,
        /// Liquid fraction γ of the inflow, 0 (gas) to 1 (liquid). Default 0.
        #[serde(default)]
        liquid_fraction: f64,
    },
    /// Fixed gauge pressure, zero-gradient velocity, backflow allowed.
    PressureOutlet {
        /// Gauge pressure (Pa). Default 0.
        #[serde(default)]
        pressure: f64,
        /// Liquid fraction γ of fluid flowing back in. Default 0.
        #[serde(default)]
        backflow_liquid_fraction: f64,
    },
    /// Joined to the opposite side, which must be periodic too. Whole sides only.
    Periodic,
}

impl BoundaryKind {
    /// The mesh patch kind.
    pub fn to_patch_kind(&self) -> PatchKind {
        match self {
            BoundaryKind::NoSlipWall => PatchKind::NoSlipWall,
            BoundaryKind::FreeSlipWall => PatchKind::FreeSlipWall,
            BoundaryKind::VelocityInlet {
                speed,
                liquid_fraction,
            } => PatchKind::VelocityInlet {
                speed: speed.to_time_function(),
                liquid_fraction: *liquid_fraction,
            },
            BoundaryKind::PressureOutlet {
                pressure,
                backflow_liquid_fraction,
            } => PatchKind::PressureOutlet {
                pressure: *pressure,
                backflow_liquid_fraction: *backflow_liquid_fraction,
            },
            BoundaryKind::Periodic => PatchKind::Periodic,
        }
    }

    fn is_periodic(&self) -> bool {
        matches!(self, BoundaryKind::Periodic)
    }

    pub(crate) fn check(&self, c: &mut Checker, has_liquid: bool, has_gas: bool) {
        let gamma = |c: &mut Checker, key: &str, v: f64| {
            c.in_closed(key, v, 0.0, 1.0, "liquid fraction");
            if !has_liquid && v != 0.0 && v.is_finite() {
                c.error(key, format!("{v} but the scene has no liquid; expected 0"));
            }
            if has_liquid && !has_gas && v != 1.0 && v.is_finite() {
                c.error(key, format!("{v} but the scene has no gas; expected 1"));
            }
        };
        match self {
            BoundaryKind::VelocityInlet {
                speed,
                liquid_fraction,
            } => {
                let c = &mut *c;
                if !has_liquid && !has_gas {
                    c.error("", "a VelocityInlet in a scene without fluid; expected a liquid or a gas in `fluids`");
                }
                if let Err(e) = speed.to_time_function().validate() {
                    c.error("speed", format!("{e} (m/s, s)"));
                }
                gamma(c, "liquid_fraction", *liquid_fraction);
            }
            BoundaryKind::PressureOutlet {
                pressure,
                backflow_liquid_fraction,
            } => {
                let c = &mut *c;
                if !has_liquid && !has_gas {
                    c.error("", "a PressureOutlet in a scene without fluid; expected a liquid or a gas in `fluids`");
                }
                c.finite("pressure", *pressure, "gauge pressure in Pa");
                gamma(c, "backflow_liquid_fraction", *backflow_liquid_fraction);
            }
            _ => {}
        }
    }
}

/// A rectangle of one side with its own boundary kind. The rectangle is given in
/// metres (absolute coordinates) by a range along each of the side's two tangential
/// axes; an omitted range covers the whole side along that axis, and the range along
/// the side's normal axis must be omitted. Ranges must fall on cell faces (to 1e-6 of a
/// cell); they become whole-cell index ranges of [`sluice_mesh::Patch`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PatchSpec {
    /// Name used in messages and output.
    pub name: String,
    /// The side the patch lies on.
    pub side: SideName,
    /// Range along x `(from, to)` (m). Default: the whole side.
    #[serde(default)]
    pub x: Option<(f64, f64)>,
    /// Range along y `(from, to)` (m). Default: the whole side.
    #[serde(default)]
    pub y: Option<(f64, f64)>,
    /// Range along z `(from, to)` (m). Default: the whole side.
    #[serde(default)]
    pub z: Option<(f64, f64)>,
    /// What the patch does.
    pub kind: BoundaryKind,
    /// Static contact angle of a wall patch (degrees, through the liquid), overriding
    /// its side's `boundaries.contact_angle`. Default: the side's.
    #[serde(default)]
    pub contact_angle: Option<f64>,
}

impl PatchSpec {
    /// The range along `axis` as given, if any.
    pub fn range(&self, axis: Axis) -> Option<(f64, f64)> {
        match axis {
            Axis::X => self.x,
            Axis::Y => self.y,
            Axis::Z => self.z,
        }
    }

    /// Whole-cell index ranges `(lo, hi)` along the side's two tangential axes (in
    /// [`Axis::others`] order), or a problem `(key, message)`.
    pub(crate) fn cell_ranges(
        &self,
        domain: &Domain,
    ) -> Result<([usize; 2], [usize; 2]), (String, String)> {
        let side = self.side.side();
        if self.range(side.axis()).is_some() {
            return Err((
                side.axis().name().into(),
                format!(
                    "a range along {} given for a patch on {}; expected ranges along the side's tangential axes only ({} and {})",
                    side.axis().name(),
                    side.name(),
                    side.axis().others()[0].name(),
                    side.axis().others()[1].name()
                ),
            ));
        }
        let mut lo = [0; 2];
        let mut hi = [0; 2];
        let h = domain.spacing();
        for (t, axis) in side.axis().others().into_iter().enumerate() {
            let a = axis.index();
            let n = domain.cells[a];
            let Some((from, to)) = self.range(axis) else {
                lo[t] = 0;
                hi[t] = n;
                continue;
            };
            let key = axis.name().to_string();
            let (d0, d1) = (domain.origin[a], domain.max_corner()[a]);
            if !(from.is_finite() && to.is_finite() && from < to) {
                return Err((
                    key,
                    format!("({from}, {to}) m is not an increasing range; expected from < to"),
                ));
            }
            let tol = 1e-6 * h[a];
            if from < d0 - tol || to > d1 + tol {
                return Err((
                    key,
                    format!(
                        "({from}, {to}) m reaches outside the domain; expected a range within ({d0}, {d1}) m"
                    ),
                ));
            }
            let face = |v: f64| -> Result<usize, String> {
                let s = (v - d0) / h[a];
                let r = s.round();
                if (s - r).abs() <= 1e-6 {
                    Ok((r.max(0.0) as usize).min(n))
                } else {
                    Err(format!(
                        "{v} m does not fall on a cell face (cell size {} m; nearest faces {} m and {} m); expected a range on cell faces",
                        h[a],
                        d0 + s.floor() * h[a],
                        d0 + s.ceil() * h[a]
                    ))
                }
            };
            lo[t] = face(from).map_err(|m| (key.clone(), m))?;
            hi[t] = face(to).map_err(|m| (key.clone(), m))?;
        }
        Ok((lo, hi))
    }
}

fn default_kind() -> BoundaryKind {
    BoundaryKind::NoSlipWall
}

/// The boundary of the domain: a kind per side (`default` for the sides not named)
/// plus patches.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoundarySpec {
    /// Kind of every side not given below. Default `NoSlipWall`.
    #[serde(default = "default_kind")]
    pub default: BoundaryKind,
    /// Kind of the lowest-x side. Default: `default`.
    #[serde(default)]
    pub x_min: Option<BoundaryKind>,
    /// Kind of the highest-x side. Default: `default`.
    #[serde(default)]
    pub x_max: Option<BoundaryKind>,
    /// Kind of the lowest-y side. Default: `default`.
    #[serde(default)]
    pub y_min: Option<BoundaryKind>,
    /// Kind of the highest-y side. Default: `default`.
    #[serde(default)]
    pub y_max: Option<BoundaryKind>,
    /// Kind of the bottom side. Default: `default`.
    #[serde(default)]
    pub z_min: Option<BoundaryKind>,
    /// Kind of the top side. Default: `default`.
    #[serde(default)]
    pub z_max: Option<BoundaryKind>,
    /// Patches overriding part of a side. Default none.
    #[serde(default)]
    pub patches: Vec<PatchSpec>,
    /// Static contact angle of the walls of each side (degrees, measured through the
    /// liquid). Default 90 everywhere, the neutral wall.
    #[serde(default)]
    pub contact_angle: ContactAngles,
}

/// Static contact angles (degrees, through the liquid) of the wall faces of each side:
/// 90, the default, is neutral; below 90 the liquid wets the wall. Angles other than 90
/// need `numerics.curvature: HeightFunction` and surface tension (Afkhami & Bussmann
/// 2008), on sides whose kind is a wall.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactAngles {
    /// Lowest-x side (degrees). Default 90.
    #[serde(default)]
    pub x_min: Option<f64>,
    /// Highest-x side (degrees). Default 90.
    #[serde(default)]
    pub x_max: Option<f64>,
    /// Lowest-y side (degrees). Default 90.
    #[serde(default)]
    pub y_min: Option<f64>,
    /// Highest-y side (degrees). Default 90.
    #[serde(default)]
    pub y_max: Option<f64>,
    /// Bottom side (degrees). Default 90.
    #[serde(default)]
    pub z_min: Option<f64>,
    /// Top side (degrees). Default 90.
    #[serde(default)]
    pub z_max: Option<f64>,
}

impl ContactAngles {
    /// The angle given for `side`, if any (degrees).
    pub fn get(&self, side: Side) -> Option<f64> {
        // In the order of `Side`, as `SIDE_KEYS`.
        [
            self.x_min, self.x_max, self.y_min, self.y_max, self.z_min, self.z_max,
        ][side as usize]
    }

    /// The angles of the six sides in radians, in the order of [`Side`] (90° where not
    /// given).
    pub fn radians(&self) -> [f64; 6] {
        Side::ALL.map(|s| {
            self.get(s)
                .map_or(std::f64::consts::FRAC_PI_2, f64::to_radians)
        })
    }

    /// Whether any side has an angle other than 90° (patch angles: see
    /// [`BoundarySpec::any_contact_angle`]).
    pub fn any_set(&self) -> bool {
        Side::ALL
            .iter()
            .any(|&s| self.get(s).is_some_and(|a| a != 90.0))
    }
}

impl Default for BoundarySpec {
    fn default() -> Self {
        BoundarySpec {
            default: default_kind(),
            x_min: None,
            x_max: None,
            y_min: None,
            y_max: None,
            z_min: None,
            z_max: None,
            patches: Vec::new(),
            contact_angle: ContactAngles::default(),
        }
    }
}

const SIDE_KEYS: [&str; 6] = ["x_min", "x_max", "y_min", "y_max", "z_min", "z_max"];

impl BoundarySpec {
    /// Whether a side or a patch has a contact angle other than 90°.
    pub fn any_contact_angle(&self) -> bool {
        self.contact_angle.any_set()
            || self
                .patches
                .iter()
                .any(|p| p.contact_angle.is_some_and(|a| a != 90.0))
    }

    /// The patch contact angles `(patch name, radians)` given in the scene.
    pub fn patch_contact_angles(&self) -> Vec<(String, f64)> {
        self.patches
            .iter()
            .filter_map(|p| p.contact_angle.map(|a| (p.name.clone(), a.to_radians())))
            .collect()
    }

    /// The kind of `side` (its own entry, else `default`).
    pub fn side_kind(&self, side: Side) -> &BoundaryKind {
        let own = match side {
            Side::XMin => &self.x_min,
            Side::XMax => &self.x_max,
            Side::YMin => &self.y_min,
            Side::YMax => &self.y_max,
            Side::ZMin => &self.z_min,
            Side::ZMax => &self.z_max,
        };
        own.as_ref().unwrap_or(&self.default)
    }

    /// Key of a side's entry, or `default` when it is not given.
    fn side_key(&self, side: Side) -> &'static str {
        let own = match side {
            Side::XMin => &self.x_min,
            Side::XMax => &self.x_max,
            Side::YMin => &self.y_min,
            Side::YMax => &self.y_max,
            Side::ZMin => &self.z_min,
            Side::ZMax => &self.z_max,
        };
        if own.is_some() {
            SIDE_KEYS[side as usize]
        } else {
            "default"
        }
    }

    pub(crate) fn check(&self, c: &mut Checker, domain: &Domain, has_liquid: bool, has_gas: bool) {
        c.at("default", |c| self.default.check(c, has_liquid, has_gas));
        for side in Side::ALL {
            let key = SIDE_KEYS[side as usize];
            let kind = self.side_kind(side);
            if self.side_key(side) != "default" {
                c.at(key, |c| kind.check(c, has_liquid, has_gas));
            }
        }
        for side in [Side::XMin, Side::YMin, Side::ZMin] {
            let (a, b) = (self.side_kind(side), self.side_kind(side.opposite()));
            if a.is_periodic() != b.is_periodic() {
                let (p, q) = if a.is_periodic() {
                    (side, side.opposite())
                } else {
                    (side.opposite(), side)
                };
                c.error(
                    self.side_key(q),
                    format!(
                        "side {} is {} but {} is Periodic; expected both sides of a periodic pair Periodic",
                        q.name(),
                        self.side_kind(q).to_patch_kind().name(),
                        p.name()
                    ),
                );
            }
        }
        c.at("contact_angle", |c| {
            for side in Side::ALL {
                let Some(deg) = self.contact_angle.get(side) else {
                    continue;
                };
                let key = SIDE_KEYS[side as usize];
                if !(deg > 0.0 && deg < 180.0) {
                    c.error(key, format!("{deg}°; expected 0 < θ < 180"));
                } else if deg != 90.0
                    && !matches!(
                        self.side_kind(side),
                        BoundaryKind::NoSlipWall | BoundaryKind::FreeSlipWall
                    )
                {
                    c.error(
                        key,
                        format!(
                            "{deg}° on side {}, which is {}; expected a wall (NoSlipWall or FreeSlipWall)",
                            side.name(),
                            self.side_kind(side).to_patch_kind().name()
                        ),
                    );
                }
            }
        });
        let mut placed: Vec<(usize, Side, [usize; 2], [usize; 2])> = Vec::new();
        c.at("patches", |c| {
            for (n, patch) in self.patches.iter().enumerate() {
                c.index(n, |c| {
                    if patch.name.trim().is_empty() {
                        c.error("name", "an empty name; expected a patch name");
                    }
                    if let Some(m) = self.patches[..n].iter().position(|q| q.name == patch.name) {
                        c.error("name", format!("'{}' is also the name of patches[{m}]; expected unique patch names", patch.name));
                    }
                    let side = patch.side.side();
                    if patch.kind.is_periodic() {
                        c.error(
                            "kind",
                            format!(
                                "Periodic on patch '{}'; periodicity applies to whole sides: set boundaries.{} and boundaries.{} to Periodic",
                                patch.name,
                                SIDE_KEYS[side as usize],
                                SIDE_KEYS[side.opposite() as usize]
                            ),
                        );
                    } else if self.side_kind(side).is_periodic() {
                        c.error(
                            "side",
                            format!(
                                "{} is periodic, so patch '{}' ({}) cannot lie on it; expected a patch on a non-periodic side",
                                side.name(),
                                patch.name,
                                patch.kind.to_patch_kind().name()
                            ),
                        );
                    }
                    c.at("kind", |c| patch.kind.check(c, has_liquid, has_gas));
                    if let Some(deg) = patch.contact_angle {
                        if !(deg > 0.0 && deg < 180.0) {
                            c.error("contact_angle", format!("{deg}°; expected 0 < θ < 180"));
                        } else if !matches!(
                            patch.kind,
                            BoundaryKind::NoSlipWall | BoundaryKind::FreeSlipWall
                        ) {
                            c.error(
                                "contact_angle",
                                format!(
                                    "{deg}° on patch '{}', which is {}; expected a wall (NoSlipWall or FreeSlipWall)",
                                    patch.name,
                                    patch.kind.to_patch_kind().name()
                                ),
                            );
                        }
                    }
                    match patch.cell_ranges(domain) {
                        Err((key, msg)) => c.error(&key, msg),
                        Ok((lo, hi)) => {
                            if (0..2).any(|t| lo[t] >= hi[t]) {
                                c.error("", format!("patch '{}' covers no cell face; expected a non-empty rectangle", patch.name));
                            }
                            for &(m, s, qlo, qhi) in &placed {
                                if s == side && (0..2).all(|t| lo[t] < qhi[t] && qlo[t] < hi[t]) {
                                    c.error(
                                        "",
                                        format!(
                                            "patch '{}' overlaps patch '{}' (patches[{m}]) on side {}; expected disjoint patches",
                                            patch.name,
                                            self.patches[m].name,
                                            side.name()
                                        ),
                                    );
                                }
                            }
                            placed.push((n, side, lo, hi));
                        }
                    }
                });
            }
        });
    }
}
