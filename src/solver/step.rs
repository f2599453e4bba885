//! One Rosenbrock step of a given size: the stages (the right-hand side at each stage's
//! point, a solve with the iteration matrix, the quadratures riding along on their diagonal
//! block), the new solution, and the embedded error estimate's weighted norm that accepts
//! or rejects it ([`StepOutcome`]).

use nalgebra::SVector;

use super::iteration_matrix::solve_reduced;
use super::tableau::MAX_STAGES;
use super::{OdeSystem, Rosenbrock, SolverError, SolverState};

impl<const NC: usize, const NQ: usize> Rosenbrock<NC, NQ> {
    #[allow(clippy::too_many_arguments)]
    pub(super) fn try_step<S: OdeSystem<NC, NQ>>(
        &mut self,
        system: &S,
        state: &mut SolverState<NC, NQ>,
        step: f64,
        f0_core: &SVector<f64, NC>,
        f0_quad: &SVector<f64, NQ>,
        core_scale: &SVector<f64, NC>,
        quadrature_scale: &SVector<f64, NQ>,
    ) -> Result<StepOutcome, SolverError> {
        let pairs = S::KINEMATIC_PAIRS;
        self.factorise(state, step, pairs)?;
        let tableau = &self.tableau;
        let built_for = self.lu_built_for.expect("factorised above");
        let lu = &*self.lu;
        let plan = self.plan.as_ref().expect("built with the factorisation");
        // The quadrature block of the iteration matrix is diagonal, 1/(h gamma), taken
        // with the same step the core LU was built for so that the whole matrix is one
        // consistent W.
        let quadrature_diagonal = built_for * tableau.gamma;
        // Plain arrays and explicit loops: at these sizes nalgebra's generic operators
        // cost twice as much (measured with callgrind).
        let core0 = state.core.data.0[0];
        let jacobian_quadrature = &self.cache.linearisation.quadrature_by_core.data.0;
        let mut stages_core = [[0.0; NC]; MAX_STAGES];
        let mut stages_quad = [[0.0; NQ]; MAX_STAGES];
        for i in 0..tableau.stages {
            let (mut rhs_core, mut rhs_quad) = if i == 0 {
                (f0_core.data.0[0], f0_quad.data.0[0])
            } else {
                let mut stage_state = core0;
                for j in 0..i {
                    axpy(&mut stage_state, tableau.a[i][j], &stages_core[j]);
                }
                let stage_state = SVector::from(stage_state);
                if !system.admissible(&stage_state) {
                    return Ok(StepOutcome::Rejected { error_norm: f64::INFINITY });
                }
                state.statistics.rhs_evaluations += 1;
                let (core, quadrature) = system.rhs(state.time + tableau.alpha_sum[i] * step, &stage_state);
                (core.data.0[0], quadrature.data.0[0])
            };
            for j in 0..i {
                let coefficient = tableau.c[i][j] / step;
                axpy(&mut rhs_core, coefficient, &stages_core[j]);
                axpy(&mut rhs_quad, coefficient, &stages_quad[j]);
            }
            let time_coefficient = tableau.gamma_sum[i] * step;
            axpy(&mut rhs_core, time_coefficient, &self.cache.linearisation.core_by_time.data.0[0]);
            axpy(&mut rhs_quad, time_coefficient, &self.cache.linearisation.quadrature_by_time.data.0[0]);
            let u_core = solve_reduced(
                lu,
                plan,
                built_for * tableau.gamma,
                &self.cache.linearisation.core_by_core,
                pairs,
                rhs_core,
            );
            for (column, &value) in u_core.iter().enumerate() {
                axpy(&mut rhs_quad, value, &jacobian_quadrature[column]);
            }
            rhs_quad.iter_mut().for_each(|x| *x *= quadrature_diagonal);
            stages_core[i] = u_core;
            stages_quad[i] = rhs_quad;
        }
        let mut new_core = core0;
        let mut new_quad = state.quadrature.data.0[0];
        let mut error_core = [0.0; NC];
        let mut error_quad = [0.0; NQ];
        for i in 0..tableau.stages {
            axpy(&mut new_core, tableau.m[i], &stages_core[i]);
            axpy(&mut new_quad, tableau.m[i], &stages_quad[i]);
            axpy(&mut error_core, tableau.e[i], &stages_core[i]);
            axpy(&mut error_quad, tableau.e[i], &stages_quad[i]);
        }
        let new_core = SVector::from(new_core);
        let new_quad = SVector::from(new_quad);
        if !all_finite(&new_core) || !all_finite(&new_quad) || !system.admissible(&new_core) {
            return Ok(StepOutcome::Rejected { error_norm: f64::INFINITY });
        }
        let rtol = self.settings.relative_tolerance;
        let atol = self.settings.absolute_tolerance_factor;
        let mut sum = 0.0;
        for k in 0..NC {
            let scale = atol * core_scale[k] + rtol * state.core[k].abs().max(new_core[k].abs());
            sum += (error_core[k] / scale).powi(2);
        }
        // A quadrature with an infinite scale only reports: it is left out of the norm and
        // of its count, so adding one changes no other state's step-size control.
        let mut controlled = NC;
        for k in 0..NQ {
            if quadrature_scale[k].is_infinite() {
                continue;
            }
            let scale = atol * quadrature_scale[k] + rtol * state.quadrature[k].abs().max(new_quad[k].abs());
            sum += (error_quad[k] / scale).powi(2);
            controlled += 1;
        }
        let error_norm = (sum / controlled as f64).sqrt();

        if error_norm <= 1.0 {
            state.core = new_core;
            state.quadrature = new_quad;
            Ok(StepOutcome::Accepted { error_norm })
        } else {
            Ok(StepOutcome::Rejected { error_norm })
        }
    }
}

pub(super) enum StepOutcome {
    Accepted { error_norm: f64 },
    Rejected { error_norm: f64 },
}

/// `y += a x` on plain arrays; skipped for `a = 0` (zero entries of the tableau).
#[inline(always)]
fn axpy<const N: usize>(y: &mut [f64; N], a: f64, x: &[f64; N]) {
    if a != 0.0 {
        for k in 0..N {
            y[k] += a * x[k];
        }
    }
}

pub(super) fn all_finite<const N: usize>(vector: &SVector<f64, N>) -> bool {
    vector.iter().all(|value| value.is_finite())
}
