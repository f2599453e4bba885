//! The communication step as a master chooses it: any length, input ramps, start times,
//! step-mean flows and the land-temperature input (issue 12, items 1, 3, 9 and fuzzer
//! findings 1-4), through the `Simulation` API that the FMI shell wraps one-to-one.

use ringpack::cosim::simulation::{StepError, MAX_CYCLES_PER_STEP};
use ringpack::cosim::{Input, Inputs, Parameters, Simulation};
use ringpack::model::pack::*;
use ringpack::reference::PressureTrace;

const OMEGA: f64 = 3600.0 * std::f64::consts::PI / 30.0;
/// One cycle at 3600 rpm is 1/30 s.
const CYCLE: f64 = 4.0 * std::f64::consts::PI / OMEGA;

fn one_degree() -> f64 {
    1f64.to_radians() / OMEGA
}

/// The reference engine with a constant cylinder pressure (the 20 bar probe).
fn held_at(cylinder_pressure: f64, start_time: f64) -> Simulation {
    let inputs = Inputs { crank_speed: OMEGA, cylinder_pressure, ..Inputs::default() };
    Simulation::new(Parameters::default(), inputs, start_time).unwrap()
}

struct Totals {
    outflow: f64,
    blowby: f64,
    last_cycle_blowby: f64,
    trapped_mass: f64,
    boundaries: i64,
    closings: i64,
}

fn totals(simulation: &Simulation) -> Totals {
    let quadrature = simulation.state.integrator.quadrature;
    Totals {
        outflow: quadrature[CYLINDER_OUTFLOW],
        blowby: quadrature[BLOWBY_MASS],
        last_cycle_blowby: simulation.state.last_cycle.expect("a completed cycle").blowby,
        trapped_mass: simulation.state.trapped_mass,
        boundaries: simulation.state.next_cycle_boundary,
        closings: simulation.state.next_inlet_valve_closing,
    }
}

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn one_long_step_three_cycle_steps_and_one_degree_steps_agree() {
    // 30 cycles (1 s at 3600 rpm) at a held 20 bar, three ways.
    let mut long = held_at(20e5, 0.0);
    long.do_step(0.0, 30.0 * CYCLE).unwrap();
    let mut by_cycles = held_at(20e5, 0.0);
    for k in 0..10 {
        by_cycles.do_step(k as f64 * 3.0 * CYCLE, 3.0 * CYCLE).unwrap();
    }
    let mut by_degrees = held_at(20e5, 0.0);
    for k in 0..21_600 {
        by_degrees.do_step(k as f64 * one_degree(), one_degree()).unwrap();
    }
    let reference = totals(&by_degrees);
    // Every event was processed: 30 boundaries after the one at the start, 30 closings.
    assert_eq!(reference.boundaries, 31);
    assert_eq!(reference.closings, 30);
    // The trapped mass is p V / (R T) at the closing: the same to round-off however the
    // steps fall (6.23 g at 20 bar, where a capped event list left 0).
    assert!((reference.trapped_mass - 6.23e-3).abs() < 0.01e-3, "{}", reference.trapped_mass);
    for (name, run) in [("one 1-s step", &long), ("3-cycle steps", &by_cycles)] {
        let other = totals(run);
        assert_eq!((other.boundaries, other.closings), (31, 30), "{name}");
        assert!(relative(other.trapped_mass, reference.trapped_mass) < 1e-12, "{name}: trapped mass");
        // Within the solver's tolerance (relative 1e-3 per step). Measured at the defaults
        // (starved inlets, the asperity barrier): 4e-6 to 2e-5 on the outflow, the blow-by
        // and the last cycle's blow-by (flooded: 5e-6). With the barrier at exponent 60 the
        // 1-s step was 1e-3 off, its long internal steps meeting the barrier's sensitivity.
        let (outflow, blowby) = (relative(other.outflow, reference.outflow), relative(other.blowby, reference.blowby));
        let last = relative(other.last_cycle_blowby, reference.last_cycle_blowby);
        println!("{name}: outflow {outflow:.2e}, blow-by {blowby:.2e}, last cycle's blow-by {last:.2e}");
        assert!(outflow < 1e-4 && blowby < 1e-4 && last < 1e-4, "{name}: {outflow:e} {blowby:e} {last:e}");
    }
}

#[test]
fn one_degree_steps_after_a_ten_second_step_read_every_cycle() {
    // Fuzzer finding 3: after a 10-s step, blow-by per cycle read 0 in half of the next
    // 1 440 one-degree steps and the trapped mass was off by up to 0.92 g.
    let mut simulation = held_at(20e5, 0.0);
    simulation.do_step(0.0, 10.0).unwrap();
    let trapped = simulation.state.trapped_mass;
    let per_cycle = simulation.state.last_cycle.unwrap().blowby;
    assert!(per_cycle > 0.0);
    for _ in 0..1440 {
        simulation.do_step(simulation.time(), one_degree()).unwrap();
        let cycle = simulation.state.last_cycle.unwrap();
        assert!(relative(cycle.blowby, per_cycle) < 0.05, "{} against {per_cycle}", cycle.blowby);
        assert!(relative(cycle.duration, CYCLE) < 1e-9, "cycle duration {}", cycle.duration);
        assert!(relative(simulation.state.trapped_mass, trapped) < 1e-12);
    }
}

#[test]
fn a_step_of_more_cycles_than_one_call_may_integrate_is_refused_whole() {
    let mut simulation = held_at(20e5, 0.0);
    let before = simulation.state;
    let step = (MAX_CYCLES_PER_STEP + 1.0) * CYCLE;
    match simulation.do_step(0.0, step) {
        Err(error @ StepError::TooManyCycles { .. }) => assert!(error.to_string().contains("split it"), "{error}"),
        other => panic!("expected TooManyCycles, got {other:?}"),
    }
    assert_eq!(simulation.state, before);
    simulation.do_step(0.0, one_degree()).unwrap();
}

#[test]
fn a_communication_point_that_is_not_a_number_or_off_the_instance_time_is_refused() {
    // Fuzzer finding 1: NaN compared false with the tolerance and the step went on.
    let mut simulation = held_at(20e5, 0.0);
    let before = simulation.state;
    for point in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 1e-3, -one_degree()] {
        match simulation.do_step(point, one_degree()) {
            Err(StepError::TimeMismatch { expected, .. }) => assert_eq!(expected, 0.0),
            other => panic!("point {point}: expected TimeMismatch, got {other:?}"),
        }
        assert_eq!(simulation.state, before, "point {point}");
    }
    // Drift of a master summing its steps is tolerated.
    simulation.do_step(1e-15, one_degree()).unwrap();
}

#[test]
fn an_input_ramp_that_leaves_its_range_inside_the_step_is_refused_and_the_state_kept() {
    // Fuzzer finding 2: derivatives took T_liner to -33 K, omega to 46 672 rad/s and p_cyl
    // to 4.6e10 Pa inside steps that returned OK.
    let h = one_degree();
    for (input, rate, end) in [
        (Input::LinerTemperature, -1e7, 430.0 - 1e7 * h),
        (Input::CrankSpeed, 1e9, OMEGA + 1e9 * h),
        (Input::CylinderPressure, 1e15, 20e5 + 1e15 * h),
        (Input::CrankcasePressure, -1e10, 1.013e5 - 1e10 * h),
        (Input::LandTemperature, 1e8, 470.0 + 1e8 * h),
    ] {
        let mut simulation = held_at(20e5, 0.0);
        simulation.set_input_rate(input, rate).unwrap();
        let before = simulation.state;
        match simulation.do_step(0.0, h) {
            Err(error @ StepError::RampLeavesRange { .. }) => {
                let message = error.to_string();
                assert!(message.contains(input.name()), "{message}");
                assert!(message.contains(&format!("{end}")), "{message} should name the end value {end}");
            }
            other => panic!("{input:?}: expected RampLeavesRange, got {other:?}"),
        }
        assert_eq!(simulation.state, before, "{input:?}: the refused step changed the state");
        // A derivative that stays in range goes through, and the input ends where it says.
        simulation.set_input_rate(input, 1e-3 * input.range().1).unwrap();
        let start = input.value(&simulation.state.inputs);
        simulation.do_step(0.0, h).unwrap();
        let expected = start + 1e-3 * input.range().1 * h;
        assert_eq!(input.value(&simulation.state.inputs), expected, "{input:?}");
        assert!(simulation.evaluate().pressures.iter().all(|p| p.is_finite()));
    }
}

#[test]
fn a_start_time_of_a_billion_seconds_steps_exactly_as_one_of_zero() {
    // Fuzzer finding 4: at a start time of 1e12 s a 1-degree step was below the time's
    // resolution and nothing moved. The integrator runs on time since the start, so the
    // run is the same bit for bit; only the master's time carries the offset.
    let trace = PressureTrace::reference().unwrap();
    let start = 1e9;
    let mut near = held_at(1.013e5, 0.0);
    let mut far = held_at(1.013e5, start);
    let h = one_degree();
    for k in 0..1440 {
        for simulation in [&mut near, &mut far] {
            trace.set_ramp(simulation, 1f64.to_radians(), h).unwrap();
        }
        near.do_step(k as f64 * h, h).unwrap();
        // As a master computes its points: start + k h, rounded at 1e9 s to 1.2e-7 s.
        far.do_step(start + k as f64 * h, h).unwrap();
    }
    assert_eq!(near.state.integrator, far.state.integrator);
    assert_eq!(near.state.theta, far.state.theta);
    assert!(near.state.theta > 4.0 * std::f64::consts::PI * 1.99, "the crank turned: {}", near.state.theta);
    assert_eq!(far.time(), start + near.time());
}

/// Sum of `step_mean(k) x h` over a reference cycle of 1-degree steps against the change of
/// quadrature `k`, and the sampled flows' sum for comparison.
#[test]
fn step_mean_flows_close_the_mass_and_enthalpy_balances_to_round_off() {
    let trace = PressureTrace::reference().unwrap();
    let mut simulation = held_at(1.013e5, 0.0);
    let h = one_degree();
    // Settle two cycles, then balance the third.
    for _ in 0..1440 {
        trace.set_ramp(&mut simulation, 1f64.to_radians(), h).unwrap();
        simulation.do_step(simulation.time(), h).unwrap();
    }
    assert_eq!(
        simulation.step_mean(CYLINDER_OUTFLOW) * h + simulation.state.step_start_quadrature[CYLINDER_OUTFLOW],
        simulation.state.integrator.quadrature[CYLINDER_OUTFLOW]
    );
    let start = simulation.state.integrator.quadrature;
    let mut summed = QuadratureState::zeros();
    let mut sampled_outflow = 0.0;
    let cp_t = {
        let gas = &simulation.parameters.gas;
        gas.heat_capacity_ratio / (gas.heat_capacity_ratio - 1.0) * gas.gas_constant * 470.0
    };
    for _ in 0..720 {
        trace.set_ramp(&mut simulation, 1f64.to_radians(), h).unwrap();
        simulation.do_step(simulation.time(), h).unwrap();
        for k in 0..QUADRATURES {
            summed[k] += simulation.step_mean(k) * h;
        }
        sampled_outflow += simulation.evaluate().cylinder_outflow() * h;
        // Two ways of computing the same flows: ring 1's gap, face and upper flank make the
        // cylinder's outflow, ring 3's gap, face and lower flank the blow-by, and the
        // enthalpy is c_p T_land times the outflow (T_land held).
        let mean = |k| simulation.step_mean(k);
        let outflow = mean(CYLINDER_OUTFLOW);
        let scale = outflow.abs().max(1e-9);
        let ring_one = mean(RING_GAP_MASS[0]) + mean(RING_FACE_MASS[0]) + mean(RING_UPPER_FLANK_MASS[0]);
        assert!((ring_one - outflow).abs() < 1e-9 * scale);
        let blowby = mean(BLOWBY_MASS);
        let ring_three = mean(RING_GAP_MASS[2]) + mean(RING_FACE_MASS[2]) + mean(RING_LOWER_FLANK_MASS[2]);
        // A step mean is a difference of running totals over the step: its round-off is that
        // of the totals, not of the mean. Ring 3's gap carries several milligrams back and
        // forth a cycle, so its total's last bits are worth 2e-17 kg/s of a 5e-9 kg/s mean.
        let totals = [RING_GAP_MASS[2], RING_FACE_MASS[2], RING_LOWER_FLANK_MASS[2], BLOWBY_MASS]
            .map(|k| simulation.state.integrator.quadrature[k].abs())
            .iter()
            .sum::<f64>();
        let round_off = 8.0 * f64::EPSILON * totals / h;
        assert!(
            (ring_three - blowby).abs() < 1e-9 * blowby.abs().max(1e-9) + round_off,
            "ring 3's paths {ring_three:e} kg/s, blow-by {blowby:e} kg/s"
        );
        assert!((mean(CYLINDER_ENTHALPY_OUTFLOW) - cp_t * outflow).abs() < 1e-9 * cp_t * scale);
    }
    let end = simulation.state.integrator.quadrature;
    for k in 0..QUADRATURES {
        let change = end[k] - start[k];
        assert!(
            (summed[k] - change).abs() <= 1e-12 * end[k].abs().max(1e-12),
            "quadrature {k}: {} against {change}",
            summed[k]
        );
    }
    let true_loss = end[CYLINDER_OUTFLOW] - start[CYLINDER_OUTFLOW];
    println!(
        "cylinder loss in the cycle: {:.4} mg from the means, {:.4} mg from 1-degree samples",
        true_loss * 1e6,
        sampled_outflow * 1e6
    );
}

#[test]
fn the_land_temperature_input_scales_the_land_pressures_as_an_ideal_gas() {
    let trace = PressureTrace::reference().unwrap();
    let mut simulation = held_at(1.013e5, 0.0);
    let h = one_degree();
    for _ in 0..400 {
        trace.set_ramp(&mut simulation, 1f64.to_radians(), h).unwrap();
        simulation.do_step(simulation.time(), h).unwrap();
    }
    let before = simulation.evaluate().pressures;
    simulation.set_input(Input::LandTemperature, 520.0).unwrap();
    let after = simulation.evaluate().pressures;
    // Same masses, same volumes: p = m R T / V moves with T at once.
    for k in 0..5 {
        assert!(relative(after[k] / before[k], 520.0 / 470.0) < 1e-12, "volume {k}");
    }
    // The run goes on at the new temperature. Against a twin kept at 470 K a cycle later:
    // the land pressures follow the cylinder and the crankcase, not the temperature, so the
    // warm pack holds less gas, about by the temperature ratio.
    let mut cold = held_at(1.013e5, 0.0);
    for _ in 0..400 {
        trace.set_ramp(&mut cold, 1f64.to_radians(), h).unwrap();
        cold.do_step(cold.time(), h).unwrap();
    }
    for _ in 0..720 {
        for s in [&mut simulation, &mut cold] {
            trace.set_ramp(s, 1f64.to_radians(), h).unwrap();
            s.do_step(s.time(), h).unwrap();
        }
    }
    let ratio = simulation.stored_mass() / cold.stored_mass();
    println!("stored mass warm / cold after a cycle: {ratio:.4} (temperature ratio {:.4})", 470.0 / 520.0);
    assert!(ratio < 0.97 && ratio > 0.85, "{ratio}");
    assert!(simulation.evaluate().pressures.iter().all(|p| p.is_finite() && *p > 0.0));
    simulation.set_input(Input::LandTemperature, 100.0).unwrap_err();
}
