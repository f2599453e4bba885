//! Gas pressure on a ring's flanks that follows the ring's attitude (MODEL.md 2.5): the
//! pressure field across each flank set by the gaps at its two ends, and the overhang of
//! the ring beyond the piston land.
//!
//! Each flank runs radially from the ring's inner edge (`r = 0`, the groove back, at the
//! groove pressure `p_in`) to its outer edge (`r = a`, the land, at the land pressure
//! `p_out`). Only the part `0 <= r <= L` faces the groove's flank: the outer `a - L` (the
//! radial land clearance) overhangs the piston land and sees the land pressure whatever the
//! ring does. Over the groove part, gas flows through the gap between ring and flank, and
//! the gap varies linearly with `r` (a twisted ring, `h(r) = h_in + (h_out - h_in) r / L`).
//!
//! The pressure field is that of steady laminar flow through that tapered gap: the flow per
//! unit circumference `q ~ h^3 dp/dr` is the same at every radius, so `dp/dr ~ 1/h^3` and
//! `p(r) = p_in + (p_out - p_in) F(r / L)`, `F(u) = int_0^u h^-3 / int_0^1 h^-3`. Where one end
//! of the gap closes (the sealing edge: the contact line of a twisted ring), the whole groove
//! part takes the pressure of the other end, the upstream volume's up to the contact line
//! and the downstream one beyond; a parallel gap gives the linear drop, and with it the
//! classical flat-ring result (groove pressure cancelling from the axial force). The drop is
//! taken linear in `p` (incompressible form) rather than in `p^2` (isothermal gas): it keeps
//! the flat ring the special case MODEL.md 2.5 fixes, at the cost of the mean flank pressure
//! of a flat open gap with a large pressure ratio (`2/3` of the upstream pressure in `p^2`
//! against `1/2` here). Gaps are floored at the flank leak gap (the composite roughness), as
//! for the flank flows.
//!
//! In `t = (h_out - h_in) / (h_out + h_in)`, by hand (with a symbolic check of the series):
//! - mean of `F`: `m0 = int_0^1 F du = (1 + t) / 2 = h_out / (h_in + h_out)`;
//! - first moment about the middle: `d = int_0^1 (u - 1/2) F du
//!   = (1 - t^2) (t - (1 - t^2) artanh t) / (8 t^3) = 1/12 - sum_n t^(2n) / ((2n-1)(2n+1)(2n+3))`.
//!
//! Over the whole flank (the overhang at `p_out`), per unit circumference:
//! `int_0^a p dr = a p_in + (p_out - p_in) (L m0 + a - L)` and
//! `int_0^a p (r - a/2) dr = (p_out - p_in) (L^2 d + L (a - L) (1 - m0) / 2)`.

use super::dual::Scalar;
use crate::math;

/// Below this `|t|` the first moment comes from its series (in closed form it loses
/// `log10(1.5 / t^2)` digits to cancellation, 1.4 here). 0.12 with six terms is 3 % slower
/// over the benchmark: more of the logarithms of the closed form.
const SERIES_BELOW: f64 = 0.25;
/// Terms of the series kept: the first left out is below 1e-17 at `|t| = 0.25`.
const SERIES_TERMS: usize = 12;
/// The series' coefficients `1 / ((2n-1)(2n+1)(2n+3))`, `n = 1..=SERIES_TERMS`.
const SERIES: [f64; SERIES_TERMS] = {
    let mut coefficients = [0.0; SERIES_TERMS];
    let mut n = 0;
    while n < SERIES_TERMS {
        let k = 2.0 * (n + 1) as f64;
        coefficients[n] = 1.0 / ((k - 1.0) * (k + 1.0) * (k + 3.0));
        n += 1;
    }
    coefficients
};
/// Fewer terms for a smaller `|t|`: `(bound, terms)`, the first `terms` of the series below
/// `|t| = bound`. Each bound is where the terms left out (of the value and of the slope)
/// reach what the twelve leave out at `|t| = 0.25` (1.2e-20 and 2.5e-18, a hundredth of
/// an ulp of `d`; checked in the tests): the same accuracy for a third to a half of the
/// work. Most calls come from a free ring's twist Newton at `|t|` of 1e-3 to 0.1.
const SERIES_TIERS: [(f64, usize); 3] = [(0.0126, 4), (0.057, 6), (0.12, 8)];

/// `1/12 - sum_{n <= N} c_n x^n` and its slope `-2 t sum_{n <= N} n c_n x^(n-1)`, by Horner.
#[inline(always)]
fn truncated_series<const N: usize>(t: f64, x: f64) -> (f64, f64) {
    let (mut sum, mut slope) = (0.0, 0.0);
    for n in (0..N).rev() {
        sum = (sum + SERIES[n]) * x;
        slope = slope * x + (n + 1) as f64 * SERIES[n];
    }
    (1.0 / 12.0 - sum, -2.0 * t * slope)
}

/// A flank's radial extent: the ring's radial width `a` and the part of it, from the inner
/// edge, that faces the groove's flank, `L` (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlankSpan {
    pub width: f64,
    pub groove_part: f64,
}

/// Gas load on one flank per unit circumference: `int p dr` (N/m) and its first moment
/// about the middle of the ring's width, `int p (r - a/2) dr` (N), `r` outward.
#[derive(Clone, Copy, Debug)]
pub struct FlankGasLoad<S> {
    pub force: S,
    pub moment: S,
}

/// `m0` and `d` of the tapered gap from its end gaps (both positive). `d` is a law of
/// `t` alone, computed in plain numbers with its slope and carried into `S` by the chain
/// rule: its series in dual numbers was a chain of twelve dependent multiplications of
/// every lane, most of the twist's cost.
#[inline]
pub fn taper_weights<S: Scalar>(gap_inner: S, gap_outer: S) -> (S, S) {
    let t = (gap_outer - gap_inner) / (gap_outer + gap_inner);
    let mean = (t + 1.0) * 0.5;
    let (moment, slope) = first_moment(t.value());
    (mean, S::chain(moment, [t], [slope]))
}

/// `d(t)` and `d'(t)`: below [`SERIES_BELOW`] by the series (value and slope side by
/// side, with the terms of [`SERIES_TIERS`]), above in closed form, `d' = (3 u^2 A - 3 u t + 4 t^2 u A - 2 t^3) / (8 t^4)` with
/// `u = 1 - t^2`, `A = artanh t`.
#[inline]
fn first_moment(t: f64) -> (f64, f64) {
    let x = t * t;
    let magnitude = t.abs();
    if magnitude < SERIES_TIERS[0].0 {
        truncated_series::<{ SERIES_TIERS[0].1 }>(t, x)
    } else if magnitude < SERIES_TIERS[1].0 {
        truncated_series::<{ SERIES_TIERS[1].1 }>(t, x)
    } else if magnitude < SERIES_TIERS[2].0 {
        truncated_series::<{ SERIES_TIERS[2].1 }>(t, x)
    } else if magnitude < SERIES_BELOW {
        truncated_series::<SERIES_TERMS>(t, x)
    } else {
        let u = 1.0 - x;
        let artanh = 0.5 * math::ln((1.0 + t) / (1.0 - t));
        let t3 = x * t;
        let value = u * (t - u * artanh) / (8.0 * t3);
        let slope = (3.0 * u * u * artanh - 3.0 * u * t + 4.0 * x * u * artanh - 2.0 * t3) / (8.0 * t3 * t);
        (value, slope)
    }
}

/// The gas load on a flank with `inner` (Pa) at its inner edge and `outer` at its outer
/// edge, whose gap is `gap_inner` at the inner edge and `gap_outer` at the end of the groove
/// part (m, each at least the leak gap `floor`).
#[inline]
pub fn flank_gas_load<S: Scalar>(
    inner: S,
    outer: S,
    (gap_inner, gap_outer): (S, S),
    floor: f64,
    span: &FlankSpan,
) -> FlankGasLoad<S> {
    let (a, l) = (span.width, span.groove_part);
    let (mean, moment) = taper_weights(gap_inner.at_least(floor), gap_outer.at_least(floor));
    let rise = outer - inner;
    FlankGasLoad {
        force: inner * a + rise * (mean * l + (a - l)),
        moment: rise * (moment * (l * l) + (S::constant(1.0) - mean) * (0.5 * l * (a - l))),
    }
}

/// The force `int p dr` of [`flank_gas_load`] alone (N/m): the mean of the drop,
/// `h_out / (h_in + h_out)`, needs no first moment.
#[inline]
pub fn flank_gas_force<S: Scalar>(
    inner: S,
    outer: S,
    (gap_inner, gap_outer): (S, S),
    floor: f64,
    span: &FlankSpan,
) -> S {
    let (a, l) = (span.width, span.groove_part);
    let (h_in, h_out) = (gap_inner.at_least(floor), gap_outer.at_least(floor));
    let t = (h_out - h_in) / (h_out + h_in);
    let mean = (t + 1.0) * 0.5;
    inner * a + (outer - inner) * (mean * l + (a - l))
}

/// The first moment `int p (r - a/2) dr` of [`flank_gas_load`] in plain numbers with its
/// slope by the twist, for the twist's Newton: the gaps at the ends are `gap + by_twist psi`
/// (each floored, with no slope below the floor), and `rise = p_out - p_in`.
#[inline]
pub fn flank_gas_moment_and_slope(
    rise: f64,
    (gap_inner, inner_by_twist): (f64, f64),
    (gap_outer, outer_by_twist): (f64, f64),
    floor: f64,
    span: &FlankSpan,
) -> (f64, f64) {
    let (h_in, dh_in) = if gap_inner >= floor { (gap_inner, inner_by_twist) } else { (floor, 0.0) };
    let (h_out, dh_out) = if gap_outer >= floor { (gap_outer, outer_by_twist) } else { (floor, 0.0) };
    let sum = h_out + h_in;
    let t = (h_out - h_in) / sum;
    let t_slope = 2.0 * (dh_out * h_in - h_out * dh_in) / (sum * sum);
    let (d, d_slope) = first_moment(t);
    let (a, l) = (span.width, span.groove_part);
    // 1 - m0 = (1 - t) / 2.
    let overhang = 0.25 * l * (a - l);
    (rise * (d * (l * l) + (1.0 - t) * overhang), rise * (d_slope * (l * l) - overhang) * t_slope)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::dual::Dual;

    /// The pressure field by quadrature of `dp/dr ~ 1/h^3` (midpoint rule on `n` cells), and
    /// its integrals over the flank.
    fn integrate(inner: f64, outer: f64, (h_in, h_out): (f64, f64), span: &FlankSpan, n: usize) -> (f64, f64) {
        let (a, l) = (span.width, span.groove_part);
        let h = |r: f64| h_in + (h_out - h_in) * r / l;
        let dr = l / n as f64;
        let resistance: Vec<f64> = (0..n).map(|k| dr / h((k as f64 + 0.5) * dr).powi(3)).collect();
        let total: f64 = resistance.iter().sum();
        let (mut force, mut moment, mut behind) = (0.0, 0.0, 0.0);
        for (k, cell) in resistance.iter().enumerate() {
            // Pressure at the cell's middle: half the cell's own resistance behind it.
            let p = inner + (outer - inner) * (behind + 0.5 * cell) / total;
            behind += cell;
            let r = (k as f64 + 0.5) * dr;
            force += p * dr;
            moment += p * (r - 0.5 * a) * dr;
        }
        // The overhang, at the outer pressure.
        force += outer * (a - l);
        moment += outer * 0.5 * ((a - 0.5 * a).powi(2) - (l - 0.5 * a).powi(2));
        (force, moment)
    }

    const SPAN: FlankSpan = FlankSpan { width: 3.2e-3, groove_part: 2.9e-3 };

    #[test]
    fn flat_flank_without_overhang_is_the_linear_drop() {
        let span = FlankSpan { width: 3.2e-3, groove_part: 3.2e-3 };
        let load = flank_gas_load(65e5, 3e5, (2e-6, 2e-6), 1e-6, &span);
        // Mean of the two pressures; first moment (p_out - p_in) a^2 / 12.
        assert!((load.force / 3.2e-3 - 34e5).abs() < 1e-6, "{}", load.force);
        let moment = (3e5 - 65e5) * 3.2e-3f64.powi(2) / 12.0;
        assert!((load.moment - moment).abs() < 1e-12 * moment.abs(), "{} {moment}", load.moment);
    }

    #[test]
    fn flat_twisted_out_and_twisted_in_flanks_match_the_integrated_field() {
        // A parallel gap, one closing towards the outer edge (the sealing edge at the land:
        // a positively twisted ring on its lower flank) and one closing towards the groove.
        for gaps in [(3e-6, 3e-6), (12e-6, 1.5e-6), (1.5e-6, 12e-6), (30e-6, 1e-6), (5e-6, 5.4e-6)] {
            let load = flank_gas_load(65e5, 3e5, gaps, 1e-6, &SPAN);
            let (force, moment) = integrate(65e5, 3e5, gaps, &SPAN, 200_000);
            assert!((load.force - force).abs() < 1e-7 * force.abs(), "{gaps:?}: {} vs {force}", load.force);
            assert!((load.moment - moment).abs() < 1e-6 * moment.abs(), "{gaps:?}: {} vs {moment}", load.moment);
        }
    }

    #[test]
    fn a_sealed_edge_puts_the_other_ends_pressure_on_the_groove_part() {
        // Sealed at the outer end (gap 1 um against 60 um): the groove part at the inner
        // pressure but for a sliver; sealed at the inner end: at the outer pressure.
        let (inner, outer) = (65e5, 3e5);
        // Each within 2 % of the drop across the groove part (1/61 of it, by hand).
        let drop = (inner - outer) * SPAN.groove_part;
        let sealed_out = flank_gas_load(inner, outer, (60e-6, 1e-6), 1e-6, &SPAN);
        let inner_held = inner * SPAN.groove_part + outer * (SPAN.width - SPAN.groove_part);
        assert!((inner_held - sealed_out.force) / drop < 0.02, "{}", sealed_out.force);
        let sealed_in = flank_gas_load(inner, outer, (1e-6, 60e-6), 1e-6, &SPAN);
        assert!((sealed_in.force - outer * SPAN.width) / drop < 0.02, "{}", sealed_in.force);
        // Gaps below the floor are the floor.
        let floored = flank_gas_load(inner, outer, (-3e-6, 0.2e-6), 1e-6, &SPAN);
        let flat = flank_gas_load(inner, outer, (1e-6, 1e-6), 1e-6, &SPAN);
        assert_eq!((floored.force, floored.moment), (flat.force, flat.moment));
    }

    #[test]
    fn the_force_alone_is_the_loads_force() {
        for gaps in [(3e-6, 3e-6), (12e-6, 1.5e-6), (0.5e-6, 20e-6)] {
            let load = flank_gas_load(65e5, 3e5, gaps, 1e-6, &SPAN);
            assert_eq!(flank_gas_force(65e5, 3e5, gaps, 1e-6, &SPAN), load.force);
        }
    }

    #[test]
    fn the_plain_moment_and_its_slope_are_the_dual_ones() {
        // Ends at 2 + 1.6 psi and 2 - 1.3 psi um: from flat through past the floor.
        for psi in [0.0, 3e-4, -5e-4, 1.2e-3, -2e-3] {
            let twist = Dual::<1>::variable(psi, 0);
            let (inner, outer) = (twist * 1.6e-3 + 2e-6, twist * -1.3e-3 + 2e-6);
            let load = flank_gas_load(Dual::constant(65e5), Dual::constant(3e5), (inner, outer), 1e-6, &SPAN);
            let (moment, slope) =
                flank_gas_moment_and_slope(3e5 - 65e5, (inner.value, 1.6e-3), (outer.value, -1.3e-3), 1e-6, &SPAN);
            assert!((moment - load.moment.value).abs() <= 1e-13 * load.moment.value.abs(), "{psi}: {moment}");
            assert!((slope - load.moment.gradient[0]).abs() <= 1e-10 * slope.abs().max(1.0), "{psi}: {slope}");
        }
    }

    #[test]
    fn series_and_closed_form_of_the_first_moment_agree_where_they_meet() {
        for t in [SERIES_BELOW * (1.0 - 1e-9), SERIES_BELOW, -SERIES_BELOW] {
            let (h_in, h_out) = (1.0 - t, 1.0 + t);
            let series = {
                let mut sum = 0.0;
                for n in 1..=SERIES_TERMS {
                    let k = 2.0 * n as f64;
                    sum += t.powi(2 * n as i32) / ((k - 1.0) * (k + 1.0) * (k + 3.0));
                }
                1.0 / 12.0 - sum
            };
            let artanh = 0.5 * crate::math::ln((1.0 + t) / (1.0 - t));
            let closed = (1.0 - t * t) * (t - (1.0 - t * t) * artanh) / (8.0 * t * t * t);
            assert!((series - closed).abs() < 1e-14, "{t}: {series} {closed}");
            let (_, d) = taper_weights(h_in, h_out);
            // The slope against a central difference of the value.
            let step = 1e-7;
            let numeric = (first_moment(t + step).0 - first_moment(t - step).0) / (2.0 * step);
            assert!((first_moment(t).1 - numeric).abs() < 1e-7, "{t}: {} vs {numeric}", first_moment(t).1);
            assert!((d - closed).abs() < 1e-14, "{t}: {d} {closed}");
        }
    }

    #[test]
    fn each_series_tier_leaves_out_no_more_than_the_twelve_terms_at_the_edge() {
        // What the terms past `terms` add at `|t| = bound`, to the value and to the slope's sum.
        let left_out = |bound: f64, terms: usize| {
            let x = bound * bound;
            let (mut value, mut slope) = (0.0, 0.0);
            for n in terms + 1..=60 {
                let k = 2.0 * n as f64;
                let c = 1.0 / ((k - 1.0) * (k + 1.0) * (k + 3.0));
                value += c * x.powi(n as i32);
                slope += n as f64 * c * x.powi(n as i32 - 1);
            }
            (value, slope)
        };
        let (value_edge, slope_edge) = left_out(SERIES_BELOW, SERIES_TERMS);
        assert!(value_edge < 1.2e-20 && slope_edge < 2.5e-18, "{value_edge:e} {slope_edge:e}");
        for (bound, terms) in SERIES_TIERS {
            let (value, slope) = left_out(bound, terms);
            assert!(value <= value_edge && slope <= slope_edge, "{bound} {terms}: {value:e} {slope:e}");
        }
        // And the tiers agree with all twelve terms to rounding, across the series' range.
        for k in 0..2000 {
            let t = SERIES_BELOW * k as f64 / 2000.0 * if k % 2 == 0 { 1.0 } else { -1.0 };
            let (value, slope) = first_moment(t);
            let (full_value, full_slope) = truncated_series::<SERIES_TERMS>(t, t * t);
            assert!((value - full_value).abs() <= 2.0 * f64::EPSILON * full_value, "{t}: {value} {full_value}");
            assert!((slope - full_slope).abs() <= 4.0 * f64::EPSILON * full_slope.abs(), "{t}: {slope} {full_slope}");
        }
    }

    #[test]
    fn derivatives_by_the_gaps_and_pressures_match_finite_differences() {
        for gaps in [(3e-6, 3.1e-6), (12e-6, 1.5e-6), (2e-6, 25e-6)] {
            let inner = Dual::<4>::variable(65e5, 0);
            let outer = Dual::<4>::variable(3e5, 1);
            let (h_in, h_out) = (Dual::<4>::variable(gaps.0, 2), Dual::<4>::variable(gaps.1, 3));
            let load = flank_gas_load(inner, outer, (h_in, h_out), 1e-6, &SPAN);
            let plain = |x: [f64; 4]| {
                let l = flank_gas_load(x[0], x[1], (x[2], x[3]), 1e-6, &SPAN);
                [l.force, l.moment]
            };
            let x = [65e5, 3e5, gaps.0, gaps.1];
            for k in 0..4 {
                let step = 1e-6 * x[k];
                let (mut up, mut down) = (x, x);
                up[k] += step;
                down[k] -= step;
                let (fu, fd) = (plain(up), plain(down));
                let numeric = [(fu[0] - fd[0]) / (2.0 * step), (fu[1] - fd[1]) / (2.0 * step)];
                for (exact, numeric, what) in
                    [(load.force.gradient[k], numeric[0], "force"), (load.moment.gradient[k], numeric[1], "moment")]
                {
                    assert!(
                        (exact - numeric).abs() <= 1e-5 * numeric.abs() + 1e-9,
                        "{gaps:?} d{what}/dx{k}: {exact} vs {numeric}"
                    );
                }
            }
        }
    }
}
