//! What held inputs cost against interpolated ones, and what reconstructing them gains: the
//! reference trace at 1-degree steps over `--cycles` cycles (default 40), with `p_cyl` given
//! as masters without input derivatives give it (held over each step) and as
//! `examples/reference_run.py` gives it (with its slope): per mode the mean blow-by from
//! cycle 4 on, its cycle-to-cycle spread and range, the first cycle's land pressures against
//! the interpolated run's (largest difference sample by sample, of the peak), and the
//! solver's steps per cycle.
//!
//! Run: `cargo run --release --example held_inputs [-- --cycles N --step-degrees D
//! name=value ...]`. A benchmark, not a test.

#[path = "support/cli.rs"]
mod cli;

use ringpack::cosim::{Input, Inputs, Parameters, Simulation};
use ringpack::reference::PressureTrace;

const OMEGA: f64 = 3600.0 * std::f64::consts::PI / 30.0;

struct Run {
    blowby: Vec<f64>,
    land2: Vec<f64>,
    land3: Vec<f64>,
    steps: f64,
}

fn run(parameters: Parameters, trace: &PressureTrace, cycles: usize, degrees: f64, held: bool) -> Run {
    let per_cycle = (720.0 / degrees).round() as usize;
    let (angle, step) = (degrees.to_radians(), degrees.to_radians() / OMEGA);
    let inputs = Inputs { crank_speed: OMEGA, ..Inputs::default() };
    let mut simulation = Simulation::new(parameters, inputs, 0.0).expect("valid parameters");
    let (mut blowby, mut land2, mut land3) = (Vec::new(), Vec::new(), Vec::new());
    for cycle in 0..cycles {
        for k in 0..per_cycle {
            let theta = k as f64 * angle;
            let pressure = trace.pressure(theta);
            simulation.set_input(Input::CylinderPressure, pressure).unwrap();
            if !held {
                let slope = (trace.pressure(theta + angle) - pressure) / step;
                simulation.set_input_rate(Input::CylinderPressure, slope).unwrap();
            }
            simulation.do_step(simulation.time(), step).unwrap_or_else(|e| panic!("cycle {cycle}: {e}"));
            if cycle == 0 {
                let evaluation = simulation.evaluate();
                land2.push(evaluation.pressures[1]);
                land3.push(evaluation.pressures[3]);
            }
        }
        blowby.push(simulation.state.last_cycle.map_or(0.0, |c| c.blowby));
    }
    let statistics = simulation.statistics();
    let steps = (statistics.accepted_steps + statistics.rejected_steps) as f64 / cycles as f64;
    Run { blowby, land2, land3, steps }
}

fn deviation(ours: &[f64], reference: &[f64]) -> f64 {
    let peak = reference.iter().cloned().fold(0.0, f64::max);
    ours.iter().zip(reference).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max) / peak
}

fn main() {
    let trace = PressureTrace::reference().expect("reference trace");
    let (settings, named) = cli::arguments();
    let mut cycles = 40;
    let mut degrees = 1.0;
    for pair in settings.chunks(2) {
        match (pair[0].as_str(), pair.get(1)) {
            ("--cycles", Some(value)) => cycles = value.parse().expect("--cycles N"),
            ("--step-degrees", Some(value)) => degrees = value.parse().expect("--step-degrees D"),
            (other, _) => panic!("unknown option {other}"),
        }
    }
    let mut parameters = Parameters::default();
    cli::set_named(&mut parameters, &named);
    let reference = run(parameters, &trace, cycles, degrees, false);
    let held = run(parameters, &trace, cycles, degrees, true);
    for (name, r) in [("interpolated", &reference), ("held", &held)] {
        let settled = &r.blowby[3..];
        let mean = settled.iter().sum::<f64>() / settled.len() as f64;
        let spread = (settled.iter().map(|b| (b - mean).powi(2)).sum::<f64>() / settled.len() as f64).sqrt();
        let (low, high) = settled.iter().fold((f64::INFINITY, 0f64), |(l, h), &b| (l.min(b), h.max(b)));
        println!(
            "{name:>12}: blow-by from cycle 4 on {:.4} mg (spread {:.4}, {:.3}-{:.3}); first cycle land 2 {:.2e}, \
             land 3 {:.2e} of the peak off the interpolated run; {:.0} steps a cycle",
            mean * 1e6,
            spread * 1e6,
            low * 1e6,
            high * 1e6,
            deviation(&r.land2, &reference.land2),
            deviation(&r.land3, &reference.land3),
            r.steps
        );
    }
}
