//! Per-cycle blow-by of the reference case for solver settings given on the command line
//! (`rtol reuse_error cycles [order]`, order 2 = ROS2S by default, 3 = ROS34PW2): which
//! periodic orbit a setting settles on.
//! Run: `cargo run --release --example orbit_check -- 1e-3 0.02 12`.

use ringpack::cosim::simulation::{Inputs, Simulation};
use ringpack::cosim::Parameters;
use ringpack::reference::PressureTrace;

fn main() {
    let args: Vec<f64> = std::env::args().skip(1).map(|a| a.parse().expect("number")).collect();
    let (rtol, reuse, cycles) = (args[0], args[1], args[2] as usize);
    let trace = PressureTrace::reference().expect("reference trace");
    let omega = 3600.0 * std::f64::consts::PI / 30.0;
    let step = 1f64.to_radians() / omega;
    let mut parameters = Parameters::default();
    parameters.solver.relative_tolerance = rtol;
    parameters.solver.absolute_tolerance_factor = rtol;
    parameters.solver.jacobian_reuse_error = reuse;
    parameters.solver.order = args.get(3).copied().unwrap_or(2.0);
    if reuse == 0.0 {
        parameters.solver.jacobian_max_age = 1;
    }
    let mut simulation = Simulation::new(parameters, Inputs { crank_speed: omega, ..Inputs::default() }, 0.0).unwrap();
    let mut line = String::new();
    for _ in 0..cycles {
        for _ in 0..720 {
            trace.set_ramp(&mut simulation, 1f64.to_radians(), step).unwrap();
            simulation.do_step(simulation.time(), step).unwrap();
        }
        let blowby = simulation.state.last_cycle.map_or(0.0, |c| c.blowby);
        line += &format!(" {:.3}", blowby * 1e6);
    }
    println!("order {} rtol {rtol:e} reuse {reuse}: blow-by per cycle [mg]{line}", parameters.solver.order);
}
