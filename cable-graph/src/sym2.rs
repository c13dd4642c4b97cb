//! A compact symmetric 2×2 matrix for the solver's inner loops.
//!
//! Hessian blocks on the diagonal and information matrices are symmetric: storing the three
//! distinct entries instead of nalgebra's four keeps the per-node working set smaller and makes
//! the symmetry exact by construction (no drift between `m12` and `m21` through rounding). The
//! public API speaks `Matrix2<f64>`; this type stays inside the crate.

use nalgebra::{Matrix2, Vector2};

/// `[[a, b], [b, c]]`.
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
    #[inline]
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

    #[inline]
    pub fn mul_vec(self, v: &Vector2<f64>) -> Vector2<f64> {
        Vector2::new(self.a * v.x + self.b * v.y, self.b * v.x + self.c * v.y)
    }

    /// `vᵀ S v`.
    #[inline]
    pub fn quad(self, v: &Vector2<f64>) -> f64 {
        self.a * v.x * v.x + 2.0 * self.b * v.x * v.y + self.c * v.y * v.y
    }

    #[inline]
    pub fn add(self, o: Sym2) -> Sym2 {
        Sym2 {
            a: self.a + o.a,
            b: self.b + o.b,
            c: self.c + o.c,
        }
    }

    #[inline]
    pub fn scale(self, k: f64) -> Sym2 {
        Sym2 {
            a: k * self.a,
            b: k * self.b,
            c: k * self.c,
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

    /// The inverse of a positive definite matrix, or `None` if it is not positive definite.
    /// (The solver inlines this into its elimination step; kept as the tested reference.)
    #[cfg(test)]
    pub fn try_inverse_spd(self) -> Option<Sym2> {
        let det = self.a * self.c - self.b * self.b;
        // `!(x > 0)` rather than `x <= 0` so that NaN also fails.
        if !(self.a > 0.0 && det > 0.0) {
            return None;
        }
        let inv_det = 1.0 / det;
        let inv = Sym2 {
            a: self.c * inv_det,
            b: -self.b * inv_det,
            c: self.a * inv_det,
        };
        if inv.a.is_finite() && inv.b.is_finite() && inv.c.is_finite() {
            Some(inv)
        } else {
            None
        }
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverse_and_congruence_agree_with_nalgebra() {
        let s = Sym2 {
            a: 3.0,
            b: -1.25,
            c: 2.0,
        };
        let inv = s.try_inverse_spd().unwrap().to_matrix();
        let reference = s.to_matrix().try_inverse().unwrap();
        assert!((inv - reference).abs().max() < 1e-15);
        let m = Matrix2::new(0.3, -2.0, 1.5, 0.7);
        let c = s.congruence(&m).to_matrix();
        assert!((c - m * s.to_matrix() * m.transpose()).abs().max() < 1e-14);
    }

    #[test]
    fn not_positive_definite() {
        assert!(Sym2::ZERO.try_inverse_spd().is_none());
        let indefinite = Sym2 {
            a: 1.0,
            b: 2.0,
            c: 1.0,
        };
        assert!(!indefinite.is_positive_definite());
        assert!(indefinite.try_inverse_spd().is_none());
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
}
