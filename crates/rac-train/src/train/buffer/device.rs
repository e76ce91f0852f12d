//! A copy of the replay buffer's rows on the learner's device (`replay = "device"`): a minibatch
//! is then one gather on the device (`select` of the drawn rows) and an upload of its row
//! indices, instead of a host sample and an upload of the rows. On a GPU this trades a transfer
//! of `batch * (2 obs_dim + act_dim + 2)` values per update for one of `batch` indices plus the
//! rows stored since the last sample (`train_freq` of them); which is faster is measured, not
//! assumed (`benches/gpu.sh`).
//!
//! The host buffer stays the storage of record (checkpoints save it, a resumed run loads it):
//! the copy follows it, uploading before each sample the rows pushed since the previous one
//! (all stored rows after a load or more pushes than the capacity). Its rows are drawn by
//! [`ReplayBuffer::indices`], the host sample's own draw, and hold the same `f32` values, so
//! a run gives the same numbers with either replay.

use super::ReplayBuffer;
use burn::tensor::{Device, Tensor};
use rac_agent::update::{packed_width, upload, upload_ints, Batch};
use rand::Rng;

/// The device copy of a [`ReplayBuffer`]'s rows, packed `s | a | r | s' | d`.
pub struct DeviceRows {
    /// `[capacity, width]` on the plain device (an `Option` only so that an assignment can take
    /// it by value: a tensor held once is written in place).
    rows: Option<Tensor<2>>,
    /// The host buffer's pushes copied so far.
    mirrored: u64,
    /// The plain device the copy lives on.
    dev: Device,
}

impl DeviceRows {
    /// An empty copy of `buffer`'s shape on the plain device `dev` (the learner's device without
    /// autodiff): `capacity * (2 obs_dim + act_dim + 2) * 4` bytes there, written with zeros.
    pub fn new(buffer: &ReplayBuffer, dev: &Device) -> Self {
        let (o, a) = buffer.dims();
        let rows = Tensor::zeros([buffer.capacity(), packed_width(o, a)], dev);
        DeviceRows {
            rows: Some(rows),
            mirrored: 0,
            dev: dev.clone(),
        }
    }

    /// The bytes of the device copy of a buffer of this shape.
    pub fn bytes_for(capacity: usize, obs_dim: usize, act_dim: usize) -> usize {
        4 * capacity * packed_width(obs_dim, act_dim)
    }

    /// `batch` transitions drawn as [`ReplayBuffer::sample`] draws them (the same generator
    /// calls, the same rows), gathered on the device and lifted onto the learner's autodiff
    /// device as constants. The rows stored since the last call are uploaded first.
    pub fn sample(&mut self, buffer: &ReplayBuffer, batch: usize, rng: &mut impl Rng) -> Batch {
        self.catch_up(buffer);
        let idx: Vec<i64> = buffer
            .indices(batch, rng)
            .into_iter()
            .map(|i| i as i64)
            .collect();
        let rows = self.rows.as_ref().expect("rows are held between calls");
        let picked = rows.clone().select(0, upload_ints(&idx, &self.dev));
        let (o, a) = buffer.dims();
        Batch::from_packed(picked.autodiff(), o, a)
    }

    /// Uploads the rows `buffer` stored since the last call: the ring's positions written by its
    /// last `pending` pushes (one or two contiguous spans), or every stored row when `pending`
    /// reaches the stored count.
    fn catch_up(&mut self, buffer: &ReplayBuffer) {
        let pending = buffer.pushed - self.mirrored;
        self.mirrored = buffer.pushed;
        if pending == 0 {
            return;
        }
        let (len, cap, next) = (buffer.len, buffer.capacity, buffer.next);
        if pending >= len as u64 {
            // After a load, a fresh buffer, or a whole ring of pushes: rows 0..len.
            self.write(buffer, 0..len);
            return;
        }
        let start = (next + cap - pending as usize) % cap;
        if start < next {
            self.write(buffer, start..next);
        } else {
            self.write(buffer, start..cap);
            self.write(buffer, 0..next);
        }
    }

    /// Writes storage rows `range` of `buffer` into the copy (one upload).
    fn write(&mut self, buffer: &ReplayBuffer, range: std::ops::Range<usize>) {
        if range.is_empty() {
            return;
        }
        let (o, a) = buffer.dims();
        let width = packed_width(o, a);
        let values = upload(&buffer.packed_rows(range.clone()), &self.dev)
            .reshape([range.len() as i32, width as i32]);
        let rows = self.rows.take().expect("rows are held between calls");
        self.rows = Some(rows.slice_assign([range, 0..width], values));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::train::buffer::Transition;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    /// Transition `k`: observation `[k, -k]`, action `k / 10`, reward `k`, terminal for odd `k`.
    fn push(buf: &mut ReplayBuffer, k: usize) {
        let (x, a) = ([k as f64, -(k as f64)], [k as f64 / 10.0]);
        let next = [x[0] + 0.5, x[1] - 0.5];
        buf.push(&Transition {
            obs: &x,
            action: &a,
            reward: k as f64,
            next_obs: &next,
            terminated: k % 2 == 1,
        });
    }

    fn floats(t: Tensor<2>) -> Vec<f32> {
        t.inner()
            .into_data()
            .convert::<f32>()
            .try_to_vec::<f32>()
            .unwrap()
    }

    /// The device sample's fields and the host sample's, for generators in the same state.
    fn both(
        buf: &ReplayBuffer,
        rows: &mut DeviceRows,
        seed: u64,
    ) -> (Vec<Vec<f32>>, Vec<Vec<f32>>) {
        let (mut r1, mut r2) = (
            ChaCha8Rng::seed_from_u64(seed),
            ChaCha8Rng::seed_from_u64(seed),
        );
        let d = rows.sample(buf, 40, &mut r1);
        let h = buf.sample(40, &mut r2);
        assert_eq!(r1.get_word_pos(), r2.get_word_pos(), "the same draws");
        let b = d.reward.dims()[0];
        let column = |t: Tensor<1>| floats(t.reshape([b as i32, 1]));
        (
            vec![
                floats(d.obs),
                floats(d.action),
                column(d.reward),
                floats(d.next_obs),
                column(d.terminated),
            ],
            vec![h.obs, h.action, h.reward, h.next_obs, h.terminated],
        )
    }

    #[test]
    fn the_device_copy_samples_the_host_rows_through_wraps_and_reloads() {
        let dev = Device::flex();
        let mut buf = ReplayBuffer::new(5, 2, 1);
        let mut rows = DeviceRows::new(&buf, &dev);
        let mut k = 0;
        // Filling, one push between samples (the copy's one-span catch-up), the wrap (two
        // spans), no push at all, and more pushes than the capacity (every row).
        for pushes in [3, 1, 1, 2, 3, 0, 12, 4] {
            for _ in 0..pushes {
                push(&mut buf, k);
                k += 1;
            }
            let (device, host) = both(&buf, &mut rows, k as u64);
            assert_eq!(device, host, "after {k} pushes");
        }
        // A reloaded buffer (its rows pushed again, in another order) is copied whole.
        let mut reloaded = ReplayBuffer::new(5, 2, 1);
        for j in [9, 4, 7] {
            push(&mut reloaded, j);
        }
        let mut fresh = DeviceRows::new(&reloaded, &dev);
        let (device, host) = both(&reloaded, &mut fresh, 3);
        assert_eq!(device, host);
        assert!(host[2].iter().all(|r| [9.0, 4.0, 7.0].contains(r)));
    }
}
