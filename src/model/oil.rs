//! Lubricant properties: Roelands viscosity (paper Eqs. 2-4, canonical form of MODEL.md 2.2).
//!
//! No density. The paper gives the Dowson-Higginson density (its Eq. 1, MODEL.md 2.2), but
//! its Reynolds equation (Eq. 18) is the incompressible one, in which the density cancels,
//! and nothing else in its model (flank squeeze films, friction, asperity contact) uses it.
//! A density function that nothing called made `oil.rho0` and `oil.thermal_expansion`
//! parameters that changed no output, so both went (their value references are retired,
//! `src/variables/parameters.rs`). A compressible Reynolds equation (`d(rho h^3 dp/dx)/dx = ...`)
//! would be where it returns, with its parameters as new variables.

use super::parameters::OilParameters;
use crate::math;

/// `ln(eta0 / eta_inf)` offset of Roelands' law: `ln eta_inf = -9.67` (eta_inf = 6.31e-5 Pa s).
const ROELANDS_LOG_OFFSET: f64 = 9.67;
/// Roelands' reference pressure (Pa).
const ROELANDS_PRESSURE: f64 = 1.96e8;
/// Roelands' temperature asymptote (K).
const ROELANDS_TEMPERATURE: f64 = 138.0;

/// Roelands' `ln(eta0) + 9.67`, pressure index `Z` and temperature factor
/// `((T - 138)/(T0 - 138))^(-S0)` at temperature `t` (Eqs. 3-4).
fn roelands_terms(oil: &OilParameters, t: f64) -> (f64, f64, f64) {
    let log_ratio = math::ln(oil.reference_viscosity) + ROELANDS_LOG_OFFSET;
    let pressure_index = oil.pressure_viscosity_coefficient * ROELANDS_PRESSURE / log_ratio;
    let temperature_index =
        oil.temperature_viscosity_coefficient * (oil.reference_temperature - ROELANDS_TEMPERATURE) / log_ratio;
    let temperature_term =
        math::powf((t - ROELANDS_TEMPERATURE) / (oil.reference_temperature - ROELANDS_TEMPERATURE), -temperature_index);
    (log_ratio, pressure_index, temperature_term)
}

/// Roelands viscosity (Pa s) at temperature `t` (K) and gauge pressure `p` (Pa), Eqs. 2-4:
/// `eta = eta0 exp((ln eta0 + 9.67)(((T - 138)/(T0 - 138))^(-S0) (1 + p/1.96e8)^Z - 1))`.
pub fn roelands_viscosity(oil: &OilParameters, t: f64, p: f64) -> f64 {
    let (log_ratio, pressure_index, temperature_term) = roelands_terms(oil, t);
    let pressure_term = math::powf(1.0 + p.max(0.0) / ROELANDS_PRESSURE, pressure_index);
    oil.reference_viscosity * math::exp(log_ratio * (temperature_term * pressure_term - 1.0))
}

/// `d ln(eta) / dp` of Roelands' law at temperature `t` and zero gauge pressure (1/Pa):
/// `(ln eta0 + 9.67) ((T - 138)/(T0 - 138))^(-S0) Z / 1.96e8`. The film uses
/// `eta(T, p) = eta(T, 0) exp(coefficient p)`: for film pressures up to 100 bar it is within
/// 0.13 % of Roelands ((1 + p/1.96e8)^Z to first order), one exponential instead of two powers.
pub fn roelands_pressure_coefficient(oil: &OilParameters, t: f64) -> f64 {
    let (log_ratio, pressure_index, temperature_term) = roelands_terms(oil, t);
    log_ratio * temperature_term * pressure_index / ROELANDS_PRESSURE
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::parameters::ModelParameters;

    #[test]
    fn roelands_returns_reference_viscosity_at_reference_point() {
        let oil = ModelParameters::default().oil;
        let eta = roelands_viscosity(&oil, oil.reference_temperature, 0.0);
        assert!((eta - oil.reference_viscosity).abs() < 1e-15);
    }

    #[test]
    fn pressure_coefficient_matches_roelands_at_film_pressures() {
        let oil = ModelParameters::default().oil;
        let coefficient = roelands_pressure_coefficient(&oil, 430.0);
        for p in [1e6, 5e6, 1e7] {
            let exact = roelands_viscosity(&oil, 430.0, p);
            let approximate = roelands_viscosity(&oil, 430.0, 0.0) * math::exp(coefficient * p);
            assert!((approximate / exact - 1.0).abs() < 1.5e-3, "{p}: {approximate} vs {exact}");
        }
        // At the reference temperature it is alpha0, by construction of Z.
        let at_reference = roelands_pressure_coefficient(&oil, oil.reference_temperature);
        assert!((at_reference - oil.pressure_viscosity_coefficient).abs() < 1e-12 * 1e8);
    }

    #[test]
    fn roelands_gives_sae_15w40_at_100_c() {
        // SAE J300: 15W-40 kinematic viscosity 12.5-16.3 cSt at 100 C; 11.9 mPa s target.
        let oil = ModelParameters::default().oil;
        let eta = roelands_viscosity(&oil, 373.15, 0.0);
        assert!((eta - 0.0119).abs() < 0.05 * 0.0119, "{eta}");
    }

    #[test]
    fn roelands_pressure_term_approaches_barus_at_low_pressure() {
        // d ln(eta)/dp at p = 0 equals alpha0 at T0 (Roelands' Z is defined so).
        let oil = ModelParameters::default().oil;
        let t = oil.reference_temperature;
        let dp = 1e5;
        let slope = (math::ln(roelands_viscosity(&oil, t, dp)) - math::ln(roelands_viscosity(&oil, t, 0.0))) / dp;
        assert!((slope - oil.pressure_viscosity_coefficient).abs() < 1e-3 * oil.pressure_viscosity_coefficient);
    }
}
