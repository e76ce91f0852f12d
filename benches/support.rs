//! What rac-agent's benches share (included with `#[path]`): the `RAC_BENCH_*` overrides and a
//! random minibatch at Hopper sizes.
#![allow(dead_code)]

use burn::tensor::{Device, Distribution, Tensor};
use rac_agent::continuous::Batch;

/// Hopper-v5's observation size.
pub const OBS: usize = 11;
/// Hopper-v5's action size.
pub const ACT: usize = 3;

/// The positive integer in the environment variable `name`, else `default`.
pub fn env_usize(name: &str, default: usize) -> usize {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .filter(|&n| n > 0)
        .unwrap_or(default)
}

/// The median of `v` (the upper one of an even count).
pub fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// The plain device `RAC_BENCH_DEVICE` names: `flex` (the default), `cuda` (GPU 0, in a bench
/// built with `--features cuda`) or `wgpu` (the default adapter, `--features wgpu`); any other
/// value, or a GPU backend without its feature, ends the bench with a one-line message and
/// exit code 2.
pub fn bench_device() -> Device {
    match std::env::var("RAC_BENCH_DEVICE").as_deref() {
        Err(_) | Ok("flex") => Device::flex(),
        #[cfg(feature = "cuda")]
        Ok("cuda") => Device::cuda(0),
        #[cfg(feature = "wgpu")]
        Ok("wgpu") => Device::wgpu(Default::default()),
        Ok(other) => {
            eprintln!(
                "RAC_BENCH_DEVICE={other}: this bench runs on flex, or on cuda or wgpu when \
                 built with `--features cuda` or `--features wgpu`"
            );
            std::process::exit(2)
        }
    }
}

/// A random minibatch of `batch` Hopper-sized transitions (1% terminal).
pub fn hopper_batch(batch: usize, dev: &Device) -> Batch {
    Batch {
        obs: Tensor::random([batch, OBS], Distribution::Normal(0.0, 1.0), dev),
        action: Tensor::random([batch, ACT], Distribution::Uniform(-1.0, 1.0), dev),
        reward: Tensor::random([batch], Distribution::Normal(1.0, 1.0), dev),
        next_obs: Tensor::random([batch, OBS], Distribution::Normal(0.0, 1.0), dev),
        terminated: Tensor::random([batch], Distribution::Bernoulli(0.01), dev),
    }
}
