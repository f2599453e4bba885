//! Adaptive, L-stable, linearly implicit one-step integrators of Rosenbrock type, both
//! stiffly accurate ([`Method`]): ROS2S (2 stages, order 2, embedded linearly implicit
//! Euler; the default) and the W-method ROS34PW2 (Rang & Angermann 2005: 4 stages, order 3,
//! embedded order 2). The ring pack's right-hand side is what a step costs, and ROS2S takes
//! two of them where ROS34PW2 takes four: at 1e-3 it is as accurate on the ring pack as
//! ROS34PW2 at 1e-4, in 1.6 times less time. Once the squeeze film's kinks became step ends
//! ([`OdeSystem::step_limit`]) its lower order stopped costing steps: before them it took
//! four times ROS34PW2's.
//!
//! Knows nothing of rings or FMI. It works on [`OdeSystem`]: a stiff *core* of `NC` states
//! that feed back into the right-hand side, plus `NQ` *quadratures* (running integrals such
//! as cumulative blow-by) whose rates depend on the core but never feed back. The split
//! keeps the LU factorisation at `NC x NC` while the quadratures ride along in the same
//! stages, so linear invariants such as mass conservation (core masses + integrated
//! boundary flows) hold to round-off, not just to tolerance.
//!
//! Keeping a Jacobian: ROS34PW2's order conditions hold for any approximation of the
//! Jacobian (a W-method). ROS2S's do not: with a kept Jacobian its local error gains a
//! term of order h^2 times the Jacobian's change since it was taken, which the error
//! estimate sees. Kept only while the error norm stays small and the regime unchanged, it
//! costs the ring pack no accuracy that the benchmark or the periodic orbit shows, and saves
//! a tenth of the time. When kept
//! (`jacobian_reuse_error > 0`), a Jacobian is re-evaluated only after a rejected step or a
//! step with a larger error, when it is `jacobian_max_age` steps old, when the system's
//! discrete regime ([`OdeSystem::regime`]) has changed since it was evaluated, or on
//! request ([`Rosenbrock::invalidate_jacobian`], e.g. after the inputs jump); the LU is
//! refactored only when the step size moves by more than `lu_reuse_ratio`.
//!
//! A system may also announce kinks of its right-hand side ([`OdeSystem::step_limit`]): a
//! step then ends on the kink instead of failing its error test across it.
//!
//! The linear systems are factorised over the system's declared Jacobian pattern
//! ([`OdeSystem::JACOBIAN_PATTERN`], `linear.rs`): for the ring pack 80 multiply-adds where
//! a dense 11 x 11 LU takes 440.
//!
//! The complete integrator state is [`SolverState`]: plain `Copy` data, so an FMU state
//! copy is a copy and a restored run repeats bit for bit.

use nalgebra::{SMatrix, SVector};

mod linear;
#[cfg(test)]
mod tests;

use linear::{DenseLu, EliminationPlan, Factorisation};

#[cfg(test)]
mod controller_tests {
    use crate::math;

    #[test]
    fn inverse_cube_root_is_accurate_over_the_controller_range() {
        for k in -120..=120 {
            let x = math::powf(10f64, k as f64 / 10.0);
            let exact = math::powf(x, -1.0 / 3.0);
            assert!((super::inverse_cube_root(x) - exact).abs() < 1e-9 * exact, "{x}");
        }
    }
}

pub use crate::ode::{Linearisation, OdeSystem};

/// The Rosenbrock method of a [`Rosenbrock`] integrator.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Two stages, order 2, embedded order 1, stiffly accurate, L-stable: two right-hand
    /// sides a step. The default: at engineering tolerances (1e-3) it is as accurate as
    /// ROS34PW2 at 1e-4 on the ring pack and takes half the right-hand sides.
    Ros2s,
    /// ROS34PW2 (Rang & Angermann 2005): four stages, order 3, embedded order 2, stiffly
    /// accurate, a W-method. For tight tolerances, where its order pays.
    Ros34pw2,
}

impl Method {
    /// The method of order `order` (the FMU parameter `solver.order`), if there is one.
    pub fn of_order(order: f64) -> Option<Self> {
        match order {
            2.0 => Some(Method::Ros2s),
            3.0 => Some(Method::Ros34pw2),
            _ => None,
        }
    }

    /// Its order, as `solver.order` names it.
    pub fn order(self) -> f64 {
        match self {
            Method::Ros2s => 2.0,
            Method::Ros34pw2 => 3.0,
        }
    }
}

/// Numerical knobs, one `Copy` struct. Defaults are chosen for the ring-pack model at
/// 1-degree communication steps; each says what it costs.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SolverSettings {
    /// The method by its order: 2 = [`Method::Ros2s`], 3 = [`Method::Ros34pw2`] (a number,
    /// so that it is an FMU parameter like the others; anything else is refused by the
    /// parameter check).
    pub order: f64,
    /// Relative tolerance of the local error. Steps scale as tol^(-1/2) with ROS2S (halving
    /// it costs about 40 % more steps where accuracy sets them) and tol^(-1/3) with ROS34PW2.
    pub relative_tolerance: f64,
    /// Absolute tolerance as a fraction of each state's typical magnitude.
    pub absolute_tolerance_factor: f64,
    /// Smallest step before the solver gives up (s).
    pub min_step: f64,
    /// Largest step (s); also the first step's upper bound.
    pub max_step: f64,
    /// Accepted steps a Jacobian may serve before it is re-evaluated. 1 = every step.
    pub jacobian_max_age: u32,
    /// A Jacobian is kept for the next step only while the last accepted step's error norm
    /// stays below this, `jacobian_max_age` allows it and the system's regime is the one it
    /// was evaluated in (0 = a fresh Jacobian every step). The default keeps it through
    /// quiet steps: for the ring pack at 1-degree steps about half the steps keep it (5 %
    /// faster), at 0.25 degree four in five (1.2x). Without the regime test, keeping it
    /// (0.3 with age 16, an earlier default) settled the reference case on a periodic orbit
    /// with 29 % more blow-by than every tolerance from 1e-4 to 1e-7 with a fresh Jacobian,
    /// which agree within 0.1 % (`examples/orbit_check.rs`): the W-method's error estimate
    /// does not see what a Jacobian from before a ring landed or a film touched does. With
    /// it, 0.02 to 0.1 settle on that orbit (1.167 mg).
    pub jacobian_reuse_error: f64,
    /// The LU is kept while the step stays within this ratio of the step it was built for.
    /// Reuse across different steps is valid for a W-method but measured worse here: the
    /// default keeps it only for equal steps (consecutive 1-degree communication steps).
    pub lu_reuse_ratio: f64,
    /// Steps allowed inside one `advance_to` before it reports failure.
    pub max_steps_per_call: u32,
}

impl Default for SolverSettings {
    fn default() -> Self {
        Self {
            order: 2.0,
            relative_tolerance: 1e-3,
            absolute_tolerance_factor: 1e-3,
            min_step: 1e-14,
            max_step: 1e-3,
            jacobian_max_age: 16,
            jacobian_reuse_error: 0.02,
            lu_reuse_ratio: 1.0 + 1e-7,
            max_steps_per_call: 200_000,
        }
    }
}

impl SolverSettings {
    /// The method [`Self::order`] names (ROS2S for an order the parameter check refuses).
    pub fn method(&self) -> Method {
        Method::of_order(self.order).unwrap_or(Method::Ros2s)
    }
}

/// Counters, for benchmarks and diagnostics.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct SolverStatistics {
    pub accepted_steps: u64,
    pub rejected_steps: u64,
    pub rhs_evaluations: u64,
    pub jacobian_evaluations: u64,
    pub lu_factorisations: u64,
}

#[derive(Clone, Debug, PartialEq)]
pub enum SolverError {
    /// The step size fell below `min_step` while the error test kept failing.
    StepTooSmall { time: f64, step: f64 },
    /// `max_steps_per_call` steps did not reach the target time.
    TooManySteps { time: f64, target: f64 },
    /// The iteration matrix is singular.
    SingularMatrix { time: f64 },
    /// The right-hand side returned NaN or infinity at the start of a step.
    NonFiniteRhs { time: f64 },
}

impl std::fmt::Display for SolverError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SolverError::StepTooSmall { time, step } => {
                write!(f, "solver step fell to {step:e} s at t = {time} s without meeting the tolerance")
            }
            SolverError::TooManySteps { time, target } => {
                write!(f, "solver needed too many steps between t = {time} s and t = {target} s")
            }
            SolverError::SingularMatrix { time } => {
                write!(f, "singular iteration matrix at t = {time} s")
            }
            SolverError::NonFiniteRhs { time } => {
                write!(f, "the model's rates are not finite at t = {time} s")
            }
        }
    }
}

/// The solution the integrator carries from step to step. Plain data.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SolverState<const NC: usize, const NQ: usize> {
    pub time: f64,
    pub core: SVector<f64, NC>,
    pub quadrature: SVector<f64, NQ>,
    /// Step the controller proposes next (s); 0 = not yet chosen.
    pub next_step: f64,
    pub statistics: SolverStatistics,
}

impl<const NC: usize, const NQ: usize> SolverState<NC, NQ> {
    pub fn new(time: f64, core: SVector<f64, NC>, quadrature: SVector<f64, NQ>) -> Self {
        Self { time, core, quadrature, next_step: 0.0, statistics: SolverStatistics::default() }
    }
}

/// The Jacobian the integrator keeps between steps, apart from the solution: a failed
/// communication step rolls back the (small) [`SolverState`] and simply invalidates this,
/// while an FMU state copy takes both, so that a restored run repeats bit for bit.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct JacobianCache<const NC: usize, const NQ: usize> {
    /// The Jacobian (core and quadratures by core) and the rates' time derivatives at the
    /// Jacobian's point. A system with [`OdeSystem::rhs_and_linearisation`] writes it in
    /// place.
    pub linearisation: Linearisation<NC, NQ>,
    /// Accepted steps since the Jacobian was evaluated; `u32::MAX` = no valid Jacobian.
    pub jacobian_age: u32,
    /// The system's [`OdeSystem::regime`] where the Jacobian was evaluated.
    pub regime: u64,
    /// Step the kept LU was built for (0 = none). The LU itself is not kept (it is
    /// rebuilt after a restore), but its step is: a rebuilt LU must be the same matrix,
    /// or a restored run would part from the original in the last bits where a step
    /// within `lu_reuse_ratio` of it reused it.
    pub lu_step: f64,
}

impl<const NC: usize, const NQ: usize> Default for JacobianCache<NC, NQ> {
    fn default() -> Self {
        Self { linearisation: Linearisation::zeros(), jacobian_age: u32::MAX, regime: 0, lu_step: 0.0 }
    }
}

/// The ROS34PW2 coefficients in the transformed form of Hairer & Wanner (IV.7.25):
/// `(1/(h gamma) - J) u_i = f(t + alpha_i h, x + sum a_ij u_j) + sum c_ij/h u_j + gamma_i h f_t`,
/// `x_new = x + sum m_i u_i`, error estimate `sum e_i u_i`.
#[derive(Clone, Copy, Debug)]
struct Tableau {
    gamma: f64,
    a: [[f64; 4]; 4],
    c: [[f64; 4]; 4],
    m: [f64; 4],
    e: [f64; 4],
    alpha_sum: [f64; 4],
    gamma_sum: [f64; 4],
    /// Stages used (at most 4) and the embedded solution's order (the controller's exponent
    /// is one over one more than it).
    stages: usize,
    embedded_order: u32,
}

const MAX_STAGES: usize = 4;

impl Tableau {
    /// Rang & Angermann (2005), BIT 45, 761-787, method ROS34PW2.
    fn ros34pw2() -> Self {
        let gamma = 4.358_665_215_084_590e-1;
        let alpha = [
            [0.0, 0.0, 0.0, 0.0],
            [8.717_330_430_169_180_1e-1, 0.0, 0.0, 0.0],
            [8.445_706_001_536_942_3e-1, -1.129_906_423_648_418_5e-1, 0.0, 0.0],
            [0.0, 0.0, 1.0, 0.0],
        ];
        let gamma_full = [
            [gamma, 0.0, 0.0, 0.0],
            [-8.717_330_430_169_180_1e-1, gamma, 0.0, 0.0],
            [-9.033_805_701_304_408_2e-1, 5.418_067_238_809_532_6e-2, gamma, 0.0],
            [2.421_238_070_609_534_6e-1, -1.223_250_583_904_514_7, 5.452_602_553_351_021_4e-1, gamma],
        ];
        let b =
            [2.421_238_070_609_534_6e-1, -1.223_250_583_904_514_7, 1.545_260_255_335_102_0, 4.358_665_215_084_590_0e-1];
        let b_embedded = [3.781_090_314_581_936_9e-1, -9.604_229_221_242_317_8e-2, 0.5, 2.179_332_607_542_295_0e-1];
        Self::transform(gamma, &alpha, &gamma_full, &b, &b_embedded, 4, 2)
    }

    /// The two-stage, stiffly accurate, L-stable Rosenbrock method of order 2 with
    /// `gamma = 1 - 1/sqrt(2)` and the linearly implicit Euler step as its embedded
    /// solution: stage 2 at `t + h` from `x + k1`, `x_new = x + (1 - gamma) k1 + gamma k2`
    /// (Hairer & Wanner's notation; `b` is the last row of `alpha + Gamma`, hence stiffly
    /// accurate, and with `gamma >= 1/4` A-stable, so L-stable).
    fn ros2s() -> Self {
        let gamma = 1.0 - std::f64::consts::FRAC_1_SQRT_2;
        let alpha = [[0.0; 4], [1.0, 0.0, 0.0, 0.0], [0.0; 4], [0.0; 4]];
        // The unused stages keep a unit diagonal so that Gamma stays invertible.
        let gamma_full =
            [[gamma, 0.0, 0.0, 0.0], [-gamma, gamma, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]];
        let b = [1.0 - gamma, gamma, 0.0, 0.0];
        let b_embedded = [1.0, 0.0, 0.0, 0.0];
        Self::transform(gamma, &alpha, &gamma_full, &b, &b_embedded, 2, 1)
    }

    fn of(method: Method) -> Self {
        match method {
            Method::Ros2s => Self::ros2s(),
            Method::Ros34pw2 => Self::ros34pw2(),
        }
    }

    fn transform(
        gamma: f64,
        alpha: &[[f64; 4]; 4],
        gamma_full: &[[f64; 4]; 4],
        b: &[f64; 4],
        b_embedded: &[f64; 4],
        stages: usize,
        embedded_order: u32,
    ) -> Self {
        // Inverse of the lower-triangular Gamma by forward substitution.
        let mut inverse = [[0.0; 4]; 4];
        for column in 0..MAX_STAGES {
            for row in 0..MAX_STAGES {
                let mut sum = if row == column { 1.0 } else { 0.0 };
                for k in 0..row {
                    sum -= gamma_full[row][k] * inverse[k][column];
                }
                inverse[row][column] = sum / gamma_full[row][row];
            }
        }
        let mut a = [[0.0; 4]; 4];
        let mut c = [[0.0; 4]; 4];
        let mut m = [0.0; 4];
        let mut e = [0.0; 4];
        for i in 0..MAX_STAGES {
            for j in 0..MAX_STAGES {
                a[i][j] = (0..MAX_STAGES).map(|k| alpha[i][k] * inverse[k][j]).sum();
                c[i][j] = if i == j { 1.0 / gamma } else { 0.0 } - inverse[i][j];
            }
            m[i] = (0..MAX_STAGES).map(|k| b[k] * inverse[k][i]).sum();
            let m_embedded: f64 = (0..MAX_STAGES).map(|k| b_embedded[k] * inverse[k][i]).sum();
            e[i] = m[i] - m_embedded;
        }
        let alpha_sum = std::array::from_fn(|i| alpha[i].iter().sum());
        let gamma_sum = std::array::from_fn(|i| gamma_full[i].iter().sum());
        Self { gamma, a, c, m, e, alpha_sum, gamma_sum, stages, embedded_order }
    }
}

/// The integrator: settings, tableau and the LU cache. The LU is derived data, rebuilt
/// deterministically from [`SolverState`] when missing, so it is not part of the state.
pub struct Rosenbrock<const NC: usize, const NQ: usize> {
    pub settings: SolverSettings,
    /// The tableau of `settings.method()`, and that method (rebuilt if the setting changes).
    tableau: Tableau,
    method: Method,
    /// The Jacobian kept between steps (part of an FMU state).
    pub cache: JacobianCache<NC, NQ>,
    /// LU of the iteration matrix: derived from `cache` and the step, never saved. Its
    /// buffers are overwritten in place; `lu_built_for` is the step it holds (`None`: it
    /// holds nothing valid).
    lu: Box<Factorisation<NC>>,
    lu_built_for: Option<f64>,
    /// Elimination order for the system's Jacobian pattern, built at the first step.
    plan: Option<Box<EliminationPlan<NC>>>,
}

impl<const NC: usize, const NQ: usize> Rosenbrock<NC, NQ> {
    pub fn new(settings: SolverSettings) -> Self {
        let method = settings.method();
        Self {
            settings,
            tableau: Tableau::of(method),
            method,
            cache: JacobianCache::default(),
            lu: Box::new(Factorisation::new()),
            lu_built_for: None,
            plan: None,
        }
    }

    /// Forget the Jacobian and LU: the next step evaluates a fresh one. Call after the
    /// state was replaced from outside without its cache (a rolled-back step).
    pub fn invalidate_jacobian(&mut self) {
        self.cache.jacobian_age = u32::MAX;
        self.cache.lu_step = 0.0;
        self.lu_built_for = None;
    }

    /// Take a saved Jacobian back (FMU state restore); the LU is rebuilt from it for the
    /// step it was built for, so the continuation repeats bit for bit.
    pub fn restore_cache(&mut self, cache: JacobianCache<NC, NQ>) {
        self.cache = cache;
        self.lu_built_for = None;
    }

    /// Advance `state` to `target_time` exactly, sub-stepping with error control.
    pub fn advance_to<S: OdeSystem<NC, NQ>>(
        &mut self,
        system: &S,
        state: &mut SolverState<NC, NQ>,
        target_time: f64,
    ) -> Result<(), SolverError> {
        if self.settings.method() != self.method {
            self.method = self.settings.method();
            self.tableau = Tableau::of(self.method);
            self.lu_built_for = None;
        }
        let core_scale = system.core_scale();
        let quadrature_scale = system.quadrature_scale();
        if !self.plan.as_ref().is_some_and(|plan| plan.fits(&S::JACOBIAN_PATTERN, S::KINEMATIC_PAIRS)) {
            self.plan = Some(Box::new(EliminationPlan::new(&S::JACOBIAN_PATTERN, S::KINEMATIC_PAIRS)));
            self.lu_built_for = None;
        }
        let mut steps = 0u32;
        // No growth right after a rejection (Hairer & Wanner IV.8): 27 % fewer rejections.
        let mut after_rejection = false;
        // A rejected step leaves the solution where it was: its retry reuses the rates
        // there, and the Jacobian evaluated there.
        let mut rates_here: Option<(SVector<f64, NC>, SVector<f64, NQ>)> = None;
        while state.time < target_time {
            let remaining = target_time - state.time;
            if remaining < self.settings.min_step {
                // A sliver left by round-off: nothing to integrate.
                state.time = target_time;
                break;
            }
            if state.next_step <= 0.0 {
                state.next_step = (remaining * 0.1).min(self.settings.max_step);
            }
            let mut step = state.next_step.min(self.settings.max_step);
            // Land exactly on the target; stretch a step that would leave a sliver.
            let mut hits_target = step >= remaining * 0.999_999;
            if hits_target {
                step = remaining;
            } else if step > 0.5 * remaining {
                step = 0.5 * remaining;
            }
            if step < self.settings.min_step {
                return Err(SolverError::StepTooSmall { time: state.time, step });
            }
            steps += 1;
            if steps > self.settings.max_steps_per_call {
                return Err(SolverError::TooManySteps { time: state.time, target: target_time });
            }
            let (f0_core, f0_quad) = match rates_here.take() {
                Some(rates) => rates,
                None => {
                    let regime = system.regime(state.time, &state.core);
                    let fresh_jacobian =
                        self.cache.jacobian_age >= self.settings.jacobian_max_age || regime != self.cache.regime;
                    // A fresh Jacobian from the system's combined pass is written into the
                    // cache in place (a failed step invalidates the cache anyway).
                    let combined = if fresh_jacobian {
                        system.rhs_and_linearisation(state.time, &state.core, &mut self.cache.linearisation)
                    } else {
                        None
                    };
                    let (f0_core, f0_quad) = match combined {
                        Some(rates) => rates,
                        None => system.rhs(state.time, &state.core),
                    };
                    state.statistics.rhs_evaluations += 1;
                    if !all_finite(&f0_core) || !all_finite(&f0_quad) {
                        return Err(SolverError::NonFiniteRhs { time: state.time });
                    }
                    match combined {
                        Some(_) => self.jacobian_renewed(state),
                        None if fresh_jacobian => {
                            self.evaluate_jacobian(system, state, &f0_core, &f0_quad, &core_scale, step)
                        }
                        None => {}
                    }
                    if fresh_jacobian {
                        self.cache.regime = regime;
                    }
                    (f0_core, f0_quad)
                }
            };
            let limit = system.step_limit(state.time, &state.core, &f0_core);
            if limit < step && limit >= self.settings.min_step {
                step = limit;
                hits_target = false;
            }
            match self.try_step(system, state, step, &f0_core, &f0_quad, &core_scale, &quadrature_scale)? {
                StepOutcome::Accepted { error_norm } => {
                    state.time = if hits_target { target_time } else { state.time + step };
                    state.statistics.accepted_steps += 1;
                    self.cache.jacobian_age = if error_norm <= self.settings.jacobian_reuse_error {
                        self.cache.jacobian_age.saturating_add(1)
                    } else {
                        u32::MAX
                    };
                    let mut factor = step_factor(error_norm, self.tableau.embedded_order);
                    if after_rejection {
                        factor = factor.min(1.0);
                    }
                    after_rejection = false;
                    let proposed = step * factor;
                    // A step that was cut short to hit the target should not shrink the
                    // next one.
                    let base = if hits_target { state.next_step.max(proposed) } else { proposed };
                    state.next_step = base.min(self.settings.max_step);
                }
                StepOutcome::Rejected { error_norm } => {
                    state.statistics.rejected_steps += 1;
                    after_rejection = true;
                    let factor = if error_norm.is_finite() {
                        step_factor(error_norm, self.tableau.embedded_order).min(0.9)
                    } else {
                        0.25
                    };
                    state.next_step = step * factor;
                    if self.cache.jacobian_age > 0 {
                        // A stale Jacobian is the first suspect.
                        self.cache.jacobian_age = u32::MAX;
                    } else {
                        // The Jacobian is this point's own: the retry needs only a new LU.
                        rates_here = Some((f0_core, f0_quad));
                    }
                }
            }
        }
        Ok(())
    }

    fn evaluate_jacobian<S: OdeSystem<NC, NQ>>(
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
    fn jacobian_renewed(&mut self, state: &mut SolverState<NC, NQ>) {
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

    fn factorise(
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

    #[allow(clippy::too_many_arguments)]
    fn try_step<S: OdeSystem<NC, NQ>>(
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

enum StepOutcome {
    Accepted { error_norm: f64 },
    Rejected { error_norm: f64 },
}

/// Step-size factor from the error norm (exponent one over the embedded order plus one:
/// 1/2 for ROS2S, 1/3 for ROS34PW2), with a safety factor and limits that keep the
/// controller from oscillating.
fn step_factor(error_norm: f64, embedded_order: u32) -> f64 {
    if error_norm <= 1e-10 {
        return 3.0;
    }
    let factor = if embedded_order == 1 { 1.0 / error_norm.sqrt() } else { inverse_cube_root(error_norm) };
    (0.9 * factor).clamp(0.2, 3.0)
}

/// Solve `(d I - J) u = r` with the LU of the matrix whose kinematic pairs were
/// eliminated (`inverse_diagonal` = 1/d): fold each position's right-hand side into the
/// other rows, solve the reduced system, recover the positions.
fn solve_reduced<const N: usize>(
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

/// `x^(-1/3)` for `x > 0` to about 1e-7 relative: a bit-level first guess refined by two
/// Newton steps. The step controller needs no more, and libm's `cbrt` was 2 % of the run.
fn inverse_cube_root(x: f64) -> f64 {
    // Exponent and mantissa divided by -3 in the integer image of the float.
    let mut y = f64::from_bits(0x553e_f0ff_289d_d796u64.wrapping_sub(x.to_bits() / 3));
    for _ in 0..3 {
        y *= (4.0 - x * y * y * y) / 3.0;
    }
    y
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

fn all_finite<const N: usize>(vector: &SVector<f64, N>) -> bool {
    vector.iter().all(|value| value.is_finite())
}
