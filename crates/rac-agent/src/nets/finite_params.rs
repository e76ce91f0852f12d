//! Whether a module's parameters are all finite. A finite loss can still come with an update
//! that leaves a non-finite weight (an infinite gradient, an absurd learning rate); the training
//! loop asks this before it saves a checkpoint after a divergence, so that it never replaces
//! the last good checkpoint with a broken one.

use burn::module::{Module, ModuleVisitor, Param};
use burn::tensor::Tensor;

struct AllFinite(bool);

impl ModuleVisitor for AllFinite {
    fn visit_float<const D: usize>(&mut self, param: &Param<Tensor<D>>) {
        if self.0 {
            // x * 0 is 0 for a finite x and NaN for NaN or +-inf: the sum is 0 iff all are finite
            // (a plain sum could overflow on large finite weights).
            let zeros = (param.val() * 0.0).sum();
            self.0 = crate::learner::update::scalar(zeros) == 0.0;
        }
    }
}

/// True if every float parameter of `module` is finite (one reduction per parameter tensor).
pub fn all_finite<M: Module>(module: &M) -> bool {
    let mut check = AllFinite(true);
    module.visit(&mut check);
    check.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use burn::nn::LinearConfig;
    use burn::tensor::{Device, TensorData};

    #[test]
    fn a_single_nan_or_inf_weight_is_found_and_large_finite_ones_pass() {
        let dev = Device::default();
        let layer = LinearConfig::new(3, 4).init(&dev);
        assert!(all_finite(&layer));
        for bad in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY, 3e38, -3e38] {
            let mut v = layer.weight.val().into_data().try_to_vec::<f32>().unwrap();
            v[5] = bad;
            let mut broken = layer.clone();
            broken.weight = Param::from_tensor(Tensor::from_data(TensorData::new(v, [3, 4]), &dev));
            assert_eq!(all_finite(&broken), bad.is_finite(), "weight {bad}");
        }
    }
}
