//! One FMU instance: the FMI 2.0 Co-Simulation state machine around a [`Simulation`],
//! in safe Rust. The `extern "C"` functions in `super` only convert pointers and call in.

use std::ffi::CString;
use std::sync::atomic::{AtomicU64, Ordering};

use super::state::{FmuState, SimulationSnapshot, MAX_START_TIME};
use super::types::*;
use crate::cosim::simulation::{Input, Inputs, Simulation, StepError, COMMUNICATION_STEP_LIMIT_DEG};
use crate::cosim::Parameters;
use crate::model::parameters::MeasuredBore;
use crate::model_description::{guid, LOG_CATEGORIES};
use crate::variables::{self, check_parameters, input_value, variables, Access};

/// The FMI 2.0 Co-Simulation states (standard, section 4.2.4).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Mode {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
    Fatal,
}

impl Mode {
    fn bit(self) -> u32 {
        1 << (self as u32)
    }
}

/// Sets of modes in which a function may be called.
pub mod allowed {
    use super::Mode::*;
    pub const ANY: u32 = u32::MAX;
    pub const fn of(modes: &[super::Mode]) -> u32 {
        let mut mask = 0;
        let mut k = 0;
        while k < modes.len() {
            mask |= 1 << (modes[k] as u32);
            k += 1;
        }
        mask
    }
    pub const SETUP: u32 = of(&[Instantiated]);
    pub const ENTER_INITIALIZATION: u32 = of(&[Instantiated]);
    pub const EXIT_INITIALIZATION: u32 = of(&[InitializationMode]);
    pub const GET: u32 = of(&[InitializationMode, StepComplete, StepFailed, Terminated, Error]);
    pub const SET: u32 = of(&[Instantiated, InitializationMode, StepComplete]);
    pub const DO_STEP: u32 = of(&[StepComplete]);
    pub const TERMINATE: u32 = of(&[StepComplete, StepFailed]);
    pub const RESET: u32 = of(&[Instantiated, InitializationMode, StepComplete, StepFailed, Terminated, Error]);
    pub const GET_STATE: u32 = of(&[InitializationMode, StepComplete, StepFailed, Terminated, Error]);
    pub const SET_STATE: u32 = of(&[Instantiated, InitializationMode, StepComplete, StepFailed, Terminated, Error]);
    pub const STATUS: u32 = of(&[StepComplete, StepFailed, Terminated]);
    pub const NOT_FATAL: u32 = of(&[Instantiated, InitializationMode, StepComplete, StepFailed, Terminated, Error]);
}

/// Which log categories reach the master's logger.
#[derive(Clone, Copy, Debug)]
pub struct LogFilter {
    enabled: [bool; LOG_CATEGORIES.len()],
}

pub const WARNING: usize = 0;
pub const ERROR: usize = 1;
pub const FATAL: usize = 2;
pub const EVENTS: usize = 3;
pub const ALL: usize = 4;

impl LogFilter {
    /// Warnings, errors and fatal errors always, events and call traces when logging is on.
    pub fn new(logging_on: bool) -> Self {
        Self { enabled: [true, true, true, logging_on, logging_on] }
    }
}

pub struct Instance {
    /// Unique in the process: the owner of the FMU states this instance allocates
    /// (`super::state`), freed with it.
    pub id: u64,
    name: CString,
    callbacks: fmi2CallbackFunctions,
    pub logging: LogFilter,
    pub mode: Mode,
    start_time: f64,
    parameters: Parameters,
    inputs: Inputs,
    /// Built on entering initialization mode, rebuilt while parameters or inputs change
    /// there; advanced by `fmi2DoStep`.
    simulation: Option<Simulation>,
    needs_rebuild: bool,
    /// Input derivatives set before the simulation is final (before the first step): kept
    /// here so that a rebuild after a later fmi2SetReal does not lose them.
    pending_input_rates: Vec<(Input, f64)>,
    last_successful_time: f64,
    /// The last fmi2DoStep was discarded (the solver could not complete it; the state
    /// stayed at its start). Reported as fmi2Terminated = true: the same step would fail
    /// again, and masters such as fmpy otherwise retry it forever.
    pub step_discarded: bool,
    /// The coarse-step warning was given (once per instance).
    coarse_step_warned: bool,
    /// The measured bore distortion from the FMU's resources (none: `count` 0), kept in
    /// the parameters across `fmi2Reset`.
    measured_bore: MeasuredBore,
}

/// A refusal: the status to return and the message to log.
pub struct Refusal {
    pub status: fmi2Status,
    pub message: String,
}

pub type Outcome = Result<fmi2Status, Refusal>;

pub fn refuse(message: impl Into<String>) -> Refusal {
    Refusal { status: fmi2Status::fmi2Error, message: message.into() }
}

impl Instance {
    pub fn new(name: CString, callbacks: fmi2CallbackFunctions, logging_on: bool) -> Self {
        static NEXT_ID: AtomicU64 = AtomicU64::new(1);
        Self {
            id: NEXT_ID.fetch_add(1, Ordering::Relaxed),
            name,
            callbacks,
            logging: LogFilter::new(logging_on),
            mode: Mode::Instantiated,
            start_time: 0.0,
            parameters: Parameters::default(),
            inputs: Inputs::default(),
            simulation: None,
            needs_rebuild: true,
            pending_input_rates: Vec::new(),
            last_successful_time: 0.0,
            step_discarded: false,
            coarse_step_warned: false,
            measured_bore: MeasuredBore::default(),
        }
    }

    /// Take `bore` (read from the FMU's resources) as the bore's distortion, over the
    /// `bore.distortion*` parameters.
    pub fn set_measured_bore(&mut self, bore: MeasuredBore) {
        self.measured_bore = bore;
        self.parameters.bore.measured = bore;
        self.needs_rebuild = true;
    }

    /// Send `message` to the master's logger if `category` is enabled.
    pub fn log(&self, status: fmi2Status, category: usize, message: &str) {
        if !self.logging.enabled[category] {
            return;
        }
        let Some(logger) = self.callbacks.logger else { return };
        let text = CString::new(message.replace('\0', " ")).unwrap_or_default();
        let category_name = CString::new(LOG_CATEGORIES[category].0).unwrap_or_default();
        // SAFETY: the logger is the master's function, called with valid C strings and
        // the "%s" format so that a '%' in the message is never interpreted.
        unsafe {
            logger(
                self.callbacks.component_environment,
                self.name.as_ptr(),
                status,
                category_name.as_ptr(),
                c"%s".as_ptr(),
                text.as_ptr(),
            );
        }
    }

    /// Whether `function` may be called now; logs and refuses if not.
    pub fn check_mode(&self, function: &str, allowed_modes: u32) -> Result<(), Refusal> {
        if allowed_modes & self.mode.bit() != 0 {
            Ok(())
        } else {
            Err(refuse(format!("{function} is not allowed in state {:?}", self.mode)))
        }
    }

    pub fn set_debug_logging(&mut self, logging_on: bool, categories: &[String]) -> Outcome {
        if categories.is_empty() {
            self.logging.enabled.iter_mut().for_each(|enabled| *enabled = logging_on);
            return Ok(fmi2Status::fmi2OK);
        }
        for category in categories {
            let Some(index) = LOG_CATEGORIES.iter().position(|(name, _)| name == category) else {
                let known: Vec<&str> = LOG_CATEGORIES.iter().map(|(name, _)| *name).collect();
                return Err(refuse(format!("unknown log category {category:?}; known: {}", known.join(", "))));
            };
            self.logging.enabled[index] = logging_on;
        }
        Ok(fmi2Status::fmi2OK)
    }

    /// A tolerance is refused here, where it is given, when it lies outside the range of
    /// the parameters it sets (`solver.relative_tolerance`, `solver.absolute_tolerance_factor`):
    /// accepted, it would only fail later at fmi2ExitInitializationMode. A start time beyond
    /// [`MAX_START_TIME`] is refused: there an `f64` time no longer resolves the solver's steps.
    pub fn setup_experiment(&mut self, tolerance: Option<f64>, start_time: f64) -> Outcome {
        if !start_time.is_finite() || start_time.abs() > MAX_START_TIME {
            return Err(refuse(format!(
                "fmi2SetupExperiment: startTime = {start_time} s must be finite and within +-{MAX_START_TIME:e} s: \
                 further from 0 the time's resolution cannot carry the solver's steps (shift the master's time axis)"
            )));
        }
        if let Some(tolerance) = tolerance {
            for name in ["solver.relative_tolerance", "solver.absolute_tolerance_factor"] {
                let Some(variable) = variables().iter().find(|variable| variable.name == name) else { continue };
                if !(tolerance.is_finite() && variable.in_range(tolerance)) {
                    return Err(refuse(format!(
                        "fmi2SetupExperiment: tolerance = {tolerance:e} sets {name}, whose allowed range is [{:e}, {:e}]",
                        variable.min, variable.max
                    )));
                }
            }
            self.parameters.solver.relative_tolerance = tolerance;
            self.parameters.solver.absolute_tolerance_factor = tolerance;
        }
        self.start_time = start_time;
        self.last_successful_time = start_time;
        self.needs_rebuild = true;
        Ok(fmi2Status::fmi2OK)
    }

    pub fn enter_initialization_mode(&mut self) -> Outcome {
        self.mode = Mode::InitializationMode;
        self.needs_rebuild = true;
        Ok(fmi2Status::fmi2OK)
    }

    /// Rebuild the simulation from the current parameters and inputs if they changed
    /// (only before the first step).
    fn ensure_simulation(&mut self) -> Result<(), Refusal> {
        if self.needs_rebuild || self.simulation.is_none() {
            check_parameters(&self.parameters).map_err(|error| refuse(error.to_string()))?;
            let mut simulation = Simulation::new(self.parameters, self.inputs, self.start_time)
                .map_err(|error| refuse(error.to_string()))?;
            for &(input, rate) in &self.pending_input_rates {
                simulation.set_input_rate(input, rate).map_err(|error| refuse(error.to_string()))?;
            }
            self.simulation = Some(simulation);
            self.needs_rebuild = false;
        }
        Ok(())
    }

    pub fn exit_initialization_mode(&mut self) -> Outcome {
        self.ensure_simulation()?;
        self.mode = Mode::StepComplete;
        self.log(fmi2Status::fmi2OK, ALL, "initialization complete: parameters checked, simulation built");
        Ok(fmi2Status::fmi2OK)
    }

    /// End the run; with `logEvents` on, say what the solver did over it (the figures the
    /// benchmark reads through the C functions, and what a user asks first of a slow run).
    pub fn terminate(&mut self) -> Outcome {
        self.mode = Mode::Terminated;
        if let Some(simulation) = &self.simulation {
            let s = simulation.statistics();
            self.log(
                fmi2Status::fmi2OK,
                EVENTS,
                &format!(
                    "terminated at t = {} s; the rings' solver took {} accepted and {} rejected steps, {} \
                     right-hand sides, {} Jacobians and {} LU factorisations",
                    simulation.time(),
                    s.accepted_steps,
                    s.rejected_steps,
                    s.rhs_evaluations,
                    s.jacobian_evaluations,
                    s.lu_factorisations
                ),
            );
        }
        Ok(fmi2Status::fmi2OK)
    }

    pub fn reset(&mut self) -> Outcome {
        let logging = self.logging;
        let name = std::mem::take(&mut self.name);
        let id = self.id;
        let measured_bore = self.measured_bore;
        *self = Instance::new(name, self.callbacks, false);
        self.logging = logging;
        // The FMU's resources are still what they were.
        self.set_measured_bore(measured_bore);
        // The FMU states it handed out stay its own: freed with it.
        self.id = id;
        Ok(fmi2Status::fmi2OK)
    }

    fn variable(&self, reference: fmi2ValueReference) -> Result<&'static variables::Variable, Refusal> {
        variables::lookup(reference).map_err(refuse)
    }

    pub fn get_real(&mut self, references: &[fmi2ValueReference], values: &mut [f64]) -> Outcome {
        // Validate every reference before touching the output array.
        let mut wants_output = false;
        for &reference in references {
            wants_output |= matches!(self.variable(reference)?.access, Access::Output(..));
        }
        // Parameters and inputs read back what was set without building a simulation: in
        // initialization mode a parameter may hold a value the model cannot be built with
        // until the master corrects it (it is checked at exit), and reading it must not fail.
        if wants_output {
            self.ensure_simulation()
                .map_err(|refusal| refuse(format!("outputs cannot be evaluated yet: {}", refusal.message)))?;
        }
        let simulation = if self.needs_rebuild { None } else { self.simulation.as_ref() };
        // One evaluation of the model for all the outputs asked for.
        let outputs = if wants_output { simulation.map(Simulation::outputs) } else { None };
        for (&reference, value) in references.iter().zip(values.iter_mut()) {
            let variable = self.variable(reference)?;
            *value = match &variable.access {
                Access::Parameter(field) => *field(&mut { self.parameters }),
                // The simulation's inputs once it runs (ramps move them), the instance's before.
                Access::Input(input) => input_value(simulation.map_or(&self.inputs, |s| &s.state.inputs), *input),
                Access::Output(field, _) => {
                    let Some(outputs) = outputs.as_ref() else {
                        return Err(refuse("outputs cannot be evaluated: no simulation is built"));
                    };
                    *field(outputs)
                }
            };
            if !value.is_finite() {
                return Err(Refusal {
                    status: fmi2Status::fmi2Error,
                    message: format!("{} evaluated to {value}: the model state is corrupt", variable.name),
                });
            }
        }
        Ok(fmi2Status::fmi2OK)
    }

    pub fn set_real(&mut self, references: &[fmi2ValueReference], values: &[f64]) -> Outcome {
        // All or nothing: check every value before applying any.
        for (&reference, &value) in references.iter().zip(values) {
            let variable = self.variable(reference)?;
            match &variable.access {
                Access::Parameter(_) => {
                    if self.mode == Mode::StepComplete {
                        return Err(refuse(format!(
                            "parameter {} is fixed: set it before fmi2ExitInitializationMode",
                            variable.name
                        )));
                    }
                    if !value.is_finite() {
                        return Err(refuse(format!("parameter {} = {value:?} is not a finite number", variable.name)));
                    }
                }
                Access::Input(input) => {
                    Simulation::check_input(*input, value).map_err(|error| refuse(error.to_string()))?;
                    if !variable.in_range(value) {
                        return Err(refuse(format!(
                            "input {} = {value:?} is outside [{:?}, {:?}]",
                            variable.name, variable.min, variable.max
                        )));
                    }
                }
                Access::Output(..) => {
                    return Err(refuse(format!("{} is an output and cannot be set", variable.name)));
                }
            }
        }
        for (&reference, &value) in references.iter().zip(values) {
            let variable = self.variable(reference)?;
            match &variable.access {
                Access::Parameter(field) => {
                    *field(&mut self.parameters) = value;
                    self.needs_rebuild = true;
                }
                Access::Input(input) => {
                    set_input_field(&mut self.inputs, *input, value);
                    match (&mut self.simulation, self.mode) {
                        (Some(simulation), Mode::StepComplete) => {
                            simulation.set_input(*input, value).map_err(|error| refuse(error.to_string()))?;
                        }
                        _ => self.needs_rebuild = true,
                    }
                }
                Access::Output(..) => unreachable!("refused above"),
            }
        }
        Ok(fmi2Status::fmi2OK)
    }

    pub fn set_real_input_derivatives(
        &mut self,
        references: &[fmi2ValueReference],
        orders: &[fmi2Integer],
        values: &[f64],
    ) -> Outcome {
        let mut parsed = Vec::with_capacity(references.len());
        for ((&reference, &order), &value) in references.iter().zip(orders).zip(values) {
            let variable = self.variable(reference)?;
            let Access::Input(input) = variable.access else {
                return Err(refuse(format!("{} is not an input: only inputs take derivatives", variable.name)));
            };
            if order != 1 {
                return Err(refuse(format!(
                    "derivative order {order} for {} is not supported: the FMU uses first-order input derivatives only",
                    variable.name
                )));
            }
            if !value.is_finite() {
                return Err(refuse(format!("derivative of {} = {value} is not a finite number", variable.name)));
            }
            parsed.push((input, value));
        }
        // Built (or refused) before anything is recorded: a refusal changes nothing.
        self.ensure_simulation()?;
        if self.mode != Mode::StepComplete {
            // Before the first step the simulation may still be rebuilt: remember the rates.
            for &(input, rate) in &parsed {
                self.pending_input_rates.retain(|(known, _)| *known != input);
                self.pending_input_rates.push((input, rate));
            }
        }
        let simulation = self.simulation.as_mut().expect("built above");
        for (input, rate) in parsed {
            simulation.set_input_rate(input, rate).map_err(|error| refuse(error.to_string()))?;
        }
        Ok(fmi2Status::fmi2OK)
    }

    pub fn do_step(&mut self, current_time: f64, step: f64) -> Outcome {
        // Every way into StepComplete builds or restores a simulation; refused, not
        // assumed, so that no state can turn this into a panic. (Input ramps that leave
        // their range are refused by Simulation::do_step.)
        let Some(simulation) = self.simulation.as_mut() else {
            return Err(refuse("fmi2DoStep: the instance holds no simulation; restore a valid state or reset it"));
        };
        let cycles_before = simulation.state.last_cycle;
        self.pending_input_rates.clear();
        match simulation.do_step(current_time, step) {
            Ok(report) => {
                self.step_discarded = false;
                self.last_successful_time = simulation.time();
                let cycle_message = match simulation.state.last_cycle {
                    Some(cycle) if simulation.state.last_cycle != cycles_before => {
                        // The boundary's own time, not the step's end: a step may run past it.
                        let event_time =
                            simulation.state.start_time + simulation.state.cycle_mark.map_or(0.0, |m| m.time);
                        let [ring1, ring2, ring3] = cycle.traverses;
                        Some(format!(
                            "cycle completed at t = {event_time:.6} s: blow-by {:.4} mg, blow-back {:.4} mg, crevice return {:.4} mg, groove traverses of rings 1-3 {ring1}, {ring2}, {ring3}",
                            cycle.blowby * 1e6,
                            cycle.blowback * 1e6,
                            cycle.crevice_return * 1e6
                        ))
                    }
                    _ => None,
                };
                // A step of exactly the limit, summed from radians, may exceed it at round-off.
                if report.crank_angle > COMMUNICATION_STEP_LIMIT_DEG * (1.0 + 1e-9) && !self.coarse_step_warned {
                    self.coarse_step_warned = true;
                    let message = format!(
                        "fmi2DoStep: the communication step covers {:.3} degrees of crank angle, more than the \
                         {COMMUNICATION_STEP_LIMIT_DEG} degrees within which the ring pack follows the cylinder \
                         pressure (sampled only at communication points): blow-by and land pressures are off by \
                         more than 1 %; use steps of at most {COMMUNICATION_STEP_LIMIT_DEG} degrees (this warning \
                         is given once per instance)",
                        report.crank_angle
                    );
                    self.log(fmi2Status::fmi2Warning, WARNING, &message);
                }
                if let Some(message) = cycle_message {
                    self.log(fmi2Status::fmi2OK, EVENTS, &message);
                }
                Ok(fmi2Status::fmi2OK)
            }
            Err(error @ StepError::Solver(_)) => {
                // The state stays at the start of the step: the master may restore a
                // state, or retry with a smaller step.
                self.step_discarded = true;
                Err(Refusal { status: fmi2Status::fmi2Discard, message: format!("fmi2DoStep: {error}") })
            }
            Err(error) => Err(refuse(format!("fmi2DoStep: {error}"))),
        }
    }

    #[cfg(test)]
    pub fn parameters_mut(&mut self) -> &mut Parameters {
        &mut self.parameters
    }

    #[cfg(test)]
    pub fn simulation(&self) -> Option<&Simulation> {
        self.simulation.as_ref()
    }

    pub fn last_successful_time(&self) -> f64 {
        self.last_successful_time
    }

    /// The FMU state of `fmi2GetFMUstate`. A simulation not yet rebuilt for parameters
    /// changed in initialization mode is left out: it would not match them.
    pub fn copy_state(&self) -> FmuState {
        FmuState {
            guid: guid().to_string(),
            mode: self.mode,
            start_time: self.start_time,
            last_successful_time: self.last_successful_time,
            parameters: self.parameters,
            inputs: self.inputs,
            pending_input_rates: self.pending_input_rates.clone(),
            simulation: (!self.needs_rebuild)
                .then_some(())
                .and(self.simulation.as_ref())
                .map(|simulation| SimulationSnapshot { state: simulation.state, jacobian: simulation.jacobian() }),
        }
    }

    /// Return to `state` after [`FmuState::validate`]: a refused state leaves the instance
    /// exactly as it was.
    pub fn restore_state(&mut self, state: &FmuState) -> Outcome {
        let simulation = state.validate().map_err(|error| refuse(format!("fmi2SetFMUstate: {error}")))?;
        self.mode = state.mode;
        self.start_time = state.start_time;
        self.parameters = state.parameters;
        self.inputs = state.inputs;
        self.pending_input_rates = state.pending_input_rates.clone();
        self.needs_rebuild = simulation.is_none();
        self.simulation = simulation;
        self.last_successful_time = state.last_successful_time;
        // The discarded step belonged to the state left behind.
        self.step_discarded = false;
        Ok(fmi2Status::fmi2OK)
    }
}

fn set_input_field(inputs: &mut Inputs, input: Input, value: f64) {
    *input.value_mut(inputs) = value;
}
