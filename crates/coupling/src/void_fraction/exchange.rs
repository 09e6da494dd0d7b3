//! The particle ↔ cell exchange: the void fraction, gather and spread with one kernel.

use sluice_mesh::{CellField, Grid, Real, Vec3};

use super::cells::{read_interior, write_interior};
use super::floor::{Floor, at_floor};
use super::{ParticleKernel, ParticleMap, VoidFractionError, VoidFractionInfo, VoidFractionMethod};

/// The void fraction of Li & Li (2017), eq. (6), and the exchange between particles and
/// cells, all through one [`ParticleKernel`] and one [`ParticleMap`] per fluid step:
///
/// - [`ParticleExchange::update`]: rebuilds the map and writes
///   `ε_c = max(1 − V_s,c / V_cell, ε_min)`, `V_s = S(Σ_p w_p V_p,in)`, with the solid
///   the floor would cut moved to cells with room (see the `floor` module), so
///   `Σ_c (1 − ε_c) V_cell = Σ_p V_p,in` to round-off;
/// - [`ParticleExchange::spread`]: `out_c = (S Σ_p w_p values_p)_c`, per cell (divide by
///   `V_cell` for a density); `Σ_c out_c = Σ_p values_p` (Newton's third law);
/// - [`ParticleExchange::gather`]: `out_p = Σ_c w_pc (S field)_c`, the transpose of
///   spread: `Σ_c spread(a)_c f_c = Σ_p a_p gather(f)_p`.
///
/// Every buffer is kept between steps: once warm, a step allocates nothing of its own
/// (rayon's job queue adds a small block now and then when called from outside its
/// pool). Results are
/// the same on any number of threads (the map and the smoothing are computed per
/// particle and per cell, spread sums in particle order, the floor is serial).
#[derive(Debug)]
pub struct ParticleExchange {
    kernel: Box<dyn ParticleKernel>,
    min_void_fraction: Real,
    map: ParticleMap,
    /// Solid volume per linear cell (m³) of the last update, after the floor.
    solid: Vec<Real>,
    /// A cell array for gather and spread.
    buffer: Vec<Real>,
    /// The second buffer of the smoothing.
    work: Vec<Real>,
    floor: Floor,
}

impl ParticleExchange {
    /// An exchange with `kernel` and the floor `min_void_fraction` ε_min of eq. (6),
    /// which must lie in (0, 1). Li & Li set it "slightly larger than 0". Drag laws grow
    /// without bound as ε → 0 (the Du Plessis–Masliyah β of eq. (12) as 1/ε), while a
    /// random packing of spheres averages ε ≈ 0.36–0.4 and only cells smaller than a
    /// sphere come near 0 (the floor then moves their solid to their neighbours).
    pub fn new(
        kernel: Box<dyn ParticleKernel>,
        min_void_fraction: Real,
    ) -> Result<ParticleExchange, VoidFractionError> {
        if !(min_void_fraction > 0.0 && min_void_fraction < 1.0) {
            return Err(VoidFractionError::InvalidMinVoidFraction(min_void_fraction));
        }
        Ok(ParticleExchange {
            kernel,
            min_void_fraction,
            map: ParticleMap::new(),
            solid: Vec::new(),
            buffer: Vec::new(),
            work: Vec::new(),
            floor: Floor::default(),
        })
    }

    /// [`ParticleExchange::new`] with the kernel of `method`.
    pub fn with_method(
        method: VoidFractionMethod,
        min_void_fraction: Real,
    ) -> Result<ParticleExchange, VoidFractionError> {
        ParticleExchange::new(method.kernel()?, min_void_fraction)
    }

    /// The kernel.
    pub fn kernel(&self) -> &dyn ParticleKernel {
        self.kernel.as_ref()
    }

    /// The floor ε_min of eq. (6).
    pub fn min_void_fraction(&self) -> Real {
        self.min_void_fraction
    }

    /// The map of the last [`ParticleExchange::update`].
    pub fn map(&self) -> &ParticleMap {
        &self.map
    }

    /// The solid volume per cell (m³, linear cell order) of the last update, after
    /// smoothing and the floor: `(1 − ε_c) V_cell` before ε is rounded to the floor.
    pub fn solid_volume(&self) -> &[Real] {
        &self.solid
    }

    /// Rebuilds the map of the spheres `centres`, `radii` on the grid of
    /// `void_fraction` and writes ε into its interior (ghosts are left as they are).
    ///
    /// Errors (naming the particle and the value) on a negative or non-finite radius, a
    /// non-finite centre or one outside the domain, on slices of different lengths, and
    /// when the domain cannot hold the solid with every cell at the floor.
    pub fn update(
        &mut self,
        centres: &[Vec3],
        radii: &[Real],
        void_fraction: &mut CellField,
    ) -> Result<VoidFractionInfo, VoidFractionError> {
        let grid = void_fraction.grid().clone();
        self.map
            .rebuild(self.kernel.as_ref(), &grid, centres, radii)?;
        self.solid.resize(grid.cell_count(), 0.0);
        self.map.scatter(self.map.volumes(), &mut self.solid);
        if self.kernel.smooths() {
            self.kernel.smooth(&grid, &mut self.solid, &mut self.work);
        }
        let v_cell = grid.cell_volume();
        let capacity = (1.0 - self.min_void_fraction) * v_cell;
        let floor = self
            .floor
            .apply(&grid, &mut self.solid, capacity, self.min_void_fraction)?;
        let eps_min = self.min_void_fraction;
        write_interior(&self.solid, void_fraction, |s| {
            (1.0 - s / v_cell).max(eps_min)
        });
        let smallest = self
            .solid
            .iter()
            .map(|&s| (1.0 - s / v_cell).max(eps_min))
            .fold(1.0, Real::min);
        Ok(VoidFractionInfo {
            solid_volume: self.map.total_volume(),
            moved_volume: floor.moved,
            cells_at_floor: self
                .solid
                .iter()
                .filter(|&&s| at_floor(s, capacity))
                .count(),
            smallest_void_fraction: smallest,
            floor_sweeps: floor.sweeps,
        })
    }

    /// The grid of the map, checked against `grid`.
    fn check_grid(&self, grid: &Grid, what: &str) -> Result<(), VoidFractionError> {
        match self.map.grid() {
            None => Err(VoidFractionError::Mismatch(format!(
                "{what} before any update: no particle map yet"
            ))),
            Some(g) if g != grid => Err(VoidFractionError::Mismatch(format!(
                "{what} with a field on a {:?} grid; the map was built on a {:?} grid",
                grid.cells(),
                g.cells()
            ))),
            Some(_) => Ok(()),
        }
    }

    /// Errors unless `len` is the number of mapped particles.
    fn check_len(&self, len: usize, what: &str) -> Result<(), VoidFractionError> {
        if len == self.map.len() {
            Ok(())
        } else {
            Err(VoidFractionError::Mismatch(format!(
                "{what} of {len} particle values; the map holds {} particles",
                self.map.len()
            )))
        }
    }

    /// For each particle `p`, `out_p = Σ_c w_pc (S field)_c`: the cell field seen by the
    /// particle (a weighted mean, the weights summing to 1), with the same weights and
    /// smoothing as [`ParticleExchange::spread`], of which it is the transpose. Ghosts of
    /// `field` are not read. Takes `&mut self` for the smoothing's workspace. Errors when
    /// `field` is on another grid than the last update or `out` is not one value per
    /// particle.
    pub fn gather(&mut self, field: &CellField, out: &mut [Real]) -> Result<(), VoidFractionError> {
        self.check_grid(field.grid(), "gather")?;
        self.check_len(out.len(), "gather")?;
        // The interior in linear cell order: the map's cells index it directly.
        let grid = field.grid();
        self.buffer.resize(grid.cell_count(), 0.0);
        read_interior(field, &mut self.buffer);
        if self.kernel.smooths() {
            self.kernel.smooth(grid, &mut self.buffer, &mut self.work);
        }
        let buffer = &self.buffer;
        self.map.gather_with(|c| buffer[c], out);
        Ok(())
    }

    /// Writes into the interior of `out` (ghosts are left as they are), for each cell
    /// `c`, `(S Σ_p w_p values_p)_c`: the particles' values shared among cells with the
    /// weights of the void fraction, in units of "per cell" (divide by `V_cell` for a
    /// density). The sum over cells equals `Σ_p values_p` to round-off, so a force spread
    /// to the fluid balances the force on the particles exactly. Errors when `out` is on
    /// another grid than the last update or `values` is not one value per particle.
    pub fn spread(
        &mut self,
        values: &[Real],
        out: &mut CellField,
    ) -> Result<(), VoidFractionError> {
        self.check_grid(out.grid(), "spread")?;
        self.check_len(values.len(), "spread")?;
        let grid = out.grid();
        self.buffer.resize(grid.cell_count(), 0.0);
        self.map.scatter(values, &mut self.buffer);
        if self.kernel.smooths() {
            self.kernel.smooth(grid, &mut self.buffer, &mut self.work);
        }
        write_interior(&self.buffer, out, |v| v);
        Ok(())
    }
}
