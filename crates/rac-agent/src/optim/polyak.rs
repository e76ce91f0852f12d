//! Polyak averaging of target networks: `theta_bar <- (1 - tau) theta_bar + tau theta`
//! (SAC's soft update, tau = 0.005), generic over any module with the same structure.

use burn::module::{Module, ModuleMapper, ModuleVisitor, Param};
use burn::tensor::Tensor;

/// Collects the online network's float parameters, flattened, in visiting order.
struct Collect(Vec<Tensor<1>>);

impl ModuleVisitor for Collect {
    fn visit_float<const D: usize>(&mut self, param: &Param<Tensor<D>>) {
        self.0.push(param.val().inner().reshape([-1]));
    }
}

/// Mixes each target parameter with the online one of the same position.
struct Mix {
    online: std::vec::IntoIter<Tensor<1>>,
    tau: f64,
}

impl ModuleMapper for Mix {
    fn map_float<const D: usize>(&mut self, param: Param<Tensor<D>>) -> Param<Tensor<D>> {
        let Some(src) = self.online.next() else {
            return param;
        };
        let tau = self.tau;
        param.map(|t| {
            let dims = t.dims();
            t.mul_scalar(1.0 - tau) + src.reshape(dims).mul_scalar(tau)
        })
    }
}

/// Returns `target` moved towards `online` by `tau` (0: unchanged, 1: a copy). Both must come
/// from the same config (the same parameters in the same order); `online` may live on the
/// autodiff device, `target` on the plain one (`online.valid()`).
pub fn polyak_update<M: Module>(target: M, online: &M, tau: f64) -> M {
    let mut collect = Collect(Vec::new());
    online.visit(&mut collect);
    target.map(&mut Mix {
        online: collect.0.into_iter(),
        tau,
    })
}
