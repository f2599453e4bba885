//! The pack's surroundings at one instant, as the co-simulation driver gives them: the
//! crank, the pressures above the top ring and below the oil ring with their rates, and the
//! oil. The driver (`cosim::ramp::InputRamp`) says how they run over a step; the physics only
//! asks for them at a time, so it knows nothing of steps, inputs or their ramps.

use super::PackSystem;
use crate::model::kinematics::PistonMotion;

/// The pack's boundary at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Surroundings {
    /// Crank angle (rad, unwrapped; 0 = firing TDC).
    pub theta: f64,
    /// `(sin, cos)` of the crank angle.
    pub sin_cos: (f64, f64),
    /// Crank speed (rad/s).
    pub omega: f64,
    /// `d omega / dt` (rad/s2) of the crank's motion over time: with it the piston's jerk.
    pub omega_rate: f64,
    /// `d omega / dt` (rad/s2) in the piston's acceleration.
    pub kinematic_omega_rate: f64,
    /// Cylinder pressure (Pa, before the model floors it at zero) and its rate (Pa/s).
    pub cylinder_pressure: f64,
    pub cylinder_pressure_rate: f64,
    /// Crankcase pressure (Pa, before the floor) and its rate (Pa/s).
    pub crankcase_pressure: f64,
    pub crankcase_pressure_rate: f64,
    /// Oil viscosity at the liner temperature and zero gauge pressure (Pa s).
    pub oil_viscosity: f64,
    /// `d ln(eta) / dp` at the liner temperature (1/Pa), for the running-face film.
    pub oil_pressure_coefficient: f64,
}

/// Where the pack's surroundings come from: what the driver holds over a step.
pub trait Boundary {
    fn at(&self, time: f64) -> Surroundings;
}

impl<B: Boundary> PackSystem<'_, B> {
    /// The surroundings and the piston's motion at `time`, kept for the next call: a
    /// step's last stage and the next step's first (and its regime) fall on the same time.
    pub(super) fn surroundings_at(&self, time: f64) -> (Surroundings, PistonMotion) {
        if let Some((cached, surroundings, motion)) = self.instant.get() {
            if cached == time {
                return (surroundings, motion);
            }
        }
        let surroundings = self.boundary.at(time);
        let (sin, cos) = surroundings.sin_cos;
        let motion =
            self.constants.crank.motion_from_sin_cos(sin, cos, surroundings.omega, surroundings.kinematic_omega_rate);
        self.instant.set(Some((time, surroundings, motion)));
        (surroundings, motion)
    }
}
