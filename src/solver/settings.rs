//! What a user chooses: the method ([`Method`], by the order the FMU parameter
//! `solver.order` names) and the numerical knobs ([`SolverSettings`], one `Copy` struct,
//! each default with what it costs). Apart from the integrator because they are parameters:
//! a parameter set holds and serializes them, and never needs the integrator's machinery.

/// The Rosenbrock method of a [`Rosenbrock`](super::Rosenbrock) integrator.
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
    /// 1: a cylinder or crankcase pressure the master holds over a step (no derivative) is
    /// continued along the line through its last two communication points' values, over
    /// steps of up to 3 crank degrees (`cosim::simulation::HELD_INPUT_EXTRAPOLATION_LIMIT_DEG`,
    /// where its figures are) and twice the step before; 0: held. Not the integrator's, but the co-simulation's
    /// numerics: held inputs cost the solver 1.7 times the steps of interpolated ones at
    /// 1-degree steps, extrapolated ones 1.05 times.
    pub held_input_extrapolation: f64,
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
            held_input_extrapolation: 1.0,
        }
    }
}

impl SolverSettings {
    /// The method [`Self::order`] names (ROS2S for an order the parameter check refuses).
    pub fn method(&self) -> Method {
        Method::of_order(self.order).unwrap_or(Method::Ros2s)
    }
}
