//! Stiff problems with reference solutions: Robertson's kinetics (the IVP test set's
//! values), Prothero-Robinson (exact), a linear decay whose invariant must hold to
//! round-off, and `y' = -1e12 y` for L-stability. Each checks the solution against its
//! reference and, where it applies, that the steps follow the solution, not the stiffness.

use nalgebra::{SVector, Vector1, Vector3};

use super::{with, METHODS};
use crate::math;
use crate::solver::{Method, OdeSystem, Rosenbrock, SolverSettings, SolverState};

/// Second order takes more steps at these tight tolerances (measured: 845 for Robertson
/// against ROS34PW2's 125, 4228 for Prothero-Robinson against 231; the Prothero-Robinson
/// error 5e-10 against 1e-10, no order collapse).
const STEP_BOUND_ROBERTSON_ROS2S: u64 = 1200;
const STEP_BOUND_PR_ROS2S: u64 = 6000;

/// Robertson's chemical kinetics (Hairer & Wanner, Solving ODEs II, p. 144): stiffness
/// ratio about 1e11. Reference at t = 40 from the IVP test set (Radau5, tol 1e-12).
pub(super) struct Robertson;

impl OdeSystem<3, 0> for Robertson {
    fn rhs(&self, _t: f64, y: &SVector<f64, 3>) -> (SVector<f64, 3>, SVector<f64, 0>) {
        let r1 = 0.04 * y[0];
        let r2 = 1e4 * y[1] * y[2];
        let r3 = 3e7 * y[1] * y[1];
        (Vector3::new(-r1 + r2, r1 - r2 - r3, r3), SVector::zeros())
    }
    fn core_scale(&self) -> SVector<f64, 3> {
        Vector3::new(1.0, 1e-4, 1.0)
    }
    fn quadrature_scale(&self) -> SVector<f64, 0> {
        SVector::zeros()
    }
}

#[test]
fn robertson_matches_reference_at_t40() {
    for (method, jacobian_max_age) in METHODS.into_iter().flat_map(|m| [(m, 1), (m, 8)]) {
        let mut solver = Rosenbrock::<3, 0>::new(SolverSettings {
            relative_tolerance: 1e-6,
            absolute_tolerance_factor: 1e-6,
            max_step: 10.0,
            jacobian_max_age,
            ..with(method)
        });
        let mut state = SolverState::new(0.0, Vector3::new(1.0, 0.0, 0.0), SVector::zeros());
        solver.advance_to(&Robertson, &mut state, 40.0).unwrap();
        let reference = [0.715_827_068_7, 9.185_534_764e-6, 0.284_163_745_7];
        for k in 0..3 {
            let relative = (state.core[k] - reference[k]).abs() / reference[k];
            assert!(relative < 2e-4, "y{k} = {} vs {}", state.core[k], reference[k]);
        }
        // Linear invariant y1 + y2 + y3 = 1 holds to round-off for a Rosenbrock method.
        assert!((state.core.sum() - 1.0).abs() < 1e-13);
        let most = if method == Method::Ros2s { STEP_BOUND_ROBERTSON_ROS2S } else { 400 };
        assert!(state.statistics.accepted_steps < most, "{method:?}: {:?}", state.statistics);
    }
}

/// Prothero-Robinson: y' = lambda (y - g(t)) + g'(t), exact y = g(t) = sin t. Very stiff
/// and non-autonomous: tests the time-derivative term, with the quadrature q' = y, exact
/// q = 1 - cos t.
pub(super) struct ProtheroRobinson {
    pub(super) lambda: f64,
}

impl OdeSystem<1, 1> for ProtheroRobinson {
    fn rhs(&self, t: f64, y: &SVector<f64, 1>) -> (SVector<f64, 1>, SVector<f64, 1>) {
        (Vector1::new(self.lambda * (y[0] - math::sin(t)) + math::cos(t)), Vector1::new(y[0]))
    }
    fn core_scale(&self) -> SVector<f64, 1> {
        Vector1::new(1.0)
    }
    fn quadrature_scale(&self) -> SVector<f64, 1> {
        Vector1::new(1.0)
    }
}

#[test]
fn prothero_robinson_follows_smooth_solution_without_order_collapse() {
    for (method, jacobian_max_age) in METHODS.into_iter().flat_map(|m| [(m, 1), (m, 8)]) {
        let mut solver = Rosenbrock::<1, 1>::new(SolverSettings {
            relative_tolerance: 1e-6,
            absolute_tolerance_factor: 1e-6,
            max_step: 1.0,
            jacobian_max_age,
            ..with(method)
        });
        let system = ProtheroRobinson { lambda: -1e6 };
        let mut state = SolverState::new(0.0, Vector1::new(0.0), Vector1::new(0.0));
        for k in 1..=10 {
            solver.advance_to(&system, &mut state, k as f64).unwrap();
        }
        assert!((state.core[0] - math::sin(10f64)).abs() < 1e-5, "{method:?}: {}", state.core[0]);
        assert!((state.quadrature[0] - (1.0 - math::cos(10f64))).abs() < 1e-4);
        // A stiff solver should take steps set by sin t, not by lambda.
        let most = if method == Method::Ros2s { STEP_BOUND_PR_ROS2S } else { 2000 };
        assert!(state.statistics.accepted_steps < most, "{method:?}: {:?}", state.statistics);
    }
}

/// Linear decay y' = -k y with quadrature q' = k y: y + q is invariant.
pub(super) struct Decay;

impl OdeSystem<1, 1> for Decay {
    fn rhs(&self, _t: f64, y: &SVector<f64, 1>) -> (SVector<f64, 1>, SVector<f64, 1>) {
        (Vector1::new(-50.0 * y[0]), Vector1::new(50.0 * y[0]))
    }
    fn core_scale(&self) -> SVector<f64, 1> {
        Vector1::new(1.0)
    }
    fn quadrature_scale(&self) -> SVector<f64, 1> {
        Vector1::new(1.0)
    }
}

#[test]
fn decay_matches_exponential_and_conserves_the_invariant() {
    for method in METHODS {
        let mut solver = Rosenbrock::<1, 1>::new(SolverSettings {
            relative_tolerance: 1e-8,
            absolute_tolerance_factor: 1e-10,
            max_step: 1.0,
            ..with(method)
        });
        let mut state = SolverState::new(0.0, Vector1::new(1.0), Vector1::new(0.0));
        solver.advance_to(&Decay, &mut state, 0.1).unwrap();
        let exact = math::exp(-5.0f64);
        assert!((state.core[0] - exact).abs() < 1e-7, "{method:?}: {} vs {exact}", state.core[0]);
        assert!((state.core[0] + state.quadrature[0] - 1.0).abs() < 1e-14);
    }
}

/// `y' = lambda y` with `lambda = -1e12`.
struct Stiff;

impl OdeSystem<1, 0> for Stiff {
    fn rhs(&self, _t: f64, y: &SVector<f64, 1>) -> (SVector<f64, 1>, SVector<f64, 0>) {
        (-1e12 * y, SVector::zeros())
    }
    fn core_scale(&self) -> SVector<f64, 1> {
        Vector1::new(1.0)
    }
    fn quadrature_scale(&self) -> SVector<f64, 0> {
        SVector::zeros()
    }
}

#[test]
fn both_methods_are_l_stable() {
    // A few steps (the first a hundredth of a time unit) with h lambda below -1e10: an
    // L-stable method (R(-inf) = 0) leaves nothing, where an A-stable one that is not (the
    // trapezoidal rule, R = -1) would keep the whole amplitude.
    for method in METHODS {
        let mut solver = Rosenbrock::<1, 0>::new(SolverSettings {
            relative_tolerance: 1e3,
            absolute_tolerance_factor: 1e3,
            max_step: 0.1,
            ..with(method)
        });
        let mut state = SolverState::new(0.0, Vector1::new(1.0), SVector::zeros());
        solver.advance_to(&Stiff, &mut state, 0.1).unwrap();
        assert!(state.statistics.accepted_steps <= 5, "{method:?}: {:?}", state.statistics);
        assert!(state.core[0].abs() < 1e-9, "{method:?}: {}", state.core[0]);
    }
}
