//! The interface between the physics and the integrator: a system `dx/dt = f(t, x)` with a
//! stiff core and quadratures, and its linearisation. The model implements it; the solver
//! integrates whatever implements it. Neither knows the other: both depend on this file.

use nalgebra::{SMatrix, SVector};

/// A system `dx/dt = f(t, x)` split into a stiff core and non-feeding quadratures.
pub trait OdeSystem<const NC: usize, const NQ: usize> {
    /// Rates of the core and of the quadratures at `(t, core)`.
    fn rhs(&self, t: f64, core: &SVector<f64, NC>) -> (SVector<f64, NC>, SVector<f64, NQ>);

    /// Analytic linearisation at `(t, core)`, if the system has one; `None` (the default)
    /// makes the solver use finite differences: `NC + 1` extra right-hand sides.
    fn linearise(&self, _t: f64, _core: &SVector<f64, NC>) -> Option<Linearisation<NC, NQ>> {
        None
    }

    /// The rates and the analytic linearisation at one point in one pass, for systems that
    /// compute the one from the other's parts: the linearisation written into `out` (the
    /// solver's kept one, so that it is not copied), the rates returned. `None` (the
    /// default, `out` untouched): `rhs` then `linearise`.
    fn rhs_and_linearisation(
        &self,
        _t: f64,
        _core: &SVector<f64, NC>,
        _out: &mut Linearisation<NC, NQ>,
    ) -> Option<(SVector<f64, NC>, SVector<f64, NQ>)> {
        None
    }

    /// Pairs `(position, velocity)` of core states with `d position / dt = velocity`
    /// exactly. The solver eliminates each position from the linear systems (a Schur
    /// complement that costs nothing): for the ring pack the 14 x 14 systems become 11 x 11.
    const KINEMATIC_PAIRS: &'static [(usize, usize)] = &[];

    /// Which entries of `d f_core / d core` may be non-zero, `[row][column]`. The solver
    /// factorises its linear systems in a fill-reducing order over this pattern and skips
    /// the rest; entries outside it are taken as zero. Default: dense.
    const JACOBIAN_PATTERN: [[bool; NC]; NC] = [[true; NC]; NC];

    /// Typical magnitude of each core state (used for absolute tolerances and for the
    /// finite-difference increments of the Jacobian). Must be positive.
    fn core_scale(&self) -> SVector<f64, NC>;

    /// Typical magnitude of each quadrature; infinite for a quadrature that only reports
    /// (it is then left out of the error control).
    fn quadrature_scale(&self) -> SVector<f64, NQ>;

    /// Whether a core state is physically admissible (e.g. no negative gas mass). A step
    /// that lands outside is rejected and retried with a smaller step.
    fn admissible(&self, _core: &SVector<f64, NC>) -> bool {
        true
    }

    /// A signature of the system's discrete regime at `(t, core)` (which contacts are
    /// closed, which way things move): the solver keeps a Jacobian for later steps only
    /// while the signature stays the one it was evaluated at. Default: a single regime.
    fn regime(&self, _t: f64, _core: &SVector<f64, NC>) -> u64 {
        0
    }

    /// Longest step (s) from `(t, core)` with `rates` there that does not carry the
    /// solution across a known kink of the right-hand side; the solver ends its step at
    /// most there. Default: no limit.
    fn step_limit(&self, _t: f64, _core: &SVector<f64, NC>, _rates: &SVector<f64, NC>) -> f64 {
        f64::INFINITY
    }
}

/// Partial derivatives of the rates: `d f / d core` and `d f / d t`, for the core and the
/// quadratures.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Linearisation<const NC: usize, const NQ: usize> {
    pub core_by_core: SMatrix<f64, NC, NC>,
    pub quadrature_by_core: SMatrix<f64, NQ, NC>,
    pub core_by_time: SVector<f64, NC>,
    pub quadrature_by_time: SVector<f64, NQ>,
}

impl<const NC: usize, const NQ: usize> Linearisation<NC, NQ> {
    pub fn zeros() -> Self {
        Self {
            core_by_core: SMatrix::zeros(),
            quadrature_by_core: SMatrix::zeros(),
            core_by_time: SVector::zeros(),
            quadrature_by_time: SVector::zeros(),
        }
    }
}
