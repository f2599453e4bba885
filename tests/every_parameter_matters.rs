//! Every parameter of the variable table does something (issue 12, item 6): perturbed by
//! 10 % within its range, each moves some output of a short reference run, except the few
//! listed below with the reason they cannot. A parameter that moved nothing would be a
//! promise the model does not keep (as `oil.rho0` and `oil.thermal_expansion` were).

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use ringpack::cosim::{Input, Inputs, Parameters, Simulation};
use ringpack::reference::PressureTrace;
use ringpack::variables::{check_parameters, variables, Access, Variable};

use std::f64::consts::PI;

const OMEGA: f64 = 3600.0 * PI / 30.0;

/// One cycle and a little more at 1-degree steps: long enough to pass inlet valve closing
/// (575 degrees, for the trapped mass) and to complete a cycle (for the per-cycle outputs),
/// short enough to stay cheap unoptimised.
const RUN_DEGREES: usize = 730;

/// Parameters that act only under a condition the default run does not meet: each is
/// perturbed under its condition, in both runs, so the test shows what it does where it acts.
struct Condition {
    parameter: &'static str,
    /// Other parameters set to select this one.
    selectors: &'static [(&'static str, f64)],
    /// Communication step of the run (degrees).
    step_degrees: usize,
    /// Crank speed of the run (rad/s).
    crank_speed: f64,
    /// The cylinder pressure held over each step (no derivatives), as libcosim and ecospy
    /// give it; otherwise with the trace's slopes.
    held_inputs: bool,
}

const CONDITIONS: [Condition; 23] = [
    // The liner's oil film and where the rings meet it act only on starved inlets.
    Condition {
        parameter: "oil.supply_film",
        selectors: &[("oil.starved_inlet", 1.0)],
        step_degrees: 1,
        crank_speed: OMEGA,
        held_inputs: false,
    },
    Condition {
        parameter: "land2.height",
        selectors: &[("oil.starved_inlet", 1.0)],
        step_degrees: 1,
        crank_speed: OMEGA,
        held_inputs: false,
    },
    Condition {
        parameter: "land3.height",
        selectors: &[("oil.starved_inlet", 1.0)],
        step_degrees: 1,
        crank_speed: OMEGA,
        held_inputs: false,
    },
    // A positive tangential force sets the elastic pressure; 0 takes it from the free gap.
    Condition {
        parameter: "ring1.free_gap",
        selectors: &[("ring1.tangential_force", 0.0)],
        step_degrees: 1,
        crank_speed: OMEGA,
        held_inputs: false,
    },
    Condition {
        parameter: "ring2.free_gap",
        selectors: &[("ring2.tangential_force", 0.0)],
        step_degrees: 1,
        crank_speed: OMEGA,
        held_inputs: false,
    },
    Condition {
        parameter: "ring3.free_gap",
        selectors: &[("ring3.tangential_force", 0.0)],
        step_degrees: 1,
        crank_speed: OMEGA,
        held_inputs: false,
    },
    // A distortion's phase shapes the bore only beside another order (the rings are closed
    // in the model: one order alone looks the same at every phase), and only where a ring
    // leaves light-tight gaps: orders 2 and 3 at 20 and 10 um open them under ring 2.
    Condition {
        parameter: "bore.distortion2.phase",
        selectors: &[("bore.distortion2.amplitude", 20e-6), ("bore.distortion3.amplitude", 10e-6)],
        step_degrees: 1,
        crank_speed: OMEGA,
        held_inputs: false,
    },
    Condition {
        parameter: "bore.distortion3.phase",
        selectors: &[("bore.distortion2.amplitude", 20e-6), ("bore.distortion3.amplitude", 10e-6)],
        step_degrees: 1,
        crank_speed: OMEGA,
        held_inputs: false,
    },
    Condition {
        parameter: "bore.distortion4.phase",
        selectors: &[("bore.distortion2.amplitude", 20e-6), ("bore.distortion4.amplitude", 5e-6)],
        step_degrees: 1,
        crank_speed: OMEGA,
        held_inputs: false,
    },
    // The piston's and its skirt's parameters act only with its secondary motion on; its
    // asperities' only where the skirt's film comes within 2.2 roughnesses of the liner:
    // the film stays above 4 um (measured, at 25 and at 5 um of clearance), so under a
    // 3 um roughness.
    Condition {
        parameter: "piston.mass",
        selectors: &[("piston.secondary_motion", 1.0)],
        step_degrees: 1,
        crank_speed: OMEGA,
        held_inputs: false,
    },
    Condition {
        parameter: "piston.pin_mass",
        selectors: &[("piston.secondary_motion", 1.0)],
        step_degrees: 1,
        crank_speed: OMEGA,
        held_inputs: false,
    },
    Condition {
        parameter: "piston.inertia",
        selectors: &[("piston.secondary_motion", 1.0)],
        step_degrees: 1,
        crank_speed: OMEGA,
        held_inputs: false,
    },
    Condition {
        parameter: "piston.skirt_length",
        selectors: &[("piston.secondary_motion", 1.0)],
        step_degrees: 1,
        crank_speed: OMEGA,
        held_inputs: false,
    },
    Condition {
        parameter: "piston.pin_height",
        selectors: &[("piston.secondary_motion", 1.0)],
        step_degrees: 1,
        crank_speed: OMEGA,
        held_inputs: false,
    },
    Condition {
        parameter: "piston.gravity_height",
        selectors: &[("piston.secondary_motion", 1.0)],
        step_degrees: 1,
        crank_speed: OMEGA,
        held_inputs: false,
    },
    Condition {
        parameter: "piston.gravity_offset",
        selectors: &[("piston.secondary_motion", 1.0)],
        step_degrees: 1,
        crank_speed: OMEGA,
        held_inputs: false,
    },
    Condition {
        parameter: "skirt.clearance",
        selectors: &[("piston.secondary_motion", 1.0)],
        step_degrees: 1,
        crank_speed: OMEGA,
        held_inputs: false,
    },
    Condition {
        parameter: "skirt.barrel",
        selectors: &[("piston.secondary_motion", 1.0)],
        step_degrees: 1,
        crank_speed: OMEGA,
        held_inputs: false,
    },
    Condition {
        parameter: "skirt.half_arc",
        selectors: &[("piston.secondary_motion", 1.0)],
        step_degrees: 1,
        crank_speed: OMEGA,
        held_inputs: false,
    },
    Condition {
        parameter: "skirt.sigma",
        selectors: &[("piston.secondary_motion", 1.0), ("skirt.sigma", 3e-6)],
        step_degrees: 1,
        crank_speed: OMEGA,
        held_inputs: false,
    },
    Condition {
        parameter: "skirt.E",
        selectors: &[("piston.secondary_motion", 1.0), ("skirt.sigma", 3e-6)],
        step_degrees: 1,
        crank_speed: OMEGA,
        held_inputs: false,
    },
    // The largest internal step (1 ms, 21.6 degrees at 3600 rpm) binds only where the error
    // control would take longer steps: at the reference speed it keeps them shorter even
    // inside long communication steps, at 100 rpm it does not.
    Condition {
        parameter: "solver.max_step",
        selectors: &[],
        step_degrees: 73,
        crank_speed: 100.0 * PI / 30.0,
        held_inputs: false,
    },
    // Held inputs' extrapolation acts only where the master gives no derivatives.
    Condition {
        parameter: "solver.held_input_extrapolation",
        selectors: &[],
        step_degrees: 1,
        crank_speed: OMEGA,
        held_inputs: true,
    },
];

/// Parameters that cannot move an output, with the reason. Empty: every one can.
const CANNOT_MOVE: [(&str, &str); 0] = [];

/// The perturbed value: 10 % up (down where up leaves the range or the parameter set is
/// inconsistent), a small in-range value for a zero default, the other method for the
/// integer-like `solver.order`, the other setting for the switches `oil.starved_inlet`,
/// `oil.flank_layer_seals` and `piston.secondary_motion`.
fn perturbed(variable: &Variable, base: &Parameters) -> (f64, Parameters) {
    let Access::Parameter(field) = &variable.access else { unreachable!("parameters only") };
    let mut copy = *base;
    let value = *field(&mut copy);
    let candidates: Vec<f64> = if variable.name == "solver.order" {
        vec![if value == 2.0 { 3.0 } else { 2.0 }]
    } else if [
        "oil.starved_inlet",
        "oil.flank_layer_seals",
        "piston.secondary_motion",
        "solver.held_input_extrapolation",
    ]
    .contains(&variable.name.as_str())
    {
        vec![1.0 - value]
    } else if variable.name == "solver.max_step" {
        // An upper bound binds only when lowered: the controller may keep every step below
        // it, so that raising it changes nothing.
        vec![0.9 * value]
    } else if value == 0.0 {
        // 1 % of the way towards the range's far end, then 10 %.
        let reach = if variable.max > 0.0 { variable.max } else { variable.min };
        vec![0.01 * reach, 0.1 * reach]
    } else {
        vec![1.1 * value, 0.9 * value]
    };
    for candidate in candidates {
        let mut parameters = *base;
        *field(&mut parameters) = candidate;
        if check_parameters(&parameters).is_ok() {
            return (candidate, parameters);
        }
    }
    panic!("{}: no in-range perturbation of {value}", variable.name)
}

/// Every output of the table after the run at communication steps of `step_degrees`.
fn run(parameters: Parameters, step_degrees: usize, crank_speed: f64, held_inputs: bool) -> Vec<f64> {
    let trace = PressureTrace::reference().expect("reference trace");
    let inputs = Inputs { crank_speed, ..Inputs::default() };
    let mut simulation = Simulation::new(parameters, inputs, 0.0).expect("a consistent parameter set");
    let angle = (step_degrees as f64).to_radians();
    let step = angle / crank_speed;
    for _ in 0..RUN_DEGREES / step_degrees {
        if held_inputs {
            simulation.set_input(Input::CylinderPressure, trace.pressure(simulation.state.theta)).unwrap();
        } else {
            trace.set_ramp(&mut simulation, angle, step).unwrap();
        }
        simulation.do_step(simulation.time(), step).expect("the step succeeds");
    }
    let outputs = simulation.outputs();
    variables()
        .iter()
        .filter_map(|variable| match &variable.access {
            Access::Output(field, _) => Some(*field(&outputs)),
            _ => None,
        })
        .collect()
}

fn set(parameters: &mut Parameters, name: &str, value: f64) {
    let variable = variables().iter().find(|v| v.name == name).unwrap_or_else(|| panic!("{name}"));
    let Access::Parameter(field) = &variable.access else { panic!("{name} is not a parameter") };
    *field(parameters) = value;
}

#[test]
fn every_parameter_moves_some_output() {
    let parameters: Vec<&Variable> = variables().iter().filter(|v| matches!(v.access, Access::Parameter(_))).collect();
    let listed = CANNOT_MOVE.iter().map(|(name, _)| *name).chain(CONDITIONS.iter().map(|c| c.parameter));
    for name in listed.chain(CONDITIONS.iter().flat_map(|c| c.selectors.iter().map(|s| s.0))) {
        assert!(parameters.iter().any(|v| v.name == *name), "{name} is listed but not a parameter");
    }
    let output_names: Vec<&str> =
        variables().iter().filter(|v| matches!(v.access, Access::Output(..))).map(|v| v.name.as_str()).collect();

    // The cases: each parameter against its own base run (the default at 1-degree steps,
    // or its condition's).
    let mut bases: Vec<(Parameters, usize, f64, bool)> = vec![(Parameters::default(), 1, OMEGA, false)];
    let mut cases: Vec<(&Variable, usize, f64, Parameters)> = Vec::new();
    for variable in &parameters {
        if CANNOT_MOVE.iter().any(|(name, _)| *name == variable.name) {
            continue;
        }
        let base_index = match CONDITIONS.iter().find(|c| c.parameter == variable.name) {
            Some(condition) => {
                let mut base = Parameters::default();
                for &(selector, value) in condition.selectors {
                    set(&mut base, selector, value);
                }
                check_parameters(&base).expect("the condition's base is valid");
                bases.push((base, condition.step_degrees, condition.crank_speed, condition.held_inputs));
                bases.len() - 1
            }
            None => 0,
        };
        let (value, perturbed) = perturbed(variable, &bases[base_index].0);
        cases.push((variable, base_index, value, perturbed));
    }

    // Bases first, then the cases, on every core.
    let jobs: Vec<(Parameters, usize, f64, bool)> = bases
        .iter()
        .copied()
        .chain(cases.iter().map(|case| (case.3, bases[case.1].1, bases[case.1].2, bases[case.1].3)))
        .collect();
    let results: Vec<Mutex<Vec<f64>>> = jobs.iter().map(|_| Mutex::new(Vec::new())).collect();
    let next = AtomicUsize::new(0);
    let workers = std::thread::available_parallelism().map_or(2, |n| n.get());
    std::thread::scope(|scope| {
        for _ in 0..workers {
            scope.spawn(|| loop {
                let job = next.fetch_add(1, Ordering::Relaxed);
                let Some(&(parameters, step_degrees, crank_speed, held)) = jobs.get(job) else { break };
                *results[job].lock().unwrap() = run(parameters, step_degrees, crank_speed, held);
            });
        }
    });
    let results: Vec<Vec<f64>> = results.into_iter().map(|r| r.into_inner().unwrap()).collect();

    let mut dead = Vec::new();
    for (k, (variable, base_index, value, _)) in cases.iter().enumerate() {
        let (base, moved) = (&results[*base_index], &results[bases.len() + k]);
        // The output that moved most, relative to its own size in the base run.
        let (largest, index) = base
            .iter()
            .zip(moved)
            .enumerate()
            .map(|(i, (a, b))| ((a - b).abs() / a.abs().max(b.abs()).max(f64::MIN_POSITIVE), i))
            .fold((0.0, 0), |best, item| if item.0 > best.0 { item } else { best });
        println!("{:32} -> {value:<12e} moves {:24} by {largest:.2e}", variable.name, output_names[index]);
        assert!(moved.iter().all(|v| v.is_finite()), "{}: an output is not finite", variable.name);
        // Solver settings move results at tolerance level (a different step sequence); a
        // physical parameter changed by 10 % moves some output by far more than round-off.
        let threshold = if variable.name.starts_with("solver.") { 0.0 } else { 1e-6 };
        if largest <= threshold {
            dead.push(variable.name.as_str());
        }
    }
    assert!(dead.is_empty(), "parameters that move no output: {dead:?}");
}
