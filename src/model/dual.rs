//! Forward-mode automatic differentiation: a value with its gradient in `N` directions
//! ([`Dual`]), and the [`Scalar`] trait that lets one function run on plain `f64` (the
//! right-hand side) or on [`Dual`] (its partial derivatives, exact for the interpolated
//! tables, without the extra evaluations of one-sided differences). The ring pack's
//! evaluation is written once over [`Scalar`]: its right-hand side and its Jacobian come from
//! the same code (`model::pack::evaluate`).
//!
//! A law that has its own closed-form partial derivatives (the orifice, the flank contact
//! integrals, each checked against finite differences beside it) enters through
//! [`Scalar::chain`]; a root found by iteration (the twist's Newton) through
//! [`Scalar::implicit`]. For `f64` both are the value alone, and the partial derivatives
//! are not computed ([`Scalar::DERIVATIVES`]).
//!
//! Every operation of [`Dual`] computes its value exactly as `f64` does, so a function gives
//! the same value bits on either type.

// The product and quotient rules look like the wrong operator to clippy.
#![allow(clippy::suspicious_arithmetic_impl)]

use std::ops::{Add, Div, Mul, Neg, Sub};

use crate::math;

/// Arithmetic the pack's evaluation needs.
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
    /// Whether the type carries partial derivatives: `false` for `f64`, for which code that
    /// computes a law's partial derivatives only to pass them to [`Scalar::chain`] skips them.
    const DERIVATIVES: bool;
    fn constant(value: f64) -> Self;
    /// Independent variable `direction` at `value`, with derivative `slope` (a known rate,
    /// such as the time derivative of an input); for `f64`, the value.
    fn seeded(value: f64, direction: usize, slope: f64) -> Self;
    fn value(self) -> f64;
    fn ln(self) -> Self;
    fn exp(self) -> Self;
    fn sqrt(self) -> Self;
    /// The chain rule: the `value` of a law at `arguments`, whose partial derivatives by
    /// them are `partials`.
    fn chain<const K: usize>(value: f64, arguments: [Self; K], partials: [f64; K]) -> Self;
    /// The implicit function theorem: the root `value` of `R(x, y) = 0` in `x`, with
    /// `residual` = `R` at the root as a function of everything else (`y`) and `slope` =
    /// `dR/dx` there, so that `dx/dy = -(dR/dy) / slope`.
    fn implicit(value: f64, residual: Self, slope: f64) -> Self;

    /// `self` where it is positive, else zero (`f64::max(self, 0.0)`, with a zero
    /// derivative below).
    #[inline(always)]
    fn positive_part(self) -> Self {
        if self.value() > 0.0 {
            self
        } else {
            Self::constant(0.0)
        }
    }

    /// `max(self, floor)` with a zero derivative where the floor holds.
    #[inline(always)]
    fn at_least(self, floor: f64) -> Self {
        if self.value() >= floor {
            self
        } else {
            Self::constant(floor)
        }
    }
}

impl Scalar for f64 {
    const DERIVATIVES: bool = false;
    #[inline(always)]
    fn constant(value: f64) -> Self {
        value
    }
    #[inline(always)]
    fn seeded(value: f64, _direction: usize, _slope: f64) -> Self {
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
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn chain<const K: usize>(value: f64, _arguments: [Self; K], _partials: [f64; K]) -> Self {
        value
    }
    #[inline(always)]
    fn implicit(value: f64, _residual: Self, _slope: f64) -> Self {
        value
    }
}

/// Number of directions of the film's [`Dual`] (gap, sliding velocity, applied load,
/// viscosity).
pub const DIRECTIONS: usize = 4;

/// A value and its partial derivatives in `N` directions.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dual<const N: usize = DIRECTIONS> {
    pub value: f64,
    pub gradient: [f64; N],
}

impl<const N: usize> Dual<N> {
    /// The independent variable `direction` at `value`.
    pub fn variable(value: f64, direction: usize) -> Self {
        Self::seeded(value, direction, 1.0)
    }

    #[inline]
    fn map(mut self, value: f64, slope: f64) -> Self {
        self.value = value;
        for g in self.gradient.iter_mut() {
            *g *= slope;
        }
        self
    }
}

impl<const N: usize> Scalar for Dual<N> {
    const DERIVATIVES: bool = true;
    #[inline]
    fn constant(value: f64) -> Self {
        Self { value, gradient: [0.0; N] }
    }
    #[inline]
    fn seeded(value: f64, direction: usize, slope: f64) -> Self {
        let mut gradient = [0.0; N];
        gradient[direction] = slope;
        Self { value, gradient }
    }
    #[inline]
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
    fn sqrt(self) -> Self {
        let value = self.value.sqrt();
        self.map(value, 0.5 / value)
    }
    #[inline]
    fn chain<const K: usize>(value: f64, arguments: [Self; K], partials: [f64; K]) -> Self {
        let mut gradient = [0.0; N];
        for (argument, partial) in arguments.iter().zip(partials) {
            for (g, a) in gradient.iter_mut().zip(argument.gradient) {
                *g += partial * a;
            }
        }
        Self { value, gradient }
    }
    #[inline]
    fn implicit(value: f64, residual: Self, slope: f64) -> Self {
        residual.map(value, -1.0 / slope)
    }
}

// The operations work on the gradient in place, lane by lane: `std::array::from_fn` and
// `map` left array-initialisation scaffolding in the ring pack's linearisation (a twentieth
// of its time).

impl<const N: usize> Add for Dual<N> {
    type Output = Self;
    #[inline]
    fn add(mut self, other: Self) -> Self {
        self.value += other.value;
        for (g, o) in self.gradient.iter_mut().zip(other.gradient) {
            *g += o;
        }
        self
    }
}

impl<const N: usize> Sub for Dual<N> {
    type Output = Self;
    #[inline]
    fn sub(mut self, other: Self) -> Self {
        self.value -= other.value;
        for (g, o) in self.gradient.iter_mut().zip(other.gradient) {
            *g -= o;
        }
        self
    }
}

impl<const N: usize> Mul for Dual<N> {
    type Output = Self;
    #[inline]
    fn mul(mut self, other: Self) -> Self {
        let (a, b) = (self.value, other.value);
        self.value = a * b;
        for (g, o) in self.gradient.iter_mut().zip(other.gradient) {
            *g = *g * b + a * o;
        }
        self
    }
}

impl<const N: usize> Div for Dual<N> {
    type Output = Self;
    #[inline]
    fn div(mut self, other: Self) -> Self {
        // The value divided as plain numbers are (the two paths must agree bit for bit),
        // the gradient multiplied by the inverse: five divisions in a row were a tenth of
        // the film's derivative pass.
        let inverse = 1.0 / other.value;
        let value = self.value / other.value;
        self.value = value;
        for (g, o) in self.gradient.iter_mut().zip(other.gradient) {
            *g = (*g - value * o) * inverse;
        }
        self
    }
}

impl<const N: usize> Neg for Dual<N> {
    type Output = Self;
    #[inline]
    fn neg(mut self) -> Self {
        self.value = -self.value;
        for g in self.gradient.iter_mut() {
            *g = -*g;
        }
        self
    }
}

impl<const N: usize> Add<f64> for Dual<N> {
    type Output = Self;
    #[inline]
    fn add(mut self, other: f64) -> Self {
        self.value += other;
        self
    }
}

impl<const N: usize> Sub<f64> for Dual<N> {
    type Output = Self;
    #[inline]
    fn sub(mut self, other: f64) -> Self {
        self.value -= other;
        self
    }
}

impl<const N: usize> Mul<f64> for Dual<N> {
    type Output = Self;
    #[inline]
    fn mul(mut self, other: f64) -> Self {
        self.value *= other;
        for g in self.gradient.iter_mut() {
            *g *= other;
        }
        self
    }
}

impl<const N: usize> Div<f64> for Dual<N> {
    type Output = Self;
    #[inline]
    fn div(mut self, other: f64) -> Self {
        let inverse = 1.0 / other;
        self.value /= other;
        for g in self.gradient.iter_mut() {
            *g *= inverse;
        }
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derivatives_of_a_composite_match_the_hand_calculation() {
        // f(x, y) = exp(x) ln(y) / (x - y) + 3 x at (0.5, 2).
        let x = Dual::<4>::variable(0.5, 0);
        let y = Dual::<4>::variable(2.0, 1);
        let f = Scalar::exp(x) * Scalar::ln(y) / (x - y) + x * 3.0;
        let (xv, yv) = (0.5f64, 2.0f64);
        let d = xv - yv;
        let dfdx = math::exp(xv) * math::ln(yv) / d - math::exp(xv) * math::ln(yv) / (d * d) + 3.0;
        let dfdy = math::exp(xv) / (yv * d) + math::exp(xv) * math::ln(yv) / (d * d);
        assert!((f.value - (math::exp(xv) * math::ln(yv) / d + 1.5)).abs() < 1e-15);
        assert!((f.gradient[0] - dfdx).abs() < 1e-14 && (f.gradient[1] - dfdy).abs() < 1e-14);
        assert_eq!(f.gradient[2], 0.0);
    }

    #[test]
    fn chain_rule_of_a_law_with_known_partials_equals_the_arithmetic() {
        // g(u, v) = u v^2 with its partials (v^2, 2 u v), at u = x + y, v = x y.
        let (x, y) = (Dual::<2>::variable(0.7, 0), Dual::<2>::variable(-1.3, 1));
        let (u, v) = (x + y, x * y);
        let chained = Dual::chain(u.value * v.value * v.value, [u, v], [v.value * v.value, 2.0 * u.value * v.value]);
        let direct = u * v * v;
        assert_eq!(chained.value, direct.value);
        for k in 0..2 {
            assert!((chained.gradient[k] - direct.gradient[k]).abs() < 1e-15, "{chained:?} {direct:?}");
        }
        // On plain numbers the law is its value.
        assert_eq!(f64::chain(2.5, [1.0, 2.0], [3.0, 4.0]), 2.5);
    }

    #[test]
    fn implicit_root_has_the_derivative_of_the_explicit_solution() {
        // x^2 - y = 0 solved for x at y = 2: x = sqrt(2), dx/dy = 1 / (2 sqrt 2); the
        // residual at the held root as a function of y is x^2 - y, its slope in x is 2 x.
        let y = Dual::<1>::variable(2.0, 0);
        let root = 2f64.sqrt();
        let residual = -y + root * root;
        let x = Dual::implicit(root, residual, 2.0 * root);
        let explicit = Scalar::sqrt(y);
        assert_eq!(x.value, explicit.value);
        assert!((x.gradient[0] - explicit.gradient[0]).abs() < 1e-16);
        assert!((explicit.gradient[0] - 0.5 / root).abs() < 1e-16);
    }

    #[test]
    fn floors_pass_the_derivative_above_and_hold_it_below() {
        let x = Dual::<1>::variable(-0.5, 0);
        assert_eq!(x.positive_part(), Dual::constant(0.0));
        assert_eq!((-x).positive_part(), -x);
        assert_eq!(x.at_least(-0.25), Dual::constant(-0.25));
        assert_eq!(x.at_least(-1.0), x);
        assert_eq!(f64::NAN.positive_part(), 0.0, "as f64::max(NaN, 0) does");
    }
}
