//! Criterion bench of the regularized greedy step (Theorem 1), per state, for each regularizer
//! at |A| = 10 and 100. The closed forms (softmax, sparsemax, entmax) are benchmarked side by
//! side with the generic solver on the same inputs, which is their reference.
//!
//! Run: `cargo bench -p rac-core --bench greedy`

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion};
use rac_core::greedy::greedy_generic;
use rac_core::greedy_step;
use rac_core::regularizer::presets::{preset, PRESET_NAMES};
use rac_core::regularizer::{parse_spec, SharedRegularizer};

fn q_values(n: usize) -> Vec<f64> {
    (0..n).map(|i| ((i * 7919) % 101) as f64 / 25.0).collect()
}

fn bench(c: &mut Criterion) {
    let mut regs: Vec<(String, SharedRegularizer)> = PRESET_NAMES
        .iter()
        .map(|n| (n.to_string(), preset(n).unwrap()))
        .collect();
    regs.push((
        "tsallis(q=3)".into(),
        parse_spec("tsallis(k=2, q=3)").unwrap(),
    ));
    regs.push(("sin".into(), parse_spec("sin(theta=1)").unwrap()));
    for n in [10usize, 100] {
        let q = q_values(n);
        let mut group = c.benchmark_group(format!("greedy_step/A={n}"));
        for (name, reg) in &regs {
            group.bench_with_input(BenchmarkId::new("dispatch", name), &q, |b, q| {
                b.iter(|| greedy_step(reg.as_ref(), black_box(q), 0.1).unwrap())
            });
            if matches!(name.as_str(), "shannon" | "tsallis" | "tsallis(q=3)") {
                group.bench_with_input(BenchmarkId::new("generic", name), &q, |b, q| {
                    b.iter(|| greedy_generic(reg.as_ref(), black_box(q), 0.1).unwrap())
                });
            }
        }
        group.finish();
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
