//! The FMU's `documentation/index.html`, generated so that it cannot say what the model no
//! longer does. Every fact on the page comes from where the code keeps it:
//! - the variables, their value references, units, ranges and start values from the
//!   variable table (`crate::variables`), the retired value references with them;
//! - the capability flags and log categories from `crate::model_description`;
//! - the integrator from the default parameter set's `SolverSettings` (its `Method`, its
//!   tolerances);
//! - what is modelled and what is not from the README's "What is modelled" and
//!   "Limitations" sections, compiled in with `include_str!`: the README and the page have
//!   one source, and `tests/documentation.rs` checks the page against the README on disk;
//! - the plot from a run of the reference case, made by the caller (`fmu-build`) with
//!   [`settled_cycle`].
//!
//! The page is well-formed XML as well as HTML (void elements closed, every text escaped),
//! so a test can parse it.

use std::fmt::Write;

use crate::cosim::simulation::{Input, Inputs, Simulation};
use crate::cosim::Parameters;
use crate::model::parameters::RING_COUNT;
use crate::model_description::{capability, DESCRIPTION, LOG_CATEGORIES, MODEL_NAME, VERSION};
use crate::reference::PressureTrace;
use crate::solver::Method;
use crate::variables::{retired, variables, Causality, Variable};

/// The longest communication step (degrees of crank angle) at which the model follows the
/// cylinder pressure closely enough, measured by `examples/step_limit.rs` (one home: the
/// shell's coarse-step warning reads the same constant).
pub use crate::cosim::simulation::COMMUNICATION_STEP_LIMIT_DEG;

/// The README, the one source of the page's scope sections.
const README: &str = include_str!("../README.md");

/// Headings of the README sections the page renders.
pub const MODELLED_HEADING: &str = "What is modelled";
pub const LIMITATIONS_HEADING: &str = "Limitations";

/// The body of the `## heading` section of a Markdown text (up to the next `## `).
pub fn markdown_section<'a>(markdown: &'a str, heading: &str) -> Option<&'a str> {
    let marker = format!("\n## {heading}\n");
    let start = markdown.find(&marker)? + marker.len();
    let rest = &markdown[start..];
    Some(rest.find("\n## ").map_or(rest, |end| &rest[..end]))
}

/// The top-level bullet items of a Markdown section, each as one line of Markdown
/// (continuation lines joined with a space). Text before the first item is left out.
pub fn markdown_items(section: &str) -> Vec<String> {
    let mut items: Vec<String> = Vec::new();
    let mut in_item = false;
    for line in section.lines() {
        if let Some(item) = line.strip_prefix("- ") {
            items.push(item.trim().to_string());
            in_item = true;
        } else if in_item && line.starts_with("  ") && !line.trim().is_empty() {
            let last = items.last_mut().expect("in an item");
            last.push(' ');
            last.push_str(line.trim());
        } else {
            in_item = false;
        }
    }
    items
}

/// HTML text with `&`, `<`, `>` and both quotes escaped.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            _ => out.push(c),
        }
    }
    out
}

/// One line of the Markdown the README uses (`code`, **strong**, *emphasis*,
/// [text](link)) as escaped HTML. Links keep their text only: the README's are relative
/// to the repository, which the FMU does not carry.
pub fn inline_html(markdown: &str) -> String {
    let mut out = String::new();
    let mut rest = markdown;
    let (mut strong, mut emphasis) = (false, false);
    while let Some(c) = rest.chars().next() {
        if let Some(after) = rest.strip_prefix('`') {
            if let Some(end) = after.find('`') {
                let _ = write!(out, "<code>{}</code>", escape(&after[..end]));
                rest = &after[end + 1..];
                continue;
            }
        } else if let Some(after) = rest.strip_prefix("**") {
            out.push_str(if strong { "</strong>" } else { "<strong>" });
            strong = !strong;
            rest = after;
            continue;
        } else if let Some(after) = rest.strip_prefix('*') {
            // An asterisk between spaces is a multiplication sign, not emphasis.
            if emphasis || !after.starts_with(' ') {
                out.push_str(if emphasis { "</em>" } else { "<em>" });
                emphasis = !emphasis;
                rest = after;
                continue;
            }
        } else if let Some(after) = rest.strip_prefix('[') {
            if let Some((text, tail)) = after.split_once("](") {
                if let Some(close) = tail.find(')') {
                    out.push_str(&inline_html(text));
                    rest = &tail[close + 1..];
                    continue;
                }
            }
        }
        out.push_str(&escape(&c.to_string()));
        rest = &rest[c.len_utf8()..];
    }
    // An unbalanced marker in the source closes here rather than breaking the page.
    if emphasis {
        out.push_str("</em>");
    }
    if strong {
        out.push_str("</strong>");
    }
    out
}

/// The README's items under `heading`, for the page.
pub fn readme_items(heading: &str) -> Vec<String> {
    markdown_section(README, heading).map(markdown_items).unwrap_or_default()
}

/// One settled reference cycle, sampled every degree, for the plot.
pub struct SettledCycle {
    /// Which simulated cycle (1-based) the samples are from.
    pub cycle: usize,
    /// Crank angle (deg, 0 = firing TDC), 0 to 720.
    pub angle: Vec<f64>,
    /// Second- and third-land pressures (bar).
    pub land2: Vec<f64>,
    pub land3: Vec<f64>,
    /// Normalised ring lifts `ring{i}.lift` (0 on the lower flank, 1 on the upper).
    pub lifts: [Vec<f64>; RING_COUNT],
}

/// The reference case (SK-MDF300, 3600 rpm, full load, `crate::reference`'s pressure
/// trace given with its derivatives as the README's example does, 1-degree steps), run for
/// `cycles` cycles; the last one is returned. The pack settles over about seven cycles.
pub fn settled_cycle(cycles: usize) -> Result<SettledCycle, String> {
    let trace = PressureTrace::reference().map_err(|error| format!("reference trace: {error}"))?;
    let omega = 3600.0 * std::f64::consts::PI / 30.0;
    let angle = 1f64.to_radians();
    let step = angle / omega;
    let mut simulation =
        Simulation::new(Parameters::default(), Inputs { crank_speed: omega, ..Inputs::default() }, 0.0)
            .map_err(|error| error.to_string())?;
    let mut samples = SettledCycle {
        cycle: cycles,
        angle: Vec::new(),
        land2: Vec::new(),
        land3: Vec::new(),
        lifts: Default::default(),
    };
    // The FMU's own outputs (`land2.p`, `land3.p`, `ring{i}.lift`), from where the table reads them.
    let record = |simulation: &Simulation, samples: &mut SettledCycle, degrees: f64| {
        let outputs = simulation.outputs();
        samples.angle.push(degrees);
        samples.land2.push(outputs.land2_pressure * 1e-5);
        samples.land3.push(outputs.land3_pressure * 1e-5);
        for (ring, lift) in samples.lifts.iter_mut().enumerate() {
            lift.push(outputs.rings[ring].lift);
        }
    };
    let last_start = (cycles.max(1) - 1) * 720;
    for k in 0..cycles.max(1) * 720 {
        if k == last_start {
            record(&simulation, &mut samples, 0.0);
        }
        trace.set_ramp(&mut simulation, angle, step).map_err(|error| error.to_string())?;
        simulation.do_step(simulation.time(), step).map_err(|error| error.to_string())?;
        if k >= last_start {
            record(&simulation, &mut samples, (k + 1 - last_start) as f64);
        }
    }
    Ok(samples)
}

/// The settled cycle the shipped page plots: written by `cargo run --release --example
/// settled_cycle -- --write` from [`settled_cycle`]`(PLOT_CYCLES)`, checked in, and read here,
/// so that packaging runs no simulation. `tests/documentation.rs` fails when it is stale.
pub const CHECKED_IN_CYCLE: &str = include_str!("../examples/figures/settled_cycle.csv");

/// Cycles the plotted run takes (the pack settles over about seven).
pub const PLOT_CYCLES: usize = 10;

const CSV_HEADER: &str = "angle_deg,land2_bar,land3_bar,ring1_lift,ring2_lift,ring3_lift";

impl SettledCycle {
    /// The samples as CSV, every number in Rust's shortest round-trip form (read back bit
    /// for bit), the cycle's number in a comment line.
    pub fn to_csv(&self) -> String {
        let mut text = format!("# cycle {} of the reference run, 1-degree steps\n{CSV_HEADER}\n", self.cycle);
        for k in 0..self.angle.len() {
            let row =
                [self.angle[k], self.land2[k], self.land3[k], self.lifts[0][k], self.lifts[1][k], self.lifts[2][k]];
            let row: Vec<String> = row.iter().map(|value| value.to_string()).collect();
            text.push_str(&row.join(","));
            text.push('\n');
        }
        text
    }

    /// Read what [`Self::to_csv`] wrote.
    pub fn from_csv(text: &str) -> Result<Self, String> {
        let mut lines = text.lines();
        let cycle = lines
            .next()
            .and_then(|line| line.strip_prefix("# cycle "))
            .and_then(|rest| rest.split_whitespace().next())
            .and_then(|number| number.parse().ok())
            .ok_or("settled cycle CSV: the first line must be '# cycle N ...'")?;
        if lines.next() != Some(CSV_HEADER) {
            return Err(format!("settled cycle CSV: the second line must be {CSV_HEADER:?}"));
        }
        let mut samples =
            SettledCycle { cycle, angle: Vec::new(), land2: Vec::new(), land3: Vec::new(), lifts: Default::default() };
        for (number, line) in lines.enumerate() {
            let values: Result<Vec<f64>, _> = line.split(',').map(str::parse).collect();
            let values = values.map_err(|error| format!("settled cycle CSV, row {}: {error}", number + 1))?;
            let [angle, land2, land3, lift1, lift2, lift3] = values[..] else {
                return Err(format!("settled cycle CSV, row {}: expected 6 columns", number + 1));
            };
            samples.angle.push(angle);
            samples.land2.push(land2);
            samples.land3.push(land3);
            for (lifts, lift) in samples.lifts.iter_mut().zip([lift1, lift2, lift3]) {
                lifts.push(lift);
            }
        }
        Ok(samples)
    }
}

/// One curve of a panel.
struct Series<'a> {
    label: String,
    colour: &'static str,
    values: &'a [f64],
}

const COLOURS: [&str; 3] = ["#1f77b4", "#d62728", "#2ca02c"];

/// A plot panel with axes, ticks, axis labels with units and a legend, as inline SVG.
fn panel(title: &str, y_label: &str, angle: &[f64], series: &[Series], y_max: f64, y_step: f64) -> String {
    let (width, height) = (720.0, 300.0);
    let (left, right, top, bottom) = (70.0, 20.0, 30.0, 50.0);
    let x = |degrees: f64| left + degrees / 720.0 * (width - left - right);
    let y = |value: f64| top + (1.0 - value.clamp(0.0, y_max) / y_max) * (height - top - bottom);
    let mut svg = String::new();
    let _ = writeln!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" viewBox="0 0 {width} {height}" font-family="sans-serif" font-size="12" role="img" aria-label="{}">"#,
        escape(title)
    );
    let _ = writeln!(svg, r#"<rect width="{width}" height="{height}" fill="white"/>"#);
    let _ = writeln!(
        svg,
        r#"<text x="{}" y="18" text-anchor="middle" font-weight="bold">{}</text>"#,
        width / 2.0,
        escape(title)
    );
    // Grid and ticks.
    for degrees in (0..=720).step_by(90) {
        let px = x(degrees as f64);
        let _ = writeln!(
            svg,
            r##"<line x1="{px:.1}" y1="{top}" x2="{px:.1}" y2="{:.1}" stroke="#e0e0e0"/><text x="{px:.1}" y="{:.1}" text-anchor="middle">{degrees}</text>"##,
            height - bottom,
            height - bottom + 16.0
        );
    }
    let ticks = (y_max / y_step).round() as usize;
    for k in 0..=ticks {
        let value = k as f64 * y_step;
        let py = y(value);
        let _ = writeln!(
            svg,
            r##"<line x1="{left}" y1="{py:.1}" x2="{:.1}" y2="{py:.1}" stroke="#e0e0e0"/><text x="{:.1}" y="{:.1}" text-anchor="end">{}</text>"##,
            width - right,
            left - 6.0,
            py + 4.0,
            value
        );
    }
    let _ = writeln!(
        svg,
        r#"<rect x="{left}" y="{top}" width="{:.1}" height="{:.1}" fill="none" stroke="black"/>"#,
        width - left - right,
        height - top - bottom
    );
    // Axis labels.
    let _ = writeln!(
        svg,
        r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">crank angle (deg, 0 = firing TDC)</text>"#,
        left + (width - left - right) / 2.0,
        height - 12.0
    );
    let _ = writeln!(
        svg,
        r#"<text x="16" y="{:.1}" text-anchor="middle" transform="rotate(-90 16 {:.1})">{}</text>"#,
        top + (height - top - bottom) / 2.0,
        top + (height - top - bottom) / 2.0,
        escape(y_label)
    );
    // Curves, then the legend on a white box above them.
    let legend_left = width - right - 216.0;
    let mut legend = format!(
        r##"<rect x="{legend_left:.1}" y="{:.1}" width="210" height="{:.1}" fill="white" fill-opacity="0.85" stroke="#999"/>"##,
        top + 4.0,
        8.0 + 16.0 * series.len() as f64
    );
    legend.push('\n');
    for (k, curve) in series.iter().enumerate() {
        let points: Vec<String> =
            angle.iter().zip(curve.values).map(|(&a, &v)| format!("{:.1},{:.1}", x(a), y(v))).collect();
        let _ = writeln!(
            svg,
            r#"<polyline fill="none" stroke="{}" stroke-width="1.5" points="{}"/>"#,
            curve.colour,
            points.join(" ")
        );
        let (lx, ly) = (legend_left + 6.0, top + 20.0 + 16.0 * k as f64);
        let _ = writeln!(
            legend,
            r#"<line x1="{lx:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="{}" stroke-width="2"/><text x="{:.1}" y="{ly:.1}">{}</text>"#,
            ly - 4.0,
            lx + 20.0,
            ly - 4.0,
            curve.colour,
            lx + 26.0,
            escape(&curve.label)
        );
    }
    svg.push_str(&legend);
    svg.push_str("</svg>\n");
    svg
}

/// The two panels of the settled cycle: land pressures and ring lifts.
pub fn cycle_plots(cycle: &SettledCycle) -> String {
    let peak = cycle.land2.iter().chain(&cycle.land3).cloned().fold(1.0, f64::max);
    let step = if peak > 10.0 { 2.0 } else { 1.0 };
    let y_max = (peak / step).ceil() * step;
    let pressures = [
        Series { label: "second land (land2.p)".to_string(), colour: COLOURS[0], values: &cycle.land2 },
        Series { label: "third land (land3.p)".to_string(), colour: COLOURS[1], values: &cycle.land3 },
    ];
    let lifts: Vec<Series> = (0..RING_COUNT)
        .map(|ring| Series {
            label: format!("ring {} (ring{}.lift)", ring + 1, ring + 1),
            colour: COLOURS[ring],
            values: &cycle.lifts[ring],
        })
        .collect();
    panel("Land pressures", "pressure (bar, absolute)", &cycle.angle, &pressures, y_max, step)
        + &panel(
            "Ring lifts in their grooves",
            "lift z/c (0 = lower flank, 1 = upper)",
            &cycle.angle,
            &lifts,
            1.0,
            0.25,
        )
}

/// A number as the page shows it: Rust's shortest round-trip form, as in the description.
fn number(value: f64) -> String {
    format!("{value:?}")
}

/// The integrator's name and what it is, for the methods `solver.order` selects.
fn method_text(method: Method) -> (&'static str, &'static str) {
    // Exhaustive on purpose: a new method does not compile until the page describes it.
    match method {
        Method::Ros2s => (
            "ROS2S",
            "a two-stage Rosenbrock method of order 2 (embedded order 1), stiffly accurate and L-stable: \
             two right-hand sides a step",
        ),
        Method::Ros34pw2 => (
            "ROS34PW2",
            "the Rosenbrock W-method of Rang and Angermann (2005), four stages, order 3 (embedded order 2), \
             stiffly accurate",
        ),
    }
}

/// The name of the integrator the FMU uses with its default parameters.
pub fn default_integrator() -> &'static str {
    method_text(Parameters::default().solver.method()).0
}

fn variable_row(variable: &Variable) -> String {
    let range = match variable.causality() {
        Causality::Output => String::new(),
        _ => format!("[{}, {}]", number(variable.min), number(variable.max)),
    };
    let start = variable.start().map(number).unwrap_or_default();
    format!(
        "<tr><td>{}</td><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
        variable.value_reference,
        escape(&variable.name),
        variable.causality().name(),
        variable.variability().name(),
        escape(variable.unit.name()),
        escape(variable.display_unit.unwrap_or("")),
        escape(&range),
        escape(&start),
        escape(&variable.description)
    )
}

fn bullet_list(id: &str, items: &[String]) -> String {
    let mut html = format!("<ul id=\"{id}\">\n");
    for item in items {
        let _ = writeln!(html, "<li>{}</li>", inline_html(item));
    }
    html.push_str("</ul>\n");
    html
}

/// The whole page. `guid` is the description's; `cycle` the plot's data.
pub fn page(guid: &str, cycle: &SettledCycle) -> String {
    let defaults = Parameters::default();
    let solver = defaults.solver;
    let (integrator, integrator_text) = method_text(solver.method());
    let other_methods: Vec<String> = [Method::Ros2s, Method::Ros34pw2]
        .into_iter()
        .filter(|&m| m != solver.method())
        .map(|m| {
            let (name, text) = method_text(m);
            format!("<code>solver.order</code> = {} selects {name}, {}", m.order(), escape(text))
        })
        .collect();
    let table = variables();
    let count = |causality| table.iter().filter(|v| v.causality() == causality).count();
    let inputs: Vec<String> = table
        .iter()
        .filter(|v| v.causality() == Causality::Input)
        .map(|v| format!("<code>{}</code> ({})", escape(&v.name), escape(v.unit.name())))
        .collect();
    let p_cyl = Input::CylinderPressure.name();

    let mut html = String::new();
    let _ = write!(
        html,
        r#"<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"/><title>{name} FMU</title>
<style>body{{font-family:sans-serif;max-width:72em;margin:2em auto;padding:0 1em;line-height:1.45}}
table{{border-collapse:collapse}}td,th{{border-bottom:1px solid #ddd;padding:2px 6px;font-size:88%;text-align:left;vertical-align:top}}
code{{font-size:95%}}</style>
</head><body>
<h1>{name} {version}</h1>
<p>{description}. FMI 2.0 Co-Simulation, GUID <code>{guid}</code>. The model follows Hernandez-Comas et al.,
<em>Lubricants</em> 2021, 9, 25, with the corrections of the project's model specification (MODEL.md). This page is
generated from the FMU's variable table and its code by <code>fmu-build</code>.</p>
"#,
        name = MODEL_NAME,
        version = escape(VERSION),
        description = escape(DESCRIPTION),
        guid = escape(guid),
    );
    html += "<h2>What is modelled</h2>\n";
    html += &bullet_list("modelled", &readme_items(MODELLED_HEADING));
    html += "<h2>What is not modelled: limitations</h2>\n";
    html += &bullet_list("limitations", &readme_items(LIMITATIONS_HEADING));

    let _ = write!(
        html,
        r#"<h2>Integrator</h2>
<p id="integrator">Inside each <code>fmi2DoStep</code> the FMU integrates with <strong>{integrator}</strong>, {integrator_text}
(the default, <code>solver.order</code> = {order}), with error control at relative tolerance {rtol} and an absolute
tolerance of {atol} of each state's typical size, an analytic Jacobian kept through quiet steps (renewed when the error
norm exceeds {reuse} or the contact regime changes, at the latest after {age} steps) and internal steps of at most
{max_step} s. {others}. Mass is conserved to round-off: the cumulative flows ride along as quadratures.</p>
"#,
        order = solver.order,
        rtol = number(solver.relative_tolerance),
        atol = number(solver.absolute_tolerance_factor),
        reuse = number(solver.jacobian_reuse_error),
        age = solver.jacobian_max_age,
        max_step = number(solver.max_step),
        others = other_methods.join("; "),
    );

    let variable_steps = capability("canHandleVariableCommunicationStepSize").unwrap_or("false");
    let _ = write!(
        html,
        r#"<h2>Driving the inputs</h2>
<p>Inputs: {inputs}. Parameters are set before <code>fmi2ExitInitializationMode</code>; an out-of-range value is refused
there with a message naming it, its value and its range.</p>
<ul>
<li>Input derivatives (<code>canInterpolateInputs</code> = {interpolates}): give the cylinder pressure its first time
derivative with <code>fmi2SetRealInputDerivatives</code> (order 1) before each <code>fmi2DoStep</code>, the slope to the
next communication point's value; inside the step the FMU then follows the pressure piecewise linearly. Without
derivatives (libcosim, ecospy and fmpy's <code>simulate_fmu</code> send none) the cylinder and crankcase pressures are
continued over the step along the line through their last two communication points' values, over steps of up to 3
crank degrees and twice the step before while the line stays in range (<code>solver.held_input_extrapolation</code> = 1, the default; 0 holds
them, a staircase that costs 1.7 times the solver steps at 1-degree steps); longer steps hold them.</li>
<li id="step-limit">Communication step: at most <strong>{limit} deg</strong> of crank angle (<code>{limit_seconds}</code>
s at 3600 rpm) for <code>{p_cyl}</code> to be followed closely enough that the settled blow-by stays within 1 % of
the result at 0.25-degree steps. The step may vary (<code>canHandleVariableCommunicationStepSize</code> =
{variable_steps}), but a longer one samples the cylinder pressure too coarsely for the ring pack: measured on four grid
phases over cycles 21-60 (<code>examples/step_limit.rs</code>), 6-degree steps stay within 0.64 % held and 0.48 %
interpolated; 7.2 degrees is 1.15 % low held and swings by 15 % from cycle to cycle interpolated; from 9 degrees held
inputs settle 17-40 % low. A step longer than the limit is logged once per instance as a warning (category
<code>logStatusWarning</code>) naming the step and the limit; the step itself goes on. One step may be any length up
to {max_cycles} engine cycles: every cycle boundary and inlet valve closing inside it is processed.</li>
<li>Input ramps: a derivative that takes its input outside its declared range [min, max] before the step's end is
refused (<code>fmi2Error</code>, the message names the input and its end value) and the instance stays where it was.
<code>piston.T_land</code>, <code>engine.T_crankcase</code> and <code>T_liner</code> are held over a step at their
values at its start; a derivative moves them to the step's end value.</li>
<li>Flows for a mass balance: the instantaneous <code>*.mdot*</code> outputs are samples at the communication points,
and the flows swing within a degree (1-degree samples of ring 1's flows over a settled cycle give 1.94 mg where 1.39
mg left the cylinder). The <code>*_mean</code> outputs are the mass that passed in the last communication step over
its length: summed times the steps they close the balance exactly, as does differencing the cumulative
<code>cylinder.outflow_mass</code>. <code>cylinder.H_out_mean</code> is the enthalpy flow leaving the cylinder with
that gas, taken at the piston land temperature (c<sub>p</sub> T<sub>land</sub> per kg), as the model takes all
leakage gas.</li>
<li>Start time: the integrator runs on time since the start, so any start time up to 1e9 s keeps a step's full
resolution.</li>
</ul>
"#,
        inputs = inputs.join(", "),
        interpolates = capability("canInterpolateInputs").unwrap_or("false"),
        limit = number(COMMUNICATION_STEP_LIMIT_DEG),
        limit_seconds =
            format!("{:.3e}", COMMUNICATION_STEP_LIMIT_DEG.to_radians() / (3600.0 * std::f64::consts::PI / 30.0)),
        variable_steps = variable_steps,
        max_cycles = number(crate::cosim::simulation::MAX_CYCLES_PER_STEP),
    );

    let _ = write!(
        html,
        r#"<h2>Reference case</h2>
<p>SK-MDF300 (78 mm bore), 3600 rpm, full load, the cylinder pressure of the project's single-zone model given with its
derivatives at 1-degree communication steps, default parameters: cycle {cycle} of {cycle}, after the pack has settled.</p>
<figure id="plot">
{plots}<figcaption>Land pressures (bar) and normalised ring lifts over the last of {cycle} simulated cycles.</figcaption>
</figure>
"#,
        cycle = cycle.cycle,
        plots = cycle_plots(cycle),
    );

    let _ = write!(
        html,
        r#"<h2>Variables</h2>
<p>{inputs} inputs, {outputs} outputs and {parameters} parameters. SI units inside the FMU; the display units are declared in
<code>modelDescription.xml</code>. Value references are stable: a removed variable's number is retired, never given
again, and new variables take numbers after the highest.</p>
<table id="variables"><tr><th>value reference</th><th>name</th><th>causality</th><th>variability</th><th>unit</th><th>display unit</th><th>range</th><th>start</th><th>description</th></tr>
"#,
        inputs = count(Causality::Input),
        outputs = count(Causality::Output),
        parameters = count(Causality::Parameter),
    );
    for variable in table {
        html += &variable_row(variable);
    }
    html += "</table>\n";
    if !retired().is_empty() {
        html += "<h3>Retired value references</h3>\n<table id=\"retired\"><tr><th>value reference</th><th>was</th><th>why</th></tr>\n";
        for retirement in retired() {
            let _ = writeln!(
                html,
                "<tr><td>{}</td><td><code>{}</code></td><td>{}</td></tr>",
                retirement.value_reference,
                escape(retirement.name),
                escape(retirement.reason)
            );
        }
        html += "</table>\n";
    }
    html += "<h2>Log categories</h2>\n<ul>\n";
    for (name, description) in LOG_CATEGORIES {
        let _ = writeln!(html, "<li><code>{}</code>: {}</li>", escape(name), escape(description));
    }
    html += "</ul>\n</body></html>\n";
    html
}
