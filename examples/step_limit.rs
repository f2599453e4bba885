//! The communication-step limit (issue 12, item 4): the largest communication step, in
//! crank degrees, at which the settled blow-by of the reference case stays within 1 % of
//! its 0.25-degree result, for held and for interpolated cylinder pressure.
//!
//! Method. The reference case (SK-MDF300, 3600 rpm, full load, `src/reference.rs`'s trace,
//! default parameters) is driven through `Simulation` as a master drives the FMU: at each
//! communication point the cylinder pressure is set to the trace's value at the current
//! crank angle, and then either
//! - held: no derivative, so the pressure is constant over the step (a staircase), or
//! - interpolated: the derivative is the slope to the trace's value one step later (as the
//!   README's example and `PressureTrace::set_ramp` do), so the pressure is piecewise linear.
//!
//! Every step divides 720 degrees, so each cycle sees the same sample points; where those
//! points sit against the pressure peak (7 degrees after firing TDC) matters at coarse
//! steps, so each step is run on four grids: through firing TDC, and shifted to start 1/4,
//! 1/2 and 3/4 of a step before it (`theta_start`, as a master would set it). Each run lasts
//! `--cycles` cycles (60); the first `--settle` (20) are dropped and the settled figures are
//! means over the rest (cycles 21-60), with the spread (min and max over those cycles) of
//! `last_cycle.blowby` (firing TDC to firing TDC). Why 20 and not the README's seven: on some
//! grids the settling swing (a two-cycle alternation of about +4 % and +16 %) lasts to cycle
//! 16, even at 0.25-degree steps; from cycle 21 on, the fine steps stay within 0.6 % cycle
//! by cycle.
//!
//! The land peaks are the model's own peaks, not the master's samples of them: in the
//! settled cycles every communication step from 20 degrees before to 200 degrees after
//! firing TDC (the peaks sit at 22 and 50 degrees) is also run on a fork of the simulation
//! (the same state and kept Jacobian, `Simulation::restore`) in 0.25-degree sub-steps with
//! the same input (held, or the same ramp), and the land pressures are read at every
//! sub-step; the fork is thrown away, so the main run is what a master with that step gets.
//!
//! The reference for both kinds of input is the interpolated 0.25-degree run through firing
//! TDC (the closest to the continuous trace, itself sampled every 0.1 degree); the held and
//! the shifted 0.25-degree runs are in the table against it. A step passes when its mean
//! settled blow-by is within 1 % of the reference on every grid; strictly, when in addition
//! no settled cycle is more than 5 % from it. The second test is there because coarse steps
//! push the pack onto other orbits in bursts (a cycle at -15 %, then +14 %, +3 %) whose cycles
//! cancel in the mean: a mean inside 1 % with such bursts is luck, not accuracy. The limit is
//! the largest step before the first failing one (steps in increasing order); a later step
//! that passes again is reported but does not raise the limit.
//!
//! Run: `cargo run --release --example step_limit [-- --cycles N --settle N --steps
//! 0.25,0.5,1,... --phases 0,0.25,...]` (about a minute on two cores: held and interpolated
//! runs on one thread each). `STEP_LIMIT_TRACE=1` also prints every run's per-cycle blow-by
//! to stderr.

use std::time::Instant;

use ringpack::cosim::{Input, Inputs, Parameters, Simulation};
use ringpack::reference::PressureTrace;

const OMEGA: f64 = 3600.0 * std::f64::consts::PI / 30.0;
const FOUR_PI: f64 = 4.0 * std::f64::consts::PI;
const REFERENCE_STEP: f64 = 0.25;
const PROBE_STEP: f64 = 0.25;
const TOLERANCE: f64 = 0.01;
/// A settled cycle further than this from the reference is an excursion to another orbit.
const EXCURSION: f64 = 0.05;
/// Where the land peaks are probed (degrees after firing TDC): the peaks of the reference
/// case sit well inside; elsewhere the communication points alone count.
const PROBE_WINDOW: (f64, f64) = (-20.0, 200.0);

/// Settled per-cycle figures of one run: blow-by (kg), land 2 and land 3 peaks (Pa).
#[derive(Clone, Debug, Default)]
struct Settled {
    blowby: Vec<f64>,
    land2: Vec<f64>,
    land3: Vec<f64>,
    /// The step at which the solver refused, if it did.
    failure: Option<String>,
}

fn mean(values: &[f64]) -> f64 {
    values.iter().sum::<f64>() / values.len() as f64
}

fn min_max(values: &[f64]) -> (f64, f64) {
    values.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| (lo.min(v), hi.max(v)))
}

fn run(
    trace: &PressureTrace,
    step_degrees: f64,
    interpolate: bool,
    phase: f64,
    cycles: usize,
    settle: usize,
) -> Settled {
    let one_degree = 1f64.to_radians() / OMEGA;
    let (angle, step) = (step_degrees.to_radians(), step_degrees * one_degree);
    let probe_count = (step_degrees / PROBE_STEP).round().max(1.0) as usize;
    let probe_step = step / probe_count as f64;
    // A grid shifted by `phase` steps: its points sit `phase * step` before each firing TDC.
    let theta_start = if phase == 0.0 { 0.0 } else { FOUR_PI - phase * angle };
    let mut parameters = Parameters::default();
    parameters.theta_start = theta_start;
    // Cycle k runs from firing TDC at 720 k degrees to the next; cycle number 1 is the first
    // whole one.
    let cycle_index = |theta: f64| (theta / FOUR_PI - 1e-12).floor() as i64;
    let first_index = (parameters.theta_start / FOUR_PI - 1e-12).ceil() as i64;
    let number = |index: i64| (index - first_index + 1).max(0) as usize;
    let inputs = Inputs { crank_speed: OMEGA, ..Inputs::default() };
    let mut simulation = Simulation::new(parameters, inputs, 0.0).expect("valid parameters");
    let mut probe = Simulation::new(parameters, inputs, 0.0).expect("valid parameters");
    let mut settled = Settled::default();
    let (mut land2, mut land3) = (vec![f64::NEG_INFINITY; cycles + 1], vec![f64::NEG_INFINITY; cycles + 1]);
    // Where the last settled cycle's peaks were (degrees after firing TDC), for the trace.
    let mut peak_angles = [0.0; 2];
    let mut record = |theta: f64, pressures: [f64; 5]| {
        let n = number(cycle_index(theta));
        if n <= cycles {
            let after_tdc = theta.to_degrees().rem_euclid(720.0);
            if pressures[1] > land2[n] {
                land2[n] = pressures[1];
                if n == cycles {
                    peak_angles[0] = after_tdc;
                }
            }
            if pressures[3] > land3[n] {
                land3[n] = pressures[3];
                if n == cycles {
                    peak_angles[1] = after_tdc;
                }
            }
        }
    };
    loop {
        let theta = simulation.state.theta;
        let boundaries = simulation.state.next_cycle_boundary;
        let pressure = trace.pressure(theta);
        let rate = (trace.pressure(theta + angle) - pressure) / step;
        simulation.set_input(Input::CylinderPressure, pressure).unwrap();
        if interpolate {
            simulation.set_input_rate(Input::CylinderPressure, rate).unwrap();
        }
        let after_tdc = theta.to_degrees().rem_euclid(720.0);
        let in_window = !(PROBE_WINDOW.1..720.0 + PROBE_WINDOW.0).contains(&after_tdc);
        if in_window && number(cycle_index(theta)) >= settle {
            // The model's land pressures inside the step, on a fork that is thrown away.
            probe.restore(simulation.state, simulation.jacobian());
            for _ in 0..probe_count {
                if interpolate {
                    probe.set_input_rate(Input::CylinderPressure, rate).unwrap();
                }
                if probe.do_step(probe.time(), probe_step).is_err() {
                    break;
                }
                record(probe.state.theta, probe.evaluate().pressures);
            }
        }
        if let Err(error) = simulation.do_step(simulation.time(), step) {
            settled.failure = Some(format!("cycle {}: {error}", number(cycle_index(theta))));
            return settled;
        }
        record(simulation.state.theta, simulation.evaluate().pressures);
        if simulation.state.next_cycle_boundary != boundaries {
            if let Some(totals) = simulation.state.last_cycle {
                let n = number(simulation.state.next_cycle_boundary - 2);
                if n > settle {
                    settled.blowby.push(totals.blowby);
                }
                if n >= cycles {
                    break;
                }
            }
        }
    }
    if std::env::var_os("STEP_LIMIT_TRACE").is_some() {
        let line: Vec<String> = settled.blowby.iter().map(|b| format!("{:.3}", b * 1e6)).collect();
        let kind = if interpolate { "interpolated" } else { "held" };
        let [at2, at3] = peak_angles;
        eprintln!("{step_degrees} deg {kind}, grid {phase} step: blow-by [mg] {}; last land peaks at {at2:.2} and {at3:.2} deg", line.join(" "));
    }
    settled.land2 = land2[settle + 1..=cycles].to_vec();
    settled.land3 = land3[settle + 1..=cycles].to_vec();
    settled
}

fn deviation(value: f64, reference: f64) -> f64 {
    100.0 * (value / reference - 1.0)
}

/// The largest step before the first one that fails, and the steps beyond it that pass.
fn limit(steps: &[f64], passes: &[bool]) -> (Option<f64>, Vec<f64>) {
    let first_failure = passes.iter().position(|&p| !p).unwrap_or(steps.len());
    let limit = first_failure.checked_sub(1).map(|k| steps[k]);
    let later: Vec<f64> = (first_failure..steps.len()).filter(|&k| passes[k]).map(|k| steps[k]).collect();
    (limit, later)
}

fn main() {
    let started = Instant::now();
    let mut cycles = 60;
    let mut settle = 20;
    let mut steps: Vec<f64> = vec![0.25, 0.5, 1.0, 1.5, 2.0, 3.0, 4.0, 5.0, 6.0, 7.2, 8.0, 9.0, 10.0, 12.0, 14.4];
    let mut phases: Vec<f64> = vec![0.0, 0.25, 0.5, 0.75];
    let arguments: Vec<String> = std::env::args().skip(1).collect();
    let list = |value: &str, what: &str| -> Vec<f64> {
        value.split(',').map(|s| s.parse().unwrap_or_else(|_| panic!("{what} X,Y,..."))).collect()
    };
    for pair in arguments.chunks(2) {
        let value = pair.get(1).map(String::as_str).unwrap_or("");
        match pair[0].as_str() {
            "--cycles" => cycles = value.parse().expect("--cycles N"),
            "--settle" => settle = value.parse().expect("--settle N"),
            "--steps" => steps = list(value, "--steps"),
            "--phases" => phases = list(value, "--phases"),
            other => panic!("unknown option {other}; see the doc comment of examples/step_limit.rs"),
        }
    }
    assert!(settle < cycles, "--settle must leave settled cycles");
    assert!(phases.iter().all(|p| (0.0..1.0).contains(p)), "phases are fractions of a step in [0, 1)");
    for &d in &steps {
        let n = 720.0 / d;
        assert!(d > 0.0 && (n - n.round()).abs() < 1e-9, "step {d} must divide 720 degrees");
    }
    if !steps.contains(&REFERENCE_STEP) {
        steps.push(REFERENCE_STEP);
    }
    steps.sort_by(f64::total_cmp);
    if !phases.contains(&0.0) {
        phases.insert(0, 0.0);
    }
    let trace = PressureTrace::reference().expect("tests/data/reference_cylinder_pressure.csv");

    // Held on one thread, interpolated on the other; results[step][phase].
    let all = |interpolate: bool| -> Vec<Vec<Settled>> {
        steps
            .iter()
            .map(|&d| phases.iter().map(|&p| run(&trace, d, interpolate, p, cycles, settle)).collect())
            .collect()
    };
    let (held, interpolated) = std::thread::scope(|scope| {
        let held = scope.spawn(|| all(false));
        let interpolated = all(true);
        (held.join().expect("held runs"), interpolated)
    });

    let reference = &interpolated[steps.iter().position(|&d| d == REFERENCE_STEP).unwrap()][0];
    let (reference_blowby, reference_land2, reference_land3) =
        (mean(&reference.blowby), mean(&reference.land2), mean(&reference.land3));
    println!(
        "Reference case, settled cycles {}-{cycles} ({} cycles) of each run. Reference: interpolated {REFERENCE_STEP}-degree \
         steps, blow-by {:.4} mg/cycle, land 2 peak {:.3} bar, land 3 peak {:.3} bar.",
        settle + 1,
        cycles - settle,
        reference_blowby * 1e6,
        reference_land2 / 1e5,
        reference_land3 / 1e5,
    );
    println!(
        "grid: the communication points' offset before firing TDC (deg); dev: the mean's deviation from the reference (%); \
         cycles: [min, max] of single cycles' deviations (%)."
    );
    println!();
    println!(
        "{:>5} {:>5} | {:>7} {:>6} {:>15} | {:>7} {:>6} {:>15} | {:>13} | {:>13}",
        "step", "grid", "held", "dev", "cycles", "interp", "dev", "cycles", "land 2 peak", "land 3 peak"
    );
    println!(
        "{:>5} {:>5} | {:>7} {:>6} {:>15} | {:>7} {:>6} {:>15} | {:>6} {:>6} | {:>6} {:>6}",
        "[deg]", "[deg]", "[mg]", "[%]", "[%]", "[mg]", "[%]", "[%]", "held", "interp", "held", "interp"
    );
    // Per step and kind of input, over the grids: the worst mean deviation, the widest
    // single-cycle range, the worst land-peak deviations (all %).
    #[derive(Clone, Copy)]
    struct Worst {
        mean: f64,
        low: f64,
        high: f64,
        land2: f64,
        land3: f64,
        refused: bool,
    }
    let fresh =
        Worst { mean: 0.0, low: f64::INFINITY, high: f64::NEG_INFINITY, land2: 0.0, land3: 0.0, refused: false };
    let worse = |a: f64, b: f64| if b.abs() > a.abs() { b } else { a };
    let mut worst = vec![[fresh; 2]; steps.len()];
    for (k, &d) in steps.iter().enumerate() {
        for (j, &phase) in phases.iter().enumerate() {
            let mut line = format!("{d:>5} {:>5}", format!("{}", phase * d));
            for (m, settled) in [&held[k][j], &interpolated[k][j]].into_iter().enumerate() {
                let w = &mut worst[k][m];
                if let Some(failure) = &settled.failure {
                    line += &format!(" | {:>30}", format!("refused ({failure})"));
                    w.refused = true;
                    continue;
                }
                let value = mean(&settled.blowby);
                let (lo, hi) = min_max(&settled.blowby);
                let (lo, hi) = (deviation(lo, reference_blowby), deviation(hi, reference_blowby));
                let dev = deviation(value, reference_blowby);
                line += &format!(" | {:>7.4} {:>+6.2} {:>15}", value * 1e6, dev, format!("[{lo:+.1}, {hi:+.1}]"));
                w.mean = worse(w.mean, dev);
                w.low = w.low.min(lo);
                w.high = w.high.max(hi);
                w.land2 = worse(w.land2, deviation(mean(&settled.land2), reference_land2));
                w.land3 = worse(w.land3, deviation(mean(&settled.land3), reference_land3));
            }
            for (values, reference_value) in [
                ([&held[k][j].land2, &interpolated[k][j].land2], reference_land2),
                ([&held[k][j].land3, &interpolated[k][j].land3], reference_land3),
            ] {
                line += " |";
                for v in values {
                    if v.is_empty() {
                        line += &format!(" {:>6}", "-");
                    } else {
                        line += &format!(" {:>+6.2}", deviation(mean(v), reference_value));
                    }
                }
            }
            println!("{line}");
        }
    }
    println!();
    println!("Worst over the grids (%): mean blow-by, single cycles [min, max], land 2 and land 3 peaks.");
    println!();
    println!(
        "{:>5} | {:>6} {:>15} {:>6} {:>6} | {:>6} {:>15} {:>6} {:>6}",
        "step", "held", "cycles", "land 2", "land 3", "interp", "cycles", "land 2", "land 3"
    );
    for (k, &d) in steps.iter().enumerate() {
        let mut line = format!("{d:>5}");
        for w in worst[k] {
            if w.refused {
                line += &format!(" | {:>36}", "refused on some grid");
            } else {
                let range = format!("[{:+.1}, {:+.1}]", w.low, w.high);
                line += &format!(" | {:>+6.2} {:>15} {:>+6.2} {:>+6.2}", w.mean, range, w.land2, w.land3);
            }
        }
        println!("{line}");
    }
    println!();
    println!(
        "A step passes when the mean settled blow-by is within {}% of the reference on every grid; strictly, when in \
         addition no settled cycle is further than {}% from it (an excursion to another orbit, whose cycles above and \
         below the reference cancel in the mean).",
        100.0 * TOLERANCE,
        100.0 * EXCURSION
    );
    for (m, name) in ["held inputs", "interpolated inputs"].into_iter().enumerate() {
        for strict in [false, true] {
            let pass: Vec<bool> = worst
                .iter()
                .map(|w| {
                    let w = w[m];
                    let excursion = w.low.abs().max(w.high.abs()) > 100.0 * EXCURSION;
                    !w.refused && w.mean.abs() <= 100.0 * TOLERANCE && !(strict && excursion)
                })
                .collect();
            let (limit, later) = limit(&steps, &pass);
            let limit =
                limit.map_or(format!("none (the {REFERENCE_STEP}-degree step fails)"), |d| format!("{d} degrees"));
            let later = if later.is_empty() {
                String::new()
            } else {
                format!(" (beyond the first failure, passing again at {later:?} degrees)")
            };
            let criterion = if strict { "mean and no excursion" } else { "mean only" };
            println!("Limit for {name}, {criterion}: {limit}{later}");
        }
    }
    println!("Run time {:.1} s", started.elapsed().as_secs_f64());
}
