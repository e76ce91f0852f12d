//! `AtariPreprocessing`: Gymnasium 1.4's `gymnasium.wrappers.AtariPreprocessing` (Machado et
//! al., 2018; the DQN pipeline of Mnih et al., 2015) on an [`AtariEnv`] with frame skip 1:
//! - reset: the env's reset, then a random number of no-op steps in `1..=noop_max` (drawn from
//!   the env's generator, which `reset(seed)` seeds; Gymnasium draws it from NumPy's, so the
//!   count differs from Gymnasium's for the same seed, not its distribution);
//! - step: the action repeated `frame_skip` frames, rewards summed, the screen of the last two
//!   frames max-pooled (ALE's grayscale palette), then resized to `screen_size` squared with
//!   OpenCV's area interpolation (see `resize.rs`);
//! - a game that ends inside the skip stops it there (the pooled frames are then the last
//!   ones read, as in Gymnasium);
//! - `terminal_on_life_loss`: a lost life terminates (off by default; the DQN stack uses
//!   [`crate::wrappers::EpisodicLife`] instead, which does not restart the game).
//!
//! Observations are `screen_size x screen_size` bytes (`uint8`, not scaled).

use super::env::AtariEnv;
use super::resize::AreaResize;
use crate::env::{Action, Env, EnvError, Info, Obs, Step};
use crate::spaces::{BoxSpace, DType, Space};
use rand::Rng;

/// The settings (Gymnasium's defaults).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Preprocessing {
    /// Most no-op steps after a reset (30).
    pub noop_max: usize,
    /// Frames each action is repeated (4).
    pub frame_skip: usize,
    /// Side of the square observation (84).
    pub screen_size: usize,
    /// A lost life terminates (false).
    pub terminal_on_life_loss: bool,
}

impl Default for Preprocessing {
    fn default() -> Self {
        Preprocessing {
            noop_max: 30,
            frame_skip: 4,
            screen_size: super::DQN_SCREEN,
            terminal_on_life_loss: false,
        }
    }
}

/// Gymnasium's `AtariPreprocessing` on a frame-skip-1 [`AtariEnv`] (see the module doc).
pub struct AtariPreprocessing {
    env: AtariEnv,
    settings: Preprocessing,
    resize: AreaResize,
    /// Gymnasium's `obs_buffer[0]` and `[1]`: the last and the second-to-last frame.
    frames: [Vec<u8>; 2],
    lives: u32,
    space: Space,
}

impl AtariPreprocessing {
    /// Errors if the env skips frames itself or a setting is out of range.
    pub fn new(env: AtariEnv, settings: Preprocessing) -> Result<Self, EnvError> {
        let bad = |what: String| {
            Err(EnvError::Unsupported {
                env: env.id().to_string(),
                what,
            })
        };
        if env.config().frameskip != 1 {
            return bad(format!(
                "AtariPreprocessing on an env with frameskip {}: use a NoFrameskip env (frameskip 1)",
                env.config().frameskip
            ));
        }
        if settings.frame_skip == 0 || settings.screen_size == 0 || settings.screen_size > 160 {
            return bad(format!(
                "AtariPreprocessing with frame_skip {} and screen_size {}: frame_skip must be >= 1, \
                 screen_size in 1..=160",
                settings.frame_skip, settings.screen_size
            ));
        }
        let n = settings.screen_size;
        let (h, w) = env.ale().screen_dims();
        if h % n == 0 && w % n == 0 {
            return bad(format!(
                "AtariPreprocessing with screen_size {n}: it divides the {h}x{w} screen evenly, where \
                 OpenCV's area resize takes a path rac does not reproduce; pick another size (84 is DQN's)"
            ));
        }
        Ok(AtariPreprocessing {
            space: Space::Box(BoxSpace::uniform(0.0, 255.0, &[n, n], DType::Uint8)),
            resize: AreaResize::new(h, w, n, n),
            frames: [vec![0; h * w], vec![0; h * w]],
            env,
            settings,
            lives: 0,
        })
    }

    /// The wrapped env.
    pub fn inner(&self) -> &AtariEnv {
        &self.env
    }

    fn observe(&mut self) -> Obs {
        if self.settings.frame_skip > 1 {
            let [last, before] = &mut self.frames;
            last.iter_mut()
                .zip(before.iter())
                .for_each(|(a, &b)| *a = (*a).max(b));
        }
        let n = self.settings.screen_size;
        let mut out = vec![0u8; n * n];
        self.resize.apply(&self.frames[0], &mut out);
        out.iter().map(|&b| f64::from(b)).collect()
    }
}

impl Env for AtariPreprocessing {
    fn id(&self) -> &str {
        self.env.id()
    }
    fn observation_space(&self) -> &Space {
        &self.space
    }
    fn action_space(&self) -> &Space {
        self.env.action_space()
    }
    fn reset(&mut self, seed: Option<u64>) -> (Obs, Info) {
        self.env.reset_game(seed);
        let noops = match self.settings.noop_max {
            0 => 0,
            m => self.env.rng().random_range(1..=m),
        };
        for _ in 0..noops {
            self.env.act_frame(0);
            let (terminated, truncated) = self.env.episode_end();
            if terminated || truncated {
                self.env.reset_game(seed);
            }
        }
        self.lives = self.env.lives();
        self.env.ale().grayscale_into(&mut self.frames[0]);
        self.frames[1].fill(0);
        (self.observe(), self.env.info())
    }
    fn step(&mut self, action: &Action) -> Result<Step, EnvError> {
        let index = self.env.check_action(action)?;
        let (mut reward, mut terminated, mut truncated) = (0.0, false, false);
        let skip = self.settings.frame_skip;
        for t in 0..skip {
            reward += self.env.act_frame(index);
            (terminated, truncated) = self.env.episode_end();
            if self.settings.terminal_on_life_loss {
                let lives = self.env.lives();
                terminated |= lives < self.lives;
                self.lives = lives;
            }
            if terminated || truncated {
                break;
            }
            if t + 2 == skip {
                self.env.ale().grayscale_into(&mut self.frames[1]);
            } else if t + 1 == skip {
                self.env.ale().grayscale_into(&mut self.frames[0]);
            }
        }
        Ok(Step {
            obs: self.observe(),
            reward,
            terminated,
            truncated,
            info: self.env.info(),
        })
    }
}
