//! The test system for the paths the ring pack takes: an analytic Jacobian (separately and
//! in one pass with the rates), kinematic pairs and a sparse Jacobian pattern, on a system
//! that has them all ([`Chain`]), with its exact solution, the runs and error measures the
//! tests share, and the check that its analytic linearisation is its derivative (which
//! every comparison in `jacobian_paths.rs` and `convergence.rs` relies on).

use nalgebra::{SVector, Vector1};

use super::with;
use crate::math;
use crate::solver::{Linearisation, Method, OdeSystem, Rosenbrock, SolverSettings, SolverState};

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
pub(super) struct Chain<const ANALYTIC: bool, const ONE_PASS: bool, const SPARSE: bool, const PAIRS: bool> {
    /// Damping of the last mass (N s/m): 2e3 makes its velocity a stiff mode (-4e3 1/s
    /// against the springs' 5-15 rad/s); 0.4 leaves the problem non-stiff.
    last_damping: f64,
    /// Factor on the velocity rows of `d f / d core` that `linearise` returns (1: exact): a
    /// wrong Jacobian, for the W-method property.
    pub(super) jacobian_factor: f64,
    /// Calls of `rhs`, `linearise` and `rhs_and_linearisation`: which path the solver took.
    pub(super) calls: std::cell::Cell<[u64; 3]>,
}

pub(super) type FiniteDifferences = Chain<false, false, true, true>;
pub(super) type Analytic = Chain<true, false, true, true>;
pub(super) type OnePass = Chain<true, true, true, true>;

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
    pub(super) fn new(last_damping: f64) -> Self {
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
pub(super) fn run_chain<S: OdeSystem<6, 1>>(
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
pub(super) fn chain_error(state: &SolverState<6, 1>, last_damping: f64) -> (f64, f64) {
    let chain = Analytic::new(last_damping);
    let exact = Analytic::exact_core(state.time);
    let scale = chain.core_scale();
    let core = (0..6).map(|k| ((state.core[k] - exact[k]) / scale[k]).abs()).fold(0.0, f64::max);
    (core, (state.quadrature[0] - chain.exact_quadrature(state.time)).abs())
}

/// Largest difference between two runs, scaled as in [`chain_error`].
pub(super) fn chain_difference(a: &SolverState<6, 1>, b: &SolverState<6, 1>) -> f64 {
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
