//! A running ring-pack simulation: parameters, inputs, integrator state and the per-cycle
//! bookkeeping, advanced one communication step at a time. Pure Rust; the FMI shell wraps
//! it one-to-one.

use super::oil::{roelands_pressure_coefficient, roelands_viscosity};
use super::pack::*;
use super::parameters::{ParameterError, Parameters, RING_COUNT};
use crate::solver::{JacobianCache, Rosenbrock, SolverError, SolverState, SolverStatistics};

/// The integrator's kept Jacobian for this model.
pub type PackJacobian = JacobianCache<CORE_STATES, QUADRATURES>;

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
}

impl Default for Inputs {
    fn default() -> Self {
        Self { cylinder_pressure: 1.013e5, crank_speed: 376.99, crankcase_pressure: 1.013e5, liner_temperature: 430.0 }
    }
}

/// Which input a value or derivative belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Input {
    CylinderPressure,
    CrankSpeed,
    CrankcasePressure,
    LinerTemperature,
}

impl Input {
    pub fn name(self) -> &'static str {
        match self {
            Input::CylinderPressure => "p_cyl",
            Input::CrankSpeed => "omega",
            Input::CrankcasePressure => "p_crankcase",
            Input::LinerTemperature => "T_liner",
        }
    }
}

/// A value the model refuses; the simulation is left as it was.
#[derive(Clone, Debug, PartialEq)]
pub enum InputError {
    NotFinite { input: &'static str, value: f64 },
    NegativePressure { input: &'static str, value: f64 },
    NegativeSpeed { value: f64 },
    TemperatureOutOfRange { value: f64, min: f64, max: f64 },
}

impl std::fmt::Display for InputError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            InputError::NotFinite { input, value } => write!(f, "input {input} = {value} is not a finite number"),
            InputError::NegativePressure { input, value } => {
                write!(f, "input {input} = {value} Pa is a negative absolute pressure")
            }
            InputError::NegativeSpeed { value } => {
                write!(f, "input omega = {value} rad/s is negative: the crank turns forward only")
            }
            InputError::TemperatureOutOfRange { value, min, max } => {
                write!(f, "input T_liner = {value} K is outside [{min}, {max}] K")
            }
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub enum StepError {
    NonPositiveStep { step: f64 },
    TimeMismatch { expected: f64, actual: f64 },
    Solver(SolverError),
}

impl std::fmt::Display for StepError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            StepError::NonPositiveStep { step } => {
                write!(f, "communicationStepSize = {step} s: it must be positive")
            }
            StepError::TimeMismatch { expected, actual } => {
                write!(f, "expected currentCommunicationPoint = {expected} s but was {actual} s")
            }
            StepError::Solver(error) => write!(f, "{error}; the state is kept at the start of the step"),
        }
    }
}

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
    pub integrator: SolverState<CORE_STATES, QUADRATURES>,
    pub inputs: Inputs,
    /// First-order input derivatives set for the next step, in `Input` order.
    pub input_rates: [f64; 4],
    /// Whether the master gave each derivative.
    pub input_rates_given: [bool; 4],
    /// Unwrapped crank angle at `integrator.time` (rad).
    pub theta: f64,
    /// Crank speed at the previous communication point and the step since, for the
    /// crank-acceleration estimate when no derivative is given.
    pub previous_crank_speed: f64,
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
}

/// Angle within which an event counts as reached at a step's end (rad).
const EVENT_ANGLE_TOLERANCE: f64 = 1e-9;

pub struct Simulation {
    pub parameters: Parameters,
    pub constants: PackConstants,
    pub state: SimulationState,
    solver: Rosenbrock<CORE_STATES, QUADRATURES>,
    /// Roelands viscosity at the liner temperature it was computed for: two powers and an
    /// exponential saved per step while the temperature holds.
    viscosity_cache: std::cell::Cell<(f64, f64, f64)>,
}

impl Simulation {
    /// A simulation at `start_time` with the given parameters and inputs.
    pub fn new(parameters: Parameters, inputs: Inputs, start_time: f64) -> Result<Self, ParameterError> {
        parameters.check_consistency()?;
        let constants = PackConstants::new(&parameters);
        let start_velocity = constants.crank.motion(parameters.theta_start, inputs.crank_speed, 0.0).velocity;
        let start_viscosity = roelands_viscosity(&parameters.oil, inputs.liner_temperature, 0.0);
        let core = constants.initial_state(inputs.crankcase_pressure, start_velocity, start_viscosity);
        let integrator = SolverState::new(start_time, core, QuadratureState::zeros());
        let theta = parameters.theta_start;
        let on_boundary = theta.rem_euclid(FOUR_PI) == 0.0;
        let cycle_mark = on_boundary.then_some(CycleMark { time: start_time, ..CycleMark::default() });
        let next_cycle_boundary = (theta / FOUR_PI).floor() as i64 + 1;
        let ivc = parameters.engine.inlet_valve_closing;
        let next_inlet_valve_closing = ((theta - ivc) / FOUR_PI).floor() as i64 + 1;
        Ok(Self {
            parameters,
            constants,
            state: SimulationState {
                integrator,
                inputs,
                input_rates: [0.0; 4],
                input_rates_given: [false; 4],
                theta,
                previous_crank_speed: inputs.crank_speed,
                previous_step: 0.0,
                cycle_mark,
                last_cycle: None,
                trapped_mass: 0.0,
                next_cycle_boundary,
                next_inlet_valve_closing,
                twist_start: std::array::from_fn(|i| parameters.rings[i].static_twist),
            },
            solver: Rosenbrock::new(parameters.solver),
            viscosity_cache: std::cell::Cell::new((f64::NAN, 0.0, 0.0)),
        })
    }

    pub fn time(&self) -> f64 {
        self.state.integrator.time
    }

    pub fn statistics(&self) -> SolverStatistics {
        self.state.integrator.statistics
    }

    /// Replace the evolving state and the kept Jacobian (FMU state restore). The LU is
    /// rebuilt from the Jacobian, so the continuation repeats bit for bit.
    pub fn restore(&mut self, state: SimulationState, jacobian: PackJacobian) {
        self.state = state;
        self.solver.restore_cache(jacobian);
    }

    /// The integrator's kept Jacobian (with [`Self::state`], an FMU state).
    pub fn jacobian(&self) -> PackJacobian {
        self.solver.cache
    }

    pub fn check_input(input: Input, value: f64) -> Result<(), InputError> {
        if !value.is_finite() {
            return Err(InputError::NotFinite { input: input.name(), value });
        }
        match input {
            Input::CylinderPressure | Input::CrankcasePressure if value < 0.0 => {
                Err(InputError::NegativePressure { input: input.name(), value })
            }
            Input::CrankSpeed if value < 0.0 => Err(InputError::NegativeSpeed { value }),
            // Roelands' law has its asymptote at 138 K.
            Input::LinerTemperature if !(200.0..=800.0).contains(&value) => {
                Err(InputError::TemperatureOutOfRange { value, min: 200.0, max: 800.0 })
            }
            _ => Ok(()),
        }
    }

    pub fn set_input(&mut self, input: Input, value: f64) -> Result<(), InputError> {
        Self::check_input(input, value)?;
        let inputs = &mut self.state.inputs;
        match input {
            Input::CylinderPressure => inputs.cylinder_pressure = value,
            Input::CrankSpeed => inputs.crank_speed = value,
            Input::CrankcasePressure => inputs.crankcase_pressure = value,
            Input::LinerTemperature => inputs.liner_temperature = value,
        }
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

    /// Input ramp for a step starting now.
    fn ramp(&self) -> InputRamp {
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
            cylinder_pressure_rate: self.input_rate(Input::CylinderPressure),
            crankcase_pressure: state.inputs.crankcase_pressure,
            crankcase_pressure_rate: self.input_rate(Input::CrankcasePressure),
            theta: state.theta,
            omega: state.inputs.crank_speed,
            omega_rate,
            kinematic_omega_rate,
            start_sin_cos: state.theta.sin_cos(),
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
    pub fn do_step(&mut self, current_time: f64, step: f64) -> Result<(), StepError> {
        if !(step > 0.0) || !step.is_finite() {
            return Err(StepError::NonPositiveStep { step });
        }
        let expected = self.state.integrator.time;
        let drift_allowed = 1e-9 * expected.abs().max(step).max(1e-6);
        // Written negated so that a NaN point (every comparison false) is refused too.
        if !((current_time - expected).abs() <= drift_allowed) {
            return Err(StepError::TimeMismatch { expected, actual: current_time });
        }
        let saved = self.state;
        let result = self.advance(step);
        match result {
            Ok(()) => {
                self.state.previous_crank_speed = saved.inputs.crank_speed;
                self.state.previous_step = step;
                self.apply_input_ramps(step);
                self.state.input_rates_given = [false; 4];
                Ok(())
            }
            Err(error) => {
                // The solution rolls back; the Jacobian the failed attempt may have
                // replaced is evaluated afresh at the next step.
                self.state = saved;
                self.solver.invalidate_jacobian();
                Err(StepError::Solver(error))
            }
        }
    }

    /// After a step with input derivatives, the inputs stand at their ramped values.
    fn apply_input_ramps(&mut self, step: f64) {
        let rate = |input: Input| self.input_rate(input) * step;
        let (p_cyl, omega, p_cc, t_liner) = (
            rate(Input::CylinderPressure),
            rate(Input::CrankSpeed),
            rate(Input::CrankcasePressure),
            rate(Input::LinerTemperature),
        );
        let inputs = &mut self.state.inputs;
        inputs.cylinder_pressure = (inputs.cylinder_pressure + p_cyl).max(0.0);
        inputs.crank_speed = (inputs.crank_speed + omega).max(0.0);
        inputs.crankcase_pressure = (inputs.crankcase_pressure + p_cc).max(0.0);
        inputs.liner_temperature += t_liner;
    }

    fn advance(&mut self, step: f64) -> Result<(), SolverError> {
        let ramp = self.ramp();
        let start = self.state.integrator.time;
        let end = start + step;
        let theta_end = ramp.theta_at(end);
        // Events inside the step: cycle boundaries (firing TDC, theta = 0 mod 4 pi) and
        // inlet valve closing. The solver stops exactly on each. The next event of each
        // kind is counted in the state, so an event on a step's end is never seen twice.
        let ivc = self.parameters.engine.inlet_valve_closing;
        let mut events: [(f64, bool); 8] = [(f64::INFINITY, false); 8];
        let mut count = 0;
        let mut next_boundary = self.state.next_cycle_boundary;
        let mut next_ivc = self.state.next_inlet_valve_closing;
        for (offset, is_boundary) in [(0.0, true), (ivc, false)] {
            let index = if is_boundary { &mut next_boundary } else { &mut next_ivc };
            while count < events.len() {
                let target = offset + *index as f64 * FOUR_PI;
                if target > theta_end + EVENT_ANGLE_TOLERANCE {
                    break;
                }
                let time = crossing_time(&ramp, target).unwrap_or(end).clamp(start, end);
                events[count] = (time, is_boundary);
                count += 1;
                *index += 1;
            }
        }
        events[..count].sort_by(|a, b| a.0.total_cmp(&b.0));
        let system = PackSystem::new(&self.constants, ramp, self.state.twist_start);
        for &(time, is_boundary) in &events[..count] {
            if time > self.state.integrator.time {
                self.solver.advance_to(&system, &mut self.state.integrator, time)?;
            }
            if is_boundary {
                self.state.mark_cycle_boundary();
            } else {
                let pressure = ramp.cylinder_pressure + ramp.cylinder_pressure_rate * (time - ramp.start_time);
                let volume = cylinder_volume(&self.parameters, &self.constants, ramp.theta_at(time));
                let engine = &self.parameters.engine;
                self.state.trapped_mass =
                    pressure * volume / (self.parameters.gas.gas_constant * engine.charge_temperature_at_ivc);
            }
        }
        self.solver.advance_to(&system, &mut self.state.integrator, end)?;
        self.state.twist_start = system.twist_start.get();
        self.state.theta = theta_end;
        self.state.next_cycle_boundary = next_boundary;
        self.state.next_inlet_valve_closing = next_ivc;
        Ok(())
    }

    /// Cylinder volume above the piston at crank angle `theta` (m3).
    pub fn cylinder_volume(&self, theta: f64) -> f64 {
        cylinder_volume(&self.parameters, &self.constants, theta)
    }

    /// Everything the model computes at the current time with the current inputs.
    pub fn evaluate(&self) -> PackEvaluation {
        // Outputs do not move the twist start: reading them leaves the run unchanged.
        let system = PackSystem::new(&self.constants, self.ramp(), self.state.twist_start);
        system.evaluate(self.state.integrator.time, &self.state.integrator.core)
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

/// Cylinder volume above the piston at crank angle `theta` (m3): clearance volume from
/// the compression ratio plus the swept part.
fn cylinder_volume(parameters: &Parameters, constants: &PackConstants, theta: f64) -> f64 {
    let engine = &parameters.engine;
    let piston_area = 0.25 * std::f64::consts::PI * engine.bore * engine.bore;
    let displaced = piston_area * engine.stroke;
    let clearance = displaced / (engine.compression_ratio - 1.0);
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
        if let Some(previous) = self.cycle_mark {
            self.last_cycle = Some(CycleTotals {
                blowby: mark.blowby - previous.blowby,
                blowback: mark.blowback - previous.blowback,
                crevice_return: mark.crevice_return - previous.crevice_return,
                friction_work: mark.friction_work - previous.friction_work,
                duration: mark.time - previous.time,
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
