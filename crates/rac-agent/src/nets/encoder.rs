//! The networks of the discrete agent: an MLP for vector observations; for small `H x W x C`
//! grids (MinAtar's 10x10xC) MinAtar's CNN (Young and Tian, 2019): one 3x3 convolution with 16
//! channels, stride 1, no padding, ReLU; for frames of at least 36x36 (Atari's 84x84x4 bytes)
//! the Nature DQN CNN (Mnih et al., 2015; SB3's `NatureCNN`): the frames scaled by 1/255, then
//! 8x8 stride 4 (32 channels), 4x4 stride 2 (64), 3x3 stride 1 (64), ReLU after each. Then the
//! fully connected layers (`hidden`: 128 units in MinAtar's setting, 512 in DQN's) and the
//! output.

use crate::nets::mlp::{Mlp, MlpConfig};
use burn::module::Module;
use burn::nn::conv::{Conv2d, Conv2dConfig};
use burn::tensor::activation::relu;
use burn::tensor::{Device, Tensor};

/// Channels of MinAtar's convolution.
pub const CONV_CHANNELS: usize = 16;

/// The smallest frame side that gets the Nature CNN (its three convolutions need 36).
pub const NATURE_MIN_SIDE: usize = 36;

/// The Nature CNN's layers: (output channels, kernel, stride).
const NATURE_LAYERS: [(usize, usize, usize); 3] = [(32, 8, 4), (64, 4, 2), (64, 3, 1)];

/// An optional convolution in front of an MLP. Observations come flattened, `[batch, H*W*C]`
/// in row-major `(row, column, channel)` order (NumPy's layout of MinAtar's `state()`).
#[derive(Module, Debug)]
pub struct Network {
    conv: Option<Conv2d>,
    /// The Nature CNN's convolutions (empty for the other encoders).
    nature: Vec<Conv2d>,
    /// `[H, W, C]` of a grid observation (unused without `conv`).
    grid: [usize; 3],
    mlp: Mlp,
}

impl Network {
    /// For `obs_shape = [H, W, C]` the CNN, for any other shape an MLP over the flat
    /// observation; `hidden` are the fully connected layers after the encoder.
    pub fn new(obs_shape: &[usize], hidden: &[usize], output: usize, device: &Device) -> Self {
        match *obs_shape {
            [h, w, c] if h >= NATURE_MIN_SIDE && w >= NATURE_MIN_SIDE => {
                let (mut side, mut channels) = ([h, w], c);
                let nature = NATURE_LAYERS
                    .iter()
                    .map(|&(out, k, stride)| {
                        let conv = Conv2dConfig::new([channels, out], [k, k])
                            .with_stride([stride, stride])
                            .init(device);
                        side = side.map(|n| (n - k) / stride + 1);
                        channels = out;
                        conv
                    })
                    .collect();
                Network {
                    conv: None,
                    nature,
                    grid: [h, w, c],
                    mlp: MlpConfig::new(channels * side[0] * side[1], hidden, output).init(device),
                }
            }
            [h, w, c] if h >= 3 && w >= 3 => Network {
                conv: Some(Conv2dConfig::new([c, CONV_CHANNELS], [3, 3]).init(device)),
                nature: Vec::new(),
                grid: [h, w, c],
                mlp: MlpConfig::new(CONV_CHANNELS * (h - 2) * (w - 2), hidden, output).init(device),
            },
            _ => Network {
                conv: None,
                nature: Vec::new(),
                grid: [0; 3],
                mlp: MlpConfig::new(obs_shape.iter().product(), hidden, output).init(device),
            },
        }
    }

    /// `[batch, obs_dim] -> [batch, output]`.
    pub fn forward(&self, obs: Tensor<2>) -> Tensor<2> {
        if !self.is_cnn() {
            return self.mlp.forward(obs);
        }
        let [batch, _] = obs.dims();
        let [h, w, c] = self.grid;
        let image = obs
            .reshape([batch as i32, h as i32, w as i32, c as i32])
            .permute([0, 3, 1, 2]); // [batch, C, H, W]
        let features = match &self.conv {
            Some(conv) => relu(conv.forward(image)),
            None => self
                .nature
                .iter()
                .fold(image.div_scalar(255.0), |x, conv| relu(conv.forward(x))),
        };
        self.mlp.forward(features.reshape([batch as i32, -1]))
    }

    /// True for the CNN encoders.
    pub fn is_cnn(&self) -> bool {
        self.conv.is_some() || !self.nature.is_empty()
    }

    /// True for the Nature CNN.
    pub fn is_nature_cnn(&self) -> bool {
        !self.nature.is_empty()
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

    #[test]
    fn the_nature_cnn_has_dqns_shapes_and_reads_bytes() {
        let dev = Device::flex();
        dev.seed(2);
        let net = Network::new(&[84, 84, 4], &[512], 6, &dev);
        assert!(net.is_nature_cnn());
        let dims: Vec<[usize; 4]> = net.nature.iter().map(|c| c.weight.val().dims()).collect();
        assert_eq!(dims, vec![[32, 4, 8, 8], [64, 32, 4, 4], [64, 64, 3, 3]]);
        // 64 x 7 x 7 = 3136 features into the 512-unit layer (SB3's NatureCNN).
        let n_params: usize = net.num_params();
        let conv = 32 * (4 * 64 + 1) + 64 * (32 * 16 + 1) + 64 * (64 * 9 + 1);
        assert_eq!(n_params, conv + (3136 * 512 + 512) + (512 * 6 + 6));
        let frames: Vec<f32> = (0..2 * 84 * 84 * 4).map(|k| (k % 256) as f32).collect();
        let x = Tensor::<1>::from_floats(frames.as_slice(), &dev).reshape([2, 84 * 84 * 4]);
        let q = values(net.forward(x.clone()));
        assert_eq!(q.len(), 12);
        assert!(q.iter().all(|v| v.is_finite()));
        // The layers by hand on x / 255 give the same Q-values (tol 1e-4).
        let image = x
            .reshape([2, 84, 84, 4])
            .permute([0, 3, 1, 2])
            .div_scalar(255.0);
        let features = net.nature.iter().fold(image, |h, c| relu(c.forward(h)));
        let by_hand = values(net.mlp.forward(features.reshape([2, -1])));
        for (a, b) in q.iter().zip(&by_hand) {
            assert!((a - b).abs() < 1e-4, "{a} vs {b}");
        }
    }
}
