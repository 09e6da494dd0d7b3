//! Static contact angles of the walls: one per side of the box, and per named patch,
//! which overrides its side (a floor with a wetting strip, say).
//!
//! θ is measured through the liquid, in radians; π/2 ([`NEUTRAL_ANGLE`]) is the neutral
//! wall. The height-function curvature imposes them (Afkhami & Bussmann 2008; see
//! [`super::height::HeightCurvature::with_contact_angles`]).
//!
//! ```
//! use sluice_mesh::Side;
//! use sluice_vof::ContactAngles;
//!
//! let angles = ContactAngles::neutral()
//!     .with_side(Side::ZMin, 60f64.to_radians())
//!     .with_patch("strip", 120f64.to_radians());
//! assert_eq!(angles.at(Side::ZMin, Some("strip")), 120f64.to_radians());
//! assert_eq!(angles.at(Side::ZMin, Some("other")), 60f64.to_radians());
//! assert_eq!(angles.at(Side::XMax, None), std::f64::consts::FRAC_PI_2);
//! ```

use sluice_mesh::Side;

/// The neutral static contact angle, 90° (zero-gradient γ at the wall).
pub const NEUTRAL_ANGLE: f64 = std::f64::consts::FRAC_PI_2;

/// Static contact angles (radians, through the liquid) of the walls: per side, in the
/// order of [`Side`], and per patch name, which overrides the side of the patch.
#[derive(Clone, Debug, PartialEq)]
pub struct ContactAngles {
    /// θ of the walls of each side not covered by a listed patch.
    pub sides: [f64; 6],
    /// `(patch name, θ)`: the walls of that patch.
    pub patches: Vec<(String, f64)>,
}

impl Default for ContactAngles {
    fn default() -> Self {
        ContactAngles::neutral()
    }
}

impl ContactAngles {
    /// 90° everywhere.
    pub fn neutral() -> ContactAngles {
        ContactAngles::from_sides([NEUTRAL_ANGLE; 6])
    }

    /// One angle per side, no patch angles.
    pub fn from_sides(sides: [f64; 6]) -> ContactAngles {
        ContactAngles {
            sides,
            patches: Vec::new(),
        }
    }

    /// With the walls of `side` at `theta`.
    pub fn with_side(mut self, side: Side, theta: f64) -> ContactAngles {
        self.sides[side as usize] = theta;
        self
    }

    /// With the walls of the patch `name` at `theta` (replacing an earlier angle of it).
    pub fn with_patch(mut self, name: &str, theta: f64) -> ContactAngles {
        self.patches.retain(|(n, _)| n != name);
        self.patches.push((name.to_string(), theta));
        self
    }

    /// The angle of a wall face on `side`, in the patch named `patch` (`None`: the
    /// side's default patch).
    pub fn at(&self, side: Side, patch: Option<&str>) -> f64 {
        patch
            .and_then(|p| self.patches.iter().find(|(n, _)| n == p))
            .map_or(self.sides[side as usize], |(_, t)| *t)
    }

    /// Whether every angle is 90°.
    pub fn is_neutral(&self) -> bool {
        self.sides.iter().all(|&t| t == NEUTRAL_ANGLE)
            && self.patches.iter().all(|(_, t)| *t == NEUTRAL_ANGLE)
    }

    /// Every angle with where it applies, for checks and messages.
    pub(crate) fn all(&self) -> impl Iterator<Item = (String, f64)> + '_ {
        Side::ALL
            .iter()
            .zip(self.sides)
            .map(|(s, t)| (format!("side {s:?}"), t))
            .chain(
                self.patches
                    .iter()
                    .map(|(n, t)| (format!("patch '{n}'"), *t)),
            )
    }
}
