//! Wall-clock bench of MinAtar's 3x3 convolution (16 channels, stride 1, no padding, on the
//! flattened `[batch, 10 * 10 * C]` observations the encoder gets): Burn's `Conv2d` (channels
//! first, after a permute) against `conv_valid_nhwc`, defined here (one matmul over unfolded
//! patches, channels last, then the permute the MLP's input order needs), in the same process
//! and the same rounds, on flex.
//!
//! Cases: an update's batch of 32 (forward, ReLU, a sum and backward, on the autodiff device)
//! and acting's single row (forward alone, plain device), for Breakout's 4 channels and
//! Seaquest's 10. The table gives the median ms per call of each and the ratio burn / patches
//! (above 1: the patches are faster).
//!
//! Method: a plain `main` printing one Markdown table; `RAC_BENCH_WARMUP` untimed calls, then
//! `RAC_BENCH_TIMED` timed calls per case, round-robin over the two implementations in
//! `RAC_BENCH_ROUNDS` rounds so that a slow period of a shared machine hits both alike.
//!
//! Run: `cargo bench -p rac-agent --bench conv --profile dev`

#[path = "support.rs"]
mod support;
use burn::nn::conv::{Conv2d, Conv2dConfig};
use burn::tensor::activation::relu;
use burn::tensor::{Device, Distribution, Tensor};
use std::time::Instant;
use support::{env_usize, median};

const SIDE: usize = 10;
const OUT: usize = 16;

/// The encoder's convolution with Burn's `Conv2d`: `[batch, H*W*C]` -> `[batch, O*(H-2)*(W-2)]`.
fn burn_conv(conv: &Conv2d, obs: Tensor<2>, c: usize) -> Tensor<2> {
    let batch = obs.dims()[0];
    let image = obs.reshape([batch, SIDE, SIDE, c]).permute([0, 3, 1, 2]);
    relu(conv.forward(image)).reshape([batch as i32, -1])
}

/// The same with the unfolded patches.
fn patch_conv(conv: &Conv2d, obs: Tensor<2>, c: usize) -> Tensor<2> {
    let batch = obs.dims()[0];
    let image = obs.reshape([batch, SIDE, SIDE, c]);
    let y = conv_valid_nhwc(
        image,
        conv.weight.val(),
        conv.bias.as_ref().map(|b| b.val()),
    );
    relu(y).permute([0, 3, 1, 2]).reshape([batch as i32, -1])
}

/// The patch convolution (im2col), the candidate measured here (not in rac-agent: measured and
/// not kept, docs/benchmarks.md): `y[b, i, j, o] = bias[o] + sum_{di, dj, c} x[b, i + di, j + dj, c]
/// w[o, c, di, dj]`; `x: [B, H, W, C]`, `weight: [O, C, kh, kw]`, `bias: [O]`
/// -> `[B, H - kh + 1, W - kw + 1, O]`. Needs `kh <= H` and `kw <= W`.
fn conv_valid_nhwc(x: Tensor<4>, weight: Tensor<4>, bias: Option<Tensor<1>>) -> Tensor<4> {
    let [batch, h, w, c] = x.dims();
    let [out, _, kh, kw] = weight.dims();
    let (oh, ow) = (h + 1 - kh, w + 1 - kw);
    // Patch feature k = (di * kw + dj) * C + c: the slices in (di, dj) order, channels inside.
    let slices: Vec<Tensor<4>> = (0..kh)
        .flat_map(|di| (0..kw).map(move |dj| (di, dj)))
        .map(|(di, dj)| x.clone().narrow(1, di, oh).narrow(2, dj, ow))
        .collect();
    let columns = Tensor::cat(slices, 3).reshape([batch * oh * ow, kh * kw * c]);
    // w[o, c, di, dj] -> row (di * kw + dj) * C + c, column o.
    let matrix = weight.permute([2, 3, 1, 0]).reshape([kh * kw * c, out]);
    let mut y = columns.matmul(matrix);
    if let Some(bias) = bias {
        y = y + bias.reshape([1, out]);
    }
    y.reshape([batch, oh, ow, out])
}

type ConvFn = fn(&Conv2d, Tensor<2>, usize) -> Tensor<2>;

/// One call of `f`: forward alone, or forward, a sum and backward; its time in ms.
fn time_call(f: ConvFn, conv: &Conv2d, obs: &Tensor<2>, c: usize, backward: bool) -> f64 {
    let t = Instant::now();
    let y = f(conv, obs.clone(), c);
    if backward {
        let _ = y.sum().backward();
    } else {
        let _ = y.into_data();
    }
    t.elapsed().as_secs_f64() * 1e3
}

fn main() {
    let (warmup, timed, rounds) = (
        env_usize("RAC_BENCH_WARMUP", 20),
        env_usize("RAC_BENCH_TIMED", 200),
        env_usize("RAC_BENCH_ROUNDS", 5),
    );
    println!("| case | burn conv2d: ms | patches: ms | burn / patches |");
    println!("|---|---:|---:|---:|");
    for (game, c) in [("Breakout", 4), ("Seaquest", 10)] {
        for (batch, backward) in [(32, true), (1, false)] {
            let dev = if backward {
                Device::flex().autodiff()
            } else {
                Device::flex()
            };
            dev.seed(1);
            let conv = Conv2dConfig::new([c, OUT], [3, 3]).init(&dev);
            let obs = Tensor::random(
                [batch, SIDE * SIDE * c],
                Distribution::Uniform(0.0, 1.0),
                &dev,
            );
            let impls: [ConvFn; 2] = [burn_conv, patch_conv];
            let mut times = [Vec::new(), Vec::new()];
            for f in impls {
                for _ in 0..warmup {
                    time_call(f, &conv, &obs, c, backward);
                }
            }
            for _ in 0..rounds {
                for (k, f) in impls.iter().enumerate() {
                    for _ in 0..timed / rounds {
                        times[k].push(time_call(*f, &conv, &obs, c, backward));
                    }
                }
            }
            let [b, p] = times.map(median);
            let what = if backward {
                "forward + backward"
            } else {
                "forward"
            };
            println!(
                "| {game} (C = {c}), batch {batch}, {what} | {b:.3} | {p:.3} | {:.2} |",
                b / p
            );
        }
    }
}
