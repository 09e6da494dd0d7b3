//! The mass flux of a two-phase step from the VOF fluxes, `m = ρ_g φ + (ρ_l − ρ_g) F_γ`,
//! its ghost rule, and the check that the control-volume masses stay positive.

use sluice_mesh::{
    Axis, AxisVisitor, Bc, Boundaries, FaceLocation, Field, MeshError, PatchKind, Side,
    StaggeredVector, fill_ghosts,
};

use crate::FlowError;

/// Ghost rule of the mass flux: a boundary face keeps its value (normal component),
/// tangential ghosts copy the interior (only an outlet's control volume reads them).
fn mass_flux_rule(component: Axis) -> impl Fn(&PatchKind, Side, f64) -> Bc + Copy {
    move |_, side, _| {
        if side.axis() == component {
            Bc::Extrapolate
        } else {
            Bc::Neumann(0.0)
        }
    }
}

/// `out = a + b` on every interior face.
pub(super) fn add_into(a: &StaggeredVector, b: &StaggeredVector, out: &mut StaggeredVector) {
    struct Sum<'a> {
        a: &'a StaggeredVector,
        b: &'a StaggeredVector,
        out: &'a mut StaggeredVector,
    }
    impl AxisVisitor for Sum<'_> {
        fn visit<L: FaceLocation>(&mut self) {
            let (a, b) = (L::of(self.a), L::of(self.b));
            L::of_mut(self.out).par_set_interior(|[i, j, k]| a.get(i, j, k) + b.get(i, j, k));
        }
    }
    StaggeredVector::visit_axes(&mut Sum { a, b, out });
}

/// `out = a b` on every interior face (the volume flux `ε_f u`).
pub(super) struct Product<'a> {
    /// The first factor.
    pub a: &'a StaggeredVector,
    /// The second factor.
    pub b: &'a StaggeredVector,
    /// The product.
    pub out: &'a mut StaggeredVector,
}

impl AxisVisitor for Product<'_> {
    fn visit<L: FaceLocation>(&mut self) {
        let (a, b) = (L::of(self.a), L::of(self.b));
        L::of_mut(self.out).par_set_interior(|[i, j, k]| a.get(i, j, k) * b.get(i, j, k));
    }
}

/// The face mass flux `m = ρ_g φ + (ρ_l − ρ_g) F_γ` of the step, ghosts filled with
/// [`mass_flux_rule`] at `time`.
pub(super) struct MassStep<'a> {
    /// The volume flux φ (m s⁻¹).
    pub flux: &'a StaggeredVector,
    /// The liquid volume flux F_γ of the interface scheme (m s⁻¹).
    pub liquid_flux: &'a StaggeredVector,
    /// ρ_g (kg m⁻³).
    pub rho_gas: f64,
    /// ρ_l − ρ_g (kg m⁻³).
    pub delta_rho: f64,
    /// The boundaries of the ghost fill.
    pub boundaries: &'a Boundaries,
    /// The time of the ghost fill (s).
    pub time: f64,
    /// The mass flux (kg m⁻² s⁻¹).
    pub mass_flux: &'a mut StaggeredVector,
    /// The first failed ghost fill.
    pub result: Result<(), MeshError>,
}

impl AxisVisitor for MassStep<'_> {
    fn visit<L: FaceLocation>(&mut self) {
        let out = L::of_mut(self.mass_flux);
        mass_flux_axis(
            L::of(self.flux),
            L::of(self.liquid_flux),
            self.rho_gas,
            self.delta_rho,
            out,
        );
        if self.result.is_ok() {
            let rule = mass_flux_rule(L::AXIS);
            self.result = fill_ghosts(out, self.boundaries, self.time, rule);
        }
    }
}

/// The control-volume masses after the step, `M* = M^n − Δt ∇·m_cv`: `mass_new` holds
/// `∇·m_cv` on entry ([`crate::momentum::control_volume_mass_change`]).
pub(super) struct MassAfter<'a> {
    /// `M^n` (kg m⁻³).
    pub mass_old: &'a StaggeredVector,
    /// The step (s).
    pub dt: f64,
    /// `∇·m_cv` on entry, `M*` on return (kg m⁻³).
    pub mass_new: &'a mut StaggeredVector,
}

impl AxisVisitor for MassAfter<'_> {
    fn visit<L: FaceLocation>(&mut self) {
        let (m_old, dt) = (L::of(self.mass_old), self.dt);
        L::of_mut(self.mass_new).par_for_each_interior_mut(|[i, j, k], v| {
            *v = m_old.get(i, j, k) - dt * *v;
        });
    }
}

fn mass_flux_axis<L: FaceLocation>(
    phi: &Field<L>,
    liquid: &Field<L>,
    rho_gas: f64,
    delta_rho: f64,
    out: &mut Field<L>,
) {
    out.par_rows_mut(|j, k, row| {
        let n = row.len();
        let (phi, liquid) = (phi.line(0, j, k, n), liquid.line(0, j, k, n));
        for (i, v) in row.iter_mut().enumerate() {
            *v = rho_gas * phi[i] + delta_rho * liquid[i];
        }
    });
}

/// The control-volume masses after the step must stay positive: a step far beyond the
/// interface limit would empty a control volume.
pub(super) fn check_positive(m: &StaggeredVector, step: u64) -> Result<(), FlowError> {
    let bad = |v: f64| !(v > 0.0 && v.is_finite());
    let found =
        m.x.find_interior(bad)
            .or_else(|| m.y.find_interior(bad))
            .or_else(|| m.z.find_interior(bad));
    match found {
        None => Ok(()),
        Some((sample, value)) if !value.is_finite() => Err(FlowError::NonFinite {
            field: "control-volume mass",
            sample,
            step,
            value,
        }),
        Some((sample, value)) => Err(FlowError::InvalidInput(format!(
            "step {step}: control-volume mass {value} kg/m³ at face {sample:?}; the time step is too large"
        ))),
    }
}
