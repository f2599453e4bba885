//! The co-simulation driver, between the FMI shell and the physics: the inputs and their
//! ramps over a communication step, events, rollback, per-cycle totals and step means, the
//! rings' groove traverses counted at every accepted solver step ([`flutter`]), the
//! outputs it reports ([`Outputs`]), and the ownership of the solver and its settings. It drives [`crate::model`] (the physics,
//! which knows neither the solver nor this room) with [`crate::solver`] through the
//! [`crate::ode`] interface.

pub mod flutter;
pub mod outputs;
pub mod ramp;
pub mod simulation;

pub use outputs::{Outputs, RingOutputs};
pub use ramp::InputRamp;
pub use simulation::{Input, Inputs, Simulation};

use crate::model::parameters::{ModelParameters, ParameterError};
use crate::solver::{Method, SolverSettings};

/// Every parameter of the FMU: the physics' and the integrator's. It dereferences to the
/// physics' set, so `parameters.rings[0]` reads as before.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Parameters {
    pub model: ModelParameters,
    pub solver: SolverSettings,
}

impl std::ops::Deref for Parameters {
    type Target = ModelParameters;
    fn deref(&self) -> &ModelParameters {
        &self.model
    }
}

impl std::ops::DerefMut for Parameters {
    fn deref_mut(&mut self) -> &mut ModelParameters {
        &mut self.model
    }
}

impl Parameters {
    /// Checks between parameters that a per-variable range cannot express: the solver's
    /// (its order names a method; tolerances and step positive), then the physics'.
    pub fn check_consistency(&self) -> Result<(), ParameterError> {
        if Method::of_order(self.solver.order).is_none() {
            return Err(ParameterError::Inconsistent {
                message: format!("solver.order = {} must be 2 (ROS2S) or 3 (ROS34PW2)", self.solver.order),
            });
        }
        if self.solver.held_input_extrapolation != 0.0 && self.solver.held_input_extrapolation != 1.0 {
            return Err(ParameterError::Inconsistent {
                message: format!(
                    "solver.held_input_extrapolation = {} must be 1 (extrapolate held pressures) or 0 (hold them)",
                    self.solver.held_input_extrapolation
                ),
            });
        }
        if self.solver.relative_tolerance <= 0.0 || self.solver.max_step <= 0.0 {
            return Err(ParameterError::Inconsistent {
                message: "solver tolerances and max step must be positive".to_string(),
            });
        }
        self.model.check_consistency()
    }
}
