//! What a system tells the solver besides its rates: a kink announced by
//! [`OdeSystem::step_limit`] ends a step on it instead of failing steps across it, and a
//! change of [`OdeSystem::regime`] renews a kept Jacobian.

use nalgebra::{SVector, Vector1};

use super::{with, METHODS};
use crate::math;
use crate::solver::{OdeSystem, Rosenbrock, SolverSettings, SolverState};

/// `y' = 1 + c max(0, y - 1)`, from y = 0: a kink in the rate's slope at y = 1, crossed at
/// t = 1; after it `y = 1 + (exp(c (t - 1)) - 1) / c`. With `announce_kink` the system
/// tells the solver where the kink is ([`OdeSystem::step_limit`]).
struct Kink {
    growth: f64,
    announce_kink: bool,
}

impl OdeSystem<1, 0> for Kink {
    fn rhs(&self, _t: f64, y: &SVector<f64, 1>) -> (SVector<f64, 1>, SVector<f64, 0>) {
        (Vector1::new(1.0 + self.growth * (y[0] - 1.0).max(0.0)), SVector::zeros())
    }
    fn core_scale(&self) -> SVector<f64, 1> {
        Vector1::new(1.0)
    }
    fn quadrature_scale(&self) -> SVector<f64, 0> {
        SVector::zeros()
    }
    fn step_limit(&self, _t: f64, y: &SVector<f64, 1>, rates: &SVector<f64, 1>) -> f64 {
        if self.announce_kink && y[0] < 1.0 {
            (1.0 - y[0]) / rates[0]
        } else {
            f64::INFINITY
        }
    }
}

#[test]
fn a_step_limit_at_a_kink_ends_the_step_there_and_saves_the_rejections() {
    let growth = 20.0;
    let exact = 1.0 + (math::exp(growth * 0.2f64) - 1.0) / growth;
    let mut outcomes = Vec::new();
    for (method, announce_kink) in METHODS.into_iter().flat_map(|m| [(m, false), (m, true)]) {
        let mut solver = Rosenbrock::<1, 0>::new(SolverSettings {
            relative_tolerance: 1e-6,
            absolute_tolerance_factor: 1e-6,
            max_step: 1.0,
            ..with(method)
        });
        let mut state = SolverState::new(0.0, Vector1::new(0.0), SVector::zeros());
        let system = Kink { growth, announce_kink };
        solver.advance_to(&system, &mut state, 1.2).unwrap();
        let error = (state.core[0] - exact).abs() / exact;
        assert!(error < 1e-4, "announce {announce_kink}: {} against {exact}", state.core[0]);
        outcomes.push((state.statistics.rejected_steps, state.statistics.accepted_steps, error));
    }
    // Measured, ROS34PW2: 7 rejected and 96 accepted steps without the limit, 3 and 87
    // with it; ROS2S: 8 and 866, 4 and 857. Those left are the controller finding the
    // smaller steps of the growth after the kink, which the limit does not know about; the
    // four saved were steps across it.
    for pair in outcomes.chunks(2) {
        let (without, with) = (pair[0], pair[1]);
        assert!(with.0 + 4 <= without.0, "rejections: {with:?} with the limit, {without:?} without");
        assert!(with.1 <= without.1, "accepted steps: {with:?} with the limit, {without:?} without");
    }
}

/// `y' = -y`, whose regime ([`OdeSystem::regime`]) changes at `t = switch` when
/// `report_regime`: the Jacobian itself does not change, so only the regime decides.
struct Regimes {
    switch: f64,
    report_regime: bool,
}

impl OdeSystem<1, 0> for Regimes {
    fn rhs(&self, _t: f64, y: &SVector<f64, 1>) -> (SVector<f64, 1>, SVector<f64, 0>) {
        (-y, SVector::zeros())
    }
    fn core_scale(&self) -> SVector<f64, 1> {
        Vector1::new(1.0)
    }
    fn quadrature_scale(&self) -> SVector<f64, 0> {
        SVector::zeros()
    }
    fn regime(&self, t: f64, _y: &SVector<f64, 1>) -> u64 {
        u64::from(self.report_regime && t >= self.switch)
    }
}

#[test]
fn a_kept_jacobian_is_renewed_when_the_regime_changes() {
    let mut evaluations = Vec::new();
    for report_regime in [false, true] {
        let mut solver = Rosenbrock::<1, 0>::new(SolverSettings {
            relative_tolerance: 1e-6,
            absolute_tolerance_factor: 1e-6,
            max_step: 1.0,
            jacobian_max_age: 1000,
            jacobian_reuse_error: 1.0,
            ..SolverSettings::default()
        });
        let mut state = SolverState::new(0.0, Vector1::new(1.0), SVector::zeros());
        solver.advance_to(&Regimes { switch: 0.5, report_regime }, &mut state, 1.0).unwrap();
        assert!((state.core[0] - math::exp(-1.0f64)).abs() < 1e-6, "{}", state.core[0]);
        assert!(state.statistics.accepted_steps > 10, "{:?}", state.statistics);
        evaluations.push(state.statistics.jacobian_evaluations);
    }
    // One Jacobian serves the whole run; the regime change asks for one more.
    assert_eq!(evaluations, [1, 2]);
}
