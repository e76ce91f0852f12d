//! Real Atari 2600 games through the Arcade Learning Environment 0.6.0 (`ale-sys`, cargo
//! feature `atari`), with the ROMs of the `ale-py` wheel.
//!
//! Registered per game (any of the 76 games ALE 0.6 has rules for, e.g. Breakout):
//! - `BreakoutNoFrameskip-v4`: ale-py's `AtariEnv` as Gymnasium registers it (frame skip 1, no
//!   sticky actions, minimal action set, `210 x 160 x 3` RGB frames, 108000-frame limit);
//! - `ALE/Breakout-v5`: the same with frame skip 4 and sticky actions 0.25 (Machado et al.);
//! - `Breakout` (id `Breakout-dqn`): the DQN training stack of [`make_dqn`] on
//!   `BreakoutNoFrameskip-v4`; `Breakout-dqn-sticky`: the same with sticky actions 0.25.
//!
//! ALE 0.6 is not today's ALE: on some games its state differs from ale-py 0.12's (Seaquest's
//! RAM already after the reset); Breakout, Pong, SpaceInvaders, MsPacman, Alien, Boxing, Qbert
//! and Enduro match it RAM for RAM over 3000 random frames (tests/atari.rs checks Breakout in
//! CI, and reports the others with `--ignored`).

pub mod roms;

#[cfg(feature = "atari")]
mod ale;
#[cfg(feature = "atari")]
mod env;
#[cfg(feature = "atari")]
mod preprocessing;
#[cfg(feature = "atari")]
mod resize;

#[cfg(feature = "atari")]
pub use ale::{Ale, RAM_SIZE, SCREEN_HEIGHT, SCREEN_WIDTH};
#[cfg(feature = "atari")]
pub use env::{AtariConfig, AtariEnv, ObsType, ACTION_MEANINGS};
#[cfg(feature = "atari")]
pub use preprocessing::{AtariPreprocessing, Preprocessing};
#[cfg(feature = "atari")]
pub use resize::AreaResize;

#[cfg(feature = "atari")]
use crate::env::{Env, EnvError};

/// How an Atari game is presented.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AtariVariant {
    /// `<Game>NoFrameskip-v4`: ale-py's env, frame skip 1, no sticky actions, RGB frames.
    NoFrameskipV4,
    /// `ALE/<Game>-v5`: frame skip 4, sticky actions 0.25, RGB frames.
    V5,
    /// `<Game>` (id `<Game>-dqn`) and `<Game>-dqn-sticky`: the DQN training stack on
    /// `<Game>NoFrameskip-v4` (see `atari::make_dqn`), optionally with sticky actions 0.25.
    Dqn {
        /// Sticky actions with probability 0.25.
        sticky: bool,
    },
}

/// Frames stacked by the DQN stack.
pub const FRAME_STACK: usize = 4;

/// The side of the DQN stack's square frames.
pub const DQN_SCREEN: usize = 84;

/// The env of a registered Atari id.
#[cfg(feature = "atari")]
pub fn make(id: &str, rom: &str, variant: AtariVariant) -> Result<Box<dyn Env>, EnvError> {
    Ok(match variant {
        AtariVariant::NoFrameskipV4 => {
            Box::new(AtariEnv::new(id, AtariConfig::no_frameskip_v4(rom))?)
        }
        AtariVariant::V5 => Box::new(AtariEnv::new(id, AtariConfig::v5(rom))?),
        AtariVariant::Dqn { sticky } => {
            let mut config = AtariConfig::no_frameskip_v4(rom);
            config.obs_type = ObsType::Grayscale;
            if sticky {
                config.repeat_action_probability = 0.25;
            }
            make_dqn(AtariEnv::new(id, config)?)?
        }
    })
}

/// The DQN training stack (Mnih et al., 2015; as SB3's `AtariWrapper` + `VecFrameStack(4)`),
/// innermost first:
/// 1. [`AtariPreprocessing`]: up to 30 no-op steps on reset, frame skip 4 with the last two
///    frames max-pooled, 84x84 grayscale;
/// 2. `RecordEpisodeStatistics`: the raw return and length of each whole game (what a run
///    reports: `info.episode` passes through the layers above);
/// 3. `EpisodicLife`: a lost life terminates the learner's episode, not the game;
/// 4. `FireReset` where the game's action 1 is FIRE (Breakout serves only on FIRE);
/// 5. `ClipReward`: rewards clipped to their sign for training;
/// 6. `FrameStack(4)`: observations `84 x 84 x 4` bytes, oldest frame first.
///
/// `env` must have frame skip 1 (a `NoFrameskip` configuration).
#[cfg(feature = "atari")]
pub fn make_dqn(env: AtariEnv) -> Result<Box<dyn Env>, EnvError> {
    use crate::wrappers::{
        ClipReward, EpisodicLife, FireReset, FrameStack, RecordEpisodeStatistics,
    };
    let meanings = env.action_meanings();
    let fire = meanings.len() >= 3 && meanings[1] == "FIRE";
    let env = AtariPreprocessing::new(env, Preprocessing::default())?;
    let env = EpisodicLife::new(RecordEpisodeStatistics::new(env));
    let env: Box<dyn Env> = if fire {
        Box::new(FireReset::new(env, 1))
    } else {
        Box::new(env)
    };
    Ok(Box::new(FrameStack::new(
        ClipReward::new(env),
        FRAME_STACK,
    )?))
}
