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

// ---------------------------------------------------------------------------------------
// The paths the ring pack takes: an analytic Jacobian (separately and in one pass with the
// rates), kinematic pairs and a sparse Jacobian pattern, on a system that has them all.

/// Three masses in a chain on cubic (stiffening) springs, the first tied to a wall, each
/// with a damper, forced so that the exact solution is `x_i = A_i sin(omega_i t + phi_i)`
/// (a manufactured solution: the forcing is `x_i'' - F_i(x, x')` along it). States are
/// interleaved `[x0, v0, x1, v1, x2, v2]` with `x_i' = v_i` exactly, the ring pack's
/// (lift, lift rate) pairs; the quadrature is the energy the dampers dissipate,
/// `q' = sum c_i v_i^2`. Its Jacobian is sparse: a position row holds only its velocity, a
/// velocity row its own and its neighbours' positions and its own velocity (13 of 36).
///
/// The variant is in the type, because the pattern and the pairs are associated constants:
/// `ANALYTIC` gives `linearise`, `ONE_PASS` (with `ANALYTIC`) also `rhs_and_linearisation`,
/// `SPARSE` declares the pattern (else dense), `PAIRS` the kinematic pairs (else none).
struct Chain<const ANALYTIC: bool, const ONE_PASS: bool, const SPARSE: bool, const PAIRS: bool> {
    /// Damping of the last mass (N s/m): 2e3 makes its velocity a stiff mode (-4e3 1/s
    /// against the springs' 5-15 rad/s); 0.4 leaves the problem non-stiff.
    last_damping: f64,
    /// Factor on the velocity rows of `d f / d core` that `linearise` returns (1: exact): a
    /// wrong Jacobian, for the W-method property.
    jacobian_factor: f64,
    /// Calls of `rhs`, `linearise` and `rhs_and_linearisation`: which path the solver took.
    calls: std::cell::Cell<[u64; 3]>,
}

type FiniteDifferences = Chain<false, false, true, true>;
type Analytic = Chain<true, false, true, true>;
type OnePass = Chain<true, true, true, true>;

const CHAIN_MASS: [f64; 3] = [1.0, 2.0, 0.5];
/// Linear and cubic stiffness of the springs wall-0, 0-1 and 1-2 (N/m, N/m^3).
const CHAIN_STIFFNESS: [f64; 3] = [40.0, 30.0, 20.0];
const CHAIN_CUBIC: [f64; 3] = [200.0, 100.0, 50.0];
const CHAIN_AMPLITUDE: [f64; 3] = [0.2, 0.15, 0.1];
const CHAIN_FREQUENCY: [f64; 3] = [5.0, 7.0, 3.0];
const CHAIN_PHASE: [f64; 3] = [0.1, 0.5, 1.0];
const CHAIN_PAIRS: [(usize, usize); 3] = [(0, 1), (2, 3), (4, 5)];

const fn chain_pattern() -> [[bool; 6]; 6] {
    let mut pattern = [[false; 6]; 6];
    let mut i = 0;
    while i < 3 {
        pattern[2 * i][2 * i + 1] = true;
        pattern[2 * i + 1][2 * i + 1] = true;
        let mut j = 0;
        while j < 3 {
            if i.abs_diff(j) <= 1 {
                pattern[2 * i + 1][2 * j] = true;
            }
            j += 1;
        }
        i += 1;
    }
    pattern
}

impl<const ANALYTIC: bool, const ONE_PASS: bool, const SPARSE: bool, const PAIRS: bool>
    Chain<ANALYTIC, ONE_PASS, SPARSE, PAIRS>
{
    fn new(last_damping: f64) -> Self {
        Self { last_damping, jacobian_factor: 1.0, calls: std::cell::Cell::new([0; 3]) }
    }

    fn count(&self, path: usize) {
        let mut calls = self.calls.get();
        calls[path] += 1;
        self.calls.set(calls);
    }

    fn damping(&self) -> [f64; 3] {
        [0.5, 0.3, self.last_damping]
    }

    /// Position, velocity, acceleration and jerk of mass `i` on the exact solution.
    fn exact(i: usize, t: f64) -> [f64; 4] {
        let (a, w) = (CHAIN_AMPLITUDE[i], CHAIN_FREQUENCY[i]);
        let (sin, cos) = (math::sin(w * t + CHAIN_PHASE[i]), math::cos(w * t + CHAIN_PHASE[i]));
        [a * sin, a * w * cos, -a * w * w * sin, -a * w * w * w * cos]
    }

    fn exact_core(t: f64) -> SVector<f64, 6> {
        SVector::from_fn(|k, _| Self::exact(k / 2, t)[k % 2])
    }

    /// The dissipated energy on the exact solution from 0 to `t`:
    /// `sum c_i A_i^2 w_i^2 int cos^2 = sum c_i A_i^2 w_i^2 (t/2 + (sin 2(w t + phi) - sin 2 phi) / (4 w))`.
    fn exact_quadrature(&self, t: f64) -> f64 {
        (0..3)
            .map(|i| {
                let (a, w, phi) = (CHAIN_AMPLITUDE[i], CHAIN_FREQUENCY[i], CHAIN_PHASE[i]);
                let integral = t / 2.0 + (math::sin(2.0 * (w * t + phi)) - math::sin(2.0 * phi)) / (4.0 * w);
                self.damping()[i] * a * a * w * w * integral
            })
            .sum()
    }

    /// Unforced accelerations, and their partial derivatives by the positions
    /// (`[i][j]` = d a_i / d x_j) and by the own velocity.
    fn accelerations(&self, core: &SVector<f64, 6>) -> ([f64; 3], [[f64; 3]; 3], [f64; 3]) {
        let x = [core[0], core[2], core[4]];
        let v = [core[1], core[3], core[5]];
        let stretch = [x[0], x[1] - x[0], x[2] - x[1]];
        let force: [f64; 3] =
            std::array::from_fn(|s| CHAIN_STIFFNESS[s] * stretch[s] + CHAIN_CUBIC[s] * stretch[s].powi(3));
        let slope: [f64; 3] =
            std::array::from_fn(|s| CHAIN_STIFFNESS[s] + 3.0 * CHAIN_CUBIC[s] * stretch[s] * stretch[s]);
        let c = self.damping();
        let m = CHAIN_MASS;
        let acceleration = [
            (-force[0] + force[1] - c[0] * v[0]) / m[0],
            (-force[1] + force[2] - c[1] * v[1]) / m[1],
            (-force[2] - c[2] * v[2]) / m[2],
        ];
        let by_position = [
            [(-slope[0] - slope[1]) / m[0], slope[1] / m[0], 0.0],
            [slope[1] / m[1], (-slope[1] - slope[2]) / m[1], slope[2] / m[1]],
            [0.0, slope[2] / m[2], -slope[2] / m[2]],
        ];
        let by_velocity = std::array::from_fn(|i| -c[i] / m[i]);
        (acceleration, by_position, by_velocity)
    }

    /// The forcing that makes the sines exact, and its time derivative.
    fn forcing(&self, t: f64) -> ([f64; 3], [f64; 3]) {
        let exact: [[f64; 4]; 3] = std::array::from_fn(|i| Self::exact(i, t));
        let (acceleration, by_position, by_velocity) = self.accelerations(&Self::exact_core(t));
        let force = std::array::from_fn(|i| exact[i][2] - acceleration[i]);
        let rate = std::array::from_fn(|i| {
            let along: f64 = (0..3).map(|j| by_position[i][j] * exact[j][1]).sum();
            exact[i][3] - along - by_velocity[i] * exact[i][2]
        });
        (force, rate)
    }

    fn rates(&self, t: f64, core: &SVector<f64, 6>) -> (SVector<f64, 6>, SVector<f64, 1>) {
        let (acceleration, _, _) = self.accelerations(core);
        let (force, _) = self.forcing(t);
        let rates = SVector::from_fn(|k, _| if k % 2 == 0 { core[k + 1] } else { acceleration[k / 2] + force[k / 2] });
        let c = self.damping();
        let dissipation = (0..3).map(|i| c[i] * core[2 * i + 1] * core[2 * i + 1]).sum();
        (rates, Vector1::new(dissipation))
    }

    fn jacobian(&self, t: f64, core: &SVector<f64, 6>) -> Linearisation<6, 1> {
        let (_, by_position, by_velocity) = self.accelerations(core);
        let (_, forcing_rate) = self.forcing(t);
        let c = self.damping();
        let mut linearisation = Linearisation::zeros();
        for i in 0..3 {
            linearisation.core_by_core[(2 * i, 2 * i + 1)] = 1.0;
            for j in 0..3 {
                linearisation.core_by_core[(2 * i + 1, 2 * j)] = self.jacobian_factor * by_position[i][j];
            }
            linearisation.core_by_core[(2 * i + 1, 2 * i + 1)] = self.jacobian_factor * by_velocity[i];
            linearisation.core_by_time[2 * i + 1] = forcing_rate[i];
            linearisation.quadrature_by_core[(0, 2 * i + 1)] = 2.0 * c[i] * core[2 * i + 1];
        }
        linearisation
    }
}

impl<const ANALYTIC: bool, const ONE_PASS: bool, const SPARSE: bool, const PAIRS: bool> OdeSystem<6, 1>
    for Chain<ANALYTIC, ONE_PASS, SPARSE, PAIRS>
{
    const KINEMATIC_PAIRS: &'static [(usize, usize)] = if PAIRS { &CHAIN_PAIRS } else { &[] };
    const JACOBIAN_PATTERN: [[bool; 6]; 6] = if SPARSE { chain_pattern() } else { [[true; 6]; 6] };

    fn rhs(&self, t: f64, core: &SVector<f64, 6>) -> (SVector<f64, 6>, SVector<f64, 1>) {
        self.count(0);
        self.rates(t, core)
    }

    fn linearise(&self, t: f64, core: &SVector<f64, 6>) -> Option<Linearisation<6, 1>> {
        ANALYTIC.then(|| {
            self.count(1);
            self.jacobian(t, core)
        })
    }

    fn rhs_and_linearisation(
        &self,
        t: f64,
        core: &SVector<f64, 6>,
        out: &mut Linearisation<6, 1>,
    ) -> Option<(SVector<f64, 6>, SVector<f64, 1>)> {
        (ANALYTIC && ONE_PASS).then(|| {
            self.count(2);
            *out = self.jacobian(t, core);
            self.rates(t, core)
        })
    }

    fn core_scale(&self) -> SVector<f64, 6> {
        SVector::from_fn(|k, _| if k % 2 == 0 { 0.2 } else { 1.0 })
    }

    fn quadrature_scale(&self) -> SVector<f64, 1> {
        Vector1::new(1.0)
    }
}

/// From the exact solution at 0 to `end`: adaptively at `tolerance`, or in `steps` equal
/// steps (`tolerance` None: a tolerance no step fails and the largest step `end / steps`).
fn run_chain<S: OdeSystem<6, 1>>(
    system: &S,
    method: Method,
    tolerance: Option<f64>,
    steps: usize,
    end: f64,
    jacobian_max_age: u32,
) -> SolverState<6, 1> {
    let settings = match tolerance {
        Some(tolerance) => SolverSettings {
            relative_tolerance: tolerance,
            absolute_tolerance_factor: tolerance,
            max_step: end / steps as f64,
            jacobian_max_age,
            ..with(method)
        },
        None => SolverSettings {
            relative_tolerance: 1e3,
            absolute_tolerance_factor: 1e3,
            max_step: end / steps as f64,
            jacobian_max_age,
            jacobian_reuse_error: if jacobian_max_age > 1 { 1e6 } else { 0.0 },
            ..with(method)
        },
    };
    let mut solver = Rosenbrock::<6, 1>::new(settings);
    let mut state = SolverState::new(0.0, Analytic::exact_core(0.0), Vector1::new(0.0));
    for k in 1..=steps {
        solver.advance_to(system, &mut state, end * k as f64 / steps as f64).unwrap();
    }
    state
}

/// Largest error against the exact solution, positions and velocities scaled by their
/// amplitudes (0.2 m, 1 m/s), and the quadrature's.
fn chain_error(state: &SolverState<6, 1>, last_damping: f64) -> (f64, f64) {
    let chain = Analytic::new(last_damping);
    let exact = Analytic::exact_core(state.time);
    let scale = chain.core_scale();
    let core = (0..6).map(|k| ((state.core[k] - exact[k]) / scale[k]).abs()).fold(0.0, f64::max);
    (core, (state.quadrature[0] - chain.exact_quadrature(state.time)).abs())
}

/// Largest difference between two runs, scaled as in [`chain_error`].
fn chain_difference(a: &SolverState<6, 1>, b: &SolverState<6, 1>) -> f64 {
    let scale = Analytic::new(1.0).core_scale();
    (0..6).map(|k| ((a.core[k] - b.core[k]) / scale[k]).abs()).fold((a.quadrature[0] - b.quadrature[0]).abs(), f64::max)
}

#[test]
fn the_chain_s_analytic_linearisation_is_its_derivative() {
    // The test system itself, against central differences at points off the exact solution
    // (so that the forcing does not cancel anything): each comparison below means something
    // only if this holds.
    let chain = Analytic::new(2e3);
    for (t, offset) in [(0.0, 0.0), (0.37, 0.05), (1.3, -0.08)] {
        let core = Analytic::exact_core(t) + SVector::from_fn(|k, _| offset * (k as f64 - 2.5));
        let exact = chain.jacobian(t, &core);
        for column in 0..6 {
            let h = 1e-6;
            let (mut plus, mut minus) = (core, core);
            plus[column] += h;
            minus[column] -= h;
            let ((fp, qp), (fm, qm)) = (chain.rates(t, &plus), chain.rates(t, &minus));
            for row in 0..6 {
                let numeric = (fp[row] - fm[row]) / (2.0 * h);
                let analytic = exact.core_by_core[(row, column)];
                assert!((numeric - analytic).abs() <= 1e-6 * numeric.abs().max(1.0), "J[{row},{column}]");
                // Outside the declared pattern the derivative is zero, not just small.
                if !chain_pattern()[row][column] {
                    assert_eq!((analytic, fp[row] - fm[row]), (0.0, 0.0), "J[{row},{column}]");
                }
            }
            let numeric = (qp[0] - qm[0]) / (2.0 * h);
            assert!((numeric - exact.quadrature_by_core[(0, column)]).abs() <= 1e-6 * numeric.abs().max(1.0));
        }
        let dt = 1e-6;
        let ((fp, _), (fm, _)) = (chain.rates(t + dt, &core), chain.rates(t - dt, &core));
        for row in 0..6 {
            let numeric = (fp[row] - fm[row]) / (2.0 * dt);
            assert!((numeric - exact.core_by_time[row]).abs() <= 1e-5 * numeric.abs().max(1.0), "df/dt[{row}]");
        }
        // The pattern counts 13 entries, and every kinematic row is a unit entry on its
        // velocity.
        assert_eq!(chain_pattern().iter().flatten().filter(|&&entry| entry).count(), 13);
        for (position, velocity) in CHAIN_PAIRS {
            assert_eq!(exact.core_by_core.row(position).iter().sum::<f64>(), 1.0);
            assert_eq!(exact.core_by_core[(position, velocity)], 1.0);
        }
    }
}

#[test]
fn analytic_one_pass_and_finite_difference_jacobians_give_the_same_run() {
    // The stiff chain (damping 2e3 on the last mass), adaptively at 1e-6, with a fresh
    // Jacobian every step: by finite differences (the path every other test system takes),
    // by `linearise`, and by `rhs_and_linearisation` (the ring pack's fresh-Jacobian path).
    // Measured: ROS2S 2155 accepted and 3 rejected steps on every path, the finite-difference
    // run 1.8e-9 from the analytic one (scaled), both 2.1e-6 from the exact solution;
    // ROS34PW2 202 and 1, 4.6e-11 apart, 8.2e-6 from it.
    for method in METHODS {
        let (differences, analytic, one_pass) = (FiniteDifferences::new(2e3), Analytic::new(2e3), OnePass::new(2e3));
        let by_differences = run_chain(&differences, method, Some(1e-6), 10, 1.0, 1);
        let by_linearise = run_chain(&analytic, method, Some(1e-6), 10, 1.0, 1);
        let by_one_pass = run_chain(&one_pass, method, Some(1e-6), 10, 1.0, 1);
        let jacobians = by_linearise.statistics.jacobian_evaluations;
        // Each run took its path: every Jacobian from `linearise`, or every one from the one
        // pass, which also gave the step's first rates (one right-hand side fewer each).
        assert_eq!(differences.calls.get()[1..], [0, 0]);
        assert_eq!(analytic.calls.get()[1..], [jacobians, 0]);
        assert_eq!(one_pass.calls.get()[1..], [0, jacobians]);
        assert_eq!(one_pass.calls.get()[0] + jacobians, analytic.calls.get()[0]);
        // One pass or two, the same rates and Jacobian: the same run to the bit.
        assert_eq!(by_one_pass, by_linearise, "{method:?}");
        // Finite differences: the same steps, 7 right-hand sides more a Jacobian (6 columns
        // and the time derivative), and a solution within a tenth of the tolerance.
        let (fd, an) = (by_differences.statistics, by_linearise.statistics);
        assert_eq!((fd.accepted_steps, fd.rejected_steps), (an.accepted_steps, an.rejected_steps), "{method:?}");
        assert_eq!(fd.rhs_evaluations, an.rhs_evaluations + 7 * jacobians, "{method:?}");
        let apart = chain_difference(&by_differences, &by_linearise);
        assert!(apart < 1e-7, "{method:?}: analytic and finite-difference runs {apart:e} apart");
        for state in [&by_differences, &by_linearise] {
            let (core, quadrature) = chain_error(state, 2e3);
            assert!(core < 2e-5 && quadrature < 2e-5, "{method:?}: error {core:e}, {quadrature:e}");
        }
    }
}

#[test]
fn the_sparse_pattern_and_the_kinematic_pairs_change_the_algebra_not_the_solution() {
    // 200 equal steps of the stiff chain with the analytic Jacobian, its linear systems
    // solved four ways: over the declared 13-entry pattern or dense, with the three
    // positions eliminated or not. Equal steps, so that no accept/reject decision can
    // differ: what is left is round-off (measured at most 1.4e-14 scaled; the dense solve
    // with pairs equals the sparse one to the bit).
    for method in METHODS {
        let sparse_pairs = run_chain(&Chain::<true, false, true, true>::new(2e3), method, None, 200, 1.0, 1);
        let dense_pairs = run_chain(&Chain::<true, false, false, true>::new(2e3), method, None, 200, 1.0, 1);
        let sparse = run_chain(&Chain::<true, false, true, false>::new(2e3), method, None, 200, 1.0, 1);
        let dense = run_chain(&Chain::<true, false, false, false>::new(2e3), method, None, 200, 1.0, 1);
        for (what, other) in
            [("dense, pairs", &dense_pairs), ("sparse, no pairs", &sparse), ("dense, no pairs", &dense)]
        {
            let apart = chain_difference(&sparse_pairs, other);
            assert!(apart < 1e-13, "{method:?}, {what}: {apart:e} from sparse with pairs");
            assert_eq!(other.statistics, sparse_pairs.statistics, "{method:?}, {what}");
        }
        // And the steps were real: the solution is the exact one to the methods' accuracy at
        // h = 5e-3 (measured 1.7e-4 with ROS2S, 5.7e-6 with ROS34PW2).
        let (core, _) = chain_error(&sparse_pairs, 2e3);
        assert!(core < if method == Method::Ros2s { 5e-4 } else { 2e-5 }, "{method:?}: {core:e}");
    }
}

#[test]
fn order_on_the_chain_is_the_methods_and_only_ros34pw2_keeps_it_with_a_wrong_jacobian() {
    // The non-stiff chain (nonlinear springs, damping 0.4 on the last mass) in 50, 100 and
    // 200 equal steps over 1 s; observed order log2(e(h) / e(h/2)) of the states and of the
    // quadrature (the dissipated energy, riding in the same stages). Measured, last halving:
    // exact Jacobian ROS2S 1.99 / 2.05, ROS34PW2 2.99 / 2.98; a Jacobian whose velocity rows
    // are 0.7 of the true ones: ROS34PW2 2.99 / 2.91 (a W-method), ROS2S 1.02 / 0.99 (it is
    // not: `sum b g` = 0.207, see the tableau test); a Jacobian kept for 8 steps: ROS2S
    // 2.07 / 1.95 (the kept Jacobian is off by O(8 h), which costs it an order of its local
    // error, not of its global one), ROS34PW2 2.98 / 2.92.
    let observed = |method: Method, factor: f64, age: u32| {
        let errors: Vec<(f64, f64)> = [50, 100, 200]
            .into_iter()
            .map(|steps| {
                let mut chain = Analytic::new(0.4);
                chain.jacobian_factor = factor;
                chain_error(&run_chain(&chain, method, None, steps, 1.0, age), 0.4)
            })
            .collect();
        (math::log2(errors[1].0 / errors[2].0), math::log2(errors[1].1 / errors[2].1), errors)
    };
    for (method, factor, age, order) in [
        (Method::Ros2s, 1.0, 1, 2.0),
        (Method::Ros34pw2, 1.0, 1, 3.0),
        (Method::Ros34pw2, 0.7, 1, 3.0),
        (Method::Ros2s, 0.7, 1, 1.0),
        (Method::Ros2s, 1.0, 8, 2.0),
        (Method::Ros34pw2, 1.0, 8, 3.0),
    ] {
        let (core, quadrature, errors) = observed(method, factor, age);
        let what =
            format!("{method:?}, Jacobian x {factor}, age {age}: orders {core:.3} / {quadrature:.3}, {errors:?}");
        assert!((core - order).abs() < 0.15, "{what}");
        assert!((quadrature - order).abs() < 0.2, "{what}");
    }
}

/// The untransformed coefficients of a tableau, recovered from what the integrator uses
/// (`a`, `c`, `m`, `e`): `Gamma^-1 = diag(1/gamma) - C`, `alpha = A Gamma`, `b = m Gamma`,
/// `b_embedded = (m - e) Gamma` (Hairer & Wanner IV.7.25). Lower-triangular, `stages`
/// square.
struct Untransformed {
    stages: usize,
    gamma: f64,
    /// Strictly lower.
    alpha: [[f64; 4]; 4],
    /// Lower, with `gamma` on the diagonal.
    gamma_full: [[f64; 4]; 4],
    b: [f64; 4],
    b_embedded: [f64; 4],
}

/// Inverse of a lower-triangular `n x n` matrix by forward substitution.
fn lower_inverse(n: usize, matrix: &[[f64; 4]; 4]) -> [[f64; 4]; 4] {
    let mut inverse = [[0.0; 4]; 4];
    for column in 0..n {
        for row in 0..n {
            let mut sum = if row == column { 1.0 } else { 0.0 };
            for k in 0..row {
                sum -= matrix[row][k] * inverse[k][column];
            }
            inverse[row][column] = sum / matrix[row][row];
        }
    }
    inverse
}

fn untransform(t: &Tableau) -> Untransformed {
    let n = t.stages;
    let mut gamma_inverse = [[0.0; 4]; 4];
    for i in 0..n {
        for j in 0..n {
            gamma_inverse[i][j] = if i == j { 1.0 / t.gamma } else { 0.0 } - t.c[i][j];
        }
    }
    let gamma_full = lower_inverse(n, &gamma_inverse);
    let times = |row: &[f64; 4]| -> [f64; 4] {
        std::array::from_fn(|j| if j < n { (0..n).map(|k| row[k] * gamma_full[k][j]).sum() } else { 0.0 })
    };
    let alpha = std::array::from_fn(|i| if i < n { times(&t.a[i]) } else { [0.0; 4] });
    let embedded: [f64; 4] = std::array::from_fn(|i| t.m[i] - t.e[i]);
    Untransformed { stages: n, gamma: t.gamma, alpha, gamma_full, b: times(&t.m), b_embedded: times(&embedded) }
}

impl Untransformed {
    /// `alpha_i = sum_j alpha_ij`, and `g_i = sum_(j <= i) gamma_ij`.
    fn row_sums(&self) -> ([f64; 4], [f64; 4]) {
        (std::array::from_fn(|i| self.alpha[i].iter().sum()), std::array::from_fn(|i| self.gamma_full[i].iter().sum()))
    }

    /// The residuals of the conditions for order `order` (at most 3) of a Rosenbrock method
    /// (the exact Jacobian) with weights `b`: Hairer & Wanner IV.7, Table 7.1, in
    /// `beta_ij = alpha_ij + gamma_ij`, `beta'_i = sum_(j < i) beta_ij`.
    fn rosenbrock_residuals(&self, b: &[f64; 4], order: usize) -> Vec<f64> {
        let (n, g) = (self.stages, self.gamma);
        let (alpha_sum, _) = self.row_sums();
        let beta = |i: usize, j: usize| self.alpha[i][j] + self.gamma_full[i][j];
        let beta_prime: Vec<f64> = (0..n).map(|i| (0..i).map(|j| beta(i, j)).sum()).collect();
        let sum = |term: &dyn Fn(usize) -> f64| (0..n).map(|i| b[i] * term(i)).sum::<f64>();
        let mut residuals = vec![sum(&|_| 1.0) - 1.0];
        if order >= 2 {
            residuals.push(sum(&|i| beta_prime[i]) - (0.5 - g));
        }
        if order >= 3 {
            residuals.push(sum(&|i| alpha_sum[i] * alpha_sum[i]) - 1.0 / 3.0);
            residuals.push(sum(&|i| (0..i).map(|k| beta(i, k) * beta_prime[k]).sum()) - (1.0 / 6.0 - g + g * g));
        }
        residuals
    }

    /// The same for a W-method, whose matrix `T` is any approximation of the Jacobian: the
    /// elementary differentials with `T` in them must vanish on their own. From the
    /// expansion of `k_i = h f(x + sum alpha_ij k_j) + h T sum gamma_ij k_j`: order 1
    /// `sum b = 1`; order 2 `sum b alpha_i = 1/2` (f'f), `sum b g_i = 0` (T f); order 3
    /// `sum b alpha_i^2 = 1/3` (f''(f, f)), `sum b alpha_ij alpha_j = 1/6` (f'f'f),
    /// `sum b alpha_ij g_j = 0` (f'T f), `sum b gamma_ij alpha_j = 0` (T f'f),
    /// `sum b gamma_ij g_j = 0` (T T f).
    fn w_residuals(&self, b: &[f64; 4], order: usize) -> Vec<f64> {
        let n = self.stages;
        let (alpha_sum, g) = self.row_sums();
        let sum = |term: &dyn Fn(usize) -> f64| (0..n).map(|i| b[i] * term(i)).sum::<f64>();
        let mut residuals = vec![sum(&|_| 1.0) - 1.0];
        if order >= 2 {
            residuals.push(sum(&|i| alpha_sum[i]) - 0.5);
            residuals.push(sum(&|i| g[i]));
        }
        if order >= 3 {
            let alpha = |i: usize, v: &[f64; 4]| (0..n).map(|j| self.alpha[i][j] * v[j]).sum::<f64>();
            let gamma = |i: usize, v: &[f64; 4]| (0..n).map(|j| self.gamma_full[i][j] * v[j]).sum::<f64>();
            residuals.push(sum(&|i| alpha_sum[i] * alpha_sum[i]) - 1.0 / 3.0);
            residuals.push(sum(&|i| alpha(i, &alpha_sum)) - 1.0 / 6.0);
            residuals.push(sum(&|i| alpha(i, &g)));
            residuals.push(sum(&|i| gamma(i, &alpha_sum)));
            residuals.push(sum(&|i| gamma(i, &g)));
        }
        residuals
    }

    /// The stability function at infinity, `R(inf) = 1 - b B^-1 1` with `B = alpha + Gamma`.
    fn stability_at_infinity(&self) -> f64 {
        let n = self.stages;
        let mut beta = [[0.0; 4]; 4];
        for i in 0..n {
            for j in 0..n {
                beta[i][j] = self.alpha[i][j] + self.gamma_full[i][j];
            }
        }
        let inverse = lower_inverse(n, &beta);
        1.0 - (0..n).map(|i| self.b[i] * (0..n).map(|j| inverse[i][j]).sum::<f64>()).sum::<f64>()
    }

    /// Stiffly accurate: `b` is the last row of `alpha + Gamma` (the solution is the last
    /// stage's point).
    fn stiffly_accurate(&self) -> bool {
        let last = self.stages - 1;
        (0..self.stages).all(|j| (self.b[j] - (self.alpha[last][j] + self.gamma_full[last][j])).abs() < 1e-14)
    }
}

fn largest(residuals: &[f64]) -> f64 {
    residuals.iter().fold(0.0, |worst, r| worst.max(r.abs()))
}

#[test]
fn the_tableaus_satisfy_their_order_conditions_from_their_coefficients() {
    // From the coefficients the integrator actually uses (a wrong digit in `ros34pw2()` or
    // a slip in `transform` breaks one of these), the conditions of Hairer & Wanner IV.7.
    let ros2s = untransform(&Tableau::ros2s());
    let ros34pw2 = untransform(&Tableau::ros34pw2());
    for (name, tableau) in [("ROS2S", &Tableau::ros2s()), ("ROS34PW2", &Tableau::ros34pw2())] {
        // The time coefficients are the row sums (t + alpha_i h, gamma_i h f_t).
        let untransformed = untransform(tableau);
        let (alpha_sum, gamma_sum) = untransformed.row_sums();
        for i in 0..tableau.stages {
            assert!((tableau.alpha_sum[i] - alpha_sum[i]).abs() < 1e-14, "{name} alpha_{i}");
            assert!((tableau.gamma_sum[i] - gamma_sum[i]).abs() < 1e-14, "{name} gamma_{i}");
            assert!((untransformed.gamma_full[i][i] - tableau.gamma).abs() < 1e-14, "{name} gamma_{i}{i}");
        }
        // Stiffly accurate and L-stable: R(inf) = 0.
        assert!(untransformed.stiffly_accurate(), "{name}");
        assert!(
            untransformed.stability_at_infinity().abs() < 1e-14,
            "{name}: R(inf) {}",
            untransformed.stability_at_infinity()
        );
    }
    // ROS2S: order 2 with the exact Jacobian, and not 3; its embedded solution order 1 and
    // not 2 (the controller's exponent 1/2 assumes it). gamma = 1 - 1/sqrt 2 >= 1/4: A-stable.
    assert!(largest(&ros2s.rosenbrock_residuals(&ros2s.b, 2)) < 1e-15, "{:?}", ros2s.rosenbrock_residuals(&ros2s.b, 2));
    assert!(largest(&ros2s.rosenbrock_residuals(&ros2s.b, 3)) > 1e-3);
    assert!(largest(&ros2s.rosenbrock_residuals(&ros2s.b_embedded, 1)) < 1e-15);
    assert!(largest(&ros2s.rosenbrock_residuals(&ros2s.b_embedded, 2)) > 1e-3);
    assert!(ros2s.gamma >= 0.25);
    // And it is no W-method: with another matrix than the Jacobian its order is 1 (sum b g
    // = gamma (1 - gamma) = 0.207, not 0), which is why a kept Jacobian is watched.
    assert!(largest(&ros2s.w_residuals(&ros2s.b, 1)) < 1e-15);
    assert!((ros2s.w_residuals(&ros2s.b, 2)[2] - ros2s.gamma * (1.0 - ros2s.gamma)).abs() < 1e-15);
    // ROS34PW2: order 3 as a Rosenbrock method and as a W-method, embedded order 2 as both
    // (Rang & Angermann 2005); the coefficients are given to 17 digits.
    for (what, residuals) in [
        ("Rosenbrock order 3", ros34pw2.rosenbrock_residuals(&ros34pw2.b, 3)),
        ("W order 3", ros34pw2.w_residuals(&ros34pw2.b, 3)),
        ("embedded, Rosenbrock order 2", ros34pw2.rosenbrock_residuals(&ros34pw2.b_embedded, 2)),
        ("embedded, W order 2", ros34pw2.w_residuals(&ros34pw2.b_embedded, 2)),
    ] {
        assert!(largest(&residuals) < 1e-14, "ROS34PW2 {what}: {residuals:?}");
    }
    assert!(largest(&ros34pw2.rosenbrock_residuals(&ros34pw2.b_embedded, 3)) > 1e-3, "the embedded order is 2, not 3");
}
