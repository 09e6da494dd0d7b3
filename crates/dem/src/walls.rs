//! Walls: half-spaces, the inside of a box (six half-spaces), the inside of a cylinder, and
//! triangle meshes (parry3d-f64 `TriMesh`, e.g. from STL).
//!
//! A wall reports the gap g (m) between a sphere centre c and its surface and the unit
//! normal n from the surface towards c; the overlap is δ = R − g. Planes and cylinders use
//! closed forms (a plane costs ≈ 10 ns against ≈ 80 ns for parry's half-space query; the
//! two agree, see the tests). A mesh uses parry's point projection with a
//! maximum distance (BVH inside), giving one contact per mesh per sphere: the closest
//! surface point. Walls translate rigidly at a prescribed velocity (m/s); the contact sees
//! that velocity. The rigid wall of a material with E = ∞ gives E* = E_p/(1 − ν_p²).

use crate::contact::wet::NOT_STARTED;
use crate::remap::OldRows;
use crate::stl::StlMesh;
use crate::{DemError, Vec3};
use parry3d_f64::math::{Pose, Vector};
use parry3d_f64::query::PointQuery;
use parry3d_f64::shape::TriMesh;

/// A wall's geometry, in its reference position.
#[derive(Clone)]
pub enum WallShape {
    /// Half-space boundary through `point` with unit `normal` pointing into the domain.
    Plane {
        /// A point of the plane (m).
        point: Vec3,
        /// Unit normal pointing to the side the particles are on.
        normal: Vec3,
    },
    /// The inside of an infinite cylinder (close it with planes).
    CylinderInside {
        /// A point on the axis (m).
        point: Vec3,
        /// Unit axis direction.
        axis: Vec3,
        /// Radius (m).
        radius: f64,
    },
    /// A triangle mesh obstacle (contact with either side).
    Mesh(Box<TriMesh>),
}

impl std::fmt::Debug for WallShape {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            WallShape::Plane { point, normal } => {
                write!(f, "Plane {{ point: {point:?}, normal: {normal:?} }}")
            }
            WallShape::CylinderInside {
                point,
                axis,
                radius,
            } => {
                write!(
                    f,
                    "CylinderInside {{ point: {point:?}, axis: {axis:?}, radius: {radius} }}"
                )
            }
            WallShape::Mesh(m) => write!(f, "Mesh {{ triangles: {} }}", m.indices().len()),
        }
    }
}

/// A wall: geometry, material index and prescribed translation velocity.
#[derive(Clone, Debug)]
pub struct Wall {
    /// Geometry in the reference position.
    pub shape: WallShape,
    /// Index in the material table.
    pub material: usize,
    /// Translation velocity (m/s).
    pub velocity: Vec3,
    pub(crate) displacement: Vec3,
}

fn unit(v: Vec3, name: &'static str) -> Result<Vec3, DemError> {
    let n = v.norm();
    if !(n.is_finite() && n > 0.0) {
        return Err(DemError::InvalidParameter {
            name,
            value: n,
            reason: "must be a finite non-zero vector",
        });
    }
    Ok(v / n)
}

fn finite(v: &Vec3, name: &'static str) -> Result<(), DemError> {
    if v.iter().all(|c| c.is_finite()) {
        Ok(())
    } else {
        Err(DemError::InvalidParameter {
            name,
            value: f64::NAN,
            reason: "must be finite",
        })
    }
}

impl Wall {
    fn new(shape: WallShape, material: usize) -> Wall {
        Wall {
            shape,
            material,
            velocity: Vec3::zeros(),
            displacement: Vec3::zeros(),
        }
    }

    /// A plane through `point`; particles live on the side `normal` points to.
    pub fn plane(point: Vec3, normal: Vec3, material: usize) -> Result<Wall, DemError> {
        finite(&point, "plane point")?;
        Ok(Wall::new(
            WallShape::Plane {
                point,
                normal: unit(normal, "plane normal")?,
            },
            material,
        ))
    }

    /// The six inward-facing planes of the box [min, max].
    pub fn box_inside(min: Vec3, max: Vec3, material: usize) -> Result<Vec<Wall>, DemError> {
        finite(&min, "box min")?;
        finite(&max, "box max")?;
        if (0..3).any(|k| max[k] <= min[k]) {
            return Err(DemError::InvalidParameter {
                name: "box",
                value: 0.0,
                reason: "needs max > min on every axis",
            });
        }
        let mut walls = Vec::with_capacity(6);
        for k in 0..3 {
            let mut n = Vec3::zeros();
            n[k] = 1.0;
            walls.push(Wall::plane(min, n, material)?);
            walls.push(Wall::plane(max, -n, material)?);
        }
        Ok(walls)
    }

    /// The inside of the infinite cylinder of `radius` about the axis through `point`.
    pub fn cylinder_inside(
        point: Vec3,
        axis: Vec3,
        radius: f64,
        material: usize,
    ) -> Result<Wall, DemError> {
        finite(&point, "cylinder point")?;
        if !(radius.is_finite() && radius > 0.0) {
            return Err(DemError::InvalidParameter {
                name: "cylinder radius",
                value: radius,
                reason: "must be > 0",
            });
        }
        Ok(Wall::new(
            WallShape::CylinderInside {
                point,
                axis: unit(axis, "cylinder axis")?,
                radius,
            },
            material,
        ))
    }

    /// A triangle-mesh wall.
    pub fn mesh(mesh: &StlMesh, material: usize) -> Result<Wall, DemError> {
        let vertices: Vec<Vector> = mesh
            .vertices
            .iter()
            .map(|v| Vector::new(v[0], v[1], v[2]))
            .collect();
        let tri = TriMesh::new(vertices, mesh.triangles.clone()).map_err(|e| DemError::Stl {
            source_name: "mesh".into(),
            reason: format!("{e:?}"),
        })?;
        Ok(Wall::new(WallShape::Mesh(Box::new(tri)), material))
    }

    /// The same wall moving at `velocity` (m/s).
    pub fn with_velocity(mut self, velocity: Vec3) -> Wall {
        self.velocity = velocity;
        self
    }

    /// Translation since the start (m).
    pub fn displacement(&self) -> Vec3 {
        self.displacement
    }

    /// Gap g (m) from `c` to the surface and the unit normal from the surface to `c`, if
    /// the gap is below `max_gap`.
    #[inline]
    pub fn gap(&self, c: &Vec3, max_gap: f64) -> Option<(f64, Vec3)> {
        let c = c - self.displacement;
        match &self.shape {
            WallShape::Plane { point, normal } => {
                let g = (c - point).dot(normal);
                (g < max_gap).then_some((g, *normal))
            }
            WallShape::CylinderInside {
                point,
                axis,
                radius,
            } => {
                let rel = c - point;
                let radial = rel - axis * rel.dot(axis);
                let d = radial.norm();
                let g = radius - d;
                if g >= max_gap || d == 0.0 {
                    return None;
                }
                Some((g, -radial / d))
            }
            WallShape::Mesh(mesh) => {
                let p = Vector::new(c.x, c.y, c.z);
                let proj =
                    mesh.project_point_with_max_dist(&Pose::IDENTITY, p, false, max_gap.max(0.0))?;
                let v = c - Vec3::new(proj.point.x, proj.point.y, proj.point.z);
                let d = v.norm();
                (d > 0.0 && d < max_gap).then(|| (d, v / d))
            }
        }
    }

    /// How far a centre lies outside the domain side (m): −g for a plane, d − R for a
    /// cylinder, 0 when [`Wall::contains`] it (meshes bound no domain: always 0).
    pub fn distance_outside(&self, c: &Vec3) -> f64 {
        if self.contains(c) {
            return 0.0;
        }
        let c = c - self.displacement;
        match &self.shape {
            WallShape::Plane { point, normal } => -(c - point).dot(normal),
            WallShape::CylinderInside {
                point,
                axis,
                radius,
            } => {
                let rel = c - point;
                (rel - axis * rel.dot(axis)).norm() - radius
            }
            WallShape::Mesh(_) => 0.0,
        }
    }

    /// Whether a centre lies on the domain side (meshes bound no domain: always true).
    pub fn contains(&self, c: &Vec3) -> bool {
        let c = c - self.displacement;
        match &self.shape {
            WallShape::Plane { point, normal } => (c - point).dot(normal) >= 0.0,
            WallShape::CylinderInside {
                point,
                axis,
                radius,
            } => {
                let rel = c - point;
                (rel - axis * rel.dot(axis)).norm() <= *radius
            }
            WallShape::Mesh(_) => true,
        }
    }
}

/// The walls near each particle (broad phase, rebuilt with the neighbour list) in
/// compressed rows by particle index, wall indices ascending, each with its tangential
/// spring. One row per particle lets the wall forces be added in the particle loop, in
/// wall order, without a per-wall buffer.
#[derive(Clone, Debug, Default)]
pub(crate) struct WallLists {
    pub(crate) offsets: Vec<u32>,
    pub(crate) wall: Vec<u32>,
    pub(crate) history: Vec<Vec3>,
    /// The damping coefficient each entry's contact took when it started, for wet
    /// collisions (`NOT_STARTED` while apart); empty unless the world has the wet model.
    pub(crate) wet: Vec<f64>,
}

impl WallLists {
    /// Rebuilds: wall w is listed for particle i if the gap is below R_i + skin. Springs
    /// are carried over by particle id (`old_ids`: the ids of the storage slots at the
    /// last build) and wall index, and so are the wet damping slots when `wet`.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn build(
        &mut self,
        walls: &[Wall],
        pos: &[Vec3],
        radius: &[f64],
        ids: &[u64],
        old_ids: &[u64],
        skin: f64,
        wet: bool,
    ) {
        let old = std::mem::take(self);
        let old_wet = old.wet.len() == old.history.len();
        let old_index = OldRows::new(old_ids, ids);
        let old_rows = old.offsets.len().saturating_sub(1);
        self.offsets.reserve_exact(pos.len() + 1);
        self.offsets.push(0);
        for i in 0..pos.len() {
            let oi = old_index.of(i, ids[i]).filter(|&oi| oi < old_rows);
            let old_row = oi.map_or(0..0, |oi| {
                old.offsets[oi] as usize..old.offsets[oi + 1] as usize
            });
            for (w, wall) in walls.iter().enumerate() {
                if wall.gap(&pos[i], radius[i] + skin).is_some() {
                    let found = old_row.clone().find(|&e| old.wall[e] as usize == w);
                    self.wall.push(w as u32);
                    self.history
                        .push(found.map_or(Vec3::zeros(), |e| old.history[e]));
                    if wet {
                        self.wet.push(match found {
                            Some(e) if old_wet => old.wet[e],
                            _ => NOT_STARTED,
                        });
                    }
                }
            }
            self.offsets.push(self.wall.len() as u32);
        }
        self.wall.shrink_to_fit();
        self.history.shrink_to_fit();
        self.wet.shrink_to_fit();
    }

    /// Whether no (particle, wall) pair is listed.
    pub(crate) fn is_empty(&self) -> bool {
        self.wall.is_empty()
    }

    /// The listed walls of particle `i`, as entry indices.
    pub(crate) fn row(&self, i: usize) -> std::ops::Range<usize> {
        match (self.offsets.get(i), self.offsets.get(i + 1)) {
            (Some(&a), Some(&b)) => a as usize..b as usize,
            _ => 0..0,
        }
    }

    pub(crate) fn memory_bytes(&self) -> usize {
        (self.offsets.capacity() + self.wall.capacity()) * 4
            + self.history.capacity() * std::mem::size_of::<Vec3>()
            + self.wet.capacity() * 8
    }
}
