//! The FMU state of `fmi2GetFMUstate`: one typed struct, its byte format for
//! `fmi2SerializeFMUstate`, the one [`FmuState::validate`] that every restore path runs,
//! and the registry of the state pointers this library handed out.
//!
//! Byte format (version [`FORMAT_VERSION`]), little-endian:
//!
//! | bytes | what |
//! |---|---|
//! | 0..8 | magic `RPKSTATE` |
//! | 8..12 | format version (`u32`) |
//! | 12..16 | payload length in bytes (`u32`) |
//! | 16..20 | CRC-32 (IEEE 802.3, the polynomial of zlib and PNG) of the payload |
//! | 20.. | payload: [`FmuState`] in postcard's encoding (serde) |
//!
//! The version sits in the header, not in the payload, because a reader must know it
//! before it knows the payload's layout. The payload is derived by serde from the model's
//! own structs, so a field someone adds to `SimulationState` or `Parameters` is carried
//! without a line here; a change of layout still needs [`FORMAT_VERSION`] bumped, so that
//! old blobs are refused with a message instead of being misread. Postcard keeps every
//! `f64` as its 8 bytes (a restored run repeats bit for bit) and writes integers as
//! varints.

use std::collections::HashMap;
use std::sync::Mutex;

use serde::{Deserialize, Serialize};

use super::instance::Mode;
use crate::cosim::flutter::GrooveSide;
use crate::cosim::simulation::{Input, Inputs, KeptJacobians, Simulation, SimulationState, FOUR_PI};
use crate::cosim::Parameters;
use crate::model::pack::{FILM_GAP, GAS_MASSES, MAX_FLANK_PENETRATION, RING_LIFT, RING_LIFT_RATE};
use crate::model::parameters::{ParameterError, RING_COUNT};
use crate::model_description::guid;
use crate::solver::JacobianCache;
use crate::variables::{check_parameters, input_value, variables, Access};

pub const MAGIC: &[u8; 8] = b"RPKSTATE";
/// 15: the parameter `solver.held_input_extrapolation` and the pressures at the previous
/// communication point (`SimulationState::previous_cylinder_pressure`, `..._crankcase_...`)
/// joined the payload. 14: the piston integrator's kept Jacobian joined the payload (`KeptJacobians`). 13: the piston's secondary motion (its parameters and `SimulationState::piston`) joined the payload. 12: the bore's distortion (`bore.distortion*`) joined the payload. 11: the parameter `oil.flank_layer_seals` joined the payload. 10: the parameter `oil.approach_squeeze_share` joined the payload. 9: the liner's oil film (`SimulationState::liner`) joined the payload, and the
/// parameters of the starved inlet and the land heights. 8: each ring's thinnest film, in
/// the cycle in progress (`SimulationState::
/// thinnest_films`) and in each completed cycle (`CycleTotals`), joined the payload. 7 added
/// each ring's land clearance (`RingParameters::land_clearance`) and the masses across
/// the rings' faces (the quadratures `RING_FACE_MASS`). 6 added the
/// rings' groove traverse counters (`SimulationState::traverses`, and each completed
/// cycle's counts in `CycleTotals`), 5 was the serde/postcard payload without them, 4 the
/// hand-written field layout with the GUID in the header: all are refused with a message
/// (an older blob is also another model description's, whose GUID the new variables
/// changed).
pub const FORMAT_VERSION: u32 = 15;
pub const HEADER_LENGTH: usize = 20;

/// Largest |startTime| (s) accepted by `fmi2SetupExperiment` and in a restored state. The
/// integrator's smallest steps (1e-14 s, `solver.min_step`) and a 1-degree step at 3600 rpm
/// (46 us) must stay representable next to the time: at 1e9 s an `f64` resolves 1.2e-7 s.
pub const MAX_START_TIME: f64 = 1e9;

/// A running simulation inside a state: its evolving data and the kept Jacobian.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SimulationSnapshot {
    pub state: SimulationState,
    pub jacobian: KeptJacobians,
}

/// Everything an instance can return to.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FmuState {
    /// GUID of the model description the state belongs to.
    pub guid: String,
    pub mode: Mode,
    pub start_time: f64,
    pub last_successful_time: f64,
    pub parameters: Parameters,
    /// The inputs as last set by the master (the simulation's own may have ramped on).
    pub inputs: Inputs,
    /// Input derivatives given before the first step, for a rebuild in initialization mode.
    pub pending_input_rates: Vec<(Input, f64)>,
    /// `None` before the simulation is built, or while parameters changed in
    /// initialization mode have not been built into it yet.
    pub simulation: Option<SimulationSnapshot>,
}

/// Why bytes or a state were refused, with what to do about it.
#[derive(Clone, Debug, PartialEq)]
pub enum StateError {
    BadMagic,
    Truncated {
        length: usize,
        needed: usize,
    },
    TrailingBytes {
        count: usize,
    },
    Version {
        found: u32,
    },
    Checksum {
        stored: u32,
        computed: u32,
    },
    Malformed {
        reason: String,
    },
    OtherModel {
        found: String,
    },
    Fatal,
    /// The mode and the presence of a simulation disagree.
    Mode {
        mode: Mode,
        reason: &'static str,
    },
    Parameter(ParameterError),
    /// A value outside what the model can have been in.
    Value {
        field: String,
        value: f64,
        requirement: String,
    },
}

impl std::fmt::Display for StateError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            StateError::BadMagic => write!(f, "the bytes are not a RingPack FMU state (bad magic)"),
            StateError::Truncated { length, needed } => {
                write!(f, "the FMU state is truncated: {length} bytes, its header announces {needed}")
            }
            StateError::TrailingBytes { count } => {
                write!(f, "the FMU state has {count} bytes beyond the length its header announces")
            }
            StateError::Version { found } => write!(
                f,
                "FMU state format version {found}; this FMU reads version {FORMAT_VERSION} only: \
                 take the state again with this FMU"
            ),
            StateError::Checksum { stored, computed } => write!(
                f,
                "the FMU state's checksum does not match (stored {stored:08x}, computed {computed:08x}): \
                 the bytes were changed after serialization"
            ),
            StateError::Malformed { reason } => write!(f, "the FMU state's payload cannot be read: {reason}"),
            StateError::OtherModel { found } => write!(
                f,
                "the FMU state was written by a different model description (GUID {found}, this FMU is {})",
                guid()
            ),
            StateError::Fatal => write!(f, "the FMU state records a fatal error and cannot be restored"),
            StateError::Mode { mode, reason } => write!(f, "the FMU state's mode {mode:?} {reason}"),
            StateError::Parameter(error) => write!(f, "the FMU state holds an invalid parameter set: {error}"),
            StateError::Value { field, value, requirement } => {
                write!(f, "the FMU state holds {field} = {value:e}: {requirement}")
            }
        }
    }
}

/// CRC-32 (IEEE 802.3, reflected, polynomial 0xEDB88320), bit by bit: a state of a few
/// kilobytes takes microseconds, not worth a table or a crate. Equals Python's
/// `zlib.crc32`, so tests can repair the checksum of a payload they altered.
pub fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = !0u32;
    for &byte in bytes {
        crc ^= byte as u32;
        for _ in 0..8 {
            crc = (crc >> 1) ^ (0xEDB8_8320 & (crc & 1).wrapping_neg());
        }
    }
    !crc
}

/// The state's bytes: header and payload.
pub fn encode(state: &FmuState) -> Vec<u8> {
    // Serializing plain data into a Vec cannot fail (no maps with non-string keys, no
    // sequences of unknown length).
    let payload = postcard::to_allocvec(state).unwrap_or_default();
    let mut bytes = Vec::with_capacity(HEADER_LENGTH + payload.len());
    bytes.extend_from_slice(MAGIC);
    bytes.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    bytes.extend_from_slice(&(payload.len() as u32).to_le_bytes());
    bytes.extend_from_slice(&crc32(&payload).to_le_bytes());
    bytes.extend_from_slice(&payload);
    bytes
}

/// Reads bytes written by [`encode`] (header, checksum, payload, GUID), without
/// [`FmuState::validate`], which the restore runs.
pub fn decode(bytes: &[u8]) -> Result<FmuState, StateError> {
    let word = |k: usize| u32::from_le_bytes([bytes[k], bytes[k + 1], bytes[k + 2], bytes[k + 3]]);
    if bytes.len() < MAGIC.len() || &bytes[..MAGIC.len()] != MAGIC {
        return Err(StateError::BadMagic);
    }
    if bytes.len() < 12 {
        return Err(StateError::Truncated { length: bytes.len(), needed: HEADER_LENGTH });
    }
    let version = word(8);
    if version != FORMAT_VERSION {
        return Err(StateError::Version { found: version });
    }
    if bytes.len() < HEADER_LENGTH {
        return Err(StateError::Truncated { length: bytes.len(), needed: HEADER_LENGTH });
    }
    let needed = HEADER_LENGTH.saturating_add(word(12) as usize);
    if bytes.len() < needed {
        return Err(StateError::Truncated { length: bytes.len(), needed });
    }
    if bytes.len() > needed {
        return Err(StateError::TrailingBytes { count: bytes.len() - needed });
    }
    let payload = &bytes[HEADER_LENGTH..];
    let (stored, computed) = (word(16), crc32(payload));
    if stored != computed {
        return Err(StateError::Checksum { stored, computed });
    }
    let (state, rest): (FmuState, _) =
        postcard::take_from_bytes(payload).map_err(|error| StateError::Malformed { reason: error.to_string() })?;
    if !rest.is_empty() {
        return Err(StateError::Malformed { reason: format!("{} bytes left after the last field", rest.len()) });
    }
    if state.guid != guid() {
        return Err(StateError::OtherModel { found: state.guid });
    }
    Ok(state)
}

/// `value` must satisfy `ok`, or the state is refused naming `field` and `requirement`.
fn require(ok: bool, field: impl Into<String>, value: f64, requirement: &str) -> Result<(), StateError> {
    if ok {
        Ok(())
    } else {
        Err(StateError::Value { field: field.into(), value, requirement: requirement.to_string() })
    }
}

fn finite(field: impl Into<String>, value: f64) -> Result<(), StateError> {
    require(value.is_finite(), field, value, "must be a finite number")
}

/// The inputs must pass the check `fmi2SetReal` applies: the model's own and the table's
/// declared range.
pub fn check_inputs(inputs: &Inputs, owner: &str) -> Result<(), StateError> {
    for variable in variables() {
        if let Access::Input(input) = variable.access {
            let value = input_value(inputs, input);
            let field = if owner.is_empty() { variable.name.clone() } else { format!("{owner} {}", variable.name) };
            if let Err(error) = Simulation::check_input(input, value) {
                return Err(StateError::Value { field, value, requirement: error.to_string() });
            }
            let range = format!("must lie in [{:?}, {:?}]", variable.min, variable.max);
            require(variable.in_range(value), field, value, &range)?;
        }
    }
    Ok(())
}

/// Two times that the instance keeps equal (an accepted step sets both), up to the
/// drift `fmi2DoStep` tolerates.
fn same_time(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1e-6)
}

impl FmuState {
    /// Everything a restore needs to trust, checked before anything is changed; returns
    /// the simulation rebuilt from the state (so a restore cannot fail half way).
    ///
    /// A state this library took passes; one that was altered is refused if it holds a
    /// value the model cannot have been in: parameters outside their ranges (the check
    /// of `fmi2ExitInitializationMode`), inputs outside theirs (that of `fmi2SetReal`), a
    /// mode that does not fit the content, non-finite numbers, gas masses, films and ring
    /// lifts outside the bounds the integrator keeps every accepted step within, event
    /// counters that disagree with the crank angle, times before the start. Fields added
    /// later to the model's structs are carried by serde but checked only once they are
    /// named here.
    pub fn validate(&self) -> Result<Option<Simulation>, StateError> {
        use Mode::*;
        if self.guid != guid() {
            return Err(StateError::OtherModel { found: self.guid.clone() });
        }
        match (self.mode, self.simulation.is_some()) {
            (Fatal, _) => return Err(StateError::Fatal),
            (Instantiated, true) => {
                return Err(StateError::Mode {
                    mode: self.mode,
                    reason: "comes before any simulation, yet one is held",
                })
            }
            (StepComplete | StepFailed | Terminated | Error, false) => {
                return Err(StateError::Mode {
                    mode: self.mode,
                    reason: "needs a simulation, and the state holds none",
                })
            }
            _ => {}
        }
        require(
            self.start_time.is_finite() && self.start_time.abs() <= MAX_START_TIME,
            "start time",
            self.start_time,
            &format!("must be finite and within +-{MAX_START_TIME:e} s"),
        )?;
        finite("last successful time", self.last_successful_time)?;
        if self.simulation.is_some() {
            check_parameters(&self.parameters).map_err(StateError::Parameter)?;
        } else {
            // Before the simulation is built, a parameter may be out of range (fmi2SetReal
            // takes it, fmi2ExitInitializationMode refuses it): a state taken then must
            // restore, and the range check waits for the same exit.
            let mut parameters = self.parameters;
            for variable in variables() {
                if let Access::Parameter(field) = &variable.access {
                    finite(format!("parameter {}", variable.name), *field(&mut parameters))?;
                }
            }
        }
        check_inputs(&self.inputs, "input")?;
        for (k, &(input, rate)) in self.pending_input_rates.iter().enumerate() {
            finite(format!("the derivative of input {}", input.name()), rate)?;
            if self.pending_input_rates[..k].iter().any(|(other, _)| *other == input) {
                return Err(StateError::Value {
                    field: format!("the derivative of input {}", input.name()),
                    value: rate,
                    requirement: "is given twice".to_string(),
                });
            }
        }
        let Some(snapshot) = &self.simulation else {
            require(
                same_time(self.last_successful_time, self.start_time),
                "last successful time",
                self.last_successful_time,
                "must equal the start time before the simulation is built",
            )?;
            return Ok(None);
        };
        let mut simulation =
            Simulation::new(self.parameters, self.inputs, self.start_time).map_err(StateError::Parameter)?;
        check_simulation(&self.parameters, snapshot)?;
        // The integrator runs on time since the start, which the simulation carries too.
        require(
            snapshot.state.start_time.to_bits() == self.start_time.to_bits(),
            "the simulation's start time",
            snapshot.state.start_time,
            &format!("must be the instance's start time {} s", self.start_time),
        )?;
        let elapsed = snapshot.state.integrator.time;
        require(elapsed.is_finite() && elapsed >= 0.0, "time since the start", elapsed, "must be finite and >= 0")?;
        simulation.restore(snapshot.state, snapshot.jacobian);
        let time = simulation.time();
        finite("simulation time", time)?;
        require(
            time >= self.start_time,
            "simulation time",
            time,
            &format!("must not precede the start time {} s", self.start_time),
        )?;
        require(
            same_time(time, self.last_successful_time),
            "last successful time",
            self.last_successful_time,
            &format!("must equal the simulation's time {time} s"),
        )?;
        if self.mode == InitializationMode {
            require(
                same_time(time, self.start_time),
                "simulation time",
                time,
                &format!("must be the start time {} s in initialization mode", self.start_time),
            )?;
        }
        if let Some(mark) = snapshot.state.cycle_mark {
            require(
                mark.time >= 0.0 && mark.time <= elapsed,
                "the last cycle boundary's time since the start",
                mark.time,
                "must lie between the start and the simulation's time",
            )?;
        }
        Ok(Some(simulation))
    }
}

/// The simulation's own numbers: finite, and inside the bounds the model keeps.
fn check_simulation(parameters: &Parameters, snapshot: &SimulationSnapshot) -> Result<(), StateError> {
    let state = &snapshot.state;
    let integrator = &state.integrator;
    for (k, value) in integrator.core.iter().enumerate() {
        finite(format!("core state {k}"), *value)?;
    }
    for (k, value) in integrator.quadrature.iter().enumerate() {
        finite(format!("quadrature {k}"), *value)?;
    }
    for (k, value) in state.step_start_quadrature.iter().enumerate() {
        finite(format!("quadrature {k} at the last step's start"), *value)?;
    }
    // The piston's: finite, and off it at rest and centred; on, inside twice its clearance
    // (the asperities hold it well within).
    let piston = &state.piston;
    for (k, value) in piston.core.iter().chain(piston.quadrature.iter()).enumerate() {
        finite(format!("piston state {k}"), *value)?;
    }
    finite("the piston's time", piston.time)?;
    if parameters.piston.secondary_motion == 1.0 {
        require(
            piston.time.to_bits() == state.integrator.time.to_bits(),
            "the piston's time",
            piston.time,
            &format!("must be the rings' {} s: both are integrated over every step", state.integrator.time),
        )?;
        let clearance = parameters.piston.clearance;
        for (k, name) in [(0, "top"), (1, "bottom")] {
            let value = piston.core[k];
            require(
                value.abs() < 2.0 * clearance,
                format!("the skirt's {name}'s lateral displacement"),
                value,
                &format!("must be within twice skirt.clearance = {clearance:e} m"),
            )?;
        }
    } else {
        require(
            piston.core.iter().chain(piston.quadrature.iter()).all(|&v| v == 0.0) && piston.time == 0.0,
            "the piston's state",
            piston.core[0],
            "must be at rest and centred while piston.secondary_motion is 0",
        )?;
    }
    // The integrator's admissible set (PackSystem::admissible) except that a gas mass may
    // be 0: the state built at a crankcase pressure of 0 has empty volumes.
    for (k, &index) in GAS_MASSES.iter().enumerate() {
        require(integrator.core[index] >= 0.0, format!("gas mass {k}"), integrator.core[index], "must be >= 0 kg")?;
    }
    for ring in 0..RING_COUNT {
        let n = ring + 1;
        let film = integrator.core[FILM_GAP[ring]];
        // Above the asperity barrier's bound (`contact.lambda_bound` sigma), which no
        // accepted step crosses: the solver would refuse to step from below it.
        let bound = parameters.contact.lambda_bound * parameters.contact.roughness;
        require(
            film > 0.0 && film > bound,
            format!("ring{n} film thickness"),
            film,
            &format!("must be > 0 m and above contact.lambda_bound x contact.sigma = {bound:e} m"),
        )?;
        let clearance = parameters.rings[ring].groove_clearance;
        let lift = integrator.core[RING_LIFT[ring]];
        require(
            lift > -MAX_FLANK_PENETRATION * clearance && lift < (1.0 + MAX_FLANK_PENETRATION) * clearance,
            format!("ring{n} lift"),
            lift,
            &format!(
                "must lie within its groove clearance {clearance:e} m, give or take {MAX_FLANK_PENETRATION} of it"
            ),
        )?;
        finite(format!("ring{n} lift rate"), integrator.core[RING_LIFT_RATE[ring]])?;
        let twist = state.twist_start[ring];
        let width = parameters.rings[ring].radial_width;
        require(
            twist.is_finite() && (twist - parameters.rings[ring].static_twist).abs() * 0.5 * width <= 2.0 * clearance,
            format!("ring{n} twist start"),
            twist,
            "must tilt the ring's edges by less than twice its groove clearance",
        )?;
        // The counter saw the ring where the solution is (the last accepted step's end, or
        // the start): outside the band, its side is the lift's.
        let counter = &state.traverses[ring];
        let seen = GrooveSide::of(lift, clearance);
        require(
            seen.is_none() || seen == counter.side,
            format!("ring{n} lift"),
            lift,
            &format!(
                "puts the ring {} in its groove, where its traverse counter last saw it {}",
                GrooveSide::describe(seen),
                GrooveSide::describe(counter.side)
            ),
        )?;
        // The thinnest film so far in the cycle is one the film has been at: positive and no
        // thicker than it is now; the last cycle's, 0 before one is complete, likewise finite.
        let thinnest = state.thinnest_films[ring];
        require(
            thinnest > 0.0 && thinnest <= film,
            format!("ring{n}'s thinnest film in the cycle in progress"),
            thinnest,
            &format!("must be > 0 m and at most the film now, {film:e} m"),
        )?;
        let last = state.last_cycle.map_or(0.0, |cycle| cycle.thinnest_films[ring]);
        require(
            last.is_finite() && last >= 0.0 && (state.last_cycle.is_none() || last > 0.0),
            format!("ring{n}'s thinnest film in the last cycle"),
            last,
            "must be finite and > 0 m",
        )?;
        // Each traverse takes an accepted step.
        let steps = integrator.statistics.accepted_steps;
        let last_cycle = state.last_cycle.map_or(0, |cycle| cycle.traverses[ring]);
        for (name, count) in [("in the cycle in progress", counter.count), ("in the last cycle", last_cycle)] {
            require(
                u64::from(count) <= steps,
                format!("ring{n}'s groove traverses {name}"),
                f64::from(count),
                &format!("must not exceed the {steps} accepted steps since the start"),
            )?;
        }
    }
    // Every ring lays at most the film it met, and the liner starts at the supply: no cell
    // is thicker than it.
    let supply = parameters.oil.supply_film;
    for (k, &film) in state.liner.cells().iter().enumerate() {
        require(
            film >= 0.0 && film <= supply,
            format!("the liner's oil film in cell {k}"),
            film,
            &format!("must lie between 0 and oil.supply_film = {supply:e} m"),
        )?;
    }
    require(
        integrator.next_step.is_finite() && integrator.next_step >= 0.0,
        "the solver's next step",
        integrator.next_step,
        "must be finite and >= 0 s",
    )?;
    check_inputs(&state.inputs, "the simulation's input")?;
    for (k, rate) in state.input_rates.iter().enumerate() {
        finite(format!("input derivative {k}"), *rate)?;
    }
    finite("crank angle", state.theta)?;
    require(
        state.previous_crank_speed.is_finite() && state.previous_crank_speed >= 0.0,
        "previous crank speed",
        state.previous_crank_speed,
        "must be finite and >= 0 rad/s",
    )?;
    for (name, value, input) in [
        ("previous cylinder pressure", state.previous_cylinder_pressure, Input::CylinderPressure),
        ("previous crankcase pressure", state.previous_crankcase_pressure, Input::CrankcasePressure),
    ] {
        let (min, max) = input.range();
        require(
            value.is_finite() && (min..=max).contains(&value),
            name,
            value,
            &format!("must be a value of {} in [{min}, {max}]", input.name()),
        )?;
    }
    require(
        state.previous_step.is_finite() && state.previous_step >= 0.0,
        "previous step",
        state.previous_step,
        "must be finite and >= 0 s",
    )?;
    if let Some(mark) = state.cycle_mark {
        for (name, value) in [
            ("time", mark.time),
            ("blow-by", mark.blowby),
            ("blow-back", mark.blowback),
            ("crevice return", mark.crevice_return),
            ("friction work", mark.friction_work),
        ] {
            finite(format!("the last cycle boundary's {name}"), value)?;
        }
    }
    if let Some(cycle) = state.last_cycle {
        for (name, value) in [
            ("blow-by", cycle.blowby),
            ("blow-back", cycle.blowback),
            ("crevice return", cycle.crevice_return),
            ("friction work", cycle.friction_work),
        ] {
            finite(format!("the last cycle's {name}"), value)?;
        }
        // A cycle takes at least 4 pi over the fastest crank speed the input range allows,
        // and no longer than the run so far: outside that, the per-cycle rates (blow-by in
        // L/min) would not be finite numbers a user can trust.
        let shortest = 4.0 * std::f64::consts::PI / crate::cosim::Input::CrankSpeed.range().1;
        require(
            cycle.duration.is_finite()
                && cycle.duration >= shortest * (1.0 - 1e-9)
                && cycle.duration <= state.integrator.time * (1.0 + 1e-9),
            "the last cycle's duration",
            cycle.duration,
            &format!("must lie between {shortest} s (a cycle at the highest crank speed) and the time since the start"),
        )?;
    }
    require(
        state.trapped_mass.is_finite() && state.trapped_mass >= 0.0,
        "trapped mass",
        state.trapped_mass,
        "must be finite and >= 0 kg",
    )?;
    // Each event counter names the next event ahead of the crank angle: the previous one
    // at or behind it, this one at or ahead of it (to the angle within which an event at a
    // step's end counts as reached).
    let slack = 1e-6;
    for (name, offset, next) in [
        ("cycle boundary", 0.0, state.next_cycle_boundary),
        ("inlet valve closing", parameters.engine.inlet_valve_closing, state.next_inlet_valve_closing),
    ] {
        let ahead = offset + next as f64 * FOUR_PI;
        require(
            ahead - FOUR_PI <= state.theta + slack && ahead >= state.theta - slack,
            format!("the index of the next {name}"),
            next as f64,
            &format!("must name the first {name} at or after the crank angle {} rad", state.theta),
        )?;
    }
    check_kept_jacobian("pack's", &snapshot.jacobian.pack)?;
    check_kept_jacobian("piston's", &snapshot.jacobian.piston)?;
    require(
        parameters.piston.secondary_motion == 1.0 || snapshot.jacobian.piston == Default::default(),
        "the piston's kept Jacobian's age",
        snapshot.jacobian.piston.jacobian_age as f64,
        "must be none (never evaluated) while piston.secondary_motion is 0",
    )
}

/// A kept Jacobian's entries are finite and its LU's step is a step.
fn check_kept_jacobian<const NC: usize, const NQ: usize>(
    whose: &str,
    jacobian: &JacobianCache<NC, NQ>,
) -> Result<(), StateError> {
    let linearisation = &jacobian.linearisation;
    let entries = linearisation
        .core_by_core
        .iter()
        .chain(linearisation.quadrature_by_core.iter())
        .chain(linearisation.core_by_time.iter())
        .chain(linearisation.quadrature_by_time.iter());
    for (k, value) in entries.enumerate() {
        finite(format!("the {whose} kept Jacobian entry {k}"), *value)?;
    }
    require(
        // Not -0: the steps it holds are positive, and 0 (none) is written as +0.
        jacobian.lu_step.is_finite() && jacobian.lu_step.is_sign_positive(),
        format!("the {whose} kept LU's step"),
        jacobian.lu_step,
        "must be finite and >= 0 s",
    )?;
    Ok(())
}

/// The state pointers this library handed out and not yet freed, with the instance that
/// allocated each (its [`super::instance::Instance::id`]). A pointer that is not here is
/// refused by every state function instead of being read or freed (a master bug once
/// passed 0x1).
///
/// It is process-wide, not per instance, because an FMU state of one instance may be set
/// into another instance of the same FMU (tests/test_fmu_state.py relies on it); it holds
/// addresses only, never model data, so instances still cannot influence each other's
/// results. Freeing an instance frees the states it allocated that are still here.
static LIVE_STATES: Mutex<Option<HashMap<usize, u64>>> = Mutex::new(None);

fn with_registry<R>(body: impl FnOnce(&mut HashMap<usize, u64>) -> R) -> R {
    // A panic elsewhere while the lock was held leaves the map itself intact.
    let mut guard = LIVE_STATES.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
    body(guard.get_or_insert_with(HashMap::new))
}

/// Hand out a new state owned by instance `owner`.
pub fn allocate(state: FmuState, owner: u64) -> *mut FmuState {
    let pointer = Box::into_raw(Box::new(state));
    with_registry(|live| live.insert(pointer as usize, owner));
    pointer
}

/// Whether `pointer` is a live state this library handed out.
pub fn is_live(pointer: *const FmuState) -> bool {
    with_registry(|live| live.contains_key(&(pointer as usize)))
}

/// Free a live state; `false` (and nothing freed) for a pointer that is not one.
pub fn free(pointer: *mut FmuState) -> bool {
    let known = with_registry(|live| live.remove(&(pointer as usize)).is_some());
    if known {
        // SAFETY: the pointer came from Box::into_raw in `allocate` and was still in the
        // registry, which it has now left: it is freed exactly once.
        drop(unsafe { Box::from_raw(pointer) });
    }
    known
}

/// Free every live state that instance `owner` allocated (at `fmi2FreeInstance`).
pub fn free_all_of(owner: u64) -> usize {
    let pointers: Vec<usize> = with_registry(|live| {
        let mine: Vec<usize> = live.iter().filter(|(_, &o)| o == owner).map(|(&p, _)| p).collect();
        mine.iter().for_each(|p| {
            live.remove(p);
        });
        mine
    });
    for &pointer in &pointers {
        // SAFETY: as in `free`: taken out of the registry under its lock, freed once.
        drop(unsafe { Box::from_raw(pointer as *mut FmuState) });
    }
    pointers.len()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crc32_matches_the_standard_check_value() {
        // The CRC-32 check value of the ASCII digits 1..9 (zlib.crc32(b"123456789")).
        assert_eq!(crc32(b"123456789"), 0xCBF4_3926);
        assert_eq!(crc32(b""), 0);
    }

    #[test]
    // 0x1 is exactly the pointer a master bug passed: not a dangling pointer by accident.
    #[allow(clippy::manual_dangling_ptr)]
    fn a_live_state_is_freed_once_and_an_unknown_pointer_never() {
        let state = FmuState {
            guid: guid().to_string(),
            mode: Mode::Instantiated,
            start_time: 0.0,
            last_successful_time: 0.0,
            parameters: Parameters::default(),
            inputs: Inputs::default(),
            pending_input_rates: Vec::new(),
            simulation: None,
        };
        let pointer = allocate(state, u64::MAX);
        assert!(is_live(pointer));
        assert!(!is_live(1 as *const FmuState));
        assert!(!free(1 as *mut FmuState), "0x1 is not freed");
        assert!(free(pointer));
        assert!(!free(pointer), "a second free of the same pointer is refused");
    }
}
