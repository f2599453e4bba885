//! Slider-crank kinematics with pin offset (paper Eqs. 5-7, corrected as in MODEL.md 2.1).
//!
//! `y(theta) = r cos(theta) + sqrt(l^2 - (r sin(theta) - delta)^2)`: piston pin height above
//! the crank centre (m), positive towards the head. Velocity and acceleration are the exact
//! time derivatives, `v = y' omega`, `a = y'' omega^2 + y' omega_dot` (the paper's Eq. 7
//! prints tan(phi) for tan(alpha) and drops the `omega_dot` term).

use crate::math;
use crate::model::dual::{Dual, Scalar};

/// Crank geometry: crank radius `r`, rod length `l`, pin offset `delta` (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CrankGeometry {
    pub crank_radius: f64,
    pub rod_length: f64,
    pub pin_offset: f64,
}

/// Pin height and its first two derivatives with respect to crank angle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PinPosition<S = f64> {
    /// `y` (m).
    pub height: S,
    /// `dy/dtheta` (m/rad).
    pub first_derivative: S,
    /// `d2y/dtheta2` (m/rad2).
    pub second_derivative: S,
}

/// Piston motion at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PistonMotion {
    /// Pin height (m).
    pub position: f64,
    /// Velocity (m/s), positive towards the head.
    pub velocity: f64,
    /// Acceleration (m/s2).
    pub acceleration: f64,
}

impl CrankGeometry {
    /// Pin height and derivatives at crank angle `theta` (rad).
    pub fn pin_position(&self, theta: f64) -> PinPosition {
        let (sin, cos) = math::sin_cos(theta);
        self.pin_from_sin_cos(sin, cos)
    }

    /// [`Self::pin_position`] from the sine and cosine of the crank angle, over [`Scalar`]:
    /// in dual numbers of the angle it also gives the derivatives by it (the jerk's third).
    fn pin_from_sin_cos<S: Scalar>(&self, sin: S, cos: S) -> PinPosition<S> {
        let r = self.crank_radius;
        let offset_arm = sin * r - self.pin_offset;
        let offset_arm_rate = cos * r;
        let root = (S::constant(self.rod_length * self.rod_length) - offset_arm * offset_arm).sqrt();
        // One division: the right-hand side evaluates this at every stage.
        let inverse_root = S::constant(1.0) / root;
        let first_derivative = sin * (-r) - offset_arm * offset_arm_rate * inverse_root;
        let product = offset_arm * offset_arm_rate;
        let second_derivative = cos * (-r)
            - (offset_arm_rate * offset_arm_rate - offset_arm * r * sin) * inverse_root
            - product * product * inverse_root * inverse_root * inverse_root;
        PinPosition { height: cos * r + root, first_derivative, second_derivative }
    }

    /// Piston motion at crank angle `theta` (rad), speed `omega` (rad/s) and crank
    /// acceleration `omega_dot` (rad/s2).
    pub fn motion(&self, theta: f64, omega: f64, omega_dot: f64) -> PistonMotion {
        let (sin, cos) = math::sin_cos(theta);
        self.motion_from_sin_cos(sin, cos, omega, omega_dot)
    }

    /// [`Self::motion`] from the sine and cosine of the crank angle.
    pub fn motion_from_sin_cos(&self, sin: f64, cos: f64, omega: f64, omega_dot: f64) -> PistonMotion {
        let pin = self.pin_from_sin_cos(sin, cos);
        PistonMotion {
            position: pin.height,
            velocity: pin.first_derivative * omega,
            acceleration: pin.second_derivative * omega * omega + pin.first_derivative * omega_dot,
        }
    }

    /// Time derivative of the piston acceleration (m/s3) at `theta`, for constant `omega`
    /// and `omega_dot` over the derivative: `y''' omega^3 + 3 y'' omega omega_dot`, with
    /// `y'''` exact, from `y''` in dual numbers of the angle (`d sin = cos`, `d cos = -sin`).
    pub fn jerk(&self, theta: f64, omega: f64, omega_dot: f64) -> f64 {
        let (sin, cos) = math::sin_cos(theta);
        self.jerk_from_sin_cos(sin, cos, omega, omega_dot)
    }

    /// [`Self::jerk`] from the sine and cosine of the crank angle.
    pub fn jerk_from_sin_cos(&self, sin: f64, cos: f64, omega: f64, omega_dot: f64) -> f64 {
        let pin = self.pin_from_sin_cos(Dual::<1>::seeded(sin, 0, cos), Dual::seeded(cos, 0, -sin));
        let [third_derivative] = pin.second_derivative.gradient;
        third_derivative * omega * omega * omega + 3.0 * pin.second_derivative.value * omega * omega_dot
    }

    /// Highest pin position (m), at the top dead centre of the offset crank:
    /// crank and rod in line, `sqrt((l + r)^2 - delta^2)`.
    pub fn top_dead_centre_height(&self) -> f64 {
        ((self.rod_length + self.crank_radius).powi(2) - self.pin_offset.powi(2)).sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn geometry(pin_offset: f64) -> CrankGeometry {
        CrankGeometry { crank_radius: 0.062_57 / 2.0, rod_length: 0.104, pin_offset }
    }

    #[test]
    fn derivatives_match_central_differences() {
        for offset in [0.0, 0.8e-3, -1.2e-3] {
            let crank = geometry(offset);
            let step = 1e-4;
            for k in 0..72 {
                let theta = k as f64 * 0.1 + 0.05;
                let pin = crank.pin_position(theta);
                let before = crank.pin_position(theta - step);
                let after = crank.pin_position(theta + step);
                let first = (after.height - before.height) / (2.0 * step);
                let second = (after.height - 2.0 * pin.height + before.height) / (step * step);
                let second_from_first = (after.first_derivative - before.first_derivative) / (2.0 * step);
                let scale = crank.crank_radius;
                assert!((pin.first_derivative - first).abs() < 1e-6 * scale, "theta {theta}");
                assert!((pin.second_derivative - second_from_first).abs() < 1e-6 * scale, "theta {theta}");
                assert!((pin.second_derivative - second).abs() < 1e-4 * scale, "theta {theta}");
            }
        }
    }

    #[test]
    fn centred_crank_has_textbook_dead_centres() {
        let crank = geometry(0.0);
        let r = crank.crank_radius;
        let l = crank.rod_length;
        let top = crank.pin_position(0.0);
        assert!((top.height - (r + l)).abs() < 1e-15);
        assert!(top.first_derivative.abs() < 1e-15);
        // y'' at TDC = -r (1 + r/l): the classical first+second-order inertia term.
        assert!((top.second_derivative + r * (1.0 + r / l)).abs() < 1e-12);
        let bottom = crank.pin_position(std::f64::consts::PI);
        assert!((bottom.height - (l - r)).abs() < 1e-15);
        assert!((crank.top_dead_centre_height() - (r + l)).abs() < 1e-15);
    }

    #[test]
    fn jerk_matches_time_difference_of_acceleration() {
        let crank = geometry(0.7e-3);
        let (omega, omega_dot) = (377.0, 500.0);
        for k in 0..36 {
            let theta = k as f64 * 0.17;
            let dt = 1e-7;
            let acceleration = |t: f64| {
                let angle = theta + omega * t + 0.5 * omega_dot * t * t;
                crank.motion(angle, omega + omega_dot * t, omega_dot).acceleration
            };
            let numeric = (acceleration(dt) - acceleration(-dt)) / (2.0 * dt);
            let analytic = crank.jerk(theta, omega, omega_dot);
            let scale = crank.crank_radius * omega.powi(3);
            assert!((analytic - numeric).abs() < 1e-5 * scale, "theta {theta}: {analytic} vs {numeric}");
        }
    }

    #[test]
    fn crank_acceleration_term_adds_velocity_over_omega() {
        let crank = geometry(0.5e-3);
        let steady = crank.motion(1.0, 377.0, 0.0);
        let accelerating = crank.motion(1.0, 377.0, 1000.0);
        let pin = crank.pin_position(1.0);
        assert!((accelerating.acceleration - steady.acceleration - 1000.0 * pin.first_derivative).abs() < 1e-9);
    }
}
