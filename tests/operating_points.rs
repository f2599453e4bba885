//! Away from the reference case: other speeds, loads, communication steps and a speed
//! ramp must run without a solver failure, and blow-by must follow the physics: more time
//! per cycle (lower speed) or more pressure (load) lets more gas through.

use ringpack::cosim::{Input, Inputs, Parameters, Simulation};
use ringpack::reference::PressureTrace;

/// Mean blow-by (kg/cycle) of cycles 4 and 5.
fn blowby(rpm: f64, load: f64, step_degrees: f64, ramp_rpm_per_second: f64) -> f64 {
    mean_blowby(rpm, load, step_degrees, ramp_rpm_per_second, 4..=5)
}

/// Mean blow-by (kg/cycle) of the cycles named (the first is 1).
fn mean_blowby(
    rpm: f64,
    load: f64,
    step_degrees: f64,
    ramp_rpm_per_second: f64,
    cycles: std::ops::RangeInclusive<usize>,
) -> f64 {
    let trace = PressureTrace::reference().unwrap();
    let omega = rpm * std::f64::consts::PI / 30.0;
    let mut simulation =
        Simulation::new(Parameters::default(), Inputs { crank_speed: omega, ..Inputs::default() }, 0.0).unwrap();
    let pressure = |angle: f64| 1.0e5 + load * (trace.pressure(angle) - 1.0e5);
    let mut per_cycle = Vec::new();
    let mut previous = None;
    while per_cycle.len() < *cycles.end() {
        let theta = simulation.state.theta;
        let step = step_degrees.to_radians() / simulation.state.inputs.crank_speed;
        let p = pressure(theta);
        simulation.set_input(Input::CylinderPressure, p).unwrap();
        simulation
            .set_input_rate(Input::CylinderPressure, (pressure(theta + step_degrees.to_radians()) - p) / step)
            .unwrap();
        if ramp_rpm_per_second != 0.0 {
            simulation.set_input_rate(Input::CrankSpeed, ramp_rpm_per_second * std::f64::consts::PI / 30.0).unwrap();
        }
        simulation.do_step(simulation.time(), step).unwrap_or_else(|e| {
            panic!("{rpm} rpm, load {load}, {step_degrees} deg: {e} at {:.1} deg", theta.to_degrees())
        });
        if simulation.state.last_cycle != previous {
            previous = simulation.state.last_cycle;
            per_cycle.push(previous.unwrap().blowby);
        }
    }
    let chosen = &per_cycle[cycles.start() - 1..];
    chosen.iter().sum::<f64>() / chosen.len() as f64
}

#[test]
fn blowby_falls_with_speed() {
    let (slow, reference, fast) =
        (blowby(1500.0, 1.0, 1.0, 0.0), blowby(3600.0, 1.0, 1.0, 0.0), blowby(4500.0, 1.0, 1.0, 0.0));
    assert!(slow > reference && reference > fast, "{slow:e} {reference:e} {fast:e}");
}

#[test]
fn blowby_rises_with_load() {
    let (motoring, reference, overload) =
        (blowby(3600.0, 0.2, 1.0, 0.0), blowby(3600.0, 1.0, 1.0, 0.0), blowby(3600.0, 1.3, 1.0, 0.0));
    assert!(motoring < reference && reference < overload, "{motoring:e} {reference:e} {overload:e}");
}

#[test]
fn quarter_degree_steps_agree_within_1_and_ten_degree_steps_within_15_percent() {
    // From the cold start the pack takes a cycle to settle, but at the default tolerance
    // the top ring sometimes crosses its groove twice a cycle instead of four times, and
    // such a cycle loses 2 % of blow-by (`examples/orbit_check.rs`: 1.476-1.515 mg from
    // cycle 5 on at 1-degree steps, 1.504-1.513 at quarter-degree steps; rtol 1e-5 settles
    // at 1.614, the tolerance sensitivity the README's Limitations describe). So ten
    // settled cycles are compared: measured 1.503 mg at 1-degree and 1.509 at
    // quarter-degree steps in cycles 13-22. At 10-degree steps, which cut the pressure
    // peak, the pack does not settle; its mean over ten cycles is compared (measured
    // 1.492 mg, -0.8 %).
    let reference = mean_blowby(3600.0, 1.0, 1.0, 0.0, 13..=22);
    let fine = mean_blowby(3600.0, 1.0, 0.25, 0.0, 13..=22);
    let coarse = mean_blowby(3600.0, 1.0, 10.0, 0.0, 11..=20);
    assert!((fine / reference - 1.0).abs() < 0.01, "fine {fine:e} vs {reference:e}");
    println!("reference {reference:e}, fine {fine:e}, coarse {coarse:e}");
    assert!((coarse / reference - 1.0).abs() < 0.15, "coarse {coarse:e} vs {reference:e}");
}

#[test]
fn an_accelerating_engine_runs_through() {
    let accelerating = blowby(2000.0, 1.0, 1.0, 2000.0);
    assert!(accelerating > 0.0);
}

#[test]
fn extreme_inputs_are_carried_through() {
    // A stopped engine, vacuum and 300 bar above the top ring, a one-second step, a cold
    // liner: no failure, and the pack's pressures stay physical.
    let omega = 377.0;
    let mut simulation =
        Simulation::new(Parameters::default(), Inputs { crank_speed: omega, ..Inputs::default() }, 0.0).unwrap();
    let degree = 1f64.to_radians() / omega;
    let step = |simulation: &mut Simulation, h: f64, count: usize| {
        for _ in 0..count {
            simulation.do_step(simulation.time(), h).unwrap();
        }
    };
    step(&mut simulation, degree, 720);
    simulation.set_input(Input::CrankSpeed, 0.0).unwrap();
    let theta = simulation.state.theta;
    step(&mut simulation, 1e-3, 100);
    assert_eq!(simulation.state.theta, theta, "a stopped crank does not turn");
    simulation.set_input(Input::CrankSpeed, omega).unwrap();
    simulation.set_input(Input::CylinderPressure, 0.0).unwrap();
    step(&mut simulation, degree, 100);
    simulation.set_input(Input::CylinderPressure, 300e5).unwrap();
    step(&mut simulation, degree, 100);
    let land2 = simulation.evaluate().pressures[1];
    assert!(land2 > 10e5 && land2 < 300e5, "land 2 at {land2} Pa after 300 bar above");
    simulation.set_input(Input::CylinderPressure, 1e5).unwrap();
    step(&mut simulation, 1.0, 1);
    // A second at 1 bar everywhere: the pack has vented to the cylinder and crankcase.
    let evaluation = simulation.evaluate();
    assert!(evaluation.pressures.iter().all(|&p| (p - 1.01e5).abs() < 0.02e5), "{:?}", evaluation.pressures);
    simulation.set_input(Input::LinerTemperature, 250.0).unwrap();
    step(&mut simulation, degree, 10);
}

#[test]
fn the_thinnest_legal_flank_oil_layer_runs_a_cycle() {
    // Regression: at ring{i}.flank_oil_layer = 10 nm and 30 nm (the parameter's range starts
    // at 10 nm) the squeeze law's gap floor, 0.1 um, sat above the layer, the law pulled on
    // approach and the first step failed (StepTooSmall at 4 us). Now each runs two cycles,
    // its rings unsquashed: without a squeeze film they cross their grooves often.
    for layer in [1e-8, 3e-8] {
        let mut parameters = Parameters::default();
        for ring in &mut parameters.model.rings {
            ring.flank_oil_layer = layer;
        }
        parameters.check_consistency().unwrap();
        let trace = PressureTrace::reference().unwrap();
        let omega = 3600.0 * std::f64::consts::PI / 30.0;
        let mut simulation =
            Simulation::new(parameters, Inputs { crank_speed: omega, ..Inputs::default() }, 0.0).unwrap();
        let step = 1f64.to_radians() / omega;
        for k in 0..1440 {
            trace.set_ramp(&mut simulation, 1f64.to_radians(), step).unwrap();
            simulation.do_step(simulation.time(), step).unwrap_or_else(|e| panic!("layer {layer:e}: {e} at step {k}"));
        }
        let cycle = simulation.state.last_cycle.unwrap();
        assert!(cycle.blowby > 0.0 && cycle.blowby.is_finite(), "{layer:e}: {cycle:?}");
    }
}
