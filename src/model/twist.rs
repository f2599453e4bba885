//! Ring twist (MODEL.md 2.6, paper Eqs. 31-32): the torsional stiffness and the moments
//! that twist a ring section; below them, `PackConstants::ring_twist` solves the quasi-static balance
//! `T_t (psi - psi0) = M_gas + M_friction + M_contact` with these and the flank-contact
//! moment of `AsperityContact::flank_integrals`.
//!
//! Sign convention: `psi > 0` turns the inner diameter up and the outer diameter down; a
//! point `(r, z)` of the section (r outward from the centroid, z up) moves by
//! `psi (z, -r)`, so a force `(f_r, f_z)` acting there has the moment `f_r z - f_z r`.

use super::contact::FlankIntegrals;
use super::dual::Scalar;
use super::pack::PackConstants;
use crate::math;

/// Torsional stiffness of a ring per unit circumference (N/rad), Eq. 32:
/// `T_t = b^3 E ln(Do/Di) / (3 (Do + Di))`. `b` is the axial height: a twist `psi` moves a
/// fibre at height `z` radially by `psi z`, so the hoop strains, and the stiffness, grow
/// with `z^2` across the section (for a thin ring this is `E a b^3 / (12 R^2)`).
pub fn twist_stiffness(axial_height: f64, outer_diameter: f64, inner_diameter: f64, modulus: f64) -> f64 {
    axial_height.powi(3) * modulus * math::ln(outer_diameter / inner_diameter)
        / (3.0 * (outer_diameter + inner_diameter))
}

/// Gas moment on a ring section per unit circumference (N m/m) with `p_above` over it and
/// `p_below` under it and the groove pressure behind it, each pressure falling linearly
/// across its face: upper flank from groove (inner edge) to `p_above`, lower flank from
/// groove to `p_below`, running face from `p_above` (top) to `p_below` (bottom).
/// Integrated by hand: flanks `(p_above - p_below) a^2 / 12`, running face
/// `-(p_above - p_below) b^2 / 12`, back face (uniform) nothing; the groove pressure drops
/// out. Positive for `p_above > p_below` on a section wider than high: the outer diameter
/// is pushed down.
pub fn flat_ring_gas_moment(p_above: f64, p_below: f64, radial_width: f64, axial_height: f64) -> f64 {
    (p_above - p_below) * (radial_width * radial_width - axial_height * axial_height) / 12.0
}

/// Quasi-static twist of a ring and the contact over its two tilted flanks.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RingTwist {
    /// Twist `psi` (rad), positive = inner diameter up.
    pub twist: f64,
    /// Greenwood-Tripp contact over the lower and upper flank (per unit circumference).
    pub lower: FlankIntegrals,
    pub upper: FlankIntegrals,
    /// `d residual / d psi` of the moment balance (N/rad per unit circumference).
    pub balance_slope: f64,
    pub iterations: u32,
}

/// Newton iterations allowed from a warm start before falling back to the static twist,
/// and from the static twist.
pub const WARM_START_ITERATIONS: u32 = 8;
pub const COLD_START_ITERATIONS: u32 = 30;

struct NewtonOutcome {
    twist: RingTwist,
    converged: bool,
}

impl PackConstants {
    /// Moment-balance residual of ring `i` at twist `psi`, and the flank contact there.
    pub fn twist_residual(&self, i: usize, lift: f64, twist: f64, external: f64) -> (f64, RingTwist) {
        let ring = &self.rings[i];
        let width = ring.radial_width;
        let lower = self.contact.flank_integrals(lift, -twist, width);
        let upper = self.contact.flank_integrals(ring.groove_clearance - lift, twist, width);
        let elastic = ring.twist_stiffness * (twist - ring.static_twist);
        let residual = elastic - external - (upper.moment - lower.moment);
        let slope = ring.twist_stiffness - lower.moment_by_slope - upper.moment_by_slope;
        (residual, RingTwist { twist, lower, upper, balance_slope: slope, iterations: 0 })
    }

    /// External twisting moment on ring `i` (N m/m): gas and friction.
    #[inline]
    pub fn twist_moment<S: Scalar>(&self, i: usize, above: S, below: S, friction_force: S) -> S {
        let ring = &self.rings[i];
        (above - below) * ring.gas_moment_factor - friction_force * ring.friction_moment_arm
    }

    /// The moment balance's residual of ring `i` with the twist held at `solved` (its root,
    /// with the flank contact there), as a function of the lift, the edge pressures and the
    /// friction: what [`Scalar::implicit`] takes to give the twist's derivatives by them.
    pub fn twist_residual_at<S: Scalar>(
        &self,
        i: usize,
        lift: S,
        (above, below): (S, S),
        friction_force: S,
        solved: &RingTwist,
    ) -> S {
        let ring = &self.rings[i];
        let elastic = ring.twist_stiffness * (solved.twist - ring.static_twist);
        // The contact moment of both flanks: the lower flank's gap is the lift, the upper's
        // the clearance less the lift.
        let (lower, upper) = (&solved.lower, &solved.upper);
        let contact = S::chain(upper.moment - lower.moment, [lift], [-upper.moment_by_gap - lower.moment_by_gap]);
        S::constant(elastic) - self.twist_moment(i, above, below, friction_force) - contact
    }

    /// Quasi-static twist of ring `i` at `lift` (MODEL.md 2.6, Eqs. 31-32), by Newton from
    /// `start` (the last seated twist of this ring, or its static twist). A start that does
    /// not converge within [`WARM_START_ITERATIONS`] falls back to the static twist.
    pub fn ring_twist(
        &self,
        i: usize,
        lift: f64,
        (above, below): (f64, f64),
        friction_force: f64,
        start: f64,
    ) -> RingTwist {
        let ring = &self.rings[i];
        let external = self.twist_moment(i, above, below, friction_force);
        // A ring clear of both flanks at its free twist needs no contact at all.
        let free = ring.static_twist + external * ring.inverse_twist_stiffness;
        let free_edge = 0.5 * ring.radial_width * free.abs();
        let onset = self.contact.onset_gap();
        if lift - free_edge > onset && ring.groove_clearance - lift - free_edge > onset {
            return RingTwist { twist: free, balance_slope: ring.twist_stiffness, ..RingTwist::default() };
        }
        if start != ring.static_twist {
            let warm = self.twist_newton(i, lift, external, start, WARM_START_ITERATIONS);
            if warm.converged {
                return warm.twist;
            }
        }
        // From the static twist: a seated ring ends near it (the contact takes the moment).
        // It converges within 15 iterations wherever the ring is in its groove; the cap
        // ends the round-off walks of trial states deep in a flank.
        self.twist_newton(i, lift, external, ring.static_twist, COLD_START_ITERATIONS).twist
    }

    fn twist_newton(&self, i: usize, lift: f64, external: f64, start: f64, limit: u32) -> NewtonOutcome {
        let mut twist = start;
        let mut result = RingTwist::default();
        let mut previous_residual = f64::INFINITY;
        let mut previous_step = f64::INFINITY;
        for iteration in 0..limit {
            let (residual, evaluation) = self.twist_residual(i, lift, twist, external);
            result = RingTwist { iterations: iteration + 1, ..evaluation };
            let step = residual / evaluation.balance_slope;
            // Converge to round-off, so that the twist does not depend on where Newton
            // started (a warm start must not show in finite differences of the flows, which
            // go with the cube of the edge gap): a step of 1e-13 of the twist.
            let tolerance = 1e-13 * twist.abs() + 1e-18;
            if step.abs() <= tolerance {
                return NewtonOutcome { twist: result, converged: true };
            }
            // Newton converges quadratically, `e' = C e^2` with `C` estimated from the last
            // two steps: where the step after this one would already be within the
            // tolerance, this step is the last. Take it, and carry the flank integrals to the
            // new twist to first order (their error is of the order of that next step),
            // instead of evaluating them once more only to confirm.
            let next_step = step.abs() * (step / previous_step).powi(2);
            if previous_step.is_finite() && next_step <= tolerance {
                let (lower_slope, upper_slope) = (step, -step);
                let carry = |flank: &mut FlankIntegrals, change: f64| {
                    flank.force += flank.force_by_slope * change;
                    flank.moment += flank.moment_by_slope * change;
                };
                carry(&mut result.lower, lower_slope);
                carry(&mut result.upper, upper_slope);
                result.twist = twist - step;
                return NewtonOutcome { twist: result, converged: true };
            }
            previous_step = step;
            // A ring pressed far into a flank (a rejected step's trial state) carries
            // moments 1e6 times the gas moment, and round-off in the contact integrals stalls
            // Newton: past the first overshoots, a growing residual at a small step is that
            // round-off, and nothing better is to be had (such states are rejected anyway).
            if iteration >= 4 && residual.abs() >= previous_residual && step.abs() <= 1e-3 * twist.abs() + 1e-12 {
                return NewtonOutcome { twist: result, converged: true };
            }
            previous_residual = residual.abs();
            twist -= step;
        }
        NewtonOutcome { twist: result, converged: false }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stiffness_of_the_top_ring_by_hand_and_thin_ring_limit() {
        // 2 mm x 3.2 mm, 78 mm bore, 110 GPa: 8e-9 * 110e9 * ln(78/71.6) / (3 * 0.1496) = 167.8 N.
        let stiffness = twist_stiffness(2e-3, 0.078, 0.0716, 110e9);
        assert!((stiffness - 167.8).abs() < 0.1, "{stiffness}");
        // Thin ring: E a b^3 / (12 R^2) with R the mean radius.
        let (a, b, d): (f64, f64, f64) = (0.5e-3, 2e-3, 0.5);
        let thin = 110e9 * a * b.powi(3) / (12.0 * (0.5 * (d - a)).powi(2));
        assert!((twist_stiffness(b, d, d - 2.0 * a, 110e9) / thin - 1.0).abs() < 1e-3);
    }

    #[test]
    fn gas_moment_matches_integration_of_the_pressure_on_all_four_faces() {
        let (a, b) = (3.2e-3, 2.0e-3);
        let (p_above, p_groove, p_below) = (70e5, 65e5, 3e5);
        let n = 100_000;
        let mut moment = 0.0;
        for k in 0..n {
            let t = (k as f64 + 0.5) / n as f64;
            // Flanks: r from -a/2 (groove side) to a/2, f_z = -p above, +p below.
            let r = -0.5 * a + t * a;
            let upper = p_groove + (p_above - p_groove) * t;
            let lower = p_groove + (p_below - p_groove) * t;
            moment += -(-upper) * r * a / n as f64 - lower * r * a / n as f64;
            // Running face at r = a/2: f_r = -p, z from b/2 (top, p_above) to -b/2.
            let z = 0.5 * b - t * b;
            let face = p_above + (p_below - p_above) * t;
            moment += -face * z * b / n as f64;
            // Back face at r = -a/2: f_r = +p_groove, uniform.
            moment += p_groove * z * b / n as f64;
        }
        let exact = flat_ring_gas_moment(p_above, p_below, a, b);
        assert!((moment - exact).abs() < 1e-6 * exact.abs(), "{moment} vs {exact}");
        // 67 bar across the top ring: 3.5 N m/m, 0.021 rad against its stiffness alone.
        assert!((exact - 6.7e6 * 6.24e-6 / 12.0).abs() < 1e-9);
    }
}
