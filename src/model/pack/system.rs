//! The pack as the `OdeSystem` the solver integrates: rates, linearisation, tolerance
//! scales, the discrete regime, the admissible states and the steps that end at the flank
//! squeeze films' kinks.

use super::evaluate::{mid_flank_gaps, Rates};
use super::state::*;
use super::{Boundary, PackSystem};
use crate::model::parameters::RING_COUNT;
use crate::ode::{Linearisation, OdeSystem};

/// Penetration of a flank, as a fraction of the groove clearance, beyond which a state is
/// not admissible (see [`PackSystem::admissible`]).
pub const MAX_FLANK_PENETRATION: f64 = 0.25;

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

/// Share of the narrowest land the piston may travel in one step with starved inlets.
const LINER_STEP_TRAVEL: f64 = 0.5;

/// The longest step (s) in which the piston, at `velocity` (m/s), travels
/// [`LINER_STEP_TRAVEL`] of the narrowest land `land` (m). A ring's inlet reads the film the
/// ring ahead of it laid one land's travel earlier, and the film is laid at the end of each
/// accepted step: a step that travelled further would read the film of the pass before,
/// an error the solver's error estimate cannot see (over 30 cycles at a held 20 bar the
/// blow-by of 3-cycle communication steps was 1e-3 off that of 1-degree steps).
pub fn liner_step_limit(land: f64, velocity: f64) -> f64 {
    let speed = velocity.abs();
    if speed > 0.0 {
        LINER_STEP_TRAVEL * land / speed
    } else {
        f64::INFINITY
    }
}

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

impl<B: Boundary> OdeSystem<CORE_STATES, QUADRATURES> for PackSystem<'_, B> {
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
        let (_, rates) = self.evaluate_with_linearisation_into(time, core, out);
        Some((rates.core, rates.quadrature))
    }

    fn rhs(&self, time: f64, core: &CoreState) -> (CoreState, QuadratureState) {
        let mut rates = Rates::zeros();
        self.evaluate_into::<f64>(time, core, &mut rates);
        (rates.core, rates.quadrature)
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
        let (_, motion) = self.surroundings_at(time);
        flag(motion.velocity >= 0.0);
        bits
    }

    /// Steps that end where a ring enters a flank's oil layer or turns back towards the
    /// flank inside it, and that let a ring inside it close only a share of its gap: see
    /// [`oil_layer_step_limit`]. With the liner's film feeding the inlets, steps in which
    /// the piston travels at most half the narrowest land between two rings
    /// ([`liner_step_limit`]).
    fn step_limit(&self, time: f64, core: &CoreState, rates: &CoreState) -> f64 {
        let liner = if self.liner.is_some() {
            let (_, motion) = self.surroundings_at(time);
            liner_step_limit(self.constants.liner.narrowest_land(), motion.velocity)
        } else {
            f64::INFINITY
        };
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
            .fold(liner, f64::min)
    }

    /// Positive gas masses, films above the asperity barrier's bound (`lambda_bound sigma`,
    /// which no finite load reaches: `crate::model::film`), and each ring within a quarter
    /// of its clearance of its groove: a trial state further into a flank is far beyond the
    /// hard stop, where the contact moments are round-off and the step is rejected anyway.
    fn admissible(&self, core: &CoreState) -> bool {
        let in_groove = |i: usize| {
            let clearance = self.constants.rings[i].groove_clearance;
            let lift = core[RING_LIFT[i]];
            lift > -MAX_FLANK_PENETRATION * clearance && lift < (1.0 + MAX_FLANK_PENETRATION) * clearance
        };
        let film_bound = self.constants.film_bound;
        GAS_MASSES.iter().all(|&state| core[state] > 0.0)
            && FILM_GAP.iter().all(|&state| core[state] > film_bound)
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
}
