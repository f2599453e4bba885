//! Film thickness, friction and loads of each ring over the last of CYCLES reference
//! cycles, every 5 degrees, with the solver steps each degree took (a quick look at the film
//! and where it costs). `FROM=a FINE=b` prints every degree in `[a, b)`.
//! Run: `cargo run --release --example film_trace [-- CYCLES]`.

use ringpack::cosim::{Inputs, Parameters, Simulation};
use ringpack::model::pack::FILM_GAP;
use ringpack::reference::PressureTrace;

fn main() {
    let cycles: usize = std::env::args().nth(1).map_or(3, |s| s.parse().expect("cycles"));
    let from: usize = std::env::var("FROM").map_or(0, |s| s.parse().unwrap());
    let trace = PressureTrace::reference().expect("reference trace");
    let omega = 3600.0 * std::f64::consts::PI / 30.0;
    let step = 1f64.to_radians() / omega;
    let mut simulation =
        Simulation::new(Parameters::default(), Inputs { crank_speed: omega, ..Inputs::default() }, 0.0).unwrap();
    println!("deg  steps   h1 um   h2 um   h3 um   F1 N    F2 N    F3 N   W_a1 N/m  lift1 lift2 lift3");
    for cycle in 0..cycles {
        for degree in 0..720 {
            trace.set_ramp(&mut simulation, 1f64.to_radians(), step).unwrap();
            let before = simulation.statistics();
            simulation.do_step(simulation.time(), step).unwrap();
            let after = simulation.statistics();
            if cycle + 1 == cycles
                && (degree % 5 == 0
                    || std::env::var("FINE").is_ok_and(|f| degree >= from && degree < f.parse::<usize>().unwrap()))
            {
                let e = simulation.evaluate();
                let core = simulation.state.integrator.core;
                let lift = |r: usize| simulation.ring_lift(r) / simulation.parameters.rings[r].groove_clearance;
                println!(
                    "{degree:3} {:5} {:7.3} {:7.3} {:7.3} {:7.2} {:7.2} {:7.2} {:9.1} {:5.2} {:5.2} {:5.2} pg1 {:.3e} hdot1 {:.3e}",
                    after.accepted_steps + after.rejected_steps - before.accepted_steps - before.rejected_steps,
                    core[FILM_GAP[0]] * 1e6,
                    core[FILM_GAP[1]] * 1e6,
                    core[FILM_GAP[2]] * 1e6,
                    e.rings[0].friction_force,
                    e.rings[1].friction_force,
                    e.rings[2].friction_force,
                    e.rings[0].film.asperity_load,
                    lift(0),
                    lift(1),
                    lift(2),
                    e.pressures[0],
                    e.rings[0].film.gap_rate
                );
            }
        }
    }
}
