//! The pressure operator assembled as a faer sparse matrix (CSC), pattern built once.
//!
//! The pattern comes from [`PoissonOperator::pattern`] through
//! `SymbolicSparseColMat::try_new_from_indices` and `SparseColMat::new_from_argsort`; the
//! value order is recorded once (by assembling the entry numbers themselves), so
//! [`PoissonMatrix::refresh`] rewrites the values in place without allocating. The
//! matrix equals the stencil of [`PoissonOperator`] entry for entry; it serves direct or
//! incomplete factorisations, checks and the tests (symmetry, vanishing row sums).

use faer::sparse::{Pair, SparseColMat, SparseColMatRef, SymbolicSparseColMat};

use super::PoissonOperator;
use crate::SolveError;

/// The pressure operator `A` as a faer sparse matrix whose values are refreshed in place.
#[derive(Clone, Debug)]
pub struct PoissonMatrix {
    matrix: SparseColMat<usize, f64>,
    /// For each stored value (CSC order), the position of its entry in the pattern order.
    slot: Vec<usize>,
    values: Vec<f64>,
}

impl PoissonMatrix {
    /// Builds the pattern of `op` and fills the values.
    pub fn new(op: &PoissonOperator) -> Result<PoissonMatrix, SolveError> {
        let pattern = op.pattern();
        let n = op.len();
        let idx: Vec<Pair<usize, usize>> = pattern
            .iter()
            .map(|&(row, col)| Pair { row, col })
            .collect();
        let (symbolic, argsort) = SymbolicSparseColMat::try_new_from_indices(n, n, &idx)
            .map_err(|e| SolveError::Assembly(format!("sparse pattern: {e:?}")))?;
        let order: Vec<f64> = (0..idx.len()).map(|i| i as f64).collect();
        let positions = SparseColMat::new_from_argsort(symbolic.clone(), &argsort, &order)
            .map_err(|e| SolveError::Assembly(format!("sparse values: {e:?}")))?;
        if positions.val().len() != idx.len() {
            return Err(SolveError::Assembly(
                "duplicate entries (a periodic axis of 2 cells); expected at least 3 cells".into(),
            ));
        }
        let slot: Vec<usize> = positions.val().iter().map(|&v| v as usize).collect();
        let matrix = SparseColMat::new_from_argsort(symbolic, &argsort, &vec![0.0; idx.len()])
            .map_err(|e| SolveError::Assembly(format!("sparse values: {e:?}")))?;
        let mut m = PoissonMatrix {
            matrix,
            slot,
            values: vec![0.0; idx.len()],
        };
        m.refresh(op)?;
        Ok(m)
    }

    /// Rewrites the values from `op` (same grid and boundaries as at construction).
    pub fn refresh(&mut self, op: &PoissonOperator) -> Result<(), SolveError> {
        let mut count = 0;
        let values = &mut self.values;
        op.for_each_entry(|_, _, v| {
            if count < values.len() {
                values[count] = v;
            }
            count += 1;
        });
        if count != self.values.len() {
            return Err(SolveError::Assembly(format!(
                "operator has {count} entries, the matrix pattern {}",
                self.values.len()
            )));
        }
        for (dst, &s) in self.matrix.val_mut().iter_mut().zip(&self.slot) {
            *dst = self.values[s];
        }
        Ok(())
    }

    /// The matrix (usable directly as a faer `LinOp`).
    pub fn matrix(&self) -> SparseColMatRef<'_, usize, f64> {
        self.matrix.as_ref()
    }
}
