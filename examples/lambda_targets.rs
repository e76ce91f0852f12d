//! The `--lambda auto` target of every built-in regularizer for continuous actions:
//! `E[phi~(p(a))]` under the Gaussian `N(0, s^2 I_d)` of differential entropy `-d` (SAC's
//! target), on the continuous face `phi~` (tangent extension beyond density 1, and the raw
//! face for comparison), for d = 1, 3, 6, 8 (Pendulum, Hopper, HalfCheetah/Walker2d, Ant).
//!
//!   cargo run -p rac-agent --example lambda_targets
use rac_agent::learner::temperature::continuous_target;
use rac_core::{parse_spec, DensityExtension, DensityPhi};

fn main() {
    let dims = [1, 3, 6, 8];
    println!("| regularizer | extension | d = 1 | d = 3 | d = 6 | d = 8 |");
    println!("|---|---|---|---|---|---|");
    for spec in ["shannon", "tsallis", "exp", "cos", "min", "poly", "mix"] {
        for ext in [DensityExtension::Tangent, DensityExtension::Raw] {
            let phi = DensityPhi::new(parse_spec(spec).expect("built-in spec"), ext);
            let cells: Vec<String> = dims
                .iter()
                .map(|&d| match continuous_target(&phi, d) {
                    v if v.abs() >= 1e6 => format!("{v:.3e}"),
                    v => format!("{v:.4}"),
                })
                .collect();
            println!("| {spec} | {ext} | {} |", cells.join(" | "));
        }
    }
}
