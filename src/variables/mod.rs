//! The one table of model variables. Value references exist only here: the
//! modelDescription generator, the `fmi2GetReal`/`fmi2SetReal` dispatch, the start values
//! and the serialized state all read this table, so they cannot disagree.
//!
//! Value references are a written-out, stable numbering, not positions: users' saved master
//! configurations refer to them, so once given, a number belongs to its variable for good.
//! The builder numbers the declarations in table order (0, 1, 2, ... as they were when the
//! number was the table index); a removed variable leaves a [`TableBuilder::retire`] in its
//! place, which consumes its number so that it is never given again; a new variable is
//! declared after the last one (whatever group it belongs to) and so takes the next number.
//! `tests/data/value_references.txt` freezes the numbers and a test holds the table to it.
//! Every look-up by number goes through [`variable`].
//!
//! Start values are read from the default parameter set and default inputs through the same
//! accessors the FMU uses. An output's accessor reads one field of
//! [`Outputs`](crate::cosim::Outputs), which the driver fills: the table holds no physics.
//!
//! The declarations, in the order that numbers them, by group: [`inputs`], then the
//! outputs ([`outputs`]), the parameters ([`parameters`], with two inputs that were
//! parameters once, where their numbers were) and the step means ([`step_means`], the
//! first variables declared after the others). Units and display units are in [`units`].

mod inputs;
mod outputs;
mod parameters;
mod step_means;
mod units;

use std::sync::OnceLock;

pub use self::units::{DisplayUnit, Unit};
use crate::cosim::simulation::{Input, Inputs};
use crate::cosim::{Outputs, Parameters};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    Input,
    Output,
}

/// What lets the code reach a variable's value.
pub enum Access {
    Parameter(Box<dyn Fn(&mut Parameters) -> &mut f64 + Send + Sync>),
    Input(Input),
    /// An output: the field of [`Outputs`] it reads, with the inputs it depends on directly
    /// (feedthrough). A reference to a field, not a value, so that an accessor cannot
    /// compute: whatever an output needs is done where `Outputs` is filled.
    Output(Box<dyn Fn(&Outputs) -> &f64 + Send + Sync>, &'static [Input]),
}

pub struct Variable {
    /// The FMI value reference: stable for good (module doc).
    pub value_reference: u32,
    pub name: String,
    pub description: String,
    pub unit: Unit,
    pub display_unit: Option<&'static str>,
    /// Allowed range (parameters and inputs); refused outside.
    pub min: f64,
    pub max: f64,
    pub access: Access,
}

/// FMI variability, as the description declares it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variability {
    /// Set before initialization ends, constant afterwards.
    Fixed,
    Continuous,
}

impl Causality {
    /// The name `modelDescription.xml` uses.
    pub fn name(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::Input => "input",
            Causality::Output => "output",
        }
    }
}

impl Variability {
    /// The name `modelDescription.xml` uses.
    pub fn name(self) -> &'static str {
        match self {
            Variability::Fixed => "fixed",
            Variability::Continuous => "continuous",
        }
    }
}

impl Variable {
    pub fn causality(&self) -> Causality {
        match self.access {
            Access::Parameter(_) => Causality::Parameter,
            Access::Input(_) => Causality::Input,
            Access::Output(..) => Causality::Output,
        }
    }

    /// Parameters are fixed: the pack's constants (face tables, masses, stiffnesses) are
    /// derived from them once, at initialization.
    pub fn variability(&self) -> Variability {
        match self.causality() {
            Causality::Parameter => Variability::Fixed,
            Causality::Input | Causality::Output => Variability::Continuous,
        }
    }

    /// Start value from the defaults (parameters and inputs); `None` for outputs.
    pub fn start(&self) -> Option<f64> {
        match &self.access {
            Access::Parameter(field) => Some(*field(&mut Parameters::default())),
            Access::Input(input) => Some(input_value(&Inputs::default(), *input)),
            Access::Output(..) => None,
        }
    }

    /// Whether `value` is inside the allowed range.
    pub fn in_range(&self, value: f64) -> bool {
        value >= self.min && value <= self.max
    }
}

pub fn input_value(inputs: &Inputs, input: Input) -> f64 {
    input.value(inputs)
}

/// A value reference that belonged to a removed variable: never given again.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Retired {
    pub value_reference: u32,
    pub name: &'static str,
    /// Why it went, for the documentation and for the message to a master that still uses it.
    pub reason: &'static str,
}

struct Table {
    /// In value-reference order (the builder numbers in declaration order).
    variables: Vec<Variable>,
    retired: Vec<Retired>,
    /// Position in `variables` of each value reference (`None`: retired).
    by_reference: Vec<Option<usize>>,
}

fn table() -> &'static Table {
    static TABLE: OnceLock<Table> = OnceLock::new();
    TABLE.get_or_init(|| {
        let builder = build_table();
        let mut by_reference = vec![None; builder.next_reference as usize];
        for (position, variable) in builder.variables.iter().enumerate() {
            by_reference[variable.value_reference as usize] = Some(position);
        }
        Table { variables: builder.variables, retired: builder.retired, by_reference }
    })
}

/// The table, built once (immutable afterwards), in value-reference order.
pub fn variables() -> &'static [Variable] {
    &table().variables
}

/// The variable of a value reference: the one look-up by number (`None` for a number that
/// was never given or is retired).
pub fn variable(reference: u32) -> Option<&'static Variable> {
    let table = table();
    let position = (*table.by_reference.get(reference as usize)?)?;
    Some(&table.variables[position])
}

/// [`variable`], or why there is none, in words a user can act on (a retired number names
/// the variable it had).
pub fn lookup(reference: u32) -> Result<&'static Variable, String> {
    variable(reference).ok_or_else(|| match retired().iter().find(|r| r.value_reference == reference) {
        Some(retired) => format!("value reference {reference} ({}) is retired: {}", retired.name, retired.reason),
        None => format!("value reference {reference} does not exist (modelDescription.xml lists the valid ones)"),
    })
}

/// The retired value references, in order.
pub fn retired() -> &'static [Retired] {
    &table().retired
}

/// Value reference of a variable by name.
pub fn value_reference(name: &str) -> Option<u32> {
    variables().iter().find(|v| v.name == name).map(|v| v.value_reference)
}

/// Numbers the declarations in order; see the module doc for why numbers are never reused.
struct TableBuilder {
    variables: Vec<Variable>,
    retired: Vec<Retired>,
    next_reference: u32,
}

impl TableBuilder {
    fn take_reference(&mut self) -> u32 {
        let reference = self.next_reference;
        self.next_reference += 1;
        reference
    }

    /// Where a removed variable was declared: consumes its number for good. `reference` is
    /// the number it had, checked against the count so that a retirement in the wrong
    /// place fails at once instead of shifting every later number.
    fn retire(&mut self, reference: u32, name: &'static str, reason: &'static str) {
        assert_eq!(self.next_reference, reference, "{name} is retired where its value reference was");
        self.take_reference();
        self.retired.push(Retired { value_reference: reference, name, reason });
    }

    /// The next variable, numbered with the next value reference.
    fn declare(
        &mut self,
        name: String,
        description: String,
        unit: Unit,
        display_unit: Option<&'static str>,
        range: (f64, f64),
        access: Access,
    ) {
        let value_reference = self.take_reference();
        let (min, max) = range;
        self.variables.push(Variable { value_reference, name, description, unit, display_unit, min, max, access });
    }

    fn parameter(
        &mut self,
        name: impl Into<String>,
        unit: Unit,
        display_unit: Option<&'static str>,
        range: (f64, f64),
        description: impl Into<String>,
        field: impl Fn(&mut Parameters) -> &mut f64 + Send + Sync + 'static,
    ) {
        self.declare(name.into(), description.into(), unit, display_unit, range, Access::Parameter(Box::new(field)));
    }

    fn input(
        &mut self,
        input: Input,
        unit: Unit,
        display_unit: Option<&'static str>,
        range: (f64, f64),
        description: &str,
    ) {
        self.declare(
            input.name().to_string(),
            description.to_string(),
            unit,
            display_unit,
            range,
            Access::Input(input),
        );
    }

    fn output(
        &mut self,
        name: impl Into<String>,
        unit: Unit,
        display_unit: Option<&'static str>,
        description: impl Into<String>,
        depends_on: &'static [Input],
        field: impl Fn(&Outputs) -> &f64 + Send + Sync + 'static,
    ) {
        let range = (f64::NEG_INFINITY, f64::INFINITY);
        let access = Access::Output(Box::new(field), depends_on);
        self.declare(name.into(), description.into(), unit, display_unit, range, access);
    }
}

/// The table in declaration order, which is value-reference order: a group's declarations
/// stay where they are, and a new variable goes after the last group.
fn build_table() -> TableBuilder {
    let mut t = TableBuilder { variables: Vec::new(), retired: Vec::new(), next_reference: 0 };
    inputs::declare(&mut t);
    outputs::declare(&mut t);
    parameters::declare(&mut t);
    // New variables go here, after the last one: they take the next value references.
    // Step means of the flows and the enthalpy leaving the cylinder (issue 12).
    step_means::declare(&mut t);
    t
}

/// Check every parameter against its range, then their consistency.
pub fn check_parameters(parameters: &Parameters) -> Result<(), crate::model::parameters::ParameterError> {
    let mut copy = *parameters;
    for variable in variables() {
        if let Access::Parameter(field) = &variable.access {
            let value = *field(&mut copy);
            if !value.is_finite() || !variable.in_range(value) {
                return Err(crate::model::parameters::ParameterError::OutOfRange {
                    name: variable.name.as_str(),
                    value,
                    min: variable.min,
                    max: variable.max,
                });
            }
        }
    }
    parameters.check_consistency()
}
