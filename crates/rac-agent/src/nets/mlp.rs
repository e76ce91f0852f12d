//! A multilayer perceptron with ReLU between layers (SAC's 256-256 networks).

use burn::module::Module;
use burn::nn::{Linear, LinearConfig};
use burn::tensor::activation::relu;
use burn::tensor::{Device, Tensor};
use serde::{Deserialize, Serialize};

/// The shape of an [`Mlp`]: `input -> hidden[0] -> ... -> output`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MlpConfig {
    /// Input width.
    pub input: usize,
    /// Hidden layer widths.
    pub hidden: Vec<usize>,
    /// Output width.
    pub output: usize,
}

impl MlpConfig {
    /// The shape `input -> hidden -> output`.
    pub fn new(input: usize, hidden: &[usize], output: usize) -> Self {
        MlpConfig {
            input,
            hidden: hidden.to_vec(),
            output,
        }
    }

    /// Builds the network on `device` (Burn's default Kaiming-uniform initialization).
    pub fn init(&self, device: &Device) -> Mlp {
        let sizes: Vec<usize> = std::iter::once(self.input)
            .chain(self.hidden.iter().copied())
            .chain([self.output])
            .collect();
        let layers = sizes
            .windows(2)
            .map(|w| LinearConfig::new(w[0], w[1]).init(device))
            .collect();
        Mlp { layers }
    }
}

/// Linear layers with ReLU after every layer but the last.
#[derive(Module, Debug)]
pub struct Mlp {
    layers: Vec<Linear>,
}

impl Mlp {
    /// The network of these linear layers, input first (a stacked population's member,
    /// `crate::nets::stacked::StackedMlp::member`).
    pub(crate) fn from_layers(layers: Vec<Linear>) -> Self {
        Mlp { layers }
    }

    /// The linear layers, input first.
    pub fn layers(&self) -> &[Linear] {
        &self.layers
    }

    /// `[batch, input] -> [batch, output]`.
    pub fn forward(&self, x: Tensor<2>) -> Tensor<2> {
        relu_between(&self.layers, x, |layer, h| layer.forward(h))
    }
}

/// `layers` applied in order by `forward`, with ReLU after every layer but the last (the shape
/// of [`Mlp`] and of `crate::nets::stacked::StackedMlp`).
pub(crate) fn relu_between<L, const D: usize>(
    layers: &[L],
    x: Tensor<D>,
    forward: impl Fn(&L, Tensor<D>) -> Tensor<D>,
) -> Tensor<D> {
    let last = layers.len().saturating_sub(1);
    layers.iter().enumerate().fold(x, |h, (i, layer)| {
        let h = forward(layer, h);
        if i < last {
            relu(h)
        } else {
            h
        }
    })
}
