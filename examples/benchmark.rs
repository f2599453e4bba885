//! Real-time factor of the reference case (SK-MDF300, 3600 rpm, full load) at 1-degree
//! communication steps, the solver's work per cycle, and the cost of a bare `fmi2DoStep`.
//! Run: `cargo run --release --example benchmark`. Prints medians of repeated runs.

use std::time::Instant;

use ringpack::model::{Input, Inputs, Parameters, Simulation};
use ringpack::reference::PressureTrace;


fn main() {
    let trace = PressureTrace::reference().expect("tests/data/reference_cylinder_pressure.csv");
    let omega = 3600.0 * std::f64::consts::PI / 30.0;
    let step = 1f64.to_radians() / omega;
    let steps_per_cycle = 720;
    // Optional overrides for exploring the solver's knobs: --rtol X --jacobian-age N.
    let mut parameters = Parameters::default();
    let mut cycles = 10;
    let mut runs = 5;
    let arguments: Vec<String> = std::env::args().collect();
    for pair in arguments[1..].chunks(2) {
        match (pair[0].as_str(), pair.get(1)) {
            ("--rtol", Some(value)) => {
                parameters.solver.relative_tolerance = value.parse().unwrap();
                parameters.solver.absolute_tolerance_factor = parameters.solver.relative_tolerance;
            }
            ("--quiet-error", Some(value)) => parameters.solver.jacobian_reuse_error = value.parse().unwrap(),
            ("--jacobian-age", Some(value)) => parameters.solver.jacobian_max_age = value.parse().unwrap(),
            ("--cycles", Some(value)) => cycles = value.parse().unwrap(),
            ("--runs", Some(value)) => runs = value.parse().unwrap(),
            ("--lu-ratio", Some(value)) => parameters.solver.lu_reuse_ratio = value.parse().unwrap(),
            _ => panic!("usage: benchmark [--rtol X] [--jacobian-age N] [--lu-ratio R] [--cycles N] [--runs N]"),
        }
    }
    let mut wall_times = Vec::new();
    let mut last = None;
    for _ in 0..runs {
        let mut simulation = Simulation::new(parameters, Inputs { crank_speed: omega, ..Inputs::default() }, 0.0).unwrap();
        let started = Instant::now();
        let mut per_cycle = Vec::new();
        for cycle in 0..cycles {
            for k in 0..steps_per_cycle {
                let theta = simulation.state.theta;
                simulation.set_input(Input::CylinderPressure, trace.pressure(theta)).unwrap();
                let next = trace.pressure(theta + 1f64.to_radians());
                simulation.set_input_rate(Input::CylinderPressure, (next - trace.pressure(theta)) / step).unwrap();
                let time = simulation.time();
                if let Err(error) = simulation.do_step(time, step) {
                    panic!("cycle {cycle} step {k}: {error}");
                }
            }
            per_cycle.push((simulation.state.last_cycle, simulation.statistics()));
        }
        wall_times.push(started.elapsed().as_secs_f64());
        last = Some((simulation, per_cycle));
    }
    wall_times.sort_by(f64::total_cmp);
    let median = wall_times[wall_times.len() / 2];
    let simulated = cycles as f64 * 4.0 * std::f64::consts::PI / omega;
    let (simulation, per_cycle) = last.unwrap();
    let statistics = simulation.statistics();
    println!("reference case, {cycles} cycles at 1-degree steps ({} doStep calls)", cycles * steps_per_cycle);
    println!("wall time median of {} runs: {:.4} s, simulated {:.4} s", wall_times.len(), median, simulated);
    println!("real-time factor: {:.1}", simulated / median);
    println!(
        "per cycle: {:.0} accepted steps, {:.0} rejected, {:.0} RHS evaluations, {:.0} Jacobians, {:.0} LU",
        statistics.accepted_steps as f64 / cycles as f64,
        statistics.rejected_steps as f64 / cycles as f64,
        statistics.rhs_evaluations as f64 / cycles as f64,
        statistics.jacobian_evaluations as f64 / cycles as f64,
        statistics.lu_factorisations as f64 / cycles as f64
    );
    let settled: Vec<f64> = per_cycle.iter().skip(3).filter_map(|(totals, _)| totals.map(|t| t.blowby * 1e6)).collect();
    if !settled.is_empty() {
        let mean = settled.iter().sum::<f64>() / settled.len() as f64;
        let spread = (settled.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / settled.len() as f64).sqrt();
        println!("blow-by from cycle 4 on: mean {mean:.4} mg/cycle, cycle-to-cycle std {spread:.4} mg");
    }
    for (cycle, (totals, _)) in per_cycle.iter().enumerate() {
        if let Some(totals) = totals {
            println!(
                "cycle {:2}: blow-by {:.3} mg, blow-back {:.3} mg, crevice return {:.3} mg, trapped {:.3} g",
                cycle + 1,
                totals.blowby * 1e6,
                totals.blowback * 1e6,
                totals.crevice_return * 1e6,
                simulation.state.trapped_mass * 1e3
            );
        }
    }
}
