//! A copy of the replay buffer's rows on the learner's device (`replay = "device"`): a minibatch
//! is then one gather on the device (`select` of the drawn rows), instead of a host sample and
//! an upload of its rows. On a GPU this trades an upload of `batch * (2 obs_dim + act_dim + 2)`
//! values per update for one of `batch` indices and the rows stored since the last sample
//! (`train_freq` of them), in one transfer; which is faster is measured, not assumed
//! (`benches/gpu.sh`).
//!
//! The host buffer stays the storage of record (checkpoints save it, a resumed run loads it):
//! the copy follows it, uploading before each sample the rows pushed since the previous one
//! (all stored rows after a load or more pushes than the capacity). Its rows are drawn by
//! [`ReplayBuffer::indices`], the host sample's own draw, and hold the same `f32` values, so
//! a run gives the same numbers with either replay.

use crate::learner::update::{packed_width, upload, Batch};
use crate::replay::{ReplayBuffer, ReplayError};
use burn::tensor::{Device, Tensor};
use rand::Rng;
use std::ops::Range;

/// The largest buffer a device copy takes: its row indices go up as `f32`, exact up to 2^24.
pub const MAX_CAPACITY: usize = 1 << 24;

/// The most bytes of rows one upload carries (the host vector it is made from).
const CHUNK_BYTES: usize = 64 << 20;

/// An error naming the fix for a buffer of over [`MAX_CAPACITY`] transitions.
fn check_capacity(capacity: usize) -> Result<(), ReplayError> {
    if capacity > MAX_CAPACITY {
        return Err(ReplayError::DeviceCapacity {
            capacity,
            max: MAX_CAPACITY,
        });
    }
    Ok(())
}

/// The device copy of a [`ReplayBuffer`]'s rows, packed `s | a | r | s' | d`.
pub struct DeviceRows {
    /// `[capacity, width]` on the plain device (an `Option` only so that an assignment can take
    /// it by value: a tensor held once is written in place).
    rows: Option<Tensor<2>>,
    /// The host buffer's pushes copied so far.
    mirrored: u64,
    /// The plain device the copy lives on.
    dev: Device,
    /// The most rows one upload carries ([`CHUNK_BYTES`] of them).
    chunk_rows: usize,
}

impl DeviceRows {
    /// An empty copy of `buffer`'s shape on the plain device `dev` (the learner's device without
    /// autodiff): `capacity * (2 obs_dim + act_dim + 2) * 4` bytes there, written with zeros. A
    /// capacity over [`MAX_CAPACITY`] is an error naming the fix.
    pub fn new(buffer: &ReplayBuffer, dev: &Device) -> Result<Self, ReplayError> {
        check_capacity(buffer.capacity())?;
        let (o, a) = buffer.dims();
        let width = packed_width(o, a);
        Ok(DeviceRows {
            rows: Some(Tensor::zeros([buffer.capacity(), width], dev)),
            mirrored: 0,
            dev: dev.clone(),
            chunk_rows: (CHUNK_BYTES / (4 * width)).max(1),
        })
    }

    /// The bytes of the device copy of a buffer of this shape.
    pub fn bytes_for(capacity: usize, obs_dim: usize, act_dim: usize) -> usize {
        4 * capacity * packed_width(obs_dim, act_dim)
    }

    /// `batch` transitions drawn as [`ReplayBuffer::sample`] draws them (the same generator
    /// calls, the same rows), gathered on the device and lifted onto the learner's autodiff
    /// device as constants. One upload carries the rows stored since the last call and the
    /// drawn row indices (as `f32`, exact below 2^24); the rows are written into the copy
    /// before the gather. More rows than that (the ring's wrap, a loaded buffer) go up first in
    /// pieces of at most [`CHUNK_BYTES`], so that no host vector is larger.
    pub fn sample(&mut self, buffer: &ReplayBuffer, batch: usize, rng: &mut impl Rng) -> Batch {
        let (o, a) = buffer.dims();
        let width = packed_width(o, a);
        let mut spans = self.pending(buffer);
        let last = spans.pop();
        let mut rows = self.rows.take().expect("rows are held between calls");
        for span in spans {
            let values = upload(&buffer.packed_rows(span.clone()), &self.dev);
            rows = assign(rows, &values, span, width);
        }
        let mut values = last
            .clone()
            .map_or_else(Vec::new, |span| buffer.packed_rows(span));
        let stored = values.len();
        values.extend(buffer.indices(batch, rng).into_iter().map(|i| i as f32));
        let whole = upload(&values, &self.dev);
        if let Some(span) = last {
            rows = assign(rows, &whole, span, width);
        }
        let idx = whole.narrow(0, stored, batch).int();
        let picked = rows.clone().select(0, idx);
        self.rows = Some(rows);
        Batch::from_packed(picked.autodiff(), o, a)
    }

    /// The storage rows `buffer` wrote since the last call, marked as copied, in spans of at
    /// most `chunk_rows`: the ring's positions written by its last `pending` pushes (one or two
    /// contiguous runs), or every stored row when `pending` reaches the stored count (a fresh
    /// copy, a loaded buffer, a whole ring of pushes).
    // A list of runs that holds one run is meant here, not the run's positions.
    #[allow(clippy::single_range_in_vec_init)]
    fn pending(&mut self, buffer: &ReplayBuffer) -> Vec<Range<usize>> {
        let chunk = self.chunk_rows;
        let pending = buffer.pushed - self.mirrored;
        self.mirrored = buffer.pushed;
        let (len, cap, next) = (buffer.len, buffer.capacity, buffer.next);
        let runs = if pending == 0 {
            vec![]
        } else if pending >= len as u64 {
            vec![0..len]
        } else {
            let start = (next + cap - pending as usize) % cap;
            if start < next {
                vec![start..next]
            } else {
                vec![start..cap, 0..next]
            }
        };
        runs.into_iter()
            .flat_map(|run| {
                run.clone()
                    .step_by(chunk)
                    .map(move |at| at..(at + chunk).min(run.end))
            })
            .collect()
    }
}

/// `rows` with storage rows `span` set to the first `span.len()` packed rows of `values`.
fn assign(rows: Tensor<2>, values: &Tensor<1>, span: Range<usize>, width: usize) -> Tensor<2> {
    let new = values
        .clone()
        .narrow(0, 0, span.len() * width)
        .reshape([span.len() as i32, width as i32]);
    rows.slice_assign([span, 0..width], new)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::replay::Transition;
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
    fn pending_rows_come_in_spans_of_at_most_the_chunk() {
        let dev = Device::flex();
        let mut buf = ReplayBuffer::new(5, 2, 1);
        let mut rows = DeviceRows::new(&buf, &dev).unwrap();
        rows.chunk_rows = 2;
        let mut spans = |buf: &mut ReplayBuffer, pushes: usize| {
            for k in 0..pushes {
                push(buf, k);
            }
            rows.pending(buf)
        };
        assert_eq!(spans(&mut buf, 3), vec![0..2, 2..3]);
        assert!(spans(&mut buf, 0).is_empty());
        // Positions 3, 4, then 0, 1, 2 after the wrap.
        assert_eq!(spans(&mut buf, 4), vec![3..5, 0..2]);
        assert_eq!(spans(&mut buf, 1), vec![2..3]);
        assert_eq!(spans(&mut buf, 9), vec![0..2, 2..4, 4..5]);
    }

    #[test]
    fn indices_past_f32_precision_are_refused() {
        // 2^24 + 1 is the first integer an f32 cannot hold.
        assert_eq!((MAX_CAPACITY as f32) as usize, MAX_CAPACITY);
        assert_ne!(((MAX_CAPACITY + 1) as f32) as usize, MAX_CAPACITY + 1);
        assert!(check_capacity(MAX_CAPACITY).is_ok());
        let err = check_capacity(MAX_CAPACITY + 1).unwrap_err().to_string();
        assert!(
            err.contains("--replay host") && err.contains("16777216"),
            "{err}"
        );
    }

    #[test]
    fn the_device_copy_samples_the_host_rows_through_wraps_and_reloads() {
        let dev = Device::flex();
        let mut buf = ReplayBuffer::new(5, 2, 1);
        let mut rows = DeviceRows::new(&buf, &dev).unwrap();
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
        // Uploaded in pieces of 2 rows (the first alone, the last with the indices).
        let mut fresh = DeviceRows::new(&reloaded, &dev).unwrap();
        fresh.chunk_rows = 2;
        let (device, host) = both(&reloaded, &mut fresh, 3);
        assert_eq!(device, host);
        assert!(host[2].iter().all(|r| [9.0, 4.0, 7.0].contains(r)));
    }
}
