//! Straight-line 2-vector and symmetric 2×2 arithmetic for the solver's inner loops.
//!
//! The public API speaks nalgebra's `Vector2<f64>` and `Matrix2<f64>`; inside the sweeps the
//! same quantities are plain structures of numbers: [`V2`], the two components of a vector
//! (or the diagonal of a diagonal block, or two sums kept apart), and [`Sym2`], the three
//! distinct entries of a symmetric block. They are the block types of the two sweep
//! implementations (see the private `sweep::block` module).
//!
//! [`V2`]'s lane-wise products ([`V2::mul`]) act on the `x` and the `y` component alike,
//! exactly the pairing the vectoriser prefers: the sweeps over diagonal blocks compile to
//! two-wide SIMD throughout (`mulpd`, `divpd`). A two-wide type holding the same quantity for
//! the two chain ends instead (the sweeps run two identical, independent recurrences, see
//! [`block_tridiagonal`](crate::block_tridiagonal)) was tried and measured slower: the
//! vectoriser regrouped the arithmetic by the `x`/`y` components that lie next to each other
//! in memory, with a shuffle for about every other operation. Forcing the lanes with SSE2
//! intrinsics needs `unsafe` (they are `#[target_feature]` functions), which this crate
//! forbids.
//!
//! Hessian blocks on the diagonal and information matrices are symmetric: storing the three
//! distinct entries instead of nalgebra's four keeps the per-node working set smaller and makes
//! the symmetry exact by construction (no drift between `m12` and `m21` through rounding).

use nalgebra::{Matrix2, Vector2};

/// A 2-vector `(x, y)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct V2 {
    pub x: f64,
    pub y: f64,
}

impl V2 {
    pub const ZERO: V2 = V2 { x: 0.0, y: 0.0 };

    #[inline(always)]
    pub fn from_vector(v: &Vector2<f64>) -> Self {
        V2 { x: v.x, y: v.y }
    }
    #[inline(always)]
    pub fn to_vector(self) -> Vector2<f64> {
        Vector2::new(self.x, self.y)
    }
    /// The diagonal `(m₁₁, m₂₂)` of a matrix.
    #[inline(always)]
    pub fn diagonal(m: &Matrix2<f64>) -> Self {
        V2 { x: m.m11, y: m.m22 }
    }
    /// `(v, 0)`: a scalar sum in the `x` lane.
    #[inline(always)]
    pub fn in_x(v: f64) -> Self {
        V2 { x: v, y: 0.0 }
    }
    /// The total of the lanes.
    #[inline(always)]
    pub fn total(self) -> f64 {
        self.x + self.y
    }
    #[inline(always)]
    pub fn add(self, o: Self) -> Self {
        V2 {
            x: self.x + o.x,
            y: self.y + o.y,
        }
    }
    #[inline(always)]
    pub fn sub(self, o: Self) -> Self {
        V2 {
            x: self.x - o.x,
            y: self.y - o.y,
        }
    }
    #[inline(always)]
    pub fn scale(self, k: f64) -> Self {
        V2 {
            x: self.x * k,
            y: self.y * k,
        }
    }
    #[inline(always)]
    pub fn dot(self, o: Self) -> f64 {
        self.x * o.x + self.y * o.y
    }
    /// Lane-wise product: a diagonal 2×2 matrix (stored as its diagonal) times a vector.
    #[inline(always)]
    pub fn mul(self, o: Self) -> Self {
        V2 {
            x: self.x * o.x,
            y: self.y * o.y,
        }
    }
}

/// A symmetric 2×2 block `[[a, b], [b, c]]`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct Sym2 {
    pub a: f64,
    pub b: f64,
    pub c: f64,
}

impl Sym2 {
    pub const ZERO: Sym2 = Sym2 {
        a: 0.0,
        b: 0.0,
        c: 0.0,
    };

    /// The upper triangle of `m`. Information matrices are validated to be symmetric to
    /// 10⁻¹² relative before they get here, so `m21` adds nothing but two flops per factor
    /// per sweep.
    #[inline(always)]
    pub fn from_matrix(m: &Matrix2<f64>) -> Sym2 {
        Sym2 {
            a: m.m11,
            b: m.m12,
            c: m.m22,
        }
    }

    #[inline]
    pub fn to_matrix(self) -> Matrix2<f64> {
        Matrix2::new(self.a, self.b, self.b, self.c)
    }

    /// `S v`.
    #[inline(always)]
    pub fn mul_vec(self, v: V2) -> V2 {
        V2 {
            x: self.a * v.x + self.b * v.y,
            y: self.b * v.x + self.c * v.y,
        }
    }

    /// `vᵀ S v`.
    #[inline]
    pub fn quad(self, v: &Vector2<f64>) -> f64 {
        self.a * v.x * v.x + 2.0 * self.b * v.x * v.y + self.c * v.y * v.y
    }

    #[inline(always)]
    pub fn add(self, o: Sym2) -> Sym2 {
        Sym2 {
            a: self.a + o.a,
            b: self.b + o.b,
            c: self.c + o.c,
        }
    }

    #[inline(always)]
    pub fn sub(self, o: Sym2) -> Sym2 {
        Sym2 {
            a: self.a - o.a,
            b: self.b - o.b,
            c: self.c - o.c,
        }
    }

    #[inline(always)]
    pub fn scale(self, k: f64) -> Sym2 {
        Sym2 {
            a: self.a * k,
            b: self.b * k,
            c: self.c * k,
        }
    }

    /// `v vᵀ`.
    #[inline(always)]
    pub fn outer(v: V2) -> Sym2 {
        Sym2 {
            a: v.x * v.x,
            b: v.x * v.y,
            c: v.y * v.y,
        }
    }

    /// Positive definite by Sylvester's criterion, and finite.
    #[inline]
    pub fn is_positive_definite(self) -> bool {
        // `a > 0 && det > 0` is false for NaN, so non-finite entries fail here too, except an
        // infinity that makes det infinite; exclude those explicitly.
        let det = self.a * self.c - self.b * self.b;
        self.a > 0.0 && det > 0.0 && det.is_finite() && self.a.is_finite() && self.c.is_finite()
    }

    /// `M S Mᵀ` for a general `M`; symmetric by construction.
    #[inline]
    pub fn congruence(self, m: &Matrix2<f64>) -> Sym2 {
        // Rows of M S.
        let r11 = m.m11 * self.a + m.m12 * self.b;
        let r12 = m.m11 * self.b + m.m12 * self.c;
        let r21 = m.m21 * self.a + m.m22 * self.b;
        let r22 = m.m21 * self.b + m.m22 * self.c;
        Sym2 {
            a: r11 * m.m11 + r12 * m.m12,
            b: r11 * m.m21 + r12 * m.m22,
            c: r21 * m.m21 + r22 * m.m22,
        }
    }
}

/// Running `max(|vₖ|)` over the components of many vectors, NaN-sticky (so that a NaN never
/// passes a convergence test), in straight-line code; `f64::max` would silently drop a NaN.
/// Two representations of the same maximum, chosen by the target: where `f64` comparisons are
/// instructions, [`AbsMaxLanes`] (two lanes compared as floats, and a probe `Σ 0·vₖ` that turns
/// NaN for any NaN or infinity: `maxpd`, `mulpd`, `addpd` per push on x86-64); on 32-bit Arm,
/// whose microcontrollers do `f64` in software (a Cortex-M4F's FPU is single precision, and
/// every `f64` comparison or product is a call), [`AbsMaxBits`] (integer maxima of the bits).
/// Both give the same maximum when every component is finite, and a non-finite one otherwise
/// (tested); they differ only in which (NaN or infinity) when both were pushed.
#[cfg(not(target_arch = "arm"))]
pub(crate) type AbsMax = AbsMaxLanes;
#[cfg(target_arch = "arm")]
pub(crate) type AbsMax = AbsMaxBits;

/// [`AbsMax`] in two float lanes and a NaN probe.
#[derive(Clone, Copy, Debug)]
pub(crate) struct AbsMaxLanes {
    max: V2,
    probe: V2,
}

/// `if x > m { x } else { m }`: one `maxpd` per lane pair; a NaN `x` leaves `m` (the probe
/// catches it instead).
#[inline(always)]
fn max_with(m: f64, x: f64) -> f64 {
    if x > m { x } else { m }
}

impl AbsMaxLanes {
    #[allow(dead_code)] // on targets that use `AbsMaxBits`
    pub const ZERO: Self = AbsMaxLanes {
        max: V2::ZERO,
        probe: V2::ZERO,
    };

    #[inline(always)]
    #[allow(dead_code)]
    pub fn push(&mut self, v: V2) {
        self.max.x = max_with(self.max.x, v.x.abs());
        self.max.y = max_with(self.max.y, v.y.abs());
        self.probe = self.probe.add(v.scale(0.0));
    }

    /// The maximum, NaN if any component was NaN or infinite (infinity if that was the
    /// largest).
    #[inline]
    #[allow(dead_code)]
    pub fn get(&self) -> f64 {
        let m = max_with(self.max.x, self.max.y);
        if (self.probe.x + self.probe.y).is_nan() && m.is_finite() {
            f64::NAN
        } else {
            m
        }
    }
}

/// [`AbsMax`] on the bits: the bits of `|v|` (sign cleared), read as an unsigned integer, are
/// ordered as `|v|` is, with every infinity above every finite value and every NaN above the
/// infinities, so the largest bits are the largest `|vₖ|` if all are finite, an infinity if
/// the largest is one and no component is NaN, and a NaN if any is.
#[derive(Clone, Copy, Debug)]
pub(crate) struct AbsMaxBits {
    /// The largest bits of `|vₖ|` per lane.
    x: u64,
    y: u64,
}

/// The bits of `|v|`.
#[inline(always)]
pub(crate) fn abs_bits(v: f64) -> u64 {
    v.to_bits() & !(1 << 63)
}

/// The bits of positive infinity, above those of `|v|` for every finite `v`.
pub(crate) const INFINITY_BITS: u64 = 0x7ff0_0000_0000_0000;

/// `v.is_finite()`, on the bits: `core`'s is a floating-point comparison, a call on a part
/// without a double-precision FPU.
#[inline(always)]
pub(crate) fn is_finite_bits(v: f64) -> bool {
    abs_bits(v) < INFINITY_BITS
}

/// `v > 0.0 && v.is_finite()`, on the bits (read as a signed integer: positive for positive
/// values, subnormals included, and every NaN with its sign bit clear above infinity).
#[inline(always)]
pub(crate) fn is_positive_finite_bits(v: f64) -> bool {
    let b = v.to_bits().cast_signed();
    b > 0 && b < INFINITY_BITS.cast_signed()
}

impl AbsMaxBits {
    #[allow(dead_code)] // on targets that use `AbsMaxLanes`
    pub const ZERO: Self = AbsMaxBits { x: 0, y: 0 };

    #[inline(always)]
    #[allow(dead_code)]
    pub fn push(&mut self, v: V2) {
        self.x = self.x.max(abs_bits(v.x));
        self.y = self.y.max(abs_bits(v.y));
    }

    /// The maximum; NaN if any component was NaN, else infinity if one was infinite.
    #[inline]
    #[allow(dead_code)]
    pub fn get(&self) -> f64 {
        f64::from_bits(self.x.max(self.y))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn products_and_congruence_agree_with_nalgebra() {
        let s = Sym2 {
            a: 3.0,
            b: -1.25,
            c: 2.0,
        };
        let v = V2 { x: 0.3, y: -0.7 };
        let reference = s.to_matrix() * v.to_vector();
        let p = s.mul_vec(v);
        assert!((p.x - reference.x).abs() < 1e-15 && (p.y - reference.y).abs() < 1e-15);
        assert!((s.quad(&v.to_vector()) - v.dot(p)).abs() < 1e-15);
        let m = Matrix2::new(0.3, -2.0, 1.5, 0.7);
        let c = s.congruence(&m).to_matrix();
        assert!((c - m * s.to_matrix() * m.transpose()).abs().max() < 1e-14);
        let o = Sym2::outer(v).to_matrix();
        assert!((o - v.to_vector() * v.to_vector().transpose()).abs().max() < 1e-15);
    }

    #[test]
    fn not_positive_definite() {
        assert!(!Sym2::ZERO.is_positive_definite());
        let indefinite = Sym2 {
            a: 1.0,
            b: 2.0,
            c: 1.0,
        };
        assert!(!indefinite.is_positive_definite());
        let nan = Sym2 {
            a: f64::NAN,
            b: 0.0,
            c: 1.0,
        };
        assert!(!nan.is_positive_definite());
        let inf = Sym2 {
            a: f64::INFINITY,
            b: 0.0,
            c: 1.0,
        };
        assert!(!inf.is_positive_definite());
    }

    #[test]
    fn abs_max_is_nan_sticky() {
        abs_max_cases!(AbsMaxLanes);
        abs_max_cases!(AbsMaxBits);
    }

    /// The cases of `abs_max_is_nan_sticky` for one representation of [`AbsMax`].
    macro_rules! abs_max_cases {
        ($t:ident) => {{
            let mut m = $t::ZERO;
            assert_eq!(m.get(), 0.0);
            m.push(V2 { x: -3.0, y: 2.0 });
            assert_eq!(m.get(), 3.0);
            m.push(V2 {
                x: f64::NAN,
                y: 0.0,
            });
            assert!(m.get().is_nan());
            m.push(V2 { x: 5.0, y: -0.0 });
            assert!(m.get().is_nan(), "a NaN stays");
            let mut inf = $t::ZERO;
            inf.push(V2 {
                x: 1.0,
                y: f64::NEG_INFINITY,
            });
            assert_eq!(inf.get(), f64::INFINITY);
            let mut small = $t::ZERO;
            small.push(V2 { x: -0.0, y: 1e-310 });
            small.push(V2 {
                x: 2.5e-3,
                y: -7.0e-3,
            });
            assert_eq!(small.get(), 7.0e-3);
        }};
    }
    use abs_max_cases;
}
