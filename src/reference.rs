//! The reference cylinder-pressure trace of the SK-MDF300 at 3600 rpm, full load
//! (`tests/data/reference_cylinder_pressure.csv`, written by `examples/reference_engine.py`,
//! which documents the single-zone model behind it). For Rust tests and benchmarks; the
//! FMU itself never reads it.

use std::path::Path;

use crate::cosim::simulation::{Input, InputError, Simulation};

/// A periodic pressure trace over one 720-degree cycle, uniformly sampled.
#[derive(Clone, Debug)]
pub struct PressureTrace {
    step_degrees: f64,
    pressures: Vec<f64>,
}

impl PressureTrace {
    /// The trace checked in under `tests/data/`.
    pub fn reference() -> std::io::Result<Self> {
        Self::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/reference_cylinder_pressure.csv"))
    }

    /// Reads `crank_angle_deg,p_cyl_pa` rows starting at 0 deg with a uniform step.
    pub fn load(path: &Path) -> std::io::Result<Self> {
        let text = std::fs::read_to_string(path)?;
        let invalid = |line: &str| std::io::Error::new(std::io::ErrorKind::InvalidData, format!("bad row {line:?}"));
        let mut angles = Vec::new();
        let mut pressures = Vec::new();
        for line in text.lines().skip(1).filter(|line| !line.trim().is_empty()) {
            let (angle, pressure) = line.split_once(',').ok_or_else(|| invalid(line))?;
            angles.push(angle.trim().parse::<f64>().map_err(|_| invalid(line))?);
            pressures.push(pressure.trim().parse::<f64>().map_err(|_| invalid(line))?);
        }
        if angles.len() < 2 {
            return Err(invalid("fewer than two rows"));
        }
        Ok(Self { step_degrees: angles[1] - angles[0], pressures })
    }

    /// Pressure (Pa) at crank angle `theta` (rad, any value: the trace repeats every 4 pi),
    /// linear between samples.
    pub fn pressure(&self, theta: f64) -> f64 {
        let degrees = theta.to_degrees().rem_euclid(720.0);
        let position = degrees / self.step_degrees;
        let index = position.floor() as usize % self.pressures.len();
        let next = (index + 1) % self.pressures.len();
        let fraction = position - position.floor();
        self.pressures[index] * (1.0 - fraction) + self.pressures[next] * fraction
    }

    /// Give `simulation` the trace as a master with input derivatives does for a step of
    /// `step` seconds covering `step_angle` (rad): the pressure at its crank angle and the
    /// slope to the trace's value `step_angle` later.
    pub fn set_ramp(&self, simulation: &mut Simulation, step_angle: f64, step: f64) -> Result<(), InputError> {
        let theta = simulation.state.theta;
        let pressure = self.pressure(theta);
        simulation.set_input(Input::CylinderPressure, pressure)?;
        simulation.set_input_rate(Input::CylinderPressure, (self.pressure(theta + step_angle) - pressure) / step)
    }

    /// Peak pressure (Pa).
    pub fn peak(&self) -> f64 {
        self.pressures.iter().cloned().fold(f64::MIN, f64::max)
    }
}
