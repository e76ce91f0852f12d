//! MinAtar (Young and Tian, 2019): miniature Atari games on a 10x10 grid with one boolean
//! channel per kind of object, written in Rust from the rules of the paper and of the `minatar`
//! package 1.0.15 (the behavioural reference: its random-policy statistics are what the tests
//! compare with). Registered as the package registers them in Gymnasium: `MinAtar/Breakout-v0`
//! with all 6 actions, `MinAtar/Breakout-v1` with the game's minimal action set; the short name
//! `MinAtar/Breakout` is the latest version, v1, as `gym.make` resolves an unversioned id.
//!
//! Every game runs under the package's `Environment`: sticky actions (with probability 0.1 the
//! previous action is repeated; the previous action is kept across resets, as there) and
//! difficulty ramping where the game has it.

mod asterix;
mod breakout;
mod freeway;
mod seaquest;
mod space_invaders;

pub use asterix::Asterix;
pub use breakout::Breakout;
pub use freeway::Freeway;
pub use seaquest::Seaquest;
pub use space_invaders::SpaceInvaders;

use crate::env::{discrete_action, Action, Env, EnvError, Info, Obs, Step};
use crate::seeding::{EnvRng, Seeder};
use crate::spaces::{BoxSpace, DType, Space};
use rand::Rng;

/// The grid side.
pub const SIZE: usize = 10;

/// MinAtar's 6 actions: no-op, left, up, right, down, fire.
pub mod actions {
    /// Do nothing.
    pub const NOOP: usize = 0;
    /// Move left.
    pub const LEFT: usize = 1;
    /// Move up.
    pub const UP: usize = 2;
    /// Move right.
    pub const RIGHT: usize = 3;
    /// Move down.
    pub const DOWN: usize = 4;
    /// Fire.
    pub const FIRE: usize = 5;
}

/// The package's default sticky-action probability.
pub const STICKY_ACTION_PROB: f64 = 0.1;

/// A `10 x 10 x C` boolean grid, row-major `(row, column, channel)` (NumPy's layout), stored
/// as the observation vector itself (0.0 / 1.0), so that drawing a frame is one allocation.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    channels: usize,
    cells: Obs,
}

impl Grid {
    /// An empty grid with `channels` channels.
    pub fn new(channels: usize) -> Self {
        Grid {
            channels,
            cells: vec![0.0; SIZE * SIZE * channels],
        }
    }

    /// Sets cell `(row, col)` of `channel`.
    pub fn set(&mut self, row: usize, col: usize, channel: usize) {
        self.cells[(row * SIZE + col) * self.channels + channel] = 1.0;
    }

    /// Whether cell `(row, col)` of `channel` is set.
    pub fn get(&self, row: usize, col: usize, channel: usize) -> bool {
        self.cells[(row * SIZE + col) * self.channels + channel] != 0.0
    }

    /// The grid as the observation vector.
    pub fn into_obs(self) -> Obs {
        self.cells
    }
}

/// One MinAtar game's rules.
pub trait Game: Send {
    /// The game's name as the package spells it in ids, e.g. `Breakout`.
    const NAME: &'static str;
    /// Object channels of the observation.
    const CHANNELS: usize;
    /// Actions of the minimal action set (indices into the 6 actions), in the package's order.
    const MINIMAL_ACTIONS: &'static [usize];

    /// The start state of an episode (the game's random draws come from `rng`).
    fn reset(&mut self, rng: &mut EnvRng);
    /// One frame under `action` (one of the 6); returns `(reward, terminal)`. After the
    /// terminal frame it changes nothing and returns `(0, true)`.
    fn act(&mut self, action: usize, rng: &mut EnvRng) -> (f64, bool);
    /// Draws the state into `grid` (a fresh, all-false grid of `CHANNELS` channels).
    fn draw(&self, grid: &mut Grid);
}

/// A MinAtar game as a Gymnasium env.
pub struct MinAtar<G: Game> {
    id: String,
    game: G,
    action_set: Vec<usize>,
    sticky_action_prob: f64,
    last_action: usize,
    seeder: Seeder,
    started: bool,
    terminal: bool,
    obs_space: Space,
    act_space: Space,
}

impl<G: Game> MinAtar<G> {
    /// `minimal = false`: all 6 actions (`-v0`); `true`: the minimal set (`-v1`).
    pub fn new(game: G, minimal: bool) -> Self {
        Self::with_sticky_actions(game, minimal, STICKY_ACTION_PROB)
    }

    /// With another sticky-action probability (0 turns them off).
    pub fn with_sticky_actions(game: G, minimal: bool, sticky_action_prob: f64) -> Self {
        let action_set: Vec<usize> = if minimal {
            G::MINIMAL_ACTIONS.to_vec()
        } else {
            (0..6).collect()
        };
        MinAtar {
            id: format!("MinAtar/{}-v{}", G::NAME, u8::from(minimal)),
            game,
            act_space: Space::Discrete {
                n: action_set.len(),
            },
            action_set,
            sticky_action_prob,
            last_action: actions::NOOP,
            seeder: Seeder::default(),
            started: false,
            terminal: false,
            obs_space: Space::Box(BoxSpace::uniform(
                0.0,
                1.0,
                &[SIZE, SIZE, G::CHANNELS],
                DType::Bool,
            )),
        }
    }

    /// The game, for tests that set up a position by hand.
    pub fn game_mut(&mut self) -> &mut G {
        &mut self.game
    }

    /// The current observation.
    pub fn obs(&self) -> Obs {
        let mut grid = Grid::new(G::CHANNELS);
        self.game.draw(&mut grid);
        grid.into_obs()
    }
}

impl<G: Game> Env for MinAtar<G> {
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
        let rng = self.seeder.reset(seed);
        self.game.reset(rng);
        self.started = true;
        self.terminal = false;
        (self.obs(), Info::default())
    }
    fn step(&mut self, action: &Action) -> Result<Step, EnvError> {
        if !self.started {
            return Err(EnvError::NotReset(self.id.clone()));
        }
        let mut a = self.action_set[discrete_action(&self.id, self.action_set.len(), action)?];
        let rng = self.seeder.rng();
        if rng.random::<f64>() < self.sticky_action_prob {
            a = self.last_action;
        }
        self.last_action = a;
        let (reward, terminal) = self.game.act(a, rng);
        self.terminal |= terminal;
        Ok(Step {
            obs: self.obs(),
            reward,
            terminated: self.terminal,
            truncated: false,
            info: Info::default(),
        })
    }
}
