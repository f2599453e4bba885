//! The ring-face film as the ODE sees it (MODEL.md 2.7): per ring, the minimum film
//! thickness `h` is a state, and its rate follows from the radial balance
//!
//! `W_applied = W_gas(h) + W_hydro(h, U, dh/dt) + W_asperity(h)`,
//!
//! `W_applied` = elastic load plus groove-back gas pressure on the ring's back (N/m of
//! circumference). A Reynolds solve costs about 3 us a ring, thirty times the whole
//! right-hand side, so the ODE does not solve it: it reads tables built once per face from
//! [`solve_film`] (on [`TABLE_NODES`] nodes), and inverts them for `dh/dt`.
//!
//! The tables rest on two exact properties of the averaged Reynolds equation at a fixed
//! gap `h`: it is linear in its forcing, and its cavitation (an obstacle problem) is
//! positively homogeneous. So the pressure is split into
//! - the gas-driven part `p_gas(x)`: edge pressures `p_U`, `p_B`, no sliding or squeeze. It
//!   needs no cavitation (it lies between the two edge pressures) and is linear in them:
//!   `W_gas = b (w(h) p_U + (1 - w(h)) p_B)`, one table `w(h)`, and its shear likewise.
//! - the hydrodynamic part from sliding `U` and squeeze `dh/dt`, zero at both edges,
//!   cavitating where it would fall below zero, i.e. where the full pressure would fall
//!   below the gas-driven field. The ruptured film is vented by the gas around the ring
//!   (the rupture condition taken relative to the gas pressure, as Jeng 1992 and Tian 2002
//!   take the downstream gas pressure as cavitation pressure), a modelling choice: a
//!   cavitation pressure near zero absolute would let a film under 70 bar gas hold 70 bar
//!   of suction. With it, the load is `eta rho (b/h)^2 G(h, vartheta)` with
//!   `rho = sqrt(U^2 + (b/h dh/dt)^2)` and `vartheta = atan2((b/h) dh/dt, |U|)`: a 2-D table
//!   per sliding direction, and the friction likewise.
//! - the asperity load and contact area of Greenwood-Tripp across the face profile (Eqs.
//!   22-27), 1-D tables in `h`.
//!
//! A separating film (`dh/dt > 0`) would cavitate entirely under that rule and offer no
//! resistance at all, so a ring whose gas load pulls it off the liner (radial collapse of
//! the second ring in expansion) would leave at once. A film pulled apart holds suction
//! down to zero absolute pressure, though, and that margin is the gas load on the face,
//! which bounds any collapsing load (`W_applied >= 0`): so separation keeps the full-film
//! squeeze resistance, [`SEPARATION_SUCTION`] times it, linear in `dh/dt > 0` (homogeneity
//! holds). A film thicker than [`FILM_STOP`] meets a stiff stop standing in for the groove
//! back. On the approach side,
//! `oil.approach_squeeze_share` of the full-film squeeze is blended in, so that the load
//! rises strictly with the approach rate (a vented diverging wedge alone has a plateau).
//!
//! **Radial collapse and the face leak** (Tian 2002, Part 1: a ring whose gas load on the
//! face exceeds its tension and back pressure moves off the liner, and gas crosses its
//! face). The ring's collapse margin is the applied load less the gas load on the face,
//! `W_applied - W_gas(h)` (what the film and the asperities carry); below zero the film is
//! in tension, pulled apart by the gas, and taken as ruptured and vented: its gap is open
//! to the gas, which crosses the face from the volume above to the one below as isothermal
//! laminar channel flow `pi D (p_U^2 - p_B^2) / (24 mu R T integral dx/h(x)^3)` over the
//! face profile ([`FaceTable::channel_gap`]; `crate::model::pack::evaluate`), capped by the
//! orifice of the same area as a flank's. The share of the gap open rises from 0 at a
//! margin of 0 to 1 at `-COLLAPSE_BAND` (10 N/m), so that the right-hand side has no jump.
//! Choices: the whole gap passes gas while the ring collapses (the oil in it is not taken
//! from the channel); the margin's
//! derivative leaves out the gas weight's slope in `h`.
//!
//! **The asperity barrier** (issue 13): below Greenwood-Tripp's validity, `lambda = h /
//! sigma < 0.5` ([`GREENWOOD_TRIPP_VALIDITY`], `contact.lambda_bound`, 0.5 by default; 0
//! continues Greenwood-Tripp to zero gap), the model is not extrapolated. From an onset 10 %
//! above the bound `h_v` (`lambda` = 0.553) the gap at which Greenwood-Tripp is read is
//! held (it follows `h` down to the onset and stays 2.5 % below it), and the asperity load
//! rises on top of it as `(h_onset / h)^60`; within 5 % of the bound a load of the bound's
//! own adds to it, 100 N/m times `0.039 / ln(h / h_v) - 1`, which diverges at the bound.
//! All blend in with two continuous derivatives. The film comes within 1 % of the bound
//! only where the barrier carries about 50 times the held load and 290 N/m more, and no
//! finite load takes it there: the solver accepts no state below the bound. So a
//! ring whose face cannot carry its load by Greenwood-Tripp alone (a taper's sharp edge)
//! sits on the bound with its asperities carrying the load, instead of scraping at
//! nanometres with a contact area that grows without limit. The barrier is a bound, not a
//! contact law: what the asperities do below `lambda = 0.5` is outside the model, and its
//! shape is chosen for the solver ([`BARRIER_EXPONENT`]).
//!
//! **The starved inlet** (`crate::model::liner`, `oil.starved_inlet`, on by default; 0
//! floods every inlet): a ring sliding over a liner oil film `h_L` thinner than what its
//! flooded face passes builds its pressure only behind the inlet meniscus, where the oil
//! meets the face. Per sliding direction and
//! gap the tables hold the fill ratio `h_L / h` of the flooded face (its flow over `|U| h`)
//! and the ratio of the starved to the flooded pure-sliding load as the fill ratio falls,
//! from Reynolds solves on the wetted part `[x_in, outlet]` with the meniscus `x_in`
//! stepped from the inlet edge to the minimum gap, where the load vanishes at the fill
//! ratio of Couette flow through the minimum gap (about 1/2). The starved face is taken
//! as the flooded face sliding at the speed times that ratio ([`FaceTable::starvation`]):
//! exact at pure sliding, flooded at pure squeeze (the gap under the minimum is full), and
//! continuous at the dead centres, where the speed vanishes. Tested against the inclined
//! slider in closed form. A face whose inlet edge is its minimum gap (a taper sliding
//! towards its narrow edge, a flat rail) has no converging inlet and is not starved.
//!
//! Gaps are tabulated on a logarithmic grid, [`GAP_KNOTS`] knots from
//! `0.02 sigma` to 100 um; below it the hydrodynamic terms are held at the
//! smallest knot and the asperity load continues as a power law (a barrier at zero gap).

use std::sync::Arc;

use super::contact::{f_two, AsperityContact};
use super::dual::{Dual, Scalar};
use super::lubrication::{
    asperity_load, shear_flow_factor, solve_cells, solve_film, solve_wetted_film, FaceProfile, FilmCells,
    FilmConditions, FilmSolution,
};
use crate::math;

pub use crate::cache::SharedCache;

/// Nodes of the Reynolds solves the tables are built from. 81 rather than the 41 a solve
/// in the hot path would afford: the tables are built once, and a cavitating barrel needs
/// 81 for 1 % of its load (`examples/film_check.rs`).
pub const TABLE_NODES: usize = 81;
/// Knots of the gap axis (logarithmic).
pub const GAP_KNOTS: usize = 96;
/// Knots of the squeeze-to-sliding angle over `[-pi/2, pi/2]`.
pub const ANGLE_KNOTS: usize = 49;
/// Smallest and largest tabulated gap, as multiples of the roughness and in m.
const SMALLEST_GAP_RATIO: f64 = 0.02;
const LARGEST_GAP: f64 = 100e-6;
/// Knots of the starved inlet's fill-ratio axis ([`FaceTable::starvation`]).
pub const FILL_KNOTS: usize = 17;
/// Meniscus positions the starvation tables are solved at, from the inlet edge to the
/// minimum gap (and the minimum gap itself, in closed form).
const MENISCUS_POSITIONS: usize = 16;
/// Suction of a separating film as a fraction of the full-film squeeze load.
pub const SEPARATION_SUCTION: f64 = 1.0;
/// Film thickness (m) beyond which a stiff stop holds a collapsing ring.
pub const FILM_STOP: f64 = 50e-6;
/// Stop stiffness (N/m per m^2 of excess film): 10 um beyond the stop carries 1e5 N/m,
/// 500 bar over a 2 mm face.
const STOP_STIFFNESS: f64 = 1e15;
/// Smallest film over the composite roughness, `lambda = h / sigma`, for which
/// Greenwood-Tripp's asperity model holds (its asperities deform independently; below it
/// the surfaces' bulk meets and the model would extrapolate): 0.5, the bound of issue 13
/// and of Greenwood & Tripp's own range (`lambda` from about 0.5 to 4, where `F_5/2` is
/// fitted).
pub const GREENWOOD_TRIPP_VALIDITY: f64 = 0.5;
/// Exponent of the asperity barrier: below its onset the asperity load is Greenwood-Tripp's
/// at a held gap times `(h_onset / h)^n`, so a load `e^k` times the held one costs `k / n`
/// in `ln h`. 60: steep enough that the second ring's taper edge, the ring that meets the
/// barrier on the reference, sits 4 % above the bound; gentle enough for the solver (1 117
/// accepted steps a cycle on the benchmark; 1 339 at 200, the first barrier's exponent).
/// The load it carries is `n` times as sensitive to the film as the film itself: the
/// default tolerance keeps that film within 0.7 % on the barrier (it chatters across the
/// diverging wedge's knee, `oil.approach_squeeze_share`), which moves the ring's boundary
/// friction by tens of per cent step to step and puts the benchmark's first-cycle land-2
/// error at 1.6e-2 of the peak (a gentler 20 with the onset at 0.64 gave 1.1e-2, but lifted
/// the top ring's peak friction at firing from 49 to 119 N: the top ring runs at 0.55-0.6
/// there, and an onset above it changes Greenwood-Tripp where it holds).
pub const BARRIER_EXPONENT: f64 = 60.0;
/// How far above the bound (in `ln h`) the barrier begins: 0.1, so its onset is at
/// `lambda = 1.105 lambda_bound` (0.553), just below where the starved top ring runs at
/// firing.
const BARRIER_ONSET: f64 = 0.1;
/// Width (in `ln h`) over which the barrier's slope rises from 0 to [`BARRIER_EXPONENT`]: a
/// smoothstep, so the load and its first two derivatives are continuous (a kink in the
/// film's rate costs the solver rejected steps each time a ring crosses it).
const BARRIER_WIDTH: f64 = 0.05;
/// Distance above the bound (in `ln h`) within which the bound's own load, [`BOUND_LOAD`]
/// times `e^R - 1`, diverges as `R` rises like `ln(BOUND_REACH / x)`, `x = ln(h / h_v)`:
/// 0.05, so it carries 290 N/m within 1 % of the bound, 3 800 N/m within 0.1 %, and no
/// finite load reaches the bound (the solver refuses states below it).
const BOUND_REACH: f64 = 0.05;
/// Load scale of the bound's own divergence (N/m): a tenth of a 1 N/mm ring load. Where
/// Greenwood-Tripp carries next to nothing at the held gap (a bound far above the
/// roughness, `contact.lambda_bound = 4`), this alone holds the film off the bound: 1e5
/// N/m within 0.004 % of it.
const BOUND_LOAD: f64 = 100.0;
/// Width (in `ln x`) over which the divergence blends in.
const BOUND_WIDTH: f64 = 0.5;
/// Smallest `x` the divergence is evaluated at (below: held), for states below the bound
/// that are only ever evaluated, never accepted.
const BOUND_FLOOR: f64 = 1e-6;
/// Floor added before taking logarithms of loads that vanish out of contact (N/m, m).
const LOG_FLOOR: f64 = 1e-9;

/// What a face table depends on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FaceKey {
    pub width: f64,
    pub profile: FaceProfile,
    pub contact: AsperityContact,
    /// `lambda` below which the asperity barrier bounds the film ([`GREENWOOD_TRIPP_VALIDITY`]
    /// by default; 0: none, Greenwood-Tripp continued to zero gap).
    pub lambda_bound: f64,
    /// Share of full-film squeeze resistance blended into an approaching film
    /// (`oil.approach_squeeze_share`, `crate::model::parameters::OilParameters`).
    pub approach_squeeze_share: f64,
}

/// Tables of one ring face; see the module documentation.
#[derive(Debug, PartialEq)]
pub struct FaceTable {
    pub key: FaceKey,
    log_smallest: f64,
    log_spacing: f64,
    /// `1 / width` (1/m).
    inverse_width: f64,
    gaps: Vec<f64>,
    /// `w(h)`: share of the upper edge pressure in the gas-driven load.
    gas_weight: Vec<f64>,
    /// Gas-driven shear on the face along `+x` per Pa of `p_U - p_B` (N/m/Pa).
    gas_shear: Vec<f64>,
    /// `ln(W_a + floor)` and `ln(int F_2 dx + floor)`.
    log_asperity: Vec<f64>,
    log_contact: Vec<f64>,
    /// `ln h` of the asperity barrier's onset (`-inf` without a bound).
    log_barrier_onset: f64,
    /// `ln` of the face gap's channel height `(b / integral dx/h^3)^(1/3)` (m): the gap of a
    /// parallel channel of the face's width that passes the same laminar flow.
    log_channel_gap: Vec<f64>,
    /// `[side][gap][angle]` flattened: `G` and the friction `G_f` (friction =
    /// `eta rho (b/h) G_f`, along `+x`), side 0 for `U >= 0`.
    load: Vec<f64>,
    friction: Vec<f64>,
    angle_cos: [f64; ANGLE_KNOTS],
    angle_sin: [f64; ANGLE_KNOTS],
    /// `[side][gap]`: the fill ratio `h_L / h` (liner oil over minimum gap) at and above
    /// which the inlet is flooded, and the one at which a starved face's pressure vanishes
    /// (its meniscus reached the minimum gap): [`Self::starvation`].
    flooded_fill: Vec<f64>,
    starved_fill: Vec<f64>,
    /// `[side][gap][FILL_KNOTS]`: the starved face's pure-sliding load over the flooded
    /// one, on fill ratios evenly spaced from `starved_fill` (0) to `flooded_fill` (1).
    starvation: Vec<f64>,
}

/// The film's state and surroundings at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FaceInputs {
    /// Minimum film thickness (m).
    pub gap: f64,
    /// Liner velocity relative to the ring along `+x` (downward), m/s: the piston's velocity.
    pub sliding_velocity: f64,
    pub viscosity: f64,
    pub pressure_upper: f64,
    pub pressure_lower: f64,
    /// Elastic plus back-pressure load pressing the ring on the liner (N/m).
    pub applied_load: f64,
}

/// The film's response: its rate and what it carries (per unit circumference), with
/// values of type `S` where derivatives may be wanted (`f64` or [`Dual`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FilmValues<S> {
    /// `dh/dt` (m/s).
    pub gap_rate: S,
    pub gas_load: f64,
    pub hydrodynamic_load: f64,
    pub asperity_load: S,
    /// Viscous friction on the face along `+x` (N/m): shear of the sliding and squeeze
    /// flows and of the gas-driven flow.
    pub viscous_friction: S,
    /// `int F_2(h(x)/sigma) dx` (m): the contact area of Eq. 26 per unit circumference
    /// without its factor `pi^2 (sigma beta xi)^2`.
    pub contact_area: S,
    /// `d gas_load / d p_U / b` (the lower edge's share is one minus it).
    pub gas_weight: f64,
    /// `d viscous_friction / d (p_U - p_B)` (m).
    pub gas_shear_coefficient: f64,
}

/// The film's response in plain numbers.
pub type FaceResponse = FilmValues<f64>;

impl<S: Scalar> FilmValues<S> {
    /// The plain values, without their derivatives.
    pub fn values(&self) -> FaceResponse {
        FilmValues {
            gap_rate: self.gap_rate.value(),
            gas_load: self.gas_load,
            hydrodynamic_load: self.hydrodynamic_load,
            asperity_load: self.asperity_load.value(),
            viscous_friction: self.viscous_friction.value(),
            contact_area: self.contact_area.value(),
            gas_weight: self.gas_weight,
            gas_shear_coefficient: self.gas_shear_coefficient,
        }
    }
}

impl FaceResponse {
    /// The values as constants of type `S` (no derivatives).
    pub fn constants<S: Scalar>(&self) -> FilmValues<S> {
        FilmValues {
            gap_rate: S::constant(self.gap_rate),
            gas_load: self.gas_load,
            hydrodynamic_load: self.hydrodynamic_load,
            asperity_load: S::constant(self.asperity_load),
            viscous_friction: S::constant(self.viscous_friction),
            contact_area: S::constant(self.contact_area),
            gas_weight: self.gas_weight,
            gas_shear_coefficient: self.gas_shear_coefficient,
        }
    }
}

/// Distinct ring faces whose tables the process keeps. A table is about 150 kB
/// (`2 x 96 x 49` load and friction knots, five 96-knot columns) and costs about 25 ms to
/// build (release, `examples/face_cache_memory.rs`); 64 faces keep at most 10 MB, and a
/// sweep that comes back to a face it evicted pays one rebuild. An instance holds its
/// tables itself (an [`Arc`]), so eviction never touches a running simulation: the cache
/// only decides what a *new* instance finds ready.
pub const FACE_CACHE_CAPACITY: usize = 64;

/// The process-wide face-table cache behind [`FaceTable::shared`].
pub static FACE_CACHE: SharedCache<FaceKey, FaceTable> = SharedCache::new(FACE_CACHE_CAPACITY);

/// `t^3 - t^4/2` scaled to `width`, continued by its tangent, slope 1, beyond `width`:
/// zero with its first two derivatives at 0, so a smooth onset of a linear rise (the value
/// and the slope).
fn smooth_ramp(depth: f64, width: f64) -> (f64, f64) {
    let t = depth / width;
    if t <= 0.0 {
        (0.0, 0.0)
    } else if t >= 1.0 {
        (depth - 0.5 * width, 1.0)
    } else {
        (width * t * t * t * (1.0 - 0.5 * t), t * t * (3.0 - 2.0 * t))
    }
}

/// The asperity barrier at `depth` = `ln(h_onset / h)` > 0: how far `ln h` is raised to the
/// held gap at which Greenwood-Tripp is read (the gap follows `h` to the onset and is held
/// `BARRIER_WIDTH / 2` below it), the rise of `ln W_a` on top of it (slope
/// [`BARRIER_EXPONENT`] in `ln(1/h)`), and the bound's own load over [`BOUND_LOAD`], which
/// diverges at the bound (`x = ln(h / h_v)` to 0): `e^R - 1` with `R` rising as
/// `ln(BOUND_REACH / x)` within [`BOUND_REACH`] of it, so that every finite load has its
/// film above the bound, however little Greenwood-Tripp carries there. All continuous with
/// two derivatives; at `x` below [`BOUND_FLOOR`] (a state the solver does not accept,
/// `PackSystem::admissible`) the bound's load is held at its value there.
fn barrier_rise<S: Scalar>(depth: S) -> (S, S, S) {
    let u = depth.value();
    let (held, held_slope) = smooth_ramp(u, BARRIER_WIDTH);
    let rise = BARRIER_EXPONENT * held;
    let rise_slope = BARRIER_EXPONENT * held_slope;
    let above_bound = BARRIER_ONSET - u;
    if above_bound >= BOUND_REACH {
        // Beyond the bound's reach its load is zero (the ramp of a non-positive `R`): no
        // logarithm and exponential for it.
        return (S::chain(held, [depth], [held_slope]), S::chain(rise, [depth], [rise_slope]), S::constant(0.0));
    }
    let (x, x_slope) = if above_bound > BOUND_FLOOR { (above_bound, -1.0) } else { (BOUND_FLOOR, 0.0) };
    let (diverging, diverging_slope) = smooth_ramp(math::ln(BOUND_REACH / x), BOUND_WIDTH);
    let factor = math::exp(diverging);
    // d/d depth of ln(reach / x) is -x_slope / x.
    let bound_slope = -factor * diverging_slope * x_slope / x;
    (
        S::chain(held, [depth], [held_slope]),
        S::chain(rise, [depth], [rise_slope]),
        S::chain(factor - 1.0, [depth], [bound_slope]),
    )
}

impl FaceTable {
    /// The table for `key`, shared by every instance in the process that uses the same
    /// face ([`FACE_CACHE`]): built on first use, kept while it is among the
    /// [`FACE_CACHE_CAPACITY`] most recently asked for, and alive as long as any instance
    /// holds it.
    pub fn shared(key: FaceKey) -> Arc<FaceTable> {
        FACE_CACHE.get_or_build(key, FaceTable::build)
    }

    pub fn build(key: FaceKey) -> FaceTable {
        Self::build_started(key, true)
    }

    /// [`FaceTable::build`], each motion's active set started from the previous angle's
    /// (`warm`) or from no cavitation: the same table either way, which the tests check.
    fn build_started(key: FaceKey, warm: bool) -> FaceTable {
        let sigma = key.contact.roughness;
        let width = key.width;
        let log_smallest = math::ln(SMALLEST_GAP_RATIO * sigma);
        let log_spacing = (math::ln(LARGEST_GAP) - log_smallest) / (GAP_KNOTS - 1) as f64;
        let gaps: Vec<f64> = (0..GAP_KNOTS).map(|i| math::exp(log_smallest + i as f64 * log_spacing)).collect();
        let base = |gap: f64| unit_conditions(&key, gap);
        let angles: [f64; ANGLE_KNOTS] = std::array::from_fn(|j| {
            -std::f64::consts::FRAC_PI_2 + j as f64 * std::f64::consts::PI / (ANGLE_KNOTS - 1) as f64
        });
        let angle_cos = angles.map(|a| if j_is_end(a) { 0.0 } else { math::cos(a) });
        let angle_sin = angles.map(math::sin);
        let mut gas_weight = Vec::with_capacity(GAP_KNOTS);
        let mut gas_shear = Vec::with_capacity(GAP_KNOTS);
        let mut log_asperity = Vec::with_capacity(GAP_KNOTS);
        let mut log_contact = Vec::with_capacity(GAP_KNOTS);
        let log_channel_gap =
            gaps.iter().map(|&gap| math::ln(width / key.profile.inverse_cube_integral(gap, width)) / 3.0).collect();
        let mut load = vec![0.0; 2 * GAP_KNOTS * ANGLE_KNOTS];
        let mut friction = vec![0.0; 2 * GAP_KNOTS * ANGLE_KNOTS];
        for (i, &gap) in gaps.iter().enumerate() {
            // The cells depend on the gap alone: made once for its 99 solves.
            let cells = FilmCells::<TABLE_NODES>::of_face(&base(gap));
            // Unit pressure difference, no cavitation: the gas-driven field.
            let gas = solve_cells(
                &FilmConditions { pressure_upper: 1.0, cavitation_pressure: f64::NEG_INFINITY, ..base(gap) },
                &cells,
                &[false; TABLE_NODES],
            );
            gas_weight.push(gas.load / width);
            gas_shear.push(gas.viscous_friction);
            // Greenwood-Tripp at every gap; the barrier is applied where the table is read.
            let asperity = math::ln(asperity_load::<TABLE_NODES>(&base(gap), &key.contact) + LOG_FLOOR);
            let contact_area = math::ln(contact_integral(&base(gap), &key.contact) + LOG_FLOOR);
            log_asperity.push(asperity);
            log_contact.push(contact_area);
            let scale = width / gap;
            for side in 0..2 {
                let direction = if side == 0 { 1.0 } else { -1.0 };
                let mut full_film_squeeze = 0.0;
                // Each angle's active set starts from the one before it (it moves a few
                // nodes from angle to angle): 10.9 iterations a solve became 2.1, and a
                // face's build 4.4 times faster.
                let mut cavitated = [false; TABLE_NODES];
                for j in 0..ANGLE_KNOTS {
                    let motion = FilmConditions {
                        sliding_velocity: direction * angle_cos[j],
                        squeeze_rate: angle_sin[j] / scale,
                        ..base(gap)
                    };
                    // Pure sliding starts cold: a flat part of a face (a rail) generates no
                    // pressure there, so its nodes sit at exactly the cavitation pressure
                    // (the edges' here), where both states of a node solve the problem; the
                    // cold start leaves them in the film (and their shear in the friction),
                    // a warm one would not.
                    if angle_sin[j] == 0.0 {
                        cavitated = [false; TABLE_NODES];
                    }
                    let solution = solve_cells(&motion, &cells, &cavitated);
                    if warm {
                        cavitated = solution.cavitated;
                    }
                    let mut g = solution.load / (scale * scale);
                    if j == 0 {
                        full_film_squeeze = g;
                    }
                    // A share of full-film squeeze on the approach side, growing with the
                    // approach, keeps the load strictly monotone: a diverging wedge vents a
                    // slow approach entirely, and that plateau made the rate jump. Exact at
                    // pure sliding and at pure squeeze.
                    let approach = (-angle_sin[j]).max(0.0);
                    let share = key.approach_squeeze_share;
                    g = (1.0 - share * approach) * g + share * approach * full_film_squeeze;
                    g -= SEPARATION_SUCTION * angle_sin[j].max(0.0) * full_film_squeeze;
                    let k = (side * GAP_KNOTS + i) * ANGLE_KNOTS + j;
                    load[k] = g;
                    friction[k] = solution.viscous_friction / scale;
                }
            }
        }
        let (flooded_fill, starved_fill, starvation) = starvation_tables(&key, &gaps, warm);
        FaceTable {
            key,
            flooded_fill,
            starved_fill,
            starvation,
            log_smallest,
            log_spacing,
            log_barrier_onset: if key.lambda_bound > 0.0 {
                math::ln(key.lambda_bound * sigma) + BARRIER_ONSET
            } else {
                f64::NEG_INFINITY
            },
            inverse_width: 1.0 / width,
            gaps,
            gas_weight,
            gas_shear,
            log_asperity,
            log_contact,
            log_channel_gap,
            load,
            friction,
            angle_cos,
            angle_sin,
        }
    }

    /// Knot index and weight of gap `h` (clamped to the table), and whether `h` lies
    /// inside it.
    fn locate<S: Scalar>(&self, gap: S) -> (usize, S, bool) {
        self.locate_log(S::ln(gap))
    }

    /// [`FaceTable::locate`] from `ln h`.
    fn locate_log<S: Scalar>(&self, log_gap: S) -> (usize, S, bool) {
        let position = (log_gap - self.log_smallest) / self.log_spacing;
        if position.value() <= 0.0 {
            return (0, S::constant(0.0), false);
        }
        let index = (position.value() as usize).min(GAP_KNOTS - 2);
        let weight = position - index as f64;
        if weight.value() >= 1.0 {
            return (index, S::constant(1.0), true);
        }
        (index, weight, true)
    }

    fn lerp<S: Scalar>(values: &[f64], index: usize, weight: S) -> S {
        weight * (values[index + 1] - values[index]) + values[index]
    }

    /// Asperity load (N/m) and contact integral at gap `h`, from `ln h` (which
    /// [`FaceTable::locate_log`] placed: one logarithm per face, not two). Below the table both continue
    /// as the power law of the first cell, the load at least as `1/h`: a barrier, so that
    /// no load pushes the film to zero (a taper's edge saturates Greenwood-Tripp before it
    /// carries its ring: in the ring the hard stop would take over). With a bound
    /// (`lambda_bound > 0`), below the barrier's onset both are Greenwood-Tripp's at the
    /// held gap and the load rises by the barrier ([`barrier_rise`]).
    fn contact_terms<S: Scalar>(&self, log_gap: S, index: usize, weight: S, in_table: bool) -> (S, S) {
        // Compared in plain numbers: most calls are above the onset (or have no bound).
        if log_gap.value() < self.log_barrier_onset {
            let depth = -(log_gap - self.log_barrier_onset);
            let (held, rise, bound) = barrier_rise(depth);
            let log_held = log_gap + held;
            let (index, weight, in_table) = self.locate_log(log_held);
            let (load, area) = self.log_contact_terms(log_held, index, weight, in_table);
            return (S::exp(load + rise) - LOG_FLOOR + bound * BOUND_LOAD, S::exp(area) - LOG_FLOOR);
        }
        if in_table {
            // Out of contact both knots hold the floor: skip the exponentials.
            let floor = math::ln(LOG_FLOOR);
            if self.log_contact[index] <= floor && self.log_contact[index + 1] <= floor {
                return (S::constant(0.0), S::constant(0.0));
            }
        }
        let (load, area) = self.log_contact_terms(log_gap, index, weight, in_table);
        (S::exp(load) - LOG_FLOOR, S::exp(area) - LOG_FLOOR)
    }

    /// `ln(W_a + floor)` and `ln(contact integral + floor)` at `ln h` from the table.
    fn log_contact_terms<S: Scalar>(&self, log_gap: S, index: usize, weight: S, in_table: bool) -> (S, S) {
        if in_table {
            return (Self::lerp(&self.log_asperity, index, weight), Self::lerp(&self.log_contact, index, weight));
        }
        let depth = -(log_gap - math::ln(self.gaps[0]));
        let extend = |table: &[f64], least_exponent: f64| {
            let exponent = ((table[0] - table[1]) / self.log_spacing).max(least_exponent);
            depth * exponent + table[0]
        };
        (extend(&self.log_asperity, 1.0), extend(&self.log_contact, 0.0))
    }

    /// The face gap's channel height at minimum gap `h` (m): the gap of a parallel channel
    /// of the face's width with the face's laminar resistance,
    /// `(b / integral dx/h(x)^3)^(1/3)` ([`FaceProfile::inverse_cube_integral`]),
    /// interpolated in `ln h` between the knots; below the table in proportion to `h`
    /// (the minimum gap governs there), above it growing as `h` does.
    ///
    /// [`FaceProfile::inverse_cube_integral`]: super::lubrication::FaceProfile::inverse_cube_integral
    pub fn channel_gap<S: Scalar>(&self, gap: S) -> S {
        let (index, weight, in_table) = self.locate(gap);
        if !in_table {
            return gap * (math::exp(self.log_channel_gap[0]) / self.gaps[0]);
        }
        if index + 2 == GAP_KNOTS && weight.value() >= 1.0 {
            let last = GAP_KNOTS - 1;
            return gap - self.gaps[last] + math::exp(self.log_channel_gap[last]);
        }
        S::exp(Self::lerp(&self.log_channel_gap, index, weight))
    }

    /// The starved inlet's effect on a face sliding at minimum gap `h` over a liner oil
    /// film `h_L` (`negative`: sliding along `-x`, the piston moving down): the factor
    /// `s` in `[0, 1]` by which the sliding speed that builds hydrodynamic pressure is
    /// multiplied, the ratio of the starved face's pure-sliding load to the flooded one's
    /// at the fill ratio `h_L / h` (module documentation). 1 from the flooded fill ratio
    /// up, 0 at and below the one at which the meniscus reaches the minimum gap; between,
    /// interpolated in the fill ratio and in `ln h` (held at the table's ends).
    pub fn starvation<S: Scalar>(&self, gap: S, liner_film: S, negative: bool) -> S {
        let (index, weight, _) = self.locate(gap);
        let row = usize::from(negative) * GAP_KNOTS + index;
        let flooded = Self::lerp(&self.flooded_fill, row, weight);
        let starved = Self::lerp(&self.starved_fill, row, weight);
        let span = flooded - starved;
        if !(span.value() > 0.0) {
            return S::constant(1.0);
        }
        let fill = liner_film / gap;
        let position = (fill - starved) / span * (FILL_KNOTS - 1) as f64;
        if position.value() >= (FILL_KNOTS - 1) as f64 {
            return S::constant(1.0);
        }
        if !(position.value() > 0.0) {
            return S::constant(0.0);
        }
        let k = (position.value() as usize).min(FILL_KNOTS - 2);
        let t = position - k as f64;
        let at = |row: usize, k: usize| self.starvation[row * FILL_KNOTS + k];
        let knot = |k: usize| weight * (at(row + 1, k) - at(row, k)) + at(row, k);
        let (low, high) = (knot(k), knot(k + 1));
        t * (high - low) + low
    }

    /// The fill ratio `q / (|U| h)` of the flooded face at minimum gap `h` sliding along
    /// `-x` if `negative`: the oil film a flooded ring leaves on the liner over its minimum
    /// gap (what it passes; the rest of the oil before it is scraped off).
    pub fn flooded_fill(&self, gap: f64, negative: bool) -> f64 {
        let (index, weight, _) = self.locate(gap);
        Self::lerp(&self.flooded_fill, usize::from(negative) * GAP_KNOTS + index, weight)
    }

    /// The smallest tabulated gap (m): below it the asperity load is a power law.
    pub fn smallest_gap(&self) -> f64 {
        self.gaps[0]
    }

    /// The film's rate and loads for `inputs`: the radial balance solved for `dh/dt`.
    pub fn respond(&self, inputs: &FaceInputs) -> FaceResponse {
        Self::respond_each([self], [*inputs])[0]
    }

    /// [`Self::respond`] of several faces at once (the rings of a pack), computed side by
    /// side: each face's result is the one `respond` gives, bit for bit, but the faces'
    /// chains of dependent operations (a table search, three divisions, two
    /// exponentials) interleave instead of running one after the other.
    pub fn respond_each<const R: usize>(tables: [&FaceTable; R], inputs: [FaceInputs; R]) -> [FaceResponse; R] {
        Self::evaluate_each(
            tables,
            inputs.map(|i| i.gap),
            inputs.map(|i| i.sliding_velocity),
            inputs.map(|i| i.applied_load),
            inputs.map(|i| i.viscosity),
            inputs.map(|i| i.pressure_upper),
            inputs.map(|i| i.pressure_lower),
        )
    }

    /// [`Self::respond`] with the partial derivatives of every value with respect to
    /// `(gap, sliding velocity, applied load, viscosity)` (exact for the interpolated
    /// tables, away from their knots). One face at a time: side by side, the dual numbers
    /// of three faces spill out of the registers (2 % slower over the benchmark).
    pub fn respond_with_derivatives(&self, inputs: &FaceInputs) -> FilmValues<Dual> {
        Self::evaluate_each(
            [self],
            [Dual::variable(inputs.gap, 0)],
            [Dual::variable(inputs.sliding_velocity, 1)],
            [Dual::variable(inputs.applied_load, 2)],
            [Dual::variable(inputs.viscosity, 3)],
            [inputs.pressure_upper],
            [inputs.pressure_lower],
        )[0]
    }

    /// The radial balance of each face `r`, phase by phase across the faces.
    fn evaluate_each<S: Scalar, const R: usize>(
        tables: [&FaceTable; R],
        gap: [S; R],
        sliding_velocity: [S; R],
        applied_load: [S; R],
        eta: [S; R],
        pressure_upper: [f64; R],
        pressure_lower: [f64; R],
    ) -> [FilmValues<S>; R] {
        use std::array::from_fn;
        let log_gap: [S; R] = from_fn(|r| S::ln(gap[r]));
        let located: [(usize, S, bool); R] = from_fn(|r| tables[r].locate_log(log_gap[r]));
        let index: [usize; R] = from_fn(|r| located[r].0);
        let weight: [S; R] = from_fn(|r| located[r].1);
        let in_table: [bool; R] = from_fn(|r| located[r].2);
        let pressure_difference: [f64; R] = from_fn(|r| pressure_upper[r] - pressure_lower[r]);
        let share: [S; R] = from_fn(|r| Self::lerp(&tables[r].gas_weight, index[r], weight[r]));
        let gas_load: [S; R] =
            from_fn(|r| (share[r] * pressure_difference[r] + pressure_lower[r]) * tables[r].key.width);
        let gas_shear_coefficient: [S; R] = from_fn(|r| Self::lerp(&tables[r].gas_shear, index[r], weight[r]));
        let contact: [(S, S); R] = from_fn(|r| tables[r].contact_terms(log_gap[r], index[r], weight[r], in_table[r]));
        let required: [S; R] = from_fn(|r| {
            let excess = gap[r] - FILM_STOP;
            let stop = if excess.value() > 0.0 { excess * excess * STOP_STIFFNESS } else { S::constant(0.0) };
            applied_load[r] + stop - gas_load[r] - contact[r].0
        });
        // Hydrodynamic part at the (clamped) tabulated gap.
        let inverse_scale: [S; R] = from_fn(|r| {
            let table = tables[r];
            if in_table[r] {
                gap[r] * table.inverse_width
            } else {
                S::constant(table.gaps[0] * table.inverse_width)
            }
        });
        let target: [S; R] = from_fn(|r| required[r] * inverse_scale[r] * inverse_scale[r] / eta[r]);
        let negative: [bool; R] = from_fn(|r| sliding_velocity[r].value() < 0.0);
        let speed: [S; R] = from_fn(|r| if negative[r] { -sliding_velocity[r] } else { sliding_velocity[r] });
        let row0: [usize; R] = from_fn(|r| (usize::from(negative[r]) * GAP_KNOTS + index[r]) * ANGLE_KNOTS);
        // F(j) = target cos - speed G rises with the angle: find its sign change.
        let residual = |r: usize, j: usize| {
            let (table, row0) = (tables[r], row0[r]);
            let g =
                table.load[row0 + j] + weight[r].value() * (table.load[row0 + ANGLE_KNOTS + j] - table.load[row0 + j]);
            target[r].value() * table.angle_cos[j] - speed[r].value() * g
        };
        let (mut low, mut high) = ([0; R], [ANGLE_KNOTS - 1; R]);
        while (0..R).any(|r| high[r] - low[r] > 1) {
            for r in 0..R {
                if high[r] - low[r] > 1 {
                    let middle = (low[r] + high[r]) / 2;
                    if residual(r, middle) <= 0.0 {
                        low[r] = middle;
                    } else {
                        high[r] = middle;
                    }
                }
            }
        }
        let at = |r: usize, table: &[f64], j: usize| {
            let row0 = row0[r];
            weight[r] * (table[row0 + ANGLE_KNOTS + j] - table[row0 + j]) + table[row0 + j]
        };
        let load_low: [S; R] = from_fn(|r| at(r, &tables[r].load, low[r]));
        let load_high: [S; R] = from_fn(|r| at(r, &tables[r].load, high[r]));
        let t: [S; R] = from_fn(|r| {
            let table = tables[r];
            let r0 = target[r] * table.angle_cos[low[r]] - speed[r] * load_low[r];
            let r1 = target[r] * table.angle_cos[high[r]] - speed[r] * load_high[r];
            if r1.value() > r0.value() {
                let t = -r0 / (r1 - r0);
                if t.value() < 0.0 {
                    S::constant(0.0)
                } else if t.value() > 1.0 {
                    S::constant(1.0)
                } else {
                    t
                }
            } else {
                S::constant(0.0)
            }
        });
        from_fn(|r| {
            let table = tables[r];
            let t = t[r];
            let mix = |a: S, b: S| t * (b - a) + a;
            let mix_constant = |a: f64, b: f64| t * (b - a) + a;
            let (low, high) = (low[r], high[r]);
            // `b / h`: divided once, off the chain that leads to rho.
            let scale = S::constant(1.0) / inverse_scale[r];
            let load_factor = mix(load_low[r], load_high[r]);
            let friction_factor = mix(at(r, &table.friction, low), at(r, &table.friction, high));
            let cos = mix_constant(table.angle_cos[low], table.angle_cos[high]);
            let sin = mix_constant(table.angle_sin[low], table.angle_sin[high]);
            // Least squares of rho cos = |U| and rho G = target: exact at the ends of the
            // table.
            let rho = (speed[r] * cos + target[r] * load_factor) / (cos * cos + load_factor * load_factor);
            let eta = eta[r];
            FilmValues {
                gap_rate: rho * sin * inverse_scale[r],
                gas_load: gas_load[r].value(),
                hydrodynamic_load: (eta * rho * load_factor * scale * scale).value(),
                asperity_load: contact[r].0,
                viscous_friction: eta * rho * friction_factor * scale
                    + gas_shear_coefficient[r] * pressure_difference[r],
                contact_area: contact[r].1,
                gas_weight: share[r].value(),
                gas_shear_coefficient: gas_shear_coefficient[r].value(),
            }
        })
    }

    /// Gap (m) at which the film carries `inputs.applied_load` without squeeze: bisection
    /// on the sign of the rate (the film opens below it and closes above it).
    pub fn equilibrium_gap(&self, inputs: &FaceInputs) -> f64 {
        let rate = |gap: f64| self.respond(&FaceInputs { gap, ..*inputs }).gap_rate;
        let (mut low, mut high) = (math::ln(self.gaps[0]) - 3.0, math::ln(FILM_STOP));
        for _ in 0..80 {
            let middle = 0.5 * (low + high);
            if rate(math::exp(middle)) > 0.0 {
                low = middle;
            } else {
                high = middle;
            }
        }
        math::exp(0.5 * (low + high))
    }
}

/// The face's Reynolds problem at minimum gap `gap` with unit viscosity, no motion, zero
/// edge pressures and cavitation at zero: what every table is solved from, each varying
/// what it tabulates.
fn unit_conditions(key: &FaceKey, gap: f64) -> FilmConditions {
    FilmConditions {
        width: key.width,
        minimum_gap: gap,
        profile: key.profile,
        sliding_velocity: 0.0,
        squeeze_rate: 0.0,
        viscosity: 1.0,
        pressure_upper: 0.0,
        pressure_lower: 0.0,
        cavitation_pressure: 0.0,
        roughness: key.contact.roughness,
    }
}

/// The starved inlet's tables of a face ([`FaceTable::starvation`]): for each sliding
/// direction and gap, the flooded face's fill ratio, the one at which the meniscus reaches
/// the minimum gap, and the load ratio between, from pure-sliding Reynolds solves on the
/// wetted part `[x_in, outlet]` with the meniscus `x_in` stepped from the inlet edge to
/// the minimum gap. A side whose inlet edge is its minimum gap (a taper sliding towards
/// its narrow edge, a flat rail) has no converging inlet to starve: its ratio is 1.
fn starvation_tables(key: &FaceKey, gaps: &[f64], warm: bool) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let (width, sigma) = (key.width, key.contact.roughness);
    // Where each side's minimum gap is: the first minimum from the upper edge (sliding
    // along +x, inlet at x = 0), the last from it (sliding along -x, inlet at x = width).
    const SAMPLES: usize = 400;
    let profile = |k: usize| key.profile.at(k as f64 * width / SAMPLES as f64, width);
    let least = (0..=SAMPLES).map(profile).fold(f64::INFINITY, f64::min);
    let tolerance = 1e-12 + 1e-9 * width;
    let first = (0..=SAMPLES).find(|&k| profile(k) <= least + tolerance).unwrap_or(0);
    let last = (0..=SAMPLES).rev().find(|&k| profile(k) <= least + tolerance).unwrap_or(SAMPLES);
    let minimum_at = [first as f64 * width / SAMPLES as f64, last as f64 * width / SAMPLES as f64];
    let mut flooded_fill = vec![0.0; 2 * GAP_KNOTS];
    let mut starved_fill = vec![0.0; 2 * GAP_KNOTS];
    let mut starvation = vec![1.0; 2 * GAP_KNOTS * FILL_KNOTS];
    for (i, &gap) in gaps.iter().enumerate() {
        let conditions = |direction: f64| FilmConditions { sliding_velocity: direction, ..unit_conditions(key, gap) };
        // Couette flow through the minimum gap, with the roughness' shear flow.
        let shear_flow = if sigma > 0.0 { sigma * shear_flow_factor(gap / sigma) } else { 0.0 };
        let through_minimum = 0.5 * (gap + shear_flow) / gap;
        for side in 0..2 {
            let direction = if side == 0 { 1.0 } else { -1.0 };
            let inlet = if side == 0 { 0.0 } else { width };
            let inflow = |solution: &FilmSolution<TABLE_NODES>| {
                direction * if side == 0 { solution.edge_flows.0 } else { solution.edge_flows.1 } / gap
            };
            let flooded = solve_film::<TABLE_NODES>(&conditions(direction));
            let row = side * GAP_KNOTS + i;
            flooded_fill[row] = inflow(&flooded);
            starved_fill[row] = flooded_fill[row];
            let run = (minimum_at[side] - inlet).abs();
            if run <= tolerance || !(flooded.load > 0.0) || flooded_fill[row] <= through_minimum {
                continue;
            }
            // (fill, load ratio) from the flooded inlet inwards, the fill falling.
            let mut points = vec![(flooded_fill[row], 1.0)];
            // Each meniscus position's active set starts from the one before it (node by
            // node, the nodes spread over a part a sixteenth shorter).
            let mut cavitated = if warm { flooded.cavitated } else { [false; TABLE_NODES] };
            for m in 1..MENISCUS_POSITIONS {
                let meniscus = inlet + (minimum_at[side] - inlet) * m as f64 / MENISCUS_POSITIONS as f64;
                let wetted = if side == 0 { (meniscus, width) } else { (0.0, meniscus) };
                let solution = solve_wetted_film::<TABLE_NODES>(&conditions(direction), wetted, &cavitated);
                if warm {
                    cavitated = solution.cavitated;
                }
                let (previous_fill, previous_ratio) = points[points.len() - 1];
                // Kept monotone against the discretisation's wobble.
                points.push((inflow(&solution).min(previous_fill), (solution.load / flooded.load).min(previous_ratio)));
            }
            points.push((through_minimum.min(points[points.len() - 1].0), 0.0));
            starved_fill[row] = through_minimum;
            let span = flooded_fill[row] - through_minimum;
            for k in 0..FILL_KNOTS {
                let fill = through_minimum + span * k as f64 / (FILL_KNOTS - 1) as f64;
                // The segment of the falling sequence that holds `fill`.
                let ratio = points.windows(2).find(|pair| pair[1].0 <= fill && fill <= pair[0].0).map_or(
                    if k == 0 { 0.0 } else { 1.0 },
                    |pair| {
                        let ((high_fill, high), (low_fill, low)) = (pair[0], pair[1]);
                        if high_fill - low_fill <= 0.0 {
                            high
                        } else {
                            low + (high - low) * (fill - low_fill) / (high_fill - low_fill)
                        }
                    },
                );
                starvation[row * FILL_KNOTS + k] = ratio.clamp(0.0, 1.0);
            }
            starvation[row * FILL_KNOTS] = 0.0;
            starvation[row * FILL_KNOTS + FILL_KNOTS - 1] = 1.0;
        }
    }
    (flooded_fill, starved_fill, starvation)
}

fn j_is_end(angle: f64) -> bool {
    (angle.abs() - std::f64::consts::FRAC_PI_2).abs() < 1e-12
}

/// `int F_2(h(x)/sigma) dx` across the face (m per unit circumference): the contact area
/// of Eq. 26 without its `pi^2 (sigma beta xi)^2` factor.
fn contact_integral(conditions: &FilmConditions, contact: &AsperityContact) -> f64 {
    let spacing = conditions.width / (TABLE_NODES - 1) as f64;
    let f2 = |i: usize| {
        let gap = conditions.minimum_gap + conditions.profile.at(i as f64 * spacing, conditions.width);
        f_two(gap / contact.roughness)
    };
    (0..TABLE_NODES - 1).map(|i| 0.5 * (f2(i) + f2(i + 1)) * spacing).sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::contact::equivalent_modulus;

    fn contact() -> AsperityContact {
        AsperityContact::new(0.5e-6, 0.04, 0.001, equivalent_modulus(110e9, 0.3, 110e9, 0.3), 10.0)
    }

    fn barrel() -> Arc<FaceTable> {
        FaceTable::shared(FaceKey {
            width: 2e-3,
            profile: FaceProfile::Barrel { crown_height: 5e-6 },
            contact: contact(),
            lambda_bound: GREENWOOD_TRIPP_VALIDITY,
            approach_squeeze_share: 0.3,
        })
    }

    fn rails() -> Arc<FaceTable> {
        FaceTable::shared(FaceKey {
            width: 3e-3,
            profile: FaceProfile::Rails { rail_width: 0.3e-3, recess: 50e-6 },
            contact: contact(),
            lambda_bound: GREENWOOD_TRIPP_VALIDITY,
            approach_squeeze_share: 0.3,
        })
    }

    #[test]
    fn warm_started_active_sets_build_the_cold_table_bit_for_bit() {
        // Each angle's active set starts from the previous angle's; the cold build starts
        // every solve with no cavitation. The problem has one solution, so every entry of
        // the table must come out the same, bits included (PartialEq over all of it), for
        // the three kinds of face, a rough and a smooth one, with and without the bound.
        let smooth = AsperityContact::new(1e-9, 0.04, 0.001, equivalent_modulus(110e9, 0.3, 110e9, 0.3), 10.0);
        let keys = [
            barrel().key,
            rails().key,
            FaceKey { profile: FaceProfile::Taper { angle: 1f64.to_radians() }, ..barrel().key },
            FaceKey { contact: smooth, lambda_bound: 0.0, ..barrel().key },
        ];
        let constants = crate::model::pack::PackConstants::new(&crate::model::ModelParameters::default(), 430.0);
        for key in keys.into_iter().chain(constants.rings.iter().map(|ring| ring.face.key)) {
            let (warm, cold) = (FaceTable::build_started(key, true), FaceTable::build_started(key, false));
            assert!(warm == cold, "{:?}: the warm-started table differs", key.profile);
        }
    }

    #[test]
    fn channel_gap_between_the_knots_matches_the_closed_form() {
        // The table interpolates ln h_channel in ln h; half-way between knots (the worst
        // place) it stays within 0.1 % of (b / integral dx/h^3)^(1/3), its slope in h is
        // what a finite difference of the closed form gives to 1 %, and beyond the table's
        // ends it continues: proportional below, growing with h above.
        for table in [barrel(), rails(), taper()] {
            let (width, profile) = (table.key.width, table.key.profile);
            let closed = |h: f64| math::exp(math::ln(width / profile.inverse_cube_integral(h, width)) / 3.0);
            for k in 0..GAP_KNOTS - 1 {
                let h = (table.gaps[k] * table.gaps[k + 1]).sqrt();
                let value = table.channel_gap(h);
                assert!((value / closed(h) - 1.0).abs() < 1e-3, "{profile:?} at {h:e}: {value:e} vs {:e}", closed(h));
                let slope = table.channel_gap(Dual::<1>::variable(h, 0)).gradient[0];
                let (a, b) = (table.gaps[k], table.gaps[k + 1]);
                let secant = (closed(b) - closed(a)) / (b - a);
                assert!((slope / secant - 1.0).abs() < 1e-2, "{profile:?} at {h:e}: slope {slope:e} vs {secant:e}");
            }
            let smallest = table.gaps[0];
            let below = table.channel_gap(0.5 * smallest);
            assert!((below / (0.5 * table.channel_gap(smallest)) - 1.0).abs() < 1e-12);
            let largest = table.gaps[GAP_KNOTS - 1];
            assert!(table.channel_gap(2.0 * largest) > table.channel_gap(largest));
        }
    }

    /// The asperity load of `table` at `gap` (N/m) and its slope in the gap.
    fn table_asperity_load(table: &FaceTable, gap: f64) -> (f64, f64) {
        let log_gap = Scalar::ln(Dual::<1>::variable(gap, 0));
        let (index, weight, in_table) = table.locate_log(log_gap);
        let (load, _) = table.contact_terms(log_gap, index, weight, in_table);
        (load.value(), load.gradient[0])
    }

    #[test]
    fn the_barrier_rises_smoothly_from_its_onset_to_the_bound() {
        // `barrier_rise` and its slope in the depth `u = ln(h_onset / h)`, by hand: the held
        // shift is `w t^3 (1 - t/2)` with `t = u / w` up to `w`, then `u - w/2`; the rise 60
        // times that; the bound's factor `e^R - 1` with `R` the same ramp of
        // `ln(0.05 / x)`, `x = 0.1 - u`, over 0.5.
        let at = |u: f64| {
            let (held, rise, bound) = barrier_rise(Dual::<1>::variable(u, 0));
            ([held.value(), rise.value(), bound.value()], [held.gradient[0], rise.gradient[0], bound.gradient[0]])
        };
        let (values, _) = at(0.025);
        let t: f64 = 0.5;
        assert!((values[0] - 0.05 * t.powi(3) * (1.0 - 0.5 * t)).abs() < 1e-15, "{values:?}");
        assert!((values[1] - 60.0 * values[0]).abs() < 1e-13 && values[2] == 0.0, "{values:?}");
        // 1 % above the bound: x = 0.01, R = ln 5 - 0.25.
        let (values, _) = at(0.09);
        assert!((values[0] - 0.065).abs() < 1e-15 && (values[1] - 3.9).abs() < 1e-12, "{values:?}");
        assert!((values[2] - (5.0 * math::exp(-0.25) - 1.0)).abs() < 1e-12, "{values:?}");
        // Value and slope continuous at every join (the onset, the end of the held ramp, the
        // bound's reach and the end of its ramp), and the slope is the value's derivative.
        for join in [0.0, BARRIER_WIDTH, BARRIER_ONSET - BOUND_REACH, BARRIER_ONSET - BOUND_REACH * math::exp(-0.5)] {
            let (below, below_slope) = at(join - 1e-9);
            let (above, above_slope) = at(join + 1e-9);
            for k in 0..3 {
                assert!((above[k] - below[k]).abs() < 1e-6, "at {join}: {below:?} against {above:?}");
                assert!((above_slope[k] - below_slope[k]).abs() < 1e-5, "at {join}: {below_slope:?} {above_slope:?}");
            }
            let (left, _) = at(join - 1e-6);
            let (right, _) = at(join + 1e-6);
            for k in 0..3 {
                let secant = (right[k] - left[k]) / 2e-6;
                assert!(
                    (secant - above_slope[k]).abs() < 1e-4 * (1.0 + secant.abs()),
                    "at {join}: {secant} {above_slope:?}"
                );
            }
        }
    }

    #[test]
    fn the_barrier_leaves_greenwood_tripp_above_its_onset_and_diverges_at_the_bound() {
        let bounded = taper();
        let unbounded = FaceTable::build(FaceKey { lambda_bound: 0.0, ..bounded.key });
        let sigma = bounded.key.contact.roughness;
        let bound = GREENWOOD_TRIPP_VALIDITY * sigma;
        // Above the onset (lambda 0.553) the tables agree exactly.
        for lambda in [0.56, 0.7, 1.0, 2.0] {
            assert_eq!(table_asperity_load(&bounded, lambda * sigma), table_asperity_load(&unbounded, lambda * sigma));
        }
        // 1 % above the bound: Greenwood-Tripp at the held gap (7.5 % above the bound) times
        // e^(60 x 0.065), and the bound's own 100 N/m x (5 e^-0.25 - 1) = 289 N/m.
        let held = table_asperity_load(&unbounded, bound * math::exp(0.075)).0;
        let expected = held * math::exp(3.9) + BOUND_LOAD * (5.0 * math::exp(-0.25) - 1.0);
        let (load, _) = table_asperity_load(&bounded, bound * math::exp(0.01));
        assert!((load / expected - 1.0).abs() < 1e-9, "{load} against {expected}");
        // Rising all the way down, steeper than the unbounded table, and past any ring's load
        // as the film nears the bound (1e5 N/m within 0.004 %).
        let mut previous = 0.0;
        for k in (0..=200).rev() {
            let gap = bound * math::exp(1e-5 + 0.2 * k as f64 / 200.0);
            let (value, slope) = table_asperity_load(&bounded, gap);
            assert!(value > previous && slope < 0.0, "at {gap:e}: {value} after {previous}, slope {slope}");
            assert!(slope <= table_asperity_load(&unbounded, gap).1, "at {gap:e}");
            previous = value;
        }
        assert!(table_asperity_load(&bounded, bound * math::exp(3.5e-5)).0 > 1e5);
    }

    #[test]
    fn starved_taper_matches_the_inclined_slider_in_closed_form() {
        // A smooth taper sliding towards its narrow edge is the inclined slider: with the
        // meniscus where the gap is h1 and h0 at the outlet, the flow is U h1 h0 / (h1 + h0)
        // (fill ratio phi = h1 / (h1 + h0)) and the load 6 eta U / t^2 (ln(1 + K) - 2K /
        // (2 + K)), K = h1 / h0 - 1 (Hamrock, Fundamentals of Fluid Film Lubrication, ch.
        // 8). So at fill phi, K = (2 phi - 1) / (1 - phi), and the load ratio to the
        // flooded face (h1 = h0 + t b) follows. Roughness 1 nm: the flow factors are 1.
        let angle = 0.2f64.to_radians();
        let smooth = AsperityContact::new(1e-9, 0.04, 0.001, equivalent_modulus(110e9, 0.3, 110e9, 0.3), 10.0);
        let table = FaceTable::build(FaceKey {
            width: 2e-3,
            profile: FaceProfile::Taper { angle },
            contact: smooth,
            lambda_bound: GREENWOOD_TRIPP_VALIDITY,
            approach_squeeze_share: 0.3,
        });
        let load = |k: f64| math::ln(1.0 + k) - 2.0 * k / (2.0 + k);
        for gap in [1e-6, 3e-6, 10e-6] {
            let k_flooded = math::tan(angle) * 2e-3 / gap;
            let flooded_fill = (1.0 + k_flooded) / (2.0 + k_flooded);
            let tabulated = table.flooded_fill(gap, false);
            assert!((tabulated / flooded_fill - 1.0).abs() < 2e-3, "{gap:e}: {tabulated} vs {flooded_fill}");
            for share in [0.1, 0.3, 0.5, 0.7, 0.9] {
                let fill = 0.5 + share * (flooded_fill - 0.5);
                let k = (2.0 * fill - 1.0) / (1.0 - fill);
                let exact = load(k) / load(k_flooded);
                let ratio = table.starvation(gap, fill * gap, false);
                assert!((ratio - exact).abs() < 0.02, "{gap:e} at fill {fill}: {ratio} vs {exact}");
            }
            // Flooded above its fill ratio, dry below a half; sliding the other way (a
            // diverging inlet) there is nothing to starve.
            assert_eq!(table.starvation(gap, 1.01 * flooded_fill * gap, false), 1.0);
            assert_eq!(table.starvation(gap, 0.49 * gap, false), 0.0);
            assert_eq!(table.starvation(gap, 0.3 * gap, true), 1.0);
        }
    }

    fn taper() -> Arc<FaceTable> {
        FaceTable::shared(FaceKey {
            width: 2e-3,
            profile: FaceProfile::Taper { angle: 1f64.to_radians() },
            contact: contact(),
            lambda_bound: GREENWOOD_TRIPP_VALIDITY,
            approach_squeeze_share: 0.3,
        })
    }

    /// The direct solve of the same problem: hydrodynamic load (zero edges, cavitation at
    /// zero) plus gas load (no cavitation) plus asperity load.
    fn direct_load(table: &FaceTable, gap: f64, velocity: f64, rate: f64, inputs: &FaceInputs) -> f64 {
        let base = FilmConditions {
            width: table.key.width,
            minimum_gap: gap,
            profile: table.key.profile,
            sliding_velocity: velocity,
            squeeze_rate: rate,
            viscosity: inputs.viscosity,
            pressure_upper: 0.0,
            pressure_lower: 0.0,
            cavitation_pressure: 0.0,
            roughness: table.key.contact.roughness,
        };
        // The model's hydrodynamic load: the cavitated solution blended with full-film
        // squeeze on approach, and the suction of a separating film.
        let cavitated = solve_film::<TABLE_NODES>(&base).load;
        let full_film_squeeze = |rate: f64| {
            solve_film::<TABLE_NODES>(&FilmConditions { sliding_velocity: 0.0, squeeze_rate: -rate, ..base }).load
        };
        // The approach's share of the motion: -sin of the squeeze-to-sliding angle.
        let squeeze = table.key.width / gap * rate;
        let approach = (-squeeze).max(0.0) / (velocity * velocity + squeeze * squeeze).sqrt().max(f64::MIN_POSITIVE);
        let share = table.key.approach_squeeze_share;
        let hydro = (1.0 - share * approach) * cavitated + share * full_film_squeeze((-rate).max(0.0))
            - SEPARATION_SUCTION * full_film_squeeze(rate.max(0.0));
        let gas = solve_film::<TABLE_NODES>(&FilmConditions {
            sliding_velocity: 0.0,
            squeeze_rate: 0.0,
            pressure_upper: inputs.pressure_upper,
            pressure_lower: inputs.pressure_lower,
            cavitation_pressure: f64::NEG_INFINITY,
            ..base
        })
        .load;
        hydro + gas + asperity_load::<TABLE_NODES>(&base, &table.key.contact)
    }

    #[test]
    fn inverted_table_recovers_the_squeeze_rate_of_a_direct_solve() {
        // Pick (h, U, dh/dt), compute the load the direct solves carry, hand it to the
        // table as the applied load: it must return the same dh/dt.
        for table in [barrel(), taper(), rails()] {
            for &(gap, velocity, rate) in &[
                (1.3e-6, 8.0, -2e-4),
                (2.7e-6, -12.0, 1e-4),
                (0.9e-6, 3.0, -5e-5),
                (4.0e-6, 0.0, -1e-3),
                (1.7e-6, 15.0, 0.0),
                (3.3e-6, -0.5, -3e-4),
            ] {
                let mut inputs = FaceInputs {
                    gap,
                    sliding_velocity: velocity,
                    viscosity: 0.008,
                    pressure_upper: 30e5,
                    pressure_lower: 4e5,
                    applied_load: 0.0,
                };
                inputs.applied_load = direct_load(&table, gap, velocity, rate, &inputs);
                let response = table.respond(&inputs);
                // Compare as loads: the rate's error scaled by the load's sensitivity to it.
                let carried = direct_load(&table, gap, velocity, response.gap_rate, &inputs);
                // 2 % of the hydrodynamic part, or 1e-4 of the whole load where that part is
                // small (a separating diverging wedge carries almost nothing).
                let hydro_scale = (inputs.applied_load - response.gas_load).abs().max(1.0);
                assert!(
                    (carried - inputs.applied_load).abs() < 0.02 * hydro_scale + 1e-4 * inputs.applied_load,
                    "{:?} h {gap} U {velocity} rate {rate}: table rate {} carries {carried} for {}",
                    table.key.profile,
                    response.gap_rate,
                    inputs.applied_load
                );
            }
        }
    }

    #[test]
    fn derivatives_agree_with_differences_of_the_response() {
        for table in [barrel(), taper(), rails()] {
            // Inside the asperity barrier below lambda = 0.5: half-way between two knots.
            let k = table.gaps.iter().position(|&g| g > 0.45 * 0.5e-6).unwrap() - 1;
            let barrier = (table.gaps[k] * table.gaps[k + 1]).sqrt();
            for &(gap, velocity, load) in
                &[(1.3e-6, 8.0, 9000.0), (2.7e-6, -12.0, 3000.0), (0.4e-6, 0.5, 20000.0), (barrier, -3.0, 5000.0)]
            {
                let inputs = FaceInputs {
                    gap,
                    sliding_velocity: velocity,
                    viscosity: 0.008,
                    pressure_upper: 30e5,
                    pressure_lower: 4e5,
                    applied_load: load,
                };
                let dual = table.respond_with_derivatives(&inputs);
                let base = table.respond(&inputs);
                assert_eq!(dual.gap_rate.value, base.gap_rate, "the value path and the dual path agree");
                let steps = [1e-7 * gap, 1e-7 * velocity.abs(), 1e-7 * load, 1e-7 * 0.008];
                for (k, &step) in steps.iter().enumerate() {
                    let mut moved = inputs;
                    match k {
                        0 => moved.gap += step,
                        1 => moved.sliding_velocity += step,
                        2 => moved.applied_load += step,
                        _ => moved.viscosity += step,
                    }
                    let ahead = table.respond(&moved);
                    for (name, exact, value, moved_value) in [
                        ("rate", dual.gap_rate.gradient[k], base.gap_rate, ahead.gap_rate),
                        ("friction", dual.viscous_friction.gradient[k], base.viscous_friction, ahead.viscous_friction),
                        ("asperity", dual.asperity_load.gradient[k], base.asperity_load, ahead.asperity_load),
                    ] {
                        let numeric = (moved_value - value) / step;
                        // Round-off of the difference: about 1e-16 |value| / step.
                        let noise = 1e-9 * value.abs() / step;
                        assert!(
                            (exact - numeric).abs() <= 1e-4 * exact.abs().max(numeric.abs()) + noise,
                            "{:?} h {gap} U {velocity}: d {name} / d input {k}: {exact:e} vs {numeric:e}",
                            table.key.profile
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn gas_load_is_the_pressure_integral_and_splits_evenly_on_a_symmetric_face() {
        let table = barrel();
        let inputs = FaceInputs {
            gap: 2e-6,
            sliding_velocity: 0.0,
            viscosity: 0.01,
            pressure_upper: 50e5,
            pressure_lower: 2e5,
            applied_load: 0.0,
        };
        let response = table.respond(&inputs);
        // Symmetric barrel: the gas-driven field is antisymmetric about the mean.
        let mean = 0.5 * (inputs.pressure_upper + inputs.pressure_lower) * 2e-3;
        assert!((response.gas_load - mean).abs() < 1e-6 * mean, "{} vs {mean}", response.gas_load);
        // On a taper the thin lower edge throttles the flow: more of the face sees p_U.
        let taper_response = taper().respond(&inputs);
        assert!(taper_response.gas_load > 1.2 * mean, "{}", taper_response.gas_load);
    }

    #[test]
    fn equilibrium_film_matches_the_quasi_static_reynolds_balance() {
        // Sliding at constant speed, no squeeze: the table's equilibrium gap agrees with
        // bisection on direct solves (lubrication::equilibrium_gap with the gas part added).
        let table = barrel();
        let inputs = FaceInputs {
            gap: 1e-6,
            sliding_velocity: 10.0,
            viscosity: 0.008,
            pressure_upper: 1e5,
            pressure_lower: 1e5,
            applied_load: 200.0 + 1e5 * 2e-3,
        };
        let gap = table.equilibrium_gap(&inputs);
        let carried = direct_load(&table, gap, 10.0, 0.0, &inputs);
        assert!((carried - inputs.applied_load).abs() < 0.02 * 200.0, "h {gap}: {carried}");
        assert!(gap > 1e-6 && gap < 20e-6, "{gap}");
    }

    #[test]
    fn collapsing_ring_opens_the_film_and_meets_the_stop() {
        let table = barrel();
        let inputs = FaceInputs {
            gap: 3e-6,
            sliding_velocity: 5.0,
            viscosity: 0.008,
            pressure_upper: 60e5,
            pressure_lower: 60e5,
            applied_load: 5e5 * 2e-3,
        };
        let response = table.respond(&inputs);
        assert!(response.gap_rate > 0.0 && response.gap_rate.is_finite());
        let at_stop = table.respond(&FaceInputs { gap: FILM_STOP + 20e-6, ..inputs });
        assert!(at_stop.gap_rate < 0.0, "{}", at_stop.gap_rate);
    }

    #[test]
    fn asperity_load_continues_below_the_table() {
        let table = barrel();
        let inputs = |gap| FaceInputs {
            gap,
            sliding_velocity: 0.0,
            viscosity: 0.01,
            pressure_upper: 1e5,
            pressure_lower: 1e5,
            applied_load: 0.0,
        };
        let at = |gap| table.respond(&inputs(gap)).asperity_load;
        let smallest = table.gaps[0];
        assert!(at(0.5 * smallest) > at(smallest) && at(smallest) > at(2.0 * smallest));
        // Hand check inside the table: at h = sigma the face's middle is at lambda = 1.
        let direct = asperity_load::<TABLE_NODES>(
            &FilmConditions {
                width: 2e-3,
                minimum_gap: 0.5e-6,
                profile: FaceProfile::Barrel { crown_height: 5e-6 },
                sliding_velocity: 0.0,
                squeeze_rate: 0.0,
                viscosity: 0.01,
                pressure_upper: 0.0,
                pressure_lower: 0.0,
                cavitation_pressure: 0.0,
                roughness: 0.5e-6,
            },
            &table.key.contact,
        );
        assert!((at(0.5e-6) - direct).abs() < 0.01 * direct, "{} vs {direct}", at(0.5e-6));
    }

    #[test]
    fn a_table_evicted_while_held_stays_usable() {
        let barrel_key = barrel().key;
        let cache: SharedCache<FaceKey, FaceTable> = SharedCache::new(1);
        let held = cache.get_or_build(barrel_key, FaceTable::build);
        let inputs = FaceInputs {
            gap: 1.5e-6,
            sliding_velocity: 8.0,
            viscosity: 0.01,
            pressure_upper: 30e5,
            pressure_lower: 5e5,
            applied_load: 2e4,
        };
        let before = held.respond(&inputs);
        cache.get_or_build(taper().key, FaceTable::build);
        assert!(!cache.contains(barrel_key) && cache.len() == 1, "the barrel was evicted");
        assert_eq!(Arc::strong_count(&held), 1, "only its holder keeps it");
        let after = held.respond(&inputs);
        assert_eq!(after.gap_rate.to_bits(), before.gap_rate.to_bits());
        assert!(after.gap_rate.is_finite() && after.gap_rate != 0.0);
        // The tables are a pure function of the key: a rebuild is the same table.
        assert_eq!(*held, *barrel());
    }

    #[test]
    fn instances_with_one_face_share_one_table() {
        assert!(Arc::ptr_eq(&barrel(), &barrel()));
    }
}
