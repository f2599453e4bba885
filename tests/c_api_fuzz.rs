//! A seeded random test of the C API, called the way a careless or hostile master would:
//! random call orders, random values (NaN, infinities, huge, negative, out of range),
//! random input derivatives and step sizes, FMU states got, set, serialized, corrupted,
//! deserialized and freed, pointers never handed out. Plus targeted attacks on the
//! serialized state: every truncation, bit flips, NaN over every 8-byte word, swapped
//! words, another GUID, the previous format version, every mode.
//!
//! Invariants: no call returns fmi2Fatal (a caught panic); an fmi2OK fmi2GetReal returns
//! finite values; after an fmi2OK fmi2DoStep, fmi2GetReal of every variable is fmi2OK; a
//! refused call (fmi2Error, fmi2Discard) leaves every output as it was; a state the FMU
//! handed out (and its bytes) is accepted back.
//!
//! The generator is a fixed-seed xorshift, so a failure repeats; its sequence and call
//! number are in the report.

#[path = "support/harness.rs"]
mod harness;

use std::ptr::null_mut;

use harness::*;
use ringpack::fmi2::instance::{Instance, Mode};
use ringpack::fmi2::state::{decode, encode, FORMAT_VERSION, MAGIC};
use ringpack::fmi2::types::*;
use ringpack::fmi2::*;
use ringpack::model_description::guid;
use ringpack::variables::{variables, Access, Variable};

/// xorshift64* (Vigna 2016): small, fast, and enough to explore the call space.
struct Random(u64);

impl Random {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn chance(&mut self, p: f64) -> bool {
        self.unit() < p
    }
    fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.below(items.len())]
    }

    /// A value for `variable`: mostly near its start value or inside its range, often at or
    /// past its bounds, sometimes not a number at all.
    fn value(&mut self, variable: &Variable) -> f64 {
        let start = variable.start().unwrap_or(1.0);
        let (min, max) = (variable.min, variable.max);
        match self.below(14) {
            0 => f64::NAN,
            1 => *self.pick(&[f64::INFINITY, f64::NEG_INFINITY]),
            2 => *self.pick(&[1e300, -1e300, 1e-300, -1e-300, f64::MAX, f64::MIN_POSITIVE]),
            3 => -start,
            4 => 0.0,
            5 if min.is_finite() && max.is_finite() => min + (max - min) * self.unit(),
            6 => *self.pick(&[min, max]),
            7 if min.is_finite() => min - (1.0 + min.abs()) * 1e-3,
            8 if max.is_finite() => max + (1.0 + max.abs()) * 1e-3,
            9 if min > 0.0 && max.is_finite() => min * (max / min).powf(self.unit()),
            _ => start * (1.0 + 0.2 * (self.unit() - 0.5)),
        }
    }

    /// An input derivative: realistic, extreme, or not a number.
    fn rate(&mut self) -> f64 {
        let magnitude = *self.pick(&[0.0, 1.0, 1e3, 1e6, 1e9, 1e12, 1e15, 1e300]);
        match self.below(12) {
            0 => f64::NAN,
            1 => f64::INFINITY,
            _ => magnitude * (2.0 * self.unit() - 1.0),
        }
    }
}

/// One crank degree at the start speed (s).
const DEGREE: f64 = std::f64::consts::PI / 180.0 / OMEGA;

struct Fuzzer {
    random: Random,
    calls: usize,
    statuses: [usize; 6],
    steps_ok: usize,
    states_accepted: usize,
    states_refused: usize,
    violations: Vec<String>,
    inputs: Vec<fmi2ValueReference>,
    parameters: Vec<fmi2ValueReference>,
    /// A sequence whose calls are printed (RINGPACK_FUZZ_TRACE=number), to replay a finding.
    trace: Option<usize>,
}

/// Every bogus state pointer the fuzzer passes: none was ever handed out.
const BOGUS: [usize; 3] = [0x1, 0x10, usize::MAX - 7];

impl Fuzzer {
    fn new(seed: u64) -> Self {
        Self {
            random: Random(seed),
            calls: 0,
            statuses: [0; 6],
            steps_ok: 0,
            states_accepted: 0,
            states_refused: 0,
            violations: Vec::new(),
            inputs: references_of(|a| matches!(a, Access::Input(_))),
            parameters: references_of(|a| matches!(a, Access::Parameter(_))),
            trace: std::env::var("RINGPACK_FUZZ_TRACE").ok().and_then(|number| number.parse().ok()),
        }
    }

    fn violation(&mut self, sequence: usize, call: usize, what: String, fmu: &Fmu) {
        let last: Vec<String> = fmu.messages().iter().rev().take(3).map(|m| m.text.clone()).collect();
        self.violations.push(format!("sequence {sequence} call {call}: {what}; last messages {last:?}"));
    }

    fn count(&mut self, status: fmi2Status) -> fmi2Status {
        self.calls += 1;
        self.statuses[status as usize] += 1;
        status
    }

    fn current_time(fmu: &Fmu) -> f64 {
        let mut time = 0.0;
        let status = fmi2GetRealStatus(fmu.c, FMI2_LAST_SUCCESSFUL_TIME, &mut time);
        if status == OK {
            time
        } else {
            0.0
        }
    }

    /// One random call sequence on a fresh instance.
    fn sequence(&mut self, number: usize, length: usize) {
        let fmu = Fmu::new(self.random.chance(0.2));
        let mut live: Vec<fmi2FMUstate> = Vec::new();
        let mut blobs: Vec<Vec<u8>> = Vec::new();
        // Most sequences get through initialization quickly, so that stepping is explored.
        if self.random.chance(0.8) {
            let start = if self.random.chance(0.8) { 0.0 } else { self.random.value(variables().first().unwrap()) };
            self.count(fmi2SetupExperiment(fmu.c, 0, 0.0, start, 0, 0.0));
            self.count(fmi2EnterInitializationMode(fmu.c));
            if self.random.chance(0.9) {
                self.count(fmi2ExitInitializationMode(fmu.c));
            }
        }
        for call in 0..length {
            let before = fmu.get_all();
            let (status, what, must_leave_outputs) = self.call(&fmu, &mut live, &mut blobs, number, call);
            if self.trace == Some(number) {
                println!("  {call}: {what} -> {status:?}");
            }
            if status == FATAL {
                self.violation(number, call, format!("{what} returned fmi2Fatal"), &fmu);
                break;
            }
            let after = fmu.get_all();
            if after.0 == OK && !after.1.iter().all(|v| v.is_finite()) {
                self.violation(number, call, format!("after {what}, fmi2GetReal was OK with non-finite values"), &fmu);
            }
            if what.starts_with("fmi2DoStep") && status == OK {
                self.steps_ok += 1;
                if after.0 != OK {
                    self.violation(
                        number,
                        call,
                        format!("{what} was OK but fmi2GetReal of all variables was not"),
                        &fmu,
                    );
                }
            }
            let refused = status == ERROR || status == DISCARD;
            if refused && must_leave_outputs && before.0 == OK && !(after.0 == OK && same_bits(&before.1, &after.1)) {
                self.violation(number, call, format!("{what} was refused ({status:?}) but changed the outputs"), &fmu);
            }
        }
        for mut state in live {
            let _ = fmi2FreeFMUstate(fmu.c, &mut state);
        }
    }

    /// One random call: its status, a description, whether a refusal must leave the outputs.
    fn call(
        &mut self,
        fmu: &Fmu,
        live: &mut Vec<fmi2FMUstate>,
        blobs: &mut Vec<Vec<u8>>,
        sequence: usize,
        call: usize,
    ) -> (fmi2Status, String, bool) {
        let choice = self.random.below(100);
        let c = fmu.c;
        match choice {
            0..=34 => {
                // A step: mostly from the instance's time with a sensible length.
                let time = Self::current_time(fmu);
                let point = match self.random.below(20) {
                    0 => f64::NAN,
                    1 => f64::INFINITY,
                    2 => time + 1e-3,
                    3 => time * (1.0 + 1e-13),
                    _ => time,
                };
                let degrees = *self.random.pick(&[0.25, 1.0, 1.0, 1.0, 3.0, 10.0, 45.0]);
                // A whole cycle in one step is rare: it costs as much as 720 small ones.
                let step = match self.random.below(200) {
                    0..=4 => 0.0,
                    5..=9 => -DEGREE,
                    10..=14 => f64::NAN,
                    15..=19 => f64::INFINITY,
                    20..=24 => 1e-9,
                    25 => 720.0 * DEGREE,
                    _ => degrees * DEGREE,
                };
                let status = self.count(fmi2DoStep(c, point, step, 1));
                (status, format!("fmi2DoStep({point}, {step})"), true)
            }
            35..=49 => {
                // Inputs, one or several at once.
                let count = 1 + self.random.below(3);
                let references: Vec<_> = (0..count).map(|_| *self.random.pick(&self.inputs)).collect();
                let values: Vec<f64> = references.iter().map(|&k| self.random.value(variable(k))).collect();
                let status = self.count(fmi2SetReal(c, references.as_ptr(), count, values.as_ptr()));
                (status, format!("fmi2SetReal(inputs {references:?} = {values:?})"), true)
            }
            50..=57 => {
                let reference = *self.random.pick(&self.parameters);
                let value = self.random.value(variable(reference));
                let status = self.count(fmi2SetReal(c, &reference, 1, &value));
                let name = &variable(reference).name;
                (status, format!("fmi2SetReal({name} = {value})"), true)
            }
            58..=65 => {
                let reference = *self.random.pick(&self.inputs);
                let order = if self.random.chance(0.9) { 1 } else { *self.random.pick(&[0, 2, -1]) };
                let rate = self.random.rate();
                let status = self.count(fmi2SetRealInputDerivatives(c, &reference, 1, &order, &rate));
                let name = &variable(reference).name;
                (status, format!("fmi2SetRealInputDerivatives({name}, order {order}, {rate})"), true)
            }
            66..=71 => {
                // Get a state: new, or over one of ours, or over a pointer never handed out.
                let mut state: fmi2FMUstate = match self.random.below(6) {
                    0 if !live.is_empty() => *self.random.pick(live),
                    1 => *self.random.pick(&BOGUS) as fmi2FMUstate,
                    _ => null_mut(),
                };
                let was = state;
                let status = self.count(fmi2GetFMUstate(c, &mut state));
                if BOGUS.contains(&(was as usize)) && status != ERROR {
                    self.violation(sequence, call, format!("fmi2GetFMUstate over {was:p} was {status:?}"), fmu);
                }
                if status == OK && was.is_null() {
                    live.push(state);
                }
                (status, "fmi2GetFMUstate".to_string(), true)
            }
            72..=77 => {
                let state = if live.is_empty() || self.random.chance(0.15) {
                    *self.random.pick(&BOGUS) as fmi2FMUstate
                } else {
                    *self.random.pick(live)
                };
                let mode_allows = Self::current_mode_allows_set_state(fmu);
                let status = self.count(fmi2SetFMUstate(c, state));
                let bogus = BOGUS.contains(&(state as usize));
                if bogus && status != ERROR {
                    self.violation(sequence, call, format!("fmi2SetFMUstate({state:p}) was {status:?}"), fmu);
                }
                if !bogus && mode_allows && status != OK {
                    self.violation(
                        sequence,
                        call,
                        "a state the FMU handed out was refused by fmi2SetFMUstate".into(),
                        fmu,
                    );
                }
                (status, format!("fmi2SetFMUstate({state:p})"), true)
            }
            78..=81 => {
                let bogus = live.is_empty() || self.random.chance(0.2);
                let mut state = if bogus {
                    *self.random.pick(&BOGUS) as fmi2FMUstate
                } else {
                    live.swap_remove(self.random.below(live.len()))
                };
                let status = self.count(fmi2FreeFMUstate(c, &mut state));
                let expected = if bogus { ERROR } else { OK };
                if status != expected {
                    self.violation(sequence, call, format!("fmi2FreeFMUstate (bogus: {bogus}) was {status:?}"), fmu);
                }
                (status, "fmi2FreeFMUstate".to_string(), true)
            }
            82..=86 => {
                if live.is_empty() {
                    return (OK, "nothing to serialize".to_string(), true);
                }
                let state = *self.random.pick(live);
                let mut size = 0;
                self.count(fmi2SerializedFMUstateSize(c, state, &mut size));
                let mut bytes = vec![0u8; size];
                let status = self.count(fmi2SerializeFMUstate(c, state, bytes.as_mut_ptr() as *mut fmi2Byte, size));
                if status != OK {
                    self.violation(sequence, call, "serializing a live state failed".into(), fmu);
                } else {
                    blobs.push(bytes);
                }
                (status, "fmi2SerializeFMUstate".to_string(), true)
            }
            87..=92 => {
                if blobs.is_empty() {
                    return (OK, "nothing to deserialize".to_string(), true);
                }
                let mut bytes = self.random.pick(blobs).clone();
                let corrupt = self.random.chance(0.6);
                if corrupt {
                    match self.random.below(4) {
                        0 => {
                            let bit = self.random.below(bytes.len() * 8);
                            bytes[bit / 8] ^= 1 << (bit % 8);
                        }
                        1 => {
                            let length = self.random.below(bytes.len());
                            bytes.truncate(length);
                        }
                        _ => {
                            let at = HEADER + self.random.below(bytes.len() - HEADER - 8);
                            bytes[at..at + 8].copy_from_slice(
                                &self.random.pick(&[f64::NAN, f64::INFINITY, -1.0, 1e300, 0.0]).to_le_bytes(),
                            );
                        }
                    }
                    if bytes.len() > HEADER && self.random.chance(0.7) {
                        repair_checksum(&mut bytes);
                    }
                }
                let mut state: fmi2FMUstate = null_mut();
                let status =
                    self.count(fmi2DeSerializeFMUstate(c, bytes.as_ptr() as *const fmi2Byte, bytes.len(), &mut state));
                if status == OK {
                    self.states_accepted += 1;
                    live.push(state);
                    // An accepted state is set at once half the time: what is accepted must run.
                    if self.random.chance(0.5) {
                        self.count(fmi2SetFMUstate(c, state));
                    }
                } else {
                    self.states_refused += 1;
                    if !corrupt {
                        self.violation(sequence, call, "the FMU's own serialized state was refused".into(), fmu);
                    }
                }
                (status, format!("fmi2DeSerializeFMUstate(corrupt: {corrupt})"), true)
            }
            93 => (self.count(fmi2Terminate(c)), "fmi2Terminate".to_string(), true),
            94 => (self.count(fmi2Reset(c)), "fmi2Reset".to_string(), false),
            95 => {
                let tolerance = *self.random.pick(&[1e-3, 1e-5, 0.5, 0.2, 1e-11, f64::NAN, -1.0]);
                let start = *self.random.pick(&[0.0, 1.0, -5.0, 1e12, 1e300, f64::NAN, f64::INFINITY]);
                let status = {
                    let defined = self.random.chance(0.5) as i32;
                    self.count(fmi2SetupExperiment(c, defined, tolerance, start, 0, 0.0))
                };
                (status, format!("fmi2SetupExperiment(tol {tolerance}, start {start})"), true)
            }
            96 => (self.count(fmi2EnterInitializationMode(c)), "fmi2EnterInitializationMode".into(), true),
            97 => (self.count(fmi2ExitInitializationMode(c)), "fmi2ExitInitializationMode".into(), false),
            98 => {
                let mut terminated = 0;
                let status = self.count(fmi2GetBooleanStatus(c, FMI2_TERMINATED, &mut terminated));
                (status, "fmi2GetBooleanStatus".into(), true)
            }
            _ => {
                let (status, values) = fmu.get_all();
                self.count(status);
                if status == OK && !values.iter().all(|v| v.is_finite()) {
                    self.violation(sequence, call, "fmi2GetReal OK with non-finite values".into(), fmu);
                }
                (status, "fmi2GetReal(all)".into(), true)
            }
        }
    }

    /// fmi2SetFMUstate is allowed in every mode but Fatal.
    fn current_mode_allows_set_state(fmu: &Fmu) -> bool {
        // SAFETY: the component is a live Instance of this library (a test may look in).
        unsafe { &*(fmu.c as *const Instance) }.mode != Mode::Fatal
    }
}

#[test]
fn random_call_sequences_keep_every_invariant() {
    let started = std::time::Instant::now();
    let mut fuzzer = Fuzzer::new(0x5EED_2026_0012_0001);
    let sequences = 800;
    for number in 0..sequences {
        let length = 10 + fuzzer.random.below(40);
        fuzzer.sequence(number, length);
    }
    println!(
        "{sequences} sequences, {} calls in {:.1} s: statuses OK {} Warning {} Discard {} Error {} Fatal {}; \
         {} accepted steps; deserialized states {} accepted, {} refused; {} violations",
        fuzzer.calls,
        started.elapsed().as_secs_f64(),
        fuzzer.statuses[0],
        fuzzer.statuses[1],
        fuzzer.statuses[2],
        fuzzer.statuses[3],
        fuzzer.statuses[4],
        fuzzer.steps_ok,
        fuzzer.states_accepted,
        fuzzer.states_refused,
        fuzzer.violations.len()
    );
    for violation in fuzzer.violations.iter().take(20) {
        println!("{violation}");
    }
    assert!(fuzzer.steps_ok > 500, "the sequences must step, or they explore nothing");
    assert!(fuzzer.violations.is_empty(), "{} violations (first above)", fuzzer.violations.len());
}

// --------------------------------------------------------------------------------------
// Targeted attacks on the serialized state

/// A running instance 100 degrees in, with a cycle boundary behind it and one ahead, and
/// the bytes of its state.
fn running() -> (Fmu, Vec<u8>) {
    let fmu = Fmu::initialised();
    assert_eq!(fmu.set("p_cyl", 3e6), OK);
    for _ in 0..100 {
        assert_eq!(fmu.step(DEGREE), OK);
    }
    let bytes = fmu.snapshot();
    (fmu, bytes)
}

/// After restoring `bytes` was accepted, the instance must run cleanly: steps are OK with
/// finite outputs, or refused; never fmi2Fatal.
fn runs_cleanly(fmu: &Fmu) -> Result<(), String> {
    for k in 0..3 {
        let status = fmu.step(DEGREE);
        match status {
            OK => {
                let (read, values) = fmu.get_all();
                if read != OK || !values.iter().all(|v| v.is_finite()) {
                    return Err(format!("step {k} OK, then fmi2GetReal {read:?}: {:?}", fmu.texts_at_least(ERROR)));
                }
            }
            FATAL => return Err(format!("step {k} fmi2Fatal: {:?}", fmu.texts_at_least(ERROR))),
            _ => return Ok(()),
        }
    }
    Ok(())
}

/// Outputs of a fresh instance that restores `bytes` and steps 20 degrees.
fn continuation(bytes: &[u8]) -> Vec<f64> {
    let fmu = Fmu::new(false);
    assert_eq!(fmu.restore(bytes), OK);
    for _ in 0..20 {
        assert_eq!(fmu.step(DEGREE), OK);
    }
    fmu.get_all().1
}

#[test]
fn every_truncation_of_a_serialized_state_is_refused_and_changes_nothing() {
    let (fmu, bytes) = running();
    let expected = continuation(&bytes);
    for length in 0..bytes.len() {
        let (status, state) = fmu.deserialize(&bytes[..length]);
        assert_eq!(status, ERROR, "{length} of {} bytes", bytes.len());
        assert!(state.is_null());
    }
    // One more byte than the header announces is refused too.
    let mut longer = bytes.clone();
    longer.push(0);
    assert_eq!(fmu.deserialize(&longer).0, ERROR);
    let messages = fmu.texts_at_least(ERROR);
    assert_eq!(messages.len(), bytes.len() + 1, "one message per refusal");
    assert!(messages.iter().any(|m| m.contains("truncated")), "{:?}", &messages[..3]);
    // Nothing of it reached the instance: it goes on as a copy of its state does.
    for _ in 0..20 {
        assert_eq!(fmu.step(DEGREE), OK);
    }
    assert!(same_bits(&fmu.get_all().1, &expected));
}

#[test]
fn bit_flips_are_refused_by_the_checksum() {
    let (fmu, bytes) = running();
    let mut random = Random(7);
    for _ in 0..400 {
        let mut flipped = bytes.clone();
        let bit = HEADER * 8 + random.below((bytes.len() - HEADER) * 8);
        flipped[bit / 8] ^= 1 << (bit % 8);
        assert_eq!(fmu.deserialize(&flipped).0, ERROR, "bit {bit}");
    }
    assert!(fmu.texts_at_least(ERROR).iter().all(|m| m.contains("checksum")));
}

#[test]
fn bit_flips_behind_a_repaired_checksum_are_refused_or_run_cleanly() {
    let (_, bytes) = running();
    let mut random = Random(11);
    let (mut accepted, mut refused) = (0, 0);
    for _ in 0..300 {
        let mut flipped = bytes.clone();
        let bit = HEADER * 8 + random.below((bytes.len() - HEADER) * 8);
        flipped[bit / 8] ^= 1 << (bit % 8);
        repair_checksum(&mut flipped);
        let fmu = Fmu::new(false);
        match fmu.restore(&flipped) {
            OK => {
                accepted += 1;
                runs_cleanly(&fmu).unwrap_or_else(|e| panic!("bit {bit}: {e}"));
            }
            ERROR => refused += 1,
            status => panic!("bit {bit}: {status:?}"),
        }
    }
    println!("bit flips behind a repaired checksum: {accepted} accepted (and ran cleanly), {refused} refused");
    assert!(refused > 0);
}

#[test]
fn nan_over_each_8_byte_word_is_refused_or_runs_cleanly() {
    // The payload is not 8-byte aligned (varints, tags and the GUID come first), so the
    // word grid is laid at each of the 8 byte offsets: at one of them it covers every
    // float of the kept Jacobian (285 in a row) exactly, elsewhere a word straddles two
    // floats and only changes their low and high bytes, which may be accepted if what it
    // makes is in range. One instance takes every restore: a refused one must leave it
    // unchanged, an accepted one replaces all of it.
    let (_, bytes) = running();
    let fmu = Fmu::new(false);
    let words = (bytes.len() - HEADER) / 8 - 1;
    let mut most_refused = 0;
    for alignment in 0..8 {
        let (mut accepted, mut refused) = (0, 0);
        for word in 0..words {
            let at = HEADER + alignment + 8 * word;
            let mut poisoned = bytes.clone();
            poisoned[at..at + 8].copy_from_slice(&f64::NAN.to_le_bytes());
            repair_checksum(&mut poisoned);
            match fmu.restore(&poisoned) {
                OK => {
                    accepted += 1;
                    let status = fmu.step(DEGREE);
                    assert_ne!(status, FATAL, "alignment {alignment} word {word}");
                    if status == OK {
                        let (read, values) = fmu.get_all();
                        assert!(
                            read == OK && values.iter().all(|v| v.is_finite()),
                            "alignment {alignment} word {word}"
                        );
                    }
                }
                ERROR => refused += 1,
                status => panic!("alignment {alignment} word {word}: {status:?}"),
            }
        }
        println!("NaN over {words} words at byte offset {alignment}: {accepted} accepted (and ran cleanly), {refused} refused");
        most_refused = most_refused.max(refused);
    }
    let jacobian_floats = 14 * 14 + 5 * 14 + 14 + 5;
    assert!(most_refused >= jacobian_floats, "{most_refused} refused at the best alignment");
}

#[test]
fn swapped_words_are_refused_or_run_cleanly() {
    let (_, bytes) = running();
    let mut random = Random(13);
    let words = (bytes.len() - HEADER) / 8;
    let (mut accepted, mut refused) = (0, 0);
    for _ in 0..200 {
        let (a, b) = (random.below(words), random.below(words));
        let mut swapped = bytes.clone();
        for k in 0..8 {
            swapped.swap(HEADER + 8 * a + k, HEADER + 8 * b + k);
        }
        repair_checksum(&mut swapped);
        let fmu = Fmu::new(false);
        match fmu.restore(&swapped) {
            OK => {
                accepted += 1;
                runs_cleanly(&fmu).unwrap_or_else(|e| panic!("words {a} and {b}: {e}"));
            }
            ERROR => refused += 1,
            status => panic!("words {a} and {b}: {status:?}"),
        }
    }
    println!("swapped 8-byte words: {accepted} accepted (and ran cleanly), {refused} refused");
}

#[test]
fn a_state_of_another_model_is_refused() {
    let (fmu, bytes) = running();
    let mut state = decode(&bytes).unwrap();
    state.guid = "{00000000-0000-0000-0000-000000000000}".to_string();
    fmu.clear();
    assert_eq!(fmu.deserialize(&encode(&state)).0, ERROR);
    let messages = fmu.texts_at_least(ERROR);
    assert!(messages[0].contains("different model description"), "{messages:?}");
}

#[test]
fn a_state_of_the_previous_format_version_is_refused_with_a_message() {
    // Version 4's layout: magic, version, GUID length and GUID, then the fields.
    let (fmu, bytes) = running();
    let mut old = MAGIC.to_vec();
    old.extend_from_slice(&4u32.to_le_bytes());
    old.extend_from_slice(&(guid().len() as u32).to_le_bytes());
    old.extend_from_slice(guid().as_bytes());
    old.extend_from_slice(&bytes[HEADER..]);
    fmu.clear();
    assert_eq!(fmu.deserialize(&old).0, ERROR);
    let message = &fmu.texts_at_least(ERROR)[0];
    assert!(message.contains("version 4") && message.contains(&format!("version {FORMAT_VERSION}")), "{message}");
}

#[test]
fn states_of_format_versions_5_to_14_are_refused_with_a_message() {
    // Versions 5 to 14 share this one's header: only their payloads differ (5 lacked the
    // rings' traverse counters, 6 the land clearances and the face-leak masses, 7 the
    // thinnest films, 8 the liner's oil film and the starved inlet's parameters, 9 the
    // approach squeeze share, 10 the flank layers' sealing, 11 the bore's distortion, 12 the
    // piston's secondary motion, 13 the piston integrator's kept Jacobian, 14 the held inputs'
    // extrapolation), so
    // the version word is what tells them apart before the payload is read.
    assert_eq!(FORMAT_VERSION, 15);
    for old in [5u32, 6, 7, 8, 9, 10, 11, 12, 13, 14] {
        let (fmu, mut bytes) = running();
        bytes[8..12].copy_from_slice(&old.to_le_bytes());
        fmu.clear();
        assert_eq!(fmu.deserialize(&bytes).0, ERROR);
        let message = &fmu.texts_at_least(ERROR)[0];
        assert!(message.contains(&format!("version {old}")) && message.contains("version 15"), "{message}");
        assert!(message.contains("take the state again with this FMU"), "{message}");
    }
}

#[test]
fn a_state_whose_liner_film_is_thicker_than_the_supply_or_negative_is_refused_by_cell() {
    // The rings lay at most the film they meet and the liner starts at the supply, so a
    // cell beyond it (or below 0, or NaN) is a corrupt state: refused, naming the cell.
    let (fmu, bytes) = running();
    let state = decode(&bytes).unwrap();
    for (cell, film) in [(17usize, 1.0), (200, -1e-9), (3, f64::NAN)] {
        let mut altered = state.clone();
        altered.simulation.as_mut().unwrap().state.liner.cells_mut()[cell] = film;
        fmu.clear();
        assert_eq!(fmu.deserialize(&encode(&altered)).0, ERROR);
        let message = &fmu.texts_at_least(ERROR)[0];
        assert!(message.contains(&format!("liner's oil film in cell {cell}")), "{message}");
        // The instance goes on from where it was.
        assert_eq!(runs_cleanly(&fmu), Ok(()));
    }
    // The untouched state restores.
    assert_eq!(fmu.deserialize(&encode(&state)).0, OK);
}

#[test]
fn a_state_whose_film_lies_below_the_asperity_bound_is_refused_by_ring() {
    // No accepted step crosses the barrier's bound (`contact.lambda_bound` sigma, 0.25 um at
    // the defaults), and the solver refuses to step from below it: such a state is corrupt,
    // refused naming the ring, and the instance goes on.
    let (fmu, bytes) = running();
    let state = decode(&bytes).unwrap();
    for (ring, film) in [(0usize, 0.2e-6), (1, 0.25e-6)] {
        let mut altered = state.clone();
        altered.simulation.as_mut().unwrap().state.integrator.core[ringpack::model::pack::FILM_GAP[ring]] = film;
        fmu.clear();
        assert_eq!(fmu.deserialize(&encode(&altered)).0, ERROR);
        let message = &fmu.texts_at_least(ERROR)[0];
        assert!(message.contains(&format!("ring{} film thickness", ring + 1)), "{message}");
        assert!(message.contains("contact.lambda_bound"), "{message}");
        assert_eq!(runs_cleanly(&fmu), Ok(()));
    }
    assert_eq!(fmu.deserialize(&encode(&state)).0, OK);
}

#[test]
fn every_mode_written_into_a_state_is_refused_or_runs_cleanly() {
    let (_, bytes) = running();
    let state = decode(&bytes).unwrap();
    use Mode::*;
    for mode in [Instantiated, InitializationMode, StepComplete, StepFailed, Terminated, Error, Fatal] {
        for simulation in [state.simulation, None] {
            let mut altered = state.clone();
            altered.mode = mode;
            altered.simulation = simulation;
            let fmu = Fmu::new(false);
            let status = fmu.restore(&encode(&altered));
            assert_ne!(status, FATAL);
            if status == OK {
                runs_cleanly(&fmu).unwrap_or_else(|e| panic!("{mode:?}: {e}"));
                assert_eq!(fmi2Reset(fmu.c), OK, "{mode:?}: reset after a restored state");
            } else {
                let message = &fmu.texts_at_least(ERROR)[0];
                assert!(
                    message.contains("mode") || message.contains("time") || message.contains("fatal"),
                    "{mode:?}: {message}"
                );
            }
        }
    }
}

#[test]
fn extreme_accepted_inputs_leave_every_output_finite() {
    // Each input at the edges of what fmi2SetReal accepts, with and without large
    // derivatives: whatever step is OK must leave every output finite.
    let inputs = references_of(|a| matches!(a, Access::Input(_)));
    let mut random = Random(17);
    let mut oks = 0;
    for round in 0..20 {
        let fmu = Fmu::initialised();
        for _ in 0..15 {
            let reference = *random.pick(&inputs);
            let variable = variable(reference);
            let value = random.value(variable);
            fmi2SetReal(fmu.c, &reference, 1, &value);
            if random.chance(0.3) {
                let rate = random.rate();
                fmi2SetRealInputDerivatives(fmu.c, &reference, 1, &1, &rate);
            }
            let status = fmu.step(*random.pick(&[1.0, 5.0]) * DEGREE);
            assert_ne!(status, FATAL, "round {round}");
            if status == OK {
                oks += 1;
                let (read, values) = fmu.get_all();
                assert!(
                    read == OK && values.iter().all(|v| v.is_finite()),
                    "round {round}: {} = {value} then an OK step, then fmi2GetReal {read:?}: {:?}",
                    variable.name,
                    fmu.texts_at_least(ERROR)
                );
            }
        }
    }
    println!("extreme inputs: {oks} OK steps, all outputs finite");
}

#[test]
fn a_state_whose_piston_disagrees_with_its_switch_or_its_clock_is_refused() {
    // Off, the piston is at rest and centred at time 0; on, it is integrated over every step
    // with the rings, to the same time, within twice its clearance. A state that says
    // otherwise is corrupt: refused, naming what is wrong, and the instance goes on.
    let (fmu, bytes) = running();
    let state = decode(&bytes).unwrap();
    let mut moved = state.clone();
    moved.simulation.as_mut().unwrap().state.piston.core[0] = 1e-6;
    fmu.clear();
    assert_eq!(fmu.deserialize(&encode(&moved)).0, ERROR);
    assert!(fmu.texts_at_least(ERROR)[0].contains("at rest and centred"), "{:?}", fmu.texts_at_least(ERROR));
    assert_eq!(fmu.deserialize(&encode(&state)).0, OK);
    // Off, the piston's integrator has never taken a Jacobian: one in the state is foreign.
    let mut evaluated = state.clone();
    evaluated.simulation.as_mut().unwrap().jacobian.piston.jacobian_age = 0;
    fmu.clear();
    assert_eq!(fmu.deserialize(&encode(&evaluated)).0, ERROR);
    assert!(fmu.texts_at_least(ERROR)[0].contains("piston's kept Jacobian"), "{:?}", fmu.texts_at_least(ERROR));
    assert_eq!(fmu.deserialize(&encode(&state)).0, OK);

    let on = Fmu::new(false);
    assert_eq!(fmi2SetupExperiment(on.c, 0, 0.0, 0.0, 0, 0.0), OK);
    assert_eq!(fmi2EnterInitializationMode(on.c), OK);
    assert_eq!(on.set("piston.secondary_motion", 1.0), OK);
    assert_eq!(fmi2ExitInitializationMode(on.c), OK);
    assert_eq!(on.set("p_cyl", 3e6), OK);
    for _ in 0..20 {
        assert_eq!(on.step(DEGREE), OK);
    }
    let state = decode(&on.snapshot()).unwrap();
    for (change, words) in [
        (&|s: &mut ringpack::cosim::simulation::SimulationState| s.piston.time *= 0.5, "the piston's time"),
        (&|s: &mut ringpack::cosim::simulation::SimulationState| s.piston.core[1] = 1e-3, "twice skirt.clearance"),
    ] as [(&dyn Fn(&mut ringpack::cosim::simulation::SimulationState), &str); 2]
    {
        let mut altered = state.clone();
        change(&mut altered.simulation.as_mut().unwrap().state);
        on.clear();
        assert_eq!(on.deserialize(&encode(&altered)).0, ERROR);
        assert!(on.texts_at_least(ERROR)[0].contains(words), "{:?}", on.texts_at_least(ERROR));
        assert_eq!(on.step(DEGREE), OK);
    }
    // On, its kept Jacobian travels with the state and must be finite.
    let mut poisoned = state.clone();
    poisoned.simulation.as_mut().unwrap().jacobian.piston.linearisation.core_by_core[(2, 0)] = f64::NAN;
    on.clear();
    assert_eq!(on.deserialize(&encode(&poisoned)).0, ERROR);
    assert!(on.texts_at_least(ERROR)[0].contains("piston's kept Jacobian entry"), "{:?}", on.texts_at_least(ERROR));
    assert_eq!(on.deserialize(&encode(&state)).0, OK);
}
