//! The checked-in modelDescription.xml, the variable table and the FMI dispatch agree.

use quick_xml::events::Event;
use ringpack::model_description::{guid, model_description};
use ringpack::variables::{value_reference, variables, Causality};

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
    for (index, (name, reference, causality, start)) in parsed.iter().enumerate() {
        let variable = &table[index];
        assert_eq!(*reference as usize, index, "value reference = table index");
        assert_eq!(name, &variable.name);
        assert_eq!(value_reference(name), Some(*reference));
        let expected = match variable.causality() {
            Causality::Parameter => "parameter",
            Causality::Input => "input",
            Causality::Output => "output",
        };
        assert_eq!(causality, expected);
        assert_eq!(*start, variable.start(), "start value of {name}");
    }
    // Names are unique.
    let mut names: Vec<&String> = parsed.iter().map(|v| &v.0).collect();
    names.sort();
    names.dedup();
    assert_eq!(names.len(), parsed.len());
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
