//! The rings' groove traverses per cycle, `ring{i}.flutter` (src/cosim/flutter.rs), on the
//! reference case: ring 2 flutters, the settled counts do not depend on the communication step,
//! they are 0 until a cycle is complete, they read through `fmi2GetReal` by value
//! reference, and an FMU state keeps the count in progress.
//!
//! Two reference set-ups: the paper study's (examples/paper: the default ring data with
//! `calibrated.json`'s end-gap depths and volumes), whose cold start settles on the state in
//! which ring 2 crosses mid-groove 10 times a cycle, and the README's reference
//! run (the default ring data). Both at 3600 rpm with the reference cylinder pressure,
//! given as a master with input derivatives gives it: the trace's value at each
//! communication point and the slope to its value at the next.

#[path = "support/harness.rs"]
mod harness;

use harness::{Fmu, ERROR, OK};
use ringpack::cosim::flutter::{GrooveSide, TraverseCounter};
use ringpack::cosim::{Input, Inputs, Parameters, Simulation};
use ringpack::fmi2::state::decode;
use ringpack::fmi2::*;
use ringpack::model::pack::RING_LIFT;
use ringpack::model::parameters::{ModelParameters, RING_COUNT};
use ringpack::reference::PressureTrace;
use ringpack::variables::{value_reference, variables, Access};

const OMEGA: f64 = 3600.0 * std::f64::consts::PI / 30.0;
const FLUTTER: [&str; RING_COUNT] = ["ring1.flutter", "ring2.flutter", "ring3.flutter"];

/// `examples/paper/calibrated.json`'s parameters: `"name": value` lines of its
/// `"parameters"` block (the crate has no JSON parser, and needs none for eight numbers).
fn calibration() -> Vec<(String, f64)> {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/paper/calibrated.json");
    let text = std::fs::read_to_string(path).expect("examples/paper/calibrated.json is checked in");
    let block = text.split("\"parameters\": {").nth(1).and_then(|rest| rest.split('}').next()).expect("its block");
    let pairs: Vec<(String, f64)> = block
        .lines()
        .filter_map(|line| line.split_once(':'))
        .map(|(name, value)| {
            let value = value.trim().trim_end_matches(',');
            (name.trim().trim_matches('"').to_string(), value.parse().unwrap_or_else(|_| panic!("{value:?}")))
        })
        .collect();
    assert_eq!(pairs.len(), 8, "{pairs:?}");
    pairs
}

/// The paper study's reference parameters, set through the table by name as the FMU sets them.
fn paper_reference() -> Parameters {
    let mut parameters = Parameters::default();
    for (name, value) in calibration() {
        let variable = variables().iter().find(|v| v.name == name).unwrap_or_else(|| panic!("{name}"));
        let Access::Parameter(field) = &variable.access else { panic!("{name} is not a parameter") };
        *field(&mut parameters) = value;
    }
    parameters
}

fn reference_simulation(parameters: Parameters) -> Simulation {
    Simulation::new(parameters, Inputs { crank_speed: OMEGA, ..Inputs::default() }, 0.0).unwrap()
}

/// One communication step of `degrees` of the reference case.
fn step(simulation: &mut Simulation, trace: &PressureTrace, degrees: f64) {
    let h = degrees.to_radians() / OMEGA;
    trace.set_ramp(simulation, degrees.to_radians(), h).unwrap();
    simulation.do_step(simulation.time(), h).unwrap();
}

/// Each completed cycle's traverses in `cycles` cycles at `degrees` communication steps from
/// a cold start, beside those a counter fed only the communication points counts.
fn traverses_per_cycle(parameters: Parameters, degrees: f64, cycles: usize) -> Vec<([u32; 3], [u32; 3])> {
    let trace = PressureTrace::reference().unwrap();
    let mut simulation = reference_simulation(parameters);
    let clearances: [f64; 3] = std::array::from_fn(|i| parameters.rings[i].groove_clearance);
    let lift = |s: &Simulation, ring: usize| s.state.integrator.core[RING_LIFT[ring]];
    let mut at_points: [TraverseCounter; 3] =
        std::array::from_fn(|i| TraverseCounter::starting_at(lift(&simulation, i), clearances[i]));
    let steps_per_cycle = (720.0 / degrees).round() as usize;
    (0..cycles)
        .map(|_| {
            for _ in 0..steps_per_cycle {
                step(&mut simulation, &trace, degrees);
                for (ring, counter) in at_points.iter_mut().enumerate() {
                    counter.observe(lift(&simulation, ring), clearances[ring]);
                }
            }
            let counted = simulation.state.last_cycle.expect("a cycle completed").traverses;
            // The outputs read them.
            let outputs = simulation.outputs();
            assert_eq!(outputs.rings.map(|ring| ring.flutter), counted.map(f64::from));
            (counted, at_points.each_mut().map(TraverseCounter::end_cycle))
        })
        .collect()
}

/// Each cycle's traverses of the three rings.
type Counts = Vec<[u32; 3]>;

/// The counts at 1- and 5-degree steps, and those of the 5-degree points only, cycle by
/// cycle, printed.
fn at_both_steps(name: &str, parameters: Parameters, cycles: usize) -> (Counts, Counts, Counts) {
    let fine = traverses_per_cycle(parameters, 1.0, cycles);
    let coarse = traverses_per_cycle(parameters, 5.0, cycles);
    for (cycle, (fine, coarse)) in fine.iter().zip(&coarse).enumerate() {
        println!(
            "{name}, cycle {}: traverses at 1-degree steps {:?} (at the points {:?}), at 5-degree steps {:?} (at the \
             points {:?})",
            cycle + 1,
            fine.0,
            fine.1,
            coarse.0,
            coarse.1
        );
    }
    let counts = |run: &[([u32; 3], [u32; 3])]| run.iter().map(|cycle| cycle.0).collect::<Counts>();
    (counts(&fine), counts(&coarse), coarse.iter().map(|cycle| cycle.1).collect())
}

#[test]
fn ring_2_flutters_on_the_paper_reference_alike_at_every_step_once_the_tolerance_resolves_it() {
    // Measured from the cold start (the paper study's calibration, starved inlets, the
    // asperity barrier below lambda = 0.5): [2, 11, 5] in cycle 1, then the top ring lifts
    // once around gas-exchange TDC and comes back, the oil ring lifts twice, and the second
    // ring flutters after firing TDC, 10 or 12 traverses a cycle: 10 in every cycle at
    // quarter-degree steps and at rtol 1e-5 at 1- and 5-degree steps alike, 10 with a 12 in
    // cycle 6 at 1-degree steps. The sixth lift is marginal: whether ring 2 makes it is the
    // integration error's, not the counting's. At 5-degree steps and the default rtol 1e-3
    // the error also lets the top ring lift a second time in some cycles ([4, 12, 4]).
    let parameters = paper_reference();
    let mut tight = parameters;
    tight.solver.relative_tolerance = 1e-5;
    tight.solver.absolute_tolerance_factor = 1e-5;
    let (fine, coarse, _) = at_both_steps("paper reference", parameters, 8);
    let (tight_fine, tight_coarse, tight_coarse_at_points) = {
        let fine = traverses_per_cycle(tight, 1.0, 8).iter().map(|cycle| cycle.0).collect::<Counts>();
        let (_, coarse, at_points) = at_both_steps("paper reference at rtol 1e-5", tight, 8);
        (fine, coarse, at_points)
    };
    let quarter: Counts = traverses_per_cycle(parameters, 0.25, 8).iter().map(|cycle| cycle.0).collect();
    println!("paper reference at quarter-degree steps: {quarter:?}; at rtol 1e-5 and 1-degree steps {tight_fine:?}");
    assert_eq!(&tight_fine[1..], &tight_coarse[1..], "5-degree steps at rtol 1e-5 against 1-degree steps");
    // At the default tolerance: at quarter-degree steps the same lifts of rings 1 and 3 as
    // at 1-degree steps, ring 2's marginal sixth lift aside; at 5-degree steps the oil
    // ring's and ring 2's alike, the top ring's second lift aside.
    for (cycle, (counts, reference)) in quarter.iter().zip(&fine).enumerate().skip(1) {
        let close = counts[0] == reference[0] && counts[2] == reference[2] && counts[1].abs_diff(reference[1]) <= 2;
        assert!(close, "cycle {}: {counts:?} against {reference:?} at 1-degree steps", cycle + 1);
    }
    for (cycle, (counts, reference)) in coarse.iter().zip(&fine).enumerate().skip(1) {
        let close = counts[2] == reference[2] && counts[1].abs_diff(reference[1]) <= 2 && counts[0] >= 2;
        assert!(close, "cycle {}: {counts:?} against {reference:?} at 1-degree steps", cycle + 1);
    }
    for (cycle, counts) in fine.iter().enumerate() {
        assert!(counts[1] >= 10, "cycle {}: ring 2 does not flutter: {counts:?}", cycle + 1);
        // The other two lift off their flanks and come back at least once.
        assert!(counts[0] >= 2 && counts[2] >= 2, "cycle {}: {counts:?}", cycle + 1);
    }
    // Watched at the 5-degree communication points only, ring 2 is seen to cross less often
    // once it flutters fast (the flutter's half-period is a few degrees); in cycle 1, whose
    // flutter is slower, at most as often.
    for (cycle, (points, counted)) in tight_coarse_at_points.iter().zip(&tight_coarse).enumerate() {
        assert!(points[1] <= counted[1], "cycle {}: {points:?} against {counted:?}", cycle + 1);
        if cycle > 0 {
            assert!(points[1] < counted[1], "cycle {}: {points:?} against {counted:?}", cycle + 1);
        }
    }
    // Settled, each ring ends a cycle on the side it began it: an even count (in cycle 1 the
    // oil ring starts down and ends up).
    for cycle in &fine[1..] {
        assert!(cycle[0] % 2 == 0 && cycle[1] % 2 == 0 && cycle[2] % 2 == 0, "{cycle:?}");
    }
}

#[test]
fn the_readme_reference_counts_alike_at_1_and_5_degree_steps_once_settled() {
    // Measured: from the cold start the top ring lifts once or twice a cycle, ring 2 crosses
    // 6-8 times, and when the top ring settles on two lifts depends on the step (and on the
    // tolerance: the trajectory is sensitive there); from cycle 14 on both steps settle on
    // [4, 8, 4] (0.950 and 0.947 mg; at rtol 1e-5 and at quarter-degree steps the same
    // state).
    let (fine, coarse, _) = at_both_steps("README reference", Parameters::default(), 18);
    assert_eq!(&fine[16..], &coarse[16..], "settled, the count depends on the communication step");
    for counts in &fine {
        assert!(counts[1] > 4, "ring 2 does not flutter: {counts:?}");
    }
    assert_eq!(fine[16], fine[17], "not settled: {fine:?}");
}

#[test]
fn the_outputs_are_0_until_the_first_cycle_is_complete() {
    // From 200 degrees: the first boundary (720 degrees) ends no complete cycle, and the
    // traverses before it (ring 1 lifts at gas-exchange TDC, 360 degrees) are dropped.
    let trace = PressureTrace::reference().unwrap();
    let model = ModelParameters { theta_start: 200f64.to_radians(), ..ModelParameters::default() };
    let parameters = Parameters { model, ..Parameters::default() };
    let mut simulation = reference_simulation(parameters);
    let mut dropped = None;
    let mut steps = 0;
    while simulation.state.last_cycle.is_none() {
        let before = (simulation.state.next_cycle_boundary, simulation.state.traverses.map(|counter| counter.count));
        step(&mut simulation, &trace, 1.0);
        steps += 1;
        if (before.0, simulation.state.next_cycle_boundary) == (1, 2) {
            dropped = Some(before.1);
            assert_eq!(simulation.state.traverses.map(|counter| counter.count), [0; 3], "a new count at 720 degrees");
        }
        if simulation.state.last_cycle.is_none() {
            let outputs = simulation.outputs();
            assert_eq!(outputs.rings.map(|ring| ring.flutter), [0.0; 3], "at {} degrees", 200 + steps);
        }
    }
    let dropped = dropped.expect("the step onto 720 degrees");
    // 200 -> 1440 degrees.
    assert_eq!(steps, 1240);
    assert!(dropped[0] >= 2, "ring 1's lift at gas-exchange TDC was not counted: {dropped:?}");
    let counted = simulation.state.last_cycle.unwrap().traverses;
    assert_eq!(simulation.outputs().rings.map(|ring| ring.flutter), counted.map(f64::from));
    assert!(counted[1] > 2, "{counted:?}");
    println!("dropped before the first boundary {dropped:?}, first complete cycle {counted:?}");
}

/// An instance of the paper reference, initialized, with the calibration set by name.
fn paper_reference_instance() -> Fmu {
    let fmu = Fmu::new(false);
    assert_eq!(fmi2SetupExperiment(fmu.c, 0, 0.0, 0.0, 0, 0.0), OK);
    assert_eq!(fmi2EnterInitializationMode(fmu.c), OK);
    for (name, value) in calibration() {
        assert_eq!(fmu.set(&name, value), OK, "{name}");
    }
    assert_eq!(fmi2ExitInitializationMode(fmu.c), OK);
    fmu
}

/// The three outputs through fmi2GetReal, by value reference.
fn read_flutter(fmu: &Fmu) -> [f64; 3] {
    let references = FLUTTER.map(harness::vr);
    let mut values = [f64::NAN; 3];
    assert_eq!(fmi2GetReal(fmu.c, references.as_ptr(), 3, values.as_mut_ptr()), OK);
    values
}

#[test]
fn the_outputs_read_through_fmi2_get_real_are_the_simulations_counts() {
    // New numbers after the step means' 138-152; every other variable keeps its own.
    assert_eq!(FLUTTER.map(value_reference), [Some(153), Some(154), Some(155)]);
    let trace = PressureTrace::reference().unwrap();
    let fmu = paper_reference_instance();
    // The same run through the Simulation API: the counts the outputs must read.
    let mut simulation = reference_simulation(paper_reference());
    assert_eq!(read_flutter(&fmu), [0.0; 3], "before a completed cycle");
    for cycle in 0..3 {
        fmu.reference_steps(&trace, 720 * cycle, 720);
        // Driven exactly as `reference_steps` drives the FMU (the crank angle and time of
        // step k as k degrees and k steps, not the integrated ones): the flutter is
        // sensitive enough that round-off in the ramp changes ring 2's count in cycle 1.
        for k in 720 * cycle..720 * (cycle + 1) {
            let h = 1f64.to_radians() / OMEGA;
            let theta = k as f64 * 1f64.to_radians();
            let pressure = trace.pressure(theta);
            let rate = (trace.pressure(theta + 1f64.to_radians()) - pressure) / h;
            simulation.set_input(Input::CylinderPressure, pressure).unwrap();
            simulation.set_input_rate(Input::CylinderPressure, rate).unwrap();
            simulation.do_step(k as f64 * h, h).unwrap();
        }
        let expected = simulation.state.last_cycle.unwrap().traverses;
        let read = read_flutter(&fmu);
        println!("cycle {}: fmi2GetReal {read:?}, the simulation {expected:?}", cycle + 1);
        assert_eq!(read, expected.map(f64::from), "cycle {}", cycle + 1);
        assert!(read[1] >= 10.0, "{read:?}");
        // One at a time, and among other outputs, by value reference.
        for (ring, name) in FLUTTER.iter().enumerate() {
            assert_eq!(fmu.get(name), read[ring]);
        }
        let mixed = [harness::vr("land2.p"), harness::vr("ring2.flutter"), harness::vr("theta")];
        let mut values = [f64::NAN; 3];
        assert_eq!(fmi2GetReal(fmu.c, mixed.as_ptr(), 3, values.as_mut_ptr()), OK);
        assert_eq!(values[1], read[1]);
    }
    // They are Reals: fmi2GetInteger has no variable to give, and says so.
    fmu.clear();
    let mut integer = 0;
    assert_eq!(fmi2GetInteger(fmu.c, &harness::vr("ring2.flutter"), 1, &mut integer), ERROR);
    assert!(!fmu.texts_at_least(ERROR).is_empty());
    // And an output cannot be set.
    assert_eq!(fmu.set("ring2.flutter", 3.0), ERROR);
}

#[test]
fn an_fmu_state_taken_mid_cycle_keeps_the_counts() {
    let trace = PressureTrace::reference().unwrap();
    let fmu = paper_reference_instance();
    // 40 degrees after firing TDC in cycle 2: ring 2 is fluttering, its count in progress
    // is not 0, and cycle 1's counts are the outputs.
    fmu.reference_steps(&trace, 0, 760);
    let mut state = fmu.get_state();
    let bytes = fmu.serialize(state);
    let saved = decode(&bytes).unwrap().simulation.unwrap().state;
    let in_progress = saved.traverses.map(|counter| counter.count);
    println!("at 760 degrees: counters {:?}, last cycle {:?}", saved.traverses, saved.last_cycle.unwrap().traverses);
    assert!(in_progress[1] > 0, "{in_progress:?}");
    assert!(saved.traverses.iter().all(|counter| counter.side.is_some()));
    let at_snapshot = read_flutter(&fmu);
    // Run on across two cycle boundaries.
    let run_on = |fmu: &Fmu| -> Vec<[f64; 3]> {
        (0..2)
            .map(|cycle| {
                fmu.reference_steps(&trace, 760 + 720 * cycle, 720);
                read_flutter(fmu)
            })
            .collect()
    };
    let continued = run_on(&fmu);
    println!("cycles 2 and 3: {continued:?}");
    assert!(continued.iter().all(|counts| counts[1] >= 10.0), "{continued:?}");
    // Restored into the same instance, and deserialized into a fresh one.
    assert_eq!(fmi2SetFMUstate(fmu.c, state), OK);
    assert_eq!(read_flutter(&fmu), at_snapshot);
    assert_eq!(run_on(&fmu), continued, "restored");
    let other = Fmu::new(false);
    assert_eq!(other.restore(&bytes), OK);
    assert_eq!(read_flutter(&other), at_snapshot);
    assert_eq!(run_on(&other), continued, "deserialized");
    // An instance that never stopped counts the same: nothing was lost at the snapshot.
    let straight = paper_reference_instance();
    straight.reference_steps(&trace, 0, 760);
    assert_eq!(run_on(&straight), continued, "uninterrupted");
    assert_eq!(fmi2FreeFMUstate(fmu.c, &mut state), OK);
}

#[test]
fn a_state_whose_counter_disagrees_with_the_lift_is_refused() {
    use ringpack::fmi2::state::encode;
    let trace = PressureTrace::reference().unwrap();
    let fmu = paper_reference_instance();
    fmu.reference_steps(&trace, 0, 760);
    let bytes = fmu.snapshot();
    let state = decode(&bytes).unwrap();
    let simulation = state.simulation.as_ref().unwrap();
    let lifts = RING_LIFT.map(|index| simulation.state.integrator.core[index]);
    // Ring 1 sits on its lower flank at 40 degrees after firing TDC.
    let clearance = Parameters::default().rings[0].groove_clearance;
    assert_eq!(GrooveSide::of(lifts[0], clearance), Some(GrooveSide::Down), "{lifts:?}");
    let refused = |change: &dyn Fn(&mut ringpack::fmi2::state::FmuState), expected: &str| {
        let mut altered = state.clone();
        change(&mut altered);
        let other = Fmu::new(false);
        assert_eq!(other.restore(&encode(&altered)), ERROR, "{expected}");
        let messages = other.texts_at_least(ERROR);
        assert!(messages.iter().any(|m| m.contains(expected)), "{messages:?}, expected {expected:?}");
    };
    refused(
        &|s| s.simulation.as_mut().unwrap().state.traverses[0].side = Some(GrooveSide::Up),
        "puts the ring down (below a quarter of its clearance) in its groove, where its traverse counter last saw \
         it up",
    );
    refused(&|s| s.simulation.as_mut().unwrap().state.traverses[0].side = None, "ring1 lift");
    refused(
        &|s| s.simulation.as_mut().unwrap().state.traverses[2].count = u32::MAX,
        "ring3's groove traverses in the cycle in progress",
    );
    refused(
        &|s| s.simulation.as_mut().unwrap().state.last_cycle.as_mut().unwrap().traverses[1] = 1 << 30,
        "ring2's groove traverses in the last cycle",
    );
    // The state as taken is accepted.
    assert_eq!(Fmu::new(false).restore(&bytes), OK);
}
