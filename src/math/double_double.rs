//! Double-double arithmetic (Dekker 1971, Knuth's two-sum), the reference of the tests of
//! `src/math.rs`: a value is an unevaluated sum `hi + lo` with `|lo| <= ulp(hi) / 2`,
//! about 106 bits. Only `+ - * /` and `sqrt` of `f64`, no fused multiply-add (Veltkamp's
//! split instead), so the tables computed from it are the same on every host.

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dd {
    pub hi: f64,
    pub lo: f64,
}

/// `a + b` exactly (Knuth).
pub fn two_sum(a: f64, b: f64) -> Dd {
    let s = a + b;
    let bb = s - a;
    Dd { hi: s, lo: (a - (s - bb)) + (b - bb) }
}

/// `a + b` exactly when `|a| >= |b|` (Dekker).
fn quick_two_sum(a: f64, b: f64) -> Dd {
    let s = a + b;
    Dd { hi: s, lo: b - (s - a) }
}

/// Veltkamp's split into two halves of 26 bits each.
fn split(a: f64) -> (f64, f64) {
    let c = 134_217_729.0 * a;
    let hi = c - (c - a);
    (hi, a - hi)
}

/// `a * b` exactly (Dekker), without a fused multiply-add.
pub fn two_product(a: f64, b: f64) -> Dd {
    let p = a * b;
    let (ah, al) = split(a);
    let (bh, bl) = split(b);
    Dd { hi: p, lo: ((ah * bh - p) + ah * bl + al * bh) + al * bl }
}

impl Dd {
    pub const fn new(value: f64) -> Self {
        Dd { hi: value, lo: 0.0 }
    }

    pub fn add(self, other: Dd) -> Dd {
        let s = two_sum(self.hi, other.hi);
        let t = two_sum(self.lo, other.lo);
        let u = quick_two_sum(s.hi, s.lo + t.hi);
        quick_two_sum(u.hi, u.lo + t.lo)
    }

    pub fn neg(self) -> Dd {
        Dd { hi: -self.hi, lo: -self.lo }
    }

    pub fn sub(self, other: Dd) -> Dd {
        self.add(other.neg())
    }

    pub fn mul(self, other: Dd) -> Dd {
        let p = two_product(self.hi, other.hi);
        quick_two_sum(p.hi, p.lo + (self.hi * other.lo + self.lo * other.hi))
    }

    pub fn mul_f64(self, b: f64) -> Dd {
        let p = two_product(self.hi, b);
        quick_two_sum(p.hi, p.lo + self.lo * b)
    }

    pub fn div(self, other: Dd) -> Dd {
        let q1 = self.hi / other.hi;
        let r = self.sub(other.mul_f64(q1));
        let q2 = r.hi / other.hi;
        let r = r.sub(other.mul_f64(q2));
        let q3 = r.hi / other.hi;
        quick_two_sum(q1, q2).add(Dd::new(q3))
    }

    pub fn sqrt(self) -> Dd {
        let s = self.hi.sqrt();
        let e = self.sub(two_product(s, s));
        quick_two_sum(s, e.hi / (2.0 * s))
    }

    /// Multiplication by `2^n`: exact while the parts stay normal.
    pub fn scale(self, n: i32) -> Dd {
        let p = power_of_two(n);
        Dd { hi: self.hi * p, lo: self.lo * p }
    }

    pub fn to_f64(self) -> f64 {
        self.hi + self.lo
    }
}

/// `2^n` for `-1022 <= n <= 1023`.
pub fn power_of_two(n: i32) -> f64 {
    assert!((-1022..=1023).contains(&n), "2^{n}");
    f64::from_bits(((n + 1023) as u64) << 52)
}

/// ln 2 from the series `2 atanh(1/3) = sum 2 / ((2j + 1) 3^(2j+1))`, to about 2^-104.
pub fn ln2() -> Dd {
    let ninth = Dd::new(1.0).div(Dd::new(9.0));
    let mut power = Dd::new(1.0).div(Dd::new(3.0));
    let mut sum = Dd::new(0.0);
    for j in 0..40 {
        sum = sum.add(power.div(Dd::new((2 * j + 1) as f64)));
        power = power.mul(ninth);
    }
    sum.mul_f64(2.0)
}

/// `e^r` for `|r| <= 0.36`: Taylor series of `e^(r / 256)` squared eight times.
pub fn exp_reduced(r: Dd) -> Dd {
    let small = r.scale(-8);
    let mut term = Dd::new(1.0);
    let mut sum = Dd::new(1.0);
    for n in 1..=14 {
        term = term.mul(small).div(Dd::new(n as f64));
        sum = sum.add(term);
    }
    for _ in 0..8 {
        sum = sum.mul(sum);
    }
    sum
}

/// `e^x = 2^k * m` for a finite `x` with `|x| < 1100`: `(k, m)` with `m` in `[0.7, 1.42]`
/// to about 2^-96 relative (the reduction's `k ln 2` is carried to 2^-106 of `ln 2`).
pub fn exp(x: f64) -> (i32, Dd) {
    let ln2 = ln2();
    let k = (x / ln2.hi).round();
    let r = Dd::new(x).sub(ln2.mul_f64(k));
    (k as i32, exp_reduced(r))
}

/// `ln x` for a positive normal or subnormal `x`: `k ln 2 + ln m` with `m` in
/// `[0.75, 1.5)` and `ln m = 2 atanh(s)`, `s = (m - 1) / (m + 1)` (`|s| <= 0.2`), by its
/// series: to about 2^-104 of the result (and of `ln 2` for `k != 0`).
pub fn ln(x: f64) -> Dd {
    assert!(x > 0.0 && x.is_finite());
    let (mut mantissa, mut k) = (x, 0);
    if mantissa < power_of_two(-1000) {
        mantissa *= power_of_two(100);
        k -= 100;
    }
    let bits = mantissa.to_bits();
    let exponent = ((bits >> 52) & 0x7ff) as i32 - 1023;
    mantissa = f64::from_bits((bits & ((1 << 52) - 1)) | (1023 << 52));
    k += exponent;
    if mantissa >= 1.5 {
        mantissa *= 0.5;
        k += 1;
    }
    let s = Dd::new(mantissa - 1.0).div(two_sum(mantissa, 1.0));
    let s2 = s.mul(s);
    let mut power = s;
    let mut sum = Dd::new(0.0);
    for j in 0..36 {
        sum = sum.add(power.div(Dd::new((2 * j + 1) as f64)));
        power = power.mul(s2);
    }
    ln2().mul_f64(k as f64).add(sum.mul_f64(2.0))
}
