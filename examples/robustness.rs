//! Operating points away from the reference case, to find where the model or its solver
//! struggles: engine speed, load (cylinder pressure scaled), communication step, a speed
//! ramp. Prints blow-by per cycle and the solver's work; exits non-zero on a failure.
//! Run: `cargo run --release --example robustness`.

use ringpack::cosim::{Input, Inputs, Parameters, Simulation};
use ringpack::reference::PressureTrace;

struct Case {
    name: &'static str,
    rpm: f64,
    load: f64,
    step_degrees: f64,
    /// rpm per second of speed change.
    ramp: f64,
}

fn main() {
    let trace = PressureTrace::reference().expect("reference trace");
    let cases = [
        Case { name: "reference", rpm: 3600.0, load: 1.0, step_degrees: 1.0, ramp: 0.0 },
        Case { name: "idle speed", rpm: 1000.0, load: 0.6, step_degrees: 1.0, ramp: 0.0 },
        Case { name: "low speed full load", rpm: 1500.0, load: 1.0, step_degrees: 1.0, ramp: 0.0 },
        Case { name: "over-speed", rpm: 4500.0, load: 1.0, step_degrees: 1.0, ramp: 0.0 },
        Case { name: "overload 130 %", rpm: 3600.0, load: 1.3, step_degrees: 1.0, ramp: 0.0 },
        Case { name: "motoring 20 %", rpm: 3600.0, load: 0.2, step_degrees: 1.0, ramp: 0.0 },
        Case { name: "coarse 10-deg steps", rpm: 3600.0, load: 1.0, step_degrees: 10.0, ramp: 0.0 },
        Case { name: "fine 0.1-deg steps", rpm: 3600.0, load: 1.0, step_degrees: 0.1, ramp: 0.0 },
        Case { name: "acceleration 2000 rpm/s", rpm: 2000.0, load: 1.0, step_degrees: 1.0, ramp: 2000.0 },
    ];
    let mut failures = 0;
    for case in &cases {
        let omega = case.rpm * std::f64::consts::PI / 30.0;
        let inputs = Inputs { crank_speed: omega, ..Inputs::default() };
        let mut simulation = Simulation::new(Parameters::default(), inputs, 0.0).unwrap();
        let cycles = 6;
        let mut outcome = Ok(());
        let started = std::time::Instant::now();
        'run: while simulation.state.theta < cycles as f64 * 4.0 * std::f64::consts::PI {
            let theta = simulation.state.theta;
            let omega_now = simulation.state.inputs.crank_speed;
            let step = case.step_degrees.to_radians() / omega_now;
            // Scale the pressure rise above 1 bar with the load.
            let pressure = |angle: f64| 1.0e5 + case.load * (trace.pressure(angle) - 1.0e5);
            let p = pressure(theta);
            simulation.set_input(Input::CylinderPressure, p).unwrap();
            simulation
                .set_input_rate(Input::CylinderPressure, (pressure(theta + case.step_degrees.to_radians()) - p) / step)
                .unwrap();
            if case.ramp != 0.0 {
                simulation.set_input_rate(Input::CrankSpeed, case.ramp * std::f64::consts::PI / 30.0).unwrap();
            }
            if let Err(error) = simulation.do_step(simulation.time(), step) {
                outcome = Err(format!("{error} at {:.1} deg", theta.to_degrees()));
                break 'run;
            }
        }
        let statistics = simulation.statistics();
        let cycles_done = (simulation.state.theta / (4.0 * std::f64::consts::PI)).floor().max(1.0);
        match outcome {
            Ok(()) => println!(
                "{:26} blow-by {:7.3} mg/cycle ({:5.2} % of trapped), {:5.0} steps/cycle, {:4.0} rejected, {:6.1} ms",
                case.name,
                simulation.state.last_cycle.map_or(0.0, |c| c.blowby) * 1e6,
                simulation.state.last_cycle.map_or(0.0, |c| c.blowby) / simulation.state.trapped_mass.max(1e-12)
                    * 100.0,
                statistics.accepted_steps as f64 / cycles_done,
                statistics.rejected_steps as f64 / cycles_done,
                started.elapsed().as_secs_f64() * 1e3
            ),
            Err(message) => {
                failures += 1;
                println!("{:26} FAILED: {message}", case.name);
            }
        }
    }
    if failures > 0 {
        std::process::exit(1);
    }
}
