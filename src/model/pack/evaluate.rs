//! The flows and forces of the pack at one `(t, state)`: the pressures, each ring's film,
//! twist, flank flows and axial balance, and the rates of the core states and quadratures
//! they give.

use super::constants::RingConstants;
use super::ramp::CrankAt;
use super::state::*;
use super::PackSystem;
use crate::model::contact::squeeze_force;
use crate::model::film::FaceResponse;
use crate::model::gas::flank_flow;
use crate::model::parameters::RING_COUNT;
use crate::model::twist::RingTwist;

/// Twist below which the sealing edge is taken as smoothly in the middle (rad).
pub const TWIST_SMOOTHING: f64 = 1e-5;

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

impl PackSystem<'_> {
    /// The crank and the boundary pressures at `time`, and the evaluation they start:
    /// the gas pressures given, no ring evaluated yet.
    pub(super) fn evaluation_at(&self, time: f64, pressures: [f64; 5]) -> (PackEvaluation, CrankAt) {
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
    pub(super) fn ring_evaluation(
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

    /// The rates of the core and the quadratures from an evaluation at `core`.
    pub(super) fn rates(&self, evaluation: &PackEvaluation, core: &CoreState) -> (CoreState, QuadratureState) {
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
