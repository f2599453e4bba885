//! The integrator's state as plain `Copy` data: the solution ([`SolverState`], with its
//! counters, [`SolverStatistics`]) and the kept Jacobian ([`JacobianCache`]). Apart from the
//! integrator because they are what leaves it: an FMU state copy is a copy of both, a failed
//! communication step rolls back the first and forgets the second, and a restored run
//! repeats bit for bit because nothing else (the LU, the elimination plan) is state.

use nalgebra::SVector;

use super::Linearisation;

/// Counters, for benchmarks and diagnostics.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct SolverStatistics {
    pub accepted_steps: u64,
    pub rejected_steps: u64,
    pub rhs_evaluations: u64,
    pub jacobian_evaluations: u64,
    pub lu_factorisations: u64,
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
    ///
    /// [`OdeSystem::rhs_and_linearisation`]: super::OdeSystem::rhs_and_linearisation
    pub linearisation: Linearisation<NC, NQ>,
    /// Accepted steps since the Jacobian was evaluated; `u32::MAX` = no valid Jacobian.
    pub jacobian_age: u32,
    /// The system's [`OdeSystem::regime`] where the Jacobian was evaluated.
    ///
    /// [`OdeSystem::regime`]: super::OdeSystem::regime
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
