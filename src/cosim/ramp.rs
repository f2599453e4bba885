//! The inputs over one communication step, linear in time, and the crank they drive: the
//! pack's surroundings at any time inside the step (the physics' [`Boundary`]).

use crate::math;
use crate::model::pack::{Boundary, Surroundings};

/// Inputs over one communication step, linear in time from `start_time` (the master's
/// first-order input derivatives; where none were given, zero-order hold, or for the
/// pressures the line through their last two communication points' values,
/// `Simulation::extrapolated_pressure_rates`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InputRamp {
    pub start_time: f64,
    pub cylinder_pressure: f64,
    pub cylinder_pressure_rate: f64,
    pub crankcase_pressure: f64,
    pub crankcase_pressure_rate: f64,
    /// Crank angle at `start_time` (rad, unwrapped).
    pub theta: f64,
    pub omega: f64,
    /// `d omega / dt` used to integrate `theta` (master's derivative, else 0).
    pub omega_rate: f64,
    /// `d omega / dt` used in the piston acceleration (master's derivative, else the
    /// change between communication points).
    pub kinematic_omega_rate: f64,
    /// `(sin, cos)` of `theta`: the crank angle at any time inside the step follows by the
    /// angle-addition identities, without a trigonometric call per right-hand side.
    pub start_sin_cos: (f64, f64),
    /// Oil viscosity at the liner temperature and zero gauge pressure (Pa s).
    pub oil_viscosity: f64,
    /// `d ln(eta) / dp` at the liner temperature (1/Pa), for the running-face film.
    pub oil_pressure_coefficient: f64,
}

impl InputRamp {
    /// Inputs held at their values from `start_time` on (no rates): for evaluating the
    /// model at one operating point. `pressures` are (cylinder, crankcase), `oil` the
    /// viscosity at zero gauge pressure and its pressure coefficient.
    pub fn held(start_time: f64, theta: f64, omega: f64, pressures: (f64, f64), oil: (f64, f64)) -> Self {
        Self {
            start_time,
            cylinder_pressure: pressures.0,
            cylinder_pressure_rate: 0.0,
            crankcase_pressure: pressures.1,
            crankcase_pressure_rate: 0.0,
            theta,
            omega,
            omega_rate: 0.0,
            kinematic_omega_rate: 0.0,
            start_sin_cos: math::sin_cos(theta),
            oil_viscosity: oil.0,
            oil_pressure_coefficient: oil.1,
        }
    }

    pub fn theta_at(&self, time: f64) -> f64 {
        self.theta + self.angle_since_start(time)
    }

    fn angle_since_start(&self, time: f64) -> f64 {
        let tau = time - self.start_time;
        tau * (self.omega + 0.5 * self.omega_rate * tau)
    }

    /// `(sin, cos)` of the crank angle at `time`.
    pub fn sin_cos_at(&self, time: f64) -> (f64, f64) {
        let delta = self.angle_since_start(time);
        let (sin_delta, cos_delta) = if delta.abs() < 0.05 {
            // Taylor series to the ninth order: error below 1e-17 for |delta| < 0.05.
            let d2 = delta * delta;
            // Multiplied by the reciprocals, not divided: eight divisions sat on the path of
            // every new crank angle (with the twist's reciprocals, 3.6 % of the benchmark).
            let term = |k: f64| d2 * (1.0 / k);
            let sin = delta * (1.0 - term(6.0) * (1.0 - term(20.0) * (1.0 - term(42.0) * (1.0 - term(72.0)))));
            let cos = 1.0 - term(2.0) * (1.0 - term(12.0) * (1.0 - term(30.0) * (1.0 - term(56.0))));
            (sin, cos)
        } else {
            math::sin_cos(delta)
        };
        let (sin0, cos0) = self.start_sin_cos;
        (sin0 * cos_delta + cos0 * sin_delta, cos0 * cos_delta - sin0 * sin_delta)
    }
}

impl Boundary for InputRamp {
    #[inline]
    fn at(&self, time: f64) -> Surroundings {
        let tau = time - self.start_time;
        Surroundings {
            theta: self.theta_at(time),
            sin_cos: self.sin_cos_at(time),
            omega: self.omega + self.omega_rate * tau,
            omega_rate: self.omega_rate,
            kinematic_omega_rate: self.kinematic_omega_rate,
            cylinder_pressure: self.cylinder_pressure + self.cylinder_pressure_rate * tau,
            cylinder_pressure_rate: self.cylinder_pressure_rate,
            crankcase_pressure: self.crankcase_pressure + self.crankcase_pressure_rate * tau,
            crankcase_pressure_rate: self.crankcase_pressure_rate,
            oil_viscosity: self.oil_viscosity,
            oil_pressure_coefficient: self.oil_pressure_coefficient,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crank_angle_by_angle_addition_matches_direct_sine_and_cosine() {
        for (theta, omega, rate) in [(0.3, 377.0, 0.0), (12.0, 377.0, 5000.0), (-1.0, 10.0, -100.0)] {
            let ramp = InputRamp {
                start_time: 1.0,
                cylinder_pressure: 1e5,
                cylinder_pressure_rate: 0.0,
                crankcase_pressure: 1e5,
                crankcase_pressure_rate: 0.0,
                theta,
                omega,
                omega_rate: rate,
                kinematic_omega_rate: rate,
                start_sin_cos: math::sin_cos(theta),
                oil_viscosity: 0.004,
                oil_pressure_coefficient: 1e-8,
            };
            for k in 0..50 {
                let time = 1.0 + k as f64 * 5e-6;
                let (sin, cos) = ramp.sin_cos_at(time);
                let (exact_sin, exact_cos) = math::sin_cos(ramp.theta_at(time));
                assert!((sin - exact_sin).abs() < 1e-14 && (cos - exact_cos).abs() < 1e-14, "{theta} {k}");
            }
        }
    }
}
