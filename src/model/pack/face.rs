//! The running-face film as a ring's balance sees it: the face tables' inputs from the
//! pressures and the oil, the film's rate and the axial friction on the ring (viscous shear
//! and boundary friction), in plain numbers and with their partial derivatives.

use super::constants::PackConstants;
use crate::math;
use crate::model::dual::Dual;
use crate::model::film::{FaceInputs, FaceResponse, FaceTable};
use crate::model::parameters::RING_COUNT;

/// Sliding speed (m/s) over which boundary friction turns round at a dead centre: the
/// piston takes about 10 us (0.2 deg at 3600 rpm) to cross it.
pub const FRICTION_SMOOTHING_SPEED: f64 = 0.05;
/// Ambient pressure (Pa) that the film viscosity's gauge pressure is taken from.
const AMBIENT_PRESSURE: f64 = crate::model::parameters::ATMOSPHERIC_PRESSURE;

/// A ring's film rate (m/s) and axial friction (N) with their partial derivatives by
/// `(gap, piston velocity, p_above, p_groove, p_below)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FilmPartials {
    /// The film's response in plain numbers (as [`PackConstants::ring_films`] gives it).
    pub values: FaceResponse,
    pub rate: f64,
    pub friction: f64,
    pub rate_by: [f64; 5],
    pub friction_by: [f64; 5],
}

impl PackConstants {
    /// The face film's inputs for ring `i`: its applied load (elastic plus groove-back
    /// pressure) and the Roelands viscosity at the face's mean pressure, with
    /// `d viscosity / d p_groove`.
    fn face_inputs(
        &self,
        i: usize,
        gap: f64,
        piston_velocity: f64,
        (above, groove, below): (f64, f64, f64),
        (viscosity_at_zero_pressure, pressure_coefficient): (f64, f64),
    ) -> (FaceInputs, f64) {
        let ring = &self.rings[i];
        let applied_load = ring.elastic_load + ring.axial_height * groove;
        let mean_gauge = ring.elastic_pressure + groove - AMBIENT_PRESSURE;
        let viscosity = viscosity_at_zero_pressure * math::exp(pressure_coefficient * mean_gauge.max(0.0));
        let viscosity_by_groove = if mean_gauge > 0.0 { viscosity * pressure_coefficient } else { 0.0 };
        // The liner moves past the ring at -v: along +x (downward) when the piston rises.
        let inputs = FaceInputs {
            gap,
            sliding_velocity: piston_velocity,
            viscosity,
            pressure_upper: above,
            pressure_lower: below,
            applied_load,
        };
        (inputs, viscosity_by_groove)
    }

    /// Boundary friction `tau0 A_e + zeta W_a` of ring `i` (N/m) from the face's contact
    /// integral and asperity load.
    fn boundary_friction(&self, i: usize, contact_area: f64, asperity_load: f64) -> f64 {
        self.rings[i].boundary_shear * contact_area + self.asperity_friction_coefficient * asperity_load
    }

    /// Film response and the axial friction force on each ring (N, up positive): viscous
    /// shear plus boundary friction `tau0 A_e + zeta W_a` against the sliding direction.
    /// The rings' films are solved side by side ([`FaceTable::respond_each`]).
    pub fn ring_films(
        &self,
        gaps: [f64; RING_COUNT],
        piston_velocity: f64,
        pressures: [(f64, f64, f64); RING_COUNT],
        oil: (f64, f64),
    ) -> [(FaceResponse, f64); RING_COUNT] {
        let inputs = std::array::from_fn(|i| self.face_inputs(i, gaps[i], piston_velocity, pressures[i], oil).0);
        let responses = FaceTable::respond_each(self.rings.each_ref().map(|ring| &*ring.face), inputs);
        let (direction, _) = friction_direction(piston_velocity);
        std::array::from_fn(|i| {
            let response = responses[i];
            let boundary = self.boundary_friction(i, response.contact_area, response.asperity_load);
            let axial = -self.circumference * (response.viscous_friction + boundary * direction);
            (response, axial)
        })
    }

    /// [`Self::ring_films`]' rate and axial friction of ring `i` with their partial
    /// derivatives by `(gap, piston velocity, p_above, p_groove, p_below)`, from the film's
    /// dual numbers (ring by ring: see [`FaceTable::respond_with_derivatives`]).
    pub fn ring_film_partials(
        &self,
        i: usize,
        gap: f64,
        piston_velocity: f64,
        pressures: (f64, f64, f64),
        oil: (f64, f64),
    ) -> FilmPartials {
        let height = self.rings[i].axial_height;
        let (inputs, viscosity_by_groove) = self.face_inputs(i, gap, piston_velocity, pressures, oil);
        let values = self.rings[i].face.respond_with_derivatives(&inputs);
        // Each value's partials: gap, velocity, p_above, p_groove, p_below. The gas load
        // b (w p_U + (1 - w) p_B), b the face width (the axial height), enters the balance
        // as a negative applied load.
        let by = |dual: Dual, shear: f64| {
            let [gap, velocity, load, eta] = dual.gradient;
            [
                gap,
                velocity,
                -load * height * values.gas_weight + shear,
                load * height + eta * viscosity_by_groove,
                -load * height * (1.0 - values.gas_weight) - shear,
            ]
        };
        let viscous = by(values.viscous_friction, values.gas_shear_coefficient);
        let rate_by = by(values.gap_rate, 0.0);
        let (direction, direction_by_velocity) = friction_direction(piston_velocity);
        let boundary = self.boundary_friction(i, values.contact_area.value, values.asperity_load.value);
        let boundary_by_gap =
            self.boundary_friction(i, values.contact_area.gradient[0], values.asperity_load.gradient[0]);
        let c = -self.circumference;
        FilmPartials {
            values: values.values(),
            rate: values.gap_rate.value,
            friction: c * (values.viscous_friction.value + boundary * direction),
            rate_by,
            friction_by: [
                c * (viscous[0] + boundary_by_gap * direction),
                c * (viscous[1] + boundary * direction_by_velocity),
                c * viscous[2],
                c * viscous[3],
                c * viscous[4],
            ],
        }
    }
}

/// Direction of boundary friction: `sign(v)` smoothed over
/// [`FRICTION_SMOOTHING_SPEED`], `v / sqrt(v^2 + v0^2)`, and its derivative by `v`.
#[inline]
fn friction_direction(piston_velocity: f64) -> (f64, f64) {
    let smoothing = FRICTION_SMOOTHING_SPEED * FRICTION_SMOOTHING_SPEED;
    let inverse_speed = 1.0 / (piston_velocity * piston_velocity + smoothing).sqrt();
    (piston_velocity * inverse_speed, smoothing * inverse_speed * inverse_speed * inverse_speed)
}
