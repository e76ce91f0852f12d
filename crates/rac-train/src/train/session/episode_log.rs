//! The training env's state as a replay: the seed of the episode's reset and every call made on
//! the env since, kept in each checkpoint so that a resumed run puts the env back exactly where
//! it was (the simulator state, the env's random generator, the time limit's and the episode
//! statistics' counters, an Atari game's lives and frame stack) by making the same calls again.
//!
//! This rests on what every rac env guarantees: `reset(Some(seed))` followed by the same calls
//! gives the same trajectory, bit for bit (tested per env family in rac-envs and against
//! Gymnasium). It needs no per-env state format, so it holds for every env and wrapper the
//! registry makes, MuJoCo, classic control, MinAtar and ALE alike; its cost is one env step per
//! step of the current episode (at most 1000 for MuJoCo, a few seconds for a long Atari game).
//!
//! An episode ends on a step that carries `info.episode` (a real end: for an Atari stack, the
//! last life). A reset after a lost life (`EpisodicLife`) is a `reset(None)` inside the same
//! episode and is logged as such.

use anyhow::{bail, Result};
use rac_envs::{Action, Env, Obs};
use serde::{Deserialize, Serialize};

/// The calls made on the training env since its last real reset.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EpisodeLog {
    /// The seed of the real reset that started the episode.
    pub seed: u64,
    /// Every action stepped since, in order.
    pub actions: Vec<Action>,
    /// Positions in `actions` before which a `reset(None)` was made (a lost life).
    #[serde(default)]
    pub soft_resets: Vec<usize>,
}

impl EpisodeLog {
    /// A new episode started by `reset(Some(seed))`.
    pub fn new(seed: u64) -> Self {
        EpisodeLog {
            seed,
            actions: Vec::new(),
            soft_resets: Vec::new(),
        }
    }

    /// Records a step under `action`.
    pub fn step(&mut self, action: &Action) {
        self.actions.push(action.clone());
    }

    /// Records a `reset(None)` inside the episode.
    pub fn soft_reset(&mut self) {
        self.soft_resets.push(self.actions.len());
    }

    /// Makes the logged calls on `env` again, starting with `reset(Some(seed))`, and returns the
    /// observation the next action is taken in. Any step that ends the episode early, or an
    /// env error, means the env is not the one the log was made on: an error.
    pub fn replay(&self, env: &mut impl Env) -> Result<Obs> {
        let (mut obs, _) = env.reset(Some(self.seed));
        let mut soft = self.soft_resets.iter().peekable();
        for (i, action) in self.actions.iter().enumerate() {
            while soft.next_if(|&&at| at == i).is_some() {
                env.reset(None);
            }
            let step = env.step(action).map_err(anyhow::Error::from)?;
            if step.info.episode.is_some() {
                bail!(
                    "replaying the checkpoint's episode: step {} of {} ended the episode, so the \
                     env does not behave as the one the checkpoint was made with",
                    i + 1,
                    self.actions.len()
                );
            }
            obs = step.obs;
        }
        if soft.next().is_some() {
            obs = env.reset(None).0;
        }
        Ok(obs)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rac_envs::make;
    use rac_envs::wrappers::RecordEpisodeStatistics;

    /// Steps `env` from `reset(Some(seed))` with a fixed action sequence, logging the calls.
    fn run(env: &mut impl Env, seed: u64, n: usize) -> (EpisodeLog, Obs) {
        let mut log = EpisodeLog::new(seed);
        let mut obs = env.reset(Some(seed)).0;
        for k in 0..n {
            let a = Action::Continuous(vec![((k as f64) * 0.37).sin() * 2.0]);
            log.step(&a);
            obs = env.step(&a).unwrap().obs;
        }
        (log, obs)
    }

    #[test]
    fn a_replay_puts_the_env_back_bit_for_bit() {
        let mut original = RecordEpisodeStatistics::new(make("Pendulum").unwrap());
        let (log, obs) = run(&mut original, 7, 150);
        let mut copy = RecordEpisodeStatistics::new(make("Pendulum").unwrap());
        assert_eq!(log.replay(&mut copy).unwrap(), obs);
        assert_eq!(copy.episode_length(), 150);
        assert_eq!(copy.episode_return(), original.episode_return());
        // And the futures agree: the time limit ends both at step 200 with the same return.
        for _ in 150..200 {
            let a = Action::Continuous(vec![0.5]);
            let (x, y) = (original.step(&a).unwrap(), copy.step(&a).unwrap());
            assert_eq!(x.obs, y.obs);
            assert_eq!(x.truncated, y.truncated);
        }
        assert_eq!(copy.episode_count(), 1);
    }

    #[test]
    fn a_log_that_ends_the_episode_early_is_refused() {
        let mut env = RecordEpisodeStatistics::new(make("Pendulum").unwrap());
        let (mut log, _) = run(&mut env, 1, 200);
        log.step(&Action::Continuous(vec![0.0]));
        let msg = format!(
            "{:#}",
            log.replay(&mut RecordEpisodeStatistics::new(make("Pendulum").unwrap()))
                .unwrap_err()
        );
        assert!(msg.contains("step 200 of 201 ended the episode"), "{msg}");
    }

    #[test]
    fn survives_json() {
        let mut log = EpisodeLog::new(u64::MAX);
        log.step(&Action::Continuous(vec![0.1 + 0.2, -1e-300]));
        log.soft_reset();
        log.step(&Action::Discrete(3));
        let back: EpisodeLog = serde_json::from_str(&serde_json::to_string(&log).unwrap()).unwrap();
        assert_eq!(back, log);
    }
}
