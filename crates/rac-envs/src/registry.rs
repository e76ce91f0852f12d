//! Environments by name, as `gym.make` does: `make("Hopper")` and `make("Hopper-v5")` give the
//! same env, wrapped in its `TimeLimit`; an unknown name is an error listing the known ones with
//! the nearest match.

pub use crate::atari::AtariVariant;
use crate::classic::{CartPole, MountainCarContinuous, Pendulum};
use crate::env::{Env, EnvError};
use crate::minatar::{Asterix, Breakout, Freeway, MinAtar, Seaquest, SpaceInvaders};
use crate::suggest::nearest;
use crate::wrappers::TimeLimit;
use std::sync::OnceLock;

/// What builds an env.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EnvKind {
    /// MuJoCo `Hopper-v5`.
    Hopper,
    /// MuJoCo `Walker2d-v5`.
    Walker2d,
    /// MuJoCo `HalfCheetah-v5`.
    HalfCheetah,
    /// MuJoCo `Ant-v5`.
    Ant,
    /// Classic control `Pendulum-v1`.
    Pendulum,
    /// Classic control `CartPole-v1`.
    CartPole,
    /// Classic control `MountainCarContinuous-v0`.
    MountainCarContinuous,
    /// A MinAtar game; `minimal`: the minimal action set (`-v1`).
    MinAtar {
        /// Which game.
        game: MinAtarGame,
        /// Whether the action set is the game's minimal one.
        minimal: bool,
    },
    /// A real Atari game on ALE 0.6 (`rom`: ALE's snake_case name, e.g. `ms_pacman`).
    Atari {
        /// ALE's ROM name.
        rom: &'static str,
        /// How the game is presented.
        variant: AtariVariant,
    },
}

/// The MinAtar games.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MinAtarGame {
    /// MinAtar Asterix.
    Asterix,
    /// MinAtar Breakout.
    Breakout,
    /// MinAtar Freeway.
    Freeway,
    /// MinAtar Seaquest.
    Seaquest,
    /// MinAtar Space Invaders.
    SpaceInvaders,
}

/// A registered environment (Gymnasium's `EnvSpec`).
#[derive(Debug, Clone, PartialEq)]
pub struct EnvSpec {
    /// The versioned id, e.g. `Hopper-v5`.
    pub id: &'static str,
    /// The short name, e.g. `Hopper`.
    pub name: &'static str,
    /// What builds it.
    pub kind: EnvKind,
    /// The `TimeLimit` that [`make`] applies (`None`: none, as for MinAtar).
    pub max_episode_steps: Option<usize>,
    /// Gymnasium's `reward_threshold` ("solved"), where it defines one.
    pub reward_threshold: Option<f64>,
    /// Whether the env needs the `mujoco` feature and libmujoco.
    pub needs_mujoco: bool,
    /// Whether the env needs the `atari` feature and the ROMs.
    pub needs_atari: bool,
}

impl EnvKind {
    /// Whether envs of this kind run on MuJoCo.
    pub const fn needs_mujoco(self) -> bool {
        matches!(
            self,
            Self::Hopper | Self::Walker2d | Self::HalfCheetah | Self::Ant
        )
    }
}

/// A row of [`ENV_SPECS`]: an env with a time limit (`max_episode_steps = steps`).
const fn spec(
    id: &'static str,
    name: &'static str,
    kind: EnvKind,
    steps: usize,
    threshold: Option<f64>,
) -> EnvSpec {
    EnvSpec {
        id,
        name,
        kind,
        max_episode_steps: Some(steps),
        reward_threshold: threshold,
        needs_mujoco: kind.needs_mujoco(),
        needs_atari: false,
    }
}

/// A row of [`ENV_SPECS`]: a MinAtar game as the `minatar` package registers it (no time limit,
/// no reward threshold); `minimal`: the minimal action set (`-v1`).
const fn minatar(
    id: &'static str,
    name: &'static str,
    game: MinAtarGame,
    minimal: bool,
) -> EnvSpec {
    EnvSpec {
        id,
        name,
        kind: EnvKind::MinAtar { game, minimal },
        max_episode_steps: None,
        reward_threshold: None,
        needs_mujoco: false,
        needs_atari: false,
    }
}

/// Every registered environment but the Atari games (see [`specs`]), one row each with
/// Gymnasium's `max_episode_steps` and `reward_threshold`. Where two versions share a short
/// name, the later one is listed first, so that the short name finds it (`gym.make` resolves an
/// unversioned id to the latest).
#[rustfmt::skip]
pub const ENV_SPECS: &[EnvSpec] = &[
    //   id                          short name                kind                            steps  threshold
    spec("Hopper-v5",                "Hopper",                 EnvKind::Hopper,                1000, Some(3800.0)),
    spec("Walker2d-v5",              "Walker2d",               EnvKind::Walker2d,              1000, None),
    spec("HalfCheetah-v5",           "HalfCheetah",            EnvKind::HalfCheetah,           1000, Some(4800.0)),
    spec("Ant-v5",                   "Ant",                    EnvKind::Ant,                   1000, Some(6000.0)),
    spec("Pendulum-v1",              "Pendulum",               EnvKind::Pendulum,               200, None),
    spec("CartPole-v1",              "CartPole",               EnvKind::CartPole,               500, Some(475.0)),
    spec("MountainCarContinuous-v0", "MountainCarContinuous",  EnvKind::MountainCarContinuous,  999, Some(90.0)),
    //      id                          short name                game                         minimal
    minatar("MinAtar/Breakout-v1",      "MinAtar/Breakout",       MinAtarGame::Breakout,       true),
    minatar("MinAtar/Breakout-v0",      "MinAtar/Breakout",       MinAtarGame::Breakout,       false),
    minatar("MinAtar/Asterix-v1",       "MinAtar/Asterix",        MinAtarGame::Asterix,        true),
    minatar("MinAtar/Asterix-v0",       "MinAtar/Asterix",        MinAtarGame::Asterix,        false),
    minatar("MinAtar/Freeway-v1",       "MinAtar/Freeway",        MinAtarGame::Freeway,        true),
    minatar("MinAtar/Freeway-v0",       "MinAtar/Freeway",        MinAtarGame::Freeway,        false),
    minatar("MinAtar/Seaquest-v1",      "MinAtar/Seaquest",       MinAtarGame::Seaquest,       true),
    minatar("MinAtar/Seaquest-v0",      "MinAtar/Seaquest",       MinAtarGame::Seaquest,       false),
    minatar("MinAtar/SpaceInvaders-v1", "MinAtar/SpaceInvaders",  MinAtarGame::SpaceInvaders,  true),
    minatar("MinAtar/SpaceInvaders-v0", "MinAtar/SpaceInvaders",  MinAtarGame::SpaceInvaders,  false),
];

/// The Atari specs: for each game ALE 0.6 knows, `<Game>` (`<Game>-dqn`),
/// `<Game>-dqn-sticky`, `<Game>NoFrameskip-v4` and `ALE/<Game>-v5`. Registered in every build
/// (so that a name is recognised and the error says which feature it needs); their strings are
/// made once and live for the program.
fn atari_specs() -> &'static [EnvSpec] {
    static SPECS: OnceLock<Vec<EnvSpec>> = OnceLock::new();
    SPECS.get_or_init(|| {
        let leak = |s: String| -> &'static str { Box::leak(s.into_boxed_str()) };
        let mut v = Vec::new();
        for &rom in crate::atari::roms::ALE_06_GAMES {
            let game = crate::atari::roms::game_name(rom);
            let dqn = leak(format!("{game}-dqn"));
            let sticky = leak(format!("{game}-dqn-sticky"));
            for (id, name, variant) in [
                (dqn, leak(game.clone()), AtariVariant::Dqn { sticky: false }),
                (sticky, sticky, AtariVariant::Dqn { sticky: true }),
                (
                    leak(format!("{game}NoFrameskip-v4")),
                    leak(format!("{game}NoFrameskip")),
                    AtariVariant::NoFrameskipV4,
                ),
                (
                    leak(format!("ALE/{game}-v5")),
                    leak(format!("ALE/{game}")),
                    AtariVariant::V5,
                ),
            ] {
                v.push(EnvSpec {
                    id,
                    name,
                    kind: EnvKind::Atari { rom, variant },
                    max_episode_steps: None,
                    reward_threshold: None,
                    needs_mujoco: false,
                    needs_atari: true,
                });
            }
        }
        v
    })
}

/// Every registered env: [`ENV_SPECS`], then the Atari games.
pub fn specs() -> impl Iterator<Item = &'static EnvSpec> {
    ENV_SPECS.iter().chain(atari_specs())
}

/// Finds a registered env by id or short name (case-insensitive).
pub fn find(name: &str) -> Result<&'static EnvSpec, EnvError> {
    let wanted = name.trim().to_ascii_lowercase();
    specs()
        .find(|s| s.id.to_ascii_lowercase() == wanted || s.name.to_ascii_lowercase() == wanted)
        .ok_or_else(|| unknown(name))
}

fn unknown(name: &str) -> EnvError {
    let candidates = specs().flat_map(|s| [s.name, s.id]);
    let suggestion =
        nearest(name, candidates).map_or(String::new(), |n| format!(" (did you mean '{n}'?)"));
    let games: Vec<String> = crate::atari::roms::ALE_06_GAMES
        .iter()
        .map(|g| crate::atari::roms::game_name(g))
        .collect();
    // A short name is listed only beside the id it resolves to (`MinAtar/Breakout` is -v1's).
    let known = ENV_SPECS
        .iter()
        .map(|s| match find(s.name) {
            Ok(owner) if owner.id == s.id => format!("{} ({})", s.name, s.id),
            _ => s.id.to_string(),
        })
        .chain([format!(
            "and Atari (ALE 0.6, cargo feature `atari`) as <Game> (<Game>-dqn), <Game>-dqn-sticky, \
             <Game>NoFrameskip-v4 and ALE/<Game>-v5 for the games {}",
            games.join(", ")
        )])
        .collect::<Vec<_>>()
        .join(", ");
    EnvError::UnknownEnv {
        name: name.to_string(),
        suggestion,
        known,
    }
}

/// The env without wrappers (Gymnasium's `env.unwrapped`): no time limit, steps go on after a
/// termination.
pub fn make_unwrapped(name: &str) -> Result<Box<dyn Env>, EnvError> {
    let spec = find(name)?;
    Ok(match spec.kind {
        EnvKind::Pendulum => Box::new(Pendulum::new()),
        EnvKind::CartPole => Box::new(CartPole::new()),
        EnvKind::MountainCarContinuous => Box::new(MountainCarContinuous::new()),
        EnvKind::Hopper | EnvKind::Walker2d | EnvKind::HalfCheetah | EnvKind::Ant => {
            make_mujoco(spec)?
        }
        EnvKind::MinAtar { game, minimal } => match game {
            MinAtarGame::Asterix => Box::new(MinAtar::new(Asterix::default(), minimal)),
            MinAtarGame::Breakout => Box::new(MinAtar::new(Breakout::default(), minimal)),
            MinAtarGame::Freeway => Box::new(MinAtar::new(Freeway::default(), minimal)),
            MinAtarGame::Seaquest => Box::new(MinAtar::new(Seaquest::default(), minimal)),
            MinAtarGame::SpaceInvaders => Box::new(MinAtar::new(SpaceInvaders::default(), minimal)),
        },
        EnvKind::Atari { rom, variant } => make_atari(spec, rom, variant)?,
    })
}

#[cfg(feature = "atari")]
fn make_atari(spec: &EnvSpec, rom: &str, variant: AtariVariant) -> Result<Box<dyn Env>, EnvError> {
    crate::atari::make(spec.id, rom, variant)
}

#[cfg(not(feature = "atari"))]
fn make_atari(
    spec: &EnvSpec,
    _rom: &str,
    _variant: AtariVariant,
) -> Result<Box<dyn Env>, EnvError> {
    Err(EnvError::Unsupported {
        env: spec.id.to_string(),
        what: "running without the ALE: this build has the `atari` cargo feature off. Run `bash scripts/setup.sh` \
               (installs cmake and the ROMs), then build with `--features atari`, e.g. \
               `cargo run -p rac-train --features atari -- --env Breakout`"
            .to_string(),
    })
}

#[cfg(feature = "mujoco")]
fn make_mujoco(spec: &EnvSpec) -> Result<Box<dyn Env>, EnvError> {
    use crate::mujoco::{MujocoEnv, Task};
    let task = match spec.kind {
        EnvKind::Hopper => Task::HOPPER,
        EnvKind::Walker2d => Task::WALKER2D,
        EnvKind::HalfCheetah => Task::HALF_CHEETAH,
        _ => Task::ANT,
    };
    Ok(Box::new(MujocoEnv::new(task)?))
}

#[cfg(not(feature = "mujoco"))]
fn make_mujoco(spec: &EnvSpec) -> Result<Box<dyn Env>, EnvError> {
    Err(EnvError::Unsupported {
        env: spec.id.to_string(),
        what: "running without MuJoCo: this build has the `mujoco` cargo feature off. Run `bash scripts/setup.sh` \
               (installs libmujoco and Gymnasium's model files), then build with default features"
            .to_string(),
    })
}

/// The env as `gym.make` gives it: wrapped in `TimeLimit(max_episode_steps)` where the spec has
/// one.
pub fn make(name: &str) -> Result<Box<dyn Env>, EnvError> {
    let spec = find(name)?;
    let env = make_unwrapped(spec.id)?;
    Ok(match spec.max_episode_steps {
        Some(steps) => Box::new(TimeLimit::new(env, steps)),
        None => env,
    })
}

/// The envs this build can make (all but the MuJoCo ones without the `mujoco` feature and the
/// Atari ones without the `atari` feature).
pub fn available() -> impl Iterator<Item = &'static EnvSpec> {
    specs()
        .filter(|s| cfg!(feature = "mujoco") || !s.needs_mujoco)
        .filter(|s| cfg!(feature = "atari") || !s.needs_atari)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_and_ids_resolve_and_typos_get_a_suggestion() {
        assert_eq!(find("Hopper").unwrap().id, "Hopper-v5");
        assert_eq!(find("hopper-v5").unwrap().id, "Hopper-v5");
        assert_eq!(find("CartPole").unwrap().id, "CartPole-v1");
        let msg = find("Hoper").unwrap_err().to_string();
        assert!(msg.contains("did you mean 'Hopper'"), "{msg}");
        assert!(msg.contains("Walker2d (Walker2d-v5)"), "{msg}");
        // The short name is shown only beside the id it resolves to.
        assert!(
            msg.contains("MinAtar/Breakout (MinAtar/Breakout-v1), MinAtar/Breakout-v0,"),
            "{msg}"
        );
        let msg = find("Walker2d-v4").unwrap_err().to_string();
        assert!(msg.contains("did you mean 'Walker2d-v5'"), "{msg}");
        assert_eq!(find("minatar/breakout").unwrap().id, "MinAtar/Breakout-v1");
        assert_eq!(
            find("MinAtar/Breakout-v0").unwrap().id,
            "MinAtar/Breakout-v0"
        );
        let msg = find("Breakout-v9999").unwrap_err().to_string();
        assert!(!msg.contains("did you mean"), "{msg}");
        // Atari names resolve in every build (making one needs the `atari` feature).
        assert_eq!(find("breakout").unwrap().id, "Breakout-dqn");
        assert_eq!(
            find("MsPacmanNoFrameskip-v4").unwrap().id,
            "MsPacmanNoFrameskip-v4"
        );
        assert_eq!(find("ale/seaquest-v5").unwrap().id, "ALE/Seaquest-v5");
        let msg = find("BreakoutNoFrameskp-v4").unwrap_err().to_string();
        assert!(
            msg.contains("did you mean 'BreakoutNoFrameskip-v4'"),
            "{msg}"
        );
        assert!(
            msg.contains("cargo feature `atari`") && msg.contains("MontezumaRevenge"),
            "{msg}"
        );
    }
}
