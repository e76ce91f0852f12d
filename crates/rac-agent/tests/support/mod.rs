//! What rac-agent's integration tests share: an owned host minibatch, a module's weights.
#![allow(dead_code)]

use burn::module::{Module, ModuleVisitor, Param};
use burn::tensor::Tensor;
use rac_agent::learner::agent::HostRows;

/// Every float parameter of a module, flattened, in visiting order.
struct Flat(Vec<f32>);

impl ModuleVisitor for Flat {
    fn visit_float<const D: usize>(&mut self, param: &Param<Tensor<D>>) {
        let v = param.val().into_data().convert::<f32>();
        self.0.extend(v.try_to_vec::<f32>().unwrap());
    }
}

/// The float parameters of `m`, flattened, in visiting order.
pub fn flat<M: Module>(m: &M) -> Vec<f32> {
    let mut f = Flat(Vec::new());
    m.visit(&mut f);
    f.0
}

/// A batch of `b` CartPole-sized transitions (obs 4, actions 0-2 as floats), every fourth
/// terminal, in the learner's host row format.
pub fn data(b: usize) -> HostRows {
    let wave = |k: usize, s: f32| (k as f32 * s).sin();
    HostRows {
        obs: (0..b * 4).map(|k| wave(k, 0.37)).collect(),
        action: (0..b).map(|i| (i % 3) as f32).collect(),
        reward: (0..b).map(|i| 0.1 * i as f32).collect(),
        next_obs: (0..b * 4).map(|k| wave(k, 0.53)).collect(),
        terminated: (0..b).map(|i| (i % 4 == 0) as u8 as f32).collect(),
    }
}
