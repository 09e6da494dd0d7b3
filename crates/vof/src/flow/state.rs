//! The flow model's state: its accessors, setting and restoring the velocity, pressure
//! and properties, and the time-step limits of the current state.

use sluice_mesh::{
    Axis, Boundaries, CellField, FaceVelocity, Grid, cell_to_face, fill_ghosts, fill_ghosts_at,
    zero_gradient_bc,
};

use super::{FlowModel, FlowParams};
use crate::FlowError;
use crate::momentum::viscous_rate;
use crate::timestep::{DtLimit, DtLimits};

impl FlowModel {
    /// The grid.
    pub fn grid(&self) -> &Grid {
        &self.grid
    }

    /// The boundaries.
    pub fn boundaries(&self) -> &Boundaries {
        &self.boundaries
    }

    /// The parameters.
    pub fn params(&self) -> &FlowParams {
        &self.params
    }

    /// Time (s) reached.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// The face velocity (m s⁻¹), ghosts filled.
    pub fn velocity(&self) -> &FaceVelocity {
        &self.velocity
    }

    /// The pressure (Pa), ghosts filled after a step.
    pub fn pressure(&self) -> &CellField {
        &self.pressure
    }

    /// The cell density (kg m⁻³).
    pub fn density(&self) -> &CellField {
        &self.density
    }

    /// The cell viscosity (Pa s).
    pub fn viscosity(&self) -> &CellField {
        &self.viscosity
    }

    /// Sets the face velocity (interior samples; ghosts are refilled at the model time).
    pub fn set_velocity(&mut self, u: &FaceVelocity) -> Result<(), FlowError> {
        self.velocity.x.copy_from(&u.x)?;
        self.velocity.y.copy_from(&u.y)?;
        self.velocity.z.copy_from(&u.z)?;
        self.outlets.read_velocity(&self.boundaries, &self.velocity);
        self.fill_velocity_ghosts(self.time)
    }

    /// Restores the time, the step count, the face velocity and the pressure of a state
    /// saved from a model of the same grid and boundaries (a checkpoint): ghosts are
    /// refilled for `time` and the pressure coefficients are marked for refresh, so the
    /// next step is the one the saved run took. Errors on another grid or a negative or
    /// non-finite time.
    pub fn restore(
        &mut self,
        time: f64,
        steps: u64,
        velocity: &FaceVelocity,
        pressure: &CellField,
    ) -> Result<(), FlowError> {
        if !(time.is_finite() && time >= 0.0) {
            return Err(FlowError::InvalidInput(format!(
                "restored time {time} s; expected a finite time ≥ 0"
            )));
        }
        pressure.check_same_grid(&self.grid)?;
        self.time = time;
        self.steps = steps;
        self.set_velocity(velocity)?;
        self.pressure.copy_from(pressure)?;
        self.outlets.set_pressure(
            &self.boundaries,
            &self.rho_face,
            self.backflow_mixture.as_ref(),
        );
        fill_ghosts_at(
            &mut self.pressure,
            &self.boundaries,
            time,
            self.outlets.pressure_rule(),
        )?;
        self.coefficients_dirty = true;
        Ok(())
    }

    /// Sets the cell density and viscosity (the mixture of the VOF step), which marks
    /// the pressure coefficients for refresh. Errors on a non-positive density.
    pub fn set_properties(
        &mut self,
        density: &CellField,
        viscosity: &CellField,
    ) -> Result<(), FlowError> {
        self.density.copy_from(density)?;
        self.viscosity.copy_from(viscosity)?;
        if self
            .density
            .find_interior(|v| !(v > 0.0 && v.is_finite()))
            .is_some()
        {
            return Err(FlowError::InvalidInput(
                "density must be positive and finite in every cell".into(),
            ));
        }
        fill_ghosts(
            &mut self.density,
            &self.boundaries,
            self.time,
            zero_gradient_bc,
        )?;
        fill_ghosts(
            &mut self.viscosity,
            &self.boundaries,
            self.time,
            zero_gradient_bc,
        )?;
        cell_to_face(&self.density, &mut self.rho_face)?;
        self.coefficients_dirty = true;
        self.update_viscous_stiffness();
        Ok(())
    }

    /// The viscous step limit's stiffness for the current μ and ρ_f (they change only
    /// here and at construction); `grad`, free between steps, holds the scratch.
    pub(super) fn update_viscous_stiffness(&mut self) {
        self.viscous_stiffness = viscous_rate(&self.viscosity, &self.rho_face, &mut self.grad);
    }

    /// The flow's time-step limits at the current state ([`crate::timestep`]).
    pub fn max_dt(&self) -> DtLimits {
        let h = self.grid.spacing();
        let mut rate = 0.0;
        for axis in Axis::ALL {
            if !self.grid.is_active(axis) {
                continue;
            }
            let a = axis.index();
            let umax = match axis {
                Axis::X => self.velocity.x.interior_max_abs(),
                Axis::Y => self.velocity.y.interior_max_abs(),
                Axis::Z => self.velocity.z.interior_max_abs(),
            };
            rate += umax / h[a];
        }
        let stiffness = self.viscous_stiffness;
        let advective = if rate > 0.0 {
            self.params.cfl / rate
        } else {
            f64::INFINITY
        };
        // `4S / r`: with S = ½ the Gershgorin bound 2/r itself, which for uniform fluid
        // is the classical `S / (2ν Σ h⁻²)`.
        let viscous = if stiffness > 0.0 {
            4.0 * self.params.viscous_safety / stiffness
        } else {
            f64::INFINITY
        };
        DtLimits {
            advective: DtLimit {
                name: "advective",
                dt: advective,
            },
            viscous: DtLimit {
                name: "viscous",
                dt: viscous,
            },
        }
    }
}
