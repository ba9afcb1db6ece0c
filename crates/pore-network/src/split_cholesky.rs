//! The sparse Cholesky solve of a symmetric positive-definite system given as its upper
//! triangle in a nested-dissection order, on faer — for large systems split at the order's top
//! separator so that the two halves are factorised at once on two cores.
//!
//! With the unknowns ordered [A, B, S] (the two halves, then their separator; A and B not
//! coupled), each half with the separator is a principal block of K with its own factor:
//!
//! ```text
//!     | K_AA   0    K_AS |         | K_AA  K_AS |                 | L_A    0    |
//! K = |  0    K_BB  K_BS |   M_A = | K_SA  K_SS | = L_MA L_MAᵀ,   L_MA = | W_Aᵀ  L_FA  |
//!     | K_SA  K_SB  K_SS |
//! ```
//!
//! so L_FA L_FAᵀ = K_SS − K_SA K_AA⁻¹ K_AS, and likewise for B. The separator's Schur complement
//! is S̃ = K_SS − K_SA K_AA⁻¹ K_AS − K_SB K_BB⁻¹ K_BS = L_FA L_FAᵀ + L_FB L_FBᵀ − K_SS (dense; on
//! a lattice S is a lattice line), and a solve is, with each half on its own rayon task,
//!
//! ```text
//! [z_A; t_A] = L_MA⁻¹ [b_A; 0]            (so W_Aᵀ z_A = −L_FA t_A)
//! x_S = S̃⁻¹ (b_S + L_FA t_A + L_FB t_B)
//! [x_A; x_S] = L_MA⁻ᵀ [z_A; L_FAᵀ x_S]    (x_A = L_A⁻ᵀ (z_A − W_A x_S))
//! ```
//!
//! Every factorisation, product and triangular solve is called with `Par::Seq` (none of faer's
//! global-parallelism entry points), so the bits are the same on one thread or two (the two
//! tasks do not share data). The backward pass recovers x_S from L_FAᵀ x_S inside faer's
//! solve, a round trip that costs round-off only. Systems below [`SPLIT_MIN`] unknowns, whose
//! order has no top split or whose separator exceeds 2 √n, are factorised whole.

use crate::Error;
use crate::huge_pages::HugePageValues;
use crate::nested_dissection::TopSplit;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor::{cholesky_in_place, cholesky_in_place_scratch};
use faer::linalg::matmul::matmul;
use faer::linalg::matmul::triangular::{BlockStructure, matmul as triangular_matmul};
use faer::linalg::triangular_solve::{
    solve_lower_triangular_in_place, solve_upper_triangular_in_place,
};
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::linalg::cholesky::supernodal::{SupernodalLltRef, SymbolicSupernodalCholesky};
use faer::sparse::linalg::cholesky::{
    CholeskySymbolicParams, SymbolicCholesky, SymbolicCholeskyRaw, SymmetricOrdering,
    factorize_symbolic_cholesky,
};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{Accum, Conj, Mat, MatMut, MatRef, Par, Side};

/// One thread per factorisation: faer's own parallel factorisation was slower on the shared
/// two-core machine, and the split gives the two cores independent halves instead.
const PAR: Par = Par::Seq;

/// Systems of at least this many unknowns are split at their top separator.
pub(crate) const SPLIT_MIN: usize = 8192;

/// faer's error as this crate's.
fn solve_error(e: impl std::fmt::Debug) -> Error {
    Error::LinearSolve { step: 0, reason: format!("{e:?}") }
}

/// A column vector over a slice.
fn column(x: &[f64]) -> MatRef<'_, f64> {
    MatRef::from_column_major_slice(x, x.len(), 1)
}

/// A mutable column vector over a slice.
fn column_mut(x: &mut [f64]) -> MatMut<'_, f64> {
    let n = x.len();
    MatMut::from_column_major_slice_mut(x, n, 1)
}

/// The Cholesky factor of one upper triangle (CSC, rows sorted in each column) with faer, in
/// the given order (`SymmetricOrdering::Identity`), its pattern, symbolic factorisation, factor
/// values and scratch kept for refactorisation.
struct Factor {
    /// Column offsets of the upper triangle.
    col_ptr: Vec<usize>,
    /// Row indices of the upper triangle.
    row_idx: Vec<usize>,
    /// faer's symbolic factorisation.
    symbolic: SymbolicCholesky<usize>,
    /// The factor's values.
    values: HugePageValues,
    /// Scratch for the numeric factorisation and the solves.
    work: MemBuffer,
}

impl Factor {
    /// The symbolic factorisation of the pattern (faer's choice of simplicial or supernodal,
    /// or always supernodal when `supernodal`).
    fn new(col_ptr: Vec<usize>, row_idx: Vec<usize>, supernodal: bool) -> Result<Self, Error> {
        let n = col_ptr.len() - 1;
        let pattern = SymbolicSparseColMatRef::new_checked(n, n, &col_ptr, None, &row_idx);
        let mut params = CholeskySymbolicParams::default();
        if supernodal {
            params.supernodal_flop_ratio_threshold = SupernodalThreshold::FORCE_SUPERNODAL;
        }
        // faer reads the upper triangle as given (`Identity`: no permuted copy).
        let symbolic =
            factorize_symbolic_cholesky(pattern, Side::Upper, SymmetricOrdering::Identity, params)
                .map_err(solve_error)?;
        let work = MemBuffer::try_new(
            symbolic
                .factorize_numeric_llt_scratch::<f64>(PAR, Default::default())
                .or(symbolic.solve_in_place_scratch::<f64>(1, PAR)),
        )
        .map_err(solve_error)?;
        let values = HugePageValues::zeroed(symbolic.len_val());
        Ok(Factor { col_ptr, row_idx, symbolic, values, work })
    }

    /// Unknowns.
    fn size(&self) -> usize {
        self.col_ptr.len() - 1
    }

    /// The numeric factorisation of the triangle with these values.
    fn factorize(&mut self, values: &[f64]) -> Result<(), Error> {
        let n = self.size();
        let pattern =
            SymbolicSparseColMatRef::new_checked(n, n, &self.col_ptr, None, &self.row_idx);
        self.symbolic
            .factorize_numeric_llt::<f64>(
                self.values.as_mut_slice(),
                SparseColMatRef::new(pattern, values),
                Side::Upper,
                Default::default(),
                PAR,
                MemStack::new(&mut self.work),
                Default::default(),
            )
            .map_err(solve_error)?;
        Ok(())
    }

    /// Solves K x = b in place (after [`Factor::factorize`]).
    fn solve(&mut self, b: &mut [f64]) {
        faer::sparse::linalg::cholesky::LltRef::new(&self.symbolic, self.values.as_slice())
            .solve_in_place_with_conj(Conj::No, column_mut(b), PAR, MemStack::new(&mut self.work));
    }

    /// The supernodal factor (the halves are factorised supernodally).
    fn supernodal(&self) -> SupernodalLltRef<'_, usize, f64> {
        SupernodalLltRef::new(supernodal(&self.symbolic), self.values.as_slice())
    }

    /// x ← L⁻¹ x.
    fn l_solve(&mut self, x: &mut [f64]) {
        SupernodalLltRef::new(supernodal(&self.symbolic), self.values.as_slice())
            .l_solve_with_conj(Conj::No, column_mut(x), PAR, MemStack::new(&mut self.work));
    }

    /// x ← L⁻ᵀ x.
    fn l_transpose_solve(&mut self, x: &mut [f64]) {
        SupernodalLltRef::new(supernodal(&self.symbolic), self.values.as_slice())
            .l_transpose_solve_with_conj(
                Conj::No,
                column_mut(x),
                PAR,
                MemStack::new(&mut self.work),
            );
    }
}

/// The supernodal structure of a symbolic factorisation made with `FORCE_SUPERNODAL`.
fn supernodal(symbolic: &SymbolicCholesky<usize>) -> &SymbolicSupernodalCholesky<usize> {
    match symbolic.raw() {
        SymbolicCholeskyRaw::Supernodal(s) => s,
        SymbolicCholeskyRaw::Simplicial(_) => unreachable!("halves are factorised supernodally"),
    }
}

/// One half of a split system with the separator: M = [[K_XX, K_XS], [K_SX, K_SS]].
struct Half {
    /// Unknowns of the half (without the separator).
    own: usize,
    /// Per value of M's upper triangle, its place in the whole system's values.
    source: Vec<usize>,
    /// M's upper-triangle values.
    values: Vec<f64>,
    /// M's factor.
    factor: Factor,
    /// L_F: the separator block of M's factor (lower triangle, dense).
    tail: Mat<f64>,
    /// L_F L_Fᵀ = K_SS − K_SX K_XX⁻¹ K_XS (lower triangle).
    complement: Mat<f64>,
    /// [z; t] of the forward pass, kept for the backward pass.
    rhs: Vec<f64>,
    /// L_F t (= −W_Xᵀ z).
    coupling: Vec<f64>,
}

impl Half {
    /// The half whose own unknowns are `first..first + own` of a system of `n` unknowns with
    /// `separator` unknowns last: its pattern taken from the system's upper triangle.
    fn new(
        col_ptr: &[usize],
        row_idx: &[usize],
        first: usize,
        own: usize,
        separator: usize,
    ) -> Result<Self, Error> {
        let n = col_ptr.len() - 1;
        let s0 = n - separator;
        let local = |k: usize| {
            if (first..first + own).contains(&k) {
                Some(k - first)
            } else if k >= s0 {
                Some(own + k - s0)
            } else {
                None
            }
        };
        let (mut half_ptr, mut half_rows, mut source) = (vec![0], Vec::new(), Vec::new());
        for k in (first..first + own).chain(s0..n) {
            for (e, &row) in row_idx.iter().enumerate().take(col_ptr[k + 1]).skip(col_ptr[k]) {
                if let Some(r) = local(row) {
                    half_rows.push(r);
                    source.push(e);
                }
            }
            half_ptr.push(half_rows.len());
        }
        let values = vec![0.0; source.len()];
        let factor = Factor::new(half_ptr, half_rows, true)?;
        Ok(Half {
            own,
            source,
            values,
            factor,
            tail: Mat::zeros(separator, separator),
            complement: Mat::zeros(separator, separator),
            rhs: vec![0.0; own + separator],
            coupling: vec![0.0; separator],
        })
    }

    /// Factorises M with the system's values, then forms L_F and L_F L_Fᵀ.
    fn factorize(&mut self, values: &[f64]) -> Result<(), Error> {
        for (v, &e) in self.values.iter_mut().zip(&self.source) {
            *v = values[e];
        }
        self.factor.factorize(&self.values)?;
        let own = self.own;
        let l = self.factor.supernodal();
        let symbolic = l.symbolic();
        for s in (0..symbolic.n_supernodes()).rev() {
            let node = l.supernode(s);
            let (start, block) = (node.start(), node.val());
            let width = block.ncols();
            if start + width <= own {
                break;
            }
            for c in start.max(own)..start + width {
                let j = c - start;
                // Rows of the diagonal block at or below the diagonal, then the pattern's.
                for r in j..width {
                    self.tail[(start + r - own, c - own)] = block[(r, j)];
                }
                for (p, &row) in node.pattern().iter().enumerate() {
                    self.tail[(row - own, c - own)] = block[(width + p, j)];
                }
            }
        }
        triangular_matmul(
            self.complement.as_mut(),
            BlockStructure::TriangularLower,
            Accum::Replace,
            self.tail.as_ref(),
            BlockStructure::TriangularLower,
            self.tail.transpose(),
            BlockStructure::TriangularUpper,
            1.0,
            PAR,
        );
        Ok(())
    }

    /// The forward pass for the half's right-hand side `b`: [z; t] = L⁻¹ [b; 0], and L_F t.
    fn forward(&mut self, b: &[f64]) {
        let own = self.own;
        self.rhs[..own].copy_from_slice(b);
        self.rhs[own..].fill(0.0);
        self.factor.l_solve(&mut self.rhs);
        matmul(
            column_mut(&mut self.coupling),
            Accum::Replace,
            self.tail.as_ref(),
            column(&self.rhs[own..]),
            1.0,
            PAR,
        );
    }

    /// The backward pass for the separator's solution `x_s`: the half's own solution in `x`.
    fn backward(&mut self, x_s: &[f64], x: &mut [f64]) {
        let own = self.own;
        matmul(
            column_mut(&mut self.rhs[own..]),
            Accum::Replace,
            self.tail.transpose(),
            column(x_s),
            1.0,
            PAR,
        );
        self.factor.l_transpose_solve(&mut self.rhs);
        x.copy_from_slice(&self.rhs[..own]);
    }
}

/// A system split at its top separator.
struct Split {
    /// The split's sizes.
    top: TopSplit,
    /// The halves [A, B].
    halves: [Half; 2],
    /// K_SS's entries as (place in the system's values, row, column) in S, lower triangle.
    separator_block: Vec<(usize, usize, usize)>,
    /// S̃, then its Cholesky factor (lower triangle).
    schur: Mat<f64>,
    /// Scratch of the dense factorisation.
    work: MemBuffer,
}

/// A factorisation kept for refactorisation with new values: whole or split at the top
/// separator.
pub(crate) struct SplitCholesky(Kind);

/// The two forms of [`SplitCholesky`].
enum Kind {
    /// faer's factorisation of the whole system.
    Whole(Box<Factor>),
    /// The halves on two rayon tasks and the dense separator.
    Split(Box<Split>),
}

impl SplitCholesky {
    /// The symbolic factorisation of the upper triangle (`col_ptr`, `row_idx`) of a system in
    /// a nested-dissection order whose top-level split is `top`: split when the system has at
    /// least [`SPLIT_MIN`] unknowns, both halves and the separator are non-empty, and the
    /// separator has at most 2 √n unknowns (a lattice line has √n; a larger one, from a
    /// network the geometric split does not cut cleanly, would make the dense separator
    /// cost more than the sparse halves).
    pub(crate) fn new(
        col_ptr: Vec<usize>,
        row_idx: Vec<usize>,
        top: Option<TopSplit>,
    ) -> Result<Self, Error> {
        let n = col_ptr.len() - 1;
        match top {
            Some(t) if n >= SPLIT_MIN && (t.separator as f64) <= 2.0 * (n as f64).sqrt() => {
                Self::split(col_ptr, row_idx, t)
            }
            _ => Ok(SplitCholesky(Kind::Whole(Box::new(Factor::new(col_ptr, row_idx, false)?)))),
        }
    }

    /// [`SplitCholesky::new`] split at `top` whatever the sizes (whole if a part is empty).
    fn split(col_ptr: Vec<usize>, row_idx: Vec<usize>, top: TopSplit) -> Result<Self, Error> {
        if top.low == 0 || top.high == 0 || top.separator == 0 {
            return Ok(SplitCholesky(Kind::Whole(Box::new(Factor::new(col_ptr, row_idx, false)?))));
        }
        let n = col_ptr.len() - 1;
        let s0 = n - top.separator;
        let mut separator_block = Vec::new();
        for k in s0..n {
            for (e, &row) in row_idx.iter().enumerate().take(col_ptr[k + 1]).skip(col_ptr[k]) {
                if row >= s0 {
                    separator_block.push((e, k - s0, row - s0));
                }
            }
        }
        let (a, b) = rayon::join(
            || Half::new(&col_ptr, &row_idx, 0, top.low, top.separator),
            || Half::new(&col_ptr, &row_idx, top.low, top.high, top.separator),
        );
        let work = MemBuffer::try_new(cholesky_in_place_scratch::<f64>(
            top.separator,
            PAR,
            Default::default(),
        ))
        .map_err(solve_error)?;
        Ok(SplitCholesky(Kind::Split(Box::new(Split {
            top,
            halves: [a?, b?],
            separator_block,
            schur: Mat::zeros(top.separator, top.separator),
            work,
        }))))
    }

    /// Factorises the system with `values` (its upper triangle, in the pattern's order) and
    /// solves K x = b in place.
    pub(crate) fn factorize_and_solve(
        &mut self,
        values: &[f64],
        b: &mut [f64],
    ) -> Result<(), Error> {
        match &mut self.0 {
            Kind::Whole(f) => {
                f.factorize(values)?;
                f.solve(b);
                Ok(())
            }
            Kind::Split(split) => split.factorize_and_solve(values, b),
        }
    }

    /// Values held: the sparse factor(s), and for a split the five dense separator matrices
    /// (each half's L_F and L_F L_Fᵀ, and S̃'s factor).
    pub(crate) fn held_values(&self) -> usize {
        match &self.0 {
            Kind::Whole(f) => f.values.len(),
            Kind::Split(s) => {
                let n_s = s.top.separator;
                s.halves.iter().map(|h| h.factor.values.len()).sum::<usize>() + 5 * n_s * n_s
            }
        }
    }
}

impl Split {
    /// See [`SplitCholesky::factorize_and_solve`].
    fn factorize_and_solve(&mut self, values: &[f64], b: &mut [f64]) -> Result<(), Error> {
        let TopSplit { low, high, separator } = self.top;
        let [a, h] = &mut self.halves;
        let (b_a, rest) = b.split_at_mut(low);
        let (b_b, b_s) = rest.split_at_mut(high);
        let (ra, rb) = rayon::join(
            || a.factorize(values).map(|()| a.forward(b_a)),
            || h.factorize(values).map(|()| h.forward(b_b)),
        );
        ra?;
        rb?;
        // S̃ = L_FA L_FAᵀ + L_FB L_FBᵀ − K_SS (lower triangle), factorised in place (`PAR`:
        // faer's `Mat::llt` would take its global parallelism, and other bits on two threads).
        let schur = &mut self.schur;
        for j in 0..separator {
            for i in j..separator {
                schur[(i, j)] = a.complement[(i, j)] + h.complement[(i, j)];
            }
        }
        for &(e, i, j) in &self.separator_block {
            schur[(i, j)] -= values[e];
        }
        cholesky_in_place(
            schur.as_mut(),
            Default::default(),
            PAR,
            MemStack::new(&mut self.work),
            Default::default(),
        )
        .map_err(solve_error)?;
        for ((x, &ca), &cb) in b_s.iter_mut().zip(&a.coupling).zip(&h.coupling) {
            *x += ca + cb;
        }
        solve_lower_triangular_in_place(schur.as_ref(), column_mut(b_s), PAR);
        solve_upper_triangular_in_place(schur.transpose(), column_mut(b_s), PAR);
        rayon::join(|| a.backward(b_s, b_a), || h.backward(b_s, b_b));
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nested_dissection::{Dissection, Graph, nested_dissection};
    use rand_pcg::rand_core::{Rng, SeedableRng};

    /// A uniform draw in [lo, hi).
    fn uniform(rng: &mut rand_pcg::Pcg64, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * ((rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64)
    }

    /// A test system: upper-triangle column offsets, row indices and values, the top split
    /// and a right-hand side.
    type System = (Vec<usize>, Vec<usize>, Vec<f64>, Option<TopSplit>, Vec<f64>);

    /// The upper triangle (CSC, nested-dissection order) of a size × size grid Laplacian with
    /// random couplings in [0.1, 1] and a grounded first column (diagonal + 1), its top split
    /// and a random right-hand side.
    fn grid_system(size: usize) -> System {
        grid(size, size, 1.0)
    }

    /// [`grid_system`] on an nx × ny grid whose x spacing is `x_scale`.
    fn grid(nx: usize, ny: usize, x_scale: f64) -> System {
        let n = nx * ny;
        let mut rng = rand_pcg::Pcg64::seed_from_u64(7);
        let (x, y): (Vec<f64>, Vec<f64>) =
            (0..n).map(|p| (x_scale * (p % nx) as f64, (p / nx) as f64)).unzip();
        let mut coupling = vec![Vec::new(); n];
        for p in 0..n {
            let (i, j) = (p % nx, p / nx);
            for q in
                [(i + 1 < nx).then(|| p + 1), (j + 1 < ny).then(|| p + nx)].into_iter().flatten()
            {
                let g = uniform(&mut rng, 0.1, 1.0);
                coupling[p].push((q, g));
                coupling[q].push((p, g));
            }
        }
        let start: Vec<usize> = std::iter::once(0)
            .chain(coupling.iter().scan(0, |s, c| {
                *s += c.len();
                Some(*s)
            }))
            .collect();
        let neighbours: Vec<u32> = coupling.iter().flatten().map(|&(q, _)| q as u32).collect();
        let Dissection { order, top } =
            nested_dissection(&Graph { x: &x, y: &y, start: &start, neighbours: &neighbours });
        let mut position = vec![0; n];
        for (k, &p) in order.iter().enumerate() {
            position[p as usize] = k;
        }
        let (mut col_ptr, mut row_idx, mut values) = (vec![0], Vec::new(), Vec::new());
        for &p in &order {
            let k = position[p as usize];
            let mut column: Vec<(usize, f64)> =
                coupling[p as usize].iter().map(|&(q, g)| (position[q], -g)).collect();
            let grounded = if (p as usize).is_multiple_of(nx) { 1.0 } else { 0.0 };
            column.push((k, grounded - column.iter().map(|e| e.1).sum::<f64>()));
            column.retain(|e| e.0 <= k);
            column.sort_by_key(|e| e.0);
            row_idx.extend(column.iter().map(|e| e.0));
            values.extend(column.iter().map(|e| e.1));
            col_ptr.push(row_idx.len());
        }
        let b = (0..n).map(|_| uniform(&mut rng, -1.0, 1.0)).collect();
        (col_ptr, row_idx, values, top, b)
    }

    /// The split solve equals the whole one to round-off and leaves a residual of round-off.
    #[test]
    fn the_split_solve_equals_the_whole_solve() {
        let (col_ptr, row_idx, values, top, b) = grid_system(100);
        assert!(col_ptr.len() > SPLIT_MIN && top.is_some());
        let solve = |top| {
            let mut x = b.clone();
            let mut c = SplitCholesky::new(col_ptr.clone(), row_idx.clone(), top).unwrap();
            assert_eq!(matches!(c.0, Kind::Split(_)), top.is_some());
            c.factorize_and_solve(&values, &mut x).unwrap();
            x
        };
        let (split, whole) = (solve(top), solve(None));
        let scale = whole.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let worst = split.iter().zip(&whole).fold(0.0f64, |m, (a, w)| m.max((a - w).abs()));
        assert!(worst < 1e-12 * scale, "{worst} of {scale}");
        // K x − b from the upper triangle (each off-diagonal entry used twice).
        let mut r: Vec<f64> = b.iter().map(|v| -v).collect();
        for k in 0..col_ptr.len() - 1 {
            for e in col_ptr[k]..col_ptr[k + 1] {
                let i = row_idx[e];
                r[i] += values[e] * split[k];
                if i != k {
                    r[k] += values[e] * split[i];
                }
            }
        }
        let residual = r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(residual < 1e-12, "{residual}");
    }

    /// A long separator (1,000 unknowns: 11 columns 150 apart in x, 1,000 rows; the top split
    /// cuts between columns 4 and 5, the halves then split across their rows): the same bits on one and two rayon threads (faer's
    /// dense Cholesky would go parallel at this size if it were not told `Par::Seq`) and the
    /// whole solve's values to round-off.
    #[test]
    fn a_long_separator_gives_the_same_bits_on_one_and_two_threads() {
        let (col_ptr, row_idx, values, top, b) = grid(11, 1000, 150.0);
        let top = top.unwrap();
        assert_eq!((top.low, top.high, top.separator), (4000, 6000, 1000));
        let on = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            pool.install(|| {
                let mut c = SplitCholesky::split(col_ptr.clone(), row_idx.clone(), top).unwrap();
                assert!(matches!(c.0, Kind::Split(_)));
                let mut x = b.clone();
                c.factorize_and_solve(&values, &mut x).unwrap();
                x
            })
        };
        let (one, two) = (on(1), on(2));
        let differing = one.iter().zip(&two).filter(|(a, b)| a.to_bits() != b.to_bits()).count();
        assert_eq!(differing, 0, "unknowns with other bits on two threads");
        let mut whole = b.clone();
        let mut c = SplitCholesky::new(col_ptr.clone(), row_idx.clone(), None).unwrap();
        c.factorize_and_solve(&values, &mut whole).unwrap();
        let scale = whole.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let worst = one.iter().zip(&whole).fold(0.0f64, |m, (a, w)| m.max((a - w).abs()));
        assert!(worst < 1e-12 * scale, "{worst} of {scale}");
    }

    /// Both halves positive definite but the whole not: the dense Schur complement's
    /// factorisation is the one that fails, with an error.
    #[test]
    fn an_indefinite_schur_complement_is_an_error() {
        // K = [[1, 0, −1], [0, 1, −1], [−1, −1, 1.5]]: M_A = M_B = [[1, −1], [−1, 1.5]] are
        // positive definite, S̃ = 1.5 − 1 − 1 < 0.
        let (col_ptr, row_idx) = (vec![0, 1, 2, 5], vec![0, 1, 0, 1, 2]);
        let values = [1.0, 1.0, -1.0, -1.0, 1.5];
        let top = TopSplit { low: 1, high: 1, separator: 1 };
        let mut c = SplitCholesky::split(col_ptr, row_idx, top).unwrap();
        assert!(matches!(c.0, Kind::Split(_)));
        assert!(c.factorize_and_solve(&values, &mut [1.0, 1.0, 1.0]).is_err());
        let mut x = [1.0, 1.0, 1.0];
        c.factorize_and_solve(&[1.0, 1.0, -1.0, -1.0, 3.0], &mut x).unwrap();
        // K = [[1, 0, −1], [0, 1, −1], [−1, −1, 3]] x = 1: x = (4, 4, 3).
        assert!(x.iter().zip([4.0, 4.0, 3.0]).all(|(a, b)| (a - b).abs() < 1e-14), "{x:?}");
    }

    /// A system that is not positive definite gives an error, not a panic, on both paths
    /// (here a half's sparse factorisation fails: its separator diagonal is negative).
    #[test]
    fn an_indefinite_system_is_an_error() {
        let (col_ptr, row_idx, mut values, top, b) = grid_system(100);
        // The last diagonal entry (a separator node's) made negative.
        *values.last_mut().unwrap() = -1.0;
        for top in [top, None] {
            let mut c = SplitCholesky::new(col_ptr.clone(), row_idx.clone(), top).unwrap();
            assert!(c.factorize_and_solve(&values, &mut b.clone()).is_err());
        }
    }
}
