//! NumPy 2 scalar arithmetic (NEP 50 promotion), for the classic-control code in Gymnasium that
//! mixes `np.float32`, `np.float64` and Python floats. Under NEP 50 a Python float is "weak":
//! `np.float32 + float` and `np.float32 > float` are computed in float32, while
//! `np.float32 + np.float64` is float64. Reproducing that is what makes the traces bitwise.

use std::cmp::Ordering;

/// The type a scalar has in Gymnasium's Python code.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// `np.float32`
    F32,
    /// `np.float64`
    F64,
    /// A Python `float` or `int` (weakly typed)
    Py,
}

/// A scalar with its NumPy type; `value` is exact for the type (an `f32` value for `F32`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scalar {
    /// The value, exact for `kind`.
    pub value: f64,
    /// Its NumPy type.
    pub kind: Kind,
}

// The arithmetic is NumPy's under NEP 50's promotion, named as NumPy names it; `cmp` and `eq`
// compare in the promoted type (a partial order, as for floats), not as `Ord` and `PartialEq`.
#[allow(clippy::should_implement_trait)]
impl Scalar {
    /// `value` of type `kind` (rounded to `f32` for `F32`).
    pub fn new(value: f64, kind: Kind) -> Self {
        let value = if kind == Kind::F32 {
            f64::from(value as f32)
        } else {
            value
        };
        Scalar { value, kind }
    }

    /// A Python float.
    pub fn py(value: f64) -> Self {
        Scalar {
            value,
            kind: Kind::Py,
        }
    }

    /// The result type of a binary operation.
    fn promote(self, other: Scalar) -> Kind {
        match (self.kind, other.kind) {
            (Kind::F64, _) | (_, Kind::F64) => Kind::F64,
            (Kind::F32, _) | (_, Kind::F32) => Kind::F32,
            _ => Kind::Py,
        }
    }

    fn binary(
        self,
        other: Scalar,
        f32_op: fn(f32, f32) -> f32,
        f64_op: fn(f64, f64) -> f64,
    ) -> Scalar {
        match self.promote(other) {
            Kind::F32 => Scalar {
                value: f64::from(f32_op(self.value as f32, other.value as f32)),
                kind: Kind::F32,
            },
            kind => Scalar {
                value: f64_op(self.value, other.value),
                kind,
            },
        }
    }

    /// `self + other` in the promoted type.
    pub fn add(self, other: Scalar) -> Scalar {
        self.binary(other, |a, b| a + b, |a, b| a + b)
    }

    /// `self - other` in the promoted type.
    pub fn sub(self, other: Scalar) -> Scalar {
        self.binary(other, |a, b| a - b, |a, b| a - b)
    }

    /// `self * other` in the promoted type.
    pub fn mul(self, other: Scalar) -> Scalar {
        self.binary(other, |a, b| a * b, |a, b| a * b)
    }

    /// Comparison in the promoted type (a Python float is rounded to float32 against `np.float32`).
    pub fn cmp(self, other: Scalar) -> Option<Ordering> {
        match self.promote(other) {
            Kind::F32 => (self.value as f32).partial_cmp(&(other.value as f32)),
            _ => self.value.partial_cmp(&other.value),
        }
    }

    /// `self > other` in the promoted type.
    pub fn gt(self, other: Scalar) -> bool {
        self.cmp(other) == Some(Ordering::Greater)
    }

    /// `self < other` in the promoted type.
    pub fn lt(self, other: Scalar) -> bool {
        self.cmp(other) == Some(Ordering::Less)
    }

    /// `self >= other` in the promoted type.
    pub fn ge(self, other: Scalar) -> bool {
        matches!(self.cmp(other), Some(Ordering::Greater | Ordering::Equal))
    }

    /// `self == other` in the promoted type.
    pub fn eq(self, other: Scalar) -> bool {
        self.cmp(other) == Some(Ordering::Equal)
    }

    /// Python's `max(a, b)`: `b` only if `b > a`, else `a` (keeping `a`'s type).
    pub fn py_max(self, other: Scalar) -> Scalar {
        if other.gt(self) {
            other
        } else {
            self
        }
    }

    /// Python's `min(a, b)`: `b` only if `b < a`, else `a`.
    pub fn py_min(self, other: Scalar) -> Scalar {
        if other.lt(self) {
            other
        } else {
            self
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weak_python_floats_follow_float32() {
        let v = Scalar::new(0.07, Kind::F32);
        // np.float32(0.07) > 0.07 is False and == is True under NEP 50.
        assert!(!v.gt(Scalar::py(0.07)) && v.eq(Scalar::py(0.07)));
        // np.float32 + float stays float32; np.float32 + np.float64 is float64.
        assert_eq!(v.add(Scalar::py(0.1)).kind, Kind::F32);
        assert_eq!(v.add(Scalar::new(0.1, Kind::F64)).kind, Kind::F64);
        assert_eq!(v.add(Scalar::py(0.1)).value, f64::from(0.07f32 + 0.1f32));
        // max/min return the first argument on ties, as Python's do.
        let a = Scalar::new(1.0, Kind::F64);
        assert_eq!(a.py_min(Scalar::py(1.0)).kind, Kind::F64);
        assert_eq!(
            Scalar::new(1.5, Kind::F64).py_min(Scalar::py(1.0)).kind,
            Kind::Py
        );
    }
}
