//! NumPy's `SeedSequence` (`numpy/random/bit_generator.pyx`), reproduced so that an Atari env
//! seeded with `reset(seed)` gets the same ALE seed as ale-py's `AtariEnv` (its `seed_game` runs
//! `SeedSequence(seed).generate_state(2)` and gives the second word to ALE as an `int32`).

const POOL_SIZE: usize = 4;
const INIT_A: u32 = 0x43b0_d7e5;
const MULT_A: u32 = 0x931e_8875;
const INIT_B: u32 = 0x8b51_f9dd;
const MULT_B: u32 = 0x58f3_8ded;
const MIX_MULT_L: u32 = 0xca01_f9dd;
const MIX_MULT_R: u32 = 0x4973_f715;
const XSHIFT: u32 = 16;

fn hashmix(value: u32, hash_const: &mut u32) -> u32 {
    let mut v = value ^ *hash_const;
    *hash_const = hash_const.wrapping_mul(MULT_A);
    v = v.wrapping_mul(*hash_const);
    v ^ (v >> XSHIFT)
}

fn mix(x: u32, y: u32) -> u32 {
    let r = MIX_MULT_L
        .wrapping_mul(x)
        .wrapping_sub(MIX_MULT_R.wrapping_mul(y));
    r ^ (r >> XSHIFT)
}

/// The entropy pool of `SeedSequence(seed)` (no spawn key): the seed's little-endian 32-bit
/// words (`[0]` for 0) hashed into 4 words.
fn pool(seed: u64) -> [u32; POOL_SIZE] {
    let entropy: Vec<u32> = if seed >> 32 == 0 {
        vec![seed as u32]
    } else {
        vec![seed as u32, (seed >> 32) as u32]
    };
    let mut mixer = [0u32; POOL_SIZE];
    let mut hash_const = INIT_A;
    for (i, m) in mixer.iter_mut().enumerate() {
        *m = hashmix(entropy.get(i).copied().unwrap_or(0), &mut hash_const);
    }
    for src in 0..POOL_SIZE {
        for dst in 0..POOL_SIZE {
            if src != dst {
                let h = hashmix(mixer[src], &mut hash_const);
                mixer[dst] = mix(mixer[dst], h);
            }
        }
    }
    mixer
}

/// `SeedSequence(seed).generate_state(n_words)` as `uint32` words.
pub fn generate_state(seed: u64, n_words: usize) -> Vec<u32> {
    let pool = pool(seed);
    let mut hash_const = INIT_B;
    (0..n_words)
        .map(|i| {
            let mut v = pool[i % POOL_SIZE] ^ hash_const;
            hash_const = hash_const.wrapping_mul(MULT_B);
            v = v.wrapping_mul(hash_const);
            v ^ (v >> XSHIFT)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_numpy_2() {
        // `ss = np.random.SeedSequence(s); ss.generate_state(n_words=2)`, NumPy 2.4.6.
        let cases: [(u64, [u32; 2]); 5] = [
            (0, [2968811710, 3677149159]),
            (1, [1835504127, 1731038949]),
            (42, [3444837047, 2669555309]),
            (4294967301, [3796490668, 4190198742]),
            (123456789012345, [1069851990, 2775685127]),
        ];
        for (seed, want) in cases {
            assert_eq!(generate_state(seed, 2), want, "seed {seed}");
        }
        // np.int32(word): the C cast, 3677149159 -> -617818137.
        assert_eq!(3677149159u32 as i32, -617818137);
    }
}
