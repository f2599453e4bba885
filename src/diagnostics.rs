//! Diagnostic entry points of the shared library, outside FMI: the ring-pack right-hand
//! side at the default parameters, so that an independent integrator (scipy's Radau in
//! `tests/test_solver_reference.py`) can integrate exactly the model the FMU integrates.
//! Not part of the FMU's interface; masters never call them.

// The exported functions take the master's raw pointers by the C contract of the
// standard; each checks for NULL before it dereferences anything.
#![allow(clippy::not_unsafe_ptr_arg_deref)]

use crate::cosim::simulation::Inputs;
use crate::cosim::{InputRamp, Parameters};
use crate::model::oil::{roelands_pressure_coefficient, roelands_viscosity};
use crate::model::pack::{CoreState, PackConstants, PackSystem, CORE_STATES, QUADRATURES};
use crate::solver::OdeSystem;

/// Number of core states and quadratures (for the caller's buffers).
#[no_mangle]
pub extern "C" fn ringpack_diagnostic_sizes(core: *mut usize, quadratures: *mut usize) -> i32 {
    if core.is_null() || quadratures.is_null() {
        return -1;
    }
    // SAFETY: both pointers are non-null and point to the caller's usize.
    unsafe {
        *core = CORE_STATES;
        *quadratures = QUADRATURES;
    }
    0
}

/// The parameters of the diagnostic right-hand side: the defaults without the asperity
/// barrier (`contact.lambda_bound = 0`) and with the approach squeeze share of the model
/// scipy's Radau was first checked on (`oil.approach_squeeze_share = 0.1`). With either of
/// the defaults' (0.5 and 0.3), Radau, with its finite-difference Jacobian, stalls just
/// before firing TDC (341.8-342.0 degrees, measured); the FMU side of the cross-check
/// (`tests/test_solver_reference.py`) sets the same. The inlets are flooded: the
/// diagnostic system has no liner.
fn diagnostic_parameters() -> Parameters {
    let mut parameters = Parameters::default();
    parameters.contact.lambda_bound = 0.0;
    parameters.oil.approach_squeeze_share = 0.1;
    parameters
}

/// Initial core state of the diagnostic parameter set (`diagnostic_parameters`) at
/// crankcase pressure `p_crankcase`.
#[no_mangle]
pub extern "C" fn ringpack_diagnostic_initial_state(p_crankcase: f64, core: *mut f64) -> i32 {
    if core.is_null() {
        return -1;
    }
    let result = std::panic::catch_unwind(|| {
        // The model scipy's Radau can integrate (`diagnostic_parameters`).
        let parameters = diagnostic_parameters();
        PackConstants::new(&parameters, Inputs::default().land_temperature).initial_state(
            p_crankcase,
            0.0,
            roelands_viscosity(&parameters.oil, 430.0, 0.0),
        )
    });
    let Ok(state) = result else { return -2 };
    // SAFETY: the caller provides CORE_STATES writable doubles.
    unsafe { std::slice::from_raw_parts_mut(core, CORE_STATES) }.copy_from_slice(state.as_slice());
    0
}

/// Rates of the core states and quadratures at the diagnostic parameters, crank angle
/// `theta` (rad), crank speed `omega` (rad/s, constant), constant inputs `p_cyl`,
/// `p_crankcase` (Pa) and `t_liner` (K).
#[no_mangle]
pub extern "C" fn ringpack_diagnostic_rhs(
    theta: f64,
    omega: f64,
    p_cyl: f64,
    p_crankcase: f64,
    t_liner: f64,
    core: *const f64,
    core_rate: *mut f64,
    quadrature_rate: *mut f64,
) -> i32 {
    if core.is_null() || core_rate.is_null() || quadrature_rate.is_null() {
        return -1;
    }
    // SAFETY: the caller provides CORE_STATES readable doubles.
    let state = CoreState::from_column_slice(unsafe { std::slice::from_raw_parts(core, CORE_STATES) });
    let result = std::panic::catch_unwind(|| {
        let parameters = diagnostic_parameters();
        let constants = PackConstants::new(&parameters, Inputs::default().land_temperature);
        let system = PackSystem::new(
            &constants,
            InputRamp::held(
                0.0,
                theta,
                omega,
                (p_cyl, p_crankcase),
                (
                    roelands_viscosity(&parameters.oil, t_liner, 0.0),
                    roelands_pressure_coefficient(&parameters.oil, t_liner),
                ),
            ),
            std::array::from_fn(|i| parameters.rings[i].static_twist),
        );
        system.rhs(0.0, &state)
    });
    let Ok((rates, quadratures)) = result else { return -2 };
    // SAFETY: the caller provides CORE_STATES and QUADRATURES writable doubles.
    unsafe {
        std::slice::from_raw_parts_mut(core_rate, CORE_STATES).copy_from_slice(rates.as_slice());
        std::slice::from_raw_parts_mut(quadrature_rate, QUADRATURES).copy_from_slice(quadratures.as_slice());
    }
    0
}
