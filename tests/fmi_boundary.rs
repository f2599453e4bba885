//! The C boundary exercised from Rust, the way a C master calls it: pointers, NULLs,
//! statuses, call order, bad input, state copies and threads.

use std::ffi::CString;
use std::ptr::{null, null_mut};

use ringpack::fmi2::types::*;
use ringpack::fmi2::*;
use ringpack::model_description::guid;
use ringpack::reference::PressureTrace;
use ringpack::variables::value_reference;

const OK: fmi2Status = fmi2Status::fmi2OK;
const ERROR: fmi2Status = fmi2Status::fmi2Error;
const OMEGA: f64 = 3600.0 * std::f64::consts::PI / 30.0;

fn callbacks() -> fmi2CallbackFunctions {
    fmi2CallbackFunctions {
        logger: None,
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: null_mut(),
    }
}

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
