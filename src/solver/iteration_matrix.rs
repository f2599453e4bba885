//! The core's iteration matrix `1/(h gamma) I - J` with each kinematic pair's position
//! eliminated: factorised over the declared pattern (`linear.rs`), or dense with partial
//! pivoting where a diagonal pivot cancels, kept while the step stays within
//! `lu_reuse_ratio` of the one it was built for, and solved ([`solve_reduced`]). Apart from
//! the step because it is the one place that knows how the pairs are eliminated.

use nalgebra::SMatrix;

use super::linear::{DenseLu, EliminationPlan, Factorisation};
use super::{Rosenbrock, SolverError, SolverState};

impl<const NC: usize, const NQ: usize> Rosenbrock<NC, NQ> {
    pub(super) fn factorise(
        &mut self,
        state: &mut SolverState<NC, NQ>,
        step: f64,
        pairs: &[(usize, usize)],
    ) -> Result<(), SolverError> {
        let within = |built_for: f64| {
            let ratio = step / built_for;
            ratio <= self.settings.lu_reuse_ratio && ratio >= 1.0 / self.settings.lu_reuse_ratio
        };
        let (reusable, step) = match self.lu_built_for {
            Some(built_for) => (within(built_for), step),
            // After a restore: rebuild for the step the original run's LU was built for.
            None if self.cache.lu_step > 0.0 && within(self.cache.lu_step) => (false, self.cache.lu_step),
            None => (false, step),
        };
        if !reusable {
            let diagonal = 1.0 / (step * self.tableau.gamma);
            let plan = self.plan.as_ref().expect("built at the start of advance_to");
            self.lu_built_for = None;
            if self.lu.sparse.factorise(plan, &self.cache.linearisation.core_by_core, diagonal) {
                self.lu.dense_in_use = false;
                self.lu_built_for = Some(step);
                self.cache.lu_step = step;
                state.statistics.lu_factorisations += 1;
                return Ok(());
            }
            // A small diagonal pivot: partial pivoting over the dense matrix.
            let mut matrix =
                SMatrix::<f64, NC, NC>::from_diagonal_element(diagonal) - self.cache.linearisation.core_by_core;
            // Row `position` of the matrix is `d e_position - e_velocity`: substitute
            // u_position = (r_position + u_velocity) / d into the other rows and factorise
            // only the rest (see `solve_reduced`).
            for &(position, velocity) in pairs {
                for row in 0..NC {
                    let entry = matrix[(row, position)];
                    if row != position && entry != 0.0 {
                        matrix[(row, velocity)] += entry / diagonal;
                    }
                }
            }
            self.lu.dense = DenseLu::factorise(matrix, pairs.iter().map(|pair| pair.0))
                .ok_or(SolverError::SingularMatrix { time: state.time })?;
            self.lu.dense_in_use = true;
            self.lu_built_for = Some(step);
            self.cache.lu_step = step;
            state.statistics.lu_factorisations += 1;
        }
        Ok(())
    }
}

/// Solve `(d I - J) u = r` with the LU of the matrix whose kinematic pairs were
/// eliminated (`inverse_diagonal` = 1/d): fold each position's right-hand side into the
/// other rows, solve the reduced system, recover the positions.
pub(super) fn solve_reduced<const N: usize>(
    lu: &Factorisation<N>,
    plan: &EliminationPlan<N>,
    inverse_diagonal: f64,
    jacobian: &SMatrix<f64, N, N>,
    pairs: &[(usize, usize)],
    mut rhs: [f64; N],
) -> [f64; N] {
    for &(position, _) in pairs {
        let folded = rhs[position] * inverse_diagonal;
        if folded != 0.0 {
            let column = &jacobian.data.0[position];
            for &row in plan.fold_rows(position) {
                rhs[row as usize] += column[row as usize] * folded;
            }
        }
    }
    let mut solution = lu.solve(plan, &rhs);
    for &(position, velocity) in pairs {
        solution[position] = inverse_diagonal * (rhs[position] + solution[velocity]);
    }
    solution
}
