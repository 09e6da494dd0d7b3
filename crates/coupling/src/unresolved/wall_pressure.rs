//! The pressure-gradient force that the prescribed faces carry (model A).

use sluice_mesh::{
    FaceLocation, Field, cell_to_face, face_gradient, fill_ghosts, zero_gradient_bc,
};
use sluice_vof::Formulation;

use super::UnresolvedCoupler;
use crate::CouplingError;
use crate::coupler::FluidView;

impl UnresolvedCoupler {
    /// Model A: the pressure-gradient force (N) the particles of the last step received
    /// through faces next to walls and inlets beyond what the fluid's `ε_f∇p` carries
    /// there, from the pressure of `fluid` (zero in model B or without the force).
    ///
    /// The particles receive `−V_p∇p` gathered through the face map, so face `f` hands
    /// them `S_f ∇p_f` per unit volume, `S_f` the solid fraction spread to it; the fluid
    /// carries `ε_f∇p_f` with the arithmetic face mean `ε_f`. Away from walls
    /// `S_f = 1 − ε_f`. A cell next to a wall or an inlet hands its whole solid volume to
    /// its one unknown face ([`crate::faces`]), so there `S_f` exceeds `1 − ε_f` by half
    /// the cell's solid fraction: the half cell between the wall and the cell's centre is
    /// the prescribed face's control volume, which the fluid does not solve. The force
    /// returned, `−V Σ_f (S_f − (1 − ε_f))∇p_f`, is what the prescribed faces carry: for
    /// a bed resting on an inlet the pressure on the inlet face is the bottom row's
    /// pressure plus its normal component over the inlet's area, and the drop from there
    /// across the bed is the fluid's force on the particles (Zhou et al. 2010, set I).
    pub fn wall_pressure_force(&mut self, fluid: FluidView<'_>) -> Result<[f64; 3], CouplingError> {
        let flow = fluid.flow;
        if !self.params.forces.pressure_gradient
            || flow.params().formulation != Formulation::A
            || self.volume.is_empty()
        {
            return Ok([0.0; 3]);
        }
        let v = self.grid().cell_volume();
        let solid: Vec<f64> = self.volume.iter().map(|vp| vp / v).collect();
        self.map.spread(&solid, &mut self.scalar)?;
        let [excess, eps_face] = &mut self.face_scratch;
        self.faces.scalar_to_faces(&self.scalar, excess);
        // ε with zero-gradient ghosts, as the fluid forms its face mean.
        let eps = &mut self.cells[0];
        eps.copy_from(&self.eps[1])?;
        fill_ghosts(eps, flow.boundaries(), flow.time(), zero_gradient_bc)?;
        cell_to_face(eps, eps_face)?;
        let grad = &mut self.grad;
        face_gradient(flow.pressure(), grad)?;
        let mask = self.faces.mask();
        Ok([
            -v * excess_sum(&excess.x, &mask.x, &eps_face.x, &grad.x),
            -v * excess_sum(&excess.y, &mask.y, &eps_face.y, &grad.y),
            -v * excess_sum(&excess.z, &mask.z, &eps_face.z, &grad.z),
        ])
    }
}

/// `Σ_f m_f (S_f − (1 − ε_f)) ∇p_f` over one axis's faces (ghost faces have `m = 0`).
fn excess_sum<L: FaceLocation>(
    solid: &Field<L>,
    mask: &Field<L>,
    eps_face: &Field<L>,
    grad: &Field<L>,
) -> f64 {
    solid
        .data()
        .iter()
        .zip(mask.data())
        .zip(eps_face.data())
        .zip(grad.data())
        .map(|(((s, m), e), g)| m * (s - (1.0 - e)) * g)
        .sum()
}
