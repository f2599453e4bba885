//! The transcendental functions of the model and the solver, the one place they come from
//! (at the crate root, not in `model/`, because the solver must not depend on the model):
//! [`exp`] and [`ln`] implemented here from tables (the hot ones), the others from the
//! pure-Rust [`libm`] crate (a port of musl's / FreeBSD's libm), never the platform's C
//! library (issue 12, item 8).
//!
//! Why: `f64::exp`, `ln`, `powf`, `sin`, `cos`, `tan`, `atan`, ... compile to calls into
//! the C library, and glibc's x86-64 libm picks a variant of each at load time from the
//! CPU's features (`__exp_fma`, `__log_fma`, `__pow_fma`, `__sin_fma`, `__tan_avx2`, ...:
//! the same algorithms with and without fused multiply-adds). They differ in the last bit
//! for some arguments, and the ring pack's dynamics amplify a last bit into other settled
//! figures: the paper study rerun on another x86-64 host gave reference blow-by 1.0297
//! against 1.0291 mg and periodicity after 10 cycles instead of 8. The `libm` crate and the
//! exp and ln here are plain Rust arithmetic compiled into this library, so the same binary gives the same
//! bits on every host, and the same source on every target with IEEE doubles.
//! One host can show it: glibc's tunable `GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX2,-FMA` makes
//! it take the plain variants, and with glibc's functions the reference benchmark then
//! takes other step counts (1 060 against 1 061 a cycle) and the 10-cycle run of
//! `tests/bitwise_reference.rs` ends 1e-4 apart; with these functions both are the same.
//!
//! What stays on the hardware, because it cannot differ between CPUs:
//! - `+ - * /` and `sqrt` (correctly rounded by IEEE 754; Rust does not contract
//!   `a * b + c` into a fused multiply-add, and x86-64 has no x87 excess precision);
//! - `abs`, `floor`, `round`, `rem_euclid`, `min`, `max`, `to_radians` (exact, or one
//!   multiplication by a constant);
//! - `powi` with the small constant exponents used here: LLVM expands it into
//!   multiplications by repeated squaring (and a variable exponent calls compiler-rt's
//!   `__powidf2`, the same squaring loop in plain code, no CPU dispatch).
//!
//! `mul_add` is not used. Were it needed, `libm::fma` dispatches at run time between the
//! `vfmadd` instruction and a software fma, but both are correctly rounded, so the bits
//! agree. nalgebra's only run-time dispatch (`matrixmultiply`'s AVX/FMA kernels) is reached
//! only by products of dynamically sized matrices; the model and the solver use
//! statically sized ones (`SMatrix`, `SVector`) only, whose products are plain loops.
//!
//! `tests/portable_arithmetic.rs` fails if a transcendental method (`.exp()`, `.ln()`,
//! `.powf(`, `.sin_cos()`, ...) appears in `src/model`, `src/solver`, `src/reference.rs` or
//! `src/diagnostics.rs` outside this file; `tests/bitwise_reference.rs` compares a 10-cycle
//! reference run with bits checked in.
//!
//! Cost: `libm`'s exp and log are the older FreeBSD algorithms (exp a rational
//! approximation with a division, where glibc reads a table). The right-hand side calls exp
//! three times for the oil's pressure factor (`PackConstants::face_inputs`), ln three times
//! for the film tables' gap axis (`FaceTable::locate`) and exp twice per ring in asperity
//! contact (`FaceTable::contact_terms`), and the Jacobian pass the same on dual numbers: so
//! [`exp`] and [`ln`] here are the table-based algorithms of ARM's optimized-routines
//! (glibc 2.28+, musl) written without fused multiply-adds, with tables computed in
//! double-double arithmetic (`src/math/exp_table.rs`, `src/math/ln_table.rs`, recomputed bit
//! for bit by the tests). Measured (`examples/math_cost.rs`, a throughput / latency loop,
//! this machine, shared): exp 3.4 / 13-15 ns a call against libm's 7.0 / 32 and glibc's
//! 4.9 / 12.5-14; ln 5.8 / 24 against libm's 5.8 / 24-26 and glibc's 3.6-3.8 / 14.5 (ln's
//! latency loop is dominated by its own chain). Accuracy (`src/math/tests.rs`, against a
//! double-double reference, 90 and 70 million arguments): exp within 0.513 ulp (libm's
//! 0.91), ln within 0.551 ulp on its table path and 0.572 near 1, where it is `libm::log`
//! (libm's elsewhere: 0.85); special values exact.
//! End to end (`examples/rhs_cost.rs`): a right-hand side 10 % faster than with libm's
//! exp and log (223-258 against 252-289 ns), a Jacobian 6 %, the three films 19 %
//! (122-130 against 155-158 ns), glibc's functions another 2-5 %; the reference benchmark
//! 2.0 % (medians of 40 alternating rounds). pow and sincos run once per step: `libm`'s.

/// `e^x`, within 0.52 ulp of the exact value (measured: see the tests), from a table of
/// `2^(i/128)` and a polynomial; the special values as IEEE 754 has them (`e^NaN` is NaN,
/// `e^inf = inf`, `e^-inf = 0`, `e^±0 = 1`, overflow to `inf`, gradual underflow through the
/// subnormals to `0`).
///
/// The algorithm of ARM's optimized-routines (glibc 2.28 and later, musl): `x = k ln 2 / 128
/// + r` with an integer `k` and `|r| <= ln 2 / 256` (a little more: `k` comes from a rounded
/// product), and `e^x = 2^(k / 128) e^r = 2^(k >> 7) 2^((k & 127) / 128) e^r`: the power of two goes into the
/// exponent bits, `2^(i/128)` comes from [`EXP_TABLE`] as a double and its rounding error,
/// `e^r - 1` from its Taylor polynomial of degree 5 (truncation error below 2^-60 of the
/// result). Plain `+ - *` and bit manipulation, no division, no fused multiply-add:
/// `k` times the high part of ln 2 / 128 (36 bits) is a multiple of 2^-43 below 1024, so
/// exact, and `x` minus it is exact (Sterbenz), so the reduction's only rounding is the low
/// part's. The result is one rounding of `scale + scale * tmp`.
#[inline]
pub fn exp(x: f64) -> f64 {
    const TOP_TINY: u32 = 0x3c9; // top12(2^-54)
    const TOP_LARGE: u32 = 0x408; // top12(512)
    const TOP_HUGE: u32 = 0x409; // top12(1024)
    let abstop = ((x.to_bits() >> 52) & 0x7ff) as u32;
    let mut large = false;
    if abstop.wrapping_sub(TOP_TINY) >= TOP_LARGE - TOP_TINY {
        if abstop < TOP_TINY {
            // |x| < 2^-54 (and 0): e^x rounds to 1.
            return 1.0 + x;
        }
        if abstop >= TOP_HUGE {
            if x == f64::NEG_INFINITY {
                return 0.0;
            }
            if abstop == 0x7ff {
                return 1.0 + x; // NaN, +inf
            }
            return if x < 0.0 { 0.0 } else { f64::INFINITY };
        }
        // 512 <= |x| < 1024: the scale's exponent may leave the normal range.
        large = true;
    }
    let z = EXP_INV_LN2_N * x;
    // Round to the nearest integer by the 1.5 * 2^52 shift: k in the low bits of `kd`.
    let kd = z + EXP_SHIFT;
    let ki = kd.to_bits();
    let kd = kd - EXP_SHIFT;
    let r = x + kd * EXP_NEG_LN2_HI_N + kd * EXP_NEG_LN2_LO_N;
    let [tail_bits, scale_bits] = EXP_TABLE[(ki % EXP_N) as usize];
    let tail = f64::from_bits(tail_bits);
    let sbits = scale_bits.wrapping_add(ki << (52 - EXP_TABLE_BITS));
    let r2 = r * r;
    let tmp = tail + r + r2 * (EXP_C2 + r * EXP_C3) + r2 * r2 * (EXP_C4 + r * EXP_C5);
    if large {
        return exp_outside_normal_scale(tmp, sbits, ki);
    }
    let scale = f64::from_bits(sbits);
    scale + scale * tmp
}

/// [`exp`] for `512 <= |x| < 1024`, where `scale = 2^(k/128)` may overflow or be subnormal.
#[cold]
fn exp_outside_normal_scale(tmp: f64, sbits: u64, ki: u64) -> f64 {
    if ki & 0x8000_0000 == 0 {
        // k > 0: the scale's exponent overflowed by at most 460; 2^1009 * y rounds once
        // (y is rounded in the normal range, the product is exact or infinite).
        let scale = f64::from_bits(sbits.wrapping_sub(1009 << 52));
        return f64::from_bits((1009 + 1023) << 52) * (scale + scale * tmp);
    }
    // k < 0: the result may be subnormal. 2^-1022 * y for a y below 1 would round y twice
    // (to 53 bits, then to the subnormal grid): round it once, to the grid 2^-52 of
    // 1 + y, which 2^-1022 maps onto the subnormals' grid 2^-1074 exactly.
    let scale = f64::from_bits(sbits.wrapping_add(1022 << 52));
    let mut y = scale + scale * tmp;
    if y < 1.0 {
        let lo = scale - y + scale * tmp;
        let hi = 1.0 + y;
        let lo = 1.0 - hi + y + lo;
        y = (hi + lo) - 1.0;
    }
    f64::from_bits(1 << 52) * y
}

const EXP_TABLE_BITS: u32 = 7;
const EXP_N: u64 = 1 << EXP_TABLE_BITS;
/// 128 / ln 2 (`LOG2_E` is the correctly rounded 1 / ln 2; times 128 is exact).
const EXP_INV_LN2_N: f64 = std::f64::consts::LOG2_E * EXP_N as f64;
/// 1.5 * 2^52: adding it rounds `z` (|z| < 2^51) to an integer held in the low mantissa bits.
const EXP_SHIFT: f64 = 6755399441055744.0;
/// -ln 2 / 128 split: the high part is `LN_2` with its low 17 mantissa bits cleared (36
/// significant bits: `k * hi` is exact for |k| < 2^18, and a multiple of 2^-43 below 2^10),
/// the low part the rest of ln 2 / 128 rounded (checked against a double-double ln 2 in
/// the tests).
const EXP_NEG_LN2_HI_N: f64 = -f64::from_bits(std::f64::consts::LN_2.to_bits() & !0x1ffff) / EXP_N as f64;
const EXP_NEG_LN2_LO_N: f64 = -1.286_402_311_163_834_6e-14;
/// Taylor coefficients of `e^r - 1 - r`: the truncation error at |r| = ln 2 / 256 is
/// r^6 / 720 < 2^-60.
const EXP_C2: f64 = 0.5;
const EXP_C3: f64 = 1.0 / 6.0;
const EXP_C4: f64 = 1.0 / 24.0;
const EXP_C5: f64 = 1.0 / 120.0;

mod exp_table;
pub use exp_table::EXP_TABLE;

/// Natural logarithm, within 0.58 ulp (measured: 0.551 on the table path, 0.572 near 1 where
/// it is `libm::log`; see the tests); `ln` of a negative number
/// or NaN is NaN, `ln ±0 = -inf`, `ln inf = inf`, subnormals normalised.
///
/// Table-based like ARM's optimized-routines `log` (glibc 2.28 and later): `x = 2^k z` with
/// `z` in `[0.6875, 1.375)`, cut into 128 cells; `c` the cell's midpoint (exact in few bits,
/// so `z - c` is exact) and [`LN_TABLE`] its `1/c` rounded, `-ln(1/c)` in two parts and
/// `t = c (1/c) - 1`. Then `ln x = k ln 2 - ln(1/c) + ln(1 + r)` with `r = (z - c)/c` computed
/// as `(z - c) (1/c) + t` (one rounding, the `t` carried in the low part) and `ln(1 + r) - r`
/// by its Taylor polynomial of degree 7 (`|r| < 2^-8`: truncation below 2^-67). The high
/// parts `k ln2_hi - ln(1/c)_hi` are multiples of 2^-43 and add exactly, `+ r` is one rounding
/// whose error is kept. Close to 1 (`1 - 2^-4 <= x < 1 + 0.0647`), where `ln x` is small and
/// that sum would cancel, it is `libm::log`: plain arithmetic too, within 1 ulp. `+ - *` and
/// bit manipulation only on the table path, no fused multiply-add.
#[inline]
pub fn ln(x: f64) -> f64 {
    const NEAR_ONE_LOW: u64 = 0x3fee_0000_0000_0000; // 1 - 2^-4
    const NEAR_ONE_HIGH: u64 = 0x3ff1_0900_0000_0000; // 1 + 0x1.09p-4
    let mut ix = x.to_bits();
    if ix.wrapping_sub(NEAR_ONE_LOW) < NEAR_ONE_HIGH - NEAR_ONE_LOW {
        return libm::log(x);
    }
    let top = ix >> 48;
    if top.wrapping_sub(0x0010) >= 0x7ff0 - 0x0010 {
        // Not a positive normal number.
        if ix << 1 == 0 {
            return f64::NEG_INFINITY;
        }
        if x == f64::INFINITY {
            return x;
        }
        if top & 0x8000 != 0 || top & 0x7ff0 == 0x7ff0 {
            return f64::NAN; // negative, NaN
        }
        // Subnormal: normalise (the exponent bits may go below zero: k takes them).
        ix = (x * f64::from_bits((1023 + 52) << 52)).to_bits().wrapping_sub(52 << 52);
    }
    let tmp = ix.wrapping_sub(LN_OFFSET);
    let i = ((tmp >> (52 - LN_TABLE_BITS)) % (1 << LN_TABLE_BITS)) as usize;
    let k = (tmp as i64 >> 52) as f64;
    let iz = ix.wrapping_sub(tmp & (0xfff << 52));
    let z = f64::from_bits(iz);
    let c = f64::from_bits((iz & !LN_CELL_MASK) | (LN_CELL_MASK + 1) >> 1);
    let [invc, logc_hi, logc_lo_and_t, t] = LN_TABLE[i].map(f64::from_bits);
    let r = (z - c) * invc;
    let w = k * LN_LN2_HI + logc_hi;
    let hi = w + r;
    let lo = (w - hi + r) + (k * LN_LN2_LO + logc_lo_and_t - t * r);
    let r2 = r * r;
    let polynomial = r2 * -0.5 + r * r2 * (LN_A3 + r * LN_A4 + r2 * (LN_A5 + r * LN_A6 + r2 * LN_A7));
    hi + (lo + polynomial)
}

const LN_TABLE_BITS: u32 = 7;
/// The bit pattern of 0.6875, where the cells of `z` start.
const LN_OFFSET: u64 = 0x3fe6_0000_0000_0000;
/// The low bits of `z` inside its cell.
const LN_CELL_MASK: u64 = (1 << (52 - LN_TABLE_BITS)) - 1;
/// ln 2 split: the high part with its low 10 mantissa bits cleared (a multiple of 2^-43,
/// `k ln2_hi` exact), the low part the rest, rounded (both checked in the tests).
const LN_LN2_HI: f64 = f64::from_bits(std::f64::consts::LN_2.to_bits() & !0x3ff);
const LN_LN2_LO: f64 = 5.497_923_018_708_371e-14;
const LN_A3: f64 = 1.0 / 3.0;
const LN_A4: f64 = -0.25;
const LN_A5: f64 = 0.2;
const LN_A6: f64 = -1.0 / 6.0;
const LN_A7: f64 = 1.0 / 7.0;

mod ln_table;
pub use ln_table::LN_TABLE;

/// Base-2 logarithm.
#[inline]
pub fn log2(x: f64) -> f64 {
    libm::log2(x)
}

/// `x^y`.
#[inline]
pub fn powf(x: f64, y: f64) -> f64 {
    libm::pow(x, y)
}

#[inline]
pub fn sin(x: f64) -> f64 {
    libm::sin(x)
}

#[inline]
pub fn cos(x: f64) -> f64 {
    libm::cos(x)
}

/// `(sin x, cos x)` from one argument reduction.
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    libm::sincos(x)
}

#[inline]
pub fn tan(x: f64) -> f64 {
    libm::tan(x)
}

#[inline]
pub fn atan(x: f64) -> f64 {
    libm::atan(x)
}

#[cfg(test)]
mod double_double;
#[cfg(test)]
mod tests;
