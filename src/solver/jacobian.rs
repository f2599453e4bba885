//! Taking a Jacobian: from the system's `linearise`, or by forward differences (one column
//! a core state, and the time derivative), then marking the cache renewed so that the LU is
//! rebuilt from it. When one is taken is decided in `advance_to` (`integrator.rs`); the
//! system's one-pass `rhs_and_linearisation` writes the cache there and only calls
//! `jacobian_renewed`.

use nalgebra::SVector;

use super::{Linearisation, OdeSystem, Rosenbrock, SolverState};

impl<const NC: usize, const NQ: usize> Rosenbrock<NC, NQ> {
    pub(super) fn evaluate_jacobian<S: OdeSystem<NC, NQ>>(
        &mut self,
        system: &S,
        state: &mut SolverState<NC, NQ>,
        f0_core: &SVector<f64, NC>,
        f0_quad: &SVector<f64, NQ>,
        core_scale: &SVector<f64, NC>,
        step: f64,
    ) {
        if let Some(linearisation) = system.linearise(state.time, &state.core) {
            self.keep_jacobian(state, linearisation);
            return;
        }
        self.finite_difference_jacobian(system, state, f0_core, f0_quad, core_scale);
        let time_increment = f64::EPSILON.sqrt() * state.time.abs().max(step);
        let (f_core, f_quad) = system.rhs(state.time + time_increment, &state.core);
        self.cache.linearisation.core_by_time = (f_core - f0_core) / time_increment;
        self.cache.linearisation.quadrature_by_time = (f_quad - f0_quad) / time_increment;
        state.statistics.rhs_evaluations += 1;
        self.jacobian_renewed(state);
    }

    fn keep_jacobian(&mut self, state: &mut SolverState<NC, NQ>, linearisation: Linearisation<NC, NQ>) {
        self.cache.linearisation = linearisation;
        self.jacobian_renewed(state);
    }

    /// The cache holds a new Jacobian: count it, and let the LU be rebuilt from it.
    pub(super) fn jacobian_renewed(&mut self, state: &mut SolverState<NC, NQ>) {
        state.statistics.jacobian_evaluations += 1;
        self.cache.jacobian_age = 0;
        self.cache.lu_step = 0.0;
        self.lu_built_for = None;
    }

    fn finite_difference_jacobian<S: OdeSystem<NC, NQ>>(
        &mut self,
        system: &S,
        state: &mut SolverState<NC, NQ>,
        f0_core: &SVector<f64, NC>,
        f0_quad: &SVector<f64, NQ>,
        core_scale: &SVector<f64, NC>,
    ) {
        let sqrt_eps = f64::EPSILON.sqrt();
        let mut perturbed = state.core;
        for column in 0..NC {
            let original = perturbed[column];
            let increment = sqrt_eps * original.abs().max(core_scale[column]);
            perturbed[column] = original + increment;
            let actual = perturbed[column] - original;
            let (f_core, f_quad) = system.rhs(state.time, &perturbed);
            perturbed[column] = original;
            self.cache.linearisation.core_by_core.set_column(column, &((f_core - f0_core) / actual));
            self.cache.linearisation.quadrature_by_core.set_column(column, &((f_quad - f0_quad) / actual));
        }
        state.statistics.rhs_evaluations += NC as u64;
    }
}
