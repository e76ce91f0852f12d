//! The seven regularizers of the paper's Section 5.1, exactly as written there.

use std::sync::Arc;

use super::{Cosine, Exponential, Min, Shannon, SharedRegularizer, Tsallis, WeightedSum};

/// The names of the presets, in the paper's order.
pub const PRESET_NAMES: [&str; 7] = ["shannon", "tsallis", "cos", "exp", "min", "poly", "mix"];

/// A preset by name (`shannon`, `tsallis`, `cos`, `exp`, `min`, `poly`, `mix`), or `None`.
///
/// - `shannon`: `-ln x`; `tsallis`: `(1 - x)/2`; `cos`: `cos(pi x / 2)`; `exp`: `e - e^x`;
/// - `min`: `min{-ln x, 2(1 - x)}`; `poly`: `(1 - x)/2 + (1 - x^2)`; `mix`: `-ln x + (1 - x)/2`.
pub fn preset(name: &str) -> Option<SharedRegularizer> {
    let tsallis = |k: f64, q: f64| -> SharedRegularizer {
        Arc::new(Tsallis::new(k, q).expect("preset parameters are valid"))
    };
    let sum = |terms: Vec<(f64, SharedRegularizer)>| -> SharedRegularizer {
        Arc::new(WeightedSum::new(terms).expect("preset weights are valid"))
    };
    Some(match name {
        "shannon" => Arc::new(Shannon),
        "tsallis" => Arc::new(Tsallis::default()),
        "cos" => Arc::new(Cosine::default()),
        "exp" => Arc::new(Exponential::default()),
        "min" => Arc::new(Min::new(Arc::new(Shannon), tsallis(2.0, 2.0))),
        // (1 - x^2) = tsallis(k=2, q=3) since k/(q-1) = 1.
        "poly" => sum(vec![(1.0, tsallis(0.5, 2.0)), (1.0, tsallis(2.0, 3.0))]),
        "mix" => sum(vec![(1.0, Arc::new(Shannon)), (1.0, tsallis(0.5, 2.0))]),
        _ => return None,
    })
}
