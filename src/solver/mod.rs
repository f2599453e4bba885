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
//!
//! Where things are: `settings.rs` (the method and the knobs), `state.rs` (the plain data an
//! FMU state copies), `error.rs`, `tableau.rs` (the methods' coefficients), `integrator.rs`
//! ([`Rosenbrock`]: the loop to a target time and its step-size control), `jacobian.rs`
//! (taking a Jacobian), `step.rs` (one step and its error estimate), `iteration_matrix.rs`
//! and `linear.rs` (the linear systems), `tests/` (textbook problems with reference values).

mod error;
mod integrator;
mod iteration_matrix;
mod jacobian;
mod linear;
mod settings;
mod state;
mod step;
mod tableau;
#[cfg(test)]
mod tests;

pub use crate::ode::{Linearisation, OdeSystem};
pub use error::SolverError;
pub use integrator::Rosenbrock;
pub use settings::{Method, SolverSettings};
pub use state::{JacobianCache, SolverState, SolverStatistics};
