//! Forward-mode automatic differentiation for the film's Jacobian entries: a value with
//! its gradient in four directions, and the [`Scalar`] trait that lets one function run on
//! plain `f64` (the right-hand side) or on [`Dual`] (its partial derivatives, exact for
//! the interpolated tables, without the five extra evaluations of one-sided differences).

// The product and quotient rules look like the wrong operator to clippy.
#![allow(clippy::suspicious_arithmetic_impl)]

use std::ops::{Add, Div, Mul, Neg, Sub};

use crate::math;

/// Arithmetic the film evaluation needs.
pub trait Scalar:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
    + Mul<f64, Output = Self>
    + Div<f64, Output = Self>
{
    fn constant(value: f64) -> Self;
    fn value(self) -> f64;
    fn ln(self) -> Self;
    fn exp(self) -> Self;
}

impl Scalar for f64 {
    #[inline(always)]
    fn constant(value: f64) -> Self {
        value
    }
    #[inline(always)]
    fn value(self) -> f64 {
        self
    }
    #[inline(always)]
    fn ln(self) -> Self {
        math::ln(self)
    }
    #[inline(always)]
    fn exp(self) -> Self {
        math::exp(self)
    }
}

/// Number of directions of a [`Dual`].
pub const DIRECTIONS: usize = 4;

/// A value and its partial derivatives.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dual {
    pub value: f64,
    pub gradient: [f64; DIRECTIONS],
}

impl Dual {
    /// The independent variable `direction` at `value`.
    pub fn variable(value: f64, direction: usize) -> Self {
        let mut gradient = [0.0; DIRECTIONS];
        gradient[direction] = 1.0;
        Self { value, gradient }
    }

    fn map(self, value: f64, slope: f64) -> Self {
        Self { value, gradient: self.gradient.map(|g| g * slope) }
    }
}

impl Scalar for Dual {
    fn constant(value: f64) -> Self {
        Self { value, gradient: [0.0; DIRECTIONS] }
    }
    fn value(self) -> f64 {
        self.value
    }
    fn ln(self) -> Self {
        self.map(math::ln(self.value), 1.0 / self.value)
    }
    fn exp(self) -> Self {
        let value = math::exp(self.value);
        self.map(value, value)
    }
}

impl Add for Dual {
    type Output = Self;
    fn add(self, other: Self) -> Self {
        Self {
            value: self.value + other.value,
            gradient: std::array::from_fn(|k| self.gradient[k] + other.gradient[k]),
        }
    }
}

impl Sub for Dual {
    type Output = Self;
    fn sub(self, other: Self) -> Self {
        Self {
            value: self.value - other.value,
            gradient: std::array::from_fn(|k| self.gradient[k] - other.gradient[k]),
        }
    }
}

impl Mul for Dual {
    type Output = Self;
    fn mul(self, other: Self) -> Self {
        Self {
            value: self.value * other.value,
            gradient: std::array::from_fn(|k| self.gradient[k] * other.value + self.value * other.gradient[k]),
        }
    }
}

impl Div for Dual {
    type Output = Self;
    fn div(self, other: Self) -> Self {
        // The value divided as plain numbers are (the two paths must agree bit for bit),
        // the gradient multiplied by the inverse: five divisions in a row were a tenth of
        // the film's derivative pass.
        let inverse = 1.0 / other.value;
        let value = self.value / other.value;
        Self { value, gradient: std::array::from_fn(|k| (self.gradient[k] - value * other.gradient[k]) * inverse) }
    }
}

impl Neg for Dual {
    type Output = Self;
    fn neg(self) -> Self {
        Self { value: -self.value, gradient: self.gradient.map(|g| -g) }
    }
}

impl Add<f64> for Dual {
    type Output = Self;
    fn add(self, other: f64) -> Self {
        Self { value: self.value + other, gradient: self.gradient }
    }
}

impl Sub<f64> for Dual {
    type Output = Self;
    fn sub(self, other: f64) -> Self {
        Self { value: self.value - other, gradient: self.gradient }
    }
}

impl Mul<f64> for Dual {
    type Output = Self;
    fn mul(self, other: f64) -> Self {
        Self { value: self.value * other, gradient: self.gradient.map(|g| g * other) }
    }
}

impl Div<f64> for Dual {
    type Output = Self;
    fn div(self, other: f64) -> Self {
        let inverse = 1.0 / other;
        Self { value: self.value / other, gradient: self.gradient.map(|g| g * inverse) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derivatives_of_a_composite_match_the_hand_calculation() {
        // f(x, y) = exp(x) ln(y) / (x - y) + 3 x at (0.5, 2).
        let x = Dual::variable(0.5, 0);
        let y = Dual::variable(2.0, 1);
        let f = Scalar::exp(x) * Scalar::ln(y) / (x - y) + x * 3.0;
        let (xv, yv) = (0.5f64, 2.0f64);
        let d = xv - yv;
        let dfdx = math::exp(xv) * math::ln(yv) / d - math::exp(xv) * math::ln(yv) / (d * d) + 3.0;
        let dfdy = math::exp(xv) / (yv * d) + math::exp(xv) * math::ln(yv) / (d * d);
        assert!((f.value - (math::exp(xv) * math::ln(yv) / d + 1.5)).abs() < 1e-15);
        assert!((f.gradient[0] - dfdx).abs() < 1e-14 && (f.gradient[1] - dfdy).abs() < 1e-14);
        assert_eq!(f.gradient[2], 0.0);
    }
}
