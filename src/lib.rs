//! RingPack: piston ring pack dynamics and blow-by, as an FMI 2.0 Co-Simulation FMU.
//!
//! Three seams, each one direction only: [`model`] (pure physics), [`solver`] (stiff
//! integrator on a trait), [`fmi2`] (the C boundary). [`variables`] is the one table of
//! value references from which `modelDescription.xml`, get/set and start values come.
//! [`math`] is where the model and the solver take their transcendental functions from
//! (the same bits on every host).

pub mod diagnostics;
pub mod documentation;
pub mod fmi2;
pub mod math;
pub mod model;
pub mod model_description;
pub mod reference;
pub mod solver;
pub mod variables;
