//! `modelDescription.xml`, generated from the variable table (`crate::variables`) with
//! quick-xml. Never edit the checked-in copy under `modelDescription/`: `fmu-build`
//! rewrites it, and a test fails when it is stale.
//!
//! The GUID is a hash of the description with an empty GUID, so any change to a
//! variable, unit or capability changes it, and an FMU binary refuses a description that
//! is not its own.

use std::io::Cursor;
use std::sync::OnceLock;

use quick_xml::events::{BytesDecl, BytesText, Event};
use quick_xml::Writer;

use crate::variables::{variables, Access, Causality, Unit};

pub const MODEL_IDENTIFIER: &str = "RingPack";
pub const MODEL_NAME: &str = "RingPack";
pub const VERSION: &str = env!("CARGO_PKG_VERSION");
/// What the FMU is, in one sentence (the description's `description`, the page's opening).
pub const DESCRIPTION: &str =
    "Piston ring pack of a diesel engine: axial motion, twist and ring-liner oil film of two \
                               compression rings and the oil ring, gas flows between cylinder, lands, grooves and \
                               crankcase, blow-by and ring friction (after Hernandez-Comas et al., Lubricants 2021, 9, \
                               25)";

/// Log categories the FMU understands, with their meaning.
pub const LOG_CATEGORIES: [(&str, &str); 5] = [
    ("logStatusWarning", "Warnings: clamped values, recoverable conditions"),
    ("logStatusError", "Errors: refused inputs, parameters or calls, failed steps"),
    ("logStatusFatal", "Fatal errors: caught panics; the instance is unusable"),
    ("logEvents", "Events: completed cycles with their blow-by, inlet valve closing"),
    ("logAll", "Everything, including every call"),
];

/// The `<CoSimulation>` capability flags, each honest (INTERFACE.md); the documentation
/// page reads them from here too.
pub const CAPABILITIES: [(&str, &str); 10] = [
    ("needsExecutionTool", "false"),
    ("canHandleVariableCommunicationStepSize", "true"),
    // The input derivatives of `fmi2SetRealInputDerivatives` are followed inside the step.
    ("canInterpolateInputs", "true"),
    ("maxOutputDerivativeOrder", "0"),
    ("canRunAsynchronuously", "false"),
    ("canBeInstantiatedOnlyOncePerProcess", "false"),
    ("canNotUseMemoryManagementFunctions", "true"),
    ("canGetAndSetFMUstate", "true"),
    ("canSerializeFMUstate", "true"),
    ("providesDirectionalDerivative", "false"),
];

/// The value of a capability flag of [`CAPABILITIES`].
pub fn capability(name: &str) -> Option<&'static str> {
    CAPABILITIES.iter().find(|(flag, _)| *flag == name).map(|(_, value)| *value)
}

/// The description and its GUID, generated once per process.
pub fn model_description() -> &'static (String, String) {
    static DESCRIPTION: OnceLock<(String, String)> = OnceLock::new();
    DESCRIPTION.get_or_init(|| {
        let guid = guid_of(&render(""));
        (render(&guid), guid)
    })
}

pub fn guid() -> &'static str {
    &model_description().1
}

/// A GUID-shaped digest (two FNV-1a 64-bit hashes with different offsets): the GUID is this
/// digest of the description with an empty GUID. Public so that tests can take it of a
/// description the table did not produce.
pub fn guid_of(text: &str) -> String {
    let hash =
        |offset: u64| text.bytes().fold(offset, |hash, byte| (hash ^ byte as u64).wrapping_mul(0x0000_0100_0000_01b3));
    let (a, b) = (hash(0xcbf2_9ce4_8422_2325), hash(0x84222325cbf29ce4));
    format!(
        "{{{:08x}-{:04x}-{:04x}-{:04x}-{:012x}}}",
        a >> 32,
        (a >> 16) & 0xffff,
        a & 0xffff,
        b >> 48,
        b & 0xffff_ffff_ffff
    )
}

/// XML number: Rust's shortest round-trip form (`1e-6`, `101300.0`).
fn number(value: f64) -> String {
    format!("{value:?}")
}

fn render(guid: &str) -> String {
    let mut writer = Writer::new_with_indent(Cursor::new(Vec::new()), b' ', 2);
    write_document(&mut writer, guid).expect("writing XML to memory cannot fail");
    let mut text = String::from_utf8(writer.into_inner().into_inner()).expect("the writer emits UTF-8");
    text.push('\n');
    text
}

fn write_document(writer: &mut Writer<Cursor<Vec<u8>>>, guid: &str) -> std::io::Result<()> {
    writer.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
    let table = variables();
    let step = 1f64.to_radians() / (3600.0 * std::f64::consts::PI / 30.0);
    writer
        .create_element("fmiModelDescription")
        .with_attributes([
            ("fmiVersion", "2.0"),
            ("modelName", MODEL_NAME),
            ("guid", guid),
            ("description", DESCRIPTION),
            ("author", "RingPack developers"),
            ("version", VERSION),
            ("license", "MIT"),
            ("generationTool", "RingPack fmu-build"),
            ("variableNamingConvention", "structured"),
            ("numberOfEventIndicators", "0"),
        ])
        .write_inner_content(|writer| {
            writer
                .create_element("CoSimulation")
                .with_attribute(("modelIdentifier", MODEL_IDENTIFIER))
                .with_attributes(CAPABILITIES)
                .write_empty()?;
            writer.create_element("UnitDefinitions").write_inner_content(|writer| {
                for unit in Unit::ALL {
                    writer.create_element("Unit").with_attribute(("name", unit.name())).write_inner_content(
                        |writer| {
                            let exponents: Vec<(&str, String)> = unit
                                .base_exponents()
                                .iter()
                                .filter(|(_, exponent)| *exponent != 0)
                                .map(|(name, exponent)| (*name, exponent.to_string()))
                                .collect();
                            writer
                                .create_element("BaseUnit")
                                .with_attributes(exponents.iter().map(|(name, value)| (*name, value.as_str())))
                                .write_empty()?;
                            for display in unit.display_units() {
                                let factor = number(display.factor);
                                let offset = number(display.offset);
                                let mut element = writer
                                    .create_element("DisplayUnit")
                                    .with_attributes([("name", display.name), ("factor", factor.as_str())]);
                                if display.offset != 0.0 {
                                    element = element.with_attribute(("offset", offset.as_str()));
                                }
                                element.write_empty()?;
                            }
                            Ok(())
                        },
                    )?;
                }
                Ok(())
            })?;
            writer.create_element("LogCategories").write_inner_content(|writer| {
                for (name, description) in LOG_CATEGORIES {
                    writer
                        .create_element("Category")
                        .with_attributes([("name", name), ("description", description)])
                        .write_empty()?;
                }
                Ok(())
            })?;
            let stop = number(10.0 * 720.0 * step);
            let step_text = number(step);
            writer
                .create_element("DefaultExperiment")
                .with_attributes([("startTime", "0.0"), ("stopTime", stop.as_str()), ("stepSize", step_text.as_str())])
                .write_empty()?;
            writer.create_element("ModelVariables").write_inner_content(|writer| {
                for (index, variable) in table.iter().enumerate() {
                    writer.write_event(Event::Comment(BytesText::new(&format!(" index {} ", index + 1))))?;
                    let reference = variable.value_reference.to_string();
                    let (causality, variability) = (variable.causality().name(), variable.variability().name());
                    let mut element = writer.create_element("ScalarVariable").with_attributes([
                        ("name", variable.name.as_str()),
                        ("valueReference", reference.as_str()),
                        ("description", variable.description.as_str()),
                        ("causality", causality),
                        ("variability", variability),
                    ]);
                    if variable.causality() == Causality::Parameter {
                        element = element.with_attribute(("initial", "exact"));
                    }
                    element.write_inner_content(|writer| {
                        let mut attributes: Vec<(&str, String)> = vec![("unit", variable.unit.name().to_string())];
                        if let Some(display) = variable.display_unit {
                            attributes.push(("displayUnit", display.to_string()));
                        }
                        if let Some(start) = variable.start() {
                            attributes.push(("start", number(start)));
                        }
                        if variable.min.is_finite() {
                            attributes.push(("min", number(variable.min)));
                        }
                        if variable.max.is_finite() {
                            attributes.push(("max", number(variable.max)));
                        }
                        writer
                            .create_element("Real")
                            .with_attributes(attributes.iter().map(|(name, value)| (*name, value.as_str())))
                            .write_empty()?;
                        Ok(())
                    })?;
                }
                Ok(())
            })?;
            writer.create_element("ModelStructure").write_inner_content(|writer| {
                let input_index = |input| {
                    table
                        .iter()
                        .position(|v| matches!(v.access, Access::Input(i) if i == input))
                        .expect("every input is in the table")
                        + 1
                };
                writer.create_element("Outputs").write_inner_content(|writer| {
                    for (index, variable) in table.iter().enumerate() {
                        if let Access::Output(_, depends_on) = &variable.access {
                            let mut indices: Vec<usize> = depends_on.iter().map(|&input| input_index(input)).collect();
                            indices.sort_unstable();
                            let dependencies = indices.iter().map(|i| i.to_string()).collect::<Vec<_>>().join(" ");
                            let kinds = vec!["dependent"; indices.len()].join(" ");
                            let position = (index + 1).to_string();
                            writer
                                .create_element("Unknown")
                                .with_attributes([
                                    ("index", position.as_str()),
                                    ("dependencies", dependencies.as_str()),
                                    ("dependenciesKind", kinds.as_str()),
                                ])
                                .write_empty()?;
                        }
                    }
                    Ok(())
                })?;
                // Initial values of the outputs depend on parameters and inputs alike: no
                // dependency list means "depends on all knowns", which is the truth.
                writer.create_element("InitialUnknowns").write_inner_content(|writer| {
                    for (index, variable) in table.iter().enumerate() {
                        if variable.causality() == Causality::Output {
                            let position = (index + 1).to_string();
                            writer
                                .create_element("Unknown")
                                .with_attribute(("index", position.as_str()))
                                .write_empty()?;
                        }
                    }
                    Ok(())
                })?;
                Ok(())
            })?;
            Ok(())
        })?;
    Ok(())
}
