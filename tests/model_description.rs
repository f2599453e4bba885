//! The description is what the variable table says, read back from the XML as a master reads
//! it; its GUID moves with the interface; the FMI dispatch reaches every variable through the
//! C functions; value references never change.

use std::ffi::CString;
use std::ptr::null;

use quick_xml::events::Event;
use ringpack::fmi2::types::*;
use ringpack::fmi2::*;
use ringpack::model_description::{guid, model_description};
use ringpack::reference::PressureTrace;
use ringpack::variables::{retired, value_reference, variable, variables, Causality};

#[path = "support/harness.rs"]
mod harness;

use harness::callbacks;

const OK: fmi2Status = fmi2Status::fmi2OK;
const ERROR: fmi2Status = fmi2Status::fmi2Error;
const OMEGA: f64 = 3600.0 * std::f64::consts::PI / 30.0;

fn checked_in() -> String {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("modelDescription/modelDescription.xml");
    std::fs::read_to_string(&path).expect("modelDescription/modelDescription.xml is checked in")
}

#[test]
fn checked_in_model_description_is_current() {
    assert!(
        checked_in() == model_description().0,
        "modelDescription/modelDescription.xml is stale: run `cargo run --release -p fmu-build` and commit it"
    );
}

// ---------------------------------------------------------------------------------------
// The XML read back.

/// One ScalarVariable as the XML states it.
#[derive(Debug, Default)]
struct Declared {
    name: String,
    value_reference: u32,
    description: String,
    causality: String,
    variability: String,
    initial: Option<String>,
    unit: String,
    display_unit: Option<String>,
    start: Option<f64>,
    min: Option<f64>,
    max: Option<f64>,
}

/// What a master reads from the description: the variables in document order, the unit
/// names with their display units, and the `<Outputs>` entries (index, dependencies).
struct Parsed {
    variables: Vec<Declared>,
    units: Vec<(String, Vec<String>)>,
    outputs: Vec<(usize, Vec<usize>)>,
}

fn parse(xml: &str) -> Parsed {
    let mut reader = quick_xml::Reader::from_str(xml);
    let mut parsed = Parsed { variables: Vec::new(), units: Vec::new(), outputs: Vec::new() };
    let mut current: Option<Declared> = None;
    let mut in_outputs = false;
    loop {
        match reader.read_event().expect("well-formed XML") {
            Event::Start(element) | Event::Empty(element) => {
                let attribute = |name: &str| {
                    element
                        .attributes()
                        .map(|a| a.expect("a well-formed attribute"))
                        .find(|a| a.key.as_ref() == name.as_bytes())
                        .map(|a| a.unescape_value().expect("escaped text").into_owned())
                };
                let number = |name: &str| attribute(name).map(|text| text.parse::<f64>().expect("a number"));
                match element.name().as_ref() {
                    b"Unit" => parsed.units.push((attribute("name").unwrap(), Vec::new())),
                    b"DisplayUnit" => {
                        parsed.units.last_mut().expect("inside a Unit").1.push(attribute("name").unwrap())
                    }
                    b"ScalarVariable" => {
                        current = Some(Declared {
                            name: attribute("name").unwrap(),
                            value_reference: attribute("valueReference").unwrap().parse().unwrap(),
                            description: attribute("description").unwrap_or_default(),
                            causality: attribute("causality").unwrap_or_else(|| "local".into()),
                            variability: attribute("variability").unwrap_or_else(|| "continuous".into()),
                            initial: attribute("initial"),
                            ..Declared::default()
                        })
                    }
                    b"Real" => {
                        let mut declared = current.take().expect("Real inside ScalarVariable");
                        declared.unit = attribute("unit").expect("every variable has a unit");
                        declared.display_unit = attribute("displayUnit");
                        declared.start = number("start");
                        declared.min = number("min");
                        declared.max = number("max");
                        parsed.variables.push(declared);
                    }
                    b"Outputs" => in_outputs = true,
                    b"InitialUnknowns" => in_outputs = false,
                    b"Unknown" if in_outputs => {
                        let index = attribute("index").unwrap().parse().unwrap();
                        let dependencies = attribute("dependencies")
                            .unwrap_or_default()
                            .split_whitespace()
                            .map(|i| i.parse().unwrap())
                            .collect();
                        parsed.outputs.push((index, dependencies));
                    }
                    _ => {}
                }
            }
            Event::End(element) if element.name().as_ref() == b"Outputs" => in_outputs = false,
            Event::Eof => break,
            _ => {}
        }
    }
    parsed
}

#[test]
fn the_description_read_back_states_every_table_entry() {
    // What a master sees (attributes unescaped, numbers parsed) must be the table's entry,
    // each field compared: a writer that dropped an attribute, swapped two, escaped a
    // description wrongly or printed a number that does not parse back to the same bits
    // fails here.
    let parsed = parse(&model_description().0);
    let table = variables();
    assert_eq!(parsed.variables.len(), table.len());
    for (declared, entry) in parsed.variables.iter().zip(table) {
        let name = &entry.name;
        assert_eq!(declared.name, *name);
        assert_eq!(declared.value_reference, entry.value_reference, "{name}");
        assert_eq!(declared.description, entry.description, "{name}");
        assert_eq!(declared.causality, entry.causality().name(), "{name}");
        assert_eq!(declared.variability, entry.variability().name(), "{name}");
        assert_eq!(declared.unit, entry.unit.name(), "{name}");
        assert_eq!(declared.display_unit.as_deref(), entry.display_unit, "{name}");
        // Bit for bit: the start value a master sets back must be the default itself.
        assert_eq!(declared.start.map(f64::to_bits), entry.start().map(f64::to_bits), "start of {name}");
        let finite = |bound: f64| bound.is_finite().then_some(bound);
        assert_eq!(declared.min, finite(entry.min), "min of {name}");
        assert_eq!(declared.max, finite(entry.max), "max of {name}");
        match entry.causality() {
            // FMI 2.0: a parameter has initial="exact" and a start value; an input a start;
            // an output neither (its value is calculated).
            Causality::Parameter => {
                assert_eq!(declared.initial.as_deref(), Some("exact"), "{name}");
                assert!(declared.start.is_some(), "{name}");
            }
            Causality::Input => assert!(declared.start.is_some() && declared.initial.is_none(), "{name}"),
            Causality::Output => assert!(declared.start.is_none() && declared.initial.is_none(), "{name}"),
        }
        // A start value inside its own range, or the FMU refuses its own defaults.
        if let Some(start) = declared.start {
            assert!(entry.in_range(start), "{name}: start {start} outside [{}, {}]", entry.min, entry.max);
        }
        // The unit and display unit are defined in <UnitDefinitions>.
        let unit = parsed.units.iter().find(|(unit, _)| *unit == declared.unit);
        let (_, displays) = unit.unwrap_or_else(|| panic!("{name}: unit {} is not defined", declared.unit));
        if let Some(display) = &declared.display_unit {
            assert!(displays.contains(display), "{name}: {display} is not a display unit of {}", declared.unit);
        }
        // The look-ups by name and by number find this entry.
        assert_eq!(value_reference(name), Some(entry.value_reference));
        assert_eq!(variable(entry.value_reference).map(|v| &v.name), Some(name));
    }
    let mut names: Vec<&String> = parsed.variables.iter().map(|v| &v.name).collect();
    names.sort();
    names.dedup();
    assert_eq!(names.len(), parsed.variables.len(), "names are unique");
    // <Outputs> lists every output once, in order, and its dependencies are inputs.
    let outputs: Vec<usize> =
        (1..=parsed.variables.len()).filter(|&index| parsed.variables[index - 1].causality == "output").collect();
    assert_eq!(parsed.outputs.iter().map(|(index, _)| *index).collect::<Vec<_>>(), outputs);
    for (index, dependencies) in &parsed.outputs {
        for &dependency in dependencies {
            let on = &parsed.variables[dependency - 1];
            assert_eq!(on.causality, "input", "{} depends on {}", parsed.variables[index - 1].name, on.name);
        }
    }
}

// ---------------------------------------------------------------------------------------
// The GUID.

/// The digest the GUID is taken with, of any description text.
fn digest(text: &str) -> String {
    ringpack::model_description::guid_of(text)
}

/// The description with its GUID attribute emptied: what the GUID is computed from.
fn without_guid() -> String {
    let (xml, id) = model_description();
    let attribute = format!("guid=\"{id}\"");
    assert_eq!(xml.matches(&attribute).count(), 1, "the GUID appears once, as the attribute");
    xml.replace(&attribute, "guid=\"\"")
}

/// `text` with `from` replaced by `to` inside the ScalarVariable named `name` (or, with
/// `to = None`, that whole declaration and its index comment removed).
fn edit_variable(text: &str, name: &str, from: &str, to: Option<&str>) -> String {
    let start = text.find(&format!("<ScalarVariable name=\"{name}\"")).unwrap_or_else(|| panic!("{name}"));
    let end = start + text[start..].find("</ScalarVariable>").unwrap() + "</ScalarVariable>".len();
    let declaration = &text[start..end];
    match to {
        Some(to) => {
            assert!(declaration.contains(from), "{name} has no {from}");
            format!("{}{}{}", &text[..start], declaration.replacen(from, to, 1), &text[end..])
        }
        None => {
            let comment = text[..start].rfind("<!--").unwrap();
            format!("{}{}", &text[..comment], &text[end..].trim_start_matches('\n'))
        }
    }
}

#[test]
fn the_guid_is_the_digest_of_the_description_alone() {
    // Nothing but the description's text enters the GUID: no build time, path, host or
    // random number (a rebuild of the same interface keeps it; the checked-in description,
    // written by an earlier build, carries the same GUID), and nothing of the code behind it
    // (a change to the physics, the solver or the documentation page keeps it).
    let (xml, id) = model_description();
    assert_eq!(digest(&without_guid()), id.as_str(), "the GUID is the digest of the description without it");
    assert_eq!(guid(), id.as_str());
    assert!(checked_in().contains(&format!("guid=\"{id}\"")));
    assert_eq!(id.len(), 38, "{{8-4-4-4-12}}: {id}");
    assert!(xml.starts_with("<?xml"));
}

#[test]
fn every_change_of_the_interface_moves_the_guid() {
    // Each edit is one a master would notice (FMI 2.0 2.2.1: the GUID must change with the
    // description); each must give a new GUID, and no two the same.
    let original = without_guid();
    let land2 = value_reference("land2.p").unwrap();
    let edits: Vec<(&str, String)> = vec![
        (
            "a variable renamed",
            edit_variable(&original, "land2.p", "name=\"land2.p\"", Some("name=\"land2.pressure\"")),
        ),
        (
            "a value reference changed",
            edit_variable(
                &original,
                "land2.p",
                &format!("valueReference=\"{land2}\""),
                Some(&format!("valueReference=\"{}\"", land2 + 1000)),
            ),
        ),
        (
            "a causality changed",
            edit_variable(&original, "ring1.end_gap", "causality=\"parameter\"", Some("causality=\"input\"")),
        ),
        (
            "a variability changed",
            edit_variable(&original, "ring1.end_gap", "variability=\"fixed\"", Some("variability=\"tunable\"")),
        ),
        ("a unit changed", edit_variable(&original, "ring1.end_gap", "unit=\"m\"", Some("unit=\"mm\""))),
        (
            "a start value changed",
            edit_variable(&original, "ring1.end_gap", "start=\"0.00025\"", Some("start=\"0.0003\"")),
        ),
        ("a minimum changed", edit_variable(&original, "ring1.end_gap", "min=\"1e-6\"", Some("min=\"2e-6\""))),
        ("a maximum changed", edit_variable(&original, "ring1.end_gap", "max=\"0.005\"", Some("max=\"0.006\""))),
        ("a display unit dropped", edit_variable(&original, "land2.p", " displayUnit=\"bar\"", Some(""))),
        ("a variable removed", edit_variable(&original, "friction.power", "", None)),
        (
            "a capability withdrawn",
            original.replacen("canGetAndSetFMUstate=\"true\"", "canGetAndSetFMUstate=\"false\"", 1),
        ),
        ("a direct dependency dropped", original.replacen("dependencies=\"2\"", "dependencies=\"\"", 1)),
        // Not an interface change, and the GUID moves too: every byte of the description
        // counts, so the rule errs on the side of a new GUID.
        (
            "a description reworded",
            edit_variable(&original, "land2.p", "Second-land pressure", Some("Pressure of the second land")),
        ),
    ];
    let mut seen = vec![digest(&original)];
    for (what, edited) in &edits {
        assert_ne!(edited, &original, "{what}: the edit found its text");
        let moved = digest(edited);
        assert!(!seen.contains(&moved), "{what}: GUID {moved} is not new");
        seen.push(moved);
    }
    assert_eq!(seen[0], guid());
}

// ---------------------------------------------------------------------------------------
// The dispatch, through the C functions, for every variable.

fn instantiate() -> fmi2Component {
    let name = CString::new("dispatch").unwrap();
    let id = CString::new(guid()).unwrap();
    let functions = callbacks();
    let component = fmi2Instantiate(name.as_ptr(), FMI2_CO_SIMULATION, id.as_ptr(), null(), &functions, 0, 0);
    assert!(!component.is_null());
    component
}

fn get_each(c: fmi2Component, references: &[u32]) -> Vec<f64> {
    references
        .iter()
        .map(|reference| {
            let mut value = f64::NAN;
            assert_eq!(fmi2GetReal(c, reference, 1, &mut value), OK, "get {reference}");
            value
        })
        .collect()
}

fn get_all(c: fmi2Component, references: &[u32]) -> Vec<f64> {
    let mut values = vec![f64::NAN; references.len()];
    assert_eq!(fmi2GetReal(c, references.as_ptr(), references.len(), values.as_mut_ptr()), OK);
    values
}

/// A value for each variable that no other variable is given and that is not its start:
/// `start + f (max - start)`, `f` a small fraction distinct per variable, so that two
/// setters that write one field, or a getter that reads another's, show.
fn distinct_values(settable: &[&ringpack::variables::Variable]) -> Vec<f64> {
    let values: Vec<f64> = settable
        .iter()
        .enumerate()
        .map(|(k, v)| {
            let start = v.start().unwrap();
            let fraction = 0.01 + 1e-4 * k as f64;
            // The method is chosen by its order, 2 or 3: the other one.
            // The inlet is starved (1) or flooded (0): the other one.
            let value = match v.name.as_str() {
                "solver.order" => 5.0 - start,
                "oil.starved_inlet" => 1.0 - start,
                // On by default, at its range's top: read back below it (this test reads
                // values back, it does not run them).
                "solver.held_input_extrapolation" => start - 0.5 - fraction,
                _ => start + fraction * (v.max - start),
            };
            assert!(v.in_range(value) && value != start, "{}: {value}", v.name);
            value
        })
        .collect();
    let mut sorted = values.clone();
    sorted.sort_by(f64::total_cmp);
    sorted.dedup();
    assert_eq!(sorted.len(), values.len(), "the values are distinct");
    values
}

#[test]
fn every_parameter_and_input_set_through_fmi2_set_real_reads_back() {
    let settable: Vec<_> = variables().iter().filter(|v| v.causality() != Causality::Output).collect();
    let references: Vec<u32> = settable.iter().map(|v| v.value_reference).collect();
    let values = distinct_values(&settable);
    let c = instantiate();
    assert_eq!(fmi2EnterInitializationMode(c), OK);
    // Before anything is set the FMU reports the description's start values.
    let starts: Vec<f64> = settable.iter().map(|v| v.start().unwrap()).collect();
    assert_eq!(get_each(c, &references), starts);
    // All in one call, read back one by one and all at once.
    assert_eq!(fmi2SetReal(c, references.as_ptr(), references.len(), values.as_ptr()), OK);
    for ((variable, read), value) in settable.iter().zip(get_each(c, &references)).zip(&values) {
        assert_eq!(read, *value, "{} reads back", variable.name);
    }
    assert_eq!(get_all(c, &references), values);
    // One by one, in reverse, back to the start values: each call moves its variable only.
    for (k, (variable, start)) in settable.iter().zip(&starts).enumerate().rev() {
        assert_eq!(fmi2SetReal(c, &variable.value_reference, 1, start), OK, "{}", variable.name);
        let read = get_all(c, &references);
        assert_eq!(read[k], *start, "{}", variable.name);
        assert_eq!(read[..k], values[..k], "setting {} moved another variable", variable.name);
    }
    fmi2FreeInstance(c);
}

#[test]
fn every_output_is_readable_and_finite_after_a_few_steps_and_none_is_settable() {
    let outputs: Vec<_> = variables().iter().filter(|v| v.causality() == Causality::Output).collect();
    let references: Vec<u32> = outputs.iter().map(|v| v.value_reference).collect();
    assert!(references.len() > 50, "{} outputs", references.len());
    let c = instantiate();
    assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
    assert_eq!(fmi2EnterInitializationMode(c), OK);
    let omega = value_reference("omega").unwrap();
    assert_eq!(fmi2SetReal(c, &omega, 1, &OMEGA), OK);
    // Readable in initialization mode already.
    assert!(get_all(c, &references).iter().all(|v| v.is_finite()));
    assert_eq!(fmi2ExitInitializationMode(c), OK);
    // Twenty 1-degree steps of the reference pressure, from firing TDC.
    let trace = PressureTrace::reference().unwrap();
    let p_cyl = value_reference("p_cyl").unwrap();
    let h = 1f64.to_radians() / OMEGA;
    for k in 0..20 {
        let t = k as f64 * h;
        assert_eq!(fmi2SetReal(c, &p_cyl, 1, &trace.pressure(OMEGA * t)), OK);
        assert_eq!(fmi2DoStep(c, t, h, 1), OK);
    }
    let each = get_each(c, &references);
    for (variable, value) in outputs.iter().zip(&each) {
        assert!(value.is_finite(), "{} = {value}", variable.name);
    }
    // The array call gives what the single calls give, in the caller's order.
    assert_eq!(get_all(c, &references), each);
    let reversed: Vec<u32> = references.iter().rev().copied().collect();
    assert_eq!(get_all(c, &reversed), each.iter().rev().copied().collect::<Vec<_>>());
    // The pack pressures have risen off the crankcase pressure: the outputs show the run.
    let land2 = get_each(c, &[value_reference("land2.p").unwrap()])[0];
    assert!(land2 > 1.05 * 1.013e5, "land 2 at {land2} Pa 20 degrees after firing TDC");
    // An output cannot be set; the refusal changes nothing.
    for (variable, value) in outputs.iter().zip(&each) {
        assert_eq!(fmi2SetReal(c, &variable.value_reference, 1, value), ERROR, "{} is settable", variable.name);
    }
    assert_eq!(get_all(c, &references), each);
    // Inputs stay settable while stepping, and read back.
    for variable in variables().iter().filter(|v| v.causality() == Causality::Input) {
        let value = 1.01 * variable.start().unwrap();
        assert_eq!(fmi2SetReal(c, &variable.value_reference, 1, &value), OK, "{}", variable.name);
        assert_eq!(get_each(c, &[variable.value_reference])[0], value, "{}", variable.name);
    }
    // A retired number is refused, not read as whatever took its place.
    for retirement in retired() {
        let mut value = 0.0;
        assert_eq!(fmi2GetReal(c, &retirement.value_reference, 1, &mut value), ERROR, "{}", retirement.name);
    }
    fmi2FreeInstance(c);
}

// ---------------------------------------------------------------------------------------
// Value references.

/// `tests/data/value_references.txt`: (name, value reference) as frozen at the start of the
/// docs branch.
fn frozen_value_references() -> Vec<(String, u32)> {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/value_references.txt");
    std::fs::read_to_string(path)
        .expect("tests/data/value_references.txt is checked in")
        .lines()
        .filter(|line| !line.starts_with('#') && !line.trim().is_empty())
        .map(|line| {
            let (name, reference) = line.split_once(' ').expect("name and value reference");
            (name.to_string(), reference.parse().expect("a number"))
        })
        .collect()
}

#[test]
fn no_value_reference_ever_changes_or_is_reused() {
    let parsed: Vec<(String, u32)> =
        parse(&model_description().0).variables.into_iter().map(|v| (v.name, v.value_reference)).collect();
    let frozen = frozen_value_references();
    assert!(frozen.len() > 100, "the frozen list is read: {} rows", frozen.len());
    let retired = retired();
    for (name, reference) in &frozen {
        match parsed.iter().find(|v| &v.0 == name) {
            Some(current) => assert_eq!(current.1, *reference, "{name} changed its value reference"),
            None => assert!(
                retired.iter().any(|r| r.name == name && r.value_reference == *reference),
                "{name} ({reference}) left the description without being retired"
            ),
        }
    }
    // A retired number belongs to no variable, and a new variable takes a number above
    // every frozen one.
    let highest_frozen = frozen.iter().map(|v| v.1).max().unwrap();
    for retirement in retired {
        assert!(variable(retirement.value_reference).is_none(), "{} is retired", retirement.name);
        assert!(parsed.iter().all(|v| v.1 != retirement.value_reference));
    }
    for (name, reference) in &parsed {
        if !frozen.iter().any(|v| &v.0 == name) {
            assert!(*reference > highest_frozen, "new variable {name} must take a number after {highest_frozen}");
        }
    }
    // Unique numbers.
    let mut references: Vec<u32> = parsed.iter().map(|v| v.1).collect();
    references.sort_unstable();
    references.dedup();
    assert_eq!(references.len(), parsed.len());
}

#[test]
fn the_oil_density_parameters_are_retired() {
    for (name, reference) in [("oil.rho0", 120), ("oil.thermal_expansion", 121)] {
        assert_eq!(value_reference(name), None, "{name} is gone");
        assert!(variable(reference).is_none());
        assert!(retired().iter().any(|r| r.name == name && r.value_reference == reference));
    }
    // Its neighbours keep their numbers.
    assert_eq!(value_reference("oil.alpha0"), Some(119));
    assert_eq!(value_reference("contact.sigma"), Some(122));
}

#[test]
fn interface_variables_are_present_with_their_units() {
    let table = variables();
    let unit_of = |name: &str| {
        table.iter().find(|v| v.name == name).map(|v| v.unit.name()).unwrap_or_else(|| panic!("{name} missing"))
    };
    for (name, unit) in [
        ("p_cyl", "Pa"),
        ("omega", "rad/s"),
        ("p_crankcase", "Pa"),
        ("T_liner", "K"),
        ("theta", "rad"),
        ("land2.p", "Pa"),
        ("land3.p", "Pa"),
        ("groove3.p", "Pa"),
        ("ring1.lift", "1"),
        ("ring3.z", "m"),
        ("ring2.lift_ID", "1"),
        ("ring2.twist", "rad"),
        ("ring1.mdot_gap", "kg/s"),
        ("ring1.mdot_flank", "kg/s"),
        ("blowby.mdot", "kg/s"),
        ("blowby.mass", "kg"),
        ("blowby.per_cycle", "kg/cycle"),
        ("blowby.Vdot", "m3/s"),
        ("blowby.fraction", "1"),
        ("blowback.mdot", "kg/s"),
        ("blowback.per_cycle", "kg/cycle"),
        ("crevice.mdot_return", "kg/s"),
        ("crevice.per_cycle", "kg/cycle"),
        ("friction.F", "N"),
        ("friction.power", "W"),
    ] {
        assert_eq!(unit_of(name), unit, "{name}");
    }
}
