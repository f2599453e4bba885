//! Gas properties and the three flow laws of the gas network (MODEL.md 2.3, 2.4; paper
//! Eqs. 33-37). Mass flows are signed: positive from the first pressure's side to the
//! second's. All pressures absolute (Pa).

/// Sutherland's law (paper Eq. 34): dynamic viscosity (Pa s) at temperature `t` (K).
pub fn sutherland_viscosity(t: f64, mu0: f64, t0: f64, sutherland_constant: f64) -> f64 {
    mu0 * (t0 + sutherland_constant) / (t + sutherland_constant) * (t / t0).powf(1.5)
}

/// Constants of the compressible orifice law for one gas, precomputed once.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrificeLaw {
    /// `1 / sqrt(R T)` (s/m).
    inverse_sqrt_rt: f64,
    critical_ratio: f64,
    choked_factor: f64,
    coefficient: f64,
    exponent_low: f64,
    exponent_high: f64,
    /// Below this relative pressure difference the flow is blended to a linear law.
    linear_band: f64,
    linear_band_factor: f64,
}

impl OrificeLaw {
    /// Pressure difference, relative to the upstream pressure, below which the flow becomes
    /// linear in the difference. At 1 bar that is 100 Pa; it keeps `d mdot / d p` finite.
    pub const LINEAR_BAND: f64 = 1e-3;

    pub fn new(gas_constant: f64, temperature: f64, gamma: f64) -> Self {
        let critical_ratio = (2.0 / (gamma + 1.0)).powf(gamma / (gamma - 1.0));
        let choked_factor = gamma.sqrt() * (2.0 / (gamma + 1.0)).powf((gamma + 1.0) / (2.0 * (gamma - 1.0)));
        let mut law = Self {
            inverse_sqrt_rt: 1.0 / (gas_constant * temperature).sqrt(),
            critical_ratio,
            choked_factor,
            coefficient: 2.0 * gamma / (gamma - 1.0),
            exponent_low: 2.0 / gamma,
            exponent_high: (gamma + 1.0) / gamma,
            linear_band: Self::LINEAR_BAND,
            linear_band_factor: 0.0,
        };
        law.linear_band_factor = law.subsonic_factor(1.0 - law.linear_band) / law.linear_band;
        law
    }

    /// Subsonic compressibility factor `psi(r)` for `r_crit < r <= 1`.
    fn subsonic_factor(&self, ratio: f64) -> f64 {
        let log = ratio.ln();
        let value = (self.exponent_low * log).exp() - (self.exponent_high * log).exp();
        (self.coefficient * value.max(0.0)).sqrt()
    }

    /// Compressibility factor `psi` at pressure ratio `r = p_down / p_up` in `[0, 1]`:
    /// choked below the critical ratio, linear in `1 - r` inside the linear band.
    pub fn flow_factor(&self, ratio: f64) -> f64 {
        if ratio <= self.critical_ratio {
            self.choked_factor
        } else if 1.0 - ratio < self.linear_band {
            self.linear_band_factor * (1.0 - ratio)
        } else {
            self.subsonic_factor(ratio)
        }
    }

    /// Isentropic orifice flow (kg/s) through `area` (m2) with the discharge coefficient
    /// `Cd = 0.85 - 0.25 r^2` (Eq. 37); reverse flow swaps up and down.
    pub fn mass_flow(&self, p_first: f64, p_second: f64, area: f64) -> f64 {
        let (upstream, downstream, sign) =
            if p_first >= p_second { (p_first, p_second, 1.0) } else { (p_second, p_first, -1.0) };
        if upstream <= 0.0 {
            return 0.0;
        }
        let ratio = downstream / upstream;
        let discharge = 0.85 - 0.25 * ratio * ratio;
        sign * discharge * area * upstream * self.inverse_sqrt_rt * self.flow_factor(ratio)
    }

    /// Choked flow factor `psi*`, exposed for tests.
    pub fn choked_factor(&self) -> f64 {
        self.choked_factor
    }
}

/// Isothermal laminar flow between parallel flank plates (paper Eq. 33, with
/// `A_1 = pi D h`): `mdot = pi D h^3 (p1^2 - p2^2) / (24 mu R T L)` (kg/s).
pub fn laminar_flank_flow(p_first: f64, p_second: f64, gap: f64, laminar_coefficient: f64) -> f64 {
    laminar_coefficient * gap * gap * gap * (p_first * p_first - p_second * p_second)
}

/// Flank flow: laminar, capped by the orifice flow of the same area `pi D h` where the
/// laminar law would exceed it (large gaps, where laminar flow stops holding).
pub fn flank_flow(
    p_first: f64,
    p_second: f64,
    gap: f64,
    circumference: f64,
    laminar_coefficient: f64,
    orifice: &OrificeLaw,
) -> f64 {
    let laminar = laminar_flank_flow(p_first, p_second, gap, laminar_coefficient);
    let inertial = orifice.mass_flow(p_first, p_second, circumference * gap);
    if laminar.abs() <= inertial.abs() {
        laminar
    } else {
        inertial
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sutherland_returns_reference_and_air_at_470_k() {
        assert!((sutherland_viscosity(273.15, 1.716e-5, 273.15, 110.4) - 1.716e-5).abs() < 1e-20);
        // Hand calculation: 1.716e-5 * 383.55 / 580.4 * (470/273.15)^1.5 = 2.55951e-5.
        let mu = sutherland_viscosity(470.0, 1.716e-5, 273.15, 110.4);
        assert!((mu - 2.559_51e-5).abs() < 2e-10, "{mu}");
    }

    #[test]
    fn choked_constant_matches_hand_value() {
        // gamma = 1.4: psi* = sqrt(1.4) (2/2.4)^3 = 0.684731, r* = 0.528282.
        let law = OrificeLaw::new(287.0, 300.0, 1.4);
        assert!((law.choked_factor() - 0.684_731).abs() < 1e-6);
        assert!((law.critical_ratio - 0.528_282).abs() < 1e-6);
        // Continuity at the critical ratio.
        let below = law.flow_factor(law.critical_ratio - 1e-9);
        let above = law.flow_factor(law.critical_ratio + 1e-9);
        assert!((below - above).abs() < 1e-6);
    }

    #[test]
    fn choked_orifice_flow_matches_hand_calculation() {
        // 10 bar into 1 bar, A = 1e-7 m2, R T = 287 * 470: Cd = 0.85 - 0.25 * 0.01 = 0.8475,
        // psi* (gamma 1.33) = sqrt(1.33) (2/2.33)^(2.33/0.66) = 0.67236...
        let law = OrificeLaw::new(287.0, 470.0, 1.33);
        let psi_star = 1.33f64.sqrt() * (2.0f64 / 2.33).powf(2.33 / 0.66);
        let expected = 0.8475 * 1e-7 * 1e6 / (287.0f64 * 470.0).sqrt() * psi_star;
        let flow = law.mass_flow(1e6, 1e5, 1e-7);
        assert!((flow - expected).abs() < 1e-12 * expected.abs().max(1.0), "{flow} vs {expected}");
        assert!((law.mass_flow(1e5, 1e6, 1e-7) + flow).abs() < 1e-20, "reverse flow is antisymmetric");
    }

    #[test]
    fn subsonic_orifice_is_continuous_and_zero_at_equal_pressure() {
        let law = OrificeLaw::new(287.0, 470.0, 1.33);
        assert_eq!(law.mass_flow(2e5, 2e5, 1e-7), 0.0);
        let edge = 1.0 - OrificeLaw::LINEAR_BAND;
        let inside = law.flow_factor(edge + 1e-12);
        let outside = law.flow_factor(edge - 1e-12);
        assert!((inside - outside).abs() < 1e-6 * outside);
        // Incompressible limit: psi ~ sqrt(2 (1 - r)) for r -> 1.
        let r: f64 = 0.99;
        assert!((law.flow_factor(r) - (2.0 * (1.0 - r)).sqrt()).abs() < 0.01 * law.flow_factor(r));
    }

    #[test]
    fn laminar_flank_flow_matches_hand_calculation() {
        // D = 78 mm, h = 10 um, L = 3.2 mm, mu = 2.55e-5, R T = 287 * 470, 3 bar -> 1 bar:
        // pi D h^3 (p1^2 - p2^2) / (24 mu R T L) = 0.245044 * 1e-15 * 8e10 / 0.264169 = 7.4208e-5.
        let circumference = std::f64::consts::PI * 0.078;
        let coefficient = circumference / (24.0 * 2.55e-5 * 287.0 * 470.0 * 3.2e-3);
        let flow = laminar_flank_flow(3e5, 1e5, 10e-6, coefficient);
        assert!((flow - 7.4208e-5).abs() < 2e-9, "{flow}");
        assert_eq!(laminar_flank_flow(2e5, 2e5, 10e-6, coefficient), 0.0);
    }

    #[test]
    fn flank_flow_takes_the_smaller_of_laminar_and_orifice() {
        let law = OrificeLaw::new(287.0, 470.0, 1.33);
        let circumference = std::f64::consts::PI * 0.078;
        let coefficient = circumference / (24.0 * 2.55e-5 * 287.0 * 470.0 * 3.2e-3);
        for gap in [1e-6, 10e-6, 70e-6] {
            let flow = flank_flow(3e5, 1e5, gap, circumference, coefficient, &law);
            let laminar = laminar_flank_flow(3e5, 1e5, gap, coefficient);
            let orifice = law.mass_flow(3e5, 1e5, circumference * gap);
            assert_eq!(flow, laminar.min(orifice));
        }
        // At 1 um laminar governs; at 70 um the orifice cap does.
        assert_eq!(flank_flow(3e5, 1e5, 1e-6, circumference, coefficient, &law), laminar_flank_flow(3e5, 1e5, 1e-6, coefficient));
        assert!(flank_flow(3e5, 1e5, 70e-6, circumference, coefficient, &law) < laminar_flank_flow(3e5, 1e5, 70e-6, coefficient));
    }
}
