//! The transcendental functions of the model and the solver, the one place they come from
//! (at the crate root, not in `model/`, because the solver must not depend on the model):
//! the pure-Rust [`libm`] crate (a port of musl's / FreeBSD's libm), never the
//! platform's C library (issue 12, item 8).
//!
//! Why: `f64::exp`, `ln`, `powf`, `sin`, `cos`, `tan`, `atan`, ... compile to calls into
//! the C library, and glibc's x86-64 libm picks a variant of each at load time from the
//! CPU's features (`__exp_fma`, `__log_fma`, `__pow_fma`, `__sin_fma`, `__tan_avx2`, ...:
//! the same algorithms with and without fused multiply-adds). They differ in the last bit
//! for some arguments, and the ring pack's dynamics amplify a last bit into other settled
//! figures: the paper study rerun on another x86-64 host gave reference blow-by 1.0297
//! against 1.0291 mg and periodicity after 10 cycles instead of 8. The `libm` crate is
//! plain Rust arithmetic compiled into this library, so the same binary gives the same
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
//! Cost: `libm`'s exp and pow are the older FreeBSD algorithms (a rational approximation
//! with a division, where glibc reads a table): per call exp 11.6 against 4.8 ns, ln 8.4
//! against 6.8, pow 52 against 18, sincos 9.3 against 14 (a throughput loop, this
//! machine). The right-hand side calls exp three times for the oil's pressure factor
//! (`PackConstants::face_inputs`), ln three times for the film tables' gap axis
//! (`FaceTable::locate`) and exp twice per ring in asperity contact
//! (`FaceTable::contact_terms`), and the Jacobian pass the same on dual numbers; pow and
//! sincos run once per step. Over the reference benchmark that is about 5 % of the wall
//! time (10 cycles: 15.2 against 15.9 ms, medians of the fastest of 15 runs).

/// `e^x`.
#[inline]
pub fn exp(x: f64) -> f64 {
    libm::exp(x)
}

/// Natural logarithm.
#[inline]
pub fn ln(x: f64) -> f64 {
    libm::log(x)
}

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
mod tests {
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
}
