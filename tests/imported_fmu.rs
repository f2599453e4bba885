//! The built FMU (`target/fmu/RingPack.fmu`) imported through an independent Rust
//! importer, the `fmi` crate: unzipped, its modelDescription.xml parsed, its shared
//! library loaded and driven over two engine cycles. The same inputs then go through the
//! rlib directly; both run the same code, so every output must agree bit for bit.
//!
//! Needs the FMU: `cargo run --release -p fmu-build` (scripts/test.sh builds it first).
//! `RINGPACK_FMU` overrides the path.
//!
//! The `fmi` crate (0.8) exposes no fmi2SetRealInputDerivatives on its instances, so
//! neither run sets input derivatives: the FMU holds p_cyl over each step, and so does
//! the rlib run.

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::fmi2::Fmi2Error;
use fmi::traits::FmiImport;
use ringpack::cosim::{Input, Inputs, Parameters, Simulation};
use ringpack::model::pack::BLOWBY_MASS;
use ringpack::reference::PressureTrace;
use ringpack::variables::value_reference;

/// 3600 rpm (rad/s).
const OMEGA: f64 = 3600.0 * PI / 30.0;
/// One crank degree per communication step, two 720-degree cycles.
const STEPS: usize = 2 * 720;

/// Communication step (s): one crank degree at `OMEGA`.
fn step_size() -> f64 {
    1.0_f64.to_radians() / OMEGA
}

fn vr(name: &str) -> u32 {
    value_reference(name).unwrap_or_else(|| panic!("no variable {name:?} in ringpack::variables"))
}

/// `RINGPACK_FMU`, else `<target dir>/fmu/RingPack.fmu` with the target directory found
/// as fmu-build finds it (`CARGO_TARGET_DIR`, else `target/` in the workspace root).
fn fmu_path() -> PathBuf {
    if let Some(path) = std::env::var_os("RINGPACK_FMU") {
        return PathBuf::from(path);
    }
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let target = std::env::var_os("CARGO_TARGET_DIR").map(|dir| root.join(dir)).unwrap_or_else(|| root.join("target"));
    target.join("fmu").join("RingPack.fmu")
}

/// A note for a mismatch: whether the FMU is older than the sources the rlib was built from.
fn staleness_note(fmu: &Path) -> String {
    let modified = |path: &Path| std::fs::metadata(path).and_then(|m| m.modified()).ok();
    fn newest(dir: &Path, best: &mut Option<(std::time::SystemTime, PathBuf)>) {
        let Ok(entries) = std::fs::read_dir(dir) else { return };
        for entry in entries.flatten() {
            let path = entry.path();
            if path.is_dir() {
                newest(&path, best);
            } else if let Ok(time) = entry.metadata().and_then(|m| m.modified()) {
                if best.as_ref().is_none_or(|(t, _)| time > *t) {
                    *best = Some((time, path));
                }
            }
        }
    }
    let mut best = None;
    newest(&Path::new(env!("CARGO_MANIFEST_DIR")).join("src"), &mut best);
    match (modified(fmu), best) {
        (Some(built), Some((changed, path))) if changed > built => format!(
            " NOTE: {} is newer than {}: the FMU is stale, rebuild it with `cargo run --release -p fmu-build`",
            path.display(),
            fmu.display()
        ),
        _ => String::new(),
    }
}

/// Opens the FMU through the `fmi` crate; fails (never skips) when it has not been built.
fn import() -> (Fmi2Import, PathBuf) {
    let path = fmu_path();
    assert!(
        path.is_file(),
        "{} does not exist: build the FMU first with `cargo run --release -p fmu-build` \
         (or point RINGPACK_FMU at a RingPack.fmu)",
        path.display()
    );
    let import: Fmi2Import = fmi::import::from_path(&path)
        .unwrap_or_else(|error| panic!("fmi crate cannot import {}: {error}", path.display()));
    assert_eq!(
        import.model_description().guid,
        ringpack::model_description::guid(),
        "the FMU's GUID differs from this build's model description.{}",
        staleness_note(&path)
    );
    (import, path)
}

/// An instance in step mode at t = 0 with omega set before initialization.
fn initialised(import: &Fmi2Import, name: &str) -> InstanceCS {
    let mut instance = import.instantiate_cs(name, false, false).expect("fmi2Instantiate");
    instance.set_real(&[vr("omega")], &[OMEGA]).expect("fmi2SetReal omega");
    instance.setup_experiment(None, 0.0, None).expect("fmi2SetupExperiment");
    Common::enter_initialization_mode(&mut instance).expect("fmi2EnterInitializationMode");
    Common::exit_initialization_mode(&mut instance).expect("fmi2ExitInitializationMode");
    instance
}

/// The outputs compared after each step.
#[derive(Clone, Copy, Debug)]
struct Sample {
    land2_p: f64,
    blowby_mass: f64,
    ring1_lift: f64,
    /// End time of the step as the model keeps it (the FMU's fmi2LastSuccessfulTime).
    time: f64,
}

impl Sample {
    fn bits(&self) -> [u64; 4] {
        [self.land2_p, self.blowby_mass, self.ring1_lift, self.time].map(f64::to_bits)
    }
}

/// Communication points `t_k = k h` and the cylinder pressure at `theta = omega t_k`, fed
/// identically to both runs.
fn input_sequence() -> Vec<(f64, f64)> {
    let trace = PressureTrace::reference().expect("tests/data/reference_cylinder_pressure.csv");
    let h = step_size();
    (0..STEPS)
        .map(|k| {
            let t = k as f64 * h;
            (t, trace.pressure(OMEGA * t))
        })
        .collect()
}

fn run_imported(instance: &mut InstanceCS, inputs: &[(f64, f64)]) -> Vec<Sample> {
    let h = step_size();
    let (p_cyl, outputs) = (vr("p_cyl"), [vr("land2.p"), vr("blowby.mass"), vr("ring1.lift")]);
    let mut samples = Vec::with_capacity(inputs.len());
    for (k, &(t, p)) in inputs.iter().enumerate() {
        instance.set_real(&[p_cyl], &[p]).unwrap_or_else(|e| panic!("step {k}: fmi2SetReal p_cyl = {p}: {e:?}"));
        instance.do_step(t, h, true).unwrap_or_else(|e| panic!("step {k}: fmi2DoStep({t}, {h}): {e:?}"));
        let mut values = [0.0; 3];
        instance.get_real(&outputs, &mut values).unwrap_or_else(|e| panic!("step {k}: fmi2GetReal: {e:?}"));
        let time = instance.last_successful_time().unwrap_or_else(|e| panic!("step {k}: fmi2GetRealStatus: {e:?}"));
        samples.push(Sample { land2_p: values[0], blowby_mass: values[1], ring1_lift: values[2], time });
    }
    samples
}

fn rlib_simulation() -> Simulation {
    Simulation::new(Parameters::default(), Inputs { crank_speed: OMEGA, ..Inputs::default() }, 0.0)
        .expect("default parameters are valid")
}

fn rlib_sample(sim: &Simulation) -> Sample {
    let evaluation = sim.evaluate();
    Sample {
        land2_p: evaluation.pressures[1],
        blowby_mass: sim.state.integrator.quadrature[BLOWBY_MASS],
        ring1_lift: sim.ring_lift(0) / sim.parameters.rings[0].groove_clearance,
        time: sim.time(),
    }
}

fn run_rlib(inputs: &[(f64, f64)]) -> Vec<Sample> {
    let h = step_size();
    let mut sim = rlib_simulation();
    let mut samples = Vec::with_capacity(inputs.len());
    for (k, &(t, p)) in inputs.iter().enumerate() {
        sim.set_input(Input::CylinderPressure, p).unwrap_or_else(|e| panic!("step {k}: p_cyl = {p}: {e}"));
        // The model keeps its own time (start + sum of steps); the FMU run passes
        // t_k = k h, which the model only checks against it. Both advance the same way.
        assert!((sim.time() - t).abs() <= 1e-12, "step {k}: model time {} drifted from k h = {t}", sim.time());
        sim.do_step(sim.time(), h).unwrap_or_else(|e| panic!("step {k}: do_step: {e}"));
        samples.push(rlib_sample(&sim));
    }
    samples
}

#[test]
fn imported_fmu_matches_the_rlib_bit_for_bit_over_two_cycles() {
    let (import, path) = import();
    let inputs = input_sequence();
    let mut instance = initialised(&import, "ringpack-imported");
    let imported = run_imported(&mut instance, &inputs);
    Common::terminate(&mut instance).expect("fmi2Terminate");
    let direct = run_rlib(&inputs);

    for (k, (a, b)) in imported.iter().zip(&direct).enumerate() {
        assert!(
            a.bits() == b.bits(),
            "step {k} (t = {}): imported FMU {a:?} != rlib {b:?}.{}",
            inputs[k].0,
            staleness_note(&path)
        );
    }
    assert_eq!(imported.len(), STEPS);

    let last = imported.last().expect("steps ran");
    let cycle = 4.0 * PI / OMEGA;
    assert!((last.time - 2.0 * cycle).abs() < 1e-9 * cycle, "ended at t = {} s, expected two cycles", last.time);
    assert!(last.blowby_mass > 0.0, "no blow-by after two cycles: {} kg", last.blowby_mass);
    let peak_land2 = imported.iter().map(|s| s.land2_p).fold(f64::MIN, f64::max);
    assert!(peak_land2 > 2e5, "second-land pressure peaked at only {peak_land2} Pa");
    assert!(imported.iter().all(|s| (0.0..=1.0).contains(&s.ring1_lift)), "ring1.lift left [0, 1]");
}

#[test]
fn imported_fmu_refuses_a_nan_cylinder_pressure_and_steps_on() {
    let (import, path) = import();
    let inputs = input_sequence();
    let h = step_size();
    let p_cyl = vr("p_cyl");
    let mut instance = initialised(&import, "ringpack-nan");
    let imported = run_imported(&mut instance, &inputs[..10]);

    assert!(
        matches!(instance.set_real(&[p_cyl], &[f64::NAN]), Err(Fmi2Error::Error)),
        "fmi2SetReal p_cyl = NaN must return fmi2Error"
    );
    // The refused value left the input as it was.
    let mut held = [0.0];
    instance.get_real(&[p_cyl], &mut held).expect("fmi2GetReal p_cyl after the refusal");
    assert_eq!(held[0].to_bits(), inputs[9].1.to_bits(), "the refused NaN changed p_cyl");

    // The instance goes on: the next steps succeed and match a run that never saw the NaN.
    let after = run_imported(&mut instance, &inputs[10..20]);
    let direct = run_rlib(&inputs[..20]);
    for (k, (a, b)) in imported.iter().chain(&after).zip(&direct).enumerate() {
        assert!(a.bits() == b.bits(), "step {k}: imported FMU {a:?} != rlib {b:?}.{}", staleness_note(&path));
    }
    let end = after.last().expect("steps ran").time;
    assert!((end - 20.0 * h).abs() < 1e-12, "after 20 steps t = {end} s, expected {} s", 20.0 * h);
    Common::terminate(&mut instance).expect("fmi2Terminate after a refused input");
}
