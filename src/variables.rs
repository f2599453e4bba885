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
//! accessors the FMU uses.

use std::sync::OnceLock;

use crate::cosim::simulation::{Input, Inputs, Simulation, FOUR_PI};
use crate::cosim::Parameters;
use crate::model::pack::{PackEvaluation, FILM_GAP};
use crate::model::parameters::RING_COUNT;

/// Units of the table, each with its SI base-unit exponents and display units.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Unit {
    Pascal,
    RadianPerSecond,
    Radian,
    Kelvin,
    Metre,
    MetrePerSecond,
    MetrePerSecondSquared,
    Kilogram,
    KilogramPerSecond,
    KilogramPerCycle,
    CubicMetrePerSecond,
    CubicMetre,
    Newton,
    Watt,
    Dimensionless,
    PascalSecond,
    PerKelvin,
    PerPascal,
    KilogramPerCubicMetre,
    JoulePerKilogramKelvin,
    Second,
    Joule,
}

/// A display unit: `display = factor * value + offset`.
pub struct DisplayUnit {
    pub name: &'static str,
    pub factor: f64,
    pub offset: f64,
}

impl Unit {
    pub const ALL: [Unit; 22] = [
        Unit::Pascal,
        Unit::RadianPerSecond,
        Unit::Radian,
        Unit::Kelvin,
        Unit::Metre,
        Unit::MetrePerSecond,
        Unit::MetrePerSecondSquared,
        Unit::Kilogram,
        Unit::KilogramPerSecond,
        Unit::KilogramPerCycle,
        Unit::CubicMetrePerSecond,
        Unit::CubicMetre,
        Unit::Newton,
        Unit::Watt,
        Unit::Dimensionless,
        Unit::PascalSecond,
        Unit::PerKelvin,
        Unit::PerPascal,
        Unit::KilogramPerCubicMetre,
        Unit::JoulePerKilogramKelvin,
        Unit::Second,
        Unit::Joule,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Unit::Pascal => "Pa",
            Unit::RadianPerSecond => "rad/s",
            Unit::Radian => "rad",
            Unit::Kelvin => "K",
            Unit::Metre => "m",
            Unit::MetrePerSecond => "m/s",
            Unit::MetrePerSecondSquared => "m/s2",
            Unit::Kilogram => "kg",
            Unit::KilogramPerSecond => "kg/s",
            Unit::KilogramPerCycle => "kg/cycle",
            Unit::CubicMetrePerSecond => "m3/s",
            Unit::CubicMetre => "m3",
            Unit::Newton => "N",
            Unit::Watt => "W",
            Unit::Dimensionless => "1",
            Unit::PascalSecond => "Pa.s",
            Unit::PerKelvin => "1/K",
            Unit::PerPascal => "1/Pa",
            Unit::KilogramPerCubicMetre => "kg/m3",
            Unit::JoulePerKilogramKelvin => "J/(kg.K)",
            Unit::Second => "s",
            Unit::Joule => "J",
        }
    }

    /// Exponents of kg, m, s, K, rad in FMI's `BaseUnit`.
    pub fn base_exponents(self) -> [(&'static str, i32); 5] {
        let e = |kg, m, s, k, rad| [("kg", kg), ("m", m), ("s", s), ("K", k), ("rad", rad)];
        match self {
            Unit::Pascal => e(1, -1, -2, 0, 0),
            Unit::RadianPerSecond => e(0, 0, -1, 0, 1),
            Unit::Radian => e(0, 0, 0, 0, 1),
            Unit::Kelvin => e(0, 0, 0, 1, 0),
            Unit::Metre => e(0, 1, 0, 0, 0),
            Unit::MetrePerSecond => e(0, 1, -1, 0, 0),
            Unit::MetrePerSecondSquared => e(0, 1, -2, 0, 0),
            // One engine cycle is not an SI quantity: per-cycle masses carry kg.
            Unit::Kilogram | Unit::KilogramPerCycle => e(1, 0, 0, 0, 0),
            Unit::KilogramPerSecond => e(1, 0, -1, 0, 0),
            Unit::CubicMetrePerSecond => e(0, 3, -1, 0, 0),
            Unit::CubicMetre => e(0, 3, 0, 0, 0),
            Unit::Newton => e(1, 1, -2, 0, 0),
            Unit::Watt => e(1, 2, -3, 0, 0),
            Unit::Dimensionless => e(0, 0, 0, 0, 0),
            Unit::PascalSecond => e(1, -1, -1, 0, 0),
            Unit::PerKelvin => e(0, 0, 0, -1, 0),
            Unit::PerPascal => e(-1, 1, 2, 0, 0),
            Unit::KilogramPerCubicMetre => e(1, -3, 0, 0, 0),
            Unit::JoulePerKilogramKelvin => e(0, 2, -2, -1, 0),
            Unit::Second => e(0, 0, 1, 0, 0),
            Unit::Joule => e(1, 2, -2, 0, 0),
        }
    }

    /// Display units people use for this quantity.
    pub fn display_units(self) -> &'static [DisplayUnit] {
        macro_rules! du {
            ($name:expr, $factor:expr) => {
                DisplayUnit { name: $name, factor: $factor, offset: 0.0 }
            };
        }
        match self {
            Unit::Pascal => &[du!("bar", 1e-5), du!("kPa", 1e-3), du!("MPa", 1e-6)],
            Unit::RadianPerSecond => &[du!("rpm", 30.0 / std::f64::consts::PI)],
            Unit::Radian => &[du!("deg", 180.0 / std::f64::consts::PI)],
            Unit::Kelvin => &[DisplayUnit { name: "degC", factor: 1.0, offset: -273.15 }],
            Unit::Metre => &[du!("um", 1e6), du!("mm", 1e3)],
            Unit::Kilogram => &[du!("mg", 1e6), du!("g", 1e3)],
            Unit::KilogramPerSecond => &[du!("g/s", 1e3)],
            Unit::KilogramPerCycle => &[du!("g/cycle", 1e3), du!("mg/cycle", 1e6)],
            Unit::CubicMetrePerSecond => &[du!("L/min", 6e4)],
            Unit::CubicMetre => &[du!("cm3", 1e6)],
            Unit::Dimensionless => &[du!("%", 100.0)],
            Unit::PascalSecond => &[du!("mPa.s", 1e3)],
            _ => &[],
        }
    }
}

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
    /// An output, with the inputs it depends on directly (feedthrough).
    Output(Box<dyn Fn(&OutputContext) -> f64 + Send + Sync>, &'static [Input]),
}

/// What an output is computed from: the simulation and its evaluation at the current
/// time with the current inputs.
pub struct OutputContext<'a> {
    pub simulation: &'a Simulation,
    pub evaluation: &'a PackEvaluation,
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

    fn parameter(
        &mut self,
        name: impl Into<String>,
        unit: Unit,
        display_unit: Option<&'static str>,
        range: (f64, f64),
        description: impl Into<String>,
        field: impl Fn(&mut Parameters) -> &mut f64 + Send + Sync + 'static,
    ) {
        let value_reference = self.take_reference();
        self.variables.push(Variable {
            value_reference,
            name: name.into(),
            description: description.into(),
            unit,
            display_unit,
            min: range.0,
            max: range.1,
            access: Access::Parameter(Box::new(field)),
        });
    }

    fn input(
        &mut self,
        input: Input,
        unit: Unit,
        display_unit: Option<&'static str>,
        range: (f64, f64),
        description: &str,
    ) {
        let value_reference = self.take_reference();
        self.variables.push(Variable {
            value_reference,
            name: input.name().to_string(),
            description: description.to_string(),
            unit,
            display_unit,
            min: range.0,
            max: range.1,
            access: Access::Input(input),
        });
    }

    fn output(
        &mut self,
        name: impl Into<String>,
        unit: Unit,
        display_unit: Option<&'static str>,
        description: impl Into<String>,
        depends_on: &'static [Input],
        value: impl Fn(&OutputContext) -> f64 + Send + Sync + 'static,
    ) {
        let value_reference = self.take_reference();
        self.variables.push(Variable {
            value_reference,
            name: name.into(),
            description: description.into(),
            unit,
            display_unit,
            min: f64::NEG_INFINITY,
            max: f64::INFINITY,
            access: Access::Output(Box::new(value), depends_on),
        });
    }
}

/// Why the oil density's two parameters went.
const DENSITY_RETIRED: &str = "the oil density entered nothing (the Reynolds equation, paper Eq. 18, is \
                               incompressible), so its parameters were removed";

const CM3: Option<&str> = Some("cm3");
const MM: Option<&str> = Some("mm");
const UM: Option<&str> = Some("um");
const BAR: Option<&str> = Some("bar");
const DEG: Option<&str> = Some("deg");

fn build_table() -> TableBuilder {
    use Input::*;
    use Unit::*;
    let mut t = TableBuilder { variables: Vec::new(), retired: Vec::new(), next_reference: 0 };

    // Inputs.
    t.input(
        CylinderPressure,
        Pascal,
        BAR,
        CylinderPressure.range(),
        "Cylinder pressure above ring 1 (absolute); the top-land crevice is at this pressure",
    );
    t.input(
        CrankSpeed,
        RadianPerSecond,
        Some("rpm"),
        CrankSpeed.range(),
        "Crank speed; the crank angle theta is integrated from it",
    );
    t.input(CrankcasePressure, Pascal, BAR, CrankcasePressure.range(), "Crankcase pressure below ring 3 (absolute)");
    t.input(
        LinerTemperature,
        Kelvin,
        None,
        LinerTemperature.range(),
        "Liner temperature; oil properties are taken at it",
    );

    // Outputs: kinematics.
    t.output("theta", Radian, DEG, "Crank angle in [0, 4 pi), 0 = firing TDC", &[], |c| {
        c.evaluation.theta.rem_euclid(FOUR_PI)
    });
    t.output("piston.y", Metre, MM, "Piston pin height above the crank centre", &[], |c| c.evaluation.piston_position);
    t.output("piston.v", MetrePerSecond, None, "Piston velocity, positive towards the head", &[CrankSpeed], |c| {
        c.evaluation.piston_velocity
    });
    t.output("piston.a", MetrePerSecondSquared, None, "Piston acceleration", &[CrankSpeed], |c| {
        c.evaluation.piston_acceleration
    });
    // Pressures.
    t.output(
        "land2.p",
        Pascal,
        BAR,
        "Second-land pressure (between rings 1 and 2; the paper's location 1)",
        &[LandTemperature],
        |c| c.evaluation.pressures[1],
    );
    t.output(
        "land3.p",
        Pascal,
        BAR,
        "Third-land pressure (between rings 2 and 3; the paper's location 2)",
        &[LandTemperature],
        |c| c.evaluation.pressures[3],
    );
    for i in 0..RING_COUNT {
        t.output(
            format!("groove{}.p", i + 1),
            Pascal,
            BAR,
            format!("Gas pressure in the groove behind ring {}", i + 1),
            &[LandTemperature],
            move |c| c.evaluation.pressures[2 * i],
        );
    }
    // Rings.
    for i in 0..RING_COUNT {
        let n = i + 1;
        // A ring's twist follows its gas moment (the pressures at its edges) and its friction
        // (piston speed, oil viscosity) at once, and its sealing-edge gaps with it.
        let twist_inputs: &'static [Input] = match i {
            0 => &[CylinderPressure, CrankSpeed, LinerTemperature, LandTemperature],
            2 => &[CrankSpeed, CrankcasePressure, LinerTemperature, LandTemperature],
            _ => &[CrankSpeed, LinerTemperature, LandTemperature],
        };
        t.output(
            format!("ring{n}.lift"),
            Dimensionless,
            None,
            format!("Ring {n} normalised lift z/c: 0 on the lower groove flank, 1 on the upper"),
            &[],
            move |c| c.simulation.ring_lift(i) / c.simulation.parameters.rings[i].groove_clearance,
        );
        t.output(
            format!("ring{n}.z"),
            Metre,
            UM,
            format!("Ring {n} axial lift in its groove, clamped to [0, c]"),
            &[],
            move |c| c.simulation.ring_lift(i),
        );
        t.output(
            format!("ring{n}.lift_ID"),
            Dimensionless,
            None,
            format!("Ring {n} inner-edge lift over c, z + (a/2) psi"),
            twist_inputs,
            move |c| {
                c.simulation.ring_edge_lifts(i, c.evaluation).0 / c.simulation.parameters.rings[i].groove_clearance
            },
        );
        t.output(
            format!("ring{n}.lift_OD"),
            Dimensionless,
            None,
            format!("Ring {n} outer-edge lift over c, z - (a/2) psi"),
            twist_inputs,
            move |c| {
                c.simulation.ring_edge_lifts(i, c.evaluation).1 / c.simulation.parameters.rings[i].groove_clearance
            },
        );
        t.output(
            format!("ring{n}.twist"),
            Radian,
            DEG,
            format!("Ring {n} twist, positive = inner diameter up (quasi-static moment balance)"),
            twist_inputs,
            move |c| c.evaluation.rings[i].twist,
        );
        t.output(
            format!("ring{n}.F_friction"),
            Newton,
            None,
            format!("Ring-liner friction force on ring {n}, up positive (against the piston's motion)"),
            // The piston speed, the oil viscosity and the gas pressures at the face's edges.
            match i {
                0 => &[CylinderPressure, CrankSpeed, LinerTemperature, LandTemperature],
                2 => &[CrankSpeed, CrankcasePressure, LinerTemperature, LandTemperature],
                _ => &[CrankSpeed, LinerTemperature, LandTemperature],
            },
            move |c| c.evaluation.rings[i].friction_force,
        );
        t.output(
            format!("ring{n}.h_film"),
            Metre,
            UM,
            format!("Minimum oil film thickness between ring {n}'s face and the liner"),
            &[],
            move |c| c.simulation.state.integrator.core[FILM_GAP[i]],
        );
        t.output(
            format!("ring{n}.W_asperity"),
            Newton,
            None,
            format!("Asperity contact load between ring {n}'s face and the liner (Greenwood-Tripp)"),
            &[],
            move |c| c.evaluation.rings[i].film.asperity_load * c.simulation.constants.circumference,
        );
        let both: &'static [Input] = match i {
            0 => &[CylinderPressure, LandTemperature],
            2 => &[CrankcasePressure, LandTemperature],
            _ => &[LandTemperature],
        };
        t.output(
            format!("ring{n}.mdot_gap"),
            KilogramPerSecond,
            Some("g/s"),
            format!("Mass flow through ring {n}'s end gap, positive downward (a sample at the communication point: for mass balances use ring{n}.mdot_gap_mean)"),
            both,
            move |c| c.evaluation.rings[i].end_gap_flow,
        );
        t.output(
            format!("ring{n}.mdot_flank"),
            KilogramPerSecond,
            Some("g/s"),
            format!("Mass flow from groove {n} over ring {n}'s lower flank, positive downward (a sample at the communication point: for mass balances use ring{n}.mdot_flank_mean)"),
            twist_inputs,
            move |c| c.evaluation.rings[i].lower_flank_flow,
        );
        t.output(
            format!("ring{n}.mdot_upper_flank"),
            KilogramPerSecond,
            Some("g/s"),
            format!("Mass flow over ring {n}'s upper flank into groove {n}, positive downward (a sample at the communication point: for mass balances use ring{n}.mdot_upper_flank_mean)"),
            twist_inputs,
            move |c| c.evaluation.rings[i].upper_flank_flow,
        );
    }
    // Blow-by and its relatives.
    t.output(
        "blowby.mdot",
        KilogramPerSecond,
        Some("g/s"),
        "Blow-by mass flow into the crankcase (ring 3 end gap and lower flank) (a sample at the communication point: for mass balances use blowby.mdot_mean)",
        &[CrankSpeed, CrankcasePressure, LinerTemperature, LandTemperature],
        |c| c.evaluation.blowby_flow(),
    );
    t.output("blowby.mass", Kilogram, Some("mg"), "Blow-by mass since the start", &[], |c| {
        c.simulation.state.integrator.quadrature[crate::model::pack::BLOWBY_MASS]
    });
    t.output(
        "blowby.per_cycle",
        KilogramPerCycle,
        Some("mg/cycle"),
        "Blow-by over the last completed 720-degree cycle (0 until one is complete)",
        &[],
        |c| c.simulation.state.last_cycle.map_or(0.0, |cycle| cycle.blowby),
    );
    t.output(
        "blowby.Vdot",
        CubicMetrePerSecond,
        Some("L/min"),
        "Volumetric blow-by at crankcase conditions (the current p_crankcase and engine.T_crankcase), averaged over the last completed cycle (0 until one is complete, and at a crankcase pressure too low for a finite volume)",
        &[CrankcasePressure, CrankcaseGasTemperature],
        |c| {
            let simulation = c.simulation;
            let density = simulation.state.inputs.crankcase_pressure
                / (simulation.parameters.gas.gas_constant * simulation.state.inputs.crankcase_gas_temperature);
            simulation.state.last_cycle.map_or(0.0, |cycle| {
                let volume_flow = cycle.blowby / cycle.duration / density;
                // A crankcase pressure of 0, or a subnormal one the input range admits
                // (1e-310 Pa), has no finite volume flow: reported as 0, like p = 0 always was.
                if cycle.duration > 0.0 && density > 0.0 && volume_flow.is_finite() {
                    volume_flow
                } else {
                    0.0
                }
            })
        },
    );
    t.output(
        "blowby.fraction",
        Dimensionless,
        Some("%"),
        "Last cycle's blow-by over the mass trapped at inlet valve closing (0 until both are known)",
        &[],
        |c| {
            let simulation = c.simulation;
            match simulation.state.last_cycle {
                // A subnormal trapped mass (from a cylinder pressure near 1e-310 Pa) traps
                // nothing: dividing by it overflowed to inf (issue 12, fuzzer finding 8).
                Some(cycle) if simulation.state.trapped_mass.is_normal() => {
                    cycle.blowby / simulation.state.trapped_mass
                }
                _ => 0.0,
            }
        },
    );
    t.output(
        "blowback.mdot",
        KilogramPerSecond,
        Some("g/s"),
        "Reverse blow-by: gas leaving land 2 upward through ring 1's end gap and lower flank (a sample at the communication point: for mass balances use blowback.mdot_mean)",
        &[CylinderPressure, CrankSpeed, LinerTemperature, LandTemperature],
        |c| c.evaluation.blowback_flow(),
    );
    t.output(
        "blowback.per_cycle",
        KilogramPerCycle,
        Some("mg/cycle"),
        "Reverse blow-by over the last completed cycle",
        &[],
        |c| c.simulation.state.last_cycle.map_or(0.0, |cycle| cycle.blowback),
    );
    t.output(
        "crevice.mdot_return",
        KilogramPerSecond,
        Some("g/s"),
        "Groove-1 gas returning to the cylinder over ring 1's upper flank (a sample at the communication point: for mass balances use crevice.mdot_return_mean)",
        &[CylinderPressure, CrankSpeed, LinerTemperature, LandTemperature],
        |c| c.evaluation.crevice_return_flow(),
    );
    t.output(
        "crevice.per_cycle",
        KilogramPerCycle,
        Some("mg/cycle"),
        "Crevice return over the last completed cycle",
        &[],
        |c| c.simulation.state.last_cycle.map_or(0.0, |cycle| cycle.crevice_return),
    );
    t.output(
        "cylinder.outflow_mass",
        Kilogram,
        Some("mg"),
        "Net gas mass that left the cylinder into the ring pack since the start",
        &[],
        |c| c.simulation.state.integrator.quadrature[crate::model::pack::CYLINDER_OUTFLOW],
    );
    t.output("pack.stored_mass", Kilogram, Some("mg"), "Gas mass stored in the grooves and lands", &[], |c| {
        c.simulation.stored_mass()
    });
    t.output(
        "engine.trapped_mass",
        Kilogram,
        Some("g"),
        "Cylinder mass at the last inlet valve closing, from p_cyl there (0 before the first)",
        &[],
        |c| c.simulation.state.trapped_mass,
    );
    let every_input: &'static [Input] =
        &[CylinderPressure, CrankSpeed, CrankcasePressure, LinerTemperature, LandTemperature];
    t.output("friction.F", Newton, None, "Ring-pack friction force on the rings, up positive", every_input, |c| {
        c.evaluation.friction_force()
    });
    t.output(
        "friction.power",
        Watt,
        None,
        "Power the piston spends against ring-pack friction, -F v",
        every_input,
        |c| c.evaluation.friction_power(),
    );
    t.output(
        "friction.fmep",
        Pascal,
        BAR,
        "Ring-pack friction mean effective pressure over the last completed cycle (0 until one is complete)",
        &[],
        |c| {
            let engine = &c.simulation.parameters.engine;
            let displacement = 0.25 * std::f64::consts::PI * engine.bore * engine.bore * engine.stroke;
            c.simulation.state.last_cycle.map_or(0.0, |cycle| cycle.friction_work / displacement)
        },
    );
    t.output(
        "oil.eta",
        PascalSecond,
        Some("mPa.s"),
        "Oil viscosity at the liner temperature (Roelands, zero gauge pressure)",
        &[LinerTemperature],
        |c| {
            crate::model::oil::roelands_viscosity(
                &c.simulation.parameters.oil,
                c.simulation.state.inputs.liner_temperature,
                0.0,
            )
        },
    );

    // Parameters.
    t.parameter("theta_start", Radian, DEG, (0.0, FOUR_PI), "Crank angle at the start time, 0 = firing TDC", |p| {
        &mut p.theta_start
    });
    t.parameter("engine.bore", Metre, MM, (0.02, 0.5), "Cylinder bore, also the rings' outer diameter", |p| {
        &mut p.engine.bore
    });
    t.parameter("engine.stroke", Metre, MM, (0.02, 0.6), "Piston stroke (crank radius is half)", |p| {
        &mut p.engine.stroke
    });
    t.parameter("engine.rod_length", Metre, MM, (0.03, 1.5), "Connecting rod length", |p| &mut p.engine.rod_length);
    t.parameter("engine.pin_offset", Metre, MM, (-0.01, 0.01), "Piston pin offset from the cylinder axis", |p| {
        &mut p.engine.pin_offset
    });
    t.parameter(
        "engine.compression_ratio",
        Dimensionless,
        None,
        (2.0, 40.0),
        "Geometric compression ratio (for the trapped mass)",
        |p| &mut p.engine.compression_ratio,
    );
    t.parameter(
        "engine.ivc_angle",
        Radian,
        DEG,
        (0.0, FOUR_PI),
        "Crank angle of inlet valve closing, where the trapped mass is taken",
        |p| &mut p.engine.inlet_valve_closing,
    );
    t.parameter("engine.T_ivc", Kelvin, None, (200.0, 600.0), "Charge temperature at inlet valve closing", |p| {
        &mut p.engine.charge_temperature_at_ivc
    });
    // Were parameters before they became inputs: their value references stay where they were.
    t.input(
        CrankcaseGasTemperature,
        Kelvin,
        None,
        CrankcaseGasTemperature.range(),
        "Crankcase gas temperature, for the volumetric blow-by",
    );
    t.input(
        LandTemperature,
        Kelvin,
        None,
        LandTemperature.range(),
        "Piston land temperature: land and groove gas is isothermal at it (held over a step; follows the engine's warm-up)",
    );
    t.parameter("land2.volume", CubicMetre, CM3, (1e-9, 1e-4), "Second-land gas volume", |p| {
        &mut p.engine.land2_volume
    });
    t.parameter("land3.volume", CubicMetre, CM3, (1e-9, 1e-4), "Third-land gas volume", |p| &mut p.engine.land3_volume);
    for i in 0..RING_COUNT {
        let n = i + 1;
        t.parameter(
            format!("groove{n}.volume"),
            CubicMetre,
            CM3,
            (1e-9, 1e-4),
            format!("Free gas volume of the groove behind ring {n}"),
            move |p| &mut p.rings[i].groove_volume,
        );
        t.parameter(
            format!("ring{n}.axial_height"),
            Metre,
            MM,
            (0.3e-3, 10e-3),
            format!("Ring {n} axial height"),
            move |p| &mut p.rings[i].axial_height,
        );
        t.parameter(
            format!("ring{n}.radial_width"),
            Metre,
            MM,
            (0.3e-3, 10e-3),
            format!("Ring {n} radial width (= radial flank length)"),
            move |p| &mut p.rings[i].radial_width,
        );
        t.parameter(
            format!("ring{n}.end_gap"),
            Metre,
            MM,
            (1e-6, 5e-3),
            format!("Ring {n} end gap in the running bore"),
            move |p| &mut p.rings[i].end_gap,
        );
        t.parameter(
            format!("ring{n}.gap_depth"),
            Metre,
            MM,
            (1e-6, 5e-3),
            format!("Ring {n} radial depth of the end-gap flow area"),
            move |p| &mut p.rings[i].gap_depth,
        );
        t.parameter(
            format!("ring{n}.groove_clearance"),
            Metre,
            UM,
            (5e-6, 1e-3),
            format!("Ring {n} axial clearance in its groove"),
            move |p| &mut p.rings[i].groove_clearance,
        );
        t.parameter(
            format!("ring{n}.static_twist"),
            Radian,
            DEG,
            (-0.05, 0.05),
            format!("Ring {n} static twist, positive = inner diameter up"),
            move |p| &mut p.rings[i].static_twist,
        );
        t.parameter(
            format!("ring{n}.mass"),
            Kilogram,
            Some("g"),
            (0.0, 1.0),
            format!("Ring {n} mass; 0 = from geometry and contact.ring_density"),
            move |p| &mut p.rings[i].mass,
        );
        t.parameter(
            format!("ring{n}.tangential_force"),
            Newton,
            None,
            (0.0, 1000.0),
            format!("Ring {n} tangential force; > 0 sets the elastic pressure 2 F_t / (D h_ax), 0 = from the free gap"),
            move |p| &mut p.rings[i].tangential_force,
        );
        t.parameter(
            format!("ring{n}.free_gap"),
            Metre,
            MM,
            (0.0, 0.1),
            format!("Ring {n} free gap minus closed gap, for the elastic pressure (Eqs. 29-30)"),
            move |p| &mut p.rings[i].free_gap,
        );
        match i {
            0 => t.parameter(
                "ring1.crown_height".to_string(),
                Metre,
                UM,
                (0.0, 1e-4),
                "Ring 1 barrel face: crown height over the face width".to_string(),
                |p| &mut p.rings[0].crown_height,
            ),
            1 => t.parameter(
                "ring2.taper_angle".to_string(),
                Radian,
                DEG,
                (0.0, 0.05),
                "Ring 2 taper face angle, gap growing towards the upper edge".to_string(),
                |p| &mut p.rings[1].taper_angle,
            ),
            _ => t.parameter(
                "ring3.rail_width".to_string(),
                Metre,
                MM,
                (1e-5, 5e-3),
                "Ring 3 width of each of its two rails".to_string(),
                |p| &mut p.rings[2].rail_width,
            ),
        }
        t.parameter(
            format!("ring{n}.flank_oil_layer"),
            Metre,
            UM,
            (1e-8, 1e-2),
            format!("Oil layer on ring {n}'s flanks; the squeeze film acts below this gap"),
            move |p| &mut p.rings[i].flank_oil_layer,
        );
    }
    t.parameter(
        "gas.R",
        JoulePerKilogramKelvin,
        None,
        (50.0, 5000.0),
        "Specific gas constant of the blow-by gas",
        |p| &mut p.gas.gas_constant,
    );
    t.parameter("gas.gamma", Dimensionless, None, (1.01, 1.7), "Ratio of specific heats", |p| {
        &mut p.gas.heat_capacity_ratio
    });
    t.parameter("gas.mu0", PascalSecond, None, (1e-6, 1e-4), "Sutherland reference viscosity", |p| {
        &mut p.gas.sutherland_viscosity
    });
    t.parameter("gas.T0", Kelvin, None, (100.0, 500.0), "Sutherland reference temperature", |p| {
        &mut p.gas.sutherland_temperature
    });
    t.parameter("gas.S", Kelvin, None, (1.0, 1000.0), "Sutherland constant", |p| &mut p.gas.sutherland_constant);
    t.parameter(
        "gas.flank_leak_gap",
        Metre,
        UM,
        (1e-9, 1e-5),
        "Smallest flank gap for leakage (composite flank roughness)",
        |p| &mut p.gas.flank_leak_gap,
    );
    t.parameter("oil.eta0", PascalSecond, Some("mPa.s"), (1e-4, 10.0), "Oil viscosity at oil.T0", |p| {
        &mut p.oil.reference_viscosity
    });
    t.parameter("oil.T0", Kelvin, None, (250.0, 450.0), "Reference temperature of the oil properties", |p| {
        &mut p.oil.reference_temperature
    });
    t.parameter("oil.beta0", PerKelvin, None, (1e-4, 1.0), "Roelands temperature-viscosity coefficient", |p| {
        &mut p.oil.temperature_viscosity_coefficient
    });
    t.parameter("oil.alpha0", PerPascal, None, (0.0, 1e-7), "Pressure-viscosity coefficient", |p| {
        &mut p.oil.pressure_viscosity_coefficient
    });
    // The oil density (Dowson-Higginson, paper Eq. 1) entered nothing: the paper's Reynolds
    // equation (Eq. 18) is incompressible and no other part of its model uses it
    // (`src/model/oil.rs`).
    t.retire(120, "oil.rho0", DENSITY_RETIRED);
    t.retire(121, "oil.thermal_expansion", DENSITY_RETIRED);
    t.parameter(
        "contact.sigma",
        Metre,
        UM,
        (1e-9, 1e-5),
        "Composite RMS roughness of the Greenwood-Tripp contact",
        |p| &mut p.contact.roughness,
    );
    t.parameter("contact.sigma_beta_xi", Dimensionless, None, (1e-4, 1.0), "Roughness parameter sigma beta xi", |p| {
        &mut p.contact.roughness_density
    });
    t.parameter(
        "contact.sigma_over_beta",
        Dimensionless,
        None,
        (1e-6, 1.0),
        "Asperity slope parameter sigma/beta",
        |p| &mut p.contact.asperity_slope,
    );
    t.parameter("contact.E_ring", Pascal, None, (1e9, 1e12), "Young's modulus of the rings", |p| {
        &mut p.contact.ring_modulus
    });
    t.parameter("contact.E_liner", Pascal, None, (1e9, 1e12), "Young's modulus of the liner", |p| {
        &mut p.contact.liner_modulus
    });
    t.parameter("contact.nu_ring", Dimensionless, None, (0.0, 0.5), "Poisson ratio of the rings", |p| {
        &mut p.contact.ring_poisson
    });
    t.parameter("contact.nu_liner", Dimensionless, None, (0.0, 0.5), "Poisson ratio of the liner", |p| {
        &mut p.contact.liner_poisson
    });
    t.parameter("contact.rho_ring", KilogramPerCubicMetre, None, (1000.0, 25000.0), "Ring material density", |p| {
        &mut p.contact.ring_density
    });
    t.parameter(
        "contact.penalty_factor",
        Dimensionless,
        None,
        (1.0, 1e4),
        "Flank hard-stop stiffness below zero gap, in Greenwood-Tripp slopes at contact",
        |p| &mut p.contact.penalty_factor,
    );
    t.parameter(
        "contact.tau0",
        Pascal,
        Some("MPa"),
        (0.0, 1e9),
        "Limiting shear stress of the boundary film (Eq. 20)",
        |p| &mut p.contact.limiting_shear_stress,
    );
    t.parameter("contact.zeta", Dimensionless, None, (0.0, 1.0), "Asperity friction coefficient (Eq. 20)", |p| {
        &mut p.contact.asperity_friction_coefficient
    });
    t.parameter(
        "solver.order",
        Dimensionless,
        None,
        (2.0, 3.0),
        "Integration method by its order: 2 = two-stage Rosenbrock (ROS2S, the default), 3 = ROS34PW2 (for tight tolerances)",
        |p| &mut p.solver.order,
    );
    t.parameter(
        "solver.relative_tolerance",
        Dimensionless,
        None,
        (1e-10, 0.1),
        "Relative tolerance of the integrator's local error",
        |p| &mut p.solver.relative_tolerance,
    );
    t.parameter(
        "solver.absolute_tolerance_factor",
        Dimensionless,
        None,
        (1e-12, 0.1),
        "Absolute tolerance as a fraction of each state's typical size",
        |p| &mut p.solver.absolute_tolerance_factor,
    );
    t.parameter("solver.max_step", Second, None, (1e-9, 1.0), "Largest internal step", |p| &mut p.solver.max_step);
    t.parameter(
        "solver.jacobian_reuse_error",
        Dimensionless,
        None,
        (0.0, 1e3),
        "Keep the Jacobian for the next step only while the error norm is below this and the regime (contacts, directions) is unchanged (0 = a fresh one every step)",
        |p| &mut p.solver.jacobian_reuse_error,
    );

    // New variables go here, after the last one: they take the next value references.
    // Step means of the flows and the enthalpy leaving the cylinder (issue 12).
    step_mean_outputs(&mut t);
    t
}

/// The step-mean flows: each the mass (or enthalpy) that passed in the last completed
/// communication step over the step's length, from the integrated quadratures, so that a
/// master summing `mean x step` closes its balance exactly, where sampled flows at 1-degree
/// points miss the sub-step peaks (+46 % on ring 1's loss in a measured cycle).
fn step_mean_outputs(t: &mut TableBuilder) {
    use crate::model::pack::{
        BLOWBACK_MASS, BLOWBY_MASS, CREVICE_RETURN_MASS, CYLINDER_ENTHALPY_OUTFLOW, CYLINDER_OUTFLOW, RING_GAP_MASS,
        RING_LOWER_FLANK_MASS, RING_UPPER_FLANK_MASS,
    };
    use Unit::*;
    const MEAN: &str = "mean over the last completed communication step (the mass that passed in it over its length; 0 before the first step)";
    t.output(
        "cylinder.mdot_out_mean",
        KilogramPerSecond,
        Some("g/s"),
        format!("Net mass flow out of the cylinder into the ring pack (ring 1's end gap and upper flank), {MEAN}: its sum times the steps is the change of cylinder.outflow_mass"),
        &[],
        |c| c.simulation.step_mean(CYLINDER_OUTFLOW),
    );
    t.output(
        "cylinder.H_out_mean",
        Watt,
        None,
        format!("Enthalpy flow leaving the cylinder with that gas, c_p T times the net mass flow, {MEAN}; the model takes the leakage gas at the piston land temperature piston.T_land (c_p = gas.gamma gas.R / (gas.gamma - 1)), not at the cylinder gas temperature"),
        &[],
        |c| c.simulation.step_mean(CYLINDER_ENTHALPY_OUTFLOW),
    );
    t.output(
        "cylinder.outflow_enthalpy",
        Joule,
        None,
        "Enthalpy carried out of the cylinder by the net outflow since the start, c_p piston.T_land per kg",
        &[],
        |c| c.simulation.state.integrator.quadrature[CYLINDER_ENTHALPY_OUTFLOW],
    );
    t.output(
        "blowby.mdot_mean",
        KilogramPerSecond,
        Some("g/s"),
        format!("Blow-by mass flow into the crankcase, {MEAN}"),
        &[],
        |c| c.simulation.step_mean(BLOWBY_MASS),
    );
    t.output(
        "blowback.mdot_mean",
        KilogramPerSecond,
        Some("g/s"),
        format!("Reverse blow-by out of land 2 upward, {MEAN}"),
        &[],
        |c| c.simulation.step_mean(BLOWBACK_MASS),
    );
    t.output(
        "crevice.mdot_return_mean",
        KilogramPerSecond,
        Some("g/s"),
        format!("Groove-1 gas returning to the cylinder over ring 1's upper flank, {MEAN}"),
        &[],
        |c| c.simulation.step_mean(CREVICE_RETURN_MASS),
    );
    for i in 0..RING_COUNT {
        let n = i + 1;
        t.output(
            format!("ring{n}.mdot_gap_mean"),
            KilogramPerSecond,
            Some("g/s"),
            format!("Mass flow through ring {n}'s end gap, positive downward, {MEAN}"),
            &[],
            move |c| c.simulation.step_mean(RING_GAP_MASS[i]),
        );
        t.output(
            format!("ring{n}.mdot_flank_mean"),
            KilogramPerSecond,
            Some("g/s"),
            format!("Mass flow from groove {n} over ring {n}'s lower flank, positive downward, {MEAN}"),
            &[],
            move |c| c.simulation.step_mean(RING_LOWER_FLANK_MASS[i]),
        );
        t.output(
            format!("ring{n}.mdot_upper_flank_mean"),
            KilogramPerSecond,
            Some("g/s"),
            format!("Mass flow over ring {n}'s upper flank into groove {n}, positive downward, {MEAN}"),
            &[],
            move |c| c.simulation.step_mean(RING_UPPER_FLANK_MASS[i]),
        );
    }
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
