//! The short run behind `tests/bitwise_reference.rs` and `examples/bitwise_reference.rs`
//! (shared by `#[path]`, so that the test checks exactly what the example writes): ten
//! cycles of the reference case (SK-MDF300, 3600 rpm, full load, the checked-in pressure
//! trace) at 1-degree communication steps through the `Simulation` API, and the figures a
//! regression run would compare, by name.
//!
//! Ten cycles, because a last-bit difference takes cycles to grow through the ring
//! dynamics. Measured with the model on glibc's libm, on one host, its FMA variants against
//! the plain ones (`GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX2,-FMA`): the figures agree bit for
//! bit through cycle 5, part in the last bits of cycle 6, and by 1e-4 (land pressures, ring
//! lifts, 7 of 10 600 steps) after cycle 10. Two seconds in the test profile.

use ringpack::cosim::{Inputs, Parameters, Simulation};
use ringpack::model::pack::{BLOWBY_MASS, CYLINDER_OUTFLOW, FILM_GAP, FRICTION_WORK, RING_LIFT};
use ringpack::model::RING_COUNT;
use ringpack::reference::PressureTrace;

/// Where the checked-in figures live.
pub const DATA_FILE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/bitwise_reference.txt");

pub const CYCLES: usize = 10;

/// The run's figures over `cycles` cycles, in a fixed order.
pub fn run(cycles: usize) -> Vec<(String, f64)> {
    let omega = 3600.0 * std::f64::consts::PI / 30.0;
    let (angle, step) = (1f64.to_radians(), 1f64.to_radians() / omega);
    let trace = PressureTrace::reference().expect("tests/data/reference_cylinder_pressure.csv");
    let inputs = Inputs { crank_speed: omega, ..Inputs::default() };
    let mut simulation = Simulation::new(Parameters::default(), inputs, 0.0).expect("default parameters");
    let mut figures = Vec::new();
    for cycle in 1..=cycles {
        for _ in 0..720 {
            trace.set_ramp(&mut simulation, angle, step).expect("trace pressure in range");
            simulation.do_step(simulation.time(), step).unwrap_or_else(|e| panic!("cycle {cycle}: {e}"));
        }
        let quadrature = simulation.state.integrator.quadrature;
        figures.push((format!("cycle{cycle}.blowby_mass"), quadrature[BLOWBY_MASS]));
    }
    let quadrature = simulation.state.integrator.quadrature;
    let core = simulation.state.integrator.core;
    let evaluation = simulation.evaluate();
    figures.push(("end.cylinder_outflow_mass".into(), quadrature[CYLINDER_OUTFLOW]));
    figures.push(("end.friction_work".into(), quadrature[FRICTION_WORK]));
    for (k, name) in ["groove1", "land2", "groove2", "land3", "groove3"].iter().enumerate() {
        figures.push((format!("end.{name}_pressure"), evaluation.pressures[k]));
    }
    for i in 0..RING_COUNT {
        figures.push((format!("end.ring{}.lift", i + 1), core[RING_LIFT[i]]));
        figures.push((format!("end.ring{}.film", i + 1), core[FILM_GAP[i]]));
        figures.push((format!("end.ring{}.twist", i + 1), evaluation.rings[i].twist));
    }
    figures.push(("end.accepted_steps".into(), simulation.statistics().accepted_steps as f64));
    figures
}

/// The file's text: `name 0x<bits> value` per line, after a header saying how to rewrite it.
pub fn format(figures: &[(String, f64)]) -> String {
    let mut text = String::from(
        "# Bits of a 10-cycle reference run (tests/bitwise/mod.rs); `name f64::to_bits value`.\n\
         # Rewrite only for an intended change of the numbers:\n\
         # cargo run --release --example bitwise_reference -- --write\n",
    );
    for (name, value) in figures {
        text.push_str(&format!("{name} {:#018x} {value:e}\n", value.to_bits()));
    }
    text
}

/// The figures of a file written by [`format`].
pub fn parse(text: &str) -> Vec<(String, f64)> {
    text.lines()
        .filter(|line| !line.starts_with('#') && !line.trim().is_empty())
        .map(|line| {
            let mut fields = line.split_whitespace();
            let name = fields.next().expect("a name").to_string();
            let bits = fields.next().and_then(|b| b.strip_prefix("0x")).expect("0x bits");
            (name, f64::from_bits(u64::from_str_radix(bits, 16).expect("hex bits")))
        })
        .collect()
}
