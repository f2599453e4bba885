//! Textbook stiff problems beside the solver, with reference values.

use nalgebra::{SVector, Vector1, Vector3};

use super::*;
use crate::math;

const METHODS: [Method; 2] = [Method::Ros2s, Method::Ros34pw2];
/// Second order takes more steps at these tight tolerances (measured: 845 for Robertson
/// against ROS34PW2's 125, 4228 for Prothero-Robinson against 231; the Prothero-Robinson
/// error 5e-10 against 1e-10, no order collapse).
const STEP_BOUND_ROBERTSON_ROS2S: u64 = 1200;
const STEP_BOUND_PR_ROS2S: u64 = 6000;

/// Default settings with `method`.
fn with(method: Method) -> SolverSettings {
    SolverSettings { order: method.order(), ..SolverSettings::default() }
}

/// Robertson's chemical kinetics (Hairer & Wanner, Solving ODEs II, p. 144): stiffness
/// ratio about 1e11. Reference at t = 40 from the IVP test set (Radau5, tol 1e-12).
struct Robertson;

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
struct ProtheroRobinson {
    lambda: f64,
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
struct Decay;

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

#[test]
fn tighter_tolerance_reduces_the_error_with_it() {
    // Error ~ tol: the global error should fall roughly with the tolerance.
    for (method, jacobian_max_age) in METHODS.into_iter().flat_map(|m| [(m, 1), (m, 8)]) {
        let mut errors = Vec::new();
        for tolerance in [1e-4, 1e-6, 1e-8] {
            let mut solver = Rosenbrock::<1, 1>::new(SolverSettings {
                relative_tolerance: tolerance,
                absolute_tolerance_factor: tolerance,
                max_step: 1.0,
                jacobian_max_age,
                ..with(method)
            });
            let mut state = SolverState::new(0.0, Vector1::new(1.0), Vector1::new(0.0));
            solver.advance_to(&Decay, &mut state, 0.1).unwrap();
            errors.push((state.core[0] - math::exp(-5.0f64)).abs());
        }
        assert!(errors[1] < errors[0] / 10.0, "{method:?}: {errors:?}");
        assert!(errors[2] < errors[1] / 10.0, "{method:?}: {errors:?}");
    }
}

#[test]
fn transformed_tableau_satisfies_order_conditions() {
    // Recover b and Gamma from the transformed coefficients and check the classical
    // conditions up to order 3 for the main method (Hairer & Wanner IV.7, Table 7.1):
    // sum b = 1, sum b beta = 1/2 - gamma, sum b alpha^2 = 1/3,
    // sum b beta_jk beta_k = 1/6 - gamma + gamma^2, with beta = alpha + Gamma offdiagonal.
    let t = Tableau::ros34pw2();
    let g = t.gamma;
    let alpha = [0.0, 8.717_330_430_169_180_1e-1, 8.445_706_001_536_942_3e-1 - 1.129_906_423_648_418_5e-1, 1.0];
    for i in 0..4 {
        assert!((t.alpha_sum[i] - alpha[i]).abs() < 1e-15);
    }
    // m = b Gamma^-1  => b = m Gamma. Rebuild Gamma from C = diag(1/g) - Gamma^-1.
    let mut gamma_inverse = [[0.0; 4]; 4];
    for i in 0..4 {
        for j in 0..4 {
            gamma_inverse[i][j] = if i == j { 1.0 / g } else { 0.0 } - t.c[i][j];
        }
    }
    let mut b = [0.0; 4];
    for j in (0..4).rev() {
        let mut sum = t.m[j];
        for i in (j + 1)..4 {
            sum -= b[i] * gamma_inverse[i][j];
        }
        b[j] = sum / gamma_inverse[j][j];
    }
    assert!((b.iter().sum::<f64>() - 1.0).abs() < 1e-14);
    let beta_sum: Vec<f64> = (0..4).map(|i| t.gamma_sum[i] - g + alpha[i]).collect();
    let order2: f64 = (0..4).map(|i| b[i] * beta_sum[i]).sum();
    assert!((order2 - (0.5 - g)).abs() < 1e-14, "{order2}");
    let order3a: f64 = (0..4).map(|i| b[i] * alpha[i] * alpha[i]).sum();
    assert!((order3a - 1.0 / 3.0).abs() < 1e-14, "{order3a}");
}

/// Fixed-step convergence on a smooth non-autonomous linear problem
/// y' = -2 y + cos t + 2 sin t (exact y = sin t + C e^(-2t)): halving the step must cut the
/// error by about 2^p, p the method's order (3 for ROS34PW2, with a fresh Jacobian and
/// kept as a W-method, 2 for ROS2S).
struct Forced;

impl OdeSystem<1, 0> for Forced {
    fn rhs(&self, t: f64, y: &SVector<f64, 1>) -> (SVector<f64, 1>, SVector<f64, 0>) {
        (Vector1::new(-2.0 * y[0] + math::cos(t) + 2.0 * math::sin(t)), SVector::zeros())
    }
    fn core_scale(&self) -> SVector<f64, 1> {
        Vector1::new(1.0)
    }
    fn quadrature_scale(&self) -> SVector<f64, 0> {
        SVector::zeros()
    }
}

#[test]
fn fixed_step_convergence_has_the_methods_order() {
    for (method, jacobian_max_age) in METHODS.into_iter().flat_map(|m| [(m, 1), (m, 8)]) {
        let mut errors = Vec::new();
        for steps in [20, 40, 80] {
            let mut solver = Rosenbrock::<1, 0>::new(SolverSettings {
                relative_tolerance: 1e3,
                absolute_tolerance_factor: 1e3,
                max_step: 1.0 / steps as f64,
                jacobian_max_age,
                jacobian_reuse_error: if jacobian_max_age > 1 { 1e6 } else { 0.0 },
                ..with(method)
            });
            let mut state = SolverState::new(0.0, Vector1::new(1.0), SVector::zeros());
            for k in 1..=steps {
                solver.advance_to(&Forced, &mut state, k as f64 / steps as f64).unwrap();
            }
            let exact = math::sin(1f64) + math::exp(-2.0f64);
            errors.push((state.core[0] - exact).abs());
        }
        let order = math::log2(errors[1] / errors[2]);
        let expected = if method == Method::Ros2s { 1.8..2.3 } else { 2.7..3.5 };
        assert!(
            expected.contains(&order),
            "{method:?}, age {jacobian_max_age}: observed order {order}, errors {errors:?}"
        );
    }
}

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
