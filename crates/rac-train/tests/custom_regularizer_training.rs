//! A user's own regularizer trains through the library (`rac_train::train::train_with`): the
//! example runs a short CartPole job, and a regularizer that breaks Assumption 1 is refused
//! before anything is built.

#[path = "../../../examples/train_custom_regularizer.rs"]
#[allow(dead_code)] // its `main` is for `cargo run --example`
mod example;

use rac_core::{Regularizer, Tensor};
use rac_train::train::{train_with, RunConfig};
use std::sync::Arc;

#[test]
fn the_custom_regularizer_example_trains_and_logs_its_name() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("custom_reg_train");
    let _ = std::fs::remove_dir_all(&dir);
    example::run("CartPole", 1200, &dir).expect("the example trains");
    let config: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("config.json")).unwrap()).unwrap();
    assert_eq!(config["reg"], "half-square");
    let eval = std::fs::read_to_string(dir.join("eval.csv")).unwrap();
    assert_eq!(eval.lines().count(), 2, "{eval}"); // header + the evaluation at 1200
    assert!(dir.join("checkpoint/actor.bpk").is_file());
}

/// `phi(x) = x - 1`: increasing, so Assumption 1 fails.
#[derive(Debug)]
struct Increasing;

impl Regularizer for Increasing {
    fn name(&self) -> String {
        "increasing".into()
    }
    fn phi(&self, x: f64) -> f64 {
        x - 1.0
    }
    fn phi_tensor(&self, x: Tensor<1>) -> Tensor<1> {
        x.add_scalar(-1.0)
    }
}

#[test]
fn a_regularizer_that_breaks_assumption_1_is_refused() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("custom_reg_bad");
    let opts = RunConfig {
        env: "CartPole".into(),
        run_dir: Some(dir.clone()),
        ..RunConfig::default()
    };
    let err = format!(
        "{:#}",
        train_with(&opts, Arc::new(Increasing), false).unwrap_err()
    );
    assert!(err.contains("Assumption 1"), "{err}");
    assert!(
        !dir.join("config.json").exists(),
        "nothing is written for a refused regularizer"
    );
}
