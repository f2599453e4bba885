//! Builds `target/fmu/RingPack.fmu` in one command:
//! `cargo run -p fmu-build --release`.
//!
//! 1. `cargo build --release -p ringpack --lib` (the cdylib),
//! 2. regenerates `modelDescription/modelDescription.xml` from the variable table,
//! 3. writes `documentation/index.html` (model, assumptions, variables, a plot of the
//!    reference cycle computed here with the model core),
//! 4. zips `modelDescription.xml`, `binaries/linux64/RingPack.so` and the documentation.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

use ringpack::model::{Input, Inputs, Parameters, Simulation};
use ringpack::model_description::{model_description, MODEL_IDENTIFIER};
use ringpack::reference::PressureTrace;
use ringpack::variables::{variables, Causality};

fn main() {
    if let Err(error) = run() {
        eprintln!("fmu-build: {error}");
        std::process::exit(1);
    }
}

fn run() -> Result<(), String> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("fmu-build sits in the workspace").to_path_buf();
    let target = std::env::var_os("CARGO_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|| root.join("target"));
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_string());
    let status = Command::new(cargo)
        .args(["build", "--release", "-p", "ringpack", "--lib"])
        .current_dir(&root)
        .status()
        .map_err(|error| format!("cannot run cargo: {error}"))?;
    if !status.success() {
        return Err("cargo build of the ringpack cdylib failed".to_string());
    }
    let library = target.join("release").join("libringpack.so");
    let binary = std::fs::read(&library).map_err(|error| format!("cannot read {}: {error}", library.display()))?;

    let (xml, guid) = model_description();
    let checked_in = root.join("modelDescription").join("modelDescription.xml");
    std::fs::create_dir_all(checked_in.parent().unwrap()).map_err(|e| e.to_string())?;
    std::fs::write(&checked_in, xml).map_err(|error| format!("cannot write {}: {error}", checked_in.display()))?;

    let documentation = documentation_page(guid)?;

    let output_directory = target.join("fmu");
    std::fs::create_dir_all(&output_directory).map_err(|e| e.to_string())?;
    let fmu_path = output_directory.join(format!("{MODEL_IDENTIFIER}.fmu"));
    let file =
        std::fs::File::create(&fmu_path).map_err(|error| format!("cannot create {}: {error}", fmu_path.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .unix_permissions(0o644);
    let mut add = |name: &str, bytes: &[u8]| -> Result<(), String> {
        zip.start_file(name, options).map_err(|e| e.to_string())?;
        zip.write_all(bytes).map_err(|e| e.to_string())
    };
    add("modelDescription.xml", xml.as_bytes())?;
    add(&format!("binaries/linux64/{MODEL_IDENTIFIER}.so"), &binary)?;
    add("documentation/index.html", documentation.as_bytes())?;
    zip.add_directory("resources/", options).map_err(|e| e.to_string())?;
    zip.finish().map_err(|e| e.to_string())?;
    println!("wrote {} (GUID {guid})", fmu_path.display());
    println!("wrote {}", checked_in.display());
    Ok(())
}

/// Land pressures over the fourth cycle of the reference case, for the documentation.
fn reference_cycle() -> Result<Vec<(f64, f64, f64, f64)>, String> {
    let trace = PressureTrace::reference().map_err(|error| format!("reference trace: {error}"))?;
    let omega = 3600.0 * std::f64::consts::PI / 30.0;
    let step = 1f64.to_radians() / omega;
    let mut simulation =
        Simulation::new(Parameters::default(), Inputs { crank_speed: omega, ..Inputs::default() }, 0.0)
            .map_err(|error| error.to_string())?;
    let mut samples = Vec::new();
    for k in 0..4 * 720 {
        let theta = simulation.state.theta;
        simulation.set_input(Input::CylinderPressure, trace.pressure(theta)).map_err(|e| e.to_string())?;
        simulation.do_step(simulation.time(), step).map_err(|e| e.to_string())?;
        if k >= 3 * 720 {
            let evaluation = simulation.evaluate();
            samples.push((
                (k - 3 * 720 + 1) as f64,
                trace.pressure(simulation.state.theta) * 1e-5,
                evaluation.pressures[1] * 1e-5,
                evaluation.pressures[3] * 1e-5,
            ));
        }
    }
    Ok(samples)
}

fn svg_plot(samples: &[(f64, f64, f64, f64)]) -> String {
    let (width, height, margin) = (720.0, 300.0, 40.0);
    let peak = samples.iter().map(|s| s.2.max(s.3)).fold(1.0, f64::max) * 1.1;
    let x = |angle: f64| margin + angle / 720.0 * (width - 2.0 * margin);
    let y = |bar: f64| height - margin - bar / peak * (height - 2.0 * margin);
    let line = |pick: &dyn Fn(&(f64, f64, f64, f64)) -> f64| {
        samples.iter().map(|s| format!("{:.1},{:.1}", x(s.0), y(pick(s).min(peak)))).collect::<Vec<_>>().join(" ")
    };
    let mut svg = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{width}\" height=\"{height}\" font-family=\"sans-serif\" font-size=\"12\">\n\
         <rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n\
         <line x1=\"{m}\" y1=\"{b}\" x2=\"{r}\" y2=\"{b}\" stroke=\"black\"/>\n\
         <line x1=\"{m}\" y1=\"{m}\" x2=\"{m}\" y2=\"{b}\" stroke=\"black\"/>\n",
        m = margin,
        b = height - margin,
        r = width - margin
    );
    for angle in (0..=720).step_by(180) {
        svg += &format!(
            "<text x=\"{:.0}\" y=\"{:.0}\" text-anchor=\"middle\">{angle}</text>\n",
            x(angle as f64),
            height - margin + 15.0
        );
    }
    svg += &format!(
        "<text x=\"{:.0}\" y=\"{:.0}\" text-anchor=\"middle\">crank angle (deg, 0 = firing TDC)</text>\n",
        width / 2.0,
        height - 5.0
    );
    svg += &format!("<text x=\"5\" y=\"{:.0}\">{peak:.1} bar</text>\n", margin - 5.0);
    svg +=
        &format!("<polyline fill=\"none\" stroke=\"#1f77b4\" stroke-width=\"1.5\" points=\"{}\"/>\n", line(&|s| s.2));
    svg +=
        &format!("<polyline fill=\"none\" stroke=\"#d62728\" stroke-width=\"1.5\" points=\"{}\"/>\n", line(&|s| s.3));
    svg += &format!(
        "<text x=\"{:.0}\" y=\"{:.0}\" fill=\"#1f77b4\">second land (land2.p)</text>\n",
        width - 260.0,
        margin + 10.0
    );
    svg += &format!(
        "<text x=\"{:.0}\" y=\"{:.0}\" fill=\"#d62728\">third land (land3.p)</text>\n",
        width - 260.0,
        margin + 26.0
    );
    svg += "</svg>\n";
    svg
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

fn documentation_page(guid: &str) -> Result<String, String> {
    let samples = reference_cycle()?;
    let mut rows = String::new();
    for variable in variables() {
        let reference = variable.value_reference;
        let causality = match variable.causality() {
            Causality::Parameter => "parameter",
            Causality::Input => "input",
            Causality::Output => "output",
        };
        let start = variable.start().map(|v| format!("{v:?}")).unwrap_or_default();
        rows += &format!(
            "<tr><td>{reference}</td><td><code>{}</code></td><td>{causality}</td><td>{}</td><td>{start}</td><td>{}</td></tr>\n",
            escape(&variable.name),
            escape(variable.unit.name()),
            escape(&variable.description)
        );
    }
    Ok(format!(
        r#"<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>RingPack FMU</title>
<style>body{{font-family:sans-serif;max-width:60em;margin:2em auto;line-height:1.4}}td,th{{border-bottom:1px solid #ddd;padding:2px 6px;font-size:90%}}</style>
</head><body>
<h1>RingPack</h1>
<p>FMI 2.0 Co-Simulation FMU of a diesel engine's piston ring pack (GUID <code>{guid}</code>). Inputs: cylinder pressure
<code>p_cyl</code>, crank speed <code>omega</code>, crankcase pressure and liner temperature. It integrates the axial
motion of the top ring, the second ring and the oil ring in their grooves and the gas masses of the three grooves and
two lands, and returns land pressures, ring lifts and the blow-by into the crankcase. The model follows
Hernandez-Comas et al., <i>Lubricants</i> 2021, 9, 25, with the corrections documented in the project's MODEL.md.</p>
<h2>Model</h2>
<ul>
<li>Slider-crank kinematics with pin offset; the ring's inertia force follows the piston acceleration.</li>
<li>Gas: ideal, isothermal at the piston land temperature in lands and grooves, Sutherland viscosity.</li>
<li>Flows per ring: laminar flow over the upper and lower flanks (capped by the orifice flow of the same area),
compressible isentropic flow through the end gap with Cd = 0.85 - 0.25 r<sup>2</sup>.</li>
<li>Ring forces: gas pressure on the flanks, inertia, Greenwood-Tripp asperity contact on each flank with a hard
stop, and an oil squeeze film on each flank within a 5 um oil layer.</li>
<li>Integrator: adaptive, L-stable Rosenbrock-W method (ROS34PW2) with an analytic Jacobian, sub-stepping inside
each <code>fmi2DoStep</code>; mass is conserved to round-off.</li>
</ul>
<h2>Assumptions and limitations</h2>
<ul>
<li>Ring-liner friction and oil film are not modelled yet: friction outputs are 0.</li>
<li>Twist is the static twist (a parameter); the quasi-static twist balance is not modelled yet.</li>
<li>No radial ring motion, no circumferential ring deformation, no secondary piston motion.</li>
<li>Blow-by depends on ring data the paper does not give; the defaults are typical values for a 78 mm bore.</li>
</ul>
<h2>Reference case</h2>
<p>SOKAN SK-MDF300, 3600 rpm, full load, fourth simulated cycle, 1-degree communication steps:</p>
{svg}
<h2>Variables</h2>
<p>SI units inside; display units in the model description (bar, rpm, deg, um, g/cycle, L/min).</p>
<table><tr><th>vr</th><th>name</th><th>causality</th><th>unit</th><th>start</th><th>description</th></tr>
{rows}</table>
</body></html>
"#,
        svg = svg_plot(&samples)
    ))
}
