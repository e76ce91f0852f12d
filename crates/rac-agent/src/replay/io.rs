//! Saving the replay buffer into a checkpoint (rac-train's `save_buffer` setting): `buffer.json` (shape and
//! ring position) and `buffer.bin` (the stored rows of each field, little-endian `f32`, in the
//! order obs, next_obs, action, reward, terminated).

use crate::replay::{ReplayBuffer, ReplayError};
use serde::{Deserialize, Serialize};
use std::io::{Read, Write};
use std::path::Path;

#[derive(Debug, Serialize, Deserialize, PartialEq)]
struct Meta {
    obs_dim: usize,
    act_dim: usize,
    capacity: usize,
    len: usize,
    next: usize,
    /// Observations stored as bytes (absent in buffers saved before byte storage existed).
    #[serde(default)]
    obs_bytes: bool,
}

impl ReplayBuffer {
    fn meta(&self) -> Meta {
        Meta {
            obs_dim: self.obs_dim,
            act_dim: self.act_dim,
            capacity: self.capacity,
            len: self.len,
            next: self.next,
            obs_bytes: self.obs.is_bytes(),
        }
    }

    /// Writes the stored transitions into `dir`.
    pub fn save(&self, dir: &Path) -> Result<(), ReplayError> {
        let meta_path = dir.join("buffer.json");
        let header = serde_json::to_string(&self.meta()).expect("a header serializes");
        std::fs::write(&meta_path, header)
            .map_err(ReplayError::file("cannot write", &meta_path))?;
        let path = dir.join("buffer.bin");
        let write = ReplayError::file("cannot write", &path);
        let file =
            std::fs::File::create(&path).map_err(ReplayError::file("cannot create", &path))?;
        let mut w = std::io::BufWriter::new(file);
        let (o, a, n) = (self.obs_dim, self.act_dim, self.len);
        let mut rows = || -> std::io::Result<()> {
            w.write_all(&self.obs.encode(n * o))?;
            w.write_all(&self.next_obs.encode(n * o))?;
            for (field, width) in [(&self.action, a), (&self.reward, 1), (&self.terminated, 1)] {
                for v in &field[..n * width] {
                    w.write_all(&v.to_le_bytes())?;
                }
            }
            w.flush()
        };
        rows().map_err(write)
    }

    /// Reads what [`Self::save`] wrote into this empty buffer with the same field widths. Its
    /// capacity may differ (a resumed run with a larger `--total-steps`): the saved transitions
    /// are replayed oldest first (with the same capacity the layout is kept as it was), so the
    /// newest ones are kept if it is smaller.
    pub fn load(&mut self, dir: &Path) -> Result<(), ReplayError> {
        let meta_path = dir.join("buffer.json");
        let text = std::fs::read_to_string(&meta_path)
            .map_err(ReplayError::file("cannot read", &meta_path))?;
        let meta: Meta = serde_json::from_str(&text).map_err(|source| ReplayError::Header {
            path: meta_path.clone(),
            source,
        })?;
        let mine = self.meta();
        if (meta.obs_dim, meta.act_dim, meta.obs_bytes)
            != (mine.obs_dim, mine.act_dim, mine.obs_bytes)
            || meta.len > meta.capacity
            || (meta.len > 0 && meta.next >= meta.capacity)
        {
            return Err(ReplayError::Mismatch {
                saved: format!("{meta:?}"),
                mine: format!("{mine:?}"),
            });
        }
        let path = dir.join("buffer.bin");
        let file = std::fs::File::open(&path).map_err(ReplayError::file("cannot open", &path))?;
        let mut r = std::io::BufReader::new(file);
        let (o, a, n) = (meta.obs_dim, meta.act_dim, meta.len);
        let mut observations: Vec<Vec<f64>> = Vec::new();
        for _ in 0..2 {
            let mut bytes = vec![0u8; self.obs.encoded_len(n * o)];
            r.read_exact(&mut bytes)
                .map_err(|source| ReplayError::Truncated {
                    path: path.clone(),
                    source,
                })?;
            observations.push(self.obs.decode(&bytes));
        }
        let mut fields: Vec<Vec<f32>> = Vec::new();
        for width in [a, 1, 1] {
            let mut bytes = vec![0u8; 4 * n * width];
            r.read_exact(&mut bytes)
                .map_err(|source| ReplayError::Truncated {
                    path: path.clone(),
                    source,
                })?;
            fields.push(
                bytes
                    .chunks_exact(4)
                    .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
                    .collect(),
            );
        }
        if meta.capacity == self.capacity {
            // The same layout, so that sampling continues exactly as before.
            self.obs.put(0, &observations[0]);
            self.next_obs.put(0, &observations[1]);
            self.action[..n * a].copy_from_slice(&fields[0]);
            self.reward[..n].copy_from_slice(&fields[1]);
            self.terminated[..n].copy_from_slice(&fields[2]);
            (self.len, self.next) = (n, meta.next);
            // Counted as stored, so that a device copy takes every loaded row.
            self.pushed += n as u64;
            return Ok(());
        }
        // Oldest first: a full ring starts at `next`.
        let oldest = if n == meta.capacity { meta.next } else { 0 };
        for k in 0..n {
            let i = (oldest + k) % n.max(1);
            self.push_raw(
                &observations[0][i * o..(i + 1) * o],
                &observations[1][i * o..(i + 1) * o],
                &fields[0][i * a..(i + 1) * a],
                fields[1][i],
                fields[2][i],
            );
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::replay::Transition;
    use rand::SeedableRng;

    #[test]
    fn a_saved_buffer_loads_back_identically() {
        round_trip(false);
        round_trip(true);
    }

    fn round_trip(bytes: bool) {
        let new = |capacity, obs_dim| ReplayBuffer::with_obs_storage(capacity, obs_dim, 1, bytes);
        let mut buf = new(4, 2);
        for k in 0..6 {
            let x = [k as f64, 2.0 * k as f64];
            buf.push(&Transition {
                obs: &x,
                action: &[0.5 * k as f64],
                reward: k as f64,
                next_obs: &x,
                terminated: k == 3,
            });
        }
        let dir =
            std::env::temp_dir().join(format!("rac-agent-buffer-{bytes}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        buf.save(&dir).unwrap();
        let mut back = new(4, 2);
        back.load(&dir).unwrap();
        assert_eq!(back.meta(), buf.meta());
        let mut r1 = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let mut r2 = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let (a, b) = (buf.sample(50, &mut r1), back.sample(50, &mut r2));
        assert_eq!((a.obs, a.action, a.reward), (b.obs, b.action, b.reward));
        assert_eq!((a.next_obs, a.terminated), (b.next_obs, b.terminated));
        // A smaller buffer keeps the newest transitions (rewards 4 and 5), a larger one all four.
        let mut small = new(2, 2);
        small.load(&dir).unwrap();
        let s = small.sample(40, &mut r1);
        assert!(
            s.reward.iter().all(|r| [4.0, 5.0].contains(r)),
            "{:?}",
            s.reward
        );
        let mut large = new(10, 2);
        large.load(&dir).unwrap();
        assert_eq!((large.len(), large.meta().next), (4, 4));
        let mut other = new(4, 3);
        let msg = other.load(&dir).unwrap_err().to_string();
        assert!(msg.contains("does not fit"), "{msg}");
        let mut other_storage = ReplayBuffer::with_obs_storage(4, 2, 1, !bytes);
        assert!(other_storage.load(&dir).is_err());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
