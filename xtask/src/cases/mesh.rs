//! Verification cases of sluice-mesh.

use crate::registry::Case;

/// The mesh cases.
pub fn cases() -> Vec<Case> {
    Vec::new()
}
