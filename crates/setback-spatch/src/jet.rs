//! Numbers that carry exact derivatives.
//!
//! The surfaces here are rational functions of the domain point, so their
//! derivatives can be carried exactly through the same arithmetic that
//! evaluates them (forward-mode automatic differentiation). One generic
//! evaluator, instantiated with `f64`, [`Dual2`] or [`Jet2`], gives the
//! position, the first partials, or the first and second partials.

use std::ops::{Add, Div, Mul, Neg, Sub};

/// The arithmetic the evaluators need: a field with real constants.
pub trait Scalar:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// A constant (all derivatives zero).
    fn constant(c: f64) -> Self;
    /// `self * c` for a real constant `c`.
    fn scale(self, c: f64) -> Self;
}

impl Scalar for f64 {
    #[inline]
    fn constant(c: f64) -> Self {
        c
    }
    #[inline]
    fn scale(self, c: f64) -> Self {
        self * c
    }
}

/// A value with its two first partial derivatives, in `x` and `y`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Dual2 {
    /// The value.
    pub v: f64,
    /// d/dx.
    pub x: f64,
    /// d/dy.
    pub y: f64,
}

impl Dual2 {
    /// The variable `x` at value `v` (dx = 1).
    pub fn var_x(v: f64) -> Self {
        Dual2 { v, x: 1.0, y: 0.0 }
    }
    /// The variable `y` at value `v` (dy = 1).
    pub fn var_y(v: f64) -> Self {
        Dual2 { v, x: 0.0, y: 1.0 }
    }
}

impl Add for Dual2 {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        Dual2 {
            v: self.v + o.v,
            x: self.x + o.x,
            y: self.y + o.y,
        }
    }
}
impl Sub for Dual2 {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        Dual2 {
            v: self.v - o.v,
            x: self.x - o.x,
            y: self.y - o.y,
        }
    }
}
impl Mul for Dual2 {
    type Output = Self;
    #[inline]
    fn mul(self, o: Self) -> Self {
        Dual2 {
            v: self.v * o.v,
            x: self.x * o.v + self.v * o.x,
            y: self.y * o.v + self.v * o.y,
        }
    }
}
impl Div for Dual2 {
    type Output = Self;
    #[inline]
    fn div(self, o: Self) -> Self {
        let r = 1.0 / o.v;
        let q = self.v * r;
        Dual2 {
            v: q,
            x: (self.x - q * o.x) * r,
            y: (self.y - q * o.y) * r,
        }
    }
}
impl Neg for Dual2 {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        Dual2 {
            v: -self.v,
            x: -self.x,
            y: -self.y,
        }
    }
}
impl Scalar for Dual2 {
    #[inline]
    fn constant(c: f64) -> Self {
        Dual2 {
            v: c,
            x: 0.0,
            y: 0.0,
        }
    }
    #[inline]
    fn scale(self, c: f64) -> Self {
        Dual2 {
            v: self.v * c,
            x: self.x * c,
            y: self.y * c,
        }
    }
}

/// A value with its first and second partial derivatives in `x` and `y`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Jet2 {
    /// The value.
    pub v: f64,
    /// d/dx.
    pub x: f64,
    /// d/dy.
    pub y: f64,
    /// d2/dx2.
    pub xx: f64,
    /// d2/dxdy.
    pub xy: f64,
    /// d2/dy2.
    pub yy: f64,
}

impl Jet2 {
    /// The variable `x` at value `v`.
    pub fn var_x(v: f64) -> Self {
        Jet2 {
            v,
            x: 1.0,
            ..Default::default()
        }
    }
    /// The variable `y` at value `v`.
    pub fn var_y(v: f64) -> Self {
        Jet2 {
            v,
            y: 1.0,
            ..Default::default()
        }
    }
    fn recip(self) -> Self {
        let r = 1.0 / self.v;
        let r2 = r * r;
        let r3 = r2 * r;
        Jet2 {
            v: r,
            x: -self.x * r2,
            y: -self.y * r2,
            xx: 2.0 * self.x * self.x * r3 - self.xx * r2,
            xy: 2.0 * self.x * self.y * r3 - self.xy * r2,
            yy: 2.0 * self.y * self.y * r3 - self.yy * r2,
        }
    }
}

impl Add for Jet2 {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Jet2 {
            v: self.v + o.v,
            x: self.x + o.x,
            y: self.y + o.y,
            xx: self.xx + o.xx,
            xy: self.xy + o.xy,
            yy: self.yy + o.yy,
        }
    }
}
impl Sub for Jet2 {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        self + (-o)
    }
}
impl Mul for Jet2 {
    type Output = Self;
    fn mul(self, o: Self) -> Self {
        Jet2 {
            v: self.v * o.v,
            x: self.x * o.v + self.v * o.x,
            y: self.y * o.v + self.v * o.y,
            xx: self.xx * o.v + 2.0 * self.x * o.x + self.v * o.xx,
            xy: self.xy * o.v + self.x * o.y + self.y * o.x + self.v * o.xy,
            yy: self.yy * o.v + 2.0 * self.y * o.y + self.v * o.yy,
        }
    }
}
impl Div for Jet2 {
    type Output = Self;
    #[allow(clippy::suspicious_arithmetic_impl)]
    fn div(self, o: Self) -> Self {
        self * o.recip()
    }
}
impl Neg for Jet2 {
    type Output = Self;
    fn neg(self) -> Self {
        self.scale(-1.0)
    }
}
impl Scalar for Jet2 {
    fn constant(c: f64) -> Self {
        Jet2 {
            v: c,
            ..Default::default()
        }
    }
    fn scale(self, c: f64) -> Self {
        Jet2 {
            v: self.v * c,
            x: self.x * c,
            y: self.y * c,
            xx: self.xx * c,
            xy: self.xy * c,
            yy: self.yy * c,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn f<T: Scalar>(x: T, y: T) -> T {
        (x * x * y + T::constant(2.0)) / (x - y.scale(3.0) + T::constant(5.0))
    }

    #[test]
    fn dual_and_jet_agree_with_hand_derivatives() {
        let (x0, y0) = (0.7, -0.4);
        let d = f(Dual2::var_x(x0), Dual2::var_y(y0));
        let j = f(Jet2::var_x(x0), Jet2::var_y(y0));
        // f = N/D, N = x^2 y + 2, D = x - 3y + 5.
        let n = x0 * x0 * y0 + 2.0;
        let dd = x0 - 3.0 * y0 + 5.0;
        let fx = (2.0 * x0 * y0 * dd - n) / (dd * dd);
        let fy = (x0 * x0 * dd + 3.0 * n) / (dd * dd);
        assert!((d.v - n / dd).abs() < 1e-15);
        assert!((d.x - fx).abs() < 1e-14 && (d.y - fy).abs() < 1e-14);
        assert!((j.x - fx).abs() < 1e-14 && (j.y - fy).abs() < 1e-14);
        // Second derivative in x by differentiating fx with a dual number.
        let fxx = {
            let x = Dual2::var_x(x0);
            let y = Dual2::constant(y0);
            let n = x * x * y + Dual2::constant(2.0);
            let dd = x - y.scale(3.0) + Dual2::constant(5.0);
            let fx = ((x * y).scale(2.0) * dd - n) / (dd * dd);
            fx.x
        };
        assert!((j.xx - fxx).abs() < 1e-13, "{} vs {}", j.xx, fxx);
    }
}
