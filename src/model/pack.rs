//! The ring pack as one ODE system: gas network (MODEL.md 2.4) and axial ring dynamics
//! (MODEL.md 2.5), assembled from the sub-model functions.
//!
//! Control volumes, top to bottom: cylinder (input), groove 1, land 2, groove 2, land 3,
//! groove 3, crankcase (input). Ring `i` has region `U` above (cylinder, land 2, land 3),
//! its groove `G_i` behind, region `B` below (land 2, land 3, crankcase) and three flow
//! paths, positive downward: upper flank `U -> G_i`, lower flank `G_i -> B`, end gap
//! `U -> B`.
//!
//! Each ring's running-face film (MODEL.md 2.7) is a state too: its rate comes from the
//! radial balance through the face tables of [`super::film`], and its friction enters the
//! ring's axial balance. A thicker film moves the ring inward and takes gas volume from
//! its groove.
//!
//! Each ring's twist (MODEL.md 2.6) is quasi-static: Newton's method on the moment balance
//! in every right-hand side, with the Greenwood-Tripp contact integrated over the tilted
//! flanks; the flank flows use the sealing edge (the smallest gap along each flank).
//!
//! Choices where MODEL.md is silent: flank contact and squeeze use the ring/liner `E'`
//! pair of the contact parameters; the gas force keeps the flat-ring mean-pressure rule
//! and the gas moment the flat ring's linear flank pressures; the flank squeeze films are
//! taken at mid-flank (at the sealing edge they would make a tilted flank as thin as its
//! edge); the film's hydrodynamic pressure adds no twisting moment; oil viscosity for the flank squeeze films is Roelands
//! at the liner temperature and zero pressure, for the running face at the face's mean
//! pressure (the applied load over the face width), both at the liner temperature; the
//! boundary friction's direction is smoothed over [`FRICTION_SMOOTHING_SPEED`] so that it
//! does not jump at the dead centres.

use std::cell::Cell;
use std::sync::Arc;

use nalgebra::{SMatrix, SVector};

use super::contact::FlankIntegrals;
use super::contact::{equivalent_modulus, squeeze_force, squeeze_force_derivatives, AsperityContact};
use super::dual::Dual;
use super::film::{FaceInputs, FaceKey, FaceResponse, FaceTable};
use super::gas::{flank_flow, flank_flow_with_derivatives, sutherland_viscosity, OrificeLaw};
use super::kinematics::{CrankGeometry, PistonMotion};
use super::lubrication::elastic_pressure_from_free_gap;
use super::parameters::{GasParameters, ModelParameters, RING_COUNT};
use super::twist::{flat_ring_gas_moment, twist_stiffness};
use crate::math;
use crate::ode::{Linearisation, OdeSystem};

/// Core (stiff, feeding back) states.
pub const GROOVE1_MASS: usize = 0;
pub const LAND2_MASS: usize = 1;
pub const GROOVE2_MASS: usize = 2;
pub const LAND3_MASS: usize = 3;
pub const GROOVE3_MASS: usize = 4;
/// Gas-mass states in top-to-bottom order.
pub const GAS_MASSES: [usize; 5] = [GROOVE1_MASS, LAND2_MASS, GROOVE2_MASS, LAND3_MASS, GROOVE3_MASS];
const _: () =
    assert!(GROOVE1_MASS == 0 && LAND2_MASS == 1 && GROOVE2_MASS == 2 && LAND3_MASS == 3 && GROOVE3_MASS == 4);
/// Ring lift `z_i` (m), 0 = seated on the lower flank.
pub const RING_LIFT: [usize; RING_COUNT] = [5, 7, 9];
/// Ring lift rate (m/s).
pub const RING_LIFT_RATE: [usize; RING_COUNT] = [6, 8, 10];
/// Minimum running-face film thickness `h_i` (m).
pub const FILM_GAP: [usize; RING_COUNT] = [11, 12, 13];
pub const CORE_STATES: usize = 14;

/// Quadratures (running integrals, kg since the start).
pub const CYLINDER_OUTFLOW: usize = 0;
pub const BLOWBY_MASS: usize = 1;
pub const BLOWBACK_MASS: usize = 2;
pub const CREVICE_RETURN_MASS: usize = 3;
/// Work done against ring-liner friction (J since the start).
pub const FRICTION_WORK: usize = 4;
/// Signed mass through each ring's end gap, downward positive (kg since the start).
pub const RING_GAP_MASS: [usize; RING_COUNT] = [5, 6, 7];
/// Signed mass over each ring's lower flank, out of its groove downward (kg).
pub const RING_LOWER_FLANK_MASS: [usize; RING_COUNT] = [8, 9, 10];
/// Signed mass over each ring's upper flank, into its groove downward (kg).
pub const RING_UPPER_FLANK_MASS: [usize; RING_COUNT] = [11, 12, 13];
/// Enthalpy carried out of the cylinder by the net outflow, `c_p T_land` per kg (J).
pub const CYLINDER_ENTHALPY_OUTFLOW: usize = 14;
pub const QUADRATURES: usize = 15;
/// Quadratures that only report (step means, enthalpy): each is the integral of flows whose
/// masses the core states already carry, so they stay out of the error norm, and adding
/// them left the step-size control of the others exactly as it was.
pub const REPORTING_QUADRATURES: std::ops::RangeInclusive<usize> = RING_GAP_MASS[0]..=CYLINDER_ENTHALPY_OUTFLOW;
/// Land temperature (K) at which the tolerances' typical masses are taken: fixed, so that
/// the tolerances do not move with the land-temperature input and a restored run repeats
/// bit for bit whatever the temperature did before.
pub const NOMINAL_LAND_TEMPERATURE: f64 = 470.0;

/// Sliding speed (m/s) over which boundary friction turns round at a dead centre: the
/// piston takes about 10 us (0.2 deg at 3600 rpm) to cross it.
pub const FRICTION_SMOOTHING_SPEED: f64 = 0.05;
/// Ambient pressure (Pa) that the film viscosity's gauge pressure is taken from.
const AMBIENT_PRESSURE: f64 = 1.013e5;

pub type CoreState = SVector<f64, CORE_STATES>;
pub type CoreJacobian = SMatrix<f64, CORE_STATES, CORE_STATES>;
pub type QuadratureJacobian = SMatrix<f64, QUADRATURES, CORE_STATES>;

/// Gas-mass state above, behind and below each ring (`None` = a boundary input).
const REGION_ABOVE: [Option<usize>; RING_COUNT] = [None, Some(LAND2_MASS), Some(LAND3_MASS)];
const GROOVE: [usize; RING_COUNT] = [GROOVE1_MASS, GROOVE2_MASS, GROOVE3_MASS];
const REGION_BELOW: [Option<usize>; RING_COUNT] = [Some(LAND2_MASS), Some(LAND3_MASS), None];

/// Where `d rate / d state` can be non-zero (`[row][column]`): each ring's flows, axial
/// force and film depend on the pressures above, in the groove and below it, its lift and
/// its film (the groove pressure through the film's share of the groove volume as well);
/// its lift rate only on its own velocity, which enters only its own squeeze force.
/// `linearisation_stays_inside_the_declared_pattern` checks it along a run.
pub const JACOBIAN_PATTERN: [[bool; CORE_STATES]; CORE_STATES] = {
    let mut pattern = [[false; CORE_STATES]; CORE_STATES];
    let mut i = 0;
    while i < RING_COUNT {
        let none = CORE_STATES;
        const fn unwrap(region: Option<usize>) -> usize {
            match region {
                Some(state) => state,
                None => CORE_STATES,
            }
        }
        let rows = [unwrap(REGION_ABOVE[i]), GROOVE[i], unwrap(REGION_BELOW[i]), RING_LIFT_RATE[i], FILM_GAP[i]];
        let columns = [unwrap(REGION_ABOVE[i]), GROOVE[i], unwrap(REGION_BELOW[i]), RING_LIFT[i], FILM_GAP[i]];
        let mut r = 0;
        while r < rows.len() {
            let mut c = 0;
            while c < columns.len() {
                if rows[r] != none && columns[c] != none {
                    pattern[rows[r]][columns[c]] = true;
                }
                c += 1;
            }
            r += 1;
        }
        pattern[RING_LIFT[i]][RING_LIFT_RATE[i]] = true;
        pattern[RING_LIFT_RATE[i]][RING_LIFT_RATE[i]] = true;
        i += 1;
    }
    pattern
};
pub type QuadratureState = SVector<f64, QUADRATURES>;

/// Per-ring constants derived once from the parameters. Not `Copy`: it holds its face
/// table (an `Arc`), so that the table outlives its place in the process-wide cache.
#[derive(Clone, Debug, PartialEq)]
pub struct RingConstants {
    pub mass: f64,
    pub flank_area: f64,
    pub groove_clearance: f64,
    /// `pi D / (24 mu R T L_f)`: laminar flank flow per `h^3 (p1^2 - p2^2)`.
    pub laminar_coefficient: f64,
    pub end_gap_area: f64,
    /// `pi D L_f^3` of the squeeze film.
    pub squeeze_coefficient: f64,
    pub flank_oil_layer: f64,
    /// `(a/2) psi0`: inner edge sits this much above the ring's mean lift.
    pub twist_edge_offset: f64,
    /// Static twist `psi0` (rad) and radial width `a` (m).
    pub static_twist: f64,
    pub radial_width: f64,
    /// Torsional stiffness per unit circumference (N/rad, Eq. 32), and its inverse.
    pub twist_stiffness: f64,
    pub inverse_twist_stiffness: f64,
    /// Twisting moment per unit circumference of the gas pressure difference across a flat
    /// ring, `(a^2 - h^2) / 12` (m2, [`flat_ring_gas_moment`]), and of the axial friction
    /// force on its face, `a / (2 pi D)` (m per m of circumference): the right-hand side
    /// multiplies where it divided (the division's latency sat on the twist's path).
    pub gas_moment_factor: f64,
    pub friction_moment_arm: f64,
    /// Running-face tables, shared between instances ([`FaceTable::shared`]). The
    /// right-hand side borrows through the `Arc` (no reference count traffic per
    /// evaluation).
    pub face: Arc<FaceTable>,
    /// Elastic load on the liner per unit circumference (N/m), `P_k h_ax`, and the elastic
    /// pressure `P_k` (Pa).
    pub elastic_load: f64,
    pub elastic_pressure: f64,
    /// Axial height: the face width, and the back face the groove pressure acts on (m).
    pub axial_height: f64,
    /// Ring back area `pi (D - 2a) h_ax` (m2): groove volume taken per m of film.
    pub back_area: f64,
    /// `tau0 pi^2 (sigma beta xi)^2` (Pa): boundary shear per unit contact integral.
    pub boundary_shear: f64,
}

/// Quasi-static twist of a ring and the contact over its two tilted flanks.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RingTwist {
    /// Twist `psi` (rad), positive = inner diameter up.
    pub twist: f64,
    /// Greenwood-Tripp contact over the lower and upper flank (per unit circumference).
    pub lower: FlankIntegrals,
    pub upper: FlankIntegrals,
    /// `d residual / d psi` of the moment balance (N/rad per unit circumference).
    pub balance_slope: f64,
    pub iterations: u32,
}

/// Penetration of a flank, as a fraction of the groove clearance, beyond which a state is
/// not admissible (see [`PackSystem::admissible`]).
pub const MAX_FLANK_PENETRATION: f64 = 0.25;

/// Newton iterations allowed from a warm start before falling back to the static twist,
/// and from the static twist.
pub const WARM_START_ITERATIONS: u32 = 8;
pub const COLD_START_ITERATIONS: u32 = 30;

struct NewtonOutcome {
    twist: RingTwist,
    converged: bool,
}

/// Twist below which the sealing edge is taken as smoothly in the middle (rad).
pub const TWIST_SMOOTHING: f64 = 1e-5;

/// Depth into a flank's oil layer, as a fraction of the layer, at which a step that carries
/// a ring into the layer ends (1.5 nm of the default 5 um layer). The squeeze film switches
/// on there with a kink (MODEL.md 2.5, `1/h^3 - 1/h_oil^3`): a step across it saw a jump in
/// the force's slope, failed its error test and was cut, often several times over. Ending
/// the step at the kink keeps the equation as it is. Measured on the reference case
/// (`examples/benchmark.rs`): 1e-4 to 1e-3 take the fewest steps; 0.01 and 0.05 gain nothing
/// (a step that reaches 50 nm into the layer already sees the squeeze rise).
pub const OIL_LAYER_ENTRY_DEPTH: f64 = 3e-4;

/// Share of its gap a ring inside a flank's oil layer may close in one step, at its closing
/// speed. The squeeze film stiffens as `1/h^3`; the error control found the step on its own,
/// but by rejections (a ring that had just entered tried the step it came in with). 0.02 and
/// 0.03 take the fewest steps; 0.003 takes half as many again, 0.1 and 1 reject more.
pub const SQUEEZE_CLOSING_SHARE: f64 = 0.02;

/// Share of the time to its turn by which a step that ends where a ring inside a flank's
/// oil layer turns towards that flank overshoots the turn, so that the next step starts
/// with the ring approaching (and its Jacobian holding the squeeze film's damping).
///
/// Why the turn: the squeeze film damps only an approach (MODEL.md 2.5), with a coefficient
/// that makes the approach side of the velocity overdamped (1e9 1/s at a 1 um gap), and
/// nothing on the other side. A Jacobian taken while the ring separates has no damping, and
/// a step whose trial stages cross into the approach treats that damping explicitly: the
/// stages flung the ring at tens of m/s, the step was rejected, and so on, thousands of
/// times over, where a ring lifted slowly off its flank through the contact zone. Whether
/// a run met such a lift-off depended on the communication step: over 6 cycles of the
/// reference case, 750-1100 steps a cycle at most steps, but 2064-3660 at 1.5, 5, 8, 9, 10
/// and 12 degrees (and 3706 at 0.5 degree before this round). With the turn a step end,
/// 751-1100 at every step from 1.5 to 12 degrees, 1730 at 0.5. 0 to 0.1 measure the same.
pub const TURN_OVERSHOOT: f64 = 0.01;

/// Longest step (s) for a flank at `gap` (m) from its ring, closing at `closing_speed` (m/s)
/// with `closing_acceleration` (m/s2): outside the oil layer `oil_layer`, the time at which
/// the ring reaches [`OIL_LAYER_ENTRY_DEPTH`] into it at that speed and acceleration (none
/// when it does not get there); inside, while it closes, the time to close
/// [`SQUEEZE_CLOSING_SHARE`] of the gap at its speed, and while it moves away but turns
/// back, the time to the turn and [`TURN_OVERSHOOT`] of it; otherwise unlimited.
pub fn oil_layer_step_limit(gap: f64, closing_speed: f64, closing_acceleration: f64, oil_layer: f64) -> f64 {
    let distance = gap - oil_layer;
    if distance <= 0.0 {
        return if gap <= 0.0 {
            f64::INFINITY
        } else if closing_speed > 0.0 {
            SQUEEZE_CLOSING_SHARE * gap / closing_speed
        } else if closing_acceleration > 0.0 {
            (1.0 + TURN_OVERSHOOT) * (-closing_speed) / closing_acceleration
        } else {
            f64::INFINITY
        };
    }
    if closing_speed <= 0.0 && closing_acceleration <= 0.0 {
        // Moving away and not turning back (the root below would not exist).
        return f64::INFINITY;
    }
    // The first positive root of distance = s t + a t^2 / 2, in the form that has no
    // cancellation: t = 2 d / (s + sqrt(s^2 + 2 a d)).
    let distance = distance + OIL_LAYER_ENTRY_DEPTH * oil_layer;
    let discriminant = closing_speed * closing_speed + 2.0 * closing_acceleration * distance;
    if discriminant < 0.0 {
        return f64::INFINITY;
    }
    let denominator = closing_speed + discriminant.sqrt();
    if denominator <= 0.0 {
        return f64::INFINITY;
    }
    2.0 * distance / denominator
}

/// A ring's film rate (m/s) and axial friction (N) with their partial derivatives by
/// `(gap, piston velocity, p_above, p_groove, p_below)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FilmPartials {
    /// The film's response in plain numbers (as [`PackConstants::ring_film`] gives it).
    pub values: FaceResponse,
    pub rate: f64,
    pub friction: f64,
    pub rate_by: [f64; 5],
    pub friction_by: [f64; 5],
}

/// Everything the right-hand side needs that does not change during a step.
#[derive(Clone, Debug, PartialEq)]
pub struct PackConstants {
    pub crank: CrankGeometry,
    pub circumference: f64,
    pub orifice: OrificeLaw,
    /// `R T / V` of each gas-mass state (Pa/kg), grooves at zero film.
    pub pressure_per_mass: [f64; 5],
    /// The volumes `V` of the gas-mass states at zero film (m3).
    pub reference_volume: [f64; 5],
    /// `R T` of the land gas (J/kg).
    pub gas_constant_temperature: f64,
    pub rings: [RingConstants; RING_COUNT],
    pub contact: AsperityContact,
    pub flank_leak_gap: f64,
    /// Asperity friction coefficient `zeta` (Eq. 20).
    pub asperity_friction_coefficient: f64,
    /// Typical state magnitudes for tolerances.
    pub core_scale: CoreState,
    pub quadrature_scale: QuadratureState,
    /// Land and groove gas temperature (K) the gas constants above are taken at.
    pub land_temperature: f64,
    /// `c_p T_land` (J/kg): the enthalpy per kg of the gas leaving the cylinder, which the
    /// model takes at the land temperature like all leakage gas.
    pub enthalpy_per_mass: f64,
}

impl PackConstants {
    /// The constants of `parameters` with the land and groove gas at `land_temperature` (K).
    pub fn new(parameters: &ModelParameters, land_temperature: f64) -> Self {
        let engine = &parameters.engine;
        let gas = &parameters.gas;
        let contact = &parameters.contact;
        let circumference = std::f64::consts::PI * engine.bore;
        // Tolerance scales at the nominal temperature; everything else at the given one
        // (`set_land_temperature` below, which `new` ends with).
        let rt = gas.gas_constant * NOMINAL_LAND_TEMPERATURE;
        let viscosity = sutherland_viscosity(
            NOMINAL_LAND_TEMPERATURE,
            gas.sutherland_viscosity,
            gas.sutherland_temperature,
            gas.sutherland_constant,
        );
        let volumes = [
            parameters.rings[0].groove_volume,
            engine.land2_volume,
            parameters.rings[1].groove_volume,
            engine.land3_volume,
            parameters.rings[2].groove_volume,
        ];
        let modulus = equivalent_modulus(
            contact.ring_modulus,
            contact.ring_poisson,
            contact.liner_modulus,
            contact.liner_poisson,
        );
        let asperity_contact = AsperityContact::new(
            contact.roughness,
            contact.roughness_density,
            contact.asperity_slope,
            modulus,
            contact.penalty_factor,
        );
        let rings = std::array::from_fn(|i| {
            let ring = &parameters.rings[i];
            let elastic_pressure = if ring.tangential_force > 0.0 {
                2.0 * ring.tangential_force / (engine.bore * ring.axial_height)
            } else {
                elastic_pressure_from_free_gap(ring.free_gap, ring.radial_width, engine.bore, contact.ring_modulus)
            };
            let stiffness = twist_stiffness(
                ring.axial_height,
                engine.bore,
                engine.bore - 2.0 * ring.radial_width,
                contact.ring_modulus,
            );
            let geometric_mass = contact.ring_density
                * std::f64::consts::PI
                * (engine.bore - ring.radial_width)
                * ring.radial_width
                * ring.axial_height;
            RingConstants {
                mass: if ring.mass > 0.0 { ring.mass } else { geometric_mass },
                flank_area: circumference * ring.radial_width,
                groove_clearance: ring.groove_clearance,
                laminar_coefficient: circumference / (24.0 * viscosity * rt * ring.radial_width),
                end_gap_area: ring.end_gap * ring.gap_depth,
                squeeze_coefficient: circumference * ring.radial_width.powi(3),
                flank_oil_layer: ring.flank_oil_layer,
                twist_edge_offset: 0.5 * ring.radial_width * ring.static_twist,
                static_twist: ring.static_twist,
                radial_width: ring.radial_width,
                twist_stiffness: stiffness,
                inverse_twist_stiffness: 1.0 / stiffness,
                gas_moment_factor: flat_ring_gas_moment(1.0, 0.0, ring.radial_width, ring.axial_height),
                friction_moment_arm: 0.5 * ring.radial_width / circumference,
                face: FaceTable::shared(FaceKey {
                    width: ring.axial_height,
                    profile: ring.face_profile(),
                    contact: asperity_contact,
                }),
                elastic_load: elastic_pressure * ring.axial_height,
                elastic_pressure,
                axial_height: ring.axial_height,
                back_area: std::f64::consts::PI * (engine.bore - 2.0 * ring.radial_width) * ring.axial_height,
                boundary_shear: contact.limiting_shear_stress
                    * (std::f64::consts::PI * contact.roughness_density).powi(2),
            }
        });
        let reference_pressure = 1.013e5;
        let mut core_scale = CoreState::zeros();
        for (k, &state) in GAS_MASSES.iter().enumerate() {
            core_scale[state] = reference_pressure * volumes[k] / rt;
        }
        let nominal_speed = 377.0;
        for i in 0..RING_COUNT {
            core_scale[RING_LIFT[i]] = parameters.rings[i].groove_clearance;
            // Velocity error over a 0.3-degree step moves the ring by the lift tolerance:
            // c / (0.3 deg at 3600 rpm). Tighter (3 deg) triples the rejected steps and
            // changes blow-by by 0.1 %; looser (0.03 deg) lets it drift by 20 %.
            core_scale[RING_LIFT_RATE[i]] = parameters.rings[i].groove_clearance * nominal_speed / 0.3f64.to_radians();
            // Film error tolerance: the absolute tolerance factor (1e-3 by default) x 15 um,
            // 15 nm; loads and friction hardly depend on the film to that precision. With
            // ROS34PW2 at 1e-4, 0.5 um (1e-4 sigma) took 40 % more steps.
            core_scale[FILM_GAP[i]] = 30.0 * contact.roughness;
        }
        let land_mass = reference_pressure * engine.land2_volume / rt;
        let mut constants = Self {
            crank: CrankGeometry {
                crank_radius: 0.5 * engine.stroke,
                rod_length: engine.rod_length,
                pin_offset: engine.pin_offset,
            },
            circumference,
            orifice: OrificeLaw::new(gas.gas_constant, NOMINAL_LAND_TEMPERATURE, gas.heat_capacity_ratio),
            pressure_per_mass: std::array::from_fn(|k| rt / volumes[k]),
            reference_volume: volumes,
            gas_constant_temperature: rt,
            rings,
            contact: asperity_contact,
            flank_leak_gap: gas.flank_leak_gap,
            asperity_friction_coefficient: contact.asperity_friction_coefficient,
            core_scale,
            // Friction work: about 5 J a cycle at the reference point; the reporting
            // quadratures are not error-controlled (an infinite scale drops them from the norm).
            quadrature_scale: QuadratureState::from_fn(|k, _| match k {
                FRICTION_WORK => 1e-3,
                k if REPORTING_QUADRATURES.contains(&k) => f64::INFINITY,
                _ => land_mass,
            }),
            land_temperature: NOMINAL_LAND_TEMPERATURE,
            enthalpy_per_mass: 0.0,
        };
        constants.set_land_temperature(gas, land_temperature);
        constants
    }

    /// Take the land and groove gas to `temperature` (K): `R T`, the gas
    /// viscosity in the laminar flank law, the orifice law and `c_p T`. The tolerance scales
    /// stay at [`NOMINAL_LAND_TEMPERATURE`].
    pub fn set_land_temperature(&mut self, gas: &GasParameters, temperature: f64) {
        let rt = gas.gas_constant * temperature;
        let viscosity = sutherland_viscosity(
            temperature,
            gas.sutherland_viscosity,
            gas.sutherland_temperature,
            gas.sutherland_constant,
        );
        let circumference = self.circumference;
        for ring in &mut self.rings {
            ring.laminar_coefficient = circumference / (24.0 * viscosity * rt * ring.radial_width);
        }
        self.orifice.set_temperature(gas.gas_constant, temperature);
        self.pressure_per_mass = std::array::from_fn(|k| rt / self.reference_volume[k]);
        self.gas_constant_temperature = rt;
        let gamma = gas.heat_capacity_ratio;
        self.enthalpy_per_mass = gamma / (gamma - 1.0) * rt;
        self.land_temperature = temperature;
    }

    /// Gas pressure (Pa) of each gas-mass state: grooves lose `A_back h` of volume to the
    /// film, and `d p / d m`, `d p / d h` of the grooves.
    pub fn pressures(&self, core: &CoreState) -> [f64; 5] {
        std::array::from_fn(|k| core[GAS_MASSES[k]].max(0.0) * self.pressure_per_mass_now(k, core))
    }

    /// `R T / V` of gas-mass state `k` at the current film thickness (Pa/kg).
    pub fn pressure_per_mass_now(&self, k: usize, core: &CoreState) -> f64 {
        if k.is_multiple_of(2) {
            let ring = &self.rings[k / 2];
            self.gas_constant_temperature / (self.reference_volume[k] - ring.back_area * core[FILM_GAP[k / 2]])
        } else {
            self.pressure_per_mass[k]
        }
    }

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

    /// Moment-balance residual of ring `i` at twist `psi`, and the flank contact there.
    pub fn twist_residual(&self, i: usize, lift: f64, twist: f64, external: f64) -> (f64, RingTwist) {
        let ring = &self.rings[i];
        let width = ring.radial_width;
        let lower = self.contact.flank_integrals(lift, -twist, width);
        let upper = self.contact.flank_integrals(ring.groove_clearance - lift, twist, width);
        let elastic = ring.twist_stiffness * (twist - ring.static_twist);
        let residual = elastic - external - (upper.moment - lower.moment);
        let slope = ring.twist_stiffness - lower.moment_by_slope - upper.moment_by_slope;
        (residual, RingTwist { twist, lower, upper, balance_slope: slope, iterations: 0 })
    }

    /// External twisting moment on ring `i` (N m/m): gas and friction.
    pub fn twist_moment(&self, i: usize, above: f64, below: f64, friction_force: f64) -> f64 {
        let ring = &self.rings[i];
        (above - below) * ring.gas_moment_factor - ring.friction_moment_arm * friction_force
    }

    /// Quasi-static twist of ring `i` at `lift` (MODEL.md 2.6, Eqs. 31-32), by Newton from
    /// `start` (the last seated twist of this ring, or its static twist). A start that does
    /// not converge within [`WARM_START_ITERATIONS`] falls back to the static twist.
    pub fn ring_twist(
        &self,
        i: usize,
        lift: f64,
        (above, below): (f64, f64),
        friction_force: f64,
        start: f64,
    ) -> RingTwist {
        let ring = &self.rings[i];
        let external = self.twist_moment(i, above, below, friction_force);
        // A ring clear of both flanks at its free twist needs no contact at all.
        let free = ring.static_twist + external * ring.inverse_twist_stiffness;
        let free_edge = 0.5 * ring.radial_width * free.abs();
        let onset = self.contact.onset_gap();
        if lift - free_edge > onset && ring.groove_clearance - lift - free_edge > onset {
            return RingTwist { twist: free, balance_slope: ring.twist_stiffness, ..RingTwist::default() };
        }
        if start != ring.static_twist {
            let warm = self.twist_newton(i, lift, external, start, WARM_START_ITERATIONS);
            if warm.converged {
                return warm.twist;
            }
        }
        // From the static twist: a seated ring ends near it (the contact takes the moment).
        // It converges within 15 iterations wherever the ring is in its groove; the cap
        // ends the round-off walks of trial states deep in a flank.
        self.twist_newton(i, lift, external, ring.static_twist, COLD_START_ITERATIONS).twist
    }

    fn twist_newton(&self, i: usize, lift: f64, external: f64, start: f64, limit: u32) -> NewtonOutcome {
        let mut twist = start;
        let mut result = RingTwist::default();
        let mut previous_residual = f64::INFINITY;
        let mut previous_step = f64::INFINITY;
        for iteration in 0..limit {
            let (residual, evaluation) = self.twist_residual(i, lift, twist, external);
            result = RingTwist { iterations: iteration + 1, ..evaluation };
            let step = residual / evaluation.balance_slope;
            // Converge to round-off, so that the twist does not depend on where Newton
            // started (a warm start must not show in finite differences of the flows, which
            // go with the cube of the edge gap): a step of 1e-13 of the twist.
            let tolerance = 1e-13 * twist.abs() + 1e-18;
            if step.abs() <= tolerance {
                return NewtonOutcome { twist: result, converged: true };
            }
            // Newton converges quadratically, `e' = C e^2` with `C` estimated from the last
            // two steps: where the step after this one would already be within the
            // tolerance, this step is the last. Take it, and carry the flank integrals to the
            // new twist to first order (their error is of the order of that next step),
            // instead of evaluating them once more only to confirm.
            let next_step = step.abs() * (step / previous_step).powi(2);
            if previous_step.is_finite() && next_step <= tolerance {
                let (lower_slope, upper_slope) = (step, -step);
                let carry = |flank: &mut FlankIntegrals, change: f64| {
                    flank.force += flank.force_by_slope * change;
                    flank.moment += flank.moment_by_slope * change;
                };
                carry(&mut result.lower, lower_slope);
                carry(&mut result.upper, upper_slope);
                result.twist = twist - step;
                return NewtonOutcome { twist: result, converged: true };
            }
            previous_step = step;
            // A ring pressed far into a flank (a rejected step's trial state) carries
            // moments 1e6 times the gas moment, and round-off in the contact integrals stalls
            // Newton: past the first overshoots, a growing residual at a small step is that
            // round-off, and nothing better is to be had (such states are rejected anyway).
            if iteration >= 4 && residual.abs() >= previous_residual && step.abs() <= 1e-3 * twist.abs() + 1e-12 {
                return NewtonOutcome { twist: result, converged: true };
            }
            previous_residual = residual.abs();
            twist -= step;
        }
        NewtonOutcome { twist: result, converged: false }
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

    /// Initial core state: every volume at crankcase pressure, each ring at rest on its
    /// lower flank at the onset of contact (MODEL.md 2.5), each film where it carries its
    /// load without squeeze at the starting piston speed.
    pub fn initial_state(&self, crankcase_pressure: f64, piston_velocity: f64, viscosity: f64) -> CoreState {
        let mut core = CoreState::zeros();
        for i in 0..RING_COUNT {
            core[RING_LIFT[i]] = self.contact.onset_gap() - self.rings[i].twist_edge_offset.abs();
            let ring = &self.rings[i];
            core[FILM_GAP[i]] = ring.face.equilibrium_gap(&FaceInputs {
                gap: 1e-6,
                sliding_velocity: piston_velocity,
                viscosity,
                pressure_upper: crankcase_pressure,
                pressure_lower: crankcase_pressure,
                applied_load: ring.elastic_load + ring.axial_height * crankcase_pressure,
            });
        }
        for (k, &state) in GAS_MASSES.iter().enumerate() {
            core[state] = crankcase_pressure / self.pressure_per_mass_now(k, &core);
        }
        core
    }
}

/// Inputs over one communication step, linear in time from `start_time` (the master's
/// first-order input derivatives, or zero-order hold when none were given).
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

/// Flows and forces of one ring.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RingEvaluation {
    pub upper_flank_flow: f64,
    pub lower_flank_flow: f64,
    pub end_gap_flow: f64,
    pub gas_force: f64,
    pub inertia_force: f64,
    pub contact_force: f64,
    pub squeeze_force: f64,
    /// Ring-liner friction on the ring (N, up positive).
    pub friction_force: f64,
    pub film: FaceResponse,
    /// Quasi-static twist (rad) and the Newton iterations it took.
    pub twist: f64,
    pub twist_iterations: u32,
    pub acceleration: f64,
}

/// Everything the model computes at one `(t, state)`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PackEvaluation {
    pub theta: f64,
    pub piston_position: f64,
    pub piston_velocity: f64,
    pub piston_acceleration: f64,
    pub cylinder_pressure: f64,
    pub crankcase_pressure: f64,
    /// Groove 1, land 2, groove 2, land 3, groove 3 (Pa).
    pub pressures: [f64; 5],
    pub rings: [RingEvaluation; RING_COUNT],
}

impl PackEvaluation {
    pub fn groove_pressure(&self, ring: usize) -> f64 {
        self.pressures[2 * ring]
    }
    /// Pressure above ring `i`.
    pub fn pressure_above(&self, ring: usize) -> f64 {
        if ring == 0 {
            self.cylinder_pressure
        } else {
            self.pressures[2 * ring - 1]
        }
    }
    /// Pressure below ring `i`.
    pub fn pressure_below(&self, ring: usize) -> f64 {
        if ring + 1 == RING_COUNT {
            self.crankcase_pressure
        } else {
            self.pressures[2 * ring + 1]
        }
    }
    /// Mass flow into the crankcase (kg/s): ring 3's end gap and lower flank.
    pub fn blowby_flow(&self) -> f64 {
        self.rings[2].end_gap_flow + self.rings[2].lower_flank_flow
    }
    /// Reverse blow-by (kg/s): gas leaving land 2 upward through ring 1's gap and lower flank.
    pub fn blowback_flow(&self) -> f64 {
        (-self.rings[0].end_gap_flow).max(0.0) + (-self.rings[0].lower_flank_flow).max(0.0)
    }
    /// Crevice return (kg/s): groove-1 gas flowing back into the cylinder over ring 1's
    /// upper flank.
    pub fn crevice_return_flow(&self) -> f64 {
        (-self.rings[0].upper_flank_flow).max(0.0)
    }
    /// Net mass flow out of the cylinder into the pack (kg/s).
    pub fn cylinder_outflow(&self) -> f64 {
        self.rings[0].end_gap_flow + self.rings[0].upper_flank_flow
    }
    /// Ring-pack friction force on the piston's rings (N, up positive).
    pub fn friction_force(&self) -> f64 {
        self.rings.iter().map(|ring| ring.friction_force).sum()
    }
    /// Power the piston spends against ring friction (W).
    pub fn friction_power(&self) -> f64 {
        -self.friction_force() * self.piston_velocity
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

/// Axial gaps at the middle of each flank of a ring at lift `z`, whatever its twist:
/// `(z, c - z)`, unfloored (where the flank squeeze films are taken).
pub fn mid_flank_gaps(lift: f64, ring: &RingConstants) -> (f64, f64) {
    (lift, ring.groove_clearance - lift)
}

/// Axial flank gaps at the sealing edges of a ring at lift `z` and twist `psi`: the
/// smallest gap along each flank (MODEL.md 2.4), `z_bot = min(z_ID, z_OD)` and
/// `c - max(z_ID, z_OD)`, `|psi|` smoothed over [`TWIST_SMOOTHING`]. Returns
/// `(lower gap, upper gap)`, unfloored.
pub fn twisted_flank_gaps(lift: f64, twist: f64, ring: &RingConstants) -> (f64, f64) {
    let smooth = (twist * twist + TWIST_SMOOTHING * TWIST_SMOOTHING).sqrt() - TWIST_SMOOTHING;
    let edge = 0.5 * ring.radial_width * smooth;
    (lift - edge, ring.groove_clearance - (lift + edge))
}

/// A variable of the linearisation: its state column with `d variable / d state` (or
/// `None` for an input, with its rate), and which partial derivative it takes.
type ChainedVariable = (Option<(usize, f64)>, f64, usize);

/// The ODE system for one communication step.
pub struct PackSystem<'a> {
    pub constants: &'a PackConstants,
    pub inputs: InputRamp,
    /// Each ring's last twist solved in contact: the next Newton's start. It starts from
    /// the simulation state, so a restored run repeats its iterations bit for bit.
    pub twist_start: Cell<[f64; RING_COUNT]>,
    /// The crank at the last time asked for: a step's last stage and the next step's first
    /// (and its regime) fall on the same time.
    crank: Cell<Option<(f64, CrankAt, PistonMotion)>>,
}

impl<'a> PackSystem<'a> {
    pub fn new(constants: &'a PackConstants, inputs: InputRamp, twist_start: [f64; RING_COUNT]) -> Self {
        Self { constants, inputs, twist_start: Cell::new(twist_start), crank: Cell::new(None) }
    }

    /// The crank and the piston's motion at `time`.
    fn crank_at(&self, time: f64) -> (CrankAt, PistonMotion) {
        if let Some((cached, crank, motion)) = self.crank.get() {
            if cached == time {
                return (crank, motion);
            }
        }
        let inputs = &self.inputs;
        let omega = inputs.omega + inputs.omega_rate * (time - inputs.start_time);
        let (sin, cos) = inputs.sin_cos_at(time);
        let motion = self.constants.crank.motion_from_sin_cos(sin, cos, omega, inputs.kinematic_omega_rate);
        let crank = CrankAt { omega, sin, cos };
        self.crank.set(Some((time, crank, motion)));
        (crank, motion)
    }

    /// Twist of ring `i` from the last seated twist, which it then replaces.
    fn solve_twist(&self, i: usize, lift: f64, edges: (f64, f64), friction_force: f64) -> RingTwist {
        let mut starts = self.twist_start.get();
        let twist = self.constants.ring_twist(i, lift, edges, friction_force, starts[i]);
        if twist.iterations > 0 {
            starts[i] = twist.twist;
            self.twist_start.set(starts);
        }
        twist
    }
}

/// The crank at one instant: its speed (rad/s) and the sine and cosine of its angle.
#[derive(Clone, Copy)]
struct CrankAt {
    omega: f64,
    sin: f64,
    cos: f64,
}

impl PackSystem<'_> {
    /// The crank and the boundary pressures at `time`, and the evaluation they start:
    /// the gas pressures given, no ring evaluated yet.
    fn evaluation_at(&self, time: f64, pressures: [f64; 5]) -> (PackEvaluation, CrankAt) {
        let inputs = &self.inputs;
        let tau = time - inputs.start_time;
        let (crank, motion) = self.crank_at(time);
        let evaluation = PackEvaluation {
            theta: inputs.theta_at(time),
            piston_position: motion.position,
            piston_velocity: motion.velocity,
            piston_acceleration: motion.acceleration,
            cylinder_pressure: (inputs.cylinder_pressure + inputs.cylinder_pressure_rate * tau).max(0.0),
            crankcase_pressure: (inputs.crankcase_pressure + inputs.crankcase_pressure_rate * tau).max(0.0),
            pressures,
            rings: [RingEvaluation::default(); RING_COUNT],
        };
        (evaluation, crank)
    }

    /// Ring `i`'s axial balance (MODEL.md 2.4-2.5) from its flows, film, friction and twist:
    /// gas, inertia, flank contact and flank squeeze forces, and the acceleration.
    #[allow(clippy::too_many_arguments)]
    fn ring_evaluation(
        &self,
        i: usize,
        core: &CoreState,
        (above, below): (f64, f64),
        piston_acceleration: f64,
        [upper_flank_flow, lower_flank_flow, end_gap_flow]: [f64; 3],
        (film, friction_force): (FaceResponse, f64),
        twist: &RingTwist,
    ) -> RingEvaluation {
        let ring = &self.constants.rings[i];
        let (lift, lift_rate) = (core[RING_LIFT[i]], core[RING_LIFT_RATE[i]]);
        let viscosity = self.inputs.oil_viscosity;
        // Mean pressure on each flank (groove pressure at the inner edge, land pressure
        // at the outer): for a flat ring the groove pressure cancels, and is left out
        // so that round-off does not make it appear.
        let gas_force = 0.5 * ring.flank_area * (below - above);
        let inertia_force = -ring.mass * piston_acceleration;
        let contact_force = self.constants.circumference * (twist.lower.force - twist.upper.force);
        // The flank squeeze films at the middle of each (tilted) flank: taken at the
        // sealing edge they would make a twisted ring's whole flank as thin as its edge.
        let (lower_mid, upper_mid) = mid_flank_gaps(lift, ring);
        let squeeze = squeeze_force(lower_mid, lift_rate, viscosity, ring.squeeze_coefficient, ring.flank_oil_layer)
            - squeeze_force(upper_mid, -lift_rate, viscosity, ring.squeeze_coefficient, ring.flank_oil_layer);
        let total = gas_force + inertia_force + contact_force + squeeze + friction_force;
        RingEvaluation {
            upper_flank_flow,
            lower_flank_flow,
            end_gap_flow,
            gas_force,
            inertia_force,
            contact_force,
            squeeze_force: squeeze,
            friction_force,
            film,
            twist: twist.twist,
            twist_iterations: twist.iterations,
            acceleration: total / ring.mass,
        }
    }

    pub fn evaluate(&self, time: f64, core: &CoreState) -> PackEvaluation {
        let constants = self.constants;
        let inputs = &self.inputs;
        let (mut evaluation, _) = self.evaluation_at(time, constants.pressures(core));
        let ring_pressures = std::array::from_fn(|i| {
            (evaluation.pressure_above(i), evaluation.groove_pressure(i), evaluation.pressure_below(i))
        });
        let films = constants.ring_films(
            FILM_GAP.map(|state| core[state]),
            evaluation.piston_velocity,
            ring_pressures,
            (inputs.oil_viscosity, inputs.oil_pressure_coefficient),
        );
        for i in 0..RING_COUNT {
            let ring = &constants.rings[i];
            let (above, groove, below) = ring_pressures[i];
            let lift = core[RING_LIFT[i]];
            let (film, friction_force) = films[i];
            let twist = self.solve_twist(i, lift, (above, below), friction_force);
            let (lower_gap, upper_gap) = twisted_flank_gaps(lift, twist.twist, ring);
            let leak = constants.flank_leak_gap;
            let circumference = constants.circumference;
            let orifice = &constants.orifice;
            let flows = [
                flank_flow(above, groove, upper_gap.max(leak), circumference, ring.laminar_coefficient, orifice),
                flank_flow(groove, below, lower_gap.max(leak), circumference, ring.laminar_coefficient, orifice),
                orifice.mass_flow(above, below, ring.end_gap_area),
            ];
            evaluation.rings[i] = self.ring_evaluation(
                i,
                core,
                (above, below),
                evaluation.piston_acceleration,
                flows,
                (film, friction_force),
                &twist,
            );
        }
        evaluation
    }
}

impl PackSystem<'_> {
    /// Analytic linearisation: the Jacobian from the partial derivatives of each flow and
    /// force law (checked against finite differences in the tests), and the explicit time
    /// derivative from the input ramps and the piston's jerk. Each ring couples only to the
    /// volume above, its groove and the volume below.
    pub fn linearisation(&self, time: f64, core: &CoreState) -> Linearisation<CORE_STATES, QUADRATURES> {
        self.evaluate_with_linearisation(time, core).1
    }

    /// [`Self::evaluate`] and [`Self::linearisation`] in one pass: the flows, forces, film
    /// and twist the partial derivatives need are the values the evaluation is made of, so
    /// a step that takes a fresh Jacobian gets its first right-hand side for nothing.
    pub fn evaluate_with_linearisation(
        &self,
        time: f64,
        core: &CoreState,
    ) -> (PackEvaluation, Linearisation<CORE_STATES, QUADRATURES>) {
        let mut linearisation = Linearisation::zeros();
        let evaluation = self.evaluate_with_linearisation_into(time, core, &mut linearisation);
        (evaluation, linearisation)
    }

    /// [`Self::evaluate_with_linearisation`] with the linearisation written into `result`
    /// (whatever it held is replaced).
    pub fn evaluate_with_linearisation_into(
        &self,
        time: f64,
        core: &CoreState,
        result: &mut Linearisation<CORE_STATES, QUADRATURES>,
    ) -> PackEvaluation {
        let constants = self.constants;
        let inputs = &self.inputs;
        // Pressure of a gas-mass state and d p / d m (GAS_MASSES is the identity map 0..5),
        // each computed once: a land is below one ring and above the next.
        let per_mass: [f64; 5] = std::array::from_fn(|k| constants.pressure_per_mass_now(k, core));
        let pressures: [f64; 5] = std::array::from_fn(|k| core[k].max(0.0) * per_mass[k]);
        let pressure = |state: usize| (pressures[state], if core[state] > 0.0 { per_mass[state] } else { 0.0 });
        *result = Linearisation::zeros();
        let jacobian = &mut result.core_by_core;
        let quadrature = &mut result.quadrature_by_core;
        let (mut evaluation, crank) = self.evaluation_at(time, pressures);
        let (cylinder_pressure, crankcase_pressure) = (evaluation.cylinder_pressure, evaluation.crankcase_pressure);
        let jerk = constants.crank.jerk_from_sin_cos(crank.sin, crank.cos, crank.omega, inputs.omega_rate);
        let (velocity, acceleration) = (evaluation.piston_velocity, evaluation.piston_acceleration);
        let viscosity = inputs.oil_viscosity;
        let enthalpy_per_mass = constants.enthalpy_per_mass;
        let mut total_friction = 0.0;
        for i in 0..RING_COUNT {
            let ring = &constants.rings[i];
            // Each of (p_above, p_groove, p_below): value, and its state column with
            // d p / d m, or for a boundary its input rate d p / dt.
            let (above, above_column, above_rate) = match REGION_ABOVE[i] {
                Some(state) => {
                    let (p, slope) = pressure(state);
                    (p, Some((state, slope)), 0.0)
                }
                None => (cylinder_pressure, None, inputs.cylinder_pressure_rate),
            };
            let (groove, groove_slope) = pressure(GROOVE[i]);
            // The film takes groove volume: d p_g / d h = p_g A_back / V.
            let groove_by_film = groove * ring.back_area * per_mass[GROOVE[i]] / constants.gas_constant_temperature;
            let (below, below_column, below_rate) = match REGION_BELOW[i] {
                Some(state) => {
                    let (p, slope) = pressure(state);
                    (p, Some((state, slope)), 0.0)
                }
                None => (crankcase_pressure, None, inputs.crankcase_pressure_rate),
            };
            let lift = core[RING_LIFT[i]];
            let lift_rate = core[RING_LIFT_RATE[i]];
            // Film and friction: dual numbers through the tabulated film, by the gap, the
            // sliding speed and the groove pressure (which sets the applied load); the edge
            // pressures enter the balance through the gas load's weights.
            let film = constants.ring_film_partials(
                i,
                core[FILM_GAP[i]],
                velocity,
                (above, groove, below),
                (viscosity, inputs.oil_pressure_coefficient),
            );
            total_friction += film.friction;
            let [rate_by_gap, rate_by_speed, rate_by_above, rate_by_groove, rate_by_below] = film.rate_by;
            let [friction_by_gap, friction_by_speed, friction_by_above, friction_by_groove, friction_by_below] =
                film.friction_by;
            // Partials by (p_above, p_groove, p_below, lift, film, piston velocity).
            let film_partials = [rate_by_above, rate_by_groove, rate_by_below, 0.0, rate_by_gap, rate_by_speed];
            let friction_partials =
                [friction_by_above, friction_by_groove, friction_by_below, 0.0, friction_by_gap, friction_by_speed];
            // Twist: the moment balance's implicit derivative by the lift,
            // d psi / d z = -(d R / d z) / R'.
            let twist = self.solve_twist(i, lift, (above, below), film.friction);
            let balance = twist.balance_slope;
            let section = ring.gas_moment_factor;
            let twist_by_friction = -ring.friction_moment_arm / balance;
            let twist_by_lift = -(twist.upper.moment_by_gap + twist.lower.moment_by_gap) / balance;
            let twist_partials = [
                section / balance + twist_by_friction * friction_partials[0],
                twist_by_friction * friction_partials[1],
                -section / balance + twist_by_friction * friction_partials[2],
                twist_by_lift,
                twist_by_friction * friction_partials[4],
                twist_by_friction * friction_partials[5],
            ];
            let (lower_gap, upper_gap) = twisted_flank_gaps(lift, twist.twist, ring);
            let leak = constants.flank_leak_gap;
            let circumference = constants.circumference;
            let orifice = &constants.orifice;
            let upper = flank_flow_with_derivatives(
                above,
                groove,
                upper_gap,
                leak,
                circumference,
                ring.laminar_coefficient,
                orifice,
            );
            let lower = flank_flow_with_derivatives(
                groove,
                below,
                lower_gap,
                leak,
                circumference,
                ring.laminar_coefficient,
                orifice,
            );
            let gap = orifice.mass_flow_with_derivatives(above, below, ring.end_gap_area);
            // Partials with respect to (p_above, p_groove, p_below, lift, film); the upper
            // gap closes as the lift grows.
            // The sealing-edge gaps move with the lift directly and through the twist:
            // d gap_lower / dz = 1 - e' dpsi/dz, d gap_upper / dz = -1 - e' dpsi/dz.
            let smooth = (twist.twist * twist.twist + TWIST_SMOOTHING * TWIST_SMOOTHING).sqrt();
            let edge_by_twist = 0.5 * ring.radial_width * twist.twist / smooth;
            // d gap / d variable of the lower and upper sealing edges.
            let lower_gap_by: [f64; 6] =
                std::array::from_fn(|v| f64::from(u8::from(v == 3)) - edge_by_twist * twist_partials[v]);
            let upper_gap_by: [f64; 6] =
                std::array::from_fn(|v| -f64::from(u8::from(v == 3)) - edge_by_twist * twist_partials[v]);
            let upper_partials: [f64; 6] =
                std::array::from_fn(|v| [upper[1], upper[2], 0.0, 0.0, 0.0, 0.0][v] + upper[3] * upper_gap_by[v]);
            let lower_partials: [f64; 6] =
                std::array::from_fn(|v| [0.0, lower[1], lower[2], 0.0, 0.0, 0.0][v] + lower[3] * lower_gap_by[v]);
            let gap_partials = [gap[1], 0.0, gap[2], 0.0, 0.0, 0.0];
            let area = ring.flank_area;
            // Contact over the tilted flanks (lower gap z - psi r, upper c - z + psi r), the
            // twist following the lift.
            let contact_by_twist = circumference * (-twist.lower.force_by_slope - twist.upper.force_by_slope);
            let contact_by_lift = circumference * (twist.lower.force_by_gap + twist.upper.force_by_gap);
            let (lower_mid, upper_mid) = mid_flank_gaps(lift, ring);
            let (lower_by_gap, lower_by_rate) = squeeze_force_derivatives(
                lower_mid,
                lift_rate,
                viscosity,
                ring.squeeze_coefficient,
                ring.flank_oil_layer,
            );
            let (upper_by_gap, upper_by_rate) = squeeze_force_derivatives(
                upper_mid,
                -lift_rate,
                viscosity,
                ring.squeeze_coefficient,
                ring.flank_oil_layer,
            );
            // Gas, contact (directly by the lift, and through the twist) and flank squeeze
            // (through both sealing-edge gaps).
            let mechanical_partials: [f64; 6] = std::array::from_fn(|v| {
                [-0.5 * area, 0.0, 0.5 * area, contact_by_lift, 0.0, 0.0][v]
                    + contact_by_twist * twist_partials[v]
                    + if v == 3 { lower_by_gap + upper_by_gap } else { 0.0 }
            });
            evaluation.rings[i] = self.ring_evaluation(
                i,
                core,
                (above, below),
                acceleration,
                [upper[0], lower[0], gap[0]],
                (film.values, film.friction),
                &twist,
            );
            let rate_row = RING_LIFT_RATE[i];
            let film_row = FILM_GAP[i];
            jacobian[(RING_LIFT[i], rate_row)] = 1.0;
            jacobian[(rate_row, rate_row)] = (lower_by_rate + upper_by_rate) / ring.mass;
            result.core_by_time[rate_row] -= jerk;
            // Each variable: its column with its chain factor (or the time derivative with
            // the input's rate), and which partial it takes. The groove pressure enters twice:
            // through the groove's mass and through the film's share of its volume.
            let variables: [ChainedVariable; 7] = [
                (above_column, above_rate, 0),
                (Some((GROOVE[i], groove_slope)), 0.0, 1),
                (Some((film_row, groove_by_film)), 0.0, 1),
                (below_column, below_rate, 2),
                (Some((RING_LIFT[i], 1.0)), 0.0, 3),
                (Some((film_row, 1.0)), 0.0, 4),
                (None, acceleration, 5),
            ];
            for &(column, time_rate, v) in variables.iter() {
                let factor = column.map_or(time_rate, |(_, slope)| slope);
                if factor == 0.0 {
                    continue;
                }
                let d_upper = upper_partials[v] * factor;
                let d_lower = lower_partials[v] * factor;
                let d_gap = gap_partials[v] * factor;
                let d_friction = friction_partials[v] * factor;
                // Write straight into the column (or the time derivative): at most five
                // core rows and four quadrature rows are touched.
                let (core_target, quadrature_target): (&mut [f64], &mut [f64]) = match column {
                    Some((column, _)) => (
                        &mut jacobian.as_mut_slice()[column * CORE_STATES..(column + 1) * CORE_STATES],
                        &mut quadrature.as_mut_slice()[column * QUADRATURES..(column + 1) * QUADRATURES],
                    ),
                    None => (result.core_by_time.as_mut_slice(), result.quadrature_by_time.as_mut_slice()),
                };
                if let Some(row) = REGION_ABOVE[i] {
                    core_target[row] -= d_upper + d_gap;
                }
                core_target[GROOVE[i]] += d_upper - d_lower;
                if let Some(row) = REGION_BELOW[i] {
                    core_target[row] += d_lower + d_gap;
                }
                core_target[rate_row] += (mechanical_partials[v] * factor + d_friction) / ring.mass;
                core_target[film_row] += film_partials[v] * factor;
                quadrature_target[FRICTION_WORK] -= velocity * d_friction;
                if i == 0 {
                    quadrature_target[CYLINDER_OUTFLOW] += d_upper + d_gap;
                    if gap[0] < 0.0 {
                        quadrature_target[BLOWBACK_MASS] -= d_gap;
                    }
                    if lower[0] < 0.0 {
                        quadrature_target[BLOWBACK_MASS] -= d_lower;
                    }
                    if upper[0] < 0.0 {
                        quadrature_target[CREVICE_RETURN_MASS] -= d_upper;
                    }
                }
                if i + 1 == RING_COUNT {
                    quadrature_target[BLOWBY_MASS] += d_lower + d_gap;
                }
                quadrature_target[RING_GAP_MASS[i]] += d_gap;
                quadrature_target[RING_LOWER_FLANK_MASS[i]] += d_lower;
                quadrature_target[RING_UPPER_FLANK_MASS[i]] += d_upper;
                if i == 0 {
                    quadrature_target[CYLINDER_ENTHALPY_OUTFLOW] += enthalpy_per_mass * (d_upper + d_gap);
                }
            }
        }
        // Friction power -F v: the velocity's own rate.
        result.quadrature_by_time[FRICTION_WORK] -= total_friction * acceleration;
        evaluation
    }

    /// The rates of the core and the quadratures from an evaluation at `core`.
    fn rates(&self, evaluation: &PackEvaluation, core: &CoreState) -> (CoreState, QuadratureState) {
        let [ring1, ring2, ring3] = evaluation.rings;
        let mut rate = CoreState::zeros();
        rate[GROOVE1_MASS] = ring1.upper_flank_flow - ring1.lower_flank_flow;
        rate[LAND2_MASS] = ring1.lower_flank_flow + ring1.end_gap_flow - ring2.upper_flank_flow - ring2.end_gap_flow;
        rate[GROOVE2_MASS] = ring2.upper_flank_flow - ring2.lower_flank_flow;
        rate[LAND3_MASS] = ring2.lower_flank_flow + ring2.end_gap_flow - ring3.upper_flank_flow - ring3.end_gap_flow;
        rate[GROOVE3_MASS] = ring3.upper_flank_flow - ring3.lower_flank_flow;
        for i in 0..RING_COUNT {
            rate[RING_LIFT[i]] = core[RING_LIFT_RATE[i]];
            rate[RING_LIFT_RATE[i]] = evaluation.rings[i].acceleration;
            rate[FILM_GAP[i]] = evaluation.rings[i].film.gap_rate;
        }
        let mut quadrature = QuadratureState::zeros();
        quadrature[CYLINDER_OUTFLOW] = evaluation.cylinder_outflow();
        quadrature[BLOWBY_MASS] = evaluation.blowby_flow();
        quadrature[BLOWBACK_MASS] = evaluation.blowback_flow();
        quadrature[CREVICE_RETURN_MASS] = evaluation.crevice_return_flow();
        quadrature[FRICTION_WORK] = evaluation.friction_power();
        for (i, ring) in evaluation.rings.iter().enumerate() {
            quadrature[RING_GAP_MASS[i]] = ring.end_gap_flow;
            quadrature[RING_LOWER_FLANK_MASS[i]] = ring.lower_flank_flow;
            quadrature[RING_UPPER_FLANK_MASS[i]] = ring.upper_flank_flow;
        }
        quadrature[CYLINDER_ENTHALPY_OUTFLOW] = self.constants.enthalpy_per_mass * evaluation.cylinder_outflow();
        (rate, quadrature)
    }
}

impl OdeSystem<CORE_STATES, QUADRATURES> for PackSystem<'_> {
    const KINEMATIC_PAIRS: &'static [(usize, usize)] =
        &[(RING_LIFT[0], RING_LIFT_RATE[0]), (RING_LIFT[1], RING_LIFT_RATE[1]), (RING_LIFT[2], RING_LIFT_RATE[2])];
    const JACOBIAN_PATTERN: [[bool; CORE_STATES]; CORE_STATES] = JACOBIAN_PATTERN;

    fn linearise(&self, time: f64, core: &CoreState) -> Option<Linearisation<CORE_STATES, QUADRATURES>> {
        Some(self.linearisation(time, core))
    }

    fn rhs_and_linearisation(
        &self,
        time: f64,
        core: &CoreState,
        out: &mut Linearisation<CORE_STATES, QUADRATURES>,
    ) -> Option<(CoreState, QuadratureState)> {
        let evaluation = self.evaluate_with_linearisation_into(time, core, out);
        Some(self.rates(&evaluation, core))
    }

    fn rhs(&self, time: f64, core: &CoreState) -> (CoreState, QuadratureState) {
        self.rates(&self.evaluate(time, core), core)
    }

    fn core_scale(&self) -> CoreState {
        self.constants.core_scale
    }

    fn quadrature_scale(&self) -> QuadratureState {
        self.constants.quadrature_scale
    }

    /// Bits of the pack's discrete regime, where the Jacobian changes faster than the
    /// error estimate of a step that reuses it can see: per ring, which flanks' oil layers
    /// and contact zones it is in and which way it moves; per film, whether it is in
    /// asperity contact and below the tabulated gaps; and which way the piston moves (the
    /// friction's direction and the film table's side).
    fn regime(&self, time: f64, core: &CoreState) -> u64 {
        let constants = self.constants;
        let onset = constants.contact.onset_gap();
        let mut bits = 0u64;
        let mut flag = |condition: bool| bits = (bits << 1) | u64::from(condition);
        for i in 0..RING_COUNT {
            let ring = &constants.rings[i];
            let (lower, upper) = mid_flank_gaps(core[RING_LIFT[i]], ring);
            let contact_zone = onset + ring.twist_edge_offset.abs();
            flag(lower < ring.flank_oil_layer);
            flag(upper < ring.flank_oil_layer);
            flag(lower < contact_zone);
            flag(upper < contact_zone);
            flag(core[RING_LIFT_RATE[i]] >= 0.0);
            let film = core[FILM_GAP[i]];
            flag(film < onset);
            flag(film < ring.face.smallest_gap());
        }
        let (_, motion) = self.crank_at(time);
        flag(motion.velocity >= 0.0);
        bits
    }

    /// Steps that end where a ring enters a flank's oil layer or turns back towards the
    /// flank inside it, and that let a ring inside it close only a share of its gap: see
    /// [`oil_layer_step_limit`].
    fn step_limit(&self, _time: f64, core: &CoreState, rates: &CoreState) -> f64 {
        (0..RING_COUNT)
            .map(|i| {
                let ring = &self.constants.rings[i];
                let (lower, upper) = mid_flank_gaps(core[RING_LIFT[i]], ring);
                let (velocity, acceleration) = (rates[RING_LIFT[i]], rates[RING_LIFT_RATE[i]]);
                oil_layer_step_limit(lower, -velocity, -acceleration, ring.flank_oil_layer).min(oil_layer_step_limit(
                    upper,
                    velocity,
                    acceleration,
                    ring.flank_oil_layer,
                ))
            })
            .fold(f64::INFINITY, f64::min)
    }

    /// Positive gas masses and films, and each ring within a quarter of its clearance of
    /// its groove: a trial state further into a flank is far beyond the hard stop, where
    /// the contact moments are round-off and the step is rejected anyway.
    fn admissible(&self, core: &CoreState) -> bool {
        let in_groove = |i: usize| {
            let clearance = self.constants.rings[i].groove_clearance;
            let lift = core[RING_LIFT[i]];
            lift > -MAX_FLANK_PENETRATION * clearance && lift < (1.0 + MAX_FLANK_PENETRATION) * clearance
        };
        GAS_MASSES.iter().all(|&state| core[state] > 0.0)
            && FILM_GAP.iter().all(|&state| core[state] > 0.0)
            && (0..RING_COUNT).all(in_groove)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn oil_layer_step_limit_by_hand() {
        let layer = 5e-6;
        let entry = 5e-6 + OIL_LAYER_ENTRY_DEPTH * layer;
        // 10 um from the flank at 0.5 m/s: the 5 um (and the entry depth) to the layer.
        let steady = oil_layer_step_limit(10e-6, 0.5, 0.0, layer);
        assert!((steady - entry / 0.5).abs() <= 1e-15 * steady, "{steady:e}");
        // Accelerating at 1e4 m/s2: the root of d = s t + a t^2 / 2.
        let (s, a) = (0.5, 1e4);
        let t = oil_layer_step_limit(10e-6, s, a, layer);
        let by_formula = (-s + (s * s + 2.0 * a * entry).sqrt()) / a;
        assert!((t - by_formula).abs() <= 1e-9 * t && t < steady, "{t:e} against {by_formula:e}");
        assert!((s * t + 0.5 * a * t * t - entry).abs() <= 1e-12 * entry);
        // Decelerating to a stop short of the layer (s^2 / 2|a| = 2.5 um < 5 um), or moving away.
        assert_eq!(oil_layer_step_limit(10e-6, 0.1, -2000.0, layer), f64::INFINITY);
        assert_eq!(oil_layer_step_limit(10e-6, -0.5, 0.0, layer), f64::INFINITY);
        // Inside the layer: a fiftieth of the 2 um gap at 0.5 m/s; while separating, the
        // turn back towards the flank (0.5 m/s against 1e4 m/s2: 50 us) and 1 % more, and
        // nothing while the ring moves away for good.
        let inside = oil_layer_step_limit(2e-6, 0.5, 0.0, layer);
        assert!((inside - SQUEEZE_CLOSING_SHARE * 2e-6 / 0.5).abs() <= 1e-15 * inside, "{inside:e}");
        let turn = oil_layer_step_limit(2e-6, -0.5, 1e4, layer);
        assert!((turn - (1.0 + TURN_OVERSHOOT) * 50e-6).abs() <= 1e-15 * turn, "{turn:e}");
        assert_eq!(oil_layer_step_limit(2e-6, -0.5, -1e4, layer), f64::INFINITY);
    }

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
