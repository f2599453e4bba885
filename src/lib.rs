//! RingPack: piston ring pack dynamics and blow-by, as an FMI 2.0 Co-Simulation FMU.
//!
//! The rooms, each depending only on those after it: [`fmi2`] (the C boundary) and
//! [`variables`] (the one table of value references from which `modelDescription.xml`,
//! get/set and start values come), [`cosim`] (the co-simulation driver: inputs, ramps,
//! events, rollback, the solver and its settings), [`model`] (pure physics) and [`solver`]
//! (a stiff integrator), which meet only in [`ode`]. [`math`] is where the model and the
//! solver take their transcendental functions from (the same bits on every host), [`cache`]
//! the bounded cache the model keeps its face tables in.

pub mod cache;
pub mod cosim;
pub mod diagnostics;
pub mod documentation;
pub mod fmi2;
pub mod math;
pub mod model;
pub mod model_description;
pub mod ode;
pub mod reference;
pub mod solver;
pub mod variables;
