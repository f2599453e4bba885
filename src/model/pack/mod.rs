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

//!
//! The files, one seam each: [`state`] the layout of the state vector (named indices, the
//! Jacobian's pattern); [`constants`] what is derived once from the parameters; [`face`] the
//! running-face film and its friction as the ring's balance sees them; [`boundary`] the
//! surroundings at one instant, which the co-simulation driver gives; [`evaluate`] the flows and forces at one state and
//! the rates they give, written once over [`Scalar`](super::dual::Scalar); [`linearise`]
//! the same evaluation in dual numbers, whose derivatives are the Jacobian; [`system`] the
//! `OdeSystem` the solver integrates, with the step limits at the squeeze films' kinks. The
//! twist's Newton is in [`super::twist`].

use std::cell::Cell;

use super::dual::Scalar;
use super::kinematics::PistonMotion;
use super::parameters::RING_COUNT;

mod boundary;
mod constants;
mod evaluate;
mod face;
mod linearise;
mod state;
mod system;

pub use self::boundary::*;
pub use self::constants::*;
pub use self::evaluate::*;
pub use self::face::*;
pub use self::state::*;
pub use self::system::*;
// The twist's balance was solved here before it had its file; its types keep this path.
pub use super::twist::{RingTwist, COLD_START_ITERATIONS, WARM_START_ITERATIONS};

/// The ODE system for one communication step, in the surroundings `boundary` gives.
pub struct PackSystem<'a, B> {
    pub constants: &'a PackConstants,
    pub boundary: B,
    /// Each ring's last twist solved in contact: the next Newton's start. It starts from
    /// the simulation state, so a restored run repeats its iterations bit for bit.
    pub twist_start: Cell<[f64; RING_COUNT]>,
    /// The surroundings and the piston's motion at the last time asked for.
    instant: Cell<Option<(f64, Surroundings, PistonMotion)>>,
    /// The liner's oil film cells (`crate::model::liner`), which the driver rewrites
    /// between steps; `None`: every inlet flooded. Attached only where the parameters
    /// starve the inlets ([`Self::with_liner`]), so this is the one test of it.
    pub liner: Option<&'a [Cell<f64>]>,
}

impl<'a, B: Boundary> PackSystem<'a, B> {
    pub fn new(constants: &'a PackConstants, boundary: B, twist_start: [f64; RING_COUNT]) -> Self {
        Self { constants, boundary, twist_start: Cell::new(twist_start), instant: Cell::new(None), liner: None }
    }

    /// The system with the liner's oil film `cells` feeding the rings' inlets, if the
    /// parameters starve them (flooded, the cells are not attached).
    pub fn with_liner(self, cells: &'a [Cell<f64>]) -> Self {
        Self { liner: self.constants.starved_inlet.then_some(cells), ..self }
    }

    /// Each ring's inlet film (m) at `motion`, with its rate in time (the pin's motion over
    /// the liner's film): the liner's film at the ring's leading edge, the supply below the
    /// pack for the oil ring on its down-stroke. `None` while the inlets are flooded.
    fn inlet_films<S: Scalar>(&self, motion: &PistonMotion) -> Option<[S; RING_COUNT]> {
        let constants = self.constants;
        let cells = self.liner?;
        let velocity = motion.velocity;
        Some(std::array::from_fn(|i| {
            if i + 1 == RING_COUNT && velocity < 0.0 {
                return S::constant(constants.supply_film);
            }
            let edge = constants.liner.leading_edge(i, motion.position, velocity);
            let (film, slope) = constants.liner.film_at(cells, edge);
            S::seeded(film, lane::TIME, slope * velocity)
        }))
    }

    /// Lay each ring's film on the liner after an accepted step from `(time, core)` at its
    /// start to its end (`crate::model::liner`): the cells its trailing edge crossed take
    /// the oil it passed, `min(h_L, phi_f h)`, linear in the edge's height between what it
    /// passed at the step's start and at its end, so that where the steps fall (the
    /// communication step, the tolerance) changes the laid film only to second order. A
    /// step across a dead centre lays the end's film on every cell between the edges.
    /// Nothing while the inlets are flooded.
    pub fn lay_liner_film(&self, (from, start): (f64, &CoreState), (to, end): (f64, &CoreState)) {
        let constants = self.constants;
        let Some(cells) = self.liner else { return };
        let (_, before) = self.surroundings_at(from);
        let (_, after) = self.surroundings_at(to);
        let falling = after.velocity < 0.0;
        let reversed = (before.velocity < 0.0) != falling;
        let (Some(inlets_after), inlets_before) =
            (self.inlet_films::<f64>(&after), if reversed { None } else { self.inlet_films::<f64>(&before) })
        else {
            return;
        };
        let passed = |core: &CoreState, inlets: &[f64; RING_COUNT], i: usize| {
            let gap = core[FILM_GAP[i]];
            inlets[i].min(constants.rings[i].face.flooded_fill(gap, falling) * gap).max(0.0)
        };
        for i in 0..RING_COUNT {
            let from_edge = constants.liner.trailing_edge(i, before.position, before.velocity);
            let to_edge = constants.liner.trailing_edge(i, after.position, after.velocity);
            let laid = passed(end, &inlets_after, i);
            let first = inlets_before.map_or(laid, |inlets| passed(start, &inlets, i));
            constants.liner.sweep(cells, (from_edge, first), (to_edge, laid));
        }
    }

    /// Twist of ring `i` from the last seated twist, which it then replaces.
    fn solve_twist(&self, i: usize, lift: f64, pressures: (f64, f64, f64), friction_force: f64) -> RingTwist {
        let mut starts = self.twist_start.get();
        let twist = self.constants.ring_twist(i, lift, pressures, friction_force, starts[i]);
        if twist.iterations > 0 {
            // A start beyond what the flanks allow is no start: a trial stage deep in the
            // face's asperity barrier (a huge boundary friction and its moment) can drive
            // the Newton far off, and the next one must not begin there. Kept to edges
            // within one and a half clearances of the static twist.
            let ring = &self.constants.rings[i];
            let reach = 3.0 * ring.groove_clearance / ring.radial_width;
            starts[i] = twist.twist.clamp(ring.static_twist - reach, ring.static_twist + reach);
            self.twist_start.set(starts);
        }
        twist
    }
}
