//! The `ring{i}.flutter` outputs: how many times each ring traversed its groove in the last
//! completed engine cycle, so that a ring that flutters (crosses its groove back and forth
//! many times a cycle) shows apart from one that sits on a flank.
//!
//! **A traverse** is counted with hysteresis (a Schmitt trigger) on the ring's lift `z` over
//! its groove clearance `c`: the ring is *down* once `z < c/4` and *up* once `z > 3c/4`, and
//! every change between down and up counts as one traverse. Inside the band
//! `c/4 <= z <= 3c/4` the ring keeps the side it had, so noise or a hesitation there counts
//! nothing, while a ring must cross at least half its clearance to count. A ring that lifts
//! once and comes back (the normal pattern around gas-exchange TDC) counts 2 a cycle, a
//! sealed ring 0, a fluttering ring many. A ring first seen inside the band has no side
//! until it leaves it, and that first exit is not a traverse (it crossed no groove).
//!
//! **Where the lift is watched**: at the end of every accepted solver step
//! ([`Rosenbrock::advance_to_observing`](crate::solver::Rosenbrock::advance_to_observing),
//! called by the driver in `simulation.rs`, which reads the lift states out of the
//! solution), not only at communication points, so the count does not depend on the
//! communication step: a step of 5 degrees samples a flutter whose half-period is a few
//! degrees too seldom to see it. The solver lands on every communication point and every
//! cycle boundary, so those are step ends too. The physics (`crate::model`) knows nothing of
//! it, and the observer cannot change the solution: the states are bit for bit those of a
//! run without it. What remains unseen is an excursion across the band and back inside one
//! accepted step; the step limits at the flank squeeze films (`OdeSystem::step_limit`) keep
//! the steps short where a ring moves: on the paper study's reference no accepted step moved
//! ring 2 by more than 0.16 of its clearance, and its traverses were at least 15 accepted
//! steps apart (median 37; cycles 1-6 at 1-degree steps).
//!
//! **Cycles** are those of the other per-cycle outputs ([`CycleTotals`]): from one firing TDC
//! (`theta = 0 mod 4 pi`) to the next. A traverse belongs to the cycle of the step at whose
//! end the lift is first past its threshold. Before the first completed cycle the outputs
//! are 0. The trigger's side and the count in progress are part of the simulation state,
//! and so of an FMU state: a restored run counts on from where it was, and a failed step
//! that rolls the state back rolls them back with it.
//!
//! Measured (`tests/flutter.rs`; cold start, the reference pressure trace with its slopes):
//! on the paper study's reference (`examples/paper/calibrated.json`) 2, 12 and 5 traverses
//! in cycle 1 and 2, 12 and 4 in every cycle after, at 1- and 5-degree communication steps
//! alike; the top ring lifts once around gas-exchange TDC and comes back, the second ring
//! flutters after firing TDC, the oil ring lifts twice. A counter fed the 5-degree points
//! only sees ring 2 traverse 6 or 7 times. On the README's reference run (the default ring
//! data) 4, 9 and 5, then 2, 8 and 4, at both steps.
//!
//! [`CycleTotals`]: super::simulation::CycleTotals

use crate::model::pack::{CoreState, RING_LIFT};
use crate::model::parameters::RING_COUNT;

/// Share of the clearance below which a ring is down (on or near its lower flank).
pub const DOWN_BELOW: f64 = 0.25;
/// Share of the clearance above which a ring is up (on or near its upper flank).
pub const UP_ABOVE: f64 = 0.75;

/// Which side of its groove a ring was last seen on, outside the hysteresis band.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum GrooveSide {
    /// Last seen below a quarter of the clearance.
    Down,
    /// Last seen above three quarters of the clearance.
    Up,
}

impl GrooveSide {
    /// The side a lift `z` (m) in a groove of clearance `clearance` (m) puts a ring on;
    /// `None` inside the band, where it keeps the side it had.
    pub fn of(lift: f64, clearance: f64) -> Option<Self> {
        if lift < DOWN_BELOW * clearance {
            Some(GrooveSide::Down)
        } else if lift > UP_ABOVE * clearance {
            Some(GrooveSide::Up)
        } else {
            None
        }
    }

    /// Where `side` puts a ring, in words (for messages).
    pub fn describe(side: Option<Self>) -> &'static str {
        match side {
            Some(GrooveSide::Down) => "down (below a quarter of its clearance)",
            Some(GrooveSide::Up) => "up (above three quarters of its clearance)",
            None => "in the band between, and never outside it",
        }
    }
}

/// One ring's Schmitt trigger and its traverses in the cycle in progress.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct TraverseCounter {
    /// The side the ring was last seen on; `None` until it is first seen outside the band.
    pub side: Option<GrooveSide>,
    /// Traverses since the last cycle boundary (or since the start).
    pub count: u32,
}

impl TraverseCounter {
    /// A counter that has seen the ring at lift `z` (m) and counted nothing.
    pub fn starting_at(lift: f64, clearance: f64) -> Self {
        Self { side: GrooveSide::of(lift, clearance), count: 0 }
    }

    /// Shows the counter the ring at lift `z` (m); a change of side counts one traverse.
    pub fn observe(&mut self, lift: f64, clearance: f64) {
        if let Some(side) = GrooveSide::of(lift, clearance) {
            if self.side.is_some_and(|last| last != side) {
                self.count = self.count.saturating_add(1);
            }
            self.side = Some(side);
        }
    }

    /// The traverses of the cycle that ends here; the next cycle starts from 0 with the side
    /// the ring is on.
    pub fn end_cycle(&mut self) -> u32 {
        std::mem::take(&mut self.count)
    }
}

/// Each ring's counter at the pack's state `core`: where a simulation starts.
pub fn counters_at(core: &CoreState, clearances: &[f64; RING_COUNT]) -> [TraverseCounter; RING_COUNT] {
    std::array::from_fn(|ring| TraverseCounter::starting_at(core[RING_LIFT[ring]], clearances[ring]))
}

/// Shows each ring's counter its lift in the pack's state `core` (an accepted step's end).
pub fn observe_rings(counters: &mut [TraverseCounter; RING_COUNT], core: &CoreState, clearances: &[f64; RING_COUNT]) {
    for ring in 0..RING_COUNT {
        counters[ring].observe(core[RING_LIFT[ring]], clearances[ring]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// 50 um of clearance: down below 12.5 um, up above 37.5 um.
    const CLEARANCE: f64 = 50e-6;

    /// The traverses a counter that starts at the first lift (in shares of the clearance)
    /// counts over the rest.
    fn traverses(lifts: &[f64]) -> u32 {
        let mut counter = TraverseCounter::starting_at(lifts[0] * CLEARANCE, CLEARANCE);
        for &lift in &lifts[1..] {
            counter.observe(lift * CLEARANCE, CLEARANCE);
        }
        counter.count
    }

    #[test]
    fn down_up_down_is_two_traverses() {
        assert_eq!(traverses(&[0.0, 0.5, 1.0, 0.5, 0.0]), 2);
        // Straight from flank to flank between two samples counts as well.
        assert_eq!(traverses(&[0.0, 1.0, 0.0]), 2);
        assert_eq!(traverses(&[0.0, 1.0]), 1);
        assert_eq!(traverses(&[1.0, 1.0, 0.9, 0.0]), 1);
    }

    #[test]
    fn a_sealed_ring_and_noise_inside_the_band_count_nothing() {
        assert_eq!(traverses(&[0.0; 10]), 0);
        // Noise about a flank, and inside the band, up to its edges.
        assert_eq!(traverses(&[0.01, 0.2, 0.0, 0.24, 0.1, 0.25, 0.7, 0.3, 0.75, 0.26]), 0);
        // Past mid-groove and back, but never past three quarters: no traverse.
        assert_eq!(traverses(&[0.0, 0.6, 0.74, 0.4, 0.1, 0.74, 0.0]), 0);
        // Near the upper flank with dips into the band.
        assert_eq!(traverses(&[1.0, 0.3, 0.99, 0.26, 1.0]), 0);
    }

    #[test]
    fn the_thresholds_are_strict() {
        // Exactly a quarter is not down, exactly three quarters not up.
        assert_eq!(GrooveSide::of(0.25 * CLEARANCE, CLEARANCE), None);
        assert_eq!(GrooveSide::of(0.75 * CLEARANCE, CLEARANCE), None);
        assert_eq!(GrooveSide::of(0.2499 * CLEARANCE, CLEARANCE), Some(GrooveSide::Down));
        assert_eq!(GrooveSide::of(0.7501 * CLEARANCE, CLEARANCE), Some(GrooveSide::Up));
        // The hard stop lets a lift go a little past either flank.
        assert_eq!(GrooveSide::of(-0.005 * CLEARANCE, CLEARANCE), Some(GrooveSide::Down));
        assert_eq!(GrooveSide::of(1.005 * CLEARANCE, CLEARANCE), Some(GrooveSide::Up));
    }

    #[test]
    fn a_ring_starting_mid_groove_counts_from_its_first_side() {
        // Its way out of the band to the first flank is no traverse.
        assert_eq!(traverses(&[0.5, 0.0]), 0);
        assert_eq!(traverses(&[0.5, 1.0]), 0);
        assert_eq!(traverses(&[0.5, 0.6, 0.4, 0.5]), 0);
        let mut counter = TraverseCounter::starting_at(0.5 * CLEARANCE, CLEARANCE);
        assert_eq!(counter.side, None);
        counter.observe(0.9 * CLEARANCE, CLEARANCE);
        assert_eq!((counter.side, counter.count), (Some(GrooveSide::Up), 0));
        // From there on, each change of side counts.
        assert_eq!(traverses(&[0.5, 1.0, 0.0, 1.0]), 2);
        assert_eq!(traverses(&[0.5, 0.1, 0.5, 0.9]), 1);
    }

    #[test]
    fn flutter_counts_every_crossing() {
        // Six round trips between the flanks and back to rest: 12, however the samples fall
        // inside the band.
        let mut lifts = vec![0.0];
        for k in 0..6 {
            lifts.extend([0.3, 0.5 + 0.01 * k as f64, 0.8, 1.0, 0.7, 0.4, 0.2, 0.0]);
        }
        assert_eq!(traverses(&lifts), 12);
    }

    #[test]
    fn a_cycle_boundary_hands_over_the_count_and_keeps_the_side() {
        let mut counter = TraverseCounter::starting_at(0.0, CLEARANCE);
        counter.observe(CLEARANCE, CLEARANCE);
        counter.observe(0.0, CLEARANCE);
        counter.observe(CLEARANCE, CLEARANCE);
        assert_eq!(counter.end_cycle(), 3);
        assert_eq!((counter.side, counter.count), (Some(GrooveSide::Up), 0));
        // Coming down in the next cycle is that cycle's traverse.
        counter.observe(0.0, CLEARANCE);
        assert_eq!(counter.end_cycle(), 1);
        assert_eq!(counter.end_cycle(), 0);
    }

    #[test]
    fn each_ring_reads_its_own_lift_against_its_own_clearance() {
        let clearances = [70e-6, 50e-6, 40e-6];
        let mut core = CoreState::zeros();
        // Ring 1 at 30 um is in its band (17.5-52.5 um), ring 2 at 40 um up (above 37.5),
        // ring 3 at 5 um down (below 10).
        for (ring, lift) in [30e-6, 40e-6, 5e-6].into_iter().enumerate() {
            core[RING_LIFT[ring]] = lift;
        }
        let mut counters = counters_at(&core, &clearances);
        let sides: Vec<_> = counters.iter().map(|c| c.side).collect();
        assert_eq!(sides, [None, Some(GrooveSide::Up), Some(GrooveSide::Down)]);
        // All three to 10 um: ring 1 down without a traverse, ring 2 traverses, ring 3
        // stays (10 um is its quarter, inside the band).
        for ring in 0..RING_COUNT {
            core[RING_LIFT[ring]] = 10e-6;
        }
        observe_rings(&mut counters, &core, &clearances);
        let counts: Vec<_> = counters.iter().map(|c| (c.side, c.count)).collect();
        assert_eq!(counts, [(Some(GrooveSide::Down), 0), (Some(GrooveSide::Down), 1), (Some(GrooveSide::Down), 0)]);
    }
}
