//! K members' minibatches as one stacked batch on the learner's autodiff device: stacked from
//! batches already there ([`StackedBatch::stack`]: a device replay's gathers), or uploaded
//! from the host in one transfer with the members' noise ([`StackedBatch::upload`]), so that
//! on a GPU a stacked update's inputs cost one copy, not one per member.

use crate::continuous::Batch;
use crate::learner::agent::HostBatch;
use burn::tensor::{Device, Tensor};

/// K minibatches stacked, one per member, on the learner's autodiff device.
#[derive(Debug, Clone)]
pub struct StackedBatch {
    /// `[K, batch, obs_dim]`.
    pub obs: Tensor<3>,
    /// `[K, batch, act_dim]`.
    pub action: Tensor<3>,
    /// `[K, batch]`.
    pub reward: Tensor<2>,
    /// `[K, batch, obs_dim]`.
    pub next_obs: Tensor<3>,
    /// 1 for a terminal transition, else 0, `[K, batch]`.
    pub terminated: Tensor<2>,
}

/// The two noises of a stacked update, `[K, batch, act_dim]` each on the plain device:
/// `eps_next` for `a' ~ pi(.|s')`, `eps_pi` for `a ~ pi(.|s)`.
pub type StackedNoise = (Tensor<3>, Tensor<3>);

impl StackedBatch {
    /// Member `k` trains on `batches[k]` (all of one size).
    pub fn stack(batches: &[Batch]) -> Self {
        fn cat<const D: usize, const E: usize>(parts: Vec<Tensor<D>>) -> Tensor<E> {
            Tensor::cat(
                parts.into_iter().map(|t| t.unsqueeze_dim::<E>(0)).collect(),
                0,
            )
        }
        StackedBatch {
            obs: cat(batches.iter().map(|b| b.obs.clone()).collect()),
            action: cat(batches.iter().map(|b| b.action.clone()).collect()),
            reward: cat(batches.iter().map(|b| b.reward.clone()).collect()),
            next_obs: cat(batches.iter().map(|b| b.next_obs.clone()).collect()),
            terminated: cat(batches.iter().map(|b| b.terminated.clone()).collect()),
        }
    }

    /// Member `k`'s host minibatch `batches[k]` (all of one size) and its two noises
    /// `noise[k]` (`[batch * act_dim]` row-major each: `eps_next`, `eps_pi`), on the autodiff
    /// device `dev` in one transfer: the stack and its noise, the values exactly those of the
    /// members' own uploads ([`HostBatch::upload`]).
    pub fn upload<'a>(
        batches: &[HostBatch<'a>],
        noise: &[[&'a [f32]; 2]],
        dev: &Device,
    ) -> (Self, StackedNoise) {
        let field = |f: fn(&HostBatch<'a>) -> &'a [f32]| batches.iter().map(f).collect::<Vec<_>>();
        let eps = |i: usize| noise.iter().map(|n| n[i]).collect::<Vec<_>>();
        let fields = [
            field(|b| b.obs),
            field(|b| b.action),
            field(|b| b.reward),
            field(|b| b.next_obs),
            field(|b| b.terminated),
            eps(0),
            eps(1),
        ];
        let rows = batches.first().map_or(0, |b| b.len());
        let mut t = upload_fields(&fields, rows, dev).into_iter();
        let mut next = || t.next().expect("seven fields");
        let [k, b] = [batches.len(), rows];
        let (obs, action) = (next(), next());
        let reward = next().reshape([k, b]);
        let (next_obs, terminated) = (next(), next().reshape([k, b]));
        let noise = (next().inner(), next().inner());
        let batch = StackedBatch {
            obs,
            action,
            reward,
            next_obs,
            terminated,
        };
        (batch, noise)
    }
}

/// The two noises of K members (`noise[k]`, `[rows * act_dim]` row-major each) on `dev` in one
/// transfer, `[K, rows, act_dim]` each on the plain device (for minibatches already on the
/// device).
pub fn upload_noise(noise: &[[&[f32]; 2]], rows: usize, dev: &Device) -> StackedNoise {
    let eps = |i: usize| noise.iter().map(|n| n[i]).collect::<Vec<_>>();
    let mut t = upload_fields(&[eps(0), eps(1)], rows, dev).into_iter();
    let mut next = || t.next().expect("two noises").inner();
    (next(), next())
}

/// `fields[f][k]`, field `f` of member `k` (`[rows * cols_f]` row-major), uploaded to `dev` in
/// one transfer, field after field, and cut there into one `[K, rows, cols_f]` view per field.
fn upload_fields(fields: &[Vec<&[f32]>], rows: usize, dev: &Device) -> Vec<Tensor<3>> {
    let whole: Vec<f32> = fields
        .iter()
        .flatten()
        .flat_map(|p| p.iter().copied())
        .collect();
    let whole = crate::learner::update::upload(&whole, dev);
    let mut start = 0;
    fields
        .iter()
        .map(|parts| {
            let (k, len) = (parts.len(), parts.first().map_or(0, |p| p.len()));
            let cols = len / rows.max(1);
            let t = whole.clone().narrow(0, start, k * len);
            start += k * len;
            t.reshape([k as i32, rows as i32, cols as i32])
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::learner::agent::HostRows;

    fn values<const D: usize>(t: Tensor<D>) -> (Vec<usize>, Vec<f32>) {
        let dims = t.dims().to_vec();
        (
            dims,
            t.into_data().convert::<f32>().try_to_vec::<f32>().unwrap(),
        )
    }

    /// One upload for K members gives what K uploads stacked give: the same shapes and values.
    #[test]
    fn one_upload_for_all_members_equals_their_own_uploads_stacked() {
        let dev = Device::flex().autodiff();
        let (b, o, a) = (5, 3, 2);
        let member = |k: usize| {
            let v = |n: usize, at: usize| -> Vec<f32> {
                (0..n).map(|i| (k * 1000 + at * 100 + i) as f32).collect()
            };
            let rows = HostRows {
                obs: v(b * o, 1),
                action: v(b * a, 2),
                reward: v(b, 3),
                next_obs: v(b * o, 4),
                terminated: (0..b).map(|i| (i % 2) as f32).collect(),
            };
            (rows, v(b * a, 5), v(b * a, 6))
        };
        let members: Vec<_> = (0..3).map(member).collect();
        let hosts: Vec<HostBatch> = members.iter().map(|m| m.0.batch()).collect();
        let noise: Vec<[&[f32]; 2]> = members.iter().map(|m| [&m.1[..], &m.2[..]]).collect();
        let (stacked, (n1, n2)) = StackedBatch::upload(&hosts, &noise, &dev);
        let own: Vec<_> = members
            .iter()
            .map(|m| m.0.batch().upload(&[&m.1, &m.2], &dev))
            .collect();
        let reference =
            StackedBatch::stack(&own.iter().map(|u| u.batch.clone()).collect::<Vec<_>>());
        assert_eq!(values(stacked.obs), values(reference.obs));
        assert_eq!(values(stacked.action), values(reference.action));
        assert_eq!(values(stacked.reward), values(reference.reward));
        assert_eq!(values(stacked.next_obs), values(reference.next_obs));
        assert_eq!(values(stacked.terminated), values(reference.terminated));
        let stack_noise = |i: usize| {
            let parts: Vec<Tensor<3>> = own
                .iter()
                .map(|u| u.extra[i].clone().inner().unsqueeze_dim(0))
                .collect();
            Tensor::cat(parts, 0)
        };
        assert_eq!(values(n1.clone()), values(stack_noise(0)));
        assert_eq!(values(n2), values(stack_noise(1)));
        let (d1, _) = upload_noise(&noise, b, &dev);
        assert_eq!(values(d1), values(n1));
    }
}
