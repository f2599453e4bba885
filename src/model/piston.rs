//! The piston's secondary motion (issue 14, item 3; the paper's Eq. 25 names `e_t` and
//! `e_b`, and calls their neglect its main limitation): the lateral displacement of the
//! skirt's top and bottom, `e_t` and `e_b`, from the piston's lateral force and moment
//! balance, with the skirt's oil film and asperity contact against the liner.
//!
//! **Coordinates.** `x` is lateral, positive towards the side the crank pin is on during the
//! expansion stroke's first half (`crate::model::kinematics`: the crank pin at `x = r sin
//! theta`), heights `y` up from the skirt's lower edge, the skirt `L` long, the pin at
//! `y_pin`, the piston's centre of gravity at `y_g` and `c_g` to the side of the pin. The
//! piston's axis is at `x(y) = e_b + (e_t - e_b) y / L`; its tilt `(e_t - e_b) / L`.
//! Outputs use the **major thrust side** as positive, `-x`: the rod pushes the piston there
//! while combustion pushes it down.
//!
//! **Forces** (small motion; the rod's own inertia and the rings' forces on the piston left
//! out): the rod carries the axial force `F_a = F_gas + (m_p + m_pin) a` (gas force on the
//! crown and the reciprocating masses' inertia, `a` the piston's acceleration) along its
//! direction, so it pushes the pin sideways by `-F_a (r sin theta - delta) / sqrt(l^2 - (r
//! sin theta - delta)^2)`; the gas force acts on the cylinder's axis, `delta` (the pin offset)
//! from the pin, a moment `delta F_gas` about it; the centre of gravity `c_g - delta` to the
//! side of the pin turns the axial inertia into a moment `-(c_g - delta) m_p a`. The piston
//! turns freely about its pin: lateral balance of piston and pin, moment balance of the
//! piston about the pin (its inertia `I_p` about its centre of gravity), two equations in
//! `e_t''` and `e_b''`.
//!
//! **The skirt's film.** The skirt is two arcs of the bore's radius, `half_arc` either side
//! of the thrust and anti-thrust sides, the film `h = c + b (2 y / L - 1)^2 - x(y) cos(psi)`
//! between it and the liner (`c` the radial clearance at its widest, mid-skirt, `b` the
//! barrel of its profile; no deformation yet). Its pressure comes
//! from the Reynolds equation along the skirt's length at each angle, the circumferential
//! flow left out (a skirt 40 mm long and 54 mm wide per arc is neither a short nor a long
//! bearing; left out, the flow overestimates the pressure), in the piston's frame where the
//! liner slides by `-v`: `(h^3 p')' = -6 mu v h' + 12 mu dh/dt`, ambient at both edges,
//! negative pressures cut off (half-Sommerfeld), and Greenwood-Tripp asperity contact where
//! the film is thin. Both act along the skirt's normal. The film's shear and the asperities'
//! friction oppose the piston's sliding (`skirt.F_friction`).

use nalgebra::SVector;

use super::contact::{equivalent_modulus, AsperityContact};
use super::kinematics::CrankGeometry;
use super::pack::Boundary;
use super::parameters::{ModelParameters, PistonParameters};
use crate::math;
use crate::ode::OdeSystem;

/// Angles across each of the skirt's two arcs. The skirt's discretisation, measured over
/// the README's reference run against 8 angles and 49 points (`examples/piston_motion.rs`,
/// the largest deviation of the pin's displacement over a settled cycle, of its peak): the
/// points along the skirt decide it (8 angles an arc with 13 points: 4.9 %, with 25:
/// 0.9 %), the angles hardly (4 an arc with 25 points: 0.9 %, 2: 2.0 %), so 4 an arc and 25
/// points: 200 nodes, 0.9 %, where 8 an arc and 13 points (208 nodes) had 4.9 %.
pub const SLICES_PER_ARC: usize = 4;
/// Points along the skirt's length at each angle (both edges included).
pub const NODES_ALONG: usize = 25;

/// The piston's states: the lateral displacement of the skirt's top and bottom (m) and
/// their rates (m/s).
pub const TOP: usize = 0;
pub const BOTTOM: usize = 1;
pub const TOP_RATE: usize = 2;
pub const BOTTOM_RATE: usize = 3;
pub const PISTON_STATES: usize = 4;
/// The quadrature: the skirt's friction work (J).
pub const PISTON_QUADRATURES: usize = 1;

/// What the piston's secondary motion needs, SI units: its parameters (`piston`) and what
/// is derived from them and the engine's.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PistonConstants {
    pub piston: PistonParameters,
    pub crank: CrankGeometry,
    pub piston_area: f64,
    /// The bore's radius (m): the skirt's.
    pub radius: f64,
    pub contact: AsperityContact,
    /// Boundary friction coefficient of the skirt's asperities.
    pub asperity_friction: f64,
    /// The cosine of each slice's mid-angle, thrust side first: `psi = side - half_arc +
    /// (slice + 1/2) width` with `width = 2 half_arc / SLICES_PER_ARC`.
    pub slice_cosines: [f64; 2 * SLICES_PER_ARC],
    /// The centred skirt's gap at each point along it (m): the clearance and the barrel.
    pub rest_gap: [f64; NODES_ALONG],
    /// Each point's height above the pin (m): its lever about the pin.
    pub arm: [f64; NODES_ALONG],
}

impl PistonConstants {
    /// From the parameters; `None` where the secondary motion is off.
    pub fn new(parameters: &ModelParameters) -> Option<Self> {
        let (piston, engine, contact) = (&parameters.piston, &parameters.engine, &parameters.contact);
        if piston.secondary_motion != 1.0 {
            return None;
        }
        let modulus = equivalent_modulus(piston.modulus, 0.33, contact.liner_modulus, contact.liner_poisson);
        let width = 2.0 * piston.half_arc / SLICES_PER_ARC as f64;
        let slice_cosines = std::array::from_fn(|n| {
            let side = if n < SLICES_PER_ARC { 0.0 } else { std::f64::consts::PI };
            math::cos(side - piston.half_arc + ((n % SLICES_PER_ARC) as f64 + 0.5) * width)
        });
        let spacing = piston.skirt_length / (NODES_ALONG - 1) as f64;
        let rest_gap = std::array::from_fn(|k| {
            let share = k as f64 / (NODES_ALONG - 1) as f64;
            piston.clearance + piston.barrel * (2.0 * share - 1.0) * (2.0 * share - 1.0)
        });
        let arm = std::array::from_fn(|k| k as f64 * spacing - piston.pin_height);
        Some(Self {
            piston: *piston,
            crank: CrankGeometry {
                crank_radius: 0.5 * engine.stroke,
                rod_length: engine.rod_length,
                pin_offset: engine.pin_offset,
            },
            piston_area: engine.piston_area(),
            radius: 0.5 * engine.bore,
            // The rings' roughness parameters (density, slope) and penalty for the skirt's
            // asperities, at its own roughness and modulus (an aluminium skirt, Poisson 0.33).
            contact: AsperityContact::new(
                piston.roughness,
                contact.roughness_density,
                contact.asperity_slope,
                modulus,
                contact.penalty_factor,
            ),
            asperity_friction: contact.asperity_friction_coefficient,
            slice_cosines,
            rest_gap,
            arm,
        })
    }
}

/// The skirt's loads at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SkirtLoads {
    /// Lateral force on the piston (N, `x`) and its moment about the pin (N m).
    pub force: f64,
    pub moment: f64,
    /// Axial friction force on the piston (N, up positive).
    pub friction: f64,
    /// The thinnest film (m).
    pub thinnest: f64,
}

/// Pressure along one line of the skirt (Pa, at [`NODES_ALONG`] points from the lower edge
/// up), for gaps `h` and gap rates `dh/dt` at those points, sliding speed `velocity` (the
/// piston's, up positive), viscosity `mu`: the Reynolds equation integrated twice by the
/// trapezoidal rule, `p' = -6 mu v / h^2 + (12 mu Q(y) + C) / h^3` with `Q = int dh/dt` and
/// `C` such that the pressure is ambient (0) at both edges.
pub fn line_pressure(
    gaps: &[f64; NODES_ALONG],
    rates: &[f64; NODES_ALONG],
    spacing: f64,
    velocity: f64,
    viscosity: f64,
) -> [f64; NODES_ALONG] {
    line_pressure_of_inverse(&gaps.map(|h| 1.0 / h), rates, spacing, velocity, viscosity)
}

/// [`line_pressure`] from the inverse gaps `1/h`, which the skirt's shear reuses.
fn line_pressure_of_inverse(
    inverse_gaps: &[f64; NODES_ALONG],
    rates: &[f64; NODES_ALONG],
    spacing: f64,
    velocity: f64,
    viscosity: f64,
) -> [f64; NODES_ALONG] {
    let mut flow = [0.0; NODES_ALONG];
    for k in 1..NODES_ALONG {
        flow[k] = flow[k - 1] + 0.5 * spacing * (rates[k - 1] + rates[k]);
    }
    let (mut inverse_square, mut inverse_cube, mut flow_over_cube) =
        ([0.0; NODES_ALONG], [0.0; NODES_ALONG], [0.0; NODES_ALONG]);
    for k in 0..NODES_ALONG {
        let inverse = inverse_gaps[k];
        inverse_square[k] = inverse * inverse;
        inverse_cube[k] = inverse_square[k] * inverse;
        flow_over_cube[k] = flow[k] * inverse_cube[k];
    }
    let trapezoid = |f: &[f64; NODES_ALONG]| {
        spacing * (0.5 * (f[0] + f[NODES_ALONG - 1]) + f[1..NODES_ALONG - 1].iter().sum::<f64>())
    };
    let constant = (6.0 * viscosity * velocity * trapezoid(&inverse_square)
        - 12.0 * viscosity * trapezoid(&flow_over_cube))
        / trapezoid(&inverse_cube);
    let slope = |k: usize| {
        -6.0 * viscosity * velocity * inverse_square[k] + (12.0 * viscosity * flow[k] + constant) * inverse_cube[k]
    };
    let mut pressure = [0.0; NODES_ALONG];
    for k in 1..NODES_ALONG {
        pressure[k] = pressure[k - 1] + 0.5 * spacing * (slope(k - 1) + slope(k));
    }
    pressure
}

impl PistonConstants {
    /// The skirt's loads at displacements `(e_t, e_b)` and rates `(e_t', e_b')`, the piston
    /// sliding at `velocity`, oil viscosity `viscosity`; `thinnest` is left infinite (the
    /// right-hand side does not need it: [`Self::thinnest_film`]).
    ///
    /// Written for the right-hand side's speed: each slice's film is summed on its own
    /// (pressure, its moment arm, its shear) and scaled once, so the slices' chains of
    /// additions overlap instead of queuing on three running totals.
    pub fn skirt_loads(&self, core: &SVector<f64, PISTON_STATES>, velocity: f64, viscosity: f64) -> SkirtLoads {
        let spacing = self.piston.skirt_length / (NODES_ALONG - 1) as f64;
        let width = 2.0 * self.piston.half_arc / SLICES_PER_ARC as f64;
        let area = self.radius * width * spacing;
        let sliding = if velocity > 0.0 {
            1.0
        } else if velocity < 0.0 {
            -1.0
        } else {
            0.0
        };
        let floor = 0.01 * self.contact.roughness;
        let onset = self.contact.onset_gap();
        let (mut lateral, mut lateral_rate) = ([0.0; NODES_ALONG], [0.0; NODES_ALONG]);
        let mut weight = [1.0; NODES_ALONG];
        (weight[0], weight[NODES_ALONG - 1]) = (0.5, 0.5);
        let (profile, arm) = (&self.rest_gap, &self.arm);
        for k in 0..NODES_ALONG {
            let share = k as f64 / (NODES_ALONG - 1) as f64;
            lateral[k] = core[BOTTOM] + (core[TOP] - core[BOTTOM]) * share;
            lateral_rate[k] = core[BOTTOM_RATE] + (core[TOP_RATE] - core[BOTTOM_RATE]) * share;
        }
        let shear_speed = viscosity * velocity.abs();
        let mut loads = SkirtLoads { thinnest: f64::INFINITY, ..SkirtLoads::default() };
        for &cos in &self.slice_cosines {
            let (mut inverse_gaps, mut rates, mut raw) = ([0.0; NODES_ALONG], [0.0; NODES_ALONG], [0.0; NODES_ALONG]);
            for k in 0..NODES_ALONG {
                raw[k] = profile[k] - lateral[k] * cos;
                // The film takes no less than a hundredth of the roughness: the asperities
                // carry the load long before.
                inverse_gaps[k] = 1.0 / raw[k].max(floor);
                rates[k] = -lateral_rate[k] * cos;
            }
            let film = line_pressure_of_inverse(&inverse_gaps, &rates, spacing, velocity, viscosity);
            let (mut pressure_sum, mut moment_sum, mut shear_sum) = (0.0, 0.0, 0.0);
            for k in 0..NODES_ALONG {
                let asperity = if raw[k] < onset { self.contact.pressure(raw[k]) } else { 0.0 };
                let pressure = weight[k] * (film[k].max(0.0) + asperity);
                pressure_sum += pressure;
                moment_sum += arm[k] * pressure;
                shear_sum += weight[k] * (shear_speed * inverse_gaps[k] + self.asperity_friction * asperity);
            }
            // Along the inward normal at psi: lateral component -p cos(psi).
            let force = -cos * area;
            loads.force += force * pressure_sum;
            loads.moment -= force * moment_sum;
            loads.friction -= sliding * area * shear_sum;
        }
        loads
    }

    /// The skirt's thinnest film at displacements `core` (m, negative where the asperities
    /// are pressed in), over the nodes the loads are computed on.
    pub fn thinnest_film(&self, core: &SVector<f64, PISTON_STATES>) -> f64 {
        let mut thinnest = f64::INFINITY;
        for &cos in &self.slice_cosines {
            for (k, gap) in self.rest_gap.iter().enumerate() {
                let share = k as f64 / (NODES_ALONG - 1) as f64;
                thinnest = thinnest.min(gap - (core[BOTTOM] + (core[TOP] - core[BOTTOM]) * share) * cos);
            }
        }
        thinnest
    }

    /// `(e_t'', e_b'')` from the lateral and moment balances with the skirt's `loads`, the
    /// gas force `gas` (N, down on the crown), the piston's acceleration `acceleration` (up
    /// positive) and the rod's lateral slope `(r sin theta - delta) / sqrt(l^2 - ...)`.
    pub fn accelerations(&self, loads: &SkirtLoads, gas: f64, acceleration: f64, rod_slope: f64) -> (f64, f64) {
        let (m, m_pin, length) = (self.piston.mass, self.piston.pin_mass, self.piston.skirt_length);
        let (y_g, y_pin) = (self.piston.gravity_height / length, self.piston.pin_height / length);
        let offset = self.crank.pin_offset;
        let axial = gas + (m + m_pin) * acceleration;
        let rod = -axial * rod_slope;
        // Lateral: m x_g'' + m_pin x_pin'' = rod + skirt, x(y)'' = e_b'' + (e_t'' - e_b'') y/L.
        let (a11, a12) = (m * y_g + m_pin * y_pin, m * (1.0 - y_g) + m_pin * (1.0 - y_pin));
        let b1 = rod + loads.force;
        // About the pin, counter-clockwise: I theta'' - (y_g - y_pin) m x_g'' + (c_g - delta)
        // m a = M_skirt + delta F_gas, theta = -(e_t - e_b)/L.
        let lever = self.piston.gravity_height - self.piston.pin_height;
        let (a21, a22) =
            (-self.piston.inertia / length - lever * m * y_g, self.piston.inertia / length - lever * m * (1.0 - y_g));
        let b2 = loads.moment + offset * gas - (self.piston.gravity_offset - offset) * m * acceleration;
        let determinant = a11 * a22 - a12 * a21;
        ((b1 * a22 - a12 * b2) / determinant, (a11 * b2 - a21 * b1) / determinant)
    }
}

/// The piston's secondary motion as an ODE over a boundary's inputs (the cylinder pressure
/// and the crank, as the ring pack sees them).
pub struct PistonSystem<'a, B: Boundary> {
    pub constants: &'a PistonConstants,
    pub boundary: &'a B,
}

impl<B: Boundary> PistonSystem<'_, B> {
    /// The skirt's loads and the piston's accelerations at `(time, core)`.
    pub fn evaluate(&self, time: f64, core: &SVector<f64, PISTON_STATES>) -> (SkirtLoads, (f64, f64), f64) {
        let constants = self.constants;
        let surroundings = self.boundary.at(time);
        let (sin, cos) = surroundings.sin_cos;
        let motion =
            constants.crank.motion_from_sin_cos(sin, cos, surroundings.omega, surroundings.kinematic_omega_rate);
        let crank = &constants.crank;
        let arm = sin * crank.crank_radius - crank.pin_offset;
        let rod_slope = arm / (crank.rod_length * crank.rod_length - arm * arm).sqrt();
        let loads = constants.skirt_loads(core, motion.velocity, surroundings.oil_viscosity);
        let gas = (surroundings.cylinder_pressure - surroundings.crankcase_pressure) * constants.piston_area;
        (loads, constants.accelerations(&loads, gas, motion.acceleration, rod_slope), motion.velocity)
    }
}

impl<B: Boundary> OdeSystem<PISTON_STATES, PISTON_QUADRATURES> for PistonSystem<'_, B> {
    fn rhs(
        &self,
        t: f64,
        core: &SVector<f64, PISTON_STATES>,
    ) -> (SVector<f64, PISTON_STATES>, SVector<f64, PISTON_QUADRATURES>) {
        let (loads, (top, bottom), velocity) = self.evaluate(t, core);
        (SVector::from([core[TOP_RATE], core[BOTTOM_RATE], top, bottom]), SVector::from([-loads.friction * velocity]))
    }

    const KINEMATIC_PAIRS: &'static [(usize, usize)] = &[(TOP, TOP_RATE), (BOTTOM, BOTTOM_RATE)];

    fn core_scale(&self) -> SVector<f64, PISTON_STATES> {
        let c = self.constants.piston.clearance;
        // A rate that moves the skirt by its clearance over a degree at 3600 rpm.
        let rate = c * 377.0 / 1f64.to_radians();
        SVector::from([c, c, rate, rate])
    }

    fn quadrature_scale(&self) -> SVector<f64, PISTON_QUADRATURES> {
        SVector::from([f64::INFINITY])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_parallel_squeeze_film_carries_its_closed_form_load() {
        // Parallel gap h closing at rate -w, no sliding: p = 6 mu w y (L - y) / h^3 and the
        // load per unit width mu w L^3 / h^3 (by hand: 0.01 Pa s, 1 mm/s, 40 mm, 10 um: 6.4e5
        // N/m).
        let (h, w, length, mu) = (10e-6, 1e-3, 0.04, 0.01);
        let spacing = length / (NODES_ALONG - 1) as f64;
        let pressure = line_pressure(&[h; NODES_ALONG], &[-w; NODES_ALONG], spacing, 0.0, mu);
        // Round-off relative to the peak, mid-skirt (the edges' exact zero is reached by
        // summing terms of the peak's size).
        let peak = 6.0 * mu * w * 0.25 * length * length / (h * h * h);
        for (k, p) in pressure.iter().enumerate() {
            let y = k as f64 * spacing;
            let exact = 6.0 * mu * w * y * (length - y) / (h * h * h);
            assert!((p - exact).abs() <= 1e-12 * peak, "node {k}: {p} against {exact}");
        }
        let load: f64 = spacing * (pressure.iter().sum::<f64>() - 0.5 * (pressure[0] + pressure[NODES_ALONG - 1]));
        // The trapezoid under the parabola is low by spacing^2 / L^2 = 1/(N-1)^2.
        let intervals = (NODES_ALONG - 1) as f64;
        assert!((load / 6.4e5 - (1.0 - 1.0 / (intervals * intervals))).abs() < 1e-9, "{load}");
    }

    #[test]
    fn a_sliding_wedge_carries_the_slider_bearings_load() {
        // Fixed-incline slider: gap from h1 = 20 um at the lower edge to h0 = 10 um at the top,
        // the piston moving down at 5 m/s: in its frame the liner drags the oil up, into the
        // converging gap, so it carries, by hand (Hamrock, Fundamentals of Fluid Film
        // Lubrication, the fixed-incline slider): W = 6 mu v L^2 / (h1 - h0)^2 (ln(h1/h0) -
        // 2 (h1 - h0) / (h1 + h0)) per unit width, with the liner's speed v.
        let (h0, h1, length, mu, v) = (10e-6f64, 20e-6f64, 0.04, 0.01, -5.0f64);
        let spacing = length / (NODES_ALONG - 1) as f64;
        let gaps: [f64; NODES_ALONG] = std::array::from_fn(|k| h1 + (h0 - h1) * k as f64 / (NODES_ALONG - 1) as f64);
        let pressure = line_pressure(&gaps, &[0.0; NODES_ALONG], spacing, v, mu);
        let load: f64 = spacing * (pressure.iter().sum::<f64>() - 0.5 * (pressure[0] + pressure[NODES_ALONG - 1]));
        let exact = 6.0 * mu * v.abs() * length * length / ((h1 - h0) * (h1 - h0))
            * (math::ln(h1 / h0) - 2.0 * (h1 - h0) / (h1 + h0));
        assert!(pressure.iter().all(|&p| p >= -1e-6 * exact), "a converging wedge has no suction");
        assert!((load / exact - 1.0).abs() < 0.01, "{load} against {exact}");
        // Sliding the other way, the same wedge diverges: the mirror image, all suction.
        let reverse = line_pressure(&gaps, &[0.0; NODES_ALONG], spacing, -v, mu);
        for k in 0..NODES_ALONG {
            assert!((reverse[k] + pressure[k]).abs() <= 1e-9 * exact);
        }
    }
}
