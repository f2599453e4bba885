//! A running ring-pack simulation: parameters, inputs, integrator state and the per-cycle
//! bookkeeping, advanced one communication step at a time. Pure Rust; the FMI shell wraps
//! it one-to-one.

use super::flutter::{self, TraverseCounter};
use super::outputs::Outputs;
use super::ramp::InputRamp;
use super::Parameters;
use crate::math;
use crate::model::liner::LinerFilm;
use crate::model::oil::{roelands_pressure_coefficient, roelands_viscosity};
use crate::model::pack::*;
use crate::model::parameters::{ParameterError, ATMOSPHERIC_PRESSURE, RING_COUNT};
use crate::model::piston::{PistonConstants, PistonSystem, SkirtLoads, BOTTOM, PISTON_QUADRATURES, PISTON_STATES, TOP};
use crate::solver::{JacobianCache, OdeSystem, Rosenbrock, SolverError, SolverSettings, SolverState, SolverStatistics};
use nalgebra::SVector;

/// The integrator's kept Jacobian for this model.
pub type PackJacobian = JacobianCache<CORE_STATES, QUADRATURES>;
pub type PistonJacobian = JacobianCache<PISTON_STATES, PISTON_QUADRATURES>;

/// The Jacobians the integrators keep between steps: with [`SimulationState`], an FMU state.
/// The piston's is the default (never evaluated) while its secondary motion is off.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct KeptJacobians {
    pub pack: PackJacobian,
    pub piston: PistonJacobian,
}

pub const FOUR_PI: f64 = 4.0 * std::f64::consts::PI;

/// The model's inputs (SI).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Inputs {
    /// Cylinder pressure (Pa, absolute).
    pub cylinder_pressure: f64,
    /// Crank speed (rad/s).
    pub crank_speed: f64,
    /// Crankcase pressure (Pa, absolute).
    pub crankcase_pressure: f64,
    /// Liner temperature (K).
    pub liner_temperature: f64,
    /// Piston land temperature (K): gas in lands and grooves is isothermal at it
    /// (Furuhama: leakage gas takes the wall temperature). An input because it follows the
    /// engine's warm-up in a system model.
    pub land_temperature: f64,
    /// Crankcase gas temperature (K), for the volumetric blow-by only.
    pub crankcase_gas_temperature: f64,
}

/// 3600 rpm in rad/s, exactly as the default experiment's step assumes it (`120 pi`).
pub const REFERENCE_CRANK_SPEED: f64 = 120.0 * std::f64::consts::PI;

impl Default for Inputs {
    fn default() -> Self {
        Self {
            cylinder_pressure: ATMOSPHERIC_PRESSURE,
            crank_speed: REFERENCE_CRANK_SPEED,
            crankcase_pressure: ATMOSPHERIC_PRESSURE,
            liner_temperature: 430.0,
            // MODEL.md 4 (lands 470 K).
            land_temperature: 470.0,
            // 373 K turns MODEL.md 5's 1.68 mg/cycle at 3600 rpm into its 3.2 L/min.
            crankcase_gas_temperature: 373.15,
        }
    }
}

/// Which input a value or derivative belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Input {
    CylinderPressure,
    CrankSpeed,
    CrankcasePressure,
    LinerTemperature,
    LandTemperature,
    CrankcaseGasTemperature,
}

/// Number of inputs.
pub const INPUT_COUNT: usize = 6;

impl Input {
    pub const ALL: [Input; INPUT_COUNT] = [
        Input::CylinderPressure,
        Input::CrankSpeed,
        Input::CrankcasePressure,
        Input::LinerTemperature,
        Input::LandTemperature,
        Input::CrankcaseGasTemperature,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Input::CylinderPressure => "p_cyl",
            Input::CrankSpeed => "omega",
            Input::CrankcasePressure => "p_crankcase",
            Input::LinerTemperature => "T_liner",
            Input::LandTemperature => "piston.T_land",
            Input::CrankcaseGasTemperature => "engine.T_crankcase",
        }
    }

    /// SI unit, for messages.
    pub fn unit(self) -> &'static str {
        match self {
            Input::CylinderPressure | Input::CrankcasePressure => "Pa",
            Input::CrankSpeed => "rad/s",
            _ => "K",
        }
    }

    /// The range the model accepts (inclusive), declared as min/max in the description;
    /// a value, or an input ramp's value anywhere inside a step, outside it is refused.
    pub fn range(self) -> (f64, f64) {
        match self {
            // Absolute pressures: 0 to 10 kbar (cylinder) and 100 bar (crankcase).
            Input::CylinderPressure => (0.0, 1e9),
            // Forward only, up to 19 000 rpm.
            Input::CrankSpeed => (0.0, 2000.0),
            Input::CrankcasePressure => (0.0, 1e7),
            // Roelands' law has its asymptote at 138 K.
            Input::LinerTemperature => (200.0, 800.0),
            Input::LandTemperature => (250.0, 800.0),
            Input::CrankcaseGasTemperature => (250.0, 500.0),
        }
    }

    pub fn value(self, inputs: &Inputs) -> f64 {
        match self {
            Input::CylinderPressure => inputs.cylinder_pressure,
            Input::CrankSpeed => inputs.crank_speed,
            Input::CrankcasePressure => inputs.crankcase_pressure,
            Input::LinerTemperature => inputs.liner_temperature,
            Input::LandTemperature => inputs.land_temperature,
            Input::CrankcaseGasTemperature => inputs.crankcase_gas_temperature,
        }
    }

    pub fn value_mut(self, inputs: &mut Inputs) -> &mut f64 {
        match self {
            Input::CylinderPressure => &mut inputs.cylinder_pressure,
            Input::CrankSpeed => &mut inputs.crank_speed,
            Input::CrankcasePressure => &mut inputs.crankcase_pressure,
            Input::LinerTemperature => &mut inputs.liner_temperature,
            Input::LandTemperature => &mut inputs.land_temperature,
            Input::CrankcaseGasTemperature => &mut inputs.crankcase_gas_temperature,
        }
    }
}

/// A value the model refuses; the simulation is left as it was.
#[derive(Clone, Debug, PartialEq)]
pub enum InputError {
    NotFinite { input: &'static str, value: f64 },
    OutOfRange { input: Input, value: f64 },
}

impl std::fmt::Display for InputError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            InputError::NotFinite { input, value } => write!(f, "input {input} = {value} is not a finite number"),
            InputError::OutOfRange { input, value } => {
                let (min, max) = input.range();
                let unit = input.unit();
                let why = match input {
                    Input::CylinderPressure | Input::CrankcasePressure if *value < 0.0 => {
                        ": a negative absolute pressure"
                    }
                    Input::CrankSpeed if *value < 0.0 => ": the crank turns forward only",
                    _ => "",
                };
                write!(f, "input {} = {value} {unit} is outside [{min}, {max}] {unit}{why}", input.name())
            }
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub enum StepError {
    NonPositiveStep {
        step: f64,
    },
    TimeMismatch {
        expected: f64,
        actual: f64,
    },
    /// A first-order input derivative takes its input out of range before the step's end.
    RampLeavesRange {
        input: Input,
        start: f64,
        rate: f64,
        end: f64,
        step: f64,
    },
    /// The step spans more engine cycles than one call may integrate.
    TooManyCycles {
        step: f64,
        cycles: f64,
    },
    Solver(SolverError),
}

/// Most engine cycles one communication step may span: about 15 s of computing on one core
/// (33 s of engine time at 3600 rpm). A longer step is refused rather than left to hold the
/// master for minutes.
pub const MAX_CYCLES_PER_STEP: f64 = 1000.0;

impl std::fmt::Display for StepError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            StepError::NonPositiveStep { step } => {
                write!(f, "communicationStepSize = {step} s: it must be positive and finite")
            }
            StepError::TimeMismatch { expected, actual } => {
                write!(f, "expected currentCommunicationPoint = {expected} s but was {actual} s")
            }
            StepError::RampLeavesRange { input, start, rate, end, step } => {
                let (min, max) = input.range();
                let unit = input.unit();
                write!(
                    f,
                    "the derivative {rate} {unit}/s of input {} takes it from {start} to {end} {unit} over the \
                     {step} s step, outside [{min}, {max}] {unit}: give a smaller derivative or a shorter step",
                    input.name()
                )
            }
            StepError::TooManyCycles { step, cycles } => write!(
                f,
                "communicationStepSize = {step} s spans {cycles:.0} engine cycles; one step may span at most \
                 {MAX_CYCLES_PER_STEP:.0}: split it"
            ),
            StepError::Solver(error) => write!(f, "{error}; the state is kept at the start of the step"),
        }
    }
}

/// What a successful step reports to the shell.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepReport {
    /// Crank angle the step covered (deg).
    pub crank_angle: f64,
}

/// Largest communication step, in crank degrees, at which the settled blow-by stays within
/// 1 % of the 0.25-degree result, held or interpolated inputs alike (`examples/step_limit.rs`:
/// the mean of cycles 21-60 on four grid phases, and no settled cycle more than 5 % off; at
/// 6 degrees the worst is -0.64 % held, -0.48 % interpolated, land peaks within 1.3 %; 7.2
/// degrees fails by -1.15 % held and by +-15 % cycle bursts interpolated; from 9 degrees held
/// inputs drop the pack into a pattern 17-40 % low). The cylinder pressure is sampled at
/// communication points only: beyond this step the shell warns once per instance.
pub const COMMUNICATION_STEP_LIMIT_DEG: f64 = 6.0;

/// Longest communication step (crank degrees) over which held pressures are extrapolated
/// (`solver.held_input_extrapolation`). Measured on the reference (`examples/held_inputs.rs`,
/// 20-40 cycles, against the same steps with the trace's slopes given): at 1, 2 and 3
/// degrees extrapolation brings the first cycle's land-2 pressure 1.5, 5 and 4 times closer
/// than holding (2.1e-2, 6.5e-3, 1.6e-2 of the peak), the settled blow-by within 0.5 % (as
/// holding) and 1.05 times the interpolated run's solver steps (holding: 1.7); at 4 degrees
/// both are 1-2 % off; at 5 and 10 degrees the line continued across the combustion peak
/// overshoots it, +5.8 % and +30 % blow-by against +1.2 % and +8.7 % held.
pub const HELD_INPUT_EXTRAPOLATION_LIMIT_DEG: f64 = 3.0;

/// Totals over one completed 720-degree cycle.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CycleTotals {
    pub blowby: f64,
    pub blowback: f64,
    pub crevice_return: f64,
    /// Work done against ring friction over the cycle (J).
    pub friction_work: f64,
    /// Cycle duration (s).
    pub duration: f64,
    /// Each ring's groove traverses over the cycle (`ring{i}.flutter`, `flutter.rs`).
    pub traverses: [u32; RING_COUNT],
    /// Each ring's thinnest running-face film over the cycle (m), at the accepted steps'
    /// ends (`ring{i}.lambda_min` over the composite roughness).
    pub thinnest_films: [f64; RING_COUNT],
}

/// Running values at the last cycle boundary.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CycleMark {
    pub time: f64,
    pub blowby: f64,
    pub blowback: f64,
    pub crevice_return: f64,
    pub friction_work: f64,
}

/// Everything that evolves: plain data, so a copy is an FMU state.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SimulationState {
    /// The integrator, on time since `start_time`: a start time of 1e9 s leaves a step of
    /// 1e-5 s its full precision.
    pub integrator: SolverState<CORE_STATES, QUADRATURES>,
    /// Absolute time of the start (s): the master's time is `start_time + integrator.time`.
    pub start_time: f64,
    pub inputs: Inputs,
    /// First-order input derivatives set for the next step, in `Input` order.
    pub input_rates: [f64; INPUT_COUNT],
    /// Whether the master gave each derivative.
    pub input_rates_given: [bool; INPUT_COUNT],
    /// The quadratures at the start of the last completed step (with `previous_step`, the
    /// step-mean flows).
    pub step_start_quadrature: QuadratureState,
    /// Unwrapped crank angle at `integrator.time` (rad).
    pub theta: f64,
    /// Crank speed at the previous communication point and the step since, for the
    /// crank-acceleration estimate when no derivative is given.
    pub previous_crank_speed: f64,
    /// The cylinder and crankcase pressures at the previous communication point, for the
    /// extrapolation of held inputs (`solver.held_input_extrapolation`).
    pub previous_cylinder_pressure: f64,
    pub previous_crankcase_pressure: f64,
    pub previous_step: f64,
    pub cycle_mark: Option<CycleMark>,
    pub last_cycle: Option<CycleTotals>,
    /// Mass trapped at the last inlet valve closing (kg); 0 before the first.
    pub trapped_mass: f64,
    /// Index `k` of the next cycle boundary `theta = 4 pi k` and of the next inlet valve
    /// closing `theta = ivc + 4 pi k`.
    pub next_cycle_boundary: i64,
    pub next_inlet_valve_closing: i64,
    /// Each ring's last twist solved in contact (rad): where the next twist Newton starts.
    pub twist_start: [f64; RING_COUNT],
    /// Each ring's traverse counter (`flutter.rs`): the side of its groove it was last seen
    /// on at an accepted step's end, and its traverses in the cycle in progress.
    pub traverses: [TraverseCounter; RING_COUNT],
    /// Each ring's thinnest film in the cycle in progress (m): the least of the film state
    /// at the ends of the accepted steps since the last cycle boundary (or the start).
    pub thinnest_films: [f64; RING_COUNT],
    /// The oil film on the liner (`crate::model::liner`), laid by the rings at the ends of
    /// the accepted steps; at the start the supply film everywhere.
    pub liner: LinerFilm,
    /// The piston's secondary motion (`crate::model::piston`): at rest and centred while
    /// `piston.secondary_motion` is off.
    pub piston: PistonState,
}

/// Where the piston is laterally, the major thrust side positive (m, and rad for the tilt,
/// the top towards the thrust side).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PistonPosition {
    pub pin: f64,
    pub tilt: f64,
    pub top: f64,
    pub bottom: f64,
}

/// The piston's lateral displacements and their rates, and the skirt's friction work.
pub type PistonState = SolverState<PISTON_STATES, PISTON_QUADRATURES>;

/// The piston integrator's settings: the pack's, with its Jacobian kept through steps
/// whose error norm is up to [`PISTON_REUSE_FACTOR`] times the pack's threshold.
fn piston_settings(pack: SolverSettings) -> SolverSettings {
    SolverSettings { jacobian_reuse_error: PISTON_REUSE_FACTOR * pack.jacobian_reuse_error, ..pack }
}

/// The piston has no regimes for a kept Jacobian to miss (its skirt's film and asperities
/// are smooth in its state), and its steps are the communication steps, whose error norms
/// stay far below 1. Measured on the benchmark (`examples/benchmark.rs
/// piston.secondary_motion=1`, 10 cycles): at the pack's 0.02 it takes 398 Jacobians (by
/// forward differences, five right-hand sides each) and 3447 right-hand sides a cycle, its
/// pin displacement within 6.7e-3 of the peak of an rtol-1e-7 run; at 0.1, 120 and 2068,
/// within 9.5e-3 (the skirt's discretisation is worth 9e-3: `model::piston`); at 0.3 and
/// 1, 75 and 49 Jacobians, 1.3e-2 and 1.5e-2. Five times the pack's threshold keeps 0 (a
/// fresh Jacobian every step) meaning what it says.
const PISTON_REUSE_FACTOR: f64 = 5.0;

/// Angle within which an event counts as reached at a step's end (rad).
const EVENT_ANGLE_TOLERANCE: f64 = 1e-9;

pub struct Simulation {
    pub parameters: Parameters,
    pub constants: PackConstants,
    pub state: SimulationState,
    solver: Rosenbrock<CORE_STATES, QUADRATURES>,
    /// The piston's, where its secondary motion is on, and its integrator (its Jacobian kept
    /// between steps like the pack's, and saved with it in an FMU state).
    piston: Option<(PistonConstants, Rosenbrock<PISTON_STATES, PISTON_QUADRATURES>)>,
    /// Roelands viscosity at the liner temperature it was computed for: two powers and an
    /// exponential saved per step while the temperature holds.
    viscosity_cache: std::cell::Cell<(f64, f64, f64)>,
}

impl Simulation {
    /// A simulation at `start_time` with the given parameters and inputs.
    pub fn new(parameters: Parameters, inputs: Inputs, start_time: f64) -> Result<Self, ParameterError> {
        parameters.check_consistency()?;
        let constants = PackConstants::new(&parameters, inputs.land_temperature);
        let profile = parameters.bore.profile();
        for (i, ring) in constants.rings.iter().enumerate() {
            if let Some(depth) = ring.conformity.as_ref().and_then(|field| field.unsolved_depth(&profile)) {
                return Err(ParameterError::Inconsistent {
                    message: format!(
                        "ring{}'s contact with the distorted bore (bore.distortion* or resources/bore_distortion.csv) could not be solved at depth {depth} m: its light-tight gaps there are unknown",
                        i + 1
                    ),
                });
            }
        }
        let start_velocity = constants.crank.motion(parameters.theta_start, inputs.crank_speed, 0.0).velocity;
        let start_viscosity = roelands_viscosity(&parameters.oil, inputs.liner_temperature, 0.0);
        let core = constants.initial_state(inputs.crankcase_pressure, start_velocity, start_viscosity);
        let integrator = SolverState::new(0.0, core, QuadratureState::zeros());
        let theta = parameters.theta_start;
        let on_boundary = theta.rem_euclid(FOUR_PI) == 0.0;
        let cycle_mark = on_boundary.then_some(CycleMark::default());
        let next_cycle_boundary = (theta / FOUR_PI).floor() as i64 + 1;
        let ivc = parameters.engine.inlet_valve_closing;
        let next_inlet_valve_closing = ((theta - ivc) / FOUR_PI).floor() as i64 + 1;
        Ok(Self {
            parameters,
            constants,
            state: SimulationState {
                integrator,
                start_time,
                inputs,
                input_rates: [0.0; INPUT_COUNT],
                input_rates_given: [false; INPUT_COUNT],
                step_start_quadrature: QuadratureState::zeros(),
                theta,
                previous_crank_speed: inputs.crank_speed,
                previous_cylinder_pressure: inputs.cylinder_pressure,
                previous_crankcase_pressure: inputs.crankcase_pressure,
                previous_step: 0.0,
                cycle_mark,
                last_cycle: None,
                trapped_mass: 0.0,
                next_cycle_boundary,
                next_inlet_valve_closing,
                twist_start: std::array::from_fn(|i| parameters.rings[i].static_twist),
                traverses: flutter::counters_at(&core, &groove_clearances(&parameters)),
                thinnest_films: FILM_GAP.map(|k| core[k]),
                liner: LinerFilm::uniform(parameters.oil.supply_film),
                piston: SolverState::new(0.0, SVector::zeros(), SVector::zeros()),
            },
            solver: Rosenbrock::new(parameters.solver),
            piston: PistonConstants::new(&parameters)
                .map(|constants| (constants, Rosenbrock::new(piston_settings(parameters.solver)))),
            viscosity_cache: std::cell::Cell::new((f64::NAN, 0.0, 0.0)),
        })
    }

    /// The master's time (s).
    pub fn time(&self) -> f64 {
        self.state.start_time + self.state.integrator.time
    }

    /// Time since the start (s), on which the integrator runs.
    pub fn elapsed(&self) -> f64 {
        self.state.integrator.time
    }

    /// Mean over the last completed communication step of quadrature `k`'s rate: the
    /// quantity that passed in the step over its length (0 before the first step).
    pub fn step_mean(&self, k: usize) -> f64 {
        let step = self.state.previous_step;
        if step > 0.0 {
            (self.state.integrator.quadrature[k] - self.state.step_start_quadrature[k]) / step
        } else {
            0.0
        }
    }

    pub fn statistics(&self) -> SolverStatistics {
        self.state.integrator.statistics
    }

    /// Replace the evolving state and the kept Jacobians (FMU state restore). The LUs are
    /// rebuilt from the Jacobians, so the continuation repeats bit for bit.
    pub fn restore(&mut self, state: SimulationState, jacobians: KeptJacobians) {
        self.state = state;
        self.solver.restore_cache(jacobians.pack);
        if let Some((_, solver)) = &mut self.piston {
            solver.restore_cache(jacobians.piston);
        }
    }

    /// The integrators' kept Jacobians (with [`Self::state`], an FMU state).
    pub fn jacobian(&self) -> KeptJacobians {
        KeptJacobians {
            pack: self.solver.cache,
            piston: self.piston.as_ref().map_or_else(PistonJacobian::default, |(_, solver)| solver.cache),
        }
    }

    pub fn check_input(input: Input, value: f64) -> Result<(), InputError> {
        if !value.is_finite() {
            return Err(InputError::NotFinite { input: input.name(), value });
        }
        let (min, max) = input.range();
        if !(min..=max).contains(&value) {
            return Err(InputError::OutOfRange { input, value });
        }
        Ok(())
    }

    pub fn set_input(&mut self, input: Input, value: f64) -> Result<(), InputError> {
        Self::check_input(input, value)?;
        *input.value_mut(&mut self.state.inputs) = value;
        self.follow_land_temperature();
        Ok(())
    }

    /// First-order time derivative of an input, used inside the next step only.
    pub fn set_input_rate(&mut self, input: Input, rate: f64) -> Result<(), InputError> {
        if !rate.is_finite() {
            return Err(InputError::NotFinite { input: input.name(), value: rate });
        }
        let index = input as usize;
        self.state.input_rates[index] = rate;
        self.state.input_rates_given[index] = true;
        Ok(())
    }

    fn input_rate(&self, input: Input) -> f64 {
        let index = input as usize;
        if self.state.input_rates_given[index] {
            self.state.input_rates[index]
        } else {
            0.0
        }
    }

    /// The slopes a step of length `step` gives the held pressures (`None`: held), where
    /// `solver.held_input_extrapolation` is on: each pressure whose derivative the master
    /// did not give follows the line through its values at the previous communication point
    /// and this one, continued over the step, when the step covers at most
    /// [`HELD_INPUT_EXTRAPOLATION_LIMIT_DEG`] of crank angle, is at most twice the previous
    /// step, and the line stays in the input's range to the step's end. Only inside the step: the input keeps the value the
    /// master set, and a pressure the master sets no more is held.
    fn extrapolated_pressure_rates(&self, step: f64) -> [Option<f64>; 2] {
        let state = &self.state;
        let on = self.parameters.solver.held_input_extrapolation == 1.0
            && state.previous_step > 0.0
            && state.inputs.crank_speed * step <= HELD_INPUT_EXTRAPOLATION_LIMIT_DEG.to_radians()
            // The slope is the last step's: continued over at most twice its length (with
            // the crank stopped, the angle above bounds nothing).
            && step <= 2.0 * state.previous_step;
        let extrapolate = |input: Input, previous: f64| {
            let value = input.value(&state.inputs);
            let slope = (value - previous) / state.previous_step;
            let (min, max) = input.range();
            let end = value + slope * step;
            (on && !state.input_rates_given[input as usize] && slope.is_finite() && (min..=max).contains(&end))
                .then_some(slope)
        };
        [
            extrapolate(Input::CylinderPressure, state.previous_cylinder_pressure),
            extrapolate(Input::CrankcasePressure, state.previous_crankcase_pressure),
        ]
    }

    /// Input ramp from now with the inputs held where the master gave no derivative.
    fn ramp(&self) -> InputRamp {
        self.ramp_with([None, None])
    }

    /// Input ramp for a step starting now, the held pressures given `extrapolated` slopes
    /// (cylinder, crankcase) where they are `Some`.
    fn ramp_with(&self, extrapolated: [Option<f64>; 2]) -> InputRamp {
        let state = &self.state;
        let omega_rate = self.input_rate(Input::CrankSpeed);
        let kinematic_omega_rate = if state.input_rates_given[Input::CrankSpeed as usize] {
            omega_rate
        } else if state.previous_step > 0.0 {
            (state.inputs.crank_speed - state.previous_crank_speed) / state.previous_step
        } else {
            0.0
        };
        let (viscosity, pressure_coefficient) = self.oil_properties(state.inputs.liner_temperature);
        InputRamp {
            start_time: state.integrator.time,
            cylinder_pressure: state.inputs.cylinder_pressure,
            cylinder_pressure_rate: extrapolated[0].unwrap_or_else(|| self.input_rate(Input::CylinderPressure)),
            crankcase_pressure: state.inputs.crankcase_pressure,
            crankcase_pressure_rate: extrapolated[1].unwrap_or_else(|| self.input_rate(Input::CrankcasePressure)),
            theta: state.theta,
            omega: state.inputs.crank_speed,
            omega_rate,
            kinematic_omega_rate,
            start_sin_cos: math::sin_cos(state.theta),
            oil_viscosity: viscosity,
            oil_pressure_coefficient: pressure_coefficient,
        }
    }

    /// Roelands viscosity at zero gauge pressure and its pressure coefficient at the
    /// liner temperature.
    fn oil_properties(&self, temperature: f64) -> (f64, f64) {
        let (cached_temperature, viscosity, coefficient) = self.viscosity_cache.get();
        if cached_temperature == temperature {
            return (viscosity, coefficient);
        }
        let viscosity = roelands_viscosity(&self.parameters.oil, temperature, 0.0);
        let coefficient = roelands_pressure_coefficient(&self.parameters.oil, temperature);
        self.viscosity_cache.set((temperature, viscosity, coefficient));
        (viscosity, coefficient)
    }

    /// Advance by one communication step. On failure the state is left at the start of
    /// the step and the instance can go on (with a smaller step or other inputs).
    pub fn do_step(&mut self, current_time: f64, step: f64) -> Result<StepReport, StepError> {
        if !(step > 0.0) || !step.is_finite() {
            return Err(StepError::NonPositiveStep { step });
        }
        let expected = self.time();
        let drift_allowed = 1e-9 * expected.abs().max(step).max(1e-6);
        // Written negated so that a NaN point (every comparison false) is refused too.
        if !((current_time - expected).abs() <= drift_allowed) {
            return Err(StepError::TimeMismatch { expected, actual: current_time });
        }
        // The ramps are linear: an input in range at both ends of the step is in range
        // throughout.
        for input in Input::ALL {
            let index = input as usize;
            if !self.state.input_rates_given[index] {
                continue;
            }
            let start = input.value(&self.state.inputs);
            let rate = self.state.input_rates[index];
            let end = start + rate * step;
            if Self::check_input(input, end).is_err() {
                return Err(StepError::RampLeavesRange { input, start, rate, end, step });
            }
        }
        let ramp = self.ramp_with(self.extrapolated_pressure_rates(step));
        let cycles = (ramp.theta_at(self.elapsed() + step) - ramp.theta) / FOUR_PI;
        if cycles > MAX_CYCLES_PER_STEP {
            return Err(StepError::TooManyCycles { step, cycles });
        }
        let saved = self.state;
        let result = self.advance(ramp, step);
        match result {
            Ok(()) => {
                self.state.previous_crank_speed = saved.inputs.crank_speed;
                self.state.previous_cylinder_pressure = saved.inputs.cylinder_pressure;
                self.state.previous_crankcase_pressure = saved.inputs.crankcase_pressure;
                self.state.previous_step = step;
                self.state.step_start_quadrature = saved.integrator.quadrature;
                self.apply_input_ramps(step);
                self.state.input_rates_given = [false; INPUT_COUNT];
                Ok(StepReport { crank_angle: (self.state.theta - saved.theta).to_degrees() })
            }
            Err(error) => {
                // The solution rolls back; the Jacobian the failed attempt may have
                // replaced is evaluated afresh at the next step.
                self.state = saved;
                self.solver.invalidate_jacobian();
                if let Some((_, solver)) = &mut self.piston {
                    solver.invalidate_jacobian();
                }
                Err(StepError::Solver(error))
            }
        }
    }

    /// After a step with input derivatives, the inputs stand at their ramped values (in
    /// range: `do_step` checked the ramps' ends the same way).
    fn apply_input_ramps(&mut self, step: f64) {
        for input in Input::ALL {
            let index = input as usize;
            if self.state.input_rates_given[index] {
                let (min, max) = input.range();
                let value = input.value_mut(&mut self.state.inputs);
                *value = (*value + self.state.input_rates[index] * step).clamp(min, max);
            }
        }
        self.follow_land_temperature();
    }

    /// Take the gas constants to the land-temperature input if it moved. The kept Jacobian
    /// was evaluated at the old temperature: it is renewed at the next step.
    fn follow_land_temperature(&mut self) {
        let temperature = self.state.inputs.land_temperature;
        if temperature != self.constants.land_temperature {
            self.constants.set_land_temperature(&self.parameters.gas, temperature);
            self.solver.invalidate_jacobian();
        }
    }

    /// Integrate over one step, stopping on every event inside it in order, however many:
    /// cycle boundaries (firing TDC, `theta = 0 mod 4 pi`) and inlet valve closings. The
    /// next event of each kind is counted in the state, so an event on a step's end is
    /// never seen twice.
    fn advance(&mut self, ramp: InputRamp, step: f64) -> Result<(), SolverError> {
        let start = self.state.integrator.time;
        let end = start + step;
        let theta_end = ramp.theta_at(end);
        let ivc = self.parameters.engine.inlet_valve_closing;
        let mut next_boundary = self.state.next_cycle_boundary;
        let mut next_ivc = self.state.next_inlet_valve_closing;
        let clearances = groove_clearances(&self.parameters);
        let mut twist_start = self.state.twist_start;
        loop {
            let boundary_angle = next_boundary as f64 * FOUR_PI;
            let ivc_angle = ivc + next_ivc as f64 * FOUR_PI;
            // A boundary and an inlet valve closing at the same angle: the boundary first.
            let (angle, is_boundary) =
                if boundary_angle <= ivc_angle { (boundary_angle, true) } else { (ivc_angle, false) };
            if angle > theta_end + EVENT_ANGLE_TOLERANCE {
                break;
            }
            let time = crossing_time(&ramp, angle).unwrap_or(end).clamp(start, end);
            if time > self.state.integrator.time {
                twist_start = self.advance_segment(ramp, twist_start, &clearances, time)?;
            }
            if is_boundary {
                self.state.mark_cycle_boundary();
                next_boundary += 1;
            } else {
                let pressure = ramp.cylinder_pressure + ramp.cylinder_pressure_rate * (time - ramp.start_time);
                // At the closing's own angle (not the ramp's angle at the solved time), so
                // that the volume does not depend on where the step fell.
                let volume = cylinder_volume(&self.parameters, &self.constants, ivc);
                let engine = &self.parameters.engine;
                self.state.trapped_mass =
                    pressure * volume / (self.parameters.gas.gas_constant * engine.charge_temperature_at_ivc);
                next_ivc += 1;
            }
        }
        self.state.twist_start = self.advance_segment(ramp, twist_start, &clearances, end)?;
        if let Some((constants, solver)) = &mut self.piston {
            let system = PistonSystem { constants, boundary: &ramp };
            solver.advance_to(&system, &mut self.state.piston, end)?;
        }
        self.state.theta = theta_end;
        self.state.next_cycle_boundary = next_boundary;
        self.state.next_inlet_valve_closing = next_ivc;
        Ok(())
    }

    /// Integrate to `time` (an event or the step's end) with the twist's Newton starting
    /// from `twist_start`, and return where it ends. The liner's film, read by the
    /// right-hand side and laid between steps, is worked on in place (a failed step is
    /// rolled back by [`Self::do_step`] with the rest of the state; flooded, the system
    /// does not attach it): copying its 2 kB in and out of every step was 1.5 % of the
    /// run.
    fn advance_segment(
        &mut self,
        ramp: InputRamp,
        twist_start: [f64; RING_COUNT],
        clearances: &[f64; RING_COUNT],
        time: f64,
    ) -> Result<[f64; RING_COUNT], SolverError> {
        let state = &mut self.state;
        let system = PackSystem::new(&self.constants, ramp, twist_start).with_liner(state.liner.shared());
        let watched = (&mut state.traverses, &mut state.thinnest_films);
        advance_watching_rings(&mut self.solver, &system, &mut state.integrator, watched, clearances, time)?;
        Ok(system.twist_start.get())
    }

    /// Volumetric blow-by (m3/s) at the current crankcase pressure and gas temperature,
    /// averaged over the last completed cycle; 0 before one is complete, and where the
    /// crankcase density is too small for a finite volume (p = 0, or a subnormal pressure
    /// the input range admits, 1e-310 Pa).
    pub fn volumetric_blowby(&self) -> f64 {
        let inputs = &self.state.inputs;
        let density = inputs.crankcase_pressure / (self.parameters.gas.gas_constant * inputs.crankcase_gas_temperature);
        self.state.last_cycle.map_or(0.0, |cycle| {
            let volume_flow = cycle.blowby / cycle.duration / density;
            if cycle.duration > 0.0 && density > 0.0 && volume_flow.is_finite() {
                volume_flow
            } else {
                0.0
            }
        })
    }

    /// The last cycle's blow-by over the mass trapped at inlet valve closing; 0 until both
    /// are known. A subnormal trapped mass (from a cylinder pressure near 1e-310 Pa) traps
    /// nothing: dividing by it overflowed to inf (issue 12, fuzzer finding 8).
    pub fn blowby_fraction(&self) -> f64 {
        match self.state.last_cycle {
            Some(cycle) if self.state.trapped_mass.is_normal() => cycle.blowby / self.state.trapped_mass,
            _ => 0.0,
        }
    }

    /// Ring-pack friction mean effective pressure over the last completed cycle (Pa): its
    /// friction work over the displacement; 0 until a cycle is complete.
    pub fn friction_mean_effective_pressure(&self) -> f64 {
        let displacement = self.parameters.engine.displacement();
        self.state.last_cycle.map_or(0.0, |cycle| cycle.friction_work / displacement)
    }

    /// The piston's secondary motion now, with the major thrust side positive: its lateral
    /// displacement at the pin, its tilt (top towards the thrust side), the skirt's top's
    /// and bottom's displacements (m, rad), and the skirt's loads; zeros while
    /// `piston.secondary_motion` is off.
    pub fn piston_motion(&self) -> Option<(PistonPosition, SkirtLoads)> {
        let (constants, _) = self.piston.as_ref()?;
        let core = &self.state.piston.core;
        let ramp = self.ramp();
        let (mut loads, ..) = PistonSystem { constants, boundary: &ramp }.evaluate(self.state.integrator.time, core);
        loads.thinnest = constants.thinnest_film(core);
        let (top, bottom) = (-core[TOP], -core[BOTTOM]);
        let length = constants.piston.skirt_length;
        let position = PistonPosition {
            pin: bottom + (top - bottom) * constants.piston.pin_height / length,
            tilt: (top - bottom) / length,
            top,
            bottom,
        };
        Some((position, loads))
    }

    /// Oil viscosity at the liner-temperature input and zero gauge pressure (Pa s, Roelands).
    pub fn oil_viscosity(&self) -> f64 {
        roelands_viscosity(&self.parameters.oil, self.state.inputs.liner_temperature, 0.0)
    }

    /// Cylinder volume above the piston at crank angle `theta` (m3).
    pub fn cylinder_volume(&self, theta: f64) -> f64 {
        cylinder_volume(&self.parameters, &self.constants, theta)
    }

    /// Everything the model computes at the current time with the current inputs.
    pub fn evaluate(&self) -> PackEvaluation {
        let mut liner = self.starved_liner();
        self.reading_system(&mut liner).evaluate(self.state.integrator.time, &self.state.integrator.core)
    }

    /// A copy of the liner's film for [`Self::reading_system`] where the inlets read it
    /// (starved), none where they do not (flooded: no 2 kB copy for nothing).
    fn starved_liner(&self) -> Option<LinerFilm> {
        self.constants.starved_inlet.then_some(self.state.liner)
    }

    /// The system at the current time and inputs for a reading (outputs, rates), with
    /// `liner` ([`Self::starved_liner`]) as its liner's film. Readings do not move the
    /// twist start (nor the liner's film): they leave the run unchanged.
    fn reading_system<'a>(&'a self, liner: &'a mut Option<LinerFilm>) -> PackSystem<'a, InputRamp> {
        let system = PackSystem::new(&self.constants, self.ramp(), self.state.twist_start);
        match liner {
            Some(liner) => system.with_liner(liner.shared()),
            None => system,
        }
    }

    /// The rates of the core states and quadratures at the current time with the current
    /// inputs (the right-hand side the integrator sees).
    pub fn rates(&self) -> (CoreState, QuadratureState) {
        let mut liner = self.starved_liner();
        self.reading_system(&mut liner).rhs(self.state.integrator.time, &self.state.integrator.core)
    }

    /// Every output at the current time with the current inputs, from one [`Self::evaluate`].
    /// The oil viscosity is the one the evaluation's ramp took from the cache (the same
    /// bits as [`Self::oil_viscosity`]): computed afresh, it was 95 of the 115 ns by which
    /// building every output outweighs one (a `fmi2GetReal` of `theta` alone, 290 ns before).
    pub fn outputs(&self) -> Outputs {
        let evaluation = self.evaluate();
        let (oil_viscosity, _) = self.oil_properties(self.state.inputs.liner_temperature);
        Outputs::new(self, &evaluation, oil_viscosity)
    }

    /// Total gas mass stored in the five volumes (kg).
    pub fn stored_mass(&self) -> f64 {
        GAS_MASSES.iter().map(|&k| self.state.integrator.core[k]).sum()
    }

    /// Ring lift `z_i` (m), clamped to `[0, c_i]` as reported.
    pub fn ring_lift(&self, ring: usize) -> f64 {
        self.state.integrator.core[RING_LIFT[ring]].clamp(0.0, self.parameters.rings[ring].groove_clearance)
    }

    /// Inner- and outer-edge lifts (m) at the ring's twist `psi` (from `evaluation`),
    /// `z +- (a/2) psi`, clamped to `[0, c]`.
    pub fn ring_edge_lifts(&self, ring: usize, evaluation: &PackEvaluation) -> (f64, f64) {
        let lift = self.state.integrator.core[RING_LIFT[ring]];
        let offset = 0.5 * self.parameters.rings[ring].radial_width * evaluation.rings[ring].twist;
        let clearance = self.parameters.rings[ring].groove_clearance;
        ((lift + offset).clamp(0.0, clearance), (lift - offset).clamp(0.0, clearance))
    }
}

/// The solver's `advance_to` with each ring's lift shown to its traverse counter at every
/// accepted step (`flutter.rs`), and its film to its thinnest-film tracker: the states are
/// bit for bit those of `advance_to`.
fn advance_watching_rings(
    solver: &mut Rosenbrock<CORE_STATES, QUADRATURES>,
    system: &PackSystem<InputRamp>,
    integrator: &mut SolverState<CORE_STATES, QUADRATURES>,
    (counters, thinnest): (&mut [TraverseCounter; RING_COUNT], &mut [f64; RING_COUNT]),
    clearances: &[f64; RING_COUNT],
    time: f64,
) -> Result<(), SolverError> {
    let mut previous = (integrator.time, integrator.core);
    solver.advance_to_observing(system, integrator, time, |solution| {
        flutter::observe_rings(counters, &solution.core, clearances);
        for (least, &k) in thinnest.iter_mut().zip(&FILM_GAP) {
            *least = least.min(solution.core[k]);
        }
        system.lay_liner_film((previous.0, &previous.1), (solution.time, &solution.core));
        previous = (solution.time, solution.core);
    })
}

/// Each ring's groove clearance (m).
fn groove_clearances(parameters: &Parameters) -> [f64; RING_COUNT] {
    std::array::from_fn(|ring| parameters.rings[ring].groove_clearance)
}

/// Cylinder volume above the piston at crank angle `theta` (m3): clearance volume from
/// the compression ratio plus the swept part.
fn cylinder_volume(parameters: &Parameters, constants: &PackConstants, theta: f64) -> f64 {
    let engine = &parameters.engine;
    let piston_area = engine.piston_area();
    let clearance = engine.displacement() / (engine.compression_ratio - 1.0);
    let crank = &constants.crank;
    clearance + piston_area * (crank.top_dead_centre_height() - crank.pin_position(theta).height)
}

impl SimulationState {
    fn mark_cycle_boundary(&mut self) {
        let integrator = &self.integrator;
        let mark = CycleMark {
            time: integrator.time,
            blowby: integrator.quadrature[BLOWBY_MASS],
            blowback: integrator.quadrature[BLOWBACK_MASS],
            crevice_return: integrator.quadrature[CREVICE_RETURN_MASS],
            friction_work: integrator.quadrature[FRICTION_WORK],
        };
        // The traverses before the first boundary belong to no complete cycle: dropped.
        let traverses = self.traverses.each_mut().map(TraverseCounter::end_cycle);
        let thinnest_films = self.thinnest_films;
        self.thinnest_films = FILM_GAP.map(|k| integrator.core[k]);
        if let Some(previous) = self.cycle_mark {
            self.last_cycle = Some(CycleTotals {
                blowby: mark.blowby - previous.blowby,
                blowback: mark.blowback - previous.blowback,
                crevice_return: mark.crevice_return - previous.crevice_return,
                friction_work: mark.friction_work - previous.friction_work,
                duration: mark.time - previous.time,
                traverses,
                thinnest_films,
            });
        }
        self.cycle_mark = Some(mark);
    }
}

/// Time at which the ramp's crank angle reaches `target` (rad), if it does.
fn crossing_time(ramp: &InputRamp, target: f64) -> Option<f64> {
    let angle = target - ramp.theta;
    let (omega, rate) = (ramp.omega, ramp.omega_rate);
    // theta0 + omega tau + rate tau^2 / 2 = target, in the cancellation-free form.
    let discriminant = omega * omega + 2.0 * rate * angle;
    if discriminant < 0.0 {
        return None;
    }
    let denominator = omega + discriminant.sqrt();
    (denominator > 0.0).then(|| ramp.start_time + 2.0 * angle / denominator)
}
