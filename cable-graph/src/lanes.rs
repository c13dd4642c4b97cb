//! Straight-line 2×2 block arithmetic for the sweeps' inner loops.
//!
//! The steps of the sweeps keep their 2×2 blocks as plain structures of numbers ([`SymL`]:
//! the three entries of a symmetric block, [`VecL`]: the two components of a vector,
//! [`MatL`]: a general block), not as nalgebra matrices, and are written once over a [`Lane`]
//! number type. Only `f64` implements it today: one chain end per step.
//!
//! The decoupled path for diagonal informations (the private `diagonal` module) uses
//! [`VecL`] alone, with lane-wise products ([`VecL::mul`]): there every operation acts on the
//! `x` and the `y` component alike, exactly the pairing the vectoriser prefers, and the
//! compiled sweeps are two-wide SIMD throughout (`mulpd`, `divpd`; one division per node for
//! both pivots). The linear 10,000-node benchmark takes 1.99 M instructions per solve there,
//! against 3.42 M on the general 2×2 path below.
//!
//! A two-wide lane type holding the same quantity for both chain ends (the sweeps run two
//! identical, independent recurrences, see [`block_tridiagonal`](crate::block_tridiagonal))
//! was tried, as a plain `(f64, f64)` struct, and measured slower (3.66 M instructions per
//! linear solve of the 10,000-node benchmark against 3.42 M for two `f64` steps): the
//! compiler's vectoriser regrouped the arithmetic by the `x`/`y` components that lie next to
//! each other in memory, with a shuffle for about every other operation. Forcing the lanes
//! with SSE2 intrinsics needs `unsafe` (they are `#[target_feature]` functions), which this
//! crate forbids.

use core::ops::{Add, Mul, Sub};

use nalgebra::{Matrix2, Vector2};

use crate::sym2::Sym2;

/// A number type the sweep steps are written over (module docs).
pub(crate) trait Lane:
    Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self>
{
    /// All lanes `v`.
    fn splat(v: f64) -> Self;
    /// `1 / self`, lane by lane.
    fn recip(self) -> Self;
    /// Whether, in every lane, the pivot with leading entry `a` and determinant `det` is
    /// positive definite with a reciprocal determinant that does not overflow:
    /// `a > 0 ∧ det ≥ f64::MIN_POSITIVE` (false for NaN).
    fn pivot_ok(a: Self, det: Self) -> bool;
    /// Lane-wise `|x|`.
    fn abs(self) -> Self;
    /// Lane-wise `if x > self { x } else { self }`: one `maxpd`; a NaN `x` leaves `self`
    /// (see `AbsMax` in [`sweep`](crate::sweep) for how NaNs are caught instead).
    fn max_with(self, x: Self) -> Self;
}

impl Lane for f64 {
    #[inline(always)]
    fn splat(v: f64) -> Self {
        v
    }
    #[inline(always)]
    fn recip(self) -> Self {
        1.0 / self
    }
    #[inline(always)]
    fn pivot_ok(a: Self, det: Self) -> bool {
        a > 0.0 && det >= f64::MIN_POSITIVE
    }
    #[inline(always)]
    fn abs(self) -> Self {
        f64::abs(self)
    }
    #[inline(always)]
    fn max_with(self, x: Self) -> Self {
        if x > self { x } else { self }
    }
}

/// A 2-vector `(x, y)`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct VecL<T> {
    pub x: T,
    pub y: T,
}

impl<T: Lane> VecL<T> {
    #[inline(always)]
    pub fn zero() -> Self {
        VecL {
            x: T::splat(0.0),
            y: T::splat(0.0),
        }
    }
    #[inline(always)]
    pub fn add(self, o: Self) -> Self {
        VecL {
            x: self.x + o.x,
            y: self.y + o.y,
        }
    }
    #[inline(always)]
    pub fn sub(self, o: Self) -> Self {
        VecL {
            x: self.x - o.x,
            y: self.y - o.y,
        }
    }
    #[inline(always)]
    pub fn scale(self, k: T) -> Self {
        VecL {
            x: self.x * k,
            y: self.y * k,
        }
    }
    #[inline(always)]
    pub fn dot(self, o: Self) -> T {
        self.x * o.x + self.y * o.y
    }
    /// Lane-wise product: a diagonal 2×2 matrix (stored as its diagonal) times a vector.
    #[inline(always)]
    pub fn mul(self, o: Self) -> Self {
        VecL {
            x: self.x * o.x,
            y: self.y * o.y,
        }
    }
}

/// A symmetric 2×2 block `[[a, b], [b, c]]`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct SymL<T> {
    pub a: T,
    pub b: T,
    pub c: T,
}

impl<T: Lane> SymL<T> {
    #[inline(always)]
    pub fn zero() -> Self {
        SymL {
            a: T::splat(0.0),
            b: T::splat(0.0),
            c: T::splat(0.0),
        }
    }
    #[inline(always)]
    pub fn add(self, o: Self) -> Self {
        SymL {
            a: self.a + o.a,
            b: self.b + o.b,
            c: self.c + o.c,
        }
    }
    #[inline(always)]
    pub fn scale(self, k: T) -> Self {
        SymL {
            a: self.a * k,
            b: self.b * k,
            c: self.c * k,
        }
    }
    /// `S v`.
    #[inline(always)]
    pub fn mul_vec(self, v: VecL<T>) -> VecL<T> {
        VecL {
            x: self.a * v.x + self.b * v.y,
            y: self.b * v.x + self.c * v.y,
        }
    }
}

/// A general 2×2 block `[[m11, m12], [m21, m22]]`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct MatL<T> {
    pub m11: T,
    pub m12: T,
    pub m21: T,
    pub m22: T,
}

impl VecL<f64> {
    #[inline(always)]
    pub fn from_vector(v: &Vector2<f64>) -> Self {
        VecL { x: v.x, y: v.y }
    }
    #[inline(always)]
    pub fn to_vector(self) -> Vector2<f64> {
        Vector2::new(self.x, self.y)
    }
    /// The diagonal `(m₁₁, m₂₂)` of a matrix.
    #[inline(always)]
    pub fn diagonal(m: &Matrix2<f64>) -> Self {
        VecL { x: m.m11, y: m.m22 }
    }
}

impl SymL<f64> {
    /// The upper triangle of a matrix validated to be symmetric (see [`Sym2::from_matrix`]).
    #[inline(always)]
    pub fn from_matrix(m: &Matrix2<f64>) -> Self {
        SymL {
            a: m.m11,
            b: m.m12,
            c: m.m22,
        }
    }
    #[inline(always)]
    pub fn from_sym2(s: Sym2) -> Self {
        SymL {
            a: s.a,
            b: s.b,
            c: s.c,
        }
    }
    #[inline(always)]
    pub fn to_sym2(self) -> Sym2 {
        Sym2 {
            a: self.a,
            b: self.b,
            c: self.c,
        }
    }
}

impl MatL<f64> {
    #[inline(always)]
    pub fn to_matrix(self) -> Matrix2<f64> {
        Matrix2::new(self.m11, self.m12, self.m21, self.m22)
    }
}

/// Running `max(|vₖ|)` over the components of many vectors, NaN-sticky (so
/// that a NaN never passes a convergence test), in straight-line code: `f64::max` would
/// silently drop a NaN, and a branch per component costs more than the probe `Σ 0·vₖ`, which
/// stays exactly 0 for finite components and turns NaN for any NaN or infinity.
#[derive(Clone, Copy, Debug)]
pub(crate) struct AbsMax<T> {
    max: VecL<T>,
    probe: VecL<T>,
}

impl<T: Lane> AbsMax<T> {
    #[inline(always)]
    pub fn zero() -> Self {
        AbsMax {
            max: VecL::zero(),
            probe: VecL::zero(),
        }
    }

    #[inline(always)]
    pub fn push(&mut self, v: VecL<T>) {
        self.max.x = self.max.x.max_with(v.x.abs());
        self.max.y = self.max.y.max_with(v.y.abs());
        self.probe = self.probe.add(v.scale(T::splat(0.0)));
    }
}

impl AbsMax<f64> {
    #[inline(always)]
    pub fn push_vector(&mut self, v: &Vector2<f64>) {
        self.push(VecL::from_vector(v));
    }

    /// The maximum, NaN if any component was NaN or infinite (infinity if that was the
    /// largest).
    #[inline]
    pub fn get(&self) -> f64 {
        let m = self.max.x.max_with(self.max.y);
        if (self.probe.x + self.probe.y).is_nan() && m.is_finite() {
            f64::NAN
        } else {
            m
        }
    }

    /// Both running maxima together.
    #[inline]
    pub fn merge(self, o: AbsMax<f64>) -> AbsMax<f64> {
        AbsMax {
            max: VecL {
                x: self.max.x.max_with(o.max.x),
                y: self.max.y.max_with(o.max.y),
            },
            probe: self.probe.add(o.probe),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn abs_max_is_nan_sticky() {
        let mut m = AbsMax::<f64>::zero();
        m.push_vector(&Vector2::new(-3.0, 2.0));
        assert_eq!(m.get(), 3.0);
        m.push_vector(&Vector2::new(f64::NAN, 0.0));
        assert!(m.get().is_nan());
        let mut inf = AbsMax::<f64>::zero();
        inf.push_vector(&Vector2::new(1.0, f64::NEG_INFINITY));
        assert_eq!(inf.get(), f64::INFINITY);
    }

    #[test]
    fn block_products_agree_with_nalgebra() {
        let s = SymL {
            a: 3.0,
            b: -1.25,
            c: 2.0,
        };
        let v = VecL { x: 0.3, y: -0.7 };
        let reference =
            nalgebra::Matrix2::new(3.0, -1.25, -1.25, 2.0) * nalgebra::Vector2::new(0.3, -0.7);
        let p = s.mul_vec(v);
        assert!((p.x - reference.x).abs() < 1e-15 && (p.y - reference.y).abs() < 1e-15);
    }
}
