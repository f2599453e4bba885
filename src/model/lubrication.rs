//! Ring-liner lubrication (MODEL.md 2.7, paper Eqs. 18-27): the averaged Reynolds
//! equation across the ring face with Patir-Cheng flow factors and Reynolds (Swift-Stieber)
//! cavitation, the hydrodynamic and asperity loads, and the friction they produce.
//!
//! The ring-pack ODE does not call the solver in its right-hand side: `film.rs` builds
//! its tables from it once per face. Coordinates: `x` runs axially across the face from its upper edge (0) to its
//! lower edge (`width`); `h(x) = h_min + profile(x)`. Velocities are those of the two
//! surfaces in the ring's frame: the ring face is at rest and the liner slides with
//! `sliding_velocity` (positive towards the lower edge, i.e. the piston moving up).
//! Pressures are absolute (Pa); loads and forces are per unit length of circumference
//! (N/m): multiply by `pi D` for the ring.
//!
//! Discretisation: finite volumes on a uniform grid of `N` nodes, the face values of
//! `phi_x h^3 / (12 eta)` at the cell faces, boundary pressures at the two edges. The
//! cavitation condition `p >= p_cav` with its complementary residual is solved by an
//! active-set iteration of tridiagonal (Thomas) solves; on an M-matrix it terminates, in
//! two to four solves for ring faces.

use super::contact::{f_two, AsperityContact};
use crate::math;

/// Patir-Cheng pressure flow factor for isotropic roughness (`gamma = 1`, Patir & Cheng
/// 1978, Table 1): `phi_x = 1 - 0.90 exp(-0.56 H)`, `H = h / sigma`. Tends to 1 for a
/// thick film; kept positive (`H >= 0.5` is the fit's range, below it is clamped).
pub fn pressure_flow_factor(film_ratio: f64) -> f64 {
    1.0 - 0.90 * math::exp(-0.56 * film_ratio.max(0.5))
}

/// Patir-Cheng shear flow factor for isotropic roughness (Patir & Cheng 1979, Table 2):
/// `phi_s = 1.899 H^0.98 exp(-0.92 H + 0.05 H^2)` for `H <= 5`, `1.126 exp(-0.25 H)`
/// above. It carries the extra flow that roughness drags along.
pub fn shear_flow_factor(film_ratio: f64) -> f64 {
    let h = film_ratio.max(0.0);
    if h <= 5.0 {
        1.899 * math::powf(h, 0.98) * math::exp(-0.92 * h + 0.05 * h * h)
    } else {
        1.126 * math::exp(-0.25 * h)
    }
}

/// Both Patir-Cheng factors at film ratio `H`, from a table: piecewise-linear
/// interpolation on 0.01-wide cells over `H` in [0, 40] (within 1e-4 of the fits above
/// `H = 0.5`, 3e-3 below, tested),
/// the limits above. Saves a power and two exponentials per cell face and Reynolds solve
/// (a quarter of its cost).
pub fn flow_factors(film_ratio: f64) -> (f64, f64) {
    use std::sync::OnceLock;
    const CELLS: usize = 4000;
    const SPACING: f64 = 0.01;
    static TABLE: OnceLock<Vec<(f64, f64)>> = OnceLock::new();
    let table = TABLE.get_or_init(|| {
        (0..=CELLS)
            .map(|k| {
                let h = k as f64 * SPACING;
                (pressure_flow_factor(h), shear_flow_factor(h))
            })
            .collect()
    });
    let position = film_ratio.max(0.0) / SPACING;
    if position >= CELLS as f64 {
        return (pressure_flow_factor(film_ratio), shear_flow_factor(film_ratio));
    }
    let index = position as usize;
    let t = position - index as f64;
    let (x0, s0) = table[index];
    let (x1, s1) = table[index + 1];
    (x0 + t * (x1 - x0), s0 + t * (s1 - s0))
}

/// Face profile of a ring, `profile(x) >= 0` above the minimum gap.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FaceProfile {
    /// Symmetric barrel: `crown (2x/b - 1)^2` (m), minimum at mid-face.
    Barrel { crown_height: f64 },
    /// Taper, gap growing towards the upper edge: `tan(angle) (b - x)`, minimum at the lower
    /// edge (the scraping edge).
    Taper { angle: f64 },
    /// Parallel face (an oil-ring rail).
    Flat,
    /// Inclined pad `slope (b - x)` is the taper; a linear pad growing downward:
    /// `slope x` (for tests of the diverging wedge).
    Ramp { slope: f64 },
    /// Oil control ring: two flat rails of `rail_width` at the upper and lower edges, a
    /// `recess` deep channel between them (deep enough that its pressure is uniform).
    Rails { rail_width: f64, recess: f64 },
}

impl FaceProfile {
    pub fn at(&self, x: f64, width: f64) -> f64 {
        match *self {
            FaceProfile::Barrel { crown_height } => {
                let s = 2.0 * x / width - 1.0;
                crown_height * s * s
            }
            FaceProfile::Taper { angle } => math::tan(angle) * (width - x),
            FaceProfile::Flat => 0.0,
            FaceProfile::Ramp { slope } => slope * x,
            FaceProfile::Rails { rail_width, recess } => {
                if x < rail_width || x > width - rail_width {
                    0.0
                } else {
                    recess
                }
            }
        }
    }
}

impl FaceProfile {
    /// `integral over the face of dx / h(x)^3` (1/m2) at minimum gap `h`, in closed form:
    /// the resistance of the face gap to a laminar channel flow across it (a gas leak over a
    /// collapsed ring's face, `crate::model::film`). A barrel `h + c s^2`, `s = 2x/b - 1`,
    /// gives `b I_3` with `I_n = integral_0^1 ds / (h + c s^2)^n`,
    /// `I_1 = atan(sqrt(c/h)) / sqrt(h c)`, `I_(n+1) = 1 / (2 n h (h + c)^n) + (2n - 1) /
    /// (2 n h) I_n`; a taper or ramp of slope `t`, `(1/h^2 - 1/(h + t b)^2) / (2 t)`; the
    /// rails, their two lands and the recess in series.
    pub fn inverse_cube_integral(&self, minimum_gap: f64, width: f64) -> f64 {
        let h = minimum_gap;
        let wedge = |slope: f64| {
            if slope * width <= 1e-6 * h {
                return width / (h * h * h);
            }
            let far = h + slope * width;
            (1.0 / (h * h) - 1.0 / (far * far)) / (2.0 * slope)
        };
        match *self {
            FaceProfile::Barrel { crown_height } => {
                let c = crown_height;
                if c <= 1e-6 * h {
                    return width / (h * h * h);
                }
                let i1 = math::atan((c / h).sqrt()) / (h * c).sqrt();
                let i2 = 1.0 / (2.0 * h * (h + c)) + i1 / (2.0 * h);
                let i3 = 1.0 / (4.0 * h * (h + c) * (h + c)) + 3.0 / (4.0 * h) * i2;
                width * i3
            }
            FaceProfile::Taper { angle } => wedge(math::tan(angle)),
            FaceProfile::Ramp { slope } => wedge(slope),
            FaceProfile::Flat => width / (h * h * h),
            FaceProfile::Rails { rail_width, recess } => {
                let deep = h + recess;
                2.0 * rail_width / (h * h * h) + (width - 2.0 * rail_width) / (deep * deep * deep)
            }
        }
    }
}

/// One Reynolds problem across a face.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FilmConditions {
    /// Face width (axial), m.
    pub width: f64,
    /// Minimum film thickness (m).
    pub minimum_gap: f64,
    pub profile: FaceProfile,
    /// Liner velocity relative to the ring (m/s), positive towards `x = width`.
    pub sliding_velocity: f64,
    /// `d h_min / dt` (m/s): negative while the film is squeezed.
    pub squeeze_rate: f64,
    /// Dynamic viscosity (Pa s).
    pub viscosity: f64,
    /// Pressure at the upper edge (`x = 0`) and lower edge (`x = width`), Pa.
    pub pressure_upper: f64,
    pub pressure_lower: f64,
    /// Cavitation pressure (Pa, absolute).
    pub cavitation_pressure: f64,
    /// Composite roughness (m) for the flow factors; 0 = smooth surfaces.
    pub roughness: f64,
}

/// Pressure field and its integrals.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FilmSolution<const N: usize> {
    pub pressure: [f64; N],
    /// Nodes at the cavitation pressure.
    pub cavitated: [bool; N],
    /// `integral p dx` (N/m), absolute pressure.
    pub load: f64,
    /// Viscous friction on the ring face over the full-film region (N/m), positive in the
    /// direction of the liner's motion (the liner drags the ring along).
    pub viscous_friction: f64,
    /// Active-set iterations used.
    pub iterations: u32,
    /// Oil flow along `+x` through the first and the last cell, per unit circumference
    /// (m2/s): `(U/2)(h + sigma phi_s) - (phi_x h^3 / (12 eta)) dp/dx`. At a starved
    /// inlet it is what the oil on the liner brings.
    pub edge_flows: (f64, f64),
}

/// Node positions and gaps of a face on `N` uniform nodes.
fn gaps<const N: usize>(conditions: &FilmConditions) -> ([f64; N], f64) {
    let spacing = conditions.width / (N - 1) as f64;
    let gap =
        std::array::from_fn(|i| conditions.minimum_gap + conditions.profile.at(i as f64 * spacing, conditions.width));
    (gap, spacing)
}

/// Solve the averaged Reynolds equation
/// `d/dx (phi_x h^3/(12 eta) dp/dx) = (U/2) d/dx (h + sigma phi_s) + dh/dt`
/// with the edge pressures as boundary conditions and `p >= p_cav`.
pub fn solve_film<const N: usize>(conditions: &FilmConditions) -> FilmSolution<N> {
    solve_cells(conditions, &FilmCells::of_face(conditions), &[false; N])
}

/// [`solve_film`] on the wetted part `[from, to]` of the face only (`0 <= from < to <=
/// width`), its `N` nodes spread over that part and the edge pressures at its ends: a
/// starved face whose inlet meniscus stands at `from` (sliding towards `+x`) or at `to`
/// (towards `-x`), the gap outside dry (`crate::model::film`).
/// The active set starts from `start` ([`solve_cells`]).
pub fn solve_wetted_film<const N: usize>(
    conditions: &FilmConditions,
    (from, to): (f64, f64),
    start: &[bool; N],
) -> FilmSolution<N> {
    let spacing = (to - from) / (N - 1) as f64;
    let gap = std::array::from_fn(|i| {
        conditions.minimum_gap + conditions.profile.at(from + i as f64 * spacing, conditions.width)
    });
    solve_cells(conditions, &FilmCells::new(conditions, &gap, spacing), start)
}

/// The parts of a film's discrete Reynolds problem that depend only on its gap and its oil
/// (the width, viscosity and roughness of [`FilmConditions`]), not on the motion or the edge
/// pressures: the nodes' gaps, the face coefficients `k_{i+1/2} / dx` and the transported gap
/// `g = h + sigma phi_s` of each cell, with the flow factors in them. A face table solves 98
/// motions over each of its gaps: it makes these once a gap ([`solve_cells`]).
#[derive(Clone, Copy, Debug)]
pub struct FilmCells<const N: usize> {
    gap: [f64; N],
    spacing: f64,
    conductance: [f64; N],
    transported: [f64; N],
}

impl<const N: usize> FilmCells<N> {
    fn new(conditions: &FilmConditions, gap: &[f64; N], spacing: f64) -> Self {
        assert!(N >= 3, "at least one interior node");
        let sigma = conditions.roughness;
        let twelve_eta = 12.0 * conditions.viscosity;
        let mut conductance = [0.0; N];
        let mut transported = [0.0; N];
        for i in 0..N - 1 {
            let h = 0.5 * (gap[i] + gap[i + 1]);
            let (phi_x, phi_s) = if sigma > 0.0 { flow_factors(h / sigma) } else { (1.0, 0.0) };
            conductance[i] = phi_x * h * h * h / twelve_eta / spacing;
            transported[i] = h + sigma * phi_s;
        }
        Self { gap: *gap, spacing, conductance, transported }
    }

    /// The cells of the whole face on `N` uniform nodes, as [`solve_film`] takes them.
    pub fn of_face(conditions: &FilmConditions) -> Self {
        let (gap, spacing) = gaps::<N>(conditions);
        Self::new(conditions, &gap, spacing)
    }
}

/// [`solve_film`] on cells made once ([`FilmCells::of_face`] of conditions with the same
/// gap, width, viscosity and roughness), the active set started from `start` (the
/// cavitated nodes of a neighbouring solution; all `false` is the cold start). The
/// complementarity problem has one solution (its matrix is an M-matrix), so the active
/// set it ends on, and the pressures solved on it, do not depend on the start: a start
/// near the answer only saves iterations (a face table's builds are compared bit for bit
/// in the tests of `crate::model::film`).
pub fn solve_cells<const N: usize>(
    conditions: &FilmConditions,
    cells: &FilmCells<N>,
    start: &[bool; N],
) -> FilmSolution<N> {
    let FilmCells { gap, spacing, conductance, transported } = cells;
    let spacing = *spacing;
    // Row i (interior): c_{i-1} p_{i-1} - (c_{i-1} + c_i) p_i + c_i p_{i+1} = rhs_i.
    let half_u = 0.5 * conditions.sliding_velocity;
    let mut rhs = [0.0; N];
    for i in 1..N - 1 {
        rhs[i] = half_u * (transported[i] - transported[i - 1]) + conditions.squeeze_rate * spacing;
    }
    let p_cav = conditions.cavitation_pressure;
    let mut cavitated = *start;
    cavitated[0] = false;
    cavitated[N - 1] = false;
    let mut pressure = [0.0; N];
    let mut iterations = 0;
    loop {
        iterations += 1;
        solve_tridiagonal(conductance, &rhs, &cavitated, conditions, &mut pressure);
        let mut changed = false;
        for i in 1..N - 1 {
            if !cavitated[i] && pressure[i] < p_cav {
                cavitated[i] = true;
                changed = true;
            } else if cavitated[i] {
                // Residual of the clamped node. The row decreases with p_i, so a positive
                // residual means the free equation would put p_i above p_cav: release it.
                let residual = conductance[i - 1] * pressure[i - 1]
                    - (conductance[i - 1] + conductance[i]) * pressure[i]
                    + conductance[i] * pressure[i + 1]
                    - rhs[i];
                if residual > 0.0 {
                    cavitated[i] = false;
                    changed = true;
                }
            }
        }
        if !changed || iterations >= N as u32 {
            break;
        }
    }
    // Integrals: trapezoidal load; shear on the ring face tau = eta U / h - (h/2) dp/dx
    // (Couette plus Poiseuille part at the stationary surface), over full-film cells.
    let mut load = 0.0;
    let mut viscous_friction = 0.0;
    for i in 0..N - 1 {
        load += 0.5 * (pressure[i] + pressure[i + 1]) * spacing;
        if !(cavitated[i] && cavitated[i + 1]) {
            let h = 0.5 * (gap[i] + gap[i + 1]);
            let gradient = (pressure[i + 1] - pressure[i]) / spacing;
            viscous_friction += (conditions.viscosity * conditions.sliding_velocity / h - 0.5 * h * gradient) * spacing;
        }
    }
    let flow = |i: usize| half_u * transported[i] - conductance[i] * (pressure[i + 1] - pressure[i]);
    FilmSolution { pressure, cavitated, load, viscous_friction, iterations, edge_flows: (flow(0), flow(N - 2)) }
}

/// Load `int p dx` (N/m) of the same Reynolds problem as [`solve_film`], in one pass
/// instead of an active-set iteration, or `None` where its assumption fails (then use
/// `solve_film`).
///
/// Integrated once, the equation reads `k p' = (U/2) g + hdot x + C` in each full-film
/// region, `k = phi_x h^3/(12 eta)`, `g = h + sigma phi_s`. With one cavitated interval
/// `[x1, x2]` the solution of the complementarity problem is C1, so `p = p_cav` and
/// `p' = 0` at both ends: the upstream condition fixes `C` and the zero of
/// `p_u - p_cav + int_0^x1 ((U/2)(g - g(x1)) + hdot (s - x1))/k ds` fixes `x1`, and likewise
/// from the lower edge for `x2`; the load follows by parts. Everything is cumulative
/// integrals of `1/k`, `g/k`, `x/k`, `x g/k`, `x^2/k`, exact in each cell for a gap linear
/// between nodes; the free boundaries are interpolated inside their cells.
///
/// Measured (`examples/film_check.rs`): a taper face on 41 nodes is within 0.1 % of the
/// converged load (the active set on 41 nodes is 6 % low); a cavitating barrel needs 81
/// nodes for 1 % of its hydrodynamic part. It is not faster: 3.3 us on 81 nodes, a
/// logarithm and three flow-factor look-ups per cell. It assumes at most one cavitated
/// interval (true for barrel and taper faces) and returns `None` when the result
/// contradicts that.
pub fn film_load_direct<const N: usize>(conditions: &FilmConditions) -> Option<f64> {
    let (gap, spacing) = gaps::<N>(conditions);
    let sigma = conditions.roughness;
    let twelve_eta = 12.0 * conditions.viscosity;
    let half_u = 0.5 * conditions.sliding_velocity;
    let squeeze = conditions.squeeze_rate;
    let (p_u, p_d, p_cav) = (conditions.pressure_upper, conditions.pressure_lower, conditions.cavitation_pressure);
    // Cumulative integrals of 1/k, g/k and x/k. Within a cell the gap is taken linear
    // between its nodes and integrated exactly (`int dx/h^3`, `int dx/h^2` in closed
    // form), the flow factors at the cell's middle: a taper's gap varies thirty-fold across
    // the face and a trapezoid rule on 1/h^3 would need hundreds of nodes.
    let mut transported = [0.0; N];
    for i in 0..N {
        let phi_s = if sigma > 0.0 { flow_factors(gap[i] / sigma).1 } else { 0.0 };
        transported[i] = gap[i] + sigma * phi_s;
    }
    // Also the moments int x g/k and int x^2/k, for the load by parts.
    let (mut i0, mut ig, mut ix) = ([0.0; N], [0.0; N], [0.0; N]);
    let (mut jg, mut jx) = ([0.0; N], [0.0; N]);
    for i in 1..N {
        let (ha, hb) = (gap[i - 1], gap[i]);
        let xa = (i - 1) as f64 * spacing;
        let middle = 0.5 * (ha + hb);
        // The flow factors change fast near a thin edge: average 1/phi_x over the cell with
        // Simpson weights times 1/h^3, the weight the integral gives it.
        let (inverse_phi, phi_s) = if sigma > 0.0 {
            let factors = [flow_factors(ha / sigma), flow_factors(middle / sigma), flow_factors(hb / sigma)];
            let weights = [1.0 / (ha * ha * ha), 4.0 / (middle * middle * middle), 1.0 / (hb * hb * hb)];
            let total: f64 = weights.iter().sum();
            let inverse = (0..3).map(|k| weights[k] / factors[k].0).sum::<f64>() / total;
            let shear = (0..3).map(|k| weights[k] * factors[k].1).sum::<f64>() / total;
            (inverse, shear)
        } else {
            (1.0, 0.0)
        };
        let scale = twelve_eta * inverse_phi;
        // Exact integrals over the cell for h linear in x: with s = dh/dx and
        // A = x_a - h_a/s, x = A + h/s, so int x^n/h^m follows from int dx/h^k.
        let cube = spacing * (ha + hb) / (2.0 * ha * ha * hb * hb);
        let square = spacing / (ha * hb);
        let (x_cube, x_square, xx_cube) = if (hb - ha).abs() > 1e-4 * ha {
            let slope = (hb - ha) / spacing;
            let offset = xa - ha / slope;
            let single = math::ln(hb / ha) / slope;
            (
                offset * cube + square / slope,
                offset * square + single / slope,
                offset * offset * cube + 2.0 * offset / slope * square + single / (slope * slope),
            )
        } else {
            let xm = xa + 0.5 * spacing;
            (xm * cube, xm * square, (xm * xm + spacing * spacing / 12.0) * cube)
        };
        i0[i] = i0[i - 1] + scale * cube;
        ig[i] = ig[i - 1] + scale * (square + sigma * phi_s * cube);
        ix[i] = ix[i - 1] + scale * x_cube;
        jg[i] = jg[i - 1] + scale * (x_square + sigma * phi_s * x_cube);
        jx[i] = jx[i - 1] + scale * xx_cube;
    }
    let last = N - 1;
    // Full film: p(x) = p_u + (U/2) Ig + hdot Ix + C I0 with p(b) = p_d.
    let constant = (p_d - p_u - half_u * ig[last] - squeeze * ix[last]) / i0[last];
    let full: [f64; N] = std::array::from_fn(|i| p_u + half_u * ig[i] + squeeze * ix[i] + constant * i0[i]);
    let width = conditions.width;
    if full.iter().all(|&p| p >= p_cav) {
        // By parts: int p dx = b p_d - int x p' dx, with k p' = (U/2) g + hdot x + C.
        return Some(width * p_d - (half_u * jg[last] + squeeze * jx[last] + constant * ix[last]));
    }
    // Rupture x1: first zero of the upstream residual (positive at the upper edge).
    let upstream = |i: usize| {
        let x = i as f64 * spacing;
        p_u - p_cav + half_u * (ig[i] - transported[i] * i0[i]) + squeeze * (ix[i] - x * i0[i])
    };
    let rupture = (1..N).find(|&i| upstream(i) < 0.0)?;
    // Reformation x2: first zero of the downstream residual scanning up from the lower edge.
    let downstream = |i: usize| {
        let x = i as f64 * spacing;
        p_cav - p_d
            + half_u * ((ig[last] - ig[i]) - transported[i] * (i0[last] - i0[i]))
            + squeeze * ((ix[last] - ix[i]) - x * (i0[last] - i0[i]))
    };
    let reformation = (0..last).rev().find(|&i| downstream(i) > 0.0).map(|i| i + 1).unwrap_or(0);
    if reformation < rupture {
        return None;
    }
    // Free boundaries inside their cells by linear interpolation of the residuals; the
    // cumulative integrals and g are interpolated to them in the same way.
    let interpolate = |values: &[f64; N], i: usize, t: f64| values[i] + t * (values[i + 1] - values[i]);
    let (before, after) = (upstream(rupture - 1), upstream(rupture));
    let t1 = before / (before - after);
    let x1 = (rupture - 1) as f64 * spacing + t1 * spacing;
    let g1 = interpolate(&transported, rupture - 1, t1);
    let (inside, outside) = (downstream(reformation), downstream(reformation - 1));
    // downstream() is <= 0 at `reformation` and > 0 one node above.
    let t2 = outside / (outside - inside);
    let x2 = (reformation - 1) as f64 * spacing + t2 * spacing;
    if x2 < x1 {
        return None;
    }
    let g2 = interpolate(&transported, reformation - 1, t2);
    // Region A on the nodes before x1, region B on the nodes after x2.
    let region_a = |i: usize| p_u + half_u * (ig[i] - g1 * i0[i]) + squeeze * (ix[i] - x1 * i0[i]);
    let region_b = |i: usize| {
        p_d - half_u * ((ig[last] - ig[i]) - g2 * (i0[last] - i0[i]))
            - squeeze * ((ix[last] - ix[i]) - x2 * (i0[last] - i0[i]))
    };
    // Loads by parts, with the cumulative integrals interpolated to x1 and x2:
    // region A: x1 p_cav - int_0^x1 x p' dx; region B: b p_d - x2 p_cav - int_x2^b x p' dx.
    let at = |values: &[f64; N], x: f64| {
        let position = (x / spacing).min((N - 1) as f64);
        let index = (position as usize).min(N - 2);
        interpolate(values, index, position - index as f64)
    };
    let (ix1, jg1, jx1) = (at(&ix, x1), at(&jg, x1), at(&jx, x1));
    let (ix2, jg2, jx2) = (at(&ix, x2), at(&jg, x2), at(&jx, x2));
    let region_a_load = x1 * p_cav - (half_u * (jg1 - g1 * ix1) + squeeze * (jx1 - x1 * ix1));
    let region_b_load = width * p_d
        - x2 * p_cav
        - (half_u * ((jg[last] - jg2) - g2 * (ix[last] - ix2)) + squeeze * ((jx[last] - jx2) - x2 * (ix[last] - ix2)));
    let load = region_a_load + (x2 - x1) * p_cav + region_b_load;
    let minimum = (1..rupture).map(region_a).chain((reformation..N).map(region_b)).fold(f64::INFINITY, f64::min);
    if minimum < p_cav - 1e-6 * p_u.abs().max(p_d.abs()).max(1.0) {
        return None;
    }
    Some(load)
}

/// Thomas algorithm for the interior rows with the edge pressures and the cavitated nodes
/// fixed (rows replaced by `p_i = p_cav`).
fn solve_tridiagonal<const N: usize>(
    conductance: &[f64; N],
    rhs: &[f64; N],
    cavitated: &[bool; N],
    conditions: &FilmConditions,
    pressure: &mut [f64; N],
) {
    let mut upper = [0.0; N];
    let mut right = [0.0; N];
    pressure[0] = conditions.pressure_upper;
    pressure[N - 1] = conditions.pressure_lower;
    // Forward sweep over rows 1..N-2 (row 0 is the known edge pressure).
    for i in 1..N - 1 {
        let (a, b, c, d) = if cavitated[i] {
            (0.0, 1.0, 0.0, conditions.cavitation_pressure)
        } else {
            let west = conductance[i - 1];
            let east = conductance[i];
            let mut d = rhs[i];
            let mut a = west;
            let mut c = east;
            if i == 1 {
                d -= west * conditions.pressure_upper;
                a = 0.0;
            }
            if i == N - 2 {
                d -= east * conditions.pressure_lower;
                c = 0.0;
            }
            (a, -(west + east), c, d)
        };
        // Eliminate the sub-diagonal with the previous row; one division per row.
        let (b, d) = if i > 1 { (b - a * upper[i - 1], d - a * right[i - 1]) } else { (b, d) };
        let inverse = 1.0 / b;
        upper[i] = c * inverse;
        right[i] = d * inverse;
    }
    for i in (1..N - 1).rev() {
        pressure[i] = if i == N - 2 { right[i] } else { right[i] - upper[i] * pressure[i + 1] };
    }
}

/// Greenwood-Tripp asperity load across the face (N/m), Eq. 22 integrated over `x`.
pub fn asperity_load<const N: usize>(conditions: &FilmConditions, contact: &AsperityContact) -> f64 {
    let (gap, spacing) = gaps::<N>(conditions);
    let mut load = 0.0;
    for i in 0..N - 1 {
        load += 0.5 * (contact.pressure(gap[i]) + contact.pressure(gap[i + 1])) * spacing;
    }
    load
}

/// Boundary friction (Eqs. 20-21, 26-27) across the face (N/m): `tau0 A_e + zeta W_a`,
/// with the effective contact area `A_e = pi^2 (sigma beta xi)^2 F_2(lambda) A` per unit
/// circumference.
pub fn boundary_friction<const N: usize>(
    conditions: &FilmConditions,
    contact: &AsperityContact,
    roughness_density: f64,
    limiting_shear_stress: f64,
    asperity_friction_coefficient: f64,
) -> f64 {
    let (gap, spacing) = gaps::<N>(conditions);
    let area_factor = std::f64::consts::PI.powi(2) * roughness_density * roughness_density;
    let mut area = 0.0;
    let f2 = |h: f64| f_two(h / contact.roughness);
    for i in 0..N - 1 {
        area += 0.5 * (f2(gap[i]) + f2(gap[i + 1])) * area_factor * spacing;
    }
    limiting_shear_stress * area + asperity_friction_coefficient * asperity_load::<N>(conditions, contact)
}

/// Minimum gap (m) at which film and asperity loads carry `applied_load` (N/m, absolute:
/// back-face gas pressure times width plus the elastic load) without squeeze: the
/// quasi-static film of a ring sliding at constant speed. Bisection on `ln h` between
/// 1 nm and 1 mm (both loads fall monotonically with the gap).
pub fn equilibrium_gap<const N: usize>(template: &FilmConditions, contact: &AsperityContact, applied_load: f64) -> f64 {
    let carried = |gap: f64| {
        let conditions = FilmConditions { minimum_gap: gap, squeeze_rate: 0.0, ..*template };
        solve_film::<N>(&conditions).load + asperity_load::<N>(&conditions, contact)
    };
    let (mut low, mut high) = (math::ln(1e-9f64), math::ln(1e-3f64));
    for _ in 0..60 {
        let middle = 0.5 * (low + high);
        if carried(math::exp(middle)) > applied_load {
            low = middle;
        } else {
            high = middle;
        }
    }
    math::exp(0.5 * (low + high))
}

/// Elastic radial load of a ring on the liner per unit circumference (N/m), from its
/// tangential force `F_t` (N): `P_k = 2 F_t / (D b)` (MODEL.md 2.7) over the face width `b`.
pub fn elastic_load(tangential_force: f64, bore: f64) -> f64 {
    2.0 * tangential_force / bore
}

/// Specific contact pressure of a ring from its free gap (Pa), paper Eqs. 29-30:
/// `sigma_b = 3 E b f / (2 L^2)`, `P_k = sigma_b b^2 / (3 D (D - b))`, with `b` the radial
/// width, `f` the free gap (free minus closed end gap) and `L` the ring's length, here the
/// closed ring's circumference `pi D`. The tangential-force form above overrides it when a
/// ring's force is known.
pub fn elastic_pressure_from_free_gap(free_gap: f64, radial_width: f64, bore: f64, modulus: f64) -> f64 {
    let length = std::f64::consts::PI * bore;
    let bending_stress = 3.0 * modulus * radial_width * free_gap / (2.0 * length * length);
    bending_stress * radial_width * radial_width / (3.0 * bore * (bore - radial_width))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 2 mm barrel face (5 um crown) at 1.5 um, 10 m/s, 1 bar on both edges: it cavitates.
    fn barrel_face() -> FilmConditions {
        FilmConditions {
            width: 2e-3,
            minimum_gap: 1.5e-6,
            profile: FaceProfile::Barrel { crown_height: 5e-6 },
            sliding_velocity: 10.0,
            squeeze_rate: 0.0,
            viscosity: 0.004,
            pressure_upper: 1e5,
            pressure_lower: 1e5,
            cavitation_pressure: 0.3e5,
            roughness: 0.5e-6,
        }
    }

    fn inclined_pad(a: f64) -> FilmConditions {
        // h(x) from a h2 at the inlet (x = 0) to h2 at the outlet: the taper profile.
        let width = 2e-3;
        let h2 = 2e-6;
        FilmConditions {
            width,
            minimum_gap: h2,
            profile: FaceProfile::Taper { angle: math::atan((a - 1.0) * h2 / width) },
            sliding_velocity: 10.0,
            squeeze_rate: 0.0,
            viscosity: 0.005,
            pressure_upper: 1e5,
            pressure_lower: 1e5,
            cavitation_pressure: 0.0,
            roughness: 0.0,
        }
    }

    /// Fixed-incline slider, inlet gap `a h2`, outlet `h2` (Hamrock, Fundamentals of Fluid
    /// Film Lubrication, ch. 8): `W = 6 eta U L^2 / (h2^2 (a-1)^2) (ln a - 2 (a-1)/(a+1))`.
    /// Friction on the stationary (ring) face, from `tau = eta U/h - (h/2) p'` with
    /// `p' = 6 eta U (h - h_m)/h^3`, `h_m = 2 a h2/(a+1)`, integrated by hand:
    /// `F = eta U L / (h2 (a-1)) (6 (a-1)/(a+1) - 2 ln a)` (on the moving surface it is
    /// the textbook `4 ln a - 6 (a-1)/(a+1)`).
    fn inclined_pad_closed_form(c: &FilmConditions, a: f64) -> (f64, f64) {
        let (eta, u, l, h2) = (c.viscosity, c.sliding_velocity, c.width, c.minimum_gap);
        let ln = math::ln(a);
        let load = 6.0 * eta * u * l * l / (h2 * h2 * (a - 1.0).powi(2)) * (ln - 2.0 * (a - 1.0) / (a + 1.0));
        let friction = eta * u * l / (h2 * (a - 1.0)) * (6.0 * (a - 1.0) / (a + 1.0) - 2.0 * ln);
        (load, friction)
    }

    #[test]
    fn inclined_pad_load_and_friction_match_closed_form_on_the_default_grid() {
        for a in [1.5, 2.0, 3.0] {
            let c = inclined_pad(a);
            let solution = solve_film::<41>(&c);
            let (load, friction) = inclined_pad_closed_form(&c, a);
            let hydrodynamic = solution.load - 1e5 * c.width;
            assert!(solution.cavitated.iter().all(|&x| !x), "a converging pad does not cavitate");
            assert!((hydrodynamic - load).abs() < 0.01 * load, "a {a}: load {hydrodynamic} vs {load}");
            // Shear on the stationary face: tau = eta U/h - (h/2) dp/dx integrated.
            assert!(
                (solution.viscous_friction - friction).abs() < 0.01 * friction,
                "a {a}: friction {} vs {friction}",
                solution.viscous_friction
            );
        }
    }

    #[test]
    fn inclined_pad_converges_at_second_order() {
        let c = inclined_pad(2.0);
        let (load, _) = inclined_pad_closed_form(&c, 2.0);
        let error = |value: f64| (value - 1e5 * c.width - load).abs();
        let e21 = error(solve_film::<21>(&c).load);
        let e41 = error(solve_film::<41>(&c).load);
        let e81 = error(solve_film::<81>(&c).load);
        let order = math::log2(e41 / e81);
        assert!(e41 < e21 && e81 < e41);
        assert!((1.7..2.3).contains(&order), "observed order {order} ({e21:e} {e41:e} {e81:e})");
    }

    #[test]
    fn pure_squeeze_of_a_flat_pad_matches_closed_form_and_the_flank_law() {
        // Parallel plates closing at V: p = 6 eta V x (L - x) / h^3, W = eta V L^3 / h^3.
        let (width, h, v, eta) = (3.2e-3, 3e-6, 0.02, 0.004);
        let c = FilmConditions {
            width,
            minimum_gap: h,
            profile: FaceProfile::Flat,
            sliding_velocity: 0.0,
            squeeze_rate: -v,
            viscosity: eta,
            pressure_upper: 0.0,
            pressure_lower: 0.0,
            cavitation_pressure: 0.0,
            roughness: 0.0,
        };
        let solution = solve_film::<41>(&c);
        let closed_form = eta * v * width.powi(3) / h.powi(3);
        assert!((solution.load - closed_form).abs() < 1e-3 * closed_form, "{} vs {closed_form}", solution.load);
        // The flank squeeze law of MODEL.md 2.5 is the same film with an infinite layer.
        let circumference = std::f64::consts::PI * 0.078;
        let flank = crate::model::contact::squeeze_force(h, -v, eta, circumference * width.powi(3), f64::INFINITY);
        assert!((flank - solution.load * circumference).abs() < 1e-3 * flank);
    }

    #[test]
    fn gas_pressure_alone_drops_linearly_across_a_flat_face() {
        let c = FilmConditions {
            width: 2e-3,
            minimum_gap: 5e-6,
            profile: FaceProfile::Flat,
            sliding_velocity: 0.0,
            squeeze_rate: 0.0,
            viscosity: 0.005,
            pressure_upper: 50e5,
            pressure_lower: 2e5,
            cavitation_pressure: 0.0,
            roughness: 0.0,
        };
        let solution = solve_film::<41>(&c);
        for (i, p) in solution.pressure.iter().enumerate() {
            let expected = 50e5 + (2e5 - 50e5) * i as f64 / 40.0;
            assert!((p - expected).abs() < 1e-6 * 50e5);
        }
        assert!((solution.load - 26e5 * 2e-3).abs() < 1e-9 * solution.load);
    }

    #[test]
    fn barrel_face_cavitates_with_reynolds_conditions_and_converges_with_the_grid() {
        let c = barrel_face();
        let coarse = solve_film::<41>(&c);
        let fine = solve_film::<641>(&c);
        assert!(coarse.cavitated.iter().any(|&x| x), "the diverging half must cavitate");
        assert!(coarse.pressure.iter().all(|&p| p >= c.cavitation_pressure - 1e-6));
        assert!(fine.pressure.iter().all(|&p| p >= c.cavitation_pressure - 1e-6));
        let hydrodynamic = |s: &FilmSolution<41>| s.load;
        assert!(
            (hydrodynamic(&coarse) - fine.load).abs() < 0.01 * (fine.load - 1e5 * c.width).abs(),
            "{} vs {}",
            coarse.load,
            fine.load
        );
        // Reynolds condition: the pressure gradient vanishes where the film ruptures.
        let first = fine.cavitated.iter().position(|&x| x).unwrap();
        let dx = c.width / 640.0;
        let gradient = (fine.pressure[first] - fine.pressure[first - 1]) / dx;
        let peak_gradient = fine.pressure.windows(2).map(|w| ((w[1] - w[0]) / dx).abs()).fold(0.0, f64::max);
        assert!(gradient.abs() < 0.02 * peak_gradient, "{gradient} vs {peak_gradient}");
        assert!(coarse.iterations <= 6, "active set took {} solves", coarse.iterations);
    }

    /// The top ring at mid-stroke of compression: 5 bar above and in the groove, 2 bar on
    /// the second land, a 10 N tangential force on the 78 mm bore.
    fn top_ring(speed: f64) -> (FilmConditions, AsperityContact) {
        use crate::model::contact::equivalent_modulus;
        let modulus = equivalent_modulus(110e9, 0.3, 110e9, 0.3);
        let contact = AsperityContact::new(0.5e-6, 0.04, 0.001, modulus, 10.0);
        let conditions = FilmConditions {
            width: 2e-3,
            minimum_gap: 1e-6,
            profile: FaceProfile::Barrel { crown_height: 5e-6 },
            sliding_velocity: speed,
            squeeze_rate: 0.0,
            viscosity: crate::model::oil::roelands_viscosity(&crate::model::ModelParameters::default().oil, 430.0, 0.0),
            pressure_upper: 5e5,
            pressure_lower: 2e5,
            cavitation_pressure: 0.3e5,
            roughness: 0.5e-6,
        };
        (conditions, contact)
    }

    #[test]
    fn top_ring_film_is_microns_at_mid_stroke_and_mixed_near_dead_centre() {
        // 256 N/m elastic plus 5 bar behind the 2 mm face. Mid-stroke at 3600 rpm: 12 m/s.
        // Published film thicknesses of top rings at mid-stroke are 1-5 um (e.g. Tian,
        // Tribology International 2002), from a fully flooded inlet as here.
        let applied = elastic_load(10.0, 0.078) + 5e5 * 2e-3;
        let (fast, contact) = top_ring(12.0);
        let mid_stroke = equilibrium_gap::<41>(&fast, &contact, applied);
        assert!((0.5e-6..5e-6).contains(&mid_stroke), "mid-stroke film {mid_stroke:e} m");
        let (slow, _) = top_ring(0.3);
        let near_dead_centre = equilibrium_gap::<41>(&slow, &contact, applied);
        assert!(near_dead_centre < 0.6 * mid_stroke);
        let at_slow = FilmConditions { minimum_gap: near_dead_centre, ..slow };
        assert!(asperity_load::<41>(&at_slow, &contact) > 0.0, "asperities carry load near the dead centres");
        // Hydrodynamic scaling of a rigid parabolic slider: h ~ (eta U / W)^(1/2) when the
        // film is well above the roughness.
        let (faster, _) = top_ring(24.0);
        let exponent = math::ln(equilibrium_gap::<41>(&faster, &contact, applied) / mid_stroke) / math::ln(2f64);
        assert!((0.3..0.7).contains(&exponent), "film-speed exponent {exponent}");
    }

    #[test]
    fn friction_at_mid_stroke_is_viscous_and_in_the_published_range() {
        let applied = elastic_load(10.0, 0.078) + 5e5 * 2e-3;
        let (fast, contact) = top_ring(12.0);
        let gap = equilibrium_gap::<41>(&fast, &contact, applied);
        let at = FilmConditions { minimum_gap: gap, ..fast };
        let film = solve_film::<41>(&at);
        let boundary = boundary_friction::<41>(&at, &contact, 0.04, 2e6, 0.17);
        let ring_force = (film.viscous_friction + boundary) * std::f64::consts::PI * 0.078;
        // Top-ring friction of small gasoline and diesel engines at mid-stroke: a few newtons
        // up to about 20 N (Tian; Mishra et al., Tribology International 2009).
        assert!((1.0..25.0).contains(&ring_force), "{ring_force} N");
        assert!(boundary < 0.1 * film.viscous_friction, "full film at mid-stroke");
    }

    #[test]
    fn tabulated_flow_factors_match_the_fits() {
        for k in 0..4000 {
            let h = k as f64 * 0.011;
            let (x, shear) = flow_factors(h);
            // phi_s ~ H^0.98 is steep at the origin, deep in asperity contact.
            let tolerance = if h < 0.5 { 3e-3 } else { 1e-4 };
            assert!((x - pressure_flow_factor(h)).abs() < tolerance, "phi_x at {h}");
            assert!((shear - shear_flow_factor(h)).abs() < tolerance, "phi_s at {h}");
        }
    }

    #[test]
    fn elastic_pressure_by_hand_and_against_the_tangential_force_form() {
        // Top ring, 10 mm free gap: 110e9 (3.2e-3)^3 0.01 / (2 pi^2 0.078^3 (0.0748)) = 51.4 kPa.
        let pressure = elastic_pressure_from_free_gap(0.010, 3.2e-3, 0.078, 110e9);
        let by_hand = 110e9 * 3.2e-3f64.powi(3) * 0.01
            / (2.0 * std::f64::consts::PI.powi(2) * 0.078f64.powi(3) * (0.078 - 3.2e-3));
        assert!((pressure - by_hand).abs() < 1e-9 * by_hand);
        assert!((pressure - 51.4e3).abs() < 0.1e3, "{pressure}");
        // The same wall pressure as a tangential force: F_t = P_k D h / 2 = 4.0 N on a 2 mm ring,
        // the low end of the 5-20 N of small compression rings.
        let tangential = pressure * 0.078 * 2e-3 / 2.0;
        assert!((elastic_load(tangential, 0.078) - pressure * 2e-3).abs() < 1e-9);
    }

    #[test]
    fn direct_load_agrees_with_the_active_set_solution() {
        let base = barrel_face();
        let cases = [
            base,
            FilmConditions { sliding_velocity: -8.0, ..base },
            FilmConditions { minimum_gap: 4e-6, sliding_velocity: 2.0, ..base },
            FilmConditions { pressure_upper: 40e5, pressure_lower: 3e5, ..base },
            FilmConditions { pressure_upper: 3e5, pressure_lower: 20e5, sliding_velocity: 5.0, ..base },
            FilmConditions { squeeze_rate: -2e-4, sliding_velocity: 1.0, ..base },
            FilmConditions { squeeze_rate: 5e-4, sliding_velocity: 0.5, ..base },
            FilmConditions { profile: FaceProfile::Taper { angle: 1f64.to_radians() }, minimum_gap: 1e-6, ..base },
        ];
        let mut direct_cases = 0;
        for (k, c) in cases.iter().enumerate() {
            // Converged reference: the active-set solution on a fine grid.
            let reference = solve_film::<2561>(c).load;
            let hydrodynamic = (reference - 0.5 * (c.pressure_upper + c.pressure_lower) * c.width).abs();
            // 81 nodes: the free boundaries of a cavitating barrel need them for 1 % of the
            // hydrodynamic part (plus 0.2 % of the whole, for the nearly gas-borne cases).
            if let Some(load) = film_load_direct::<81>(c) {
                direct_cases += 1;
                let tolerance = 0.01 * hydrodynamic + 0.002 * reference;
                assert!((load - reference).abs() < tolerance, "case {k}: {load} vs {reference}");
            }
        }
        // A taper's film is exact per cell: 41 nodes match the converged load to 0.1 %
        // (the active-set solution on 41 nodes is 6 % low there).
        let taper = cases[7];
        let reference = solve_film::<2561>(&taper).load;
        let hydrodynamic = reference - 1e5 * taper.width;
        let direct = film_load_direct::<41>(&taper).unwrap();
        assert!((direct - reference).abs() < 1e-3 * hydrodynamic, "{direct} vs {reference}");
        assert!(direct_cases >= 6, "the one-pass solution should cover ring faces: {direct_cases} of {}", cases.len());
    }

    #[test]
    fn face_gap_resistance_matches_a_fine_quadrature_for_every_profile() {
        let width = 2.0e-3;
        let profiles = [
            FaceProfile::Barrel { crown_height: 8e-6 },
            FaceProfile::Taper { angle: 0.01 },
            FaceProfile::Ramp { slope: 0.004 },
            FaceProfile::Flat,
            FaceProfile::Rails { rail_width: 0.3e-3, recess: 0.3e-3 },
        ];
        for profile in profiles {
            for gap in [0.3e-6, 2e-6, 20e-6] {
                // Midpoint rule on a million cells: the integrand's narrowest feature (a
                // taper's edge at 0.3 um, h / t = 30 um wide) spans 15 000 of them.
                let cells = 1_000_000;
                let dx = width / cells as f64;
                let quadrature: f64 = (0..cells)
                    .map(|k| {
                        let h = gap + profile.at((k as f64 + 0.5) * dx, width);
                        dx / (h * h * h)
                    })
                    .sum();
                let closed = profile.inverse_cube_integral(gap, width);
                assert!(
                    (closed / quadrature - 1.0).abs() < 1e-6,
                    "{profile:?} at {gap:e}: {closed:e} vs {quadrature:e}"
                );
            }
        }
        // By hand: a flat face is b / h^3; a barrel at a crown far below the gap tends to it.
        let flat = FaceProfile::Flat.inverse_cube_integral(1e-6, width);
        assert!((flat - width / 1e-18).abs() < 1e-6 * flat);
        let shallow = FaceProfile::Barrel { crown_height: 1e-9 }.inverse_cube_integral(1e-6, width);
        assert!((shallow / flat - 1.0).abs() < 2e-3, "{shallow:e} vs {flat:e}");
    }

    #[test]
    fn patir_cheng_factors_by_hand() {
        assert!((pressure_flow_factor(3.0) - (1.0 - 0.9 * math::exp(-1.68f64))).abs() < 1e-15);
        assert!((pressure_flow_factor(50.0) - 1.0).abs() < 1e-12);
        // phi_s(1) = 1.899 exp(-0.87) = 0.79575.
        assert!((shear_flow_factor(1.0) - 1.899 * math::exp(-0.87f64)).abs() < 1e-12);
        assert!((shear_flow_factor(8.0) - 1.126 * math::exp(-2.0f64)).abs() < 1e-12);
    }
}
