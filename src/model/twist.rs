//! Ring twist (MODEL.md 2.6, paper Eqs. 31-32): the torsional stiffness and the moments
//! that twist a ring section. `PackConstants::ring_twist` solves the quasi-static balance
//! `T_t (psi - psi0) = M_gas + M_friction + M_contact` with these and the flank-contact
//! moment of `AsperityContact::flank_integrals`.
//!
//! Sign convention: `psi > 0` turns the inner diameter up and the outer diameter down; a
//! point `(r, z)` of the section (r outward from the centroid, z up) moves by
//! `psi (z, -r)`, so a force `(f_r, f_z)` acting there has the moment `f_r z - f_z r`.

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
