//! The stencil's kernels on one grid row (the cells of one `(j, k)` along x): the
//! Gauss–Seidel relaxation of one colour and the product `A x`.
//!
//! A row is handed its x weights and, for each active transverse axis (y, then z), the
//! weights and values of its low and high neighbour rows, all as slices of the row's
//! length, so the loop over the row's interior reads them without bounds checks or
//! branches; only its two end cells look across the x boundary. The sum over a cell's
//! neighbours runs x, y, z in that order, as [`super::stencil`] documents.

/// One transverse axis of a row: the weights to the low and high neighbour rows and
/// those rows' values (a row of zeros where the boundary has no neighbour; its weights
/// are 0 there).
#[derive(Clone, Copy)]
pub(crate) struct Across<'a> {
    pub wl: &'a [f64],
    pub xl: &'a [f64],
    pub wh: &'a [f64],
    pub xh: &'a [f64],
}

impl Across<'_> {
    #[inline(always)]
    fn term(&self, i: usize) -> f64 {
        self.wl[i] * self.xl[i] + self.wh[i] * self.xh[i]
    }
}

/// What a row kernel reads besides the row itself.
pub(crate) struct Row<'a> {
    /// Weights to the low and high x neighbours (zeros when x is flat).
    pub wl: &'a [f64],
    pub wh: &'a [f64],
    /// Whether x is periodic (the end cells are then each other's neighbours).
    pub periodic: bool,
    /// The active transverse axes, the first `m` of `across`.
    pub across: [Across<'a>; 2],
    pub m: usize,
}

impl<'a> Row<'a> {
    /// The same row with every slice cut to `n` cells, so that an index below `n` is
    /// checked once.
    #[inline(always)]
    fn cut(&self, n: usize) -> Row<'a> {
        Row {
            wl: &self.wl[..n],
            wh: &self.wh[..n],
            periodic: self.periodic,
            across: self.across.map(|t| Across {
                wl: &t.wl[..n],
                xl: &t.xl[..n],
                wh: &t.wh[..n],
                xh: &t.xh[..n],
            }),
            m: self.m,
        }
    }

    /// The x part of the neighbour sum at `i` from the row's values, wrapping at the
    /// ends when periodic (a missing neighbour's weight is 0).
    #[inline(always)]
    fn x_end(&self, row: &[f64], i: usize) -> f64 {
        let n = row.len();
        let l = if i > 0 {
            row[i - 1]
        } else if self.periodic {
            row[n - 1]
        } else {
            0.0
        };
        let h = if i + 1 < n {
            row[i + 1]
        } else if self.periodic {
            row[0]
        } else {
            0.0
        };
        self.wl[i] * l + self.wh[i] * h
    }

    /// `s` plus the transverse terms at `i`, y before z.
    #[inline(always)]
    fn with_across<const M: usize>(&self, mut s: f64, i: usize) -> f64 {
        for t in &self.across[..M] {
            s += t.term(i);
        }
        s
    }

    /// Sets the cells `i ≡ start (mod 2)` of `row` to their Gauss–Seidel values
    /// `(b_i + Σ_nb w x_nb) / d_i`, with `inv_d` the reciprocal diagonal (0 for a cell
    /// without weights). The cells read only cells of the other parity, so the order of
    /// the updates does not matter.
    pub fn relax(&self, row: &mut [f64], b: &[f64], inv_d: &[f64], start: usize) {
        match self.m {
            0 => self.relax_m::<0>(row, b, inv_d, start),
            1 => self.relax_m::<1>(row, b, inv_d, start),
            _ => self.relax_m::<2>(row, b, inv_d, start),
        }
    }

    #[inline(always)]
    fn relax_m<const M: usize>(&self, row: &mut [f64], b: &[f64], inv_d: &[f64], start: usize) {
        let n = row.len();
        let r = self.cut(n);
        let (b, inv_d) = (&b[..n], &inv_d[..n]);
        if start == 0 {
            let s = r.with_across::<M>(r.x_end(row, 0), 0);
            row[0] = (b[0] + s) * inv_d[0];
        }
        if n > 1 && (n - 1) % 2 == start {
            let l = n - 1;
            let s = r.with_across::<M>(r.x_end(row, l), l);
            row[l] = (b[l] + s) * inv_d[l];
        }
        let mut i = 2 - start;
        while i + 1 < n {
            let s = r.with_across::<M>(r.wl[i] * row[i - 1] + r.wh[i] * row[i + 1], i);
            row[i] = (b[i] + s) * inv_d[i];
            i += 2;
        }
    }

    /// Writes `(A x)_i` of every cell of `row` into `out`, with `d` the diagonal.
    pub fn product(&self, row: &[f64], d: &[f64], out: &mut [f64]) {
        match self.m {
            0 => self.product_m::<0>(row, d, out),
            1 => self.product_m::<1>(row, d, out),
            _ => self.product_m::<2>(row, d, out),
        }
    }

    #[inline(always)]
    fn product_m<const M: usize>(&self, row: &[f64], d: &[f64], out: &mut [f64]) {
        let n = row.len();
        let r = self.cut(n);
        let (d, out) = (&d[..n], &mut out[..n]);
        out[0] = d[0] * row[0] - r.with_across::<M>(r.x_end(row, 0), 0);
        for i in 1..n.saturating_sub(1) {
            let s = r.with_across::<M>(r.wl[i] * row[i - 1] + r.wh[i] * row[i + 1], i);
            out[i] = d[i] * row[i] - s;
        }
        if n > 1 {
            let l = n - 1;
            out[l] = d[l] * row[l] - r.with_across::<M>(r.x_end(row, l), l);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::stencil::{Conductance, Stencil};

    /// A stencil on `n` cells with pseudo-random face conductances in [0.5, 1.5), some
    /// axes periodic and the low z face Dirichlet (as a pressure outlet's).
    fn stencil(n: [usize; 3], periodic: [bool; 3]) -> Stencil {
        let active = n.map(|c| c > 1);
        let mut seed = 12345u64;
        let mut rand = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            0.5 + (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let beta = [0, 1, 2].map(|a| {
            if !active[a] {
                return Vec::new();
            }
            let d = Conductance::face_dims(n, a);
            let mut v: Vec<f64> = (0..d[0] * d[1] * d[2]).map(|_| rand()).collect();
            for k in 0..d[2] {
                for j in 0..d[1] {
                    for i in 0..d[0] {
                        let ijk = [i, j, k];
                        let boundary = ijk[a] == 0 || ijk[a] == n[a];
                        let dirichlet = a == 2 && ijk[a] == 0;
                        if boundary && !periodic[a] && !dirichlet {
                            v[Conductance::face(n, a, ijk)] = 0.0;
                        }
                    }
                }
            }
            v
        });
        let c = Conductance {
            n,
            h: [0.1, 0.2, 0.3],
            active,
            periodic,
            beta,
        };
        let mut s = Stencil::new(n, active, periodic);
        s.refresh(&c);
        s
    }

    /// The row kernels against the matrix entries of [`Stencil::for_each_entry`]: the
    /// product `A x` and one Gauss–Seidel half sweep per colour, on 3-D, 2-D (flat y)
    /// and 1-D grids, periodic and not, with odd and even row lengths (even along the
    /// periodic axes, where an odd count would give two neighbours the same colour).
    #[test]
    fn row_kernels_match_the_matrix_entries() {
        let cases = [
            ([6, 5, 3], [true, false, false]),
            ([5, 4, 4], [false, true, true]),
            ([7, 1, 5], [false, false, false]),
            ([4, 1, 6], [true, false, true]),
            ([9, 1, 1], [false, false, false]),
            ([1, 1, 8], [false, false, false]),
        ];
        for (n, periodic) in cases {
            let s = stencil(n, periodic);
            let len = s.len();
            let x: Vec<f64> = (0..len)
                .map(|c| ((c * 7919) % 101) as f64 / 50.0 - 1.0)
                .collect();
            let b: Vec<f64> = (0..len)
                .map(|c| ((c * 104729) % 97) as f64 / 40.0)
                .collect();
            let mut ax = vec![0.0; len];
            let mut off = vec![0.0; len];
            let mut diag = vec![0.0; len];
            s.for_each_entry(|r, c, v| {
                ax[r] += v * x[c];
                if r == c {
                    diag[r] = v;
                } else {
                    off[r] += v * x[c];
                }
            });
            let mut y = vec![0.0; len];
            s.apply(&x, &mut y);
            for c in 0..len {
                assert!(
                    (y[c] - ax[c]).abs() <= 1e-12 * (1.0 + ax[c].abs()),
                    "{n:?} A x at {c}"
                );
            }
            for colour in 0..2 {
                let mut xs = x.clone();
                let mut tmp = vec![0.0; len];
                s.gauss_seidel_colour(&b, &mut xs, &mut tmp, colour);
                for c in 0..len {
                    let (i, j, k) = (c % n[0], (c / n[0]) % n[1], c / (n[0] * n[1]));
                    let want = if (i + j + k) % 2 == colour {
                        (b[c] - off[c]) / diag[c]
                    } else {
                        x[c]
                    };
                    assert!(
                        (xs[c] - want).abs() <= 1e-12 * (1.0 + want.abs()),
                        "{n:?} colour {colour} at {c}: {} against {want}",
                        xs[c]
                    );
                }
            }
        }
    }
}
