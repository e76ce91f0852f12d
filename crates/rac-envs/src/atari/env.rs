//! `AtariEnv`: one Atari 2600 game on ALE 0.6 with the semantics of ale-py 0.12's
//! `ale_py.env.AtariEnv` (what `gym.make("BreakoutNoFrameskip-v4")` and `gym.make("ALE/Breakout-v5")`
//! build): an action is an index into the minimal (or the full, 18) action set, repeated
//! `frameskip` frames with the rewards summed; `terminated` is the game's end; `truncated` is
//! the frame limit (108000 frames, 30 minutes of play) as ale-py's `game_truncated`; `reset(seed)`
//! seeds ALE with the second word of `SeedSequence(seed).generate_state(2)` as ale-py does,
//! so a seeded episode is the one ale-py plays (where ALE 0.6 and ale-py's ALE agree; see the
//! README: Breakout, Pong, SpaceInvaders, MsPacman do, Seaquest does not).

use super::ale::{Ale, RAM_SIZE};
use super::roms::{game_name, rom_id, rom_path};
use crate::env::{discrete_action, Action, Env, EnvError, Info, Obs, Step};
use crate::numpy::seed_sequence::generate_state;
use crate::seeding::Seeder;
use crate::spaces::{BoxSpace, DType, Space};
use rand::Rng;
use std::path::PathBuf;

/// What an observation is (ale-py's `obs_type`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ObsType {
    /// `210 x 160 x 3` bytes (the screen's height x width x 3).
    Rgb,
    /// `210 x 160` bytes through ALE's grayscale palette (the screen's height x width).
    Grayscale,
    /// The 128 bytes of RAM.
    Ram,
}

/// The settings of an `AtariEnv` (ale-py's constructor arguments).
#[derive(Debug, Clone, PartialEq)]
pub struct AtariConfig {
    /// The game, e.g. `Breakout` or `ms_pacman`.
    pub game: String,
    /// What an observation is.
    pub obs_type: ObsType,
    /// Frames per step (1 for `NoFrameskip`, 4 for v5).
    pub frameskip: usize,
    /// Sticky actions (Machado et al., 2018): with this probability ALE repeats the previous
    /// action on a frame. 0 for v4, 0.25 for v5.
    pub repeat_action_probability: f64,
    /// All 18 actions instead of the game's minimal set.
    pub full_action_space: bool,
    /// The frame limit of an episode (`truncated` when reached); 0: none.
    pub max_num_frames_per_episode: usize,
}

impl AtariConfig {
    /// `<Game>NoFrameskip-v4`: frame skip 1, no sticky actions, minimal actions, RGB.
    pub fn no_frameskip_v4(game: &str) -> Self {
        AtariConfig {
            game: game.to_string(),
            obs_type: ObsType::Rgb,
            frameskip: 1,
            repeat_action_probability: 0.0,
            full_action_space: false,
            max_num_frames_per_episode: 108_000,
        }
    }

    /// `ALE/<Game>-v5`: frame skip 4, sticky actions 0.25, minimal actions, RGB.
    pub fn v5(game: &str) -> Self {
        AtariConfig {
            frameskip: 4,
            repeat_action_probability: 0.25,
            ..Self::no_frameskip_v4(game)
        }
    }
}

/// ALE's names of its 18 actions, by ALE action id (ale-py's `Action` enum).
pub const ACTION_MEANINGS: [&str; 18] = [
    "NOOP",
    "FIRE",
    "UP",
    "RIGHT",
    "LEFT",
    "DOWN",
    "UPRIGHT",
    "UPLEFT",
    "DOWNRIGHT",
    "DOWNLEFT",
    "UPFIRE",
    "RIGHTFIRE",
    "LEFTFIRE",
    "DOWNFIRE",
    "UPRIGHTFIRE",
    "UPLEFTFIRE",
    "DOWNRIGHTFIRE",
    "DOWNLEFTFIRE",
];

/// One Atari 2600 game on ALE 0.6, as ale-py's `AtariEnv` (see the module doc).
pub struct AtariEnv {
    id: String,
    config: AtariConfig,
    rom: PathBuf,
    ale: Ale,
    action_set: Vec<i32>,
    seeder: Seeder,
    started: bool,
    obs_space: Space,
    act_space: Space,
}

impl AtariEnv {
    /// Loads the game's ROM (an error names a missing ROM or a game ALE 0.6 lacks).
    pub fn new(id: &str, config: AtariConfig) -> Result<Self, EnvError> {
        let rom = rom_path(&config.game)?;
        if config.frameskip == 0 || !(0.0..=1.0).contains(&config.repeat_action_probability) {
            return Err(EnvError::Unsupported {
                env: id.to_string(),
                what: format!(
                    "frameskip {} with repeat_action_probability {}: frameskip must be >= 1 and the \
                     probability in [0, 1]",
                    config.frameskip, config.repeat_action_probability
                ),
            });
        }
        // As ale-py's constructor: seeded from the OS until reset(seed) re-seeds.
        let ale = Ale::load(
            &rom,
            rand::rng().random::<i32>(),
            config.repeat_action_probability as f32,
        )?;
        let action_set = if config.full_action_space {
            ale.legal_action_set()
        } else {
            ale.minimal_action_set()
        };
        let (h, w) = ale.screen_dims();
        let shape: &[usize] = match config.obs_type {
            ObsType::Rgb => &[h, w, 3],
            ObsType::Grayscale => &[h, w],
            ObsType::Ram => &[RAM_SIZE],
        };
        Ok(AtariEnv {
            id: id.to_string(),
            obs_space: Space::Box(BoxSpace::uniform(0.0, 255.0, shape, DType::Uint8)),
            act_space: Space::Discrete {
                n: action_set.len(),
            },
            action_set,
            config,
            rom,
            ale,
            seeder: Seeder::default(),
            started: false,
        })
    }

    /// The game's name, e.g. `Breakout`.
    pub fn game(&self) -> String {
        rom_id(&self.config.game).map_or_else(|| self.config.game.clone(), game_name)
    }

    /// The settings.
    pub fn config(&self) -> &AtariConfig {
        &self.config
    }

    /// The meaning of each action of the action space, e.g. `["NOOP", "FIRE", "RIGHT", "LEFT"]`.
    pub fn action_meanings(&self) -> Vec<&'static str> {
        self.action_set
            .iter()
            .map(|&a| ACTION_MEANINGS[a as usize])
            .collect()
    }

    /// The emulator, for the preprocessing wrappers that read the screen frame by frame.
    pub fn ale(&self) -> &Ale {
        &self.ale
    }

    /// Lives left.
    pub fn lives(&self) -> u32 {
        self.ale.lives()
    }

    /// Runs one emulator frame of action-space action `index` (already checked); returns the
    /// frame's reward.
    pub fn act_frame(&mut self, index: usize) -> f64 {
        f64::from(self.ale.act(self.action_set[index]))
    }

    /// `(terminated, truncated)` now.
    pub fn episode_end(&self) -> (bool, bool) {
        let terminated = self.ale.game_over();
        let limit = self.config.max_num_frames_per_episode;
        let truncated = !terminated && limit > 0 && self.ale.episode_frame_number() >= limit;
        (terminated, truncated)
    }

    /// Checks an action against the action space (and that the env was reset).
    pub fn check_action(&self, action: &Action) -> Result<usize, EnvError> {
        if !self.started {
            return Err(EnvError::NotReset(self.id.clone()));
        }
        discrete_action(&self.id, self.action_set.len(), action)
    }

    /// The step info: the lives left.
    pub fn info(&self) -> Info {
        Info {
            lives: Some(self.ale.lives()),
            ..Info::default()
        }
    }

    /// The current observation.
    pub fn obs(&self) -> Obs {
        let (h, w) = self.ale.screen_dims();
        let bytes = match self.config.obs_type {
            ObsType::Rgb => {
                let mut b = vec![0u8; h * w * 3];
                self.ale.rgb_into(&mut b);
                b
            }
            ObsType::Grayscale => {
                let mut b = vec![0u8; h * w];
                self.ale.grayscale_into(&mut b);
                b
            }
            ObsType::Ram => self.ale.ram().to_vec(),
        };
        bytes.iter().map(|&b| f64::from(b)).collect()
    }

    /// ale-py's `reset` without reading the screen: re-seeds on `Some(seed)`, then
    /// `reset_game`. Returns the env's own generator (for wrappers' random draws).
    pub fn reset_game(&mut self, seed: Option<u64>) {
        if let Some(s) = seed {
            let words = generate_state(s, 2);
            self.ale.reseed(&self.rom, words[1] as i32);
            self.seeder.reset(Some(u64::from(words[0])));
        }
        self.ale.reset_game();
        self.started = true;
    }

    /// The env's random generator (seeded by `reset(seed)`), for wrappers' random draws such
    /// as the no-op reset.
    pub fn rng(&mut self) -> &mut crate::seeding::EnvRng {
        self.seeder.rng()
    }
}

impl Env for AtariEnv {
    fn id(&self) -> &str {
        &self.id
    }
    fn observation_space(&self) -> &Space {
        &self.obs_space
    }
    fn action_space(&self) -> &Space {
        &self.act_space
    }
    fn reset(&mut self, seed: Option<u64>) -> (Obs, Info) {
        self.reset_game(seed);
        (self.obs(), self.info())
    }
    fn step(&mut self, action: &Action) -> Result<Step, EnvError> {
        let index = self.check_action(action)?;
        let reward: f64 = (0..self.config.frameskip)
            .map(|_| self.act_frame(index))
            .sum();
        let (terminated, truncated) = self.episode_end();
        Ok(Step {
            obs: self.obs(),
            reward,
            terminated,
            truncated,
            info: self.info(),
        })
    }
}
