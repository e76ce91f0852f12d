//! The storage of one observation field of the replay buffer: `f32`, or one byte per value for
//! observations that are integers in 0..=255 (Atari frames, MinAtar's booleans), which is exact
//! and a quarter of the memory (an 84x84x4 Atari transition: 2 x 28 KB instead of 2 x 113 KB).

/// `n` zeros, written (not `calloc`'s lazily mapped zero pages), so they are resident.
pub fn resident<T: Copy + Default>(n: usize) -> Vec<T> {
    let mut v = Vec::with_capacity(n);
    v.resize(n, T::default());
    v
}

/// Fixed-width rows of values.
pub enum Rows {
    F32(Vec<f32>),
    /// Values 0..=255, one byte each.
    U8(Vec<u8>),
}

impl Rows {
    /// `n` values, as bytes if `bytes`.
    pub fn new(n: usize, bytes: bool) -> Self {
        if bytes {
            Rows::U8(resident(n))
        } else {
            Rows::F32(resident(n))
        }
    }

    pub fn is_bytes(&self) -> bool {
        matches!(self, Rows::U8(_))
    }

    /// Bytes of storage.
    pub fn bytes(&self) -> usize {
        match self {
            Rows::F32(v) => 4 * v.len(),
            Rows::U8(v) => v.len(),
        }
    }

    /// Writes `src` at value offset `at` (byte storage keeps `v as u8`: the caller's space
    /// promises integers in 0..=255).
    pub fn put(&mut self, at: usize, src: &[f64]) {
        match self {
            Rows::F32(v) => v[at..at + src.len()]
                .iter_mut()
                .zip(src)
                .for_each(|(d, s)| *d = *s as f32),
            Rows::U8(v) => v[at..at + src.len()]
                .iter_mut()
                .zip(src)
                .for_each(|(d, s)| *d = *s as u8),
        }
    }

    /// Copies `len` values from offset `at` into `dst` as `f32`.
    pub fn extend(&self, at: usize, len: usize, dst: &mut Vec<f32>) {
        match self {
            Rows::F32(v) => dst.extend_from_slice(&v[at..at + len]),
            Rows::U8(v) => dst.extend(v[at..at + len].iter().map(|&b| f32::from(b))),
        }
    }

    /// The first `n` values in the saved form: little-endian `f32`s, or the bytes.
    pub fn encode(&self, n: usize) -> Vec<u8> {
        match self {
            Rows::F32(v) => v[..n].iter().flat_map(|x| x.to_le_bytes()).collect(),
            Rows::U8(v) => v[..n].to_vec(),
        }
    }

    /// Size in bytes of `n` values in the saved form.
    pub fn encoded_len(&self, n: usize) -> usize {
        if self.is_bytes() {
            n
        } else {
            4 * n
        }
    }

    /// The values of [`Self::encode`]'s output, as `f64`.
    pub fn decode(&self, bytes: &[u8]) -> Vec<f64> {
        match self {
            Rows::F32(_) => bytes
                .chunks_exact(4)
                .map(|b| f64::from(f32::from_le_bytes([b[0], b[1], b[2], b[3]])))
                .collect(),
            Rows::U8(_) => bytes.iter().map(|&b| f64::from(b)).collect(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_storages_round_trip_their_values() {
        for bytes in [false, true] {
            let mut rows = Rows::new(6, bytes);
            rows.put(3, &[0.0, 7.0, 255.0]);
            let mut out = Vec::new();
            rows.extend(2, 4, &mut out);
            assert_eq!(out, vec![0.0, 0.0, 7.0, 255.0]);
            assert_eq!(
                rows.decode(&rows.encode(6)),
                vec![0.0, 0.0, 0.0, 0.0, 7.0, 255.0]
            );
            assert_eq!(rows.bytes(), if bytes { 6 } else { 24 });
        }
    }
}
