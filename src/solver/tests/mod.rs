//! Textbook stiff problems beside the solver, with reference values.
//!
//! By what they test: `stiff_problems.rs` (Robertson, Prothero-Robinson, a decay with an
//! invariant, L-stability), `convergence.rs` (the error against the tolerance, the order of
//! convergence), `kinks_and_regimes.rs` (a step limit at a kink, a regime change),
//! `chain.rs` (a test system with every path the ring pack takes), `jacobian_paths.rs`
//! (those paths against each other), `order_conditions.rs` (the tableaus' coefficients),
//! `observer.rs` (what an observer of the accepted steps sees, and that it changes nothing).

use super::{Method, SolverSettings};

mod chain;
mod convergence;
mod jacobian_paths;
mod kinks_and_regimes;
mod observer;
mod order_conditions;
mod stiff_problems;

const METHODS: [Method; 2] = [Method::Ros2s, Method::Ros34pw2];

/// Default settings with `method`.
fn with(method: Method) -> SolverSettings {
    SolverSettings { order: method.order(), ..SolverSettings::default() }
}
