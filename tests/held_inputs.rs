//! Held inputs (issue 16, item 2): a cylinder pressure the master gives without its
//! derivative, as libcosim, ecospy and fmpy's `simulate_fmu` do, is continued over the step
//! along the line through its last two communication points' values
//! (`solver.held_input_extrapolation`, on by default), over steps of up to 3 crank degrees
//! and twice the step before, while the line stays in range; otherwise held.

use ringpack::cosim::simulation::HELD_INPUT_EXTRAPOLATION_LIMIT_DEG;
use ringpack::cosim::{Input, Inputs, Parameters, Simulation};
use ringpack::reference::PressureTrace;

const OMEGA: f64 = 3600.0 * std::f64::consts::PI / 30.0;

fn simulation(extrapolate: bool) -> Simulation {
    let mut parameters = Parameters::default();
    parameters.solver.held_input_extrapolation = if extrapolate { 1.0 } else { 0.0 };
    Simulation::new(parameters, Inputs { crank_speed: OMEGA, ..Inputs::default() }, 0.0).unwrap()
}

/// The integrator's state, bit for bit.
fn bits(simulation: &Simulation) -> Vec<u64> {
    let state = &simulation.state.integrator;
    state.core.iter().chain(state.quadrature.iter()).map(|v| v.to_bits()).collect()
}

/// Step `simulation` through `pressures` at communication steps of `degrees`, held.
fn run_held(simulation: &mut Simulation, pressures: &[f64], degrees: f64) -> Vec<Vec<u64>> {
    let step = degrees.to_radians() / OMEGA;
    pressures
        .iter()
        .map(|&p| {
            simulation.set_input(Input::CylinderPressure, p).unwrap();
            simulation.do_step(simulation.time(), step).unwrap();
            bits(simulation)
        })
        .collect()
}

fn reference_pressures(degrees: f64, count: usize) -> Vec<f64> {
    let trace = PressureTrace::reference().unwrap();
    (0..count).map(|k| trace.pressure(k as f64 * degrees.to_radians())).collect()
}

#[test]
fn a_held_pressure_is_run_as_if_its_backward_slope_were_given() {
    // Two ways of giving the same ramps: held with extrapolation, and with extrapolation off
    // and the slope (v_k - v_{k-1}) / h given as the derivative (the first step held in
    // both): the same arithmetic inside every step, so the same bits, over firing TDC.
    let pressures = reference_pressures(1.0, 120);
    let step = 1f64.to_radians() / OMEGA;
    let mut extrapolated = simulation(true);
    let held = run_held(&mut extrapolated, &pressures, 1.0);
    let mut given = simulation(false);
    for (k, &p) in pressures.iter().enumerate() {
        given.set_input(Input::CylinderPressure, p).unwrap();
        if k > 0 {
            given.set_input_rate(Input::CylinderPressure, (p - pressures[k - 1]) / step).unwrap();
        }
        given.do_step(given.time(), step).unwrap();
        assert!(bits(&given) == held[k], "step {k}");
    }
    // The input keeps the value the master set: only the step's inside follows the line.
    assert_eq!(extrapolated.state.inputs.cylinder_pressure, pressures[119]);
    // And it is not holding: without extrapolation the run parts from it.
    let plain = run_held(&mut simulation(false), &pressures, 1.0);
    assert!(plain != held);
}

#[test]
fn a_line_that_leaves_the_range_or_a_step_beyond_three_degrees_or_twice_the_last_is_held() {
    // 50 bar, then 1 bar: the line continued would end at -48 bar, below the range: held.
    let falling = [50e5, 50e5, 1e5, 1e5, 1e5];
    let on = run_held(&mut simulation(true), &falling, 1.0);
    assert!(on == run_held(&mut simulation(false), &falling, 1.0));
    // 50 bar, then 40: the line ends at 30 bar, in range: extrapolated, so not the held run.
    let gentle = [50e5, 50e5, 40e5, 40e5, 40e5];
    assert!(run_held(&mut simulation(true), &gentle, 1.0) != run_held(&mut simulation(false), &gentle, 1.0));
    // Steps of more than 3 degrees are held (the line would overshoot the combustion peak),
    // steps of 3 extrapolated.
    assert_eq!(HELD_INPUT_EXTRAPOLATION_LIMIT_DEG, 3.0);
    let coarse = reference_pressures(4.0, 180);
    assert!(run_held(&mut simulation(true), &coarse, 4.0) == run_held(&mut simulation(false), &coarse, 4.0));
    let three = reference_pressures(3.0, 240);
    assert!(run_held(&mut simulation(true), &three, 3.0) != run_held(&mut simulation(false), &three, 3.0));
    // With the crank stopped the angle bounds nothing: steps as long as the one the slope
    // came from are extrapolated, a step more than twice as long is held (1 s after 1 ms,
    // from 20 to 21 bar, would otherwise ramp the pressure to 1021 bar).
    let stopped = |extrapolate: bool, steps: &[(f64, f64)]| {
        let mut parameters = Parameters::default();
        parameters.solver.held_input_extrapolation = if extrapolate { 1.0 } else { 0.0 };
        let mut s = Simulation::new(parameters, Inputs { crank_speed: 0.0, ..Inputs::default() }, 0.0).unwrap();
        for &(pressure, step) in steps {
            s.set_input(Input::CylinderPressure, pressure).unwrap();
            s.do_step(s.time(), step).unwrap();
        }
        bits(&s)
    };
    let equal = [(20e5, 1e-3), (21e5, 1e-3)];
    assert!(stopped(true, &equal) != stopped(false, &equal));
    let long = [(20e5, 1e-3), (21e5, 1.0)];
    assert!(stopped(true, &long) == stopped(false, &long));
}

#[test]
fn extrapolated_held_inputs_follow_the_interpolated_run_closer_and_take_its_steps() {
    // The reference's first cycle at 1-degree steps: the land-2 pressure against the run
    // with the trace's slopes given, sample by sample, and the solver's steps (counts, not
    // times). Measured: extrapolated 2.1e-2 of the peak off and 1.05 times the steps, held
    // 3.1e-2 and 1.7 times.
    let trace = PressureTrace::reference().unwrap();
    let step = 1f64.to_radians() / OMEGA;
    let run = |mode: Option<bool>| {
        let mut s = simulation(mode.unwrap_or(false));
        let mut land2 = Vec::new();
        for k in 0..720 {
            let theta = k as f64 * 1f64.to_radians();
            s.set_input(Input::CylinderPressure, trace.pressure(theta)).unwrap();
            if mode.is_none() {
                let slope = (trace.pressure(theta + 1f64.to_radians()) - trace.pressure(theta)) / step;
                s.set_input_rate(Input::CylinderPressure, slope).unwrap();
            }
            s.do_step(s.time(), step).unwrap();
            land2.push(s.evaluate().pressures[1]);
        }
        let statistics = s.statistics();
        (land2, (statistics.accepted_steps + statistics.rejected_steps) as f64)
    };
    let (reference, reference_steps) = run(None);
    let peak = reference.iter().cloned().fold(0.0, f64::max);
    let off = |land2: &[f64]| land2.iter().zip(&reference).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max) / peak;
    let (extrapolated, extrapolated_steps) = run(Some(true));
    let (held, held_steps) = run(Some(false));
    println!(
        "land 2 off the interpolated run: extrapolated {:.2e}, held {:.2e}; steps {} / {} / {}",
        off(&extrapolated),
        off(&held),
        extrapolated_steps,
        held_steps,
        reference_steps
    );
    assert!(off(&extrapolated) < 0.8 * off(&held));
    assert!(extrapolated_steps < 1.2 * reference_steps && held_steps > 1.4 * reference_steps);
}
