//! A population's networks stacked: K independent MLPs of one shape held as `[K, in, out]`
//! weights, so that one batched matmul serves all K members (`[K, batch, in] -> [K, batch,
//! out]`). Member `k`'s slice is exactly the MLP it was built from ([`StackedMlp::stack`]), and
//! nothing mixes members: a batched matmul multiplies each member's batch by that member's
//! weights, the bias and ReLU are elementwise, so member `k`'s outputs and gradients depend only
//! on member `k`'s inputs and weights.
//!
//! This is the building block of population training (many seeds or lambdas in one process);
//! `benches/stacked.rs` measures it against K separate networks.

use crate::nets::mlp::Mlp;
use burn::module::{Module, Param};
use burn::nn::Linear;
use burn::tensor::Tensor;

/// One stacked linear layer: `y_k = x_k W_k + b_k` for every member `k`.
#[derive(Module, Debug)]
pub struct StackedLinear {
    /// `[K, in, out]`.
    pub weight: Param<Tensor<3>>,
    /// `[K, 1, out]`.
    pub bias: Param<Tensor<3>>,
}

impl StackedLinear {
    /// `[K, batch, in] -> [K, batch, out]`.
    pub fn forward(&self, x: Tensor<3>) -> Tensor<3> {
        x.matmul(self.weight.val()) + self.bias.val()
    }
}

/// K MLPs of one shape, stacked layer by layer (ReLU after every layer but the last).
#[derive(Module, Debug)]
pub struct StackedMlp {
    layers: Vec<StackedLinear>,
}

impl StackedMlp {
    /// Stacks `members` (all of one shape, at least one): member `k` of the result computes what
    /// `members[k]` computes.
    pub fn stack(members: &[Mlp]) -> Self {
        assert!(!members.is_empty(), "a population has at least one member");
        let depth = members[0].layers().len();
        let layers = (0..depth)
            .map(|i| {
                let weights: Vec<Tensor<3>> = members
                    .iter()
                    .map(|m| m.layers()[i].weight.val().unsqueeze_dim(0))
                    .collect();
                let biases: Vec<Tensor<3>> = members
                    .iter()
                    .map(|m| {
                        let layer = &m.layers()[i];
                        let out = layer.weight.dims()[1];
                        layer
                            .bias
                            .as_ref()
                            .map_or_else(
                                || Tensor::zeros([out], &layer.weight.device()),
                                |b| b.val(),
                            )
                            .reshape([1, 1, out as i32])
                    })
                    .collect();
                StackedLinear {
                    // Detached: the stack's parameters are leaves of their own.
                    weight: Param::from_tensor(Tensor::cat(weights, 0).detach()),
                    bias: Param::from_tensor(Tensor::cat(biases, 0).detach()),
                }
            })
            .collect();
        StackedMlp { layers }
    }

    /// Member `k`'s network, as [`Self::stack`] took it in (a copy: the stack is unchanged).
    pub fn member(&self, k: usize) -> Mlp {
        let layers = self
            .layers
            .iter()
            .map(|layer| {
                let weight = layer.weight.val().narrow(0, k, 1).squeeze_dim::<2>(0);
                let out = weight.dims()[1];
                let bias = layer.bias.val().narrow(0, k, 1).reshape([out as i32]);
                Linear {
                    weight: Param::from_tensor(weight.detach()),
                    bias: Some(Param::from_tensor(bias.detach())),
                }
            })
            .collect();
        Mlp::from_layers(layers)
    }

    /// Members in the stack.
    pub fn members(&self) -> usize {
        self.layers[0].weight.dims()[0]
    }

    /// `[K, batch, input] -> [K, batch, output]`.
    pub fn forward(&self, x: Tensor<3>) -> Tensor<3> {
        crate::nets::mlp::relu_between(&self.layers, x, |layer, h| layer.forward(h))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nets::mlp::MlpConfig;
    use burn::tensor::{Device, Distribution};

    fn values<const D: usize>(t: Tensor<D>) -> Vec<f32> {
        t.into_data().convert::<f32>().try_to_vec::<f32>().unwrap()
    }

    fn members(k: usize, dev: &Device) -> Vec<Mlp> {
        (0..k)
            .map(|i| {
                dev.seed(100 + i as u64);
                MlpConfig::new(5, &[32, 32], 3).init(dev)
            })
            .collect()
    }

    #[test]
    fn each_member_computes_what_its_own_network_computes_bit_for_bit() {
        let dev = Device::flex();
        let nets = members(4, &dev);
        let stacked = StackedMlp::stack(&nets);
        assert_eq!(stacked.members(), 4);
        let x = Tensor::<3>::random([4, 16, 5], Distribution::Uniform(-2.0, 2.0), &dev);
        let y = stacked.forward(x.clone());
        for (k, net) in nets.iter().enumerate() {
            let xk = x.clone().narrow(0, k, 1).squeeze_dim::<2>(0);
            let yk = y.clone().narrow(0, k, 1).squeeze_dim::<2>(0);
            assert_eq!(values(yk), values(net.forward(xk.clone())), "member {k}");
            // What the stack gives back as member k computes the same.
            let back = stacked.member(k).forward(xk);
            assert_eq!(
                values(back),
                values(net.forward(x.clone().narrow(0, k, 1).squeeze_dim::<2>(0)))
            );
        }
    }

    #[test]
    fn each_members_gradient_is_what_its_own_network_gets_bit_for_bit() {
        let dev = Device::flex().autodiff();
        let nets = members(3, &dev);
        let stacked = StackedMlp::stack(&nets);
        let x = Tensor::<3>::random([3, 16, 5], Distribution::Uniform(-2.0, 2.0), &dev);
        // The population's loss: the sum of the members' mean squared outputs.
        let loss = stacked.forward(x.clone()).square().mean_dim(1).sum();
        let grads = loss.backward();
        let w = values(stacked.layers[1].weight.val().grad(&grads).unwrap());
        let per = 32 * 32;
        for (k, net) in nets.iter().enumerate() {
            let xk = x.clone().narrow(0, k, 1).squeeze_dim::<2>(0);
            let own = net.forward(xk).square().mean_dim(0).sum().backward();
            let wk = values(net.layers()[1].weight.val().grad(&own).unwrap());
            assert_eq!(w[k * per..(k + 1) * per], wk[..], "member {k}");
        }
    }

    #[test]
    fn perturbing_one_member_changes_no_other_members_outputs_or_gradients() {
        let dev = Device::flex().autodiff();
        let stacked = StackedMlp::stack(&members(3, &dev));
        let x = Tensor::<3>::random([3, 8, 5], Distribution::Uniform(-1.0, 1.0), &dev);
        let grads_of = |x: Tensor<3>| {
            let y = stacked.forward(x);
            let loss = y.clone().square().mean_dim(1).mean_dim(2).sum();
            let grads = loss.backward();
            let w = stacked.layers[0].weight.val();
            (values(y.inner()), values(w.grad(&grads).unwrap()))
        };
        let (y0, g0) = grads_of(x.clone());
        // Member 1's batch replaced by large values.
        let other = Tensor::<3>::full([1, 8, 5], 50.0, &dev);
        let x1 = Tensor::cat(
            vec![x.clone().narrow(0, 0, 1), other, x.clone().narrow(0, 2, 1)],
            0,
        );
        let (y1, g1) = grads_of(x1);
        let (per_y, per_g) = (8 * 3, 5 * 32);
        for k in [0, 2] {
            assert_eq!(
                y0[k * per_y..(k + 1) * per_y],
                y1[k * per_y..(k + 1) * per_y]
            );
            assert_eq!(
                g0[k * per_g..(k + 1) * per_g],
                g1[k * per_g..(k + 1) * per_g]
            );
        }
        assert_ne!(g0[per_g..2 * per_g], g1[per_g..2 * per_g]);
    }
}
