//! Observation and action spaces, as in Gymnasium's `spaces.Box` and `spaces.Discrete`.

use rand::Rng;
use serde::Serialize;

/// The element type Gymnasium declares for a `Box` space. Values are always carried as `f64`;
/// a `Float32` space promises that every value is exactly representable as an `f32` (Gymnasium's
/// classic-control observations are `float32` arrays, its MuJoCo observations `float64`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum DType {
    /// `float32` values.
    Float32,
    /// `float64` values.
    Float64,
    /// Values 0 and 1 only (MinAtar's boolean grids; Gymnasium's `Box(..., dtype=bool)`).
    Bool,
    /// Integers 0..=255 (Atari screens and RAM; Gymnasium's `Box(0, 255, ..., uint8)`).
    Uint8,
}

/// A box `[low, high]` (bounds may be infinite) of the given shape, row-major.
///
/// Serialized (`rac-train envs --json`) with `low` and `high` as lists, except for boxes of more
/// than [`COMPACT_BOUNDS`] values with one bound everywhere (Atari frames), whose bound is
/// written once as a number.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BoxSpace {
    /// Lower bounds, one per value.
    #[serde(serialize_with = "bounds")]
    pub low: Vec<f64>,
    /// Upper bounds, one per value.
    #[serde(serialize_with = "bounds")]
    pub high: Vec<f64>,
    /// Shape, e.g. `[10, 10, 4]`.
    pub shape: Vec<usize>,
    /// Declared element type.
    pub dtype: DType,
}

/// A space: `Box { low, high, shape }` or `Discrete(n)` (the integers `0..n`).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "type")]
pub enum Space {
    /// A `Box` space.
    Box(BoxSpace),
    /// The integers `0..n`.
    Discrete {
        /// Number of actions or values `n`.
        n: usize,
    },
}

/// Above this many values, a uniform bound is serialized as one number.
pub const COMPACT_BOUNDS: usize = 1024;

fn bounds<S: serde::Serializer>(v: &[f64], s: S) -> Result<S::Ok, S::Error> {
    match v.first() {
        Some(&b) if v.len() > COMPACT_BOUNDS && v.iter().all(|&x| x == b) => s.serialize_f64(b),
        _ => s.collect_seq(v),
    }
}

impl BoxSpace {
    /// A box with the same bounds in every coordinate.
    pub fn uniform(low: f64, high: f64, shape: &[usize], dtype: DType) -> Self {
        let len = shape.iter().product();
        BoxSpace {
            low: vec![low; len],
            high: vec![high; len],
            shape: shape.to_vec(),
            dtype,
        }
    }

    /// A one-dimensional box from per-coordinate bounds.
    pub fn from_bounds(low: Vec<f64>, high: Vec<f64>, dtype: DType) -> Self {
        let shape = vec![low.len()];
        BoxSpace {
            low,
            high,
            shape,
            dtype,
        }
    }

    /// The number of scalars in one element (the product of the shape).
    pub fn flat_dim(&self) -> usize {
        self.shape.iter().product()
    }

    /// Whether `x` has the right length, every value lies in its bounds, and a `Float32` box's
    /// values are exact `f32`s. NaN is never contained.
    pub fn contains(&self, x: &[f64]) -> bool {
        x.len() == self.flat_dim()
            && x.iter()
                .zip(self.low.iter().zip(&self.high))
                .all(|(&v, (&lo, &hi))| {
                    v >= lo
                        && v <= hi
                        && match self.dtype {
                            DType::Float64 => true,
                            DType::Float32 => f64::from(v as f32) == v,
                            DType::Bool => v == 0.0 || v == 1.0,
                            DType::Uint8 => v == v.trunc(),
                        }
                })
    }

    /// A uniform sample, as Gymnasium's `Box.sample` does for finite bounds; an unbounded side
    /// falls back to an exponential tail and a fully unbounded coordinate to a standard normal.
    pub fn sample(&self, rng: &mut impl Rng) -> Vec<f64> {
        use rand_distr::{Distribution, Exp1, StandardNormal};
        let values = self.low.iter().zip(&self.high).map(|(&lo, &hi)| {
            match (lo.is_finite(), hi.is_finite()) {
                (true, true) => lo + (hi - lo) * rng.random::<f64>(),
                (true, false) => lo + <Exp1 as Distribution<f64>>::sample(&Exp1, rng),
                (false, true) => hi - <Exp1 as Distribution<f64>>::sample(&Exp1, rng),
                (false, false) => StandardNormal.sample(rng),
            }
        });
        let values: Vec<f64> = values.collect();
        match self.dtype {
            DType::Float64 => values,
            // Bounds of a float32 box are float32 values, so the clamp keeps the sample exact.
            DType::Float32 => self.clip(
                &values
                    .iter()
                    .map(|&v| f64::from(v as f32))
                    .collect::<Vec<_>>(),
            ),
            DType::Bool => values.iter().map(|&v| v.round().clamp(0.0, 1.0)).collect(),
            // Integers lo..=hi, each equally likely (NumPy's integer Box sample).
            DType::Uint8 => values
                .iter()
                .zip(self.low.iter().zip(&self.high))
                .map(|(&v, (&lo, &hi))| {
                    let u = if hi > lo { (v - lo) / (hi - lo) } else { 0.0 };
                    (lo + (u * (hi - lo + 1.0)).floor()).min(hi)
                })
                .collect(),
        }
    }

    /// Clip `x` into the box, coordinate by coordinate.
    pub fn clip(&self, x: &[f64]) -> Vec<f64> {
        x.iter()
            .zip(self.low.iter().zip(&self.high))
            .map(|(&v, (&lo, &hi))| v.clamp(lo, hi))
            .collect()
    }

    /// Whether every bound is finite (needed to rescale actions).
    pub fn is_bounded(&self) -> bool {
        self.low.iter().chain(&self.high).all(|b| b.is_finite())
    }
}

impl Space {
    /// Whether `x` (a flat `f64` vector for a box, a single integer value for `Discrete`) is in
    /// the space.
    pub fn contains_obs(&self, x: &[f64]) -> bool {
        match self {
            Space::Box(b) => b.contains(x),
            Space::Discrete { n } => {
                x.len() == 1 && x[0] >= 0.0 && x[0] < *n as f64 && x[0].fract() == 0.0
            }
        }
    }

    /// The number of scalars in one element (1 for `Discrete`).
    pub fn flat_dim(&self) -> usize {
        match self {
            Space::Box(b) => b.flat_dim(),
            Space::Discrete { .. } => 1,
        }
    }

    /// The box, if this is one.
    pub fn as_box(&self) -> Option<&BoxSpace> {
        match self {
            Space::Box(b) => Some(b),
            Space::Discrete { .. } => None,
        }
    }

    /// A short human-readable form, like Gymnasium's repr: `Box(-1.0, 1.0, (3,), float32)`.
    pub fn describe(&self) -> String {
        match self {
            Space::Discrete { n } => format!("Discrete({n})"),
            Space::Box(b) => {
                // float32 bounds print as float32 (4.8, not 4.800000190734863), like NumPy does.
                let num = |x: f64| match b.dtype {
                    DType::Float32 => format!("{}", x as f32),
                    DType::Float64 => format!("{x}"),
                    // NumPy's repr of a bool box: Box(False, True, ...).
                    DType::Bool if x != 0.0 => "True".to_string(),
                    DType::Bool => "False".to_string(),
                    DType::Uint8 => format!("{x}"),
                };
                let bound = |v: &[f64]| {
                    if v.windows(2).all(|w| w[0] == w[1]) {
                        v.first().map_or("[]".to_string(), |&x| num(x))
                    } else {
                        format!(
                            "[{}]",
                            v.iter().map(|&x| num(x)).collect::<Vec<_>>().join(", ")
                        )
                    }
                };
                let shape: Vec<String> = b.shape.iter().map(|d| d.to_string()).collect();
                let shape = if shape.len() == 1 {
                    format!("({},)", shape[0])
                } else {
                    format!("({})", shape.join(", "))
                };
                let dtype = match b.dtype {
                    DType::Float32 => "float32",
                    DType::Float64 => "float64",
                    DType::Bool => "bool",
                    DType::Uint8 => "uint8",
                };
                format!(
                    "Box({}, {}, {shape}, {dtype})",
                    bound(&b.low),
                    bound(&b.high)
                )
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn large_uniform_bounds_serialize_once_and_small_ones_as_lists() {
        let small = BoxSpace::uniform(0.0, 1.0, &[3], DType::Float32);
        let json = serde_json::to_value(&small).unwrap();
        assert_eq!(json["low"], serde_json::json!([0.0, 0.0, 0.0]));
        let frames = BoxSpace::uniform(0.0, 255.0, &[84, 84, 4], DType::Uint8);
        let json = serde_json::to_value(&frames).unwrap();
        assert_eq!(
            (json["low"].clone(), json["high"].clone()),
            (0.0.into(), 255.0.into())
        );
        assert_eq!(json["dtype"], "uint8");
    }

    #[test]
    fn uint8_boxes_hold_integers_and_sample_every_value() {
        let b = BoxSpace::uniform(0.0, 255.0, &[4000], DType::Uint8);
        assert!(b.contains(
            &[0.0, 255.0, 7.0]
                .repeat(1333)
                .into_iter()
                .chain([1.0])
                .collect::<Vec<_>>()
        ));
        assert!(!b.contains(&vec![0.5; 4000]));
        let x = b.sample(&mut rand::rng());
        assert!(b.contains(&x));
        assert!(
            x.contains(&255.0) && x.contains(&0.0),
            "4000 draws miss an end of 0..=255"
        );
    }
}
