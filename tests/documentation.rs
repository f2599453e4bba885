//! The shipped `documentation/index.html` is true (issue 12, item 5): it names every
//! variable with its value reference and the integrator in use, its scope sections say
//! what the README says now, it is well-formed and escaped; and the README's figures match
//! the variable table.

use quick_xml::events::Event;
use ringpack::cosim::Parameters;
use ringpack::documentation::{
    self, default_integrator, markdown_items, markdown_section, page, SettledCycle, LIMITATIONS_HEADING,
    MODELLED_HEADING,
};
use ringpack::variables::{retired, variables, Causality};

fn readme() -> String {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md");
    std::fs::read_to_string(path).expect("README.md")
}

/// A cycle of made-up samples: the page's text does not depend on the plot's data, and ten
/// real cycles (what `fmu-build` runs) would cost seconds unoptimised in every test.
fn samples() -> SettledCycle {
    let angle: Vec<f64> = (0..=720).map(f64::from).collect();
    let wave = |scale: f64| angle.iter().map(|a| scale * (1.0 + (a.to_radians()).sin())).collect::<Vec<_>>();
    SettledCycle { cycle: 10, land2: wave(2.0), land3: wave(1.5), lifts: [wave(0.5), wave(0.4), wave(0.3)], angle }
}

/// The page parsed as XML: element names with their `id`, and the text of each element
/// that has an `id`, unescaped, tags stripped.
struct Parsed {
    texts: Vec<(String, String)>,
    list_items: Vec<(String, String)>,
    table_cells: Vec<Vec<String>>,
}

fn parse(html: &str) -> Parsed {
    let body = html.strip_prefix("<!DOCTYPE html>\n").expect("an HTML5 doctype");
    let mut reader = quick_xml::Reader::from_str(body);
    let mut stack: Vec<(String, Option<String>)> = Vec::new();
    let mut texts: Vec<(String, String)> = Vec::new();
    let mut list_items = Vec::new();
    let mut table_cells: Vec<Vec<String>> = Vec::new();
    let mut current_item: Option<String> = None;
    let mut current_cell: Option<String> = None;
    loop {
        match reader.read_event().unwrap_or_else(|error| panic!("the page is not well-formed: {error}")) {
            Event::Start(element) => {
                let name = String::from_utf8(element.name().as_ref().to_vec()).unwrap();
                let id = element
                    .attributes()
                    .flatten()
                    .find(|a| a.key.as_ref() == b"id")
                    .map(|a| a.unescape_value().unwrap().into_owned());
                if let Some(id) = &id {
                    texts.push((id.clone(), String::new()));
                }
                match name.as_str() {
                    "li" => current_item = Some(String::new()),
                    "tr" => table_cells.push(Vec::new()),
                    "td" => current_cell = Some(String::new()),
                    _ => {}
                }
                stack.push((name, id));
            }
            Event::End(element) => {
                let (name, _) = stack.pop().expect("balanced");
                assert_eq!(name.as_bytes(), element.name().as_ref());
                match name.as_str() {
                    "li" => {
                        let list = stack.iter().rev().find_map(|(_, id)| id.clone()).unwrap_or_default();
                        list_items.push((list, current_item.take().unwrap()));
                    }
                    "td" => table_cells.last_mut().unwrap().push(current_cell.take().unwrap()),
                    _ => {}
                }
            }
            Event::Text(text) => {
                let text = text.decode().unwrap().into_owned();
                let text = quick_xml::escape::unescape(&text).expect("escaped text").into_owned();
                for (_, id) in &stack {
                    if let Some(id) = id {
                        texts.iter_mut().rev().find(|(name, _)| name == id).unwrap().1.push_str(&text);
                    }
                }
                for buffer in [&mut current_item, &mut current_cell].into_iter().flatten() {
                    buffer.push_str(&text);
                }
            }
            Event::GeneralRef(reference) => {
                let name = reference.decode().unwrap().into_owned();
                let text = match name.as_str() {
                    "amp" => "&",
                    "lt" => "<",
                    "gt" => ">",
                    "quot" => "\"",
                    "#39" => "'",
                    other => panic!("unexpected entity &{other};"),
                };
                for buffer in [&mut current_item, &mut current_cell].into_iter().flatten() {
                    buffer.push_str(text);
                }
                for (_, id) in &stack {
                    if let Some(id) = id {
                        texts.iter_mut().rev().find(|(name, _)| name == id).unwrap().1.push_str(text);
                    }
                }
            }
            Event::Eof => break,
            _ => {}
        }
    }
    assert!(stack.is_empty(), "unclosed elements: {stack:?}");
    Parsed { texts, list_items, table_cells }
}

fn text_of<'a>(parsed: &'a Parsed, id: &str) -> &'a str {
    &parsed.texts.iter().find(|(name, _)| name == id).unwrap_or_else(|| panic!("no element #{id}")).1
}

/// Markdown as plain text: what a reader sees of it (code and emphasis markers and link
/// targets dropped), whitespace collapsed.
fn plain(markdown: &str) -> String {
    let mut text = String::new();
    let mut rest = markdown;
    while let Some(c) = rest.chars().next() {
        if let Some(after) = rest.strip_prefix('[') {
            if let Some((label, tail)) = after.split_once("](") {
                if let Some(close) = tail.find(')') {
                    text.push_str(label);
                    rest = &tail[close + 1..];
                    continue;
                }
            }
        }
        if c != '`' && !(c == '*' && !rest[1..].starts_with(' ')) {
            text.push(c);
        }
        rest = &rest[c.len_utf8()..];
    }
    normalise(&text)
}

fn normalise(text: &str) -> String {
    text.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// Sentences of a text (split at ". ").
fn sentences(text: &str) -> Vec<String> {
    text.split(". ").map(|s| normalise(s.trim_end_matches('.'))).filter(|s| !s.is_empty()).collect()
}

#[test]
fn the_page_names_every_variable_with_its_value_reference_and_unit() {
    let parsed = parse(&page("{guid}", &samples()));
    let rows: Vec<&Vec<String>> = parsed.table_cells.iter().filter(|row| row.len() == 9).collect();
    let table = variables();
    assert_eq!(rows.len(), table.len(), "one row per variable");
    for (row, variable) in rows.iter().zip(table) {
        assert_eq!(row[0], variable.value_reference.to_string());
        assert_eq!(row[1], variable.name);
        assert_eq!(row[2], variable.causality().name());
        assert_eq!(row[3], variable.variability().name());
        assert_eq!(row[4], variable.unit.name());
        assert_eq!(row[5], variable.display_unit.unwrap_or(""));
        assert_eq!(row[7], variable.start().map(|v| format!("{v:?}")).unwrap_or_default(), "{}", variable.name);
        assert_eq!(row[8], variable.description, "the description, unescaped, is the table's");
        if variable.causality() != Causality::Output {
            assert_eq!(row[6], format!("[{:?}, {:?}]", variable.min, variable.max), "{}", variable.name);
        }
    }
    for retirement in retired() {
        assert!(
            parsed.table_cells.iter().any(|row| row.len() == 3
                && row[0] == retirement.value_reference.to_string()
                && row[1] == retirement.name),
            "retired {} is listed",
            retirement.name
        );
    }
}

#[test]
fn the_page_names_the_integrator_in_use_and_no_other_as_the_default() {
    let parsed = parse(&page("{guid}", &samples()));
    let text = text_of(&parsed, "integrator");
    let solver = Parameters::default().solver;
    let name = default_integrator();
    assert!(text.contains(&format!("integrates with {name},")), "{text}");
    assert!(text.contains(&format!("relative tolerance {:?}", solver.relative_tolerance)), "{text}");
    // The other method is offered by its order, never named as the one in use.
    let other = if name == "ROS2S" { "ROS34PW2" } else { "ROS2S" };
    assert!(!text.contains(&format!("integrates with {other}")));
    assert!(text.contains(&format!("selects {other}")), "{text}");
    assert_eq!(name, format!("{:?}", solver.method()).to_uppercase(), "the name is the default Method's");
}

#[test]
fn the_scope_sections_say_what_the_readme_says_now() {
    let readme = readme();
    let parsed = parse(&page("{guid}", &samples()));
    for (id, heading) in [("modelled", MODELLED_HEADING), ("limitations", LIMITATIONS_HEADING)] {
        let section = markdown_section(&readme, heading).unwrap_or_else(|| panic!("README has ## {heading}"));
        let readme_items: Vec<String> = markdown_items(section).iter().map(|item| plain(item)).collect();
        assert!(readme_items.len() >= 5, "{heading}: {} items read", readme_items.len());
        let page_items: Vec<String> =
            parsed.list_items.iter().filter(|(list, _)| list == id).map(|(_, text)| normalise(text)).collect();
        // No sentence on the page that the README's section no longer has, and none missing.
        let readme_text = readme_items.join(" ");
        for item in &page_items {
            for sentence in sentences(item) {
                assert!(readme_text.contains(&sentence), "#{id} says what README's {heading} does not: {sentence:?}");
            }
        }
        assert_eq!(page_items, readme_items, "#{id} is README's {heading}, item by item");
    }
}

#[test]
fn the_page_is_escaped_and_states_the_step_limit_and_input_derivatives() {
    let html = page("<guid & \"quotes\">", &samples());
    assert!(html.contains("&lt;guid &amp; &quot;quotes&quot;&gt;"), "the GUID is escaped");
    assert!(!html.contains("ROS34PW2 with an analytic Jacobian, sub-stepping"), "the old false text is gone");
    let parsed = parse(&html);
    let limit = text_of(&parsed, "step-limit");
    assert!(limit.contains(&format!("at most {:?} deg", documentation::COMMUNICATION_STEP_LIMIT_DEG)), "{limit}");
    assert!(html.contains("fmi2SetRealInputDerivatives"));
    assert!(html.contains("canInterpolateInputs</code> = true"));
    // No Markdown left over in the rendered README sections.
    for (_, item) in &parsed.list_items {
        assert!(!item.contains('`') && !item.contains("**"), "unrendered Markdown: {item}");
    }
}

#[test]
fn the_plot_has_two_labelled_panels_with_legends() {
    let plots = documentation::cycle_plots(&samples());
    assert_eq!(plots.matches("<svg ").count(), 2);
    assert_eq!(plots.matches("crank angle (deg, 0 = firing TDC)").count(), 2, "an x label on each panel");
    assert!(plots.contains("pressure (bar, absolute)"));
    assert!(plots.contains("lift z/c"));
    for label in ["land2.p", "land3.p", "ring1.lift", "ring2.lift", "ring3.lift"] {
        assert!(plots.contains(label), "legend names {label}");
    }
    assert_eq!(plots.matches("<polyline").count(), 5);
    // 721 points a curve, each inside the plot area.
    let first = plots.split("points=\"").nth(1).unwrap().split('"').next().unwrap();
    let points: Vec<(f64, f64)> = first
        .split(' ')
        .map(|p| {
            let (x, y) = p.split_once(',').unwrap();
            (x.parse().unwrap(), y.parse().unwrap())
        })
        .collect();
    assert_eq!(points.len(), 721);
    assert!(points.iter().all(|&(x, y)| (70.0..=700.0).contains(&x) && (30.0..=250.0).contains(&y)));
}

#[test]
fn a_settled_cycle_is_a_whole_cycle_of_the_reference_run() {
    let cycle = documentation::settled_cycle(1).expect("the reference run");
    assert_eq!(cycle.angle.len(), 721);
    assert_eq!((cycle.angle[0], cycle.angle[720]), (0.0, 720.0));
    // Land 2 rises above the crankcase pressure around firing; lifts stay in [0, 1].
    let peak = cycle.land2.iter().cloned().fold(0.0, f64::max);
    assert!(peak > 2.0 && peak < 10.0, "land 2 peak {peak} bar");
    assert!(cycle.lifts.iter().flatten().all(|&lift| (0.0..=1.0).contains(&lift)));
}

#[test]
fn the_readme_states_the_table_s_parameter_count() {
    let readme = readme();
    let count = variables().iter().filter(|v| v.causality() == Causality::Parameter).count();
    let marker = " parameters (`engine.*`";
    let at = readme.find(marker).expect("README's Using the FMU section gives the parameter count");
    let stated: usize = readme[..at]
        .rsplit(|c: char| !c.is_ascii_digit())
        .next()
        .and_then(|digits| digits.parse().ok())
        .expect("a number before \"parameters\"");
    assert_eq!(stated, count, "README says {stated} parameters, the table has {count}");
}

#[test]
fn the_checked_in_settled_cycle_is_the_one_a_fresh_run_gives() {
    // Packaging reads the plotted cycle from examples/figures/settled_cycle.csv instead of
    // running the model; this keeps it true: any change of the model's numbers shows here.
    let fresh = documentation::settled_cycle(documentation::PLOT_CYCLES).expect("the reference run");
    assert!(
        fresh.to_csv() == documentation::CHECKED_IN_CYCLE,
        "examples/figures/settled_cycle.csv is stale: run `cargo run --release --example settled_cycle -- --write`"
    );
    let read = documentation::SettledCycle::from_csv(documentation::CHECKED_IN_CYCLE).expect("it parses");
    assert_eq!(read.cycle, documentation::PLOT_CYCLES);
    assert_eq!(read.to_csv(), documentation::CHECKED_IN_CYCLE, "CSV round trip bit for bit");
    assert!(documentation::SettledCycle::from_csv("# cycle 3\nwrong header\n").is_err());
}
