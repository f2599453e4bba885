//! [`Rosenbrock`], the integrator, and its outer loop: `advance_to` lands exactly on the
//! target time, takes the rates at each step's start, decides whether the kept Jacobian
//! still serves (its age, the last step's error, the system's regime), ends a step at the
//! system's step limit, and sets the next step from the error norm ([`step_factor`]);
//! `advance_to_observing` shows each accepted step to an observer on the way. What
//! one step computes is in `step.rs`, how a Jacobian is taken in `jacobian.rs`, the
//! iteration matrix in `iteration_matrix.rs`.

use nalgebra::SVector;

use super::linear::{EliminationPlan, Factorisation};
use super::step::{all_finite, StepOutcome};
use super::tableau::Tableau;
use super::{JacobianCache, Method, OdeSystem, SolverError, SolverSettings, SolverState};

/// The integrator: settings, tableau and the LU cache. The LU is derived data, rebuilt
/// deterministically from [`SolverState`] when missing, so it is not part of the state.
pub struct Rosenbrock<const NC: usize, const NQ: usize> {
    pub settings: SolverSettings,
    /// The tableau of `settings.method()`, and that method (rebuilt if the setting changes).
    pub(super) tableau: Tableau,
    method: Method,
    /// The Jacobian kept between steps (part of an FMU state).
    pub cache: JacobianCache<NC, NQ>,
    /// LU of the iteration matrix: derived from `cache` and the step, never saved. Its
    /// buffers are overwritten in place; `lu_built_for` is the step it holds (`None`: it
    /// holds nothing valid).
    pub(super) lu: Box<Factorisation<NC>>,
    pub(super) lu_built_for: Option<f64>,
    /// Elimination order for the system's Jacobian pattern, built at the first step.
    pub(super) plan: Option<Box<EliminationPlan<NC>>>,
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
        self.advance_to_observing(system, state, target_time, |_| {})
    }

    /// [`Self::advance_to`], showing `accepted` the solution after every accepted step, in
    /// order: the last one shown ends on `target_time` (or a round-off sliver before it,
    /// which is then skipped without a step); a rejected step shows nothing. For what step
    /// ends show and communication points do not: how often a state crossed a threshold
    /// between points. The observer reads the solution and cannot change it, so a run with
    /// one is bit for bit the run without; on an error it has seen the steps accepted
    /// before it.
    pub fn advance_to_observing<S: OdeSystem<NC, NQ>>(
        &mut self,
        system: &S,
        state: &mut SolverState<NC, NQ>,
        target_time: f64,
        mut accepted: impl FnMut(&SolverState<NC, NQ>),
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
                    accepted(state);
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
