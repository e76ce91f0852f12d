//! Shared fixtures of the rac-core integration tests.
#![allow(dead_code)]

use rac_core::regularizer::{parse_spec, SharedRegularizer};

/// Every family and combinator, with non-default parameters too.
pub const SPECS: &[&str] = &[
    "shannon",
    "tsallis",
    "cos",
    "exp",
    "min",
    "poly",
    "mix",
    "tsallis(k=2, q=3)",
    "tsallis(k=1, q=1.5)",
    "tsallis(k=0.7, q=0.5)",
    "exp(k=1, q=2)",
    "exp(k=0.5, q=1)",
    "cos(theta=1.2)",
    "sin(theta=1)",
    "sin(theta=0.5)",
    "0.5*tsallis + shannon",
    "min(shannon, tsallis(k=2))",
    "min(cos, exp)",
];

pub fn all() -> Vec<(String, SharedRegularizer)> {
    SPECS
        .iter()
        .map(|s| (s.to_string(), parse_spec(s).expect("fixture specs parse")))
        .collect()
}

pub fn reg(spec: &str) -> SharedRegularizer {
    parse_spec(spec).expect("fixture spec parses")
}
