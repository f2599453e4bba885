//! The C boundary exercised from Rust, the way a C master calls it: pointers, NULLs,
//! statuses, call order, bad input, state copies and threads.

use std::ffi::CString;
use std::ptr::{null, null_mut};

use ringpack::fmi2::types::*;
use ringpack::fmi2::*;
use ringpack::model_description::guid;
use ringpack::reference::PressureTrace;
use ringpack::variables::value_reference;

#[path = "support/harness.rs"]
mod harness;

use harness::callbacks;

const OK: fmi2Status = fmi2Status::fmi2OK;
const ERROR: fmi2Status = fmi2Status::fmi2Error;
const OMEGA: f64 = 3600.0 * std::f64::consts::PI / 30.0;

fn vr(name: &str) -> fmi2ValueReference {
    value_reference(name).unwrap_or_else(|| panic!("{name}"))
}

fn instantiate() -> fmi2Component {
    let name = CString::new("test").unwrap();
    let id = CString::new(guid()).unwrap();
    let functions = callbacks();
    let component = fmi2Instantiate(name.as_ptr(), FMI2_CO_SIMULATION, id.as_ptr(), null(), &functions, 0, 0);
    assert!(!component.is_null());
    component
}

fn initialised() -> fmi2Component {
    let c = instantiate();
    assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
    assert_eq!(fmi2EnterInitializationMode(c), OK);
    assert_eq!(fmi2ExitInitializationMode(c), OK);
    c
}

fn get(c: fmi2Component, name: &str) -> f64 {
    let mut value = f64::NAN;
    assert_eq!(fmi2GetReal(c, &vr(name), 1, &mut value), OK, "get {name}");
    value
}

/// Run `steps` 1-degree steps of the reference case, returning land2.p after each.
fn run(c: fmi2Component, start_step: usize, steps: usize) -> Vec<f64> {
    let trace = PressureTrace::reference().unwrap();
    let h = 1f64.to_radians() / OMEGA;
    (start_step..start_step + steps)
        .map(|k| {
            let t = k as f64 * h;
            let p = trace.pressure(OMEGA * t);
            assert_eq!(fmi2SetReal(c, &vr("p_cyl"), 1, &p), OK);
            assert_eq!(fmi2DoStep(c, t, h, 1), OK);
            get(c, "land2.p")
        })
        .collect()
}

#[test]
fn instantiate_refuses_wrong_guid_type_and_missing_callbacks() {
    let name = CString::new("x").unwrap();
    let wrong = CString::new("{00000000-0000-0000-0000-000000000000}").unwrap();
    let right = CString::new(guid()).unwrap();
    let functions = callbacks();
    assert!(fmi2Instantiate(name.as_ptr(), FMI2_CO_SIMULATION, wrong.as_ptr(), null(), &functions, 0, 0).is_null());
    assert!(fmi2Instantiate(name.as_ptr(), FMI2_MODEL_EXCHANGE, right.as_ptr(), null(), &functions, 0, 0).is_null());
    assert!(fmi2Instantiate(name.as_ptr(), FMI2_CO_SIMULATION, right.as_ptr(), null(), null(), 0, 0).is_null());
    assert!(fmi2Instantiate(null(), FMI2_CO_SIMULATION, right.as_ptr(), null(), &functions, 0, 0).is_null());
    fmi2FreeInstance(null_mut());
}

#[test]
fn null_pointers_are_refused_not_dereferenced() {
    let c = initialised();
    let mut value = 0.0;
    assert_eq!(fmi2GetReal(c, null(), 1, &mut value), ERROR);
    assert_eq!(fmi2GetReal(c, &vr("land2.p"), 1, null_mut()), ERROR);
    assert_eq!(fmi2SetReal(c, null(), 2, null()), ERROR);
    assert_eq!(fmi2GetReal(c, null(), 0, null_mut()), OK, "nothing requested, nothing read");
    assert_eq!(fmi2GetReal(null_mut(), &vr("land2.p"), 1, &mut value), ERROR);
    assert_eq!(fmi2DoStep(null_mut(), 0.0, 1e-5, 1), ERROR);
    assert_eq!(fmi2GetFMUstate(c, null_mut()), ERROR);
    assert_eq!(fmi2SetFMUstate(c, null_mut()), ERROR);
    fmi2FreeInstance(c);
}

#[test]
fn calls_in_the_wrong_state_are_refused() {
    let c = instantiate();
    let mut value = 0.0;
    assert_eq!(fmi2DoStep(c, 0.0, 1e-5, 1), ERROR, "doStep before initialization");
    assert_eq!(fmi2GetReal(c, &vr("land2.p"), 1, &mut value), ERROR, "getReal before initialization mode");
    assert_eq!(fmi2ExitInitializationMode(c), ERROR, "exit before enter");
    assert_eq!(fmi2EnterInitializationMode(c), OK);
    assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), ERROR, "setup after enter");
    assert_eq!(fmi2ExitInitializationMode(c), OK);
    assert_eq!(fmi2Terminate(c), OK);
    assert_eq!(fmi2DoStep(c, 0.0, 1e-5, 1), ERROR, "doStep after terminate");
    assert_eq!(fmi2Reset(c), OK);
    assert_eq!(fmi2EnterInitializationMode(c), OK, "reset returns to instantiated");
    fmi2FreeInstance(c);
}

#[test]
fn out_of_range_parameter_is_refused_at_exit_and_can_be_corrected() {
    let c = instantiate();
    assert_eq!(fmi2EnterInitializationMode(c), OK);
    let bad = -1e-4;
    assert_eq!(fmi2SetReal(c, &vr("ring1.end_gap"), 1, &bad), OK, "accepted until exit");
    assert_eq!(fmi2ExitInitializationMode(c), ERROR);
    let good = 0.3e-3;
    assert_eq!(fmi2SetReal(c, &vr("ring1.end_gap"), 1, &good), OK);
    assert_eq!(fmi2ExitInitializationMode(c), OK);
    assert_eq!(get(c, "ring1.end_gap"), good);
    // Fixed after initialization.
    assert_eq!(fmi2SetReal(c, &vr("ring1.end_gap"), 1, &good), ERROR);
    fmi2FreeInstance(c);
}

#[test]
fn bad_inputs_are_refused_and_lose_nothing() {
    let reference = initialised();
    let reference_run = run(reference, 0, 200);
    let c = initialised();
    let first = run(c, 0, 100);
    assert_eq!(first, reference_run[..100]);
    for (name, value) in [
        ("p_cyl", f64::NAN),
        ("p_cyl", f64::INFINITY),
        ("p_cyl", -1.0),
        ("p_crankcase", -5.0),
        ("omega", -1.0),
        ("T_liner", f64::NEG_INFINITY),
    ] {
        assert_eq!(fmi2SetReal(c, &vr(name), 1, &value), ERROR, "{name} = {value}");
    }
    // A batch with one bad value changes nothing, not even the good ones.
    let names = [vr("p_crankcase"), vr("omega")];
    let values = [2e5, f64::NAN];
    assert_eq!(fmi2SetReal(c, names.as_ptr(), 2, values.as_ptr()), ERROR);
    assert_eq!(get(c, "p_crankcase"), 1.013e5);
    let unknown = 999_999;
    let value = 1.0;
    assert_eq!(fmi2SetReal(c, &unknown, 1, &value), ERROR);
    assert_eq!(fmi2SetReal(c, &vr("land2.p"), 1, &value), ERROR, "outputs cannot be set");
    let order = 2;
    assert_eq!(fmi2SetRealInputDerivatives(c, &vr("p_cyl"), 1, &order, &value), ERROR);
    let h = 1f64.to_radians() / OMEGA;
    assert_eq!(fmi2DoStep(c, 100.0 * h, 0.0, 1), ERROR, "zero step");
    assert_eq!(fmi2DoStep(c, 100.0 * h, -h, 1), ERROR, "negative step");
    assert_eq!(fmi2DoStep(c, 50.0 * h, h, 1), ERROR, "wrong communication point");
    let rest = run(c, 100, 100);
    assert_eq!(rest, reference_run[100..], "the refused calls left no trace");
    fmi2FreeInstance(c);
    fmi2FreeInstance(reference);
}

#[test]
fn state_copy_and_serialized_state_continue_bit_identically() {
    let c = initialised();
    run(c, 0, 300);
    let mut state: fmi2FMUstate = null_mut();
    assert_eq!(fmi2GetFMUstate(c, &mut state), OK);
    let mut size = 0;
    assert_eq!(fmi2SerializedFMUstateSize(c, state, &mut size), OK);
    let mut bytes = vec![0 as fmi2Byte; size];
    assert_eq!(fmi2SerializeFMUstate(c, state, bytes.as_mut_ptr(), size), OK);
    assert_eq!(fmi2SerializeFMUstate(c, state, bytes.as_mut_ptr(), size - 1), ERROR, "wrong size");
    let continued = run(c, 300, 300);
    assert_eq!(fmi2SetFMUstate(c, state), OK);
    assert_eq!(run(c, 300, 300), continued, "restored state repeats bit for bit");

    // A fresh instance from the serialized bytes.
    let other = instantiate();
    let mut restored: fmi2FMUstate = null_mut();
    assert_eq!(fmi2DeSerializeFMUstate(other, bytes.as_ptr(), size, &mut restored), OK);
    assert_eq!(fmi2SetFMUstate(other, restored), OK);
    assert_eq!(run(other, 300, 300), continued, "deserialized state repeats bit for bit");
    // Corrupt bytes are refused.
    let mut broken = bytes.clone();
    broken[0] ^= 0x55;
    let mut rejected: fmi2FMUstate = null_mut();
    assert_eq!(fmi2DeSerializeFMUstate(other, broken.as_ptr(), size, &mut rejected), ERROR);
    assert!(rejected.is_null());
    assert_eq!(fmi2DeSerializeFMUstate(other, bytes.as_ptr(), size - 8, &mut rejected), ERROR, "truncated");
    assert_eq!(fmi2FreeFMUstate(c, &mut state), OK);
    assert!(state.is_null());
    assert_eq!(fmi2FreeFMUstate(other, &mut restored), OK);
    fmi2FreeInstance(c);
    fmi2FreeInstance(other);
}

#[test]
fn reset_returns_to_start_values() {
    let c = initialised();
    let first = run(c, 0, 200);
    assert_eq!(fmi2Reset(c), OK);
    assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
    assert_eq!(fmi2EnterInitializationMode(c), OK);
    assert_eq!(get(c, "blowby.mass"), 0.0);
    assert_eq!(fmi2ExitInitializationMode(c), OK);
    assert_eq!(run(c, 0, 200), first);
    fmi2FreeInstance(c);
}

#[test]
fn instances_on_two_threads_do_not_interfere() {
    let single = {
        let c = initialised();
        let result = run(c, 0, 720);
        fmi2FreeInstance(c);
        result
    };
    let handles: Vec<_> = (0..2)
        .map(|_| {
            std::thread::spawn(|| {
                let c = initialised() as usize;
                let result = run(c as fmi2Component, 0, 720);
                fmi2FreeInstance(c as fmi2Component);
                result
            })
        })
        .collect();
    for handle in handles {
        assert_eq!(handle.join().unwrap(), single);
    }
}

#[test]
fn functions_that_do_not_apply_say_so() {
    let c = initialised();
    let mut real = 0.0;
    let mut status = OK;
    let mut boolean = 1;
    assert_eq!(fmi2GetDirectionalDerivative(c, null(), 0, null(), 0, null(), null_mut()), ERROR);
    assert_eq!(fmi2GetRealOutputDerivatives(c, null(), 0, null(), null_mut()), ERROR);
    assert_eq!(fmi2CancelStep(c), ERROR);
    assert_eq!(fmi2GetStatus(c, FMI2_DO_STEP_STATUS, &mut status), ERROR);
    assert_eq!(fmi2GetRealStatus(c, FMI2_LAST_SUCCESSFUL_TIME, &mut real), OK);
    assert_eq!(real, 0.0);
    assert_eq!(fmi2GetBooleanStatus(c, FMI2_TERMINATED, &mut boolean), OK);
    assert_eq!(boolean, 0);
    let reference = 0;
    let mut integer = 0;
    assert_eq!(fmi2GetInteger(c, &reference, 1, &mut integer), ERROR);
    assert_eq!(fmi2GetInteger(c, null(), 0, null_mut()), OK);
    let version = unsafe { std::ffi::CStr::from_ptr(fmi2GetVersion()) };
    assert_eq!(version.to_str().unwrap(), "2.0");
    fmi2FreeInstance(c);
}

// --------------------------------------------------------------------------------------
// Regression tests of issue 12 (validated FMU states, refusals at the boundary); the
// seeded random test of the C API is tests/c_api_fuzz.rs.

use harness::{repair_checksum, same_bits, Fmu};
use ringpack::fmi2::instance::{Instance, Mode};
use ringpack::fmi2::state::{decode, encode, FmuState};

/// The outputs after `steps` more 1-degree steps of the reference case from `start`.
fn continue_reference(c: fmi2Component, start: usize, steps: usize) -> Vec<f64> {
    run(c, start, steps);
    let references = harness::all_references();
    let mut values = vec![f64::NAN; references.len()];
    assert_eq!(fmi2GetReal(c, references.as_ptr(), references.len(), values.as_mut_ptr()), OK);
    values
}

/// An instance 120 degrees into the reference case and the bytes of its state there.
fn reference_at_120() -> (Fmu, Vec<u8>) {
    let fmu = Fmu::initialised();
    run(fmu.c, 0, 120);
    let bytes = fmu.snapshot();
    (fmu, bytes)
}

/// `bytes` decoded, changed by `change`, encoded again (a valid checksum).
fn altered(bytes: &[u8], change: impl FnOnce(&mut FmuState)) -> Vec<u8> {
    let mut state = decode(bytes).expect("the FMU's own bytes decode");
    change(&mut state);
    encode(&state)
}

/// Refused by both restore paths with a message containing `expected`, and the instance
/// goes on exactly as an untouched one.
fn refused_without_a_trace(bytes: &[u8], expected: &str) {
    let (fmu, _) = reference_at_120();
    let untouched = Fmu::initialised();
    run(untouched.c, 0, 120);
    fmu.clear();
    let (status, state) = fmu.deserialize(bytes);
    assert_eq!(status, ERROR);
    assert!(state.is_null());
    let messages = fmu.texts_at_least(ERROR);
    assert!(messages.len() == 1 && messages[0].contains(expected), "{messages:?}, expected {expected:?}");
    // fmi2SetFMUstate runs the same validate() on a state it is given.
    let decoded = decode(bytes).expect("these bytes decode; validate() refuses them");
    // SAFETY: the component is a live Instance of this library.
    let instance = unsafe { &mut *(fmu.c as *mut Instance) };
    let refusal = instance.restore_state(&decoded).expect_err("refused by fmi2SetFMUstate's path too");
    assert!(refusal.message.contains(expected), "{}", refusal.message);
    assert!(same_bits(&continue_reference(fmu.c, 120, 60), &continue_reference(untouched.c, 120, 60)));
}

#[test]
fn a_restored_state_with_nan_groove_clearance_is_refused() {
    let (_, bytes) = reference_at_120();
    for ring in 0..3 {
        let poisoned = altered(&bytes, |s| s.parameters.rings[ring].groove_clearance = f64::NAN);
        refused_without_a_trace(&poisoned, &format!("ring{}.groove_clearance", ring + 1));
    }
}

#[test]
fn a_restored_state_with_an_out_of_range_parameter_is_refused() {
    // It was accepted with only the consistency check; every later step was Discard.
    let (_, bytes) = reference_at_120();
    let poisoned = altered(&bytes, |s| s.parameters.rings[0].axial_height = -0.002);
    refused_without_a_trace(&poisoned, "ring1.axial_height");
}

#[test]
fn a_serialized_state_with_its_mode_altered_is_refused() {
    // Mode StepComplete without a simulation made the next fmi2DoStep panic (fmi2Fatal)
    // and fmi2Reset fail.
    let fmu = Fmu::new(false);
    assert_eq!(fmi2SetupExperiment(fmu.c, 0, 0.0, 0.0, 0, 0.0), OK);
    assert_eq!(fmi2EnterInitializationMode(fmu.c), OK);
    let initialising = fmu.snapshot();
    assert!(decode(&initialising).unwrap().simulation.is_none(), "no simulation built yet");
    let step_complete = altered(&initialising, |s| s.mode = Mode::StepComplete);
    refused_without_a_trace(&step_complete, "needs a simulation");
    let (_, running) = reference_at_120();
    refused_without_a_trace(&altered(&running, |s| s.mode = Mode::Instantiated), "before any simulation");
    refused_without_a_trace(&altered(&running, |s| s.mode = Mode::Fatal), "fatal");
    refused_without_a_trace(&altered(&running, |s| s.mode = Mode::InitializationMode), "initialization mode");
}

#[test]
fn a_restored_state_holding_an_impossible_simulation_is_refused() {
    use ringpack::model::pack::{FILM_GAP, GAS_MASSES, RING_LIFT};
    let (_, bytes) = reference_at_120();
    type Change = Box<dyn Fn(&mut FmuState)>;
    let cases: Vec<(Change, &str)> = vec![
        (Box::new(|s| s.simulation.as_mut().unwrap().state.integrator.core[GAS_MASSES[1]] = -1e-9), "gas mass 1"),
        (Box::new(|s| s.simulation.as_mut().unwrap().state.integrator.core[FILM_GAP[0]] = 0.0), "ring1 film"),
        (Box::new(|s| s.simulation.as_mut().unwrap().state.integrator.core[RING_LIFT[2]] = 1e-3), "ring3 lift"),
        (Box::new(|s| s.simulation.as_mut().unwrap().state.integrator.quadrature[1] = f64::INFINITY), "quadrature 1"),
        (Box::new(|s| s.simulation.as_mut().unwrap().state.theta = f64::NAN), "crank angle"),
        (Box::new(|s| s.simulation.as_mut().unwrap().state.next_cycle_boundary += 1), "next cycle boundary"),
        (Box::new(|s| s.simulation.as_mut().unwrap().state.next_inlet_valve_closing -= 1), "inlet valve closing"),
        (Box::new(|s| s.simulation.as_mut().unwrap().state.trapped_mass = -1.0), "trapped mass"),
        (Box::new(|s| s.simulation.as_mut().unwrap().state.twist_start[0] = 1.0), "ring1 twist start"),
        (
            Box::new(|s| s.simulation.as_mut().unwrap().state.previous_cylinder_pressure = -1.0),
            "previous cylinder pressure",
        ),
        (
            Box::new(|s| s.simulation.as_mut().unwrap().state.previous_crankcase_pressure = f64::NAN),
            "previous crankcase pressure",
        ),
        (Box::new(|s| s.simulation.as_mut().unwrap().state.inputs.liner_temperature = 100.0), "T_liner"),
        (
            Box::new(|s| s.simulation.as_mut().unwrap().jacobian.pack.linearisation.core_by_core[(3, 4)] = f64::NAN),
            "Jacobian",
        ),
        (Box::new(|s| s.inputs.crank_speed = -1.0), "omega"),
        (Box::new(|s| s.start_time = 1.0), "start time"),
        (Box::new(|s| s.last_successful_time += 1.0), "last successful time"),
        (Box::new(|s| s.start_time = 1e12), "start time"),
    ];
    for (change, expected) in cases {
        refused_without_a_trace(&altered(&bytes, change), expected);
    }
}

#[test]
fn a_state_with_a_changed_payload_byte_is_refused_by_its_checksum() {
    let (_, bytes) = reference_at_120();
    let mut flipped = bytes.clone();
    *flipped.last_mut().unwrap() ^= 0x10;
    refused_without_a_trace_bytes_only(&flipped, "checksum");
    // With the checksum repaired, the change reaches validate(): here the last float (the
    // kept LU's step) turned negative.
    let mut negative = bytes.clone();
    *negative.last_mut().unwrap() ^= 0x80;
    repair_checksum(&mut negative);
    refused_without_a_trace(&negative, "kept LU's step");
}

/// As [`refused_without_a_trace`] for bytes that do not decode.
fn refused_without_a_trace_bytes_only(bytes: &[u8], expected: &str) {
    let (fmu, _) = reference_at_120();
    fmu.clear();
    assert_eq!(fmu.deserialize(bytes).0, ERROR);
    assert!(fmu.texts_at_least(ERROR)[0].contains(expected), "{:?}", fmu.texts_at_least(ERROR));
    let untouched = Fmu::initialised();
    run(untouched.c, 0, 120);
    assert!(same_bits(&continue_reference(fmu.c, 120, 60), &continue_reference(untouched.c, 120, 60)));
}

#[test]
fn a_nan_or_infinite_communication_point_is_refused() {
    let (fmu, _) = reference_at_120();
    let untouched = Fmu::initialised();
    run(untouched.c, 0, 120);
    let h = 1f64.to_radians() / OMEGA;
    for point in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        fmu.clear();
        assert_eq!(fmi2DoStep(fmu.c, point, h, 1), ERROR, "{point}");
        let message = &fmu.texts_at_least(ERROR)[0];
        assert!(message.contains("currentCommunicationPoint"), "{message}");
    }
    assert!(same_bits(&continue_reference(fmu.c, 120, 30), &continue_reference(untouched.c, 120, 30)));
}

#[test]
fn a_tolerance_outside_the_solver_range_is_refused_at_setup_experiment() {
    for tolerance in [0.5, 0.2, 1e-11, f64::NAN, -1e-3] {
        let fmu = Fmu::new(false);
        assert_eq!(fmi2SetupExperiment(fmu.c, 1, tolerance, 0.0, 0, 0.0), ERROR, "{tolerance}");
        let message = &fmu.texts_at_least(ERROR)[0];
        assert!(message.contains("solver.relative_tolerance") && message.contains("range"), "{message}");
        // Still instantiated: a good call goes on.
        assert_eq!(fmi2SetupExperiment(fmu.c, 1, 1e-4, 0.0, 0, 0.0), OK);
        assert_eq!(fmi2EnterInitializationMode(fmu.c), OK);
        assert_eq!(fmi2ExitInitializationMode(fmu.c), OK);
        assert_eq!(fmu.get("solver.relative_tolerance"), 1e-4);
    }
}

#[test]
fn a_start_time_beyond_1e9_s_is_refused_at_setup_experiment() {
    for start in [1e12, 1e300, -1e10, f64::NAN, f64::INFINITY] {
        let fmu = Fmu::new(false);
        assert_eq!(fmi2SetupExperiment(fmu.c, 0, 0.0, start, 0, 0.0), ERROR, "{start}");
        assert!(fmu.texts_at_least(ERROR)[0].contains("1e9"), "{:?}", fmu.texts_at_least(ERROR));
    }
    let fmu = Fmu::new(false);
    assert_eq!(fmi2SetupExperiment(fmu.c, 0, 0.0, 1e6, 0, 0.0), OK);
}

#[test]
fn state_pointers_never_handed_out_are_refused() {
    let (fmu, _) = reference_at_120();
    let bogus = 0x1 as fmi2FMUstate;
    let mut size = 0;
    let mut bytes = [0 as fmi2Byte; 16];
    fmu.clear();
    assert_eq!(fmi2SetFMUstate(fmu.c, bogus), ERROR);
    assert_eq!(fmi2SerializedFMUstateSize(fmu.c, bogus, &mut size), ERROR);
    assert_eq!(fmi2SerializeFMUstate(fmu.c, bogus, bytes.as_mut_ptr(), 16), ERROR);
    let mut pointer = bogus;
    assert_eq!(fmi2GetFMUstate(fmu.c, &mut pointer), ERROR, "no state is written over 0x1");
    assert_eq!(fmi2FreeFMUstate(fmu.c, &mut pointer), ERROR);
    assert_eq!(pointer, bogus, "a refused free leaves the master's pointer alone");
    assert_eq!(fmu.texts_at_least(ERROR).len(), 5);
    assert!(fmu.texts_at_least(ERROR).iter().all(|m| m.contains("0x1")));
    // A freed state is refused, not freed twice.
    let mut state = fmu.get_state();
    let freed = state;
    assert_eq!(fmi2FreeFMUstate(fmu.c, &mut state), OK);
    let mut again = freed;
    assert_eq!(fmi2FreeFMUstate(fmu.c, &mut again), ERROR);
    assert_eq!(fmi2SetFMUstate(fmu.c, freed), ERROR);
    // A state outlives neither its instance: freed with it, refused after.
    let other = Fmu::initialised();
    let orphan = {
        let owner = Fmu::initialised();
        owner.get_state()
    };
    assert_eq!(fmi2SetFMUstate(other.c, orphan), ERROR);
    // While its instance lives, another instance may use it.
    let shared = fmu.get_state();
    assert_eq!(fmi2SetFMUstate(other.c, shared), OK);
}

#[test]
fn the_cycle_completed_message_gives_the_boundary_time() {
    let fmu = Fmu::new(true);
    assert_eq!(fmi2SetupExperiment(fmu.c, 0, 0.0, 0.0, 0, 0.0), OK);
    assert_eq!(fmi2EnterInitializationMode(fmu.c), OK);
    assert_eq!(fmi2ExitInitializationMode(fmu.c), OK);
    // 7-degree steps: the 720-degree boundaries (1440, 2160 deg) fall inside steps.
    let h = 7f64.to_radians() / OMEGA;
    for _ in 0..320 {
        assert_eq!(fmu.step(h), OK);
    }
    let times: Vec<f64> = fmu
        .messages()
        .iter()
        .filter(|m| m.text.starts_with("cycle completed at t = "))
        .map(|m| m.text["cycle completed at t = ".len()..].split(' ').next().unwrap().parse().unwrap())
        .collect();
    assert!(times.len() >= 2, "{times:?}");
    let period = 4.0 * std::f64::consts::PI / OMEGA;
    for (k, time) in times.iter().enumerate() {
        // The boundaries lie at whole periods of 720 degrees from t = 0 (firing TDC).
        let boundary = (time / period).round() * period;
        assert!((time - boundary).abs() < 1e-6, "message {k}: t = {time} s, boundary {boundary} s");
        let step_end = (boundary / h).ceil() * h;
        assert!((step_end - boundary).abs() > 1e-5, "the step's end {step_end} s would be told apart");
    }
}

#[test]
fn input_derivatives_that_ramp_an_input_out_of_range_are_refused() {
    // Accepted before, they drove the inputs out of range inside an OK step (T_liner to
    // -33 K, omega to 46 672 rad/s, p_cyl to 4.6e10 Pa), and the outputs went NaN.
    let h = 1f64.to_radians() / OMEGA;
    // A deceleration that would stop the crank within the step, hidden by clipping the
    // end speed at 0, turned it backwards by 54 rad (found by tests/c_api_fuzz.rs).
    for (name, rate, expected) in
        [("T_liner", -1e7, "T_liner"), ("omega", 1e9, "omega"), ("p_cyl", 1e15, "p_cyl"), ("omega", -1e7, "omega")]
    {
        let (fmu, _) = reference_at_120();
        let untouched = Fmu::initialised();
        run(untouched.c, 0, 120);
        assert_eq!(fmi2SetRealInputDerivatives(fmu.c, &vr(name), 1, &1, &rate), OK);
        let before = fmu.get_all().1;
        fmu.clear();
        assert_eq!(fmi2DoStep(fmu.c, 120.0 * h, h, 1), ERROR, "{name}");
        let message = &fmu.texts_at_least(ERROR)[0];
        assert!(message.contains(expected) && message.contains("derivative"), "{message}");
        assert!(same_bits(&fmu.get_all().1, &before), "{name}: the refused step left the outputs");
        // The derivative holds until a step takes it; taken back, the run goes on as before
        // (a derivative of 0 given to both: a given one, even 0, replaces the held inputs'
        // extrapolation for its step).
        assert_eq!(fmi2SetRealInputDerivatives(fmu.c, &vr(name), 1, &1, &0.0), OK);
        assert_eq!(fmi2SetRealInputDerivatives(untouched.c, &vr(name), 1, &1, &0.0), OK);
        assert!(same_bits(&continue_reference(fmu.c, 120, 30), &continue_reference(untouched.c, 120, 30)));
    }
}

#[test]
fn a_vanishing_cylinder_pressure_leaves_every_output_finite() {
    // A cylinder pressure of 1e-310 Pa (in range) at inlet valve closing gave a subnormal
    // trapped mass, and blowby.fraction overflowed to -inf at the next cycle boundary: an
    // OK step whose fmi2GetReal failed (issue 12, fuzzer finding 8).
    let fmu = Fmu::initialised();
    assert_eq!(fmu.set("p_cyl", 1e-310), OK);
    let h = 10f64.to_radians() / OMEGA;
    for k in 0..150 {
        assert_eq!(fmu.step(h), OK);
        let (status, values) = fmu.get_all();
        assert!(status == OK && values.iter().all(|v| v.is_finite()), "step {k}: {:?}", fmu.texts_at_least(ERROR));
    }
}

#[test]
fn a_restored_state_with_a_subnormal_cycle_duration_is_refused() {
    // Found by test_nan_over_payload_words (NaN over the words before it turned the last
    // cycle's duration into 2.5e-307 s): accepted, and blowby.Vdot then read inf.
    let fmu = Fmu::initialised();
    run(fmu.c, 0, 800);
    let bytes = fmu.snapshot();
    for duration in [2.5e-307, 1e-6, -1.0, 1e3] {
        let poisoned = altered(&bytes, |s| {
            let simulation = s.simulation.as_mut().expect("a simulation after 800 steps");
            simulation.state.last_cycle.as_mut().expect("a completed cycle").duration = duration;
        });
        refused_without_a_trace(&poisoned, "the last cycle's duration");
    }
}

#[test]
fn a_subnormal_crankcase_pressure_leaves_every_output_finite() {
    // Found by test_nan_over_payload_words: a NaN over part of a word turned p_crankcase
    // into a subnormal number, inside its range [0, 1e7] Pa, and blowby.Vdot read inf. The
    // same value set through fmi2SetReal did the same.
    let fmu = Fmu::initialised();
    run(fmu.c, 0, 800);
    let tiny = 1e-310;
    assert_eq!(fmi2SetReal(fmu.c, &vr("p_crankcase"), 1, &tiny), OK);
    let references: Vec<fmi2ValueReference> =
        ringpack::variables::variables().iter().map(|v| v.value_reference).collect();
    let mut values = vec![f64::NAN; references.len()];
    assert_eq!(fmi2GetReal(fmu.c, references.as_ptr(), references.len(), values.as_mut_ptr()), OK);
    assert!(values.iter().all(|v| v.is_finite()));
    assert_eq!(get(fmu.c, "blowby.Vdot"), 0.0);
}

#[test]
fn a_parameter_the_model_cannot_be_built_with_reads_back_in_initialization_mode() {
    // Found by the dispatch test of tests/model_description.rs: with solver.order = 2.01 set
    // (checked only at exit), every fmi2GetReal failed, the parameter's own included,
    // because reading built the simulation first.
    let fmu = Fmu::new(false);
    assert_eq!(fmi2SetupExperiment(fmu.c, 0, 0.0, 0.0, 0, 0.0), OK);
    assert_eq!(fmi2EnterInitializationMode(fmu.c), OK);
    let order = 2.01;
    assert_eq!(fmi2SetReal(fmu.c, &vr("solver.order"), 1, &order), OK);
    assert_eq!(get(fmu.c, "solver.order"), order);
    assert_eq!(get(fmu.c, "p_cyl"), 1.013e5);
    let mut value = 0.0;
    fmu.clear();
    assert_eq!(fmi2GetReal(fmu.c, &vr("land2.p"), 1, &mut value), ERROR);
    let messages = fmu.texts_at_least(ERROR);
    assert!(
        messages.iter().any(|m| m.contains("outputs cannot be evaluated yet") && m.contains("solver.order")),
        "{messages:?}"
    );
    assert_eq!(fmi2ExitInitializationMode(fmu.c), ERROR);
    let order = 2.0;
    assert_eq!(fmi2SetReal(fmu.c, &vr("solver.order"), 1, &order), OK);
    assert_eq!(fmi2ExitInitializationMode(fmu.c), OK);
    assert!(get(fmu.c, "land2.p") > 0.0);
}

#[test]
fn terminate_logs_the_solvers_work_as_the_rlib_counts_it() {
    // The same run through the C functions (held p_cyl, as libcosim and ecospy drive it)
    // and through the rlib: fmi2Terminate's logEvents message gives the rlib's counts.
    let trace = PressureTrace::reference().unwrap();
    let omega = 3600.0 * std::f64::consts::PI / 30.0;
    let step = 1f64.to_radians() / omega;
    let fmu = harness::Fmu::new(false);
    let events = CString::new("logEvents").unwrap();
    assert_eq!(fmi2SetDebugLogging(fmu.c, 1, 1, &events.as_ptr()), OK);
    assert_eq!(fmi2SetupExperiment(fmu.c, 0, 0.0, 0.0, 0, 0.0), OK);
    assert_eq!(fmi2EnterInitializationMode(fmu.c), OK);
    assert_eq!(fmi2SetReal(fmu.c, &harness::vr("omega"), 1, &omega), OK);
    assert_eq!(fmi2ExitInitializationMode(fmu.c), OK);
    let inputs = ringpack::cosim::Inputs { crank_speed: omega, ..ringpack::cosim::Inputs::default() };
    let mut simulation = ringpack::cosim::Simulation::new(ringpack::cosim::Parameters::default(), inputs, 0.0).unwrap();
    for k in 0..720 {
        let pressure = trace.pressure(k as f64 * 1f64.to_radians());
        assert_eq!(fmi2SetReal(fmu.c, &harness::vr("p_cyl"), 1, &pressure), OK);
        assert_eq!(fmi2DoStep(fmu.c, k as f64 * step, step, 1), OK);
        simulation.set_input(ringpack::cosim::Input::CylinderPressure, pressure).unwrap();
        simulation.do_step(k as f64 * step, step).unwrap();
    }
    fmu.clear();
    assert_eq!(fmi2Terminate(fmu.c), OK);
    let s = simulation.statistics();
    let expected = format!(
        "the rings' solver took {} accepted and {} rejected steps, {} right-hand sides, {} Jacobians and {} LU \
         factorisations",
        s.accepted_steps, s.rejected_steps, s.rhs_evaluations, s.jacobian_evaluations, s.lu_factorisations
    );
    let messages = fmu.messages();
    assert!(messages.iter().any(|m| m.category == "logEvents" && m.text.ends_with(&expected)), "{messages:?}");
    // Every communication step is at least one solver step, each with two right-hand sides.
    assert!(s.accepted_steps >= 720 && s.rhs_evaluations >= 2 * s.accepted_steps, "{s:?}");
}
