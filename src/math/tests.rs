//! The tests of `src/math.rs`: the agreement with the platform's functions, and for the
//! table-based [`exp`]: its tables recomputed bit for bit from double-double arithmetic
//! (and their rounded powers of two checked exactly with integers), its accuracy against a
//! double-double reference over millions of arguments, and its special values.
//!
//! `RINGPACK_MATH_SAMPLES=N` sets the arguments per range (default 500 000, nine ranges);
//! the figures in `src/math.rs` come from `RINGPACK_MATH_SAMPLES=10000000 cargo test
//! --release --lib math:: -- --nocapture`.

use super::double_double::{self as dd, two_product, Dd};
use super::*;

#[test]
fn agrees_with_the_platform_to_an_ulp_or_two() {
    // Not the same bits (that is the point), but the same functions: within 2 ulp of
    // the platform's result over the ranges the model uses.
    let close = |a: f64, b: f64| (a - b).abs() <= 2.0 * f64::EPSILON * a.abs().max(b.abs());
    for k in -200i32..=200 {
        let x = k as f64 * 0.037;
        assert!(close(exp(x), x.exp()), "exp {x}");
        assert!(close(sin(x), x.sin()) || (sin(x) - x.sin()).abs() < 1e-16, "sin {x}");
        assert!(close(cos(x), x.cos()) || (cos(x) - x.cos()).abs() < 1e-16, "cos {x}");
        assert_eq!(sin_cos(x), (sin(x), cos(x)), "sincos {x}");
        assert!(close(atan(x), x.atan()), "atan {x}");
        let y = 1e-9 * 10f64.powi(k.rem_euclid(13)) * (1.0 + 0.01 * k as f64 + 2.0);
        assert!(close(ln(y), y.ln()), "ln {y}");
        assert!(close(log2(y), y.log2()), "log2 {y}");
        assert!(close(powf(y, 0.714), y.powf(0.714)), "pow {y}");
    }
    assert!(close(tan(0.3), 0.3f64.tan()));
    assert_eq!(exp(0.0), 1.0);
    assert_eq!(ln(1.0), 0.0);
    assert_eq!(powf(2.0, 10.0), 1024.0);
}

/// splitmix64: a reproducible stream of arguments.
struct Random(u64);

impl Random {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in `[low, high)`.
    fn uniform(&mut self, low: f64, high: f64) -> f64 {
        low + (high - low) * ((self.next() >> 11) as f64 * dd::power_of_two(-53))
    }
}

fn samples() -> usize {
    std::env::var("RINGPACK_MATH_SAMPLES").ok().and_then(|s| s.parse().ok()).unwrap_or(500_000)
}

/// `2^(i/128)` in double-double: a product of the square roots `2^(1/2)`, ..., `2^(1/128)`
/// (each to about 2^-104, the product to 2^-100).
fn two_to_the_ith_128th(i: usize) -> Dd {
    let mut roots = [Dd::new(2.0); 8];
    for j in 1..8 {
        roots[j] = roots[j - 1].sqrt();
    }
    let mut product = Dd::new(1.0);
    for bit in 0..7 {
        if i & (1 << bit) != 0 {
            product = product.mul(roots[7 - bit]);
        }
    }
    product
}

/// The table entry `i`: the bits of `tail` and of `scale - i 2^45` where `2^(i/128) =
/// scale (1 + tail)`, `scale` the double nearest `2^(i/128)` (the subtraction makes room for
/// `exp`'s `k << 45`, which carries `i` in its low bits).
fn exp_table_entry(i: usize) -> [u64; 2] {
    let exact = two_to_the_ith_128th(i);
    let scale = exact.hi; // hi = fl(hi + lo): the nearest double
    let tail = exact.lo / scale;
    [tail.to_bits(), scale.to_bits() - ((i as u64) << 45)]
}

#[test]
fn the_exp_table_is_recomputed_bit_for_bit() {
    let table: Vec<[u64; 2]> = (0..128).map(exp_table_entry).collect();
    if table[..] != EXP_TABLE[..] {
        let mut text = String::from("pub const EXP_TABLE: [[u64; 2]; 128] = [\n");
        for [tail, scale] in &table {
            text += &format!("    [0x{tail:016x}, 0x{scale:016x}],\n");
        }
        text += "];\n";
        panic!("src/math/exp_table.rs differs from its computation; recomputed:\n{text}");
    }
}

/// Squares of a little-endian multi-word integer.
fn square(a: &[u64]) -> Vec<u64> {
    let mut out = vec![0u64; 2 * a.len() + 1];
    for (i, &x) in a.iter().enumerate() {
        let mut carry = 0u128;
        for (j, &y) in a.iter().enumerate() {
            let t = out[i + j] as u128 + x as u128 * y as u128 + carry;
            out[i + j] = t as u64;
            carry = t >> 64;
        }
        let mut k = i + a.len();
        while carry != 0 {
            let t = out[k] as u128 + carry;
            out[k] = t as u64;
            carry = t >> 64;
            k += 1;
        }
    }
    out
}

fn bit_length(a: &[u64]) -> usize {
    a.iter().rposition(|&w| w != 0).map_or(0, |top| 64 * top + 64 - a[top].leading_zeros() as usize)
}

#[test]
fn the_exp_tables_powers_of_two_are_correctly_rounded() {
    // scale = m 2^-52 is the nearest double to 2^(i/128) iff
    // (2m - 1)^128 < 2^(i + 53 * 128) < (2m + 1)^128, in exact integer arithmetic.
    for (i, [_, bits]) in EXP_TABLE.iter().enumerate() {
        let scale = f64::from_bits(bits + ((i as u64) << 45));
        assert!((1.0..2.0).contains(&scale), "{i}: {scale}");
        let m = (scale.to_bits() & ((1 << 52) - 1)) | (1 << 52);
        let power_128 = |n: u64| (0..7).fold(vec![n], |v, _| square(&v));
        let exponent = i + 53 * 128;
        assert!(bit_length(&power_128(2 * m - 1)) <= exponent, "{i}: {scale} is too large");
        assert!(bit_length(&power_128(2 * m + 1)) > exponent, "{i}: {scale} is too small");
    }
}

#[test]
fn the_exp_tables_tails_agree_with_an_independent_computation() {
    // 2^(i/128) = e^(i ln 2 / 128) by the reference's series: scale (1 + tail) within 2^-92.
    let ln2 = dd::ln2();
    for (i, [tail, bits]) in EXP_TABLE.iter().enumerate() {
        let scale = f64::from_bits(bits + ((i as u64) << 45));
        let tabulated = Dd::new(scale).add(two_product(scale, f64::from_bits(*tail)));
        let series = dd::exp_reduced(ln2.mul_f64(i as f64 / 128.0));
        assert!(tabulated.sub(series).to_f64().abs() < dd::power_of_two(-92), "{i}");
        assert!(f64::from_bits(*tail).abs() < dd::power_of_two(-53), "{i}: |tail| below half an ulp");
    }
}

#[test]
fn the_reduction_constants_are_ln2_over_128() {
    let ln2 = dd::ln2();
    assert_eq!(ln2.hi, std::f64::consts::LN_2);
    let hi = -EXP_NEG_LN2_HI_N * 128.0;
    assert_eq!(hi.to_bits() & 0x1ffff, 0);
    assert!((ln2.hi - hi) < dd::power_of_two(-35));
    assert_eq!(-EXP_NEG_LN2_LO_N, ln2.sub(Dd::new(hi)).to_f64() / 128.0);
    assert_eq!(EXP_INV_LN2_N, 1.0 / ln2.to_f64() * 128.0);
}

/// The error of `y`, the computed `e^x`, in units in the last place of the exact value
/// (the ulp of a subnormal is 2^-1074), from the double-double reference. A result that
/// overflows to infinity must be past the rounding threshold `(2 - 2^-53) 2^1023`.
fn exp_ulp_error(x: f64, y: f64) -> f64 {
    let (k, m) = dd::exp(x);
    if y == f64::INFINITY {
        // (2 - 2^-53) 2^1023 / 2^k against m, for k >= 1023 (m < 1.42 < 2 - 2^-53 below).
        let overflows = k > 1024
            || (k == 1024 && m.sub(Dd::new(1.0 - dd::power_of_two(-54))).hi >= 0.0)
            || (k == 1023 && m.sub(Dd::new(2.0 - dd::power_of_two(-53))).hi >= 0.0);
        return if overflows { 0.0 } else { f64::INFINITY };
    }
    let exponent = if m.hi >= 1.0 { 0 } else { -1 };
    let ulp_exponent = (exponent + k - 52).max(-1074);
    let scaled_ulp = dd::power_of_two(ulp_exponent - k);
    let half = -k / 2;
    let y_scaled = y * dd::power_of_two(half) * dd::power_of_two(-k - half);
    ((y_scaled - m.hi) - m.lo) / scaled_ulp
}

/// The ulp of `y` (positive).
fn ulp_of(y: f64) -> f64 {
    let bits = y.abs().to_bits();
    f64::from_bits(bits + 1) - f64::from_bits(bits)
}

#[derive(Default)]
struct Errors {
    count: usize,
    max_ulp: f64,
    worst: f64,
    differ_from_libm: usize,
    max_from_libm: f64,
    libm_max_ulp: f64,
}

impl Errors {
    /// `ours` and `theirs` (libm's) at `x`, with their errors in ulp.
    fn add(&mut self, x: f64, (ours, error): (f64, f64), (theirs, their_error): (f64, f64)) {
        self.count += 1;
        if !(error.abs() <= self.max_ulp) {
            (self.max_ulp, self.worst) = (error.abs(), x);
        }
        self.libm_max_ulp = self.libm_max_ulp.max(their_error.abs());
        if ours.to_bits() != theirs.to_bits() {
            self.differ_from_libm += 1;
            let apart = if theirs == 0.0 || ours == 0.0 {
                (ours - theirs).abs() / dd::power_of_two(-1022) * dd::power_of_two(52)
            } else {
                (ours - theirs).abs() / ulp_of(theirs.min(ours))
            };
            self.max_from_libm = self.max_from_libm.max(apart);
        }
    }

    /// Print the figures of `function` over the range `name`.
    fn report(&self, function: &str, name: &str) {
        println!(
            "{function} over {name}: {} arguments, max error {:.4} ulp (at {:e}), libm's {:.4} ulp; \
             {} results differ from libm's, by at most {:.0} ulp",
            self.count, self.max_ulp, self.worst, self.libm_max_ulp, self.differ_from_libm, self.max_from_libm,
        );
    }
}

#[test]
fn exp_is_within_an_ulp_over_millions_of_arguments() {
    let n = samples();
    let mut random = Random(0x5eed_0001);
    let ranges: [(&str, Box<dyn Fn(&mut Random) -> f64>); 9] = [
        ("the model's [-30, 30]", Box::new(|r| r.uniform(-30.0, 30.0))),
        ("[-1, 1]", Box::new(|r| r.uniform(-1.0, 1.0))),
        ("the first table cells, |x| < 4 ln2/128", Box::new(|r| r.uniform(-0.0217, 0.0217))),
        ("normal results [-708.39, 709.78]", Box::new(|r| r.uniform(-708.39, 709.78))),
        ("subnormal results [-745.2, -708.3]", Box::new(|r| r.uniform(-745.2, -708.3))),
        ("overflow edge [709.75, 709.8]", Box::new(|r| r.uniform(709.75, 709.8))),
        ("|x| within 2 of 512", Box::new(|r| r.uniform(510.0, 514.0) * if r.next() & 1 == 0 { 1.0 } else { -1.0 })),
        (
            "tiny |x| = 2^[-60, -1]",
            Box::new(|r| {
                let x = dd::power_of_two(-60) * r.uniform(0.0, 59.0).exp2();
                if r.next() & 1 == 0 {
                    x
                } else {
                    -x
                }
            }),
        ),
        (
            "random bits, |x| < 1100",
            Box::new(|r| loop {
                let x = f64::from_bits(r.next());
                if x.abs() < 1100.0 {
                    break x;
                }
            }),
        ),
    ];
    let mut worst_overall: f64 = 0.0;
    for (name, argument) in &ranges {
        let mut errors = Errors::default();
        for _ in 0..n {
            let x = argument(&mut random);
            let (ours, theirs) = (exp(x), libm::exp(x));
            errors.add(x, (ours, exp_ulp_error(x, ours)), (theirs, exp_ulp_error(x, theirs)));
        }
        errors.report("exp", name);
        worst_overall = worst_overall.max(errors.max_ulp);
        assert!(errors.max_ulp <= 0.52, "{name}: {} ulp at {:e}", errors.max_ulp, errors.worst);
        assert!(errors.max_from_libm <= 1.0, "{name}");
    }
    println!("exp: max error {worst_overall:.4} ulp over {} arguments", 9 * n);
}

#[test]
fn exps_special_values_are_exact() {
    assert!(exp(f64::NAN).is_nan());
    assert!(exp(-f64::NAN).is_nan());
    assert_eq!(exp(f64::INFINITY), f64::INFINITY);
    assert_eq!(exp(f64::NEG_INFINITY).to_bits(), 0);
    assert_eq!(exp(0.0), 1.0);
    assert_eq!(exp(-0.0), 1.0);
    assert_eq!(exp(1.0), std::f64::consts::E);
    assert_eq!(exp(std::f64::consts::LN_2), 2.0);
    assert_eq!(exp(f64::MIN_POSITIVE), 1.0);
    assert_eq!(exp(-f64::MIN_POSITIVE), 1.0);
    assert_eq!(exp(f64::from_bits(1)), 1.0);
    assert_eq!(exp(dd::power_of_two(-54)), 1.0);
    assert_eq!(exp(-dd::power_of_two(-54)), 1.0);
    // 2^-53 lies just past the midpoint 1 + 2^-53: not correctly rounded (0.5 ulp), but within bound.
    assert!(exp_ulp_error(dd::power_of_two(-53), exp(dd::power_of_two(-53))) <= 0.52);
    assert_eq!(exp(f64::MAX), f64::INFINITY);
    assert_eq!(exp(f64::MIN).to_bits(), 0);
    assert_eq!(exp(1024.0), f64::INFINITY);
    assert_eq!(exp(-1024.0).to_bits(), 0);
    assert_eq!(exp(1100.0), f64::INFINITY);
    assert_eq!(exp(-1100.0).to_bits(), 0);
    // The last finite result and the first infinite one.
    assert_eq!(exp(709.782712893384), 1.7976931348622732e308);
    assert_eq!(exp(709.7827128933841), f64::INFINITY);
    // Gradual underflow: the smallest subnormal, then zero; the normal boundary.
    assert_eq!(exp(-745.1332191019411).to_bits(), 1);
    assert_eq!(exp(-745.1332191019412).to_bits(), 0);
    assert_eq!(exp(-708.3964185322641), 2.2250738585072626e-308);
    // Around the edges: within 0.52 ulp, and within 1 ulp of libm (the same side of the
    // overflow and underflow thresholds).
    let edges = [0.0, 512.0, -512.0, 709.782712893384, -708.3964185322641, -745.1332191019411, -744.44, -740.0];
    for edge in edges {
        let mut x = edge;
        for _ in 0..2000 {
            let (ours, theirs) = (exp(x), libm::exp(x));
            assert!(ours == theirs || (ours - theirs).abs() <= ulp_of(ours.min(theirs)), "{x:e}");
            assert!(exp_ulp_error(x, exp(x)).abs() <= 0.52, "{x:e}");
            x = f64::from_bits(x.to_bits() + 1);
        }
    }
    for k in -1074i32..1024 {
        // The arguments of the results 2^k, and powers of two as arguments.
        let x = k as f64 * std::f64::consts::LN_2;
        assert!(exp_ulp_error(x, exp(x)).abs() <= 0.52, "{x:e}");
    }
    for j in -60..10 {
        for x in [dd::power_of_two(j), -dd::power_of_two(j)] {
            assert!(exp_ulp_error(x, exp(x)).abs() <= 0.52, "{x:e}");
        }
    }
}

/// The table entry `i` of [`ln`]: for the midpoint `c` of cell `i`, the bits of `1/c`
/// rounded, of `-ln(1/c)` rounded to a multiple of 2^-43 and of the rest plus `t`, and of
/// `t = c (1/c) - 1`.
fn ln_table_entry(i: usize) -> [u64; 4] {
    let c = f64::from_bits(LN_OFFSET + ((i as u64) << (52 - LN_TABLE_BITS)) + ((LN_CELL_MASK + 1) >> 1));
    let invc = 1.0 / c;
    let product = two_product(c, invc);
    let t = (product.hi - 1.0) + product.lo;
    let logc = dd::ln(invc).neg();
    let grid = dd::power_of_two(43);
    let logc_hi = (logc.hi * grid).round() / grid;
    let logc_lo = logc.sub(Dd::new(logc_hi)).to_f64();
    [invc.to_bits(), logc_hi.to_bits(), (logc_lo + t).to_bits(), t.to_bits()]
}

#[test]
fn the_ln_table_is_recomputed_bit_for_bit() {
    let table: Vec<[u64; 4]> = (0..128).map(ln_table_entry).collect();
    if table[..] != LN_TABLE[..] {
        let mut text = String::from("pub const LN_TABLE: [[u64; 4]; 128] = [\n");
        for [a, b, c, d] in &table {
            text += &format!("    [0x{a:016x}, 0x{b:016x}, 0x{c:016x}, 0x{d:016x}],\n");
        }
        text += "];\n";
        panic!("src/math/ln_table.rs differs from its computation; recomputed:\n{text}");
    }
}

#[test]
fn the_ln_tables_logarithms_agree_with_an_independent_computation() {
    // e^(-ln(1/c)) (1/c) = 1 within 2^-95, by the reference's series (not its Newton).
    for (i, [invc, hi, lo_and_t, t]) in LN_TABLE.iter().enumerate() {
        let [invc, hi, lo_and_t, t] = [invc, hi, lo_and_t, t].map(|b| f64::from_bits(*b));
        let logc = Dd::new(hi).add(Dd::new(lo_and_t - t));
        let residual = dd::exp_reduced(logc.neg()).sub(Dd::new(invc)).to_f64() / invc;
        assert!(residual.abs() < dd::power_of_two(-95), "{i}: {residual:e}");
        assert_eq!((hi * dd::power_of_two(43)).fract(), 0.0, "{i}");
        assert!(t.abs() <= dd::power_of_two(-53), "{i}");
    }
    let ln2 = dd::ln2();
    assert_eq!(LN_LN2_HI.to_bits() & 0x3ff, 0);
    assert_eq!(LN_LN2_LO, ln2.sub(Dd::new(LN_LN2_HI)).to_f64());
}

/// The error of `y`, the computed `ln x`, in ulp of the exact value.
fn ln_ulp_error(x: f64, y: f64) -> f64 {
    let exact = dd::ln(x);
    if exact.hi == 0.0 {
        return if y == 0.0 { 0.0 } else { f64::INFINITY };
    }
    ((y - exact.hi) - exact.lo) / ulp_of(exact.hi)
}

#[test]
fn ln_is_within_an_ulp_over_millions_of_arguments() {
    let n = samples();
    let mut random = Random(0x5eed_0002);
    let log_uniform = |r: &mut Random, low: f64, high: f64| (r.uniform(low.log2(), high.log2())).exp2();
    let ranges: [(&str, Box<dyn Fn(&mut Random) -> f64>); 7] = [
        ("the model's gaps [1e-10, 1e-2]", Box::new(move |r| log_uniform(r, 1e-10, 1e-2))),
        ("[1e-3, 1e3]", Box::new(move |r| log_uniform(r, 1e-3, 1e3))),
        ("[0.5, 2]", Box::new(|r| r.uniform(0.5, 2.0))),
        ("around 1, [1 - 2^-4, 1 + 0.07] (libm)", Box::new(|r| r.uniform(0.9375, 1.07))),
        ("[0.6875, 1.375] off 1, k = 0", Box::new(|r| r.uniform(0.6875, 1.375))),
        ("subnormals", Box::new(|r| f64::from_bits(r.next() % (1 << 52)))),
        ("random bits, positive", Box::new(|r| f64::from_bits(r.next() >> 1))),
    ];
    let mut worst_overall: f64 = 0.0;
    for (name, argument) in &ranges {
        let mut errors = Errors::default();
        for _ in 0..n {
            let x = argument(&mut random);
            if !(x > 0.0 && x.is_finite()) {
                continue;
            }
            let (ours, theirs) = (ln(x), libm::log(x));
            errors.add(x, (ours, ln_ulp_error(x, ours)), (theirs, ln_ulp_error(x, theirs)));
        }
        errors.report("ln", name);
        worst_overall = worst_overall.max(errors.max_ulp);
        assert!(errors.max_ulp <= 0.6, "{name}: {} ulp at {:e}", errors.max_ulp, errors.worst);
        assert!(errors.max_from_libm <= 1.0, "{name}");
    }
    println!("ln: max error {worst_overall:.4} ulp over {} arguments", 7 * n);
}

#[test]
fn lns_special_values_are_exact() {
    assert_eq!(ln(0.0), f64::NEG_INFINITY);
    assert_eq!(ln(-0.0), f64::NEG_INFINITY);
    assert!(ln(-1.0).is_nan());
    assert!(ln(-f64::from_bits(1)).is_nan());
    assert!(ln(f64::NEG_INFINITY).is_nan());
    assert!(ln(f64::NAN).is_nan());
    assert!(ln(-f64::NAN).is_nan());
    assert_eq!(ln(f64::INFINITY), f64::INFINITY);
    assert_eq!(ln(1.0).to_bits(), 0);
    assert_eq!(ln(2.0), std::f64::consts::LN_2);
    assert_eq!(ln(std::f64::consts::E), 1.0);
    assert_eq!(ln(f64::from_bits(1)), -744.4400719213812);
    assert_eq!(ln(f64::MAX), 709.782712893384);
    assert_eq!(ln(f64::MIN_POSITIVE), -708.3964185322641);
    // Around the cells' edges, the ends of the range near 1, powers of two and the extremes.
    let mut edges: Vec<f64> = (0..=128u64).map(|i| f64::from_bits(LN_OFFSET + (i << (52 - LN_TABLE_BITS)))).collect();
    edges.extend([0.9375, 1.0 + 0.0647, 1.0, f64::MIN_POSITIVE, f64::from_bits(1), f64::MAX / 2.0, 1e-300]);
    let cells_and_ends = edges.len();
    edges.extend((-1074..1024).step_by(7).map(|k| 2f64.powi(k)));
    for (j, edge) in edges.into_iter().enumerate() {
        let width = if j < cells_and_ends { 300 } else { 20 };
        let mut x = f64::from_bits(edge.to_bits().saturating_sub(width).max(1));
        for _ in 0..2 * width {
            if x.is_finite() {
                let (ours, theirs) = (ln(x), libm::log(x));
                assert!(ln_ulp_error(x, ours).abs() <= 0.6, "{x:e}");
                assert!(ours == theirs || (ours - theirs).abs() <= ulp_of(ours.min(theirs)), "{x:e}");
            }
            x = f64::from_bits(x.to_bits() + 1);
        }
    }
}
