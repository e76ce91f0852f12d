//! Each member's `lambda phi(pi(a|s))` on a stacked `[K, batch]` log-density, with as few
//! device ops as the population has distinct regularizers: the members are grouped by
//! regularizer, each group's rows gathered, its `phi` applied once, and the rows put back in
//! member order (a gather, differentiable). A population of 3 regularizers x many seeds and
//! lambdas costs three `phi` evaluations per loss, not one per member.

use burn::tensor::{Device, Int, Tensor};
use rac_core::DensityPhi;

/// Densities at which two regularizers must agree to share a group (with equal names).
const PROBES: [f64; 7] = [1e-6, 1e-2, 0.3, 0.7, 1.0, 3.0, 1e4];

/// One group: the regularizer some members share, and their row indices on both devices.
struct Group {
    phi: DensityPhi,
    rows: [Tensor<1, Int>; 2],
}

/// The members' regularizers, grouped, and their lambdas.
pub struct MemberPhis {
    groups: Vec<Group>,
    /// The inverse of the groups' concatenated order, on the plain and the autodiff device
    /// (`None` with one group: nothing to reorder).
    order: Option<[Tensor<1, Int>; 2]>,
    /// lambda per member, `[K, 1]`, on the plain and the autodiff device.
    lambda: [Tensor<2>; 2],
}

/// Whether `a` and `b` are the same regularizer: the same name, the same extension above 1
/// and bit-equal `phi~` at every probe density.
fn same(a: &DensityPhi, b: &DensityPhi) -> bool {
    a.reg().name() == b.reg().name()
        && a.extension() == b.extension()
        && PROBES
            .iter()
            .all(|&x| a.phi(x).to_bits() == b.phi(x).to_bits())
}

/// `idx` as an index tensor on the plain and on the autodiff device `dev`.
fn indices(idx: &[usize], dev: &Device) -> [Tensor<1, Int>; 2] {
    let ints: Vec<i64> = idx.iter().map(|&i| i as i64).collect();
    let plain = Tensor::<1, Int>::from_ints(ints.as_slice(), &dev.clone().inner());
    [plain, Tensor::<1, Int>::from_ints(ints.as_slice(), dev)]
}

impl MemberPhis {
    /// Member `k` has `phis[k]` and `lambdas[k]`; `dev` is the learner's autodiff device. All
    /// uploads happen here, none per update.
    pub fn new(phis: Vec<DensityPhi>, lambdas: &[f64], dev: &Device) -> Self {
        let mut grouped: Vec<(DensityPhi, Vec<usize>)> = Vec::new();
        for (k, phi) in phis.into_iter().enumerate() {
            match grouped.iter_mut().find(|(p, _)| same(p, &phi)) {
                Some((_, members)) => members.push(k),
                None => grouped.push((phi, vec![k])),
            }
        }
        let concatenated: Vec<usize> = grouped.iter().flat_map(|(_, m)| m.clone()).collect();
        let mut inverse = vec![0; concatenated.len()];
        for (position, &k) in concatenated.iter().enumerate() {
            inverse[k] = position;
        }
        let order = (grouped.len() > 1).then(|| indices(&inverse, dev));
        let column: Vec<f32> = lambdas.iter().map(|&l| l as f32).collect();
        let lambda = Tensor::<1>::from_floats(column.as_slice(), &dev.clone().inner())
            .reshape([lambdas.len() as i32, 1]);
        MemberPhis {
            groups: grouped
                .into_iter()
                .map(|(phi, members)| Group {
                    rows: indices(&members, dev),
                    phi,
                })
                .collect(),
            order,
            lambda: [lambda.clone(), lambda.autodiff()],
        }
    }

    /// The number of distinct regularizers.
    pub fn groups(&self) -> usize {
        self.groups.len()
    }

    /// `lambda_k phi_k~(pi)` for every member `k`, from `log pi` (`[K, batch]`, on either
    /// device; the regularizers' continuous faces, [`DensityPhi::phi_from_log_prob_t`]).
    pub fn lambda_phi(&self, log_prob: Tensor<2>) -> Tensor<2> {
        let side = usize::from(log_prob.is_autodiff());
        let phi = match &self.order {
            None => self.groups[0].phi.phi_from_log_prob_t(log_prob),
            Some(order) => {
                let parts = self
                    .groups
                    .iter()
                    .map(|g| {
                        let rows = log_prob.clone().select(0, g.rows[side].clone());
                        g.phi.phi_from_log_prob_t(rows)
                    })
                    .collect();
                Tensor::cat(parts, 0).select(0, order[side].clone())
            }
        };
        phi * self.lambda[side].clone()
    }
}
