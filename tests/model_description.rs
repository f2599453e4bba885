//! The checked-in modelDescription.xml, the variable table and the FMI dispatch agree.

use quick_xml::events::Event;
use ringpack::model_description::{guid, model_description};
use ringpack::variables::{retired, value_reference, variable, variables};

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

/// (name, valueReference, causality, start) of every ScalarVariable in the XML.
fn parse_variables(xml: &str) -> Vec<(String, u32, String, Option<f64>)> {
    let mut reader = quick_xml::Reader::from_str(xml);
    let mut out = Vec::new();
    let mut current: Option<(String, u32, String)> = None;
    loop {
        match reader.read_event().expect("well-formed XML") {
            Event::Start(element) | Event::Empty(element) => {
                let attribute = |name: &str| {
                    element
                        .attributes()
                        .flatten()
                        .find(|a| a.key.as_ref() == name.as_bytes())
                        .map(|a| a.unescape_value().unwrap().into_owned())
                };
                match element.name().as_ref() {
                    b"ScalarVariable" => {
                        current = Some((
                            attribute("name").unwrap(),
                            attribute("valueReference").unwrap().parse().unwrap(),
                            attribute("causality").unwrap(),
                        ))
                    }
                    b"Real" => {
                        let (name, reference, causality) = current.take().expect("Real inside ScalarVariable");
                        out.push((name, reference, causality, attribute("start").map(|s| s.parse().unwrap())));
                    }
                    _ => {}
                }
            }
            Event::Eof => break,
            _ => {}
        }
    }
    out
}

#[test]
fn xml_code_and_start_values_come_from_one_table() {
    let parsed = parse_variables(&model_description().0);
    let table = variables();
    assert_eq!(parsed.len(), table.len());
    for ((name, reference, causality, start), table_variable) in parsed.iter().zip(table) {
        assert_eq!(name, &table_variable.name);
        assert_eq!(*reference, table_variable.value_reference, "{name}");
        assert_eq!(value_reference(name), Some(*reference));
        let by_reference = variable(*reference).unwrap_or_else(|| panic!("no variable at {reference}"));
        assert_eq!(&by_reference.name, name, "the look-up by value reference finds {name}");
        assert_eq!(causality, table_variable.causality().name());
        assert_eq!(*start, table_variable.start(), "start value of {name}");
    }
    // Names are unique.
    let mut names: Vec<&String> = parsed.iter().map(|v| &v.0).collect();
    names.sort();
    names.dedup();
    assert_eq!(names.len(), parsed.len());
}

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
    let parsed = parse_variables(&model_description().0);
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
    for (name, reference, ..) in &parsed {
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
fn guid_is_derived_from_the_content() {
    let (xml, id) = model_description();
    assert!(xml.contains(&format!("guid=\"{id}\"")));
    assert_eq!(id, guid());
    assert_eq!(id.len(), 38, "{{8-4-4-4-12}}: {id}");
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
