//! The projection step (Chorin 1968; in its volume-averaged, semi-implicit-drag form).
//!
//! With the face fluid fraction ε_f, face density ρ_f, an implicit momentum coefficient
//! `K_f ≥ 0` (kg m⁻³ s⁻¹, a drag `−K u` supplied by the coupling), the factor `s` of the
//! [`crate::Formulation`] on `∇p` and `∇·τ` (`s = ε_f` for model A, 1 for model B) and
//! the explicit terms `R = −ρ_f ∇·(εuu)_a + s^n ∇·τ + ε_f^{n+1} ρ_f g_a + F_a` of
//! equation (3) at time `n`:
//!
//! 1. predictor: `(ε_f^{n+1} + Δt K_f/ρ_f) u* = ε_f^n u^n + Δt R/ρ_f`;
//! 2. pressure: `∇·(β ∇p) = (∇·(ε_f^{n+1} u*) − S)/Δt`,
//!    `β = ε_f s / (ρ_f ε_f + Δt K_f)` (ε_f and s at `n + 1`),
//!    `S = −(ε^{n+1} − ε^n)/Δt` from the fluid continuity `∂ε/∂t + ∇·(εu) = 0`;
//! 3. correction: `u^{n+1} = u* − Δt (β/ε_f) ∇p`, so that `∇·(ε_f u^{n+1}) = S` to the
//!    solver tolerance.
//!
//! Gravity carries `ε_f^{n+1}`, the fraction of the pressure term, so that a fluid at
//! rest in a fixed porous layer keeps `∇p = ρg` (model A) to round-off: the predictor's
//! `Δt ε ρ g / (ρ ε)` and the correction's `Δt ε ∇p / (ρ ε)` cancel.
//! Without particles ε = 1, `K = 0`, `S = 0` and `β = 1/ρ_f`: the classical projection.
//! Only the unknown faces are updated: interior faces, periodic faces and the faces of
//! pressure outlets; walls and inlets keep the normal velocity of their ghost fill.
//! Forward Euler in time (first order), which suits the steady and slowly varying flows
//! of the target scenes; the pressure gradient and `ρ g` sit on the same faces
//! (balanced: a fluid at rest stays at rest).

use crate::Formulation;
use sluice_mesh::{
    AxisVisitor, Boundaries, FaceLocation, FaceVelocity, Field, MeshError, PatchKind, Side,
    StaggeredVector,
};

/// Marks the unknown faces of each component: 1 on interior faces, on face 0 of a
/// periodic axis and on pressure-outlet faces; 0 on walls, inlets and flat components.
pub fn unknown_faces(boundaries: &Boundaries, mask: &mut StaggeredVector) {
    struct Unknown<'a> {
        boundaries: &'a Boundaries,
        mask: &'a mut StaggeredVector,
    }
    impl AxisVisitor for Unknown<'_> {
        fn visit<L: FaceLocation>(&mut self) {
            unknown_axis(self.boundaries, L::of_mut(self.mask));
        }
    }
    StaggeredVector::visit_axes(&mut Unknown { boundaries, mask });
}

fn unknown_axis<L: FaceLocation>(boundaries: &Boundaries, mask: &mut Field<L>) {
    let axis = L::AXIS;
    let a = axis.index();
    let grid = mask.grid().clone();
    mask.fill(0.0);
    if !grid.is_active(axis) {
        return;
    }
    let n = grid.n(axis) as isize;
    let periodic = boundaries.is_periodic_axis(axis);
    let [ub, vb] = axis.others();
    mask.par_set_interior(|ijk| {
        let s = ijk[a];
        if s > 0 && s < n {
            return 1.0;
        }
        if periodic {
            return if s == 0 { 1.0 } else { 0.0 };
        }
        let side = Side::new(axis, s == n);
        let t = [ijk[ub.index()] as usize, ijk[vb.index()] as usize];
        match boundaries.kind_at(side, t) {
            PatchKind::PressureOutlet { .. } => 1.0,
            _ => 0.0,
        }
    });
}

/// Inputs of the predictor on the faces.
pub struct PredictorTerms<'a> {
    /// `∇·(εuu)` (m s⁻²).
    pub advection: &'a FaceVelocity,
    /// `∇·τ` (N m⁻³).
    pub viscous: &'a FaceVelocity,
    /// Face density ρ_f (kg m⁻³).
    pub density: &'a StaggeredVector,
    /// Gravity (m s⁻²).
    pub gravity: [f64; 3],
    /// Which phase carries `∇p` and `∇·τ` ([`crate::Formulation`]).
    pub formulation: Formulation,
    /// External force per unit volume (N m⁻³).
    pub source: Option<&'a StaggeredVector>,
    /// Implicit coefficient `K_f` (kg m⁻³ s⁻¹).
    pub implicit: Option<&'a StaggeredVector>,
    /// Face fluid fraction at `n` and `n + 1`.
    pub eps: Option<(&'a StaggeredVector, &'a StaggeredVector)>,
    /// Unknown-face mask from [`unknown_faces`].
    pub mask: &'a StaggeredVector,
    /// Mass-consistent form ([`crate::momentum::consistent`]): the control-volume
    /// masses `M^n` and `M*` (kg m⁻³, ε included); `advection` is then `∇·(m u)`
    /// (kg m⁻² s⁻²) and the predictor is
    /// `(M* + Δt K_f) u* = M^n u^n + Δt(−∇·(m u) + ε_f ∇·τ + ρ_f g + F)`.
    /// `None`: the advective form above.
    pub mass: Option<(&'a StaggeredVector, &'a StaggeredVector)>,
}

/// Step 1: `u*` on the unknown faces from `u` (other faces are copied). Errors when
/// `star` lies on another grid than `u`.
pub fn predict(
    u: &FaceVelocity,
    terms: &PredictorTerms<'_>,
    dt: f64,
    star: &mut FaceVelocity,
) -> Result<(), MeshError> {
    struct Predict<'a, 'b> {
        u: &'a FaceVelocity,
        terms: &'a PredictorTerms<'b>,
        dt: f64,
        star: &'a mut FaceVelocity,
        result: Result<(), MeshError>,
    }
    impl AxisVisitor for Predict<'_, '_> {
        fn visit<L: FaceLocation>(&mut self) {
            if self.result.is_ok() {
                self.result = predict_axis::<L>(self.u, self.terms, self.dt, self.star);
            }
        }
    }
    let mut visitor = Predict {
        u,
        terms,
        dt,
        star,
        result: Ok(()),
    };
    StaggeredVector::visit_axes(&mut visitor);
    visitor.result
}

fn predict_axis<L: FaceLocation>(
    u: &FaceVelocity,
    t: &PredictorTerms<'_>,
    dt: f64,
    star: &mut FaceVelocity,
) -> Result<(), MeshError> {
    let (u, star) = (L::of(u), L::of_mut(star));
    let a = L::AXIS.index();
    let (adv, visc, rho, mask) = (
        L::of(t.advection),
        L::of(t.viscous),
        L::of(t.density),
        L::of(t.mask),
    );
    let src = t.source.map(L::of);
    let imp = t.implicit.map(L::of);
    let eps = t.eps.map(|(o, n)| (L::of(o), L::of(n)));
    let mass = t.mass.map(|(o, n)| (L::of(o), L::of(n)));
    let g = t.gravity[a];
    let formulation = t.formulation;
    star.copy_from(u)?;
    star.par_rows_mut(|j, k, row| {
        let n = row.len();
        let at = |f| row_of(f, j, k, n);
        let (u0, m, ad, vi, rh) = (at(u), at(mask), at(adv), at(visc), at(rho));
        let src = src.map(at);
        let imp = imp.map(at);
        let eps = eps.map(|(o, e)| (at(o), at(e)));
        let mass = mass.map(|(o, e)| (at(o), at(e)));
        for (i, v) in row.iter_mut().enumerate() {
            let un = u0[i];
            if m[i] == 0.0 {
                *v = un;
                continue;
            }
            let r = rh[i];
            let (e_old, e_new) = eps.map_or((1.0, 1.0), |(o, e)| (o[i], e[i]));
            let kf = imp.map_or(0.0, |f| f[i]);
            let force = src.map_or(0.0, |s| s[i]);
            let stress = formulation.stress_factor(e_old);
            let weight = r * g * e_new;
            *v = if let Some((m_old, m_new)) = mass {
                let rhs = -ad[i] + stress * vi[i] + weight + force;
                (m_old[i] * un + dt * rhs) / (m_new[i] + dt * kf)
            } else {
                let rhs = -r * ad[i] + stress * vi[i] + weight + force;
                (e_old * un + dt * rhs / r) / (e_new + dt * kf / r)
            };
        }
    });
    Ok(())
}

/// `out = a b` sample by sample, by rows.
fn product_axis<L: FaceLocation>(a: &Field<L>, b: &Field<L>, out: &mut Field<L>) {
    out.par_rows_mut(|j, k, row| {
        let n = row.len();
        let (a, b) = (row_of(a, j, k, n), row_of(b, j, k, n));
        for (i, v) in row.iter_mut().enumerate() {
            *v = a[i] * b[i];
        }
    });
}

/// The interior samples of row `(j, k)` of `f` (`n` of them).
fn row_of<L: FaceLocation>(f: &Field<L>, j: isize, k: isize, n: usize) -> &[f64] {
    f.line(0, j, k, n)
}

/// The pressure coefficient `β = ε_f s / (ρ_f ε_f + Δt K_f)` on every face (`s` the
/// [`Formulation`]'s factor on `∇p`: ε_f for model A, 1 for model B).
pub fn pressure_coefficient(
    density: &StaggeredVector,
    implicit: Option<&StaggeredVector>,
    eps_new: Option<&StaggeredVector>,
    formulation: Formulation,
    dt: f64,
    beta: &mut StaggeredVector,
) {
    struct Coefficient<'a> {
        density: &'a StaggeredVector,
        implicit: Option<&'a StaggeredVector>,
        eps_new: Option<&'a StaggeredVector>,
        formulation: Formulation,
        dt: f64,
        beta: &'a mut StaggeredVector,
    }
    impl AxisVisitor for Coefficient<'_> {
        fn visit<L: FaceLocation>(&mut self) {
            coefficient_axis(
                L::of(self.density),
                self.implicit.map(L::of),
                self.eps_new.map(L::of),
                self.formulation,
                self.dt,
                L::of_mut(self.beta),
            );
        }
    }
    StaggeredVector::visit_axes(&mut Coefficient {
        density,
        implicit,
        eps_new,
        formulation,
        dt,
        beta,
    });
}

fn coefficient_axis<L: FaceLocation>(
    rho: &Field<L>,
    imp: Option<&Field<L>>,
    eps: Option<&Field<L>>,
    formulation: Formulation,
    dt: f64,
    beta: &mut Field<L>,
) {
    beta.par_rows_mut(|j, k, row| {
        let n = row.len();
        let at = |f| row_of(f, j, k, n);
        let r = at(rho);
        let eps = eps.map(at);
        let imp = imp.map(at);
        for (i, v) in row.iter_mut().enumerate() {
            let e = eps.map_or(1.0, |f| f[i]);
            let kf = imp.map_or(0.0, |f| f[i]);
            *v = e * formulation.stress_factor(e) / (r[i] * e + dt * kf);
        }
    });
}

/// Step 3: `u = u* − Δt (β/ε_f) ∇p` on the unknown faces, `grad` the face gradient of
/// the ghost-filled pressure.
pub fn correct(
    star: &FaceVelocity,
    grad: &StaggeredVector,
    beta: &StaggeredVector,
    eps_new: Option<&StaggeredVector>,
    mask: &StaggeredVector,
    dt: f64,
    u: &mut FaceVelocity,
) {
    struct Correct<'a> {
        star: &'a FaceVelocity,
        grad: &'a StaggeredVector,
        beta: &'a StaggeredVector,
        eps_new: Option<&'a StaggeredVector>,
        mask: &'a StaggeredVector,
        dt: f64,
        u: &'a mut FaceVelocity,
    }
    impl AxisVisitor for Correct<'_> {
        fn visit<L: FaceLocation>(&mut self) {
            correct_axis(
                L::of(self.star),
                L::of(self.grad),
                L::of(self.beta),
                self.eps_new.map(L::of),
                L::of(self.mask),
                self.dt,
                L::of_mut(self.u),
            );
        }
    }
    StaggeredVector::visit_axes(&mut Correct {
        star,
        grad,
        beta,
        eps_new,
        mask,
        dt,
        u,
    });
}

fn correct_axis<L: FaceLocation>(
    star: &Field<L>,
    grad: &Field<L>,
    beta: &Field<L>,
    eps: Option<&Field<L>>,
    mask: &Field<L>,
    dt: f64,
    u: &mut Field<L>,
) {
    u.par_rows_mut(|j, k, row| {
        let n = row.len();
        let at = |f| row_of(f, j, k, n);
        let (st, gr, be, m) = (at(star), at(grad), at(beta), at(mask));
        let eps = eps.map(at);
        for (i, v) in row.iter_mut().enumerate() {
            *v = if m[i] == 0.0 {
                st[i]
            } else {
                let e = eps.map_or(1.0, |f| f[i]);
                st[i] - dt * be[i] / e * gr[i]
            };
        }
    });
}

/// `φ = ε_f u` on every face (the volume flux per unit area, m s⁻¹).
pub fn face_flux(u: &FaceVelocity, eps: &StaggeredVector, out: &mut FaceVelocity) {
    struct Product<'a> {
        u: &'a FaceVelocity,
        eps: &'a StaggeredVector,
        out: &'a mut FaceVelocity,
    }
    impl AxisVisitor for Product<'_> {
        fn visit<L: FaceLocation>(&mut self) {
            product_axis(L::of(self.eps), L::of(self.u), L::of_mut(self.out));
        }
    }
    StaggeredVector::visit_axes(&mut Product { u, eps, out });
}
