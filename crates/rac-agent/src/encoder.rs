//! The networks of the discrete agent: an MLP for vector observations, and for `H x W x C`
//! grids (MinAtar's 10x10xC) MinAtar's small CNN (Young and Tian, 2019): one 3x3 convolution
//! with 16 channels, stride 1, no padding, ReLU, then the fully connected layers (`hidden`,
//! 128 units in the paper's and MinAtar's setting) and the output.

use crate::mlp::{Mlp, MlpConfig};
use burn::module::Module;
use burn::nn::conv::{Conv2d, Conv2dConfig};
use burn::tensor::activation::relu;
use burn::tensor::{Device, Tensor};

/// Channels of MinAtar's convolution.
pub const CONV_CHANNELS: usize = 16;

/// An optional convolution in front of an MLP. Observations come flattened, `[batch, H*W*C]`
/// in row-major `(row, column, channel)` order (NumPy's layout of MinAtar's `state()`).
#[derive(Module, Debug)]
pub struct Network {
    conv: Option<Conv2d>,
    /// `[H, W, C]` of a grid observation (unused without `conv`).
    grid: [usize; 3],
    mlp: Mlp,
}

impl Network {
    /// For `obs_shape = [H, W, C]` the CNN, for any other shape an MLP over the flat
    /// observation; `hidden` are the fully connected layers after the encoder.
    pub fn new(obs_shape: &[usize], hidden: &[usize], output: usize, device: &Device) -> Self {
        match *obs_shape {
            [h, w, c] if h >= 3 && w >= 3 => Network {
                conv: Some(Conv2dConfig::new([c, CONV_CHANNELS], [3, 3]).init(device)),
                grid: [h, w, c],
                mlp: MlpConfig::new(CONV_CHANNELS * (h - 2) * (w - 2), hidden, output).init(device),
            },
            _ => Network {
                conv: None,
                grid: [0; 3],
                mlp: MlpConfig::new(obs_shape.iter().product(), hidden, output).init(device),
            },
        }
    }

    /// `[batch, obs_dim] -> [batch, output]`.
    pub fn forward(&self, obs: Tensor<2>) -> Tensor<2> {
        let Some(conv) = &self.conv else {
            return self.mlp.forward(obs);
        };
        let [batch, _] = obs.dims();
        let [h, w, c] = self.grid;
        let image = obs
            .reshape([batch as i32, h as i32, w as i32, c as i32])
            .permute([0, 3, 1, 2]); // [batch, C, H, W]
        let features = relu(conv.forward(image)).reshape([batch as i32, -1]);
        self.mlp.forward(features)
    }

    /// True for the CNN encoder.
    pub fn is_cnn(&self) -> bool {
        self.conv.is_some()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn values<const D: usize>(t: Tensor<D>) -> Vec<f64> {
        t.into_data().convert::<f64>().try_to_vec::<f64>().unwrap()
    }

    #[test]
    fn the_cnn_reads_the_grid_in_row_column_channel_order() {
        let dev = Device::flex();
        dev.seed(1);
        // A 3x3x2 grid: the valid 3x3 convolution sees it whole, one output per channel.
        let net = Network::new(&[3, 3, 2], &[4], 1, &dev);
        assert!(net.is_cnn());
        let obs: Vec<f32> = (0..18).map(|k| ((k * 7) % 5) as f32 - 2.0).collect();
        let x = Tensor::<1>::from_floats(obs.as_slice(), &dev).reshape([1, 18]);
        let conv = net.conv.as_ref().unwrap();
        let got = values(relu(
            conv.forward(x.clone().reshape([1, 3, 3, 2]).permute([0, 3, 1, 2])),
        ));
        let w = values(conv.weight.val()); // [16, 2, 3, 3]
        let b = values(conv.bias.as_ref().unwrap().val());
        for o in 0..CONV_CHANNELS {
            let mut want = b[o];
            for (i, j, c) in
                (0..3).flat_map(|i| (0..3).flat_map(move |j| (0..2).map(move |c| (i, j, c))))
            {
                want += w[((o * 2 + c) * 3 + i) * 3 + j] * obs[(i * 3 + j) * 2 + c] as f64;
            }
            assert!(
                (got[o] - want.max(0.0)).abs() < 1e-5,
                "channel {o}: {} vs {want} (tol 1e-5)",
                got[o]
            );
        }
        assert_eq!(net.forward(x).dims(), [1, 1]);
        let mlp = Network::new(&[7], &[4], 2, &dev);
        assert!(!mlp.is_cnn());
    }
}
