//! [`SolverError`]: why `advance_to` gave up, with the time it happened at, in a message a
//! user can act on.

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
