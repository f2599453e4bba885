//! Gas properties and the three flow laws of the gas network (MODEL.md 2.3, 2.4; paper
//! Eqs. 33-37). Mass flows are signed: positive from the first pressure's side to the
//! second's. All pressures absolute (Pa).

use crate::math;
use crate::model::dual::Scalar;

/// Sutherland's law (paper Eq. 34): dynamic viscosity (Pa s) at temperature `t` (K).
pub fn sutherland_viscosity(t: f64, mu0: f64, t0: f64, sutherland_constant: f64) -> f64 {
    mu0 * (t0 + sutherland_constant) / (t + sutherland_constant) * math::powf(t / t0, 1.5)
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
    inverse_gamma: f64,
    /// `psi` tabulated in `s = sqrt(1 - r)`, where it is smooth (in `r` its slope is
    /// unbounded at 1): the cubic Hermite interpolant of value and `d psi / d s` at uniform
    /// knots, stored per interval as polynomial coefficients in the local coordinate.
    /// Replaces a `powf` per orifice in the right-hand side.
    table: [[f64; 4]; TABLE_KNOTS - 1],
    table_start: f64,
    table_inverse_spacing: f64,
    /// Below this relative pressure difference the flow is blended to a linear law.
    linear_band: f64,
    linear_band_factor: f64,
    /// `max over r of (1 - r^2) / (Cd(r) psi(r))`, with 1 % margin: bounds the ratio of the
    /// laminar flank law to its orifice cap, so the cap is evaluated only where it can bind.
    laminar_to_orifice_bound: f64,
}

/// Knots of the subsonic table: 64 intervals keep the interpolation error below 1e-8 of
/// `psi` (tested; far below the solver tolerance), in 1 KiB.
const TABLE_KNOTS: usize = 65;

impl OrificeLaw {
    /// Pressure difference, relative to the upstream pressure, below which the flow becomes
    /// linear in the difference. At 1 bar that is 100 Pa; it keeps `d mdot / d p` finite.
    pub const LINEAR_BAND: f64 = 1e-3;

    pub fn new(gas_constant: f64, temperature: f64, gamma: f64) -> Self {
        let critical_ratio = math::powf(2.0 / (gamma + 1.0), gamma / (gamma - 1.0));
        let choked_factor = gamma.sqrt() * math::powf(2.0 / (gamma + 1.0), (gamma + 1.0) / (2.0 * (gamma - 1.0)));
        let mut law = Self {
            inverse_sqrt_rt: 1.0 / (gas_constant * temperature).sqrt(),
            critical_ratio,
            choked_factor,
            coefficient: 2.0 * gamma / (gamma - 1.0),
            exponent_low: 2.0 / gamma,
            exponent_high: (gamma + 1.0) / gamma,
            inverse_gamma: 1.0 / gamma,
            linear_band: Self::LINEAR_BAND,
            linear_band_factor: 0.0,
            laminar_to_orifice_bound: 0.0,
            table: [[0.0; 4]; TABLE_KNOTS - 1],
            table_start: 0.0,
            table_inverse_spacing: 0.0,
        };
        law.linear_band_factor = law.subsonic_factor_exact(1.0 - law.linear_band) / law.linear_band;
        let start = Self::LINEAR_BAND.sqrt();
        let end = (1.0 - critical_ratio).sqrt();
        let spacing = (end - start) / (TABLE_KNOTS - 1) as f64;
        let knots: [(f64, f64); TABLE_KNOTS] = std::array::from_fn(|k| {
            let s = start + k as f64 * spacing;
            let (psi, slope_in_ratio) = law.subsonic_factor_and_slope_exact(1.0 - s * s);
            (psi, slope_in_ratio * (-2.0 * s) * spacing)
        });
        for k in 0..TABLE_KNOTS - 1 {
            // Hermite data (y0, m0), (y1, m1) on t in [0, 1] as y0 + m0 t + c2 t^2 + c3 t^3.
            let (y0, m0) = knots[k];
            let (y1, m1) = knots[k + 1];
            law.table[k] = [y0, m0, 3.0 * (y1 - y0) - 2.0 * m0 - m1, 2.0 * (y0 - y1) + m0 + m1];
        }
        law.table_start = start;
        law.table_inverse_spacing = 1.0 / spacing;
        let mut bound: f64 = 0.0;
        for k in 0..=20_000 {
            let ratio = k as f64 / 20_000.0;
            let discharge = 0.85 - 0.25 * ratio * ratio;
            let factor = law.flow_factor(ratio);
            if factor > 0.0 {
                bound = bound.max((1.0 - ratio * ratio) / (discharge * factor));
            } else {
                // r = 1: the linear band's limit, (1 - r^2) / (Cd L (1 - r)) -> 2 / (0.6 L).
                bound = bound.max(2.0 / (0.6 * law.linear_band_factor));
            }
        }
        law.laminar_to_orifice_bound = 1.01 * bound;
        law
    }

    /// Take the law to gas at another temperature (K): only `1 / sqrt(R T)` depends on it,
    /// the tables and bounds on `gamma` alone, so a changing land temperature costs no rebuild.
    pub fn set_temperature(&mut self, gas_constant: f64, temperature: f64) {
        self.inverse_sqrt_rt = 1.0 / (gas_constant * temperature).sqrt();
    }

    /// Subsonic compressibility factor `psi(r)` for `r_crit < r <= 1`, closed form.
    fn subsonic_factor_exact(&self, ratio: f64) -> f64 {
        self.subsonic_factor_and_slope_exact(ratio).0
    }

    /// `psi(r)` and `d psi / d r`, closed form:
    /// `psi = sqrt(2 gamma/(gamma-1) (r^(2/gamma) - r^((gamma+1)/gamma)))`.
    fn subsonic_factor_and_slope_exact(&self, ratio: f64) -> (f64, f64) {
        // r^(2/gamma) - r^((gamma+1)/gamma) = q^2 - r q with q = r^(1/gamma): one power.
        let root = math::powf(ratio, self.inverse_gamma);
        let low = root * root;
        let high = ratio * root;
        let psi = (self.coefficient * (low - high).max(0.0)).sqrt();
        let slope = self.coefficient * (self.exponent_low * low - self.exponent_high * high) / (ratio * 2.0 * psi);
        (psi, slope)
    }

    /// Table interval and local coordinate of ratio `r`, with `s = sqrt(1 - r)`.
    #[inline]
    fn table_position(&self, ratio: f64) -> (usize, f64, f64) {
        let s = (1.0 - ratio).sqrt();
        let position = ((s - self.table_start) * self.table_inverse_spacing).max(0.0);
        let index = (position as usize).min(TABLE_KNOTS - 2);
        (index, position - index as f64, s)
    }

    /// `psi(r)` in the subsonic range outside the linear band, from the table.
    #[inline]
    fn subsonic_factor(&self, ratio: f64) -> f64 {
        let (index, t, _) = self.table_position(ratio);
        let [c0, c1, c2, c3] = self.table[index];
        ((c3 * t + c2) * t + c1) * t + c0
    }

    /// `psi(r)` and `d psi / d r` in the subsonic range outside the linear band, from the
    /// table.
    fn subsonic_factor_and_slope(&self, ratio: f64) -> (f64, f64) {
        let (index, t, s) = self.table_position(ratio);
        let [c0, c1, c2, c3] = self.table[index];
        let value = ((c3 * t + c2) * t + c1) * t + c0;
        let slope_in_t = (3.0 * c3 * t + 2.0 * c2) * t + c1;
        (value, slope_in_t * self.table_inverse_spacing / (-2.0 * s))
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
    /// `Cd = 0.85 - 0.25 r^2` (Eq. 37); reverse flow swaps up and down. On [`Dual`]s, the
    /// partial derivatives are those of [`Self::mass_flow_with_derivatives`].
    ///
    /// [`Dual`]: crate::model::dual::Dual
    #[inline]
    pub fn mass_flow<S: Scalar>(&self, p_first: S, p_second: S, area: f64) -> S {
        if S::DERIVATIVES {
            let [flow, by_first, by_second, _] =
                self.mass_flow_with_derivatives(p_first.value(), p_second.value(), area);
            S::chain(flow, [p_first, p_second], [by_first, by_second])
        } else {
            S::constant(self.mass_flow_value(p_first.value(), p_second.value(), area))
        }
    }

    fn mass_flow_value(&self, p_first: f64, p_second: f64, area: f64) -> f64 {
        let (upstream, downstream, sign) =
            if p_first >= p_second { (p_first, p_second, 1.0) } else { (p_second, p_first, -1.0) };
        if upstream <= 0.0 {
            return 0.0;
        }
        let ratio = downstream / upstream;
        let discharge = 0.85 - 0.25 * ratio * ratio;
        sign * discharge * area * upstream * self.inverse_sqrt_rt * self.flow_factor(ratio)
    }

    /// `psi(r)` and `d psi / dr`.
    fn flow_factor_with_slope(&self, ratio: f64) -> (f64, f64) {
        if ratio <= self.critical_ratio {
            (self.choked_factor, 0.0)
        } else if 1.0 - ratio < self.linear_band {
            (self.linear_band_factor * (1.0 - ratio), -self.linear_band_factor)
        } else {
            self.subsonic_factor_and_slope(ratio)
        }
    }

    /// [`Self::mass_flow`] and its partial derivatives
    /// `(mdot, d/dp_first, d/dp_second, d/darea)`; the flow is computed as `mass_flow`
    /// computes it, bit for bit.
    pub fn mass_flow_with_derivatives(&self, p_first: f64, p_second: f64, area: f64) -> [f64; 4] {
        let forward = p_first >= p_second;
        let (upstream, downstream, sign) = if forward { (p_first, p_second, 1.0) } else { (p_second, p_first, -1.0) };
        if upstream <= 0.0 {
            return [0.0; 4];
        }
        let ratio = downstream / upstream;
        let discharge = 0.85 - 0.25 * ratio * ratio;
        let (psi, psi_slope) = self.flow_factor_with_slope(ratio);
        let flow = sign * discharge * area * upstream * self.inverse_sqrt_rt * psi;
        // g(r) = Cd(r) psi(r) and dg/dr.
        let g = discharge * psi;
        let slope = -0.5 * ratio * psi + discharge * psi_slope;
        let scale = area * self.inverse_sqrt_rt;
        let d_upstream = scale * (g - ratio * slope);
        let d_downstream = scale * slope;
        let d_area = upstream * g * self.inverse_sqrt_rt;
        if forward {
            [flow, d_upstream, d_downstream, d_area]
        } else {
            [flow, -d_downstream, -d_upstream, -d_area]
        }
    }

    /// Whether the laminar flank law at `gap` with upstream pressure `upstream` is certainly
    /// below its orifice cap, so the cap need not be evaluated.
    pub fn laminar_certainly_below_cap(
        &self,
        upstream: f64,
        gap: f64,
        circumference: f64,
        laminar_coefficient: f64,
    ) -> bool {
        laminar_coefficient * gap * gap * upstream * self.laminar_to_orifice_bound
            < circumference * self.inverse_sqrt_rt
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

/// The part of a flank gap `gap` that gas passes (m): what the flank's oil layer `layer`
/// leaves of it, at least the leak gap `leak` (the composite flank roughness, through
/// which a seated ring still leaks). Issue 13 item 2: oil and gas share the gap, the oil
/// on the flanks (MODEL.md 2.5's layer, the one whose squeeze film holds a ring that
/// closes on its flank). A layer of 0 gives `max(gap, leak)`, bit for bit the gap without
/// oil. The choice: the oil stays where it is while gas passes it (no oil is blown out of
/// the gap), and it does not hold a flank that separates from it (no suction), which is
/// why `oil.flank_layer_seals` is off by default.
#[inline]
pub fn flank_gas_gap<S: Scalar>(gap: S, layer: f64, leak: f64) -> S {
    (gap - layer).at_least(leak)
}

/// Flank flow: laminar, capped by the orifice flow of the same area `pi D h` where the
/// laminar law would exceed it (large gaps, where laminar flow stops holding). On
/// [`Dual`]s, the partial derivatives are those of [`flank_flow_with_derivatives`].
///
/// [`Dual`]: crate::model::dual::Dual
#[inline]
pub fn flank_flow<S: Scalar>(
    p_first: S,
    p_second: S,
    gap: S,
    circumference: f64,
    laminar_coefficient: f64,
    orifice: &OrificeLaw,
) -> S {
    let (first, second, h) = (p_first.value(), p_second.value(), gap.value());
    if S::DERIVATIVES {
        let [flow, by_first, by_second, by_gap] =
            flank_flow_with_derivatives(first, second, h, circumference, laminar_coefficient, orifice);
        return S::chain(flow, [p_first, p_second, gap], [by_first, by_second, by_gap]);
    }
    let laminar = laminar_flank_flow(first, second, h, laminar_coefficient);
    if orifice.laminar_certainly_below_cap(first.max(second), h, circumference, laminar_coefficient) {
        return S::constant(laminar);
    }
    let inertial = orifice.mass_flow_value(first, second, circumference * h);
    S::constant(if laminar.abs() <= inertial.abs() { laminar } else { inertial })
}

/// [`flank_flow`] and its partial derivatives `(mdot, d/dp_first, d/dp_second, d/dgap)`;
/// the flow is computed as `flank_flow` computes it, bit for bit.
pub fn flank_flow_with_derivatives(
    p_first: f64,
    p_second: f64,
    gap: f64,
    circumference: f64,
    laminar_coefficient: f64,
    orifice: &OrificeLaw,
) -> [f64; 4] {
    let cube = laminar_coefficient * gap * gap * gap;
    let laminar = cube * (p_first * p_first - p_second * p_second);
    let laminar_partials = [laminar, 2.0 * cube * p_first, -2.0 * cube * p_second, 3.0 * laminar / gap];
    if orifice.laminar_certainly_below_cap(p_first.max(p_second), gap, circumference, laminar_coefficient) {
        return laminar_partials;
    }
    let inertial = orifice.mass_flow_with_derivatives(p_first, p_second, circumference * gap);
    if laminar.abs() <= inertial[0].abs() {
        laminar_partials
    } else {
        [inertial[0], inertial[1], inertial[2], inertial[3] * circumference]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::dual::Dual;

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
        let psi_star = 1.33f64.sqrt() * math::powf(2.0f64 / 2.33, 2.33 / 0.66);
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

    fn central_difference(f: impl Fn(f64) -> f64, x: f64) -> f64 {
        let step = 1e-6 * x.abs().max(1e-9);
        (f(x + step) - f(x - step)) / (2.0 * step)
    }

    #[test]
    fn tabulated_psi_matches_closed_form() {
        for gamma in [1.25, 1.33, 1.4] {
            let law = OrificeLaw::new(287.0, 470.0, gamma);
            let mut worst: f64 = 0.0;
            let mut worst_slope: f64 = 0.0;
            for k in 0..=10_000 {
                let ratio =
                    law.critical_ratio + (1.0 - OrificeLaw::LINEAR_BAND - law.critical_ratio) * k as f64 / 10_000.0;
                let (exact, exact_slope) = law.subsonic_factor_and_slope_exact(ratio);
                let (table, table_slope) = law.subsonic_factor_and_slope(ratio);
                worst = worst.max((table - exact).abs() / exact);
                // Relative to 1 + slope: the slope vanishes at the critical ratio.
                worst_slope = worst_slope.max((table_slope - exact_slope).abs() / (1.0 + exact_slope.abs()));
            }
            assert!(worst < 1e-8, "gamma {gamma}: psi error {worst:e}");
            assert!(worst_slope < 1e-6, "gamma {gamma}: slope error {worst_slope:e}");
        }
    }

    #[test]
    fn orifice_derivatives_match_finite_differences() {
        let law = OrificeLaw::new(287.0, 470.0, 1.33);
        // Choked, subsonic, linear band, reverse.
        for (p1, p2) in [(1e6, 1e5), (2e5, 1.5e5), (1.0e5 + 50.0, 1.0e5), (1.2e5, 3e5)] {
            let area = 7.5e-8;
            let [flow, d1, d2, da] = law.mass_flow_with_derivatives(p1, p2, area);
            assert_eq!(flow.to_bits(), law.mass_flow(p1, p2, area).to_bits(), "the values agree bit for bit");
            let fd1 = central_difference(|p| law.mass_flow(p, p2, area), p1);
            let fd2 = central_difference(|p| law.mass_flow(p1, p, area), p2);
            let fda = central_difference(|a| law.mass_flow(p1, p2, a), area);
            for (analytic, numeric) in [(d1, fd1), (d2, fd2), (da, fda)] {
                assert!(
                    (analytic - numeric).abs() < 1e-5 * numeric.abs().max(1e-14),
                    "{p1} {p2}: {analytic} vs {numeric}"
                );
            }
        }
    }

    #[test]
    fn flank_flow_derivatives_match_finite_differences() {
        let law = OrificeLaw::new(287.0, 470.0, 1.33);
        let circumference = std::f64::consts::PI * 0.078;
        let coefficient = circumference / (24.0 * 2.55e-5 * 287.0 * 470.0 * 3.2e-3);
        let flow = |p1: f64, p2: f64, h: f64| flank_flow(p1, p2, h, circumference, coefficient, &law);
        for (p1, p2, h) in [(3e5, 1e5, 5e-6), (3e5, 1e5, 60e-6), (1e5, 4e5, 20e-6), (2e5, 1e5, 0.5e-6)] {
            let [value, d1, d2, dh] = flank_flow_with_derivatives(p1, p2, h, circumference, coefficient, &law);
            assert_eq!(value.to_bits(), flow(p1, p2, h).to_bits(), "the values agree bit for bit");
            let fd1 = central_difference(|p| flow(p, p2, h), p1);
            let fd2 = central_difference(|p| flow(p1, p, h), p2);
            let fdh = central_difference(|x| flow(p1, p2, x), h);
            for (analytic, numeric) in [(d1, fd1), (d2, fd2), (dh, fdh)] {
                assert!(
                    (analytic - numeric).abs() < 1e-5 * numeric.abs().max(1e-14),
                    "{p1} {p2} {h}: {analytic} vs {numeric}"
                );
            }
        }
    }

    #[test]
    fn skipping_the_orifice_cap_never_changes_the_flank_flow() {
        let law = OrificeLaw::new(287.0, 470.0, 1.33);
        let circumference = std::f64::consts::PI * 0.078;
        let coefficient = circumference / (24.0 * 2.55e-5 * 287.0 * 470.0 * 3.2e-3);
        let mut skipped = 0;
        for gap_step in 1..=80 {
            let gap = gap_step as f64 * 1e-6;
            for p1_step in 1..=40 {
                for ratio_step in 0..=50 {
                    let p1 = p1_step as f64 * 2e5;
                    let p2 = p1 * ratio_step as f64 / 50.0;
                    let laminar = laminar_flank_flow(p1, p2, gap, coefficient);
                    let full = laminar.min(law.mass_flow(p1, p2, circumference * gap));
                    if law.laminar_certainly_below_cap(p1, gap, circumference, coefficient) {
                        skipped += 1;
                        assert!(laminar <= full * (1.0 + 1e-12), "gap {gap} p1 {p1} p2 {p2}");
                    }
                    assert_eq!(flank_flow(p1, p2, gap, circumference, coefficient, &law), full);
                }
            }
        }
        assert!(skipped > 10_000, "the shortcut should apply at small gaps: {skipped}");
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
    fn gas_passes_what_the_flank_oil_layer_leaves_at_three_fillings() {
        // Ring 1's flank (78 mm bore, 2.9 mm of it in the groove), air at 470 K with
        // mu = 2.55e-5 Pa s, 3 bar to 1 bar, a 5 um oil layer, a 1 um leak gap. By hand,
        // mdot = pi D h^3 (p1^2 - p2^2) / (24 mu R T L) with h the gas's part of the gap:
        // pi D / (24 mu R T L) = 0.24504 m / 0.23940 = 1.0236 kg/(s m^3 Pa^2), and
        // p1^2 - p2^2 = 8e10 Pa^2:
        // - gap 3 um, inside the layer: filled, the gas passes the 1 um leak gap,
        //   1.0236 x 1e-18 x 8e10 = 8.189e-8 kg/s, (1/3)^3 of the gap without oil;
        // - gap 8 um, partly filled: 3 um, 27 x 8.189e-8 = 2.211e-6 kg/s;
        // - gap 30 um, the layer a sixth of it: 25 um, 15625 x 8.189e-8 = 1.2795e-3 kg/s,
        //   still below the choked orifice of the same area (0.822 x 6.13e-6 m^2 x 3e5 Pa
        //   / sqrt(287 x 470) x 0.671 = 2.76e-3 kg/s).
        let law = OrificeLaw::new(287.0, 470.0, 1.33);
        let circumference = std::f64::consts::PI * 0.078;
        let coefficient = circumference / (24.0 * 2.55e-5 * 287.0 * 470.0 * 2.9e-3);
        assert!((coefficient - 1.0236).abs() < 1e-4, "{coefficient}");
        let (layer, leak) = (5e-6, 1e-6);
        for (gap, gas_gap, by_hand) in [(3e-6, 1e-6, 8.189e-8), (8e-6, 3e-6, 2.211e-6), (30e-6, 25e-6, 1.2795e-3)] {
            let passed = flank_gas_gap(gap, layer, leak);
            assert!((passed - gas_gap).abs() < 1e-18, "{gap}: {passed}");
            let flow = flank_flow(3e5, 1e5, passed, circumference, coefficient, &law);
            assert!((flow / by_hand - 1.0).abs() < 1e-3, "{gap}: {flow:e} against {by_hand:e}");
            // Laminar at all three: the orifice of the same area would pass more.
            assert!(flow < law.mass_flow(3e5, 1e5, circumference * passed));
        }
        // No layer: the gap itself, floored at the leak gap, bit for bit.
        for gap in [0.2e-6, 3e-6, 30e-6] {
            assert_eq!(flank_gas_gap(gap, 0.0, leak), gap.max(leak));
        }
        // In dual numbers the gas gap follows the gap one for one above the layer and not
        // at all inside it.
        let dual = |gap: f64| flank_gas_gap(Dual::<1>::variable(gap, 0), layer, leak).gradient[0];
        assert_eq!((dual(8e-6), dual(3e-6)), (1.0, 0.0));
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
        assert_eq!(
            flank_flow(3e5, 1e5, 1e-6, circumference, coefficient, &law),
            laminar_flank_flow(3e5, 1e5, 1e-6, coefficient)
        );
        assert!(
            flank_flow(3e5, 1e5, 70e-6, circumference, coefficient, &law)
                < laminar_flank_flow(3e5, 1e5, 70e-6, coefficient)
        );
    }
}
