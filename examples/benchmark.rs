//! Speed of the reference case (SK-MDF300, 3600 rpm, full load) at 1-degree communication
//! steps: real-time factor (simulated engine time / wall time, median of repeated runs),
//! the solver's work per cycle, its accuracy against a tight-tolerance run of the first
//! cycle, and the cost of a bare `fmi2DoStep` through the C boundary.
//!
//! Run: `cargo run --release --example benchmark [-- --cycles N --runs N --rtol X
//! --order 2|3 --jacobian-age N --reuse-error X --lu-ratio R --step-degrees D
//! name=value ...]` (`--step-degrees`: the communication step in crank degrees, 1 by
//! default; 720 / D steps a cycle; `name=value` sets a model parameter by its FMU name,
//! for the run and its accuracy reference alike). A benchmark, not a test: the figures
//! depend on the machine and its load.
//!
//! Then the same trace through the exported C functions as masters drive them, at 0.25, 1
//! and 5-degree steps: with held inputs (`fmi2SetReal` only, as libcosim, ecospy and
//! fmpy's `simulate_fmu` do) and interpolated ones (`fmi2SetRealInputDerivatives` too):
//! the real-time factor of each (medians of `--runs` alternating runs), their ratio, and
//! the solver's work per cycle, which `fmi2Terminate` logs under `logEvents`; and at 1
//! degree with every output read after each step (one `fmi2GetReal`), against the same
//! runs without.

#[path = "support/cli.rs"]
mod cli;

use std::cell::RefCell;
use std::ffi::{c_char, c_void, CStr, CString};
use std::time::Instant;

use ringpack::cosim::{Inputs, Parameters, Simulation};
use ringpack::fmi2::types::*;
use ringpack::fmi2::*;
use ringpack::model_description::guid;
use ringpack::reference::PressureTrace;
use ringpack::variables::{value_reference, variables, Causality};

const OMEGA: f64 = 3600.0 * std::f64::consts::PI / 30.0;

fn one_degree() -> f64 {
    1f64.to_radians() / OMEGA
}

/// Per-cycle blow-by (kg) and, for the first cycle, land pressures at every degree.
struct Run {
    blowby: Vec<f64>,
    first_cycle_land2: Vec<f64>,
    first_cycle_land3: Vec<f64>,
    /// The piston's lateral displacement at the pin and its tilt at every degree of the
    /// first cycle, where its secondary motion is on.
    first_cycle_piston: Vec<(f64, f64)>,
    simulation: Simulation,
}

fn run(parameters: Parameters, trace: &PressureTrace, cycles: usize, step_degrees: f64) -> Run {
    let steps_per_cycle = (720.0 / step_degrees).round() as usize;
    let (angle, step) = (step_degrees.to_radians(), step_degrees * one_degree());
    let inputs = Inputs { crank_speed: OMEGA, ..Inputs::default() };
    let mut simulation = Simulation::new(parameters, inputs, 0.0).expect("valid parameters");
    let mut blowby = Vec::new();
    let (mut first_cycle_land2, mut first_cycle_land3, mut first_cycle_piston) = (Vec::new(), Vec::new(), Vec::new());
    for cycle in 0..cycles {
        for _ in 0..steps_per_cycle {
            trace.set_ramp(&mut simulation, angle, step).unwrap();
            simulation.do_step(simulation.time(), step).unwrap_or_else(|e| panic!("cycle {cycle}: {e}"));
            if cycle == 0 {
                let evaluation = simulation.evaluate();
                first_cycle_land2.push(evaluation.pressures[1]);
                first_cycle_land3.push(evaluation.pressures[3]);
                if let Some((position, _)) = simulation.piston_motion() {
                    first_cycle_piston.push((position.pin, position.tilt));
                }
            }
        }
        blowby.push(simulation.state.last_cycle.map_or(0.0, |c| c.blowby));
    }
    Run { blowby, first_cycle_land2, first_cycle_land3, first_cycle_piston, simulation }
}

fn median(mut values: Vec<f64>) -> f64 {
    values.sort_by(f64::total_cmp);
    values[values.len() / 2]
}

fn max_deviation(ours: &[f64], reference: &[f64]) -> f64 {
    let peak = reference.iter().cloned().fold(0.0, f64::max);
    ours.iter().zip(reference).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max) / peak
}

/// Median wall time (ns) of one 1-degree `fmi2DoStep` at a quiet point of the cycle
/// (gas exchange, rings at rest: one internal step) and of `fmi2GetReal` of every output.
fn bare_call_costs() -> (f64, f64, f64) {
    let name = CString::new("benchmark").unwrap();
    let id = CString::new(guid()).unwrap();
    let callbacks = fmi2CallbackFunctions::none();
    let c = fmi2Instantiate(name.as_ptr(), FMI2_CO_SIMULATION, id.as_ptr(), std::ptr::null(), &callbacks, 0, 0);
    assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), fmi2Status::fmi2OK);
    assert_eq!(fmi2EnterInitializationMode(c), fmi2Status::fmi2OK);
    let omega_reference = value_reference("omega").unwrap();
    assert_eq!(fmi2SetReal(c, &omega_reference, 1, &OMEGA), fmi2Status::fmi2OK);
    assert_eq!(fmi2ExitInitializationMode(c), fmi2Status::fmi2OK);
    let outputs: Vec<u32> =
        (0..variables().len() as u32).filter(|&k| variables()[k as usize].causality() == Causality::Output).collect();
    let mut values = vec![0.0; outputs.len()];
    let h = one_degree();
    let p_cyl = value_reference("p_cyl").unwrap();
    let mut time = 0.0;
    // Settle for four cycles at a constant 1 bar so the rings rest.
    for _ in 0..4 * 720 {
        assert_eq!(fmi2SetReal(c, &p_cyl, 1, &1.013e5), fmi2Status::fmi2OK);
        assert_eq!(fmi2DoStep(c, time, h, 1), fmi2Status::fmi2OK);
        time += h;
    }
    let (mut step_times, mut get_times, mut set_times) = (Vec::new(), Vec::new(), Vec::new());
    for _ in 0..2000 {
        let started = Instant::now();
        fmi2SetReal(c, &p_cyl, 1, &1.013e5);
        set_times.push(started.elapsed().as_nanos() as f64);
        let started = Instant::now();
        assert_eq!(fmi2DoStep(c, time, h, 1), fmi2Status::fmi2OK);
        step_times.push(started.elapsed().as_nanos() as f64);
        time += h;
        let started = Instant::now();
        fmi2GetReal(c, outputs.as_ptr(), outputs.len(), values.as_mut_ptr());
        get_times.push(started.elapsed().as_nanos() as f64);
    }
    fmi2FreeInstance(c);
    (median(step_times), median(get_times), median(set_times))
}

/// The messages an instance logged (its logger's environment).
#[derive(Default)]
struct Log(RefCell<Vec<String>>);

/// The logger as the FMU calls it, `logger(env, name, status, category, "%s", text)`: stable
/// Rust cannot define a C-variadic function, so this takes the one argument the FMU passes
/// after the format (on x86-64 System V a variadic call with six integer-class arguments
/// uses the registers of a plain call; `tests/support/harness.rs` does the same).
unsafe extern "C" fn record(
    environment: *mut c_void,
    _instance: *const c_char,
    _status: fmi2Status,
    _category: *const c_char,
    _format: *const c_char,
    text: *const c_char,
) {
    let log = unsafe { &*(environment as *const Log) };
    log.0.borrow_mut().push(unsafe { CStr::from_ptr(text) }.to_string_lossy().into_owned());
}

/// Wall time (s) of `cycles` cycles of the reference trace through the C functions at
/// `step_degrees`, held or interpolated, with every output read after each step
/// (`read_outputs`: one `fmi2GetReal`, as fmpy's `simulate_fmu` and libcosim read them) or
/// none, and the solver's work as `fmi2Terminate` logs it (accepted, rejected, right-hand
/// sides, Jacobians, LU factorisations).
fn through_c_functions(
    trace: &PressureTrace,
    cycles: usize,
    step_degrees: f64,
    held: bool,
    read_outputs: bool,
) -> (f64, [u64; 5]) {
    type Plain =
        unsafe extern "C" fn(*mut c_void, *const c_char, fmi2Status, *const c_char, *const c_char, *const c_char);
    let log = Box::<Log>::default();
    let callbacks = fmi2CallbackFunctions {
        // SAFETY: see `record`; the two function types differ only in the variadic tail.
        logger: Some(unsafe { std::mem::transmute::<Plain, _>(record as Plain) }),
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: &*log as *const Log as *mut c_void,
    };
    let name = CString::new("benchmark").unwrap();
    let id = CString::new(guid()).unwrap();
    let c = fmi2Instantiate(name.as_ptr(), FMI2_CO_SIMULATION, id.as_ptr(), std::ptr::null(), &callbacks, 0, 0);
    let events = CString::new("logEvents").unwrap();
    assert_eq!(fmi2SetDebugLogging(c, 1, 1, &events.as_ptr()), fmi2Status::fmi2OK);
    assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), fmi2Status::fmi2OK);
    assert_eq!(fmi2EnterInitializationMode(c), fmi2Status::fmi2OK);
    let omega_reference = value_reference("omega").unwrap();
    assert_eq!(fmi2SetReal(c, &omega_reference, 1, &OMEGA), fmi2Status::fmi2OK);
    assert_eq!(fmi2ExitInitializationMode(c), fmi2Status::fmi2OK);
    let p_cyl = value_reference("p_cyl").unwrap();
    let steps_per_cycle = (720.0 / step_degrees).round() as usize;
    let (angle, h) = (step_degrees.to_radians(), step_degrees * one_degree());
    let pressures: Vec<f64> = (0..=steps_per_cycle).map(|k| trace.pressure(k as f64 * angle)).collect();
    let order = 1;
    let outputs: Vec<u32> = if read_outputs {
        (0..variables().len() as u32).filter(|&k| variables()[k as usize].causality() == Causality::Output).collect()
    } else {
        Vec::new()
    };
    let mut values = vec![0.0; outputs.len()];
    let started = Instant::now();
    for step in 0..cycles * steps_per_cycle {
        let k = step % steps_per_cycle;
        assert_eq!(fmi2SetReal(c, &p_cyl, 1, &pressures[k]), fmi2Status::fmi2OK);
        if !held {
            let slope = (pressures[k + 1] - pressures[k]) / h;
            assert_eq!(fmi2SetRealInputDerivatives(c, &p_cyl, 1, &order, &slope), fmi2Status::fmi2OK);
        }
        assert_eq!(fmi2DoStep(c, step as f64 * h, h, 1), fmi2Status::fmi2OK, "{:?}", log.0.borrow());
        if read_outputs {
            assert_eq!(fmi2GetReal(c, outputs.as_ptr(), outputs.len(), values.as_mut_ptr()), fmi2Status::fmi2OK);
        }
    }
    let wall = started.elapsed().as_secs_f64();
    log.0.borrow_mut().clear();
    assert_eq!(fmi2Terminate(c), fmi2Status::fmi2OK);
    fmi2FreeInstance(c);
    let messages = log.0.borrow();
    let text = messages.iter().find(|m| m.starts_with("terminated")).expect("fmi2Terminate's statistics");
    let numbers: Vec<u64> = text
        .split("took ")
        .nth(1)
        .unwrap()
        .split(' ')
        .filter_map(|word| word.trim_end_matches(',').parse().ok())
        .collect();
    (wall, numbers[..5].try_into().expect("five counts"))
}

/// The C functions' table: held against interpolated at 0.25, 1 and 5-degree steps.
fn c_function_table(trace: &PressureTrace, cycles: usize, runs: usize) {
    println!(
        "through the C functions, {cycles} cycles, medians of {runs} alternating runs (held: fmi2SetReal only; \
         interpolated: with fmi2SetRealInputDerivatives):"
    );
    println!(
        "{:>7}  {:>9} {:>13} {:>6}  {:>27}  {:>27}",
        "step", "held RTF", "interpolated", "ratio", "held steps+rej/RHS/Jac", "interpolated steps+rej/RHS/Jac"
    );
    let simulated = cycles as f64 * 4.0 * std::f64::consts::PI / OMEGA;
    for step_degrees in [0.25, 1.0, 5.0] {
        let (mut held_times, mut interpolated_times) = (Vec::new(), Vec::new());
        let (mut held_counts, mut interpolated_counts) = ([0; 5], [0; 5]);
        for _ in 0..runs {
            let (wall, counts) = through_c_functions(trace, cycles, step_degrees, true, false);
            held_times.push(wall);
            held_counts = counts;
            let (wall, counts) = through_c_functions(trace, cycles, step_degrees, false, false);
            interpolated_times.push(wall);
            interpolated_counts = counts;
        }
        let (held, interpolated) = (simulated / median(held_times), simulated / median(interpolated_times));
        let work = |c: [u64; 5]| {
            let per = |n: u64| n as f64 / cycles as f64;
            format!("{:.0}+{:.0} / {:.0} / {:.0}", per(c[0]), per(c[1]), per(c[2]), per(c[3]))
        };
        println!(
            "{:>5} deg  {:>9.1} {:>13.1} {:>6.2}  {:>27}  {:>27}",
            step_degrees,
            held,
            interpolated,
            held / interpolated,
            work(held_counts),
            work(interpolated_counts)
        );
    }
    // What a master that reads the outputs once a step gets: the same 1-degree runs with one
    // fmi2GetReal of every output after each fmi2DoStep, alternating with runs without.
    let (mut with, mut without) = ([Vec::new(), Vec::new()], [Vec::new(), Vec::new()]);
    for _ in 0..runs {
        for (k, held) in [true, false].into_iter().enumerate() {
            without[k].push(through_c_functions(trace, cycles, 1.0, held, false).0);
            with[k].push(through_c_functions(trace, cycles, 1.0, held, true).0);
        }
    }
    let [held_with, interpolated_with] = with.map(|times| simulated / median(times));
    let [held_without, interpolated_without] = without.map(|times| simulated / median(times));
    println!(
        "    1 deg, every output read after each step: held RTF {held_with:.1} ({:.2} of {held_without:.1} \
         without), interpolated {interpolated_with:.1} ({:.2} of {interpolated_without:.1})",
        held_with / held_without,
        interpolated_with / interpolated_without
    );
}

fn main() {
    let trace = PressureTrace::reference().expect("tests/data/reference_cylinder_pressure.csv");
    let mut parameters = Parameters::default();
    let (mut cycles, mut runs) = (10, 5);
    let mut step_degrees: f64 = 1.0;
    // --timing-only skips the accuracy reference and the bare-call figures (for profiling).
    let mut timing_only = false;
    let (options, named) = cli::arguments();
    cli::set_named(&mut parameters, &named);
    let arguments: Vec<String> = options
        .into_iter()
        .filter(|a| {
            let flag = a == "--timing-only";
            timing_only |= flag;
            !flag
        })
        .collect();
    for pair in arguments.chunks(2) {
        let value = pair.get(1).map(String::as_str).unwrap_or("");
        let solver = &mut parameters.solver;
        match pair[0].as_str() {
            "--cycles" => cycles = value.parse().expect("--cycles N"),
            "--runs" => runs = value.parse().expect("--runs N"),
            "--rtol" => {
                solver.relative_tolerance = value.parse().expect("--rtol X");
                solver.absolute_tolerance_factor = solver.relative_tolerance;
            }
            "--order" => solver.order = value.parse().expect("--order 2|3"),
            "--jacobian-age" => solver.jacobian_max_age = value.parse().expect("--jacobian-age N"),
            "--reuse-error" => solver.jacobian_reuse_error = value.parse().expect("--reuse-error X"),
            "--lu-ratio" => solver.lu_reuse_ratio = value.parse().expect("--lu-ratio R"),
            "--step-degrees" => {
                step_degrees = value.parse().expect("--step-degrees D");
                let steps: f64 = 720.0 / step_degrees;
                assert!(step_degrees > 0.0 && (steps - steps.round()).abs() < 1e-9, "D must divide 720 degrees");
            }
            other => panic!("unknown option {other}; see the doc comment of examples/benchmark.rs"),
        }
    }

    let mut wall_times = Vec::new();
    let mut last = None;
    for _ in 0..runs {
        let started = Instant::now();
        let result = run(parameters, &trace, cycles, step_degrees);
        wall_times.push(started.elapsed().as_secs_f64());
        last = Some(result);
    }
    let result = last.expect("at least one run");
    let simulated = cycles as f64 * 4.0 * std::f64::consts::PI / OMEGA;
    let wall = median(wall_times.clone());
    let statistics = result.simulation.statistics();
    let per_cycle = |count: u64| count as f64 / cycles as f64;
    println!("reference case: SK-MDF300, 3600 rpm, full load, {cycles} cycles at {step_degrees}-degree steps");
    println!(
        "wall time: median {:.2} ms over {runs} runs (min {:.2}, max {:.2}); simulated {:.1} ms",
        wall * 1e3,
        wall_times.iter().cloned().fold(f64::INFINITY, f64::min) * 1e3,
        wall_times.iter().cloned().fold(0.0, f64::max) * 1e3,
        simulated * 1e3
    );
    println!("real-time factor: {:.1}", simulated / wall);
    println!(
        "solver per cycle: {:.0} accepted steps, {:.0} rejected, {:.0} RHS evaluations, {:.0} Jacobians, {:.0} LU factorisations",
        per_cycle(statistics.accepted_steps),
        per_cycle(statistics.rejected_steps),
        per_cycle(statistics.rhs_evaluations),
        per_cycle(statistics.jacobian_evaluations),
        per_cycle(statistics.lu_factorisations)
    );
    if result.simulation.piston_motion().is_some() {
        let piston = result.simulation.state.piston.statistics;
        println!(
            "piston's solver per cycle: {:.0} accepted steps, {:.0} rejected, {:.0} RHS evaluations, {:.0} Jacobians",
            per_cycle(piston.accepted_steps),
            per_cycle(piston.rejected_steps),
            per_cycle(piston.rhs_evaluations),
            per_cycle(piston.jacobian_evaluations)
        );
    }
    if cycles > 3 {
        let settled = &result.blowby[3..];
        let mean = settled.iter().sum::<f64>() / settled.len() as f64;
        let spread = (settled.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / settled.len() as f64).sqrt();
        println!(
            "blow-by from cycle 4 on: mean {:.4} mg/cycle, cycle-to-cycle standard deviation {:.4} mg",
            mean * 1e6,
            spread * 1e6
        );
    }

    if timing_only {
        return;
    }
    // Accuracy of the first cycle against a tight-tolerance run (fresh Jacobian each step).
    // 1e-7, not 1e-8: at 1e-8 the tabulated film (continuous, with kinks at its knots)
    // stalls the step size where ring 2's film runs into its asperity barrier.
    let mut tight = Parameters::default();
    cli::set_named(&mut tight, &named);
    // ROS34PW2, whose third order makes a tight reference cheaper, and independent of the
    // default ROS2S.
    tight.solver.order = ringpack::solver::Method::Ros34pw2.order();
    tight.solver.relative_tolerance = 1e-7;
    tight.solver.absolute_tolerance_factor = 1e-7;
    tight.solver.jacobian_max_age = 1;
    let reference = run(tight, &trace, 1, step_degrees);
    println!(
        "first-cycle accuracy against rtol 1e-7: land 2 {:.2e}, land 3 {:.2e} of the peak; blow-by {:+.2e} relative",
        max_deviation(&result.first_cycle_land2, &reference.first_cycle_land2),
        max_deviation(&result.first_cycle_land3, &reference.first_cycle_land3),
        result.blowby[0] / reference.blowby[0] - 1.0
    );
    if !result.first_cycle_piston.is_empty() {
        let column =
            |run: &Run, pick: fn(&(f64, f64)) -> f64| run.first_cycle_piston.iter().map(pick).collect::<Vec<_>>();
        println!(
            "first-cycle accuracy of the piston against rtol 1e-7: pin displacement {:.2e}, tilt {:.2e} of the peak",
            max_deviation(&column(&result, |p| p.0), &column(&reference, |p| p.0)),
            max_deviation(&column(&result, |p| p.1), &column(&reference, |p| p.1))
        );
    }

    c_function_table(&trace, cycles, runs);

    let (step, get, set) = bare_call_costs();
    println!("bare fmi2DoStep (1 degree, rings at rest): median {:.2} us", step * 1e-3);
    println!(
        "fmi2GetReal of all {} outputs: median {:.2} us; fmi2SetReal of p_cyl: {:.0} ns",
        variables().iter().filter(|v| v.causality() == Causality::Output).count(),
        get * 1e-3,
        set
    );
}
