//! Each ring's thinnest running-face film per cycle over the composite roughness,
//! `ring{i}.lambda_min`: the least film state at the ends of the accepted solver steps,
//! which is at most what the communication points see and, at fine points, close to it; on
//! the README reference it shows where the film leaves Greenwood-Tripp's validity
//! (lambda < 0.5: the second ring on its down-strokes, issue 13); an FMU state keeps it
//! and one whose tracker contradicts the film is refused.

#[path = "support/harness.rs"]
mod harness;

use harness::{Fmu, ERROR, OK};
use ringpack::cosim::{Inputs, Parameters, Simulation};
use ringpack::fmi2::state::{decode, encode};
use ringpack::fmi2::*;
use ringpack::model::pack::FILM_GAP;
use ringpack::reference::PressureTrace;

const OMEGA: f64 = 3600.0 * std::f64::consts::PI / 30.0;

/// Cycles 1..=`cycles` of the README reference at `degrees` steps: each cycle's
/// `lambda_min` outputs, read in the step after its boundary, and the least film seen at
/// the communication points of each cycle over the roughness.
fn run(degrees: f64, cycles: usize, parameters: Parameters) -> (Vec<[f64; 3]>, Vec<[f64; 3]>) {
    let trace = PressureTrace::reference().unwrap();
    let mut simulation = Simulation::new(parameters, Inputs { crank_speed: OMEGA, ..Inputs::default() }, 0.0).unwrap();
    let sigma = simulation.parameters.contact.roughness;
    let step = degrees.to_radians() / OMEGA;
    let per_cycle = (720.0 / degrees).round() as usize;
    let (mut outputs, mut at_points) = (Vec::new(), Vec::new());
    let mut least = FILM_GAP.map(|k| simulation.state.integrator.core[k] / sigma);
    for _ in 0..cycles {
        for _ in 0..per_cycle {
            trace.set_ramp(&mut simulation, degrees.to_radians(), step).unwrap();
            simulation.do_step(simulation.time(), step).unwrap();
            for (ring, value) in least.iter_mut().enumerate() {
                *value = value.min(simulation.state.integrator.core[FILM_GAP[ring]] / sigma);
            }
        }
        let read = simulation.outputs();
        outputs.push(std::array::from_fn(|i| read.rings[i].lambda_min));
        at_points.push(least);
        least = FILM_GAP.map(|k| simulation.state.integrator.core[k] / sigma);
    }
    (outputs, at_points)
}

#[test]
fn the_thinnest_film_is_at_most_what_the_points_see_and_close_to_it_at_fine_points() {
    let (outputs, coarse) = run(1.0, 3, Parameters::default());
    let (fine_outputs, fine) = run(0.1, 3, Parameters::default());
    for cycle in 0..3 {
        for ring in 0..3 {
            let (lambda, points) = (outputs[cycle][ring], coarse[cycle][ring]);
            assert!(lambda > 0.0 && lambda <= points, "cycle {}, ring {}: {lambda} vs {points}", cycle + 1, ring + 1);
            // At 0.1-degree points the film is sampled near its every dip: within 5 %.
            let (lambda, points) = (fine_outputs[cycle][ring], fine[cycle][ring]);
            assert!(
                lambda <= points && points <= 1.05 * lambda,
                "cycle {}, ring {}: {lambda} vs {points}",
                cycle + 1,
                ring + 1
            );
        }
    }
    println!("lambda_min at 1-degree steps: {outputs:?}; at 0.1-degree steps: {fine_outputs:?}");
}

#[test]
fn on_the_readme_reference_the_second_ring_runs_far_below_greenwood_tripp_validity() {
    // Without the asperity barrier (`contact.lambda_bound = 0`) and with flooded inlets, the
    // model as MODEL.md first wrote it. Measured in cycles 1-3: ring 2 0.0112-0.0115 (0.006
    // um against the 0.5 um composite roughness: its taper edge scrapes in boundary
    // friction on down-strokes, outside lambda >= 0.5 where Greenwood-Tripp holds), ring 1
    // 0.67-0.77 (at firing TDC), ring 3 1.10-1.15. With the barrier (the default, the next
    // test) it does not.
    let mut parameters = Parameters::default();
    parameters.contact.lambda_bound = 0.0;
    parameters.oil.starved_inlet = 0.0;
    let (outputs, _) = run(1.0, 3, parameters);
    let [first, second, third] = outputs[2];
    assert!(second < 0.05, "ring 2: {second}");
    assert!(first > 0.5 && third > 0.5, "rings 1 and 3: {first}, {third}");
}

#[test]
fn with_the_asperity_barrier_every_film_stays_at_greenwood_tripp_validity() {
    // Measured in cycles 1-3 at the defaults (the barrier at `contact.lambda_bound = 0.5`,
    // starved inlets): ring 2 0.520-0.521, on the barrier (`ringpack::model::film`: its
    // onset is at 0.553, and the film comes within 1 % of the bound only at about 50 times
    // the held load and 289 N/m more) on its down-strokes; ring 1 0.57-0.69 and ring 3
    // 1.10-1.15. No ring runs below Greenwood-Tripp's validity.
    let (outputs, _) = run(1.0, 3, barrier());
    println!("lambda_min by cycle: {outputs:?}");
    for cycle in &outputs {
        for (ring, &lambda) in cycle.iter().enumerate() {
            assert!(lambda > 0.5, "ring {}: {lambda}", ring + 1);
        }
        assert!(cycle[1] < 0.553, "ring 2 carried by its asperities: {}", cycle[1]);
    }
}

/// The default parameters with the asperity barrier at Greenwood-Tripp's validity.
fn barrier() -> Parameters {
    let mut parameters = Parameters::default();
    parameters.contact.lambda_bound = ringpack::model::film::GREENWOOD_TRIPP_VALIDITY;
    parameters
}

#[test]
fn a_stage_deep_in_the_asperity_barrier_leaves_a_twist_start_the_state_accepts() {
    // Regression (found by the C-API fuzz once the barrier was in): a stage deep in the
    // face's asperity barrier gives a huge boundary friction, whose moment drove ring 2's
    // twist Newton to -2.4 rad; that value became the next Newton's start, and the FMU
    // refused its own state ("twist start ... must tilt the ring's edges by less than twice
    // its groove clearance"). The start is now kept within what the flanks allow.
    use ringpack::cosim::InputRamp;
    use ringpack::model::pack::{PackConstants, PackSystem};
    use ringpack::ode::OdeSystem;
    let simulation = Simulation::new(barrier(), Inputs { crank_speed: OMEGA, ..Inputs::default() }, 0.0).unwrap();
    let parameters = &simulation.parameters;
    let constants = PackConstants::new(parameters, Inputs::default().land_temperature);
    let statics = std::array::from_fn(|i| parameters.rings[i].static_twist);
    for theta in [0.2f64, 1.0, 2.0, 4.0, 8.0] {
        for depth in [0.3, 0.1, 0.01] {
            let ramp = InputRamp::held(0.0, theta, OMEGA, (60e5, 1e5), (0.01, 1e-8));
            let system = PackSystem::new(&constants, ramp, statics);
            let mut core = simulation.state.integrator.core;
            for k in FILM_GAP {
                core[k] = depth * parameters.contact.roughness;
            }
            let _ = system.rhs(0.0, &core);
            for (ring, &start) in system.twist_start.get().iter().enumerate() {
                let reach = 4.0 * parameters.rings[ring].groove_clearance / parameters.rings[ring].radial_width;
                assert!(
                    (start - statics[ring]).abs() <= reach,
                    "ring {} at theta {theta}, film {depth} sigma: twist start {start}",
                    ring + 1
                );
            }
        }
    }
}

#[test]
fn an_fmu_state_keeps_the_thinnest_film_and_one_that_contradicts_the_film_is_refused() {
    let trace = PressureTrace::reference().unwrap();
    let fmu = Fmu::new(false);
    assert_eq!(fmi2SetupExperiment(fmu.c, 0, 0.0, 0.0, 0, 0.0), OK);
    assert_eq!(fmi2EnterInitializationMode(fmu.c), OK);
    assert_eq!(fmi2ExitInitializationMode(fmu.c), OK);
    fmu.reference_steps(&trace, 0, 1000);
    let bytes = fmu.snapshot();
    let state = decode(&bytes).unwrap();
    let simulation = state.simulation.as_ref().unwrap();
    let film = simulation.state.integrator.core[FILM_GAP[1]];
    assert!(simulation.state.thinnest_films[1] <= film);
    // Restored elsewhere and run on to the next boundary, it gives what the original gives.
    let other = Fmu::new(false);
    assert_eq!(other.restore(&bytes), OK);
    fmu.reference_steps(&trace, 1000, 450);
    other.reference_steps(&trace, 1000, 450);
    let (original, copy) = (fmu.get("ring2.lambda_min"), other.get("ring2.lambda_min"));
    assert!(original > 0.0, "a cycle boundary was passed: {original}");
    assert_eq!(original.to_bits(), copy.to_bits());
    // A tracker thinner than nothing, or thicker than the film now, is refused by name.
    for value in [0.0, 2.0 * film, f64::NAN] {
        let mut altered = state.clone();
        altered.simulation.as_mut().unwrap().state.thinnest_films[1] = value;
        let refused = Fmu::new(false);
        assert_eq!(refused.restore(&encode(&altered)), ERROR, "{value}");
        let messages = refused.texts_at_least(ERROR);
        assert!(messages.iter().any(|m| m.contains("ring2's thinnest film in the cycle in progress")), "{messages:?}");
    }
}
