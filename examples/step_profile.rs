//! Where the solver spends its steps over one periodic cycle of the reference case:
//! accepted and rejected steps per 30-degree window, beside the ring lifts, with the
//! cylinder pressure piecewise linear (value and derivative at each 1-degree point).
//! Run: `cargo run --release --example step_profile [-- JACOBIAN_REUSE_ERROR]
//! [name=value ...]` (parameters by their FMU names).

#[path = "support/cli.rs"]
mod cli;

use ringpack::cosim::{Inputs, Parameters, Simulation};
use ringpack::reference::PressureTrace;

fn main() {
    let trace = PressureTrace::reference().expect("reference trace");
    let omega = 3600.0 * std::f64::consts::PI / 30.0;
    let step = 1f64.to_radians() / omega;
    let mut parameters = Parameters::default();
    let (settings, named) = cli::arguments();
    cli::set_named(&mut parameters, &named);
    if let Some(error) = settings.first() {
        parameters.solver.jacobian_reuse_error = error.parse().unwrap();
    }
    let mut simulation = Simulation::new(parameters, Inputs { crank_speed: omega, ..Inputs::default() }, 0.0).unwrap();
    let mut windows = vec![(0u64, 0u64, [0.0f64; 3]); 24];
    for cycle in 0..4 {
        for degree in 0..720 {
            trace.set_ramp(&mut simulation, 1f64.to_radians(), step).unwrap();
            let before = simulation.statistics();
            simulation.do_step(simulation.time(), step).unwrap();
            if cycle == 3 {
                let after = simulation.statistics();
                let window = &mut windows[degree / 30];
                window.0 += after.accepted_steps - before.accepted_steps;
                window.1 += after.rejected_steps - before.rejected_steps;
                for ring in 0..3 {
                    let lift = simulation.ring_lift(ring) / simulation.parameters.rings[ring].groove_clearance;
                    window.2[ring] = window.2[ring].max(lift);
                }
            }
        }
    }
    println!("window deg   accepted rejected  max lift ring1 ring2 ring3");
    for (k, w) in windows.iter().enumerate() {
        println!(
            "{:4}-{:<4} {:9} {:8}       {:5.2} {:5.2} {:5.2}",
            k * 30,
            k * 30 + 30,
            w.0,
            w.1,
            w.2[0],
            w.2[1],
            w.2[2]
        );
    }
}
