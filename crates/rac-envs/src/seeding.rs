//! Gymnasium-style seeding: `reset(Some(seed))` re-seeds, `reset(None)` continues the stream.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// The random generator every rac env owns (reset noise, sampling).
pub type EnvRng = ChaCha8Rng;

/// Holds an env's generator; unseeded until the first reset, which then seeds from the OS.
#[derive(Debug, Clone, Default)]
pub struct Seeder {
    rng: Option<EnvRng>,
}

impl Seeder {
    /// Re-seeds on `Some(seed)`; on `None` keeps the current stream (seeding from the OS the
    /// first time), and returns the generator.
    pub fn reset(&mut self, seed: Option<u64>) -> &mut EnvRng {
        match seed {
            Some(s) => self.rng = Some(EnvRng::seed_from_u64(s)),
            None if self.rng.is_none() => self.rng = Some(EnvRng::from_os_rng()),
            None => {}
        }
        self.rng.get_or_insert_with(EnvRng::from_os_rng)
    }

    /// The generator (seeding it from the OS if the env was never reset).
    pub fn rng(&mut self) -> &mut EnvRng {
        self.rng.get_or_insert_with(EnvRng::from_os_rng)
    }
}
