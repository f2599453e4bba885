//! The iteration matrix's factorisations, on plain arrays: a factorisation and its solves
//! allocate nothing (the elimination plan, built once, does).
//!
//! The matrix is `d I - J` with each kinematic pair's position eliminated (see
//! [`super::iteration_matrix::solve_reduced`]). Its pattern follows the system's declared Jacobian pattern,
//! and for the ring pack more than half of the reduced 11 x 11 matrix is structurally
//! zero. [`SparseLu`] eliminates in a fill-reducing order worked out once
//! ([`EliminationPlan`]) and touches only the entries that can be non-zero; it pivots on
//! the diagonal, and gives up when elimination has cancelled a pivot to less than a tenth
//! of its own entry, so that [`DenseLu`] with partial pivoting takes that matrix instead.

use nalgebra::SMatrix;

/// A diagonal pivot is kept while elimination has left at least this fraction of the
/// diagonal entry it started from. The states' units differ by ten orders of magnitude
/// (kg of gas, m of lift, m/s), so the test compares a pivot only with its own entry:
/// the ratio does not change with the units, where partial pivoting's comparison with the
/// rest of the column does.
const PIVOT_THRESHOLD: f64 = 0.1;

/// The factorised iteration matrix, in place: the sparse LU, or the dense one where a
/// diagonal pivot failed. Both buffers live here and are overwritten by each
/// factorisation, so that a factorisation neither allocates nor moves 2 kB of results.
#[derive(Clone, Copy, Debug)]
pub(super) struct Factorisation<const N: usize> {
    pub(super) sparse: SparseLu<N>,
    pub(super) dense: DenseLu<N>,
    /// Which of the two holds the current factorisation.
    pub(super) dense_in_use: bool,
}

impl<const N: usize> Factorisation<N> {
    pub(super) fn new() -> Self {
        Self { sparse: SparseLu::new(), dense: DenseLu::new(), dense_in_use: false }
    }

    /// Solve for the active indices; excluded ones come back as 0.
    pub(super) fn solve(&self, plan: &EliminationPlan<N>, rhs: &[f64; N]) -> [f64; N] {
        if self.dense_in_use {
            self.dense.solve(rhs)
        } else {
            self.sparse.solve(plan, rhs)
        }
    }
}

/// Where the reduced matrix can be non-zero, the order to eliminate it in, and, per
/// pivot, the rows below and columns right of it that are non-zero after fill-in. Built
/// once per pattern; indices are positions in the elimination order.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct EliminationPlan<const N: usize> {
    /// What the plan was built from: the declared Jacobian pattern and the excluded
    /// (eliminated position) indices.
    declared: [[bool; N]; N],
    excluded: [bool; N],
    /// `order[k]`: the original index eliminated `k`-th; `size` of them.
    order: [usize; N],
    size: usize,
    /// For each column position `c`, the excluded position folded into it (`N` = none).
    folded_into: [usize; N],
    /// For each excluded position, the other rows whose Jacobian entry in its column may
    /// be non-zero (where its right-hand side is folded in).
    fold_rows: [[u8; N]; N],
    fold_row_count: [u8; N],
    /// The assembly of the reduced matrix as flat lists over its structural off-diagonal
    /// entries, in order: `values[k][m] = -J[row][column]` (`plain`: `(k, m, row,
    /// column)`), with the folded position's column subtracted over `d` where there is
    /// one (`folded`: `(k, m, row, column, position)`), and the entries that only
    /// elimination fills in set to zero (`fills`: `(k, m)`). Nothing else of the buffer is
    /// ever read. `diagonal_fold[k]`: the position folded into pivot `k`'s column (`N` =
    /// none).
    plain: [(u8, u8, u8, u8); MAX_ENTRIES],
    plain_count: usize,
    folded: [(u8, u8, u8, u8, u8); MAX_ENTRIES],
    folded_count: usize,
    fills: [(u8, u8); MAX_ENTRIES],
    fills_count: usize,
    diagonal_fold: [usize; N],
    /// Per pivot `k`: rows `i > k` with `L[i][k]` possibly non-zero, columns `j > k` with
    /// `U[k][j]` possibly non-zero.
    below: [[u8; N]; N],
    below_count: [u8; N],
    right: [[u8; N]; N],
    right_count: [u8; N],
    /// Per row `k`: columns `s < k` with `L[k][s]` possibly non-zero (the forward
    /// substitution runs by rows, each row's sum in a register).
    lower: [[u8; N]; N],
    lower_count: [u8; N],
}

/// Capacity of the flat assembly lists (`N * N` at most; `N` is at most 16).
const MAX_ENTRIES: usize = 256;

impl<const N: usize> EliminationPlan<N> {
    /// The plan for a Jacobian pattern (`declared[row][column]`) with the kinematic pairs
    /// `(position, velocity)` eliminated.
    pub(super) fn new(declared: &[[bool; N]; N], pairs: &[(usize, usize)]) -> Self {
        assert!(N * N <= MAX_ENTRIES, "at most 16 states");
        let mut excluded = [false; N];
        let mut folded_into = [N; N];
        for &(position, velocity) in pairs {
            excluded[position] = true;
            folded_into[velocity] = position;
        }
        // The reduced matrix: d on the diagonal, J, and each position's column folded
        // into its velocity's.
        let reduced = |row: usize, column: usize| {
            row == column || declared[row][column] || (folded_into[column] < N && declared[row][folded_into[column]])
        };
        let active: Vec<usize> = (0..N).filter(|&index| !excluded[index]).collect();
        // Greedy minimum degree on the symmetrised pattern, ties to the lower index.
        let mut adjacent = [[false; N]; N];
        for &row in &active {
            for &column in &active {
                if row != column && (reduced(row, column) || reduced(column, row)) {
                    adjacent[row][column] = true;
                }
            }
        }
        let mut remaining = active.clone();
        let mut order = [0usize; N];
        for slot in order.iter_mut().take(active.len()) {
            let degree = |node: usize| remaining.iter().filter(|&&other| adjacent[node][other]).count();
            let (at, &node) =
                remaining.iter().enumerate().min_by_key(|&(_, &node)| (degree(node), node)).expect("a node remains");
            remaining.remove(at);
            for &a in &remaining {
                for &b in &remaining {
                    if a != b && adjacent[node][a] && adjacent[node][b] {
                        adjacent[a][b] = true;
                    }
                }
            }
            *slot = node;
        }
        let size = active.len();
        // Symbolic elimination in that order (the unsymmetric pattern, diagonal pivots).
        let mut filled = [[false; N]; N];
        for k in 0..size {
            for m in 0..size {
                filled[k][m] = reduced(order[k], order[m]);
            }
        }
        let mut plan = Self {
            declared: *declared,
            excluded,
            order,
            size,
            folded_into,
            fold_rows: [[0; N]; N],
            fold_row_count: [0; N],
            plain: [(0, 0, 0, 0); MAX_ENTRIES],
            plain_count: 0,
            folded: [(0, 0, 0, 0, 0); MAX_ENTRIES],
            folded_count: 0,
            fills: [(0, 0); MAX_ENTRIES],
            fills_count: 0,
            diagonal_fold: [N; N],
            below: [[0; N]; N],
            below_count: [0; N],
            right: [[0; N]; N],
            right_count: [0; N],
            lower: [[0; N]; N],
            lower_count: [0; N],
        };
        for &(position, _) in pairs {
            for row in (0..N).filter(|&row| row != position && declared[row][position]) {
                plan.fold_rows[position][plan.fold_row_count[position] as usize] = row as u8;
                plan.fold_row_count[position] += 1;
            }
        }
        let structural = filled;
        for k in 0..size {
            for i in (k + 1)..size {
                if filled[i][k] {
                    for j in (k + 1)..size {
                        if filled[k][j] {
                            filled[i][j] = true;
                        }
                    }
                }
            }
            for i in (k + 1)..size {
                if filled[i][k] {
                    plan.below[k][plan.below_count[k] as usize] = i as u8;
                    plan.below_count[k] += 1;
                }
                if filled[k][i] {
                    plan.right[k][plan.right_count[k] as usize] = i as u8;
                    plan.right_count[k] += 1;
                }
            }
        }
        for k in 0..size {
            for m in 0..size {
                let (row, column) = (order[k], order[m]);
                let position = folded_into[column];
                let folds = position < N && declared[row][position];
                if k == m {
                    if folds {
                        plan.diagonal_fold[k] = position;
                    }
                } else if structural[k][m] {
                    if folds {
                        plan.folded[plan.folded_count] = (k as u8, m as u8, row as u8, column as u8, position as u8);
                        plan.folded_count += 1;
                    } else {
                        plan.plain[plan.plain_count] = (k as u8, m as u8, row as u8, column as u8);
                        plan.plain_count += 1;
                    }
                } else if filled[k][m] {
                    plan.fills[plan.fills_count] = (k as u8, m as u8);
                    plan.fills_count += 1;
                }
                if m < k && filled[k][m] {
                    plan.lower[k][plan.lower_count[k] as usize] = m as u8;
                    plan.lower_count[k] += 1;
                }
            }
        }
        plan
    }

    /// Whether this plan was built for the pattern and pairs.
    pub(super) fn fits(&self, declared: &[[bool; N]; N], pairs: &[(usize, usize)]) -> bool {
        self.declared == *declared
            && (0..N).all(|index| self.excluded[index] == pairs.iter().any(|pair| pair.0 == index))
    }

    /// Multiply-adds of one factorisation.
    #[cfg(test)]
    fn factorisation_work(&self) -> usize {
        (0..self.size).map(|k| self.below_count[k] as usize * (1 + self.right_count[k] as usize)).sum()
    }

    /// Rows other than `position` with a possibly non-zero entry in its column.
    pub(super) fn fold_rows(&self, position: usize) -> &[u8] {
        &self.fold_rows[position][..self.fold_row_count[position] as usize]
    }

    fn below(&self, k: usize) -> &[u8] {
        &self.below[k][..self.below_count[k] as usize]
    }

    fn right(&self, k: usize) -> &[u8] {
        &self.right[k][..self.right_count[k] as usize]
    }

    fn lower(&self, k: usize) -> &[u8] {
        &self.lower[k][..self.lower_count[k] as usize]
    }
}

/// LU of the reduced matrix in the plan's order with diagonal pivots: `values[k][m]`
/// holds L below the diagonal (unit diagonal implied) and U above it divided by its
/// pivot (`D^-1 U`, unit diagonal), in order, on the plan's entries only;
/// `inverse_diagonal` the pivots' inverses.
#[derive(Clone, Copy, Debug)]
pub(super) struct SparseLu<const N: usize> {
    values: [[f64; N]; N],
    inverse_diagonal: [f64; N],
}

impl<const N: usize> SparseLu<N> {
    pub(super) fn new() -> Self {
        Self { values: [[0.0; N]; N], inverse_diagonal: [0.0; N] }
    }

    /// Factorise `d I - J` (`jacobian[(row, column)]`, positions folded into their
    /// velocities with `1/d`) in place; `false` when a pivot fails the threshold test
    /// (the buffer then holds nothing usable).
    pub(super) fn factorise(
        &mut self,
        plan: &EliminationPlan<N>,
        jacobian: &SMatrix<f64, N, N>,
        diagonal: f64,
    ) -> bool {
        let size = plan.size;
        let j = &jacobian.data.0; // j[column][row]
        let inverse_d = 1.0 / diagonal;
        let values = &mut self.values;
        for &(k, m, row, column) in &plan.plain[..plan.plain_count] {
            values[k as usize][m as usize] = -j[column as usize][row as usize];
        }
        for &(k, m, row, column, position) in &plan.folded[..plan.folded_count] {
            values[k as usize][m as usize] =
                -j[column as usize][row as usize] - j[position as usize][row as usize] * inverse_d;
        }
        for &(k, m) in &plan.fills[..plan.fills_count] {
            values[k as usize][m as usize] = 0.0;
        }
        let mut original_diagonal = [0.0; N];
        for k in 0..size {
            let index = plan.order[k];
            let mut value = -j[index][index] + diagonal;
            let position = plan.diagonal_fold[k];
            if position < N {
                value -= j[position][index] * inverse_d;
            }
            values[k][k] = value;
            original_diagonal[k] = value.abs();
        }
        for k in 0..size {
            let pivot = values[k][k];
            if !(pivot.abs() >= PIVOT_THRESHOLD * original_diagonal[k]) || !pivot.is_finite() {
                return false;
            }
            let inverse = 1.0 / pivot;
            self.inverse_diagonal[k] = inverse;
            for &i in plan.below(k) {
                // Rows below the pivot's: split the borrow of the pivot row and row i.
                let (upper, lower) = values.split_at_mut(i as usize);
                let (pivot_row, row) = (&upper[k], &mut lower[0]);
                let multiplier = row[k] * inverse;
                row[k] = multiplier;
                if multiplier != 0.0 {
                    for &m in plan.right(k) {
                        row[m as usize] -= multiplier * pivot_row[m as usize];
                    }
                }
            }
        }
        // U's rows over their pivots: the back substitution runs on the unit-diagonal
        // D^-1 U after scaling the right-hand side by D^-1.
        for k in 0..size {
            for &m in plan.right(k) {
                values[k][m as usize] *= self.inverse_diagonal[k];
            }
        }
        true
    }

    /// Forward by rows of L, backward by rows of the unit-diagonal `D^-1 U`, each row's
    /// sum in a register (the same operations in the same order as by columns).
    fn solve(&self, plan: &EliminationPlan<N>, rhs: &[f64; N]) -> [f64; N] {
        let size = plan.size;
        let mut x = [0.0; N];
        for k in 0..size {
            let row = &self.values[k];
            let mut sum = rhs[plan.order[k]];
            for &s in plan.lower(k) {
                sum -= row[s as usize] * x[s as usize];
            }
            x[k] = sum;
        }
        for k in (0..size).rev() {
            let row = &self.values[k];
            let mut sum = x[k] * self.inverse_diagonal[k];
            for &m in plan.right(k).iter().rev() {
                sum -= row[m as usize] * x[m as usize];
            }
            x[k] = sum;
        }
        let mut solution = [0.0; N];
        for k in 0..size {
            solution[plan.order[k]] = x[k];
        }
        solution
    }
}

/// LU factorisation with partial pivoting of a small dense matrix, restricted to the
/// indices that are not excluded (the eliminated positions): they are compacted into the
/// leading block, so a 14 x 14 system with three kinematic pairs costs an 11 x 11 one.
/// nalgebra's own `LU` needs `DimMin` bounds that const-generic code cannot state; this is
/// the same Doolittle algorithm on plain column-major arrays, with no allocation.
#[derive(Clone, Copy, Debug)]
pub(super) struct DenseLu<const N: usize> {
    /// `columns[c][r]` of the compacted block: L below the diagonal (unit diagonal
    /// implied), U on and above.
    columns: [[f64; N]; N],
    pivots: [usize; N],
    /// `1 / U[k][k]`: the back substitution is a chain of dependent steps, and a
    /// multiplication there is four times quicker than a division (measured: the division
    /// was a fifth of the solver's time).
    inverse_diagonal: [f64; N],
    /// Original index of each compacted index, and the block size.
    active: [usize; N],
    size: usize,
}

impl<const N: usize> DenseLu<N> {
    pub(super) fn new() -> Self {
        Self { columns: [[0.0; N]; N], pivots: [0; N], inverse_diagonal: [0.0; N], active: [0; N], size: 0 }
    }

    pub(super) fn factorise(matrix: SMatrix<f64, N, N>, excluded: impl Iterator<Item = usize> + Clone) -> Option<Self> {
        let mut active = [0usize; N];
        let mut size = 0;
        for index in 0..N {
            if !excluded.clone().any(|e| e == index) {
                active[size] = index;
                size += 1;
            }
        }
        let full = &matrix.data.0;
        let mut columns = [[0.0; N]; N];
        for c in 0..size {
            for r in 0..size {
                columns[c][r] = full[active[c]][active[r]];
            }
        }
        let mut pivots = [0usize; N];
        for k in 0..size {
            let mut pivot_row = k;
            let mut pivot_value = columns[k][k].abs();
            for row in (k + 1)..size {
                let value = columns[k][row].abs();
                if value > pivot_value {
                    pivot_value = value;
                    pivot_row = row;
                }
            }
            if !(pivot_value > 0.0) || !pivot_value.is_finite() {
                return None;
            }
            pivots[k] = pivot_row;
            if pivot_row != k {
                for column in columns.iter_mut().take(size) {
                    column.swap(k, pivot_row);
                }
            }
            let inverse_pivot = 1.0 / columns[k][k];
            let mut multipliers = columns[k];
            for row in (k + 1)..size {
                multipliers[row] *= inverse_pivot;
            }
            columns[k] = multipliers;
            for column in columns.iter_mut().take(size).skip(k + 1) {
                let pivot_entry = column[k];
                if pivot_entry != 0.0 {
                    for row in (k + 1)..size {
                        column[row] -= multipliers[row] * pivot_entry;
                    }
                }
            }
        }
        let mut inverse_diagonal = [0.0; N];
        for k in 0..size {
            inverse_diagonal[k] = 1.0 / columns[k][k];
        }
        Some(Self { columns, pivots, inverse_diagonal, active, size })
    }

    /// Solve for the active indices; excluded ones come back as 0.
    pub(super) fn solve(&self, rhs: &[f64; N]) -> [f64; N] {
        let size = self.size;
        let mut b = [0.0; N];
        for k in 0..size {
            b[k] = rhs[self.active[k]];
        }
        for k in 0..size {
            b.swap(k, self.pivots[k]);
        }
        for k in 0..size {
            let value = b[k];
            if value != 0.0 {
                let column = &self.columns[k];
                for row in (k + 1)..size {
                    b[row] -= column[row] * value;
                }
            }
        }
        for k in (0..size).rev() {
            let column = &self.columns[k];
            let value = b[k] * self.inverse_diagonal[k];
            b[k] = value;
            if value != 0.0 {
                for row in 0..k {
                    b[row] -= column[row] * value;
                }
            }
        }
        let mut solution = [0.0; N];
        for k in 0..size {
            solution[self.active[k]] = b[k];
        }
        solution
    }
}
#[cfg(test)]
mod tests {
    use super::*;

    /// A deterministic pseudo-random stream in [-1, 1).
    fn stream(seed: u64) -> impl FnMut() -> f64 {
        let mut state = seed;
        move || {
            state = state.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
            (state >> 11) as f64 / (1u64 << 52) as f64 - 1.0
        }
    }

    /// An arrowhead-like 8-state pattern: states 0..3 coupled in a chain, 4..7 each tied
    /// to one chain state; one kinematic pair (6 = position of velocity 7).
    fn pattern() -> [[bool; 8]; 8] {
        let mut pattern = [[false; 8]; 8];
        for k in 0..4 {
            pattern[k][k] = true;
            if k > 0 {
                pattern[k][k - 1] = true;
                pattern[k - 1][k] = true;
            }
            pattern[k][k + 4] = true;
            pattern[k + 4][k] = true;
            pattern[k + 4][k + 4] = true;
        }
        pattern[6][7] = true;
        pattern[7][6] = true;
        pattern
    }

    /// A Jacobian with random entries on `pattern`, scaled per state by `units` (so that
    /// the matrix mixes magnitudes the way kg, m and m/s do).
    fn jacobian(pattern: &[[bool; 8]; 8], units: &[f64; 8], seed: u64) -> SMatrix<f64, 8, 8> {
        let mut random = stream(seed);
        SMatrix::from_fn(|row, column| {
            if pattern[row][column] {
                let stiff = if row == column { -50.0 } else { 0.0 };
                (stiff + 10.0 * random()) * units[row] / units[column]
            } else {
                0.0
            }
        })
    }

    /// The reduced matrix the solver factorises, as `solve_reduced` defines it: d I - J
    /// over the active indices, each position's column folded into its velocity's.
    fn reduced(jacobian: &SMatrix<f64, 8, 8>, diagonal: f64, pairs: &[(usize, usize)]) -> SMatrix<f64, 8, 8> {
        let mut matrix = SMatrix::<f64, 8, 8>::from_diagonal_element(diagonal) - jacobian;
        for &(position, velocity) in pairs {
            for row in 0..8 {
                if row != position {
                    let entry = matrix[(row, position)];
                    matrix[(row, velocity)] += entry / diagonal;
                }
            }
        }
        matrix
    }

    #[test]
    fn sparse_and_dense_factorisations_solve_the_same_systems() {
        let pairs = [(6, 7)];
        let units = [1e-7, 1e-5, 1.0, 1e-3, 1e2, 1e-6, 1e-4, 1.0];
        let plan = EliminationPlan::new(&pattern(), &pairs);
        for seed in 0..20 {
            let diagonal = 10f64.powi(seed as i32 % 5);
            let jacobian = jacobian(&pattern(), &units, seed);
            let mut sparse = SparseLu::new();
            assert!(sparse.factorise(&plan, &jacobian, diagonal), "diagonal pivots hold");
            let matrix = reduced(&jacobian, diagonal, &pairs);
            let dense = DenseLu::factorise(matrix, pairs.iter().map(|pair| pair.0)).expect("regular");
            let mut random = stream(100 + seed);
            let rhs: [f64; 8] = std::array::from_fn(|k| random() * units[k]);
            let (x_sparse, x_dense) = (sparse.solve(&plan, &rhs), dense.solve(&rhs));
            for k in 0..8 {
                if k == 6 {
                    assert_eq!((x_sparse[k], x_dense[k]), (0.0, 0.0), "the excluded position comes back as 0");
                    continue;
                }
                let scale = x_dense[k].abs().max(1e-300);
                assert!((x_sparse[k] - x_dense[k]).abs() <= 1e-10 * scale, "{k}: {} vs {}", x_sparse[k], x_dense[k]);
            }
            // And the residual of the reduced system itself is round-off.
            for row in (0..8).filter(|&row| row != 6) {
                let residual: f64 =
                    (0..8).filter(|&c| c != 6).map(|c| matrix[(row, c)] * x_sparse[c]).sum::<f64>() - rhs[row];
                let size: f64 = (0..8).filter(|&c| c != 6).map(|c| (matrix[(row, c)] * x_sparse[c]).abs()).sum::<f64>();
                assert!(residual.abs() <= 1e-12 * size.max(rhs[row].abs()), "row {row}: residual {residual:e}");
            }
        }
    }

    #[test]
    fn the_plan_eliminates_leaves_first_and_skips_structural_zeros() {
        let plan = EliminationPlan::new(&pattern(), &[(6, 7)]);
        assert_eq!(plan.size, 7);
        // The reduced pattern is the chain 0-1-2-3 with leaves 4 and 5 on 0 and 1, and 7
        // tied to 3 and (through its folded position 6) to 2. Minimum degree starts at a
        // leaf and never fills in: L and U hold exactly the off-diagonal entries of the
        // matrix, and the work is a fraction of a dense 7 x 7 elimination's
        // sum_k (n-k-1)(n-k) = 112 multiply-adds.
        assert!([4, 5].contains(&plan.order[0]), "{:?}", &plan.order[..plan.size]);
        let stored: usize = (0..plan.size).map(|k| plan.below(k).len() + plan.right(k).len()).sum();
        let active = [0, 1, 2, 3, 4, 5, 7];
        let declared = pattern();
        let off_diagonal = active
            .iter()
            .flat_map(|&row| active.iter().map(move |&column| (row, column)))
            .filter(|&(row, column)| row != column && (declared[row][column] || (column == 7 && declared[row][6])))
            .count();
        assert_eq!(stored, off_diagonal);
        assert!(plan.factorisation_work() < 20, "{}", plan.factorisation_work());
        assert!(plan.fits(&pattern(), &[(6, 7)]));
        assert!(!plan.fits(&pattern(), &[]));
        assert!(!plan.fits(&[[true; 8]; 8], &[(6, 7)]));
    }

    #[test]
    fn a_pivot_that_elimination_cancels_is_refused() {
        // [[1, 1], [1, 1 + 1e-3]]: eliminating the first row leaves a pivot 1e-3 of its
        // entry. Diagonal pivoting would lose digits there: the factorisation declines,
        // and the dense one with partial pivoting takes it.
        let plan = EliminationPlan::new(&[[true; 2]; 2], &[]);
        let jacobian = SMatrix::<f64, 2, 2>::new(0.0, -1.0, -1.0, -1e-3);
        let mut lu = SparseLu::new();
        assert!(!lu.factorise(&plan, &jacobian, 1.0));
        let healthy = SMatrix::<f64, 2, 2>::new(-5.0, -1.0, -1.0, -5.0);
        assert!(lu.factorise(&plan, &healthy, 1.0));
    }
}
