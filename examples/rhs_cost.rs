//! Cost of one right-hand side, one linearisation and the three rings' film look-ups at a mid-stroke
//! state of the reference case (medians of 7 batches). A benchmark, not a test.
//! Run: `cargo run --release --example rhs_cost`.

use ringpack::cosim::InputRamp;
use ringpack::cosim::{Input, Inputs, Parameters, Simulation};
use ringpack::model::pack::{PackSystem, RingVariables, FILM_GAP};
use ringpack::reference::PressureTrace;
use ringpack::solver::OdeSystem;
use std::hint::black_box;
use std::time::Instant;

fn median_ns(mut batch: impl FnMut() -> f64, repeats: usize) -> f64 {
    let mut samples: Vec<f64> = (0..7)
        .map(|_| {
            let start = Instant::now();
            let mut sink = 0.0;
            for _ in 0..repeats {
                sink += batch();
            }
            black_box(sink);
            start.elapsed().as_secs_f64() * 1e9 / repeats as f64
        })
        .collect();
    samples.sort_by(f64::total_cmp);
    samples[3]
}

fn main() {
    let trace = PressureTrace::reference().expect("reference trace");
    let omega = 3600.0 * std::f64::consts::PI / 30.0;
    let step = 1f64.to_radians() / omega;
    let mut simulation =
        Simulation::new(Parameters::default(), Inputs { crank_speed: omega, ..Inputs::default() }, 0.0).unwrap();
    for degree in [30usize, 90, 370, 450] {
        while simulation.state.theta < (720.0 * 2.0 + degree as f64).to_radians() {
            let theta = simulation.state.theta;
            simulation.set_input(Input::CylinderPressure, trace.pressure(theta)).unwrap();
            simulation.do_step(simulation.time(), step).unwrap();
        }
        let core = simulation.state.integrator.core;
        let theta = simulation.state.theta;
        let ramp = InputRamp::held(simulation.time(), theta, omega, (trace.pressure(theta), 1.013e5), (0.0045, 1e-8));
        let system = PackSystem::new(&simulation.constants, ramp, simulation.state.twist_start);
        let time = simulation.time();
        let rhs = median_ns(|| system.rhs(black_box(time), black_box(&core)).0[0], 20_000);
        let linearisation =
            median_ns(|| system.linearisation(black_box(time), black_box(&core)).core_by_core[(0, 0)], 5_000);
        let variables = FILM_GAP.map(|state| RingVariables {
            above: 3e5,
            groove: 3e5,
            below: 2e5,
            lift: 0.0,
            lift_rate: 0.0,
            film: core[state],
        });
        let films = median_ns(
            || {
                simulation.constants.ring_films(black_box(&variables), -10.0, (0.0045, 1e-8), Some([1e-6; 3]))[0]
                    .friction
            },
            50_000,
        );
        println!("{degree:4} deg: rhs {rhs:6.0} ns, linearisation {linearisation:6.0} ns, the three rings' films {films:5.0} ns");
    }
}
