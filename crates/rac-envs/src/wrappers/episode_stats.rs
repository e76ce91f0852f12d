//! `RecordEpisodeStatistics`: the return, length and duration of each episode, in `info.episode`.

use crate::env::{Action, Env, EnvError, EpisodeStatistics, Info, Obs, Step};
use std::time::Instant;

/// Accumulates the undiscounted return and the length of the current episode, and on the step
/// where `terminated || truncated` puts them in `info.episode` (Gymnasium's
/// `RecordEpisodeStatistics`, whose `info["episode"]` holds `r`, `l` and `t`; here `ret`,
/// `length` and `time_s`, the wall-clock seconds since the episode's reset).
///
/// The accumulators restart on `reset` and also right after a done step, so the statistics stay
/// per-episode even when an `AutoReset` inside this wrapper resets the env without calling this
/// wrapper's `reset`. Place it *inside* `AutoReset` (`AutoReset<RecordEpisodeStatistics<_>>`) in
/// `NextStep` mode, otherwise the extra reset step would count as a step of the next episode.
/// An `info.episode` set further inside is overwritten (Gymnasium raises an error instead),
/// except when the wrapped env [`Env::reports_episodes`]: then every step passes through as it
/// is (the Atari stacks record the raw game below their reward clipping and life episodes, as
/// SB3's `Monitor` sits below its `AtariWrapper`).
#[derive(Debug, Clone)]
pub struct RecordEpisodeStatistics<E: Env> {
    env: E,
    episode_return: f64,
    episode_length: usize,
    episode_start: Instant,
    episode_count: usize,
}

impl<E: Env> RecordEpisodeStatistics<E> {
    /// Wraps `env`.
    pub fn new(env: E) -> Self {
        RecordEpisodeStatistics {
            env,
            episode_return: 0.0,
            episode_length: 0,
            episode_start: Instant::now(),
            episode_count: 0,
        }
    }

    /// The return accumulated so far in the current episode.
    pub fn episode_return(&self) -> f64 {
        self.episode_return
    }
    /// The steps taken so far in the current episode.
    pub fn episode_length(&self) -> usize {
        self.episode_length
    }
    /// How many episodes have finished since the wrapper was made.
    pub fn episode_count(&self) -> usize {
        self.episode_count
    }

    inner_accessors!();

    fn restart(&mut self) {
        self.episode_return = 0.0;
        self.episode_length = 0;
        self.episode_start = Instant::now();
    }
}

impl<E: Env> Env for RecordEpisodeStatistics<E> {
    forward_env!(
        id,
        observation_space,
        action_space,
        set_state,
        max_episode_steps
    );
    /// Always: this wrapper puts the statistics on the steps that end an episode.
    fn reports_episodes(&self) -> bool {
        true
    }
    fn reset(&mut self, seed: Option<u64>) -> (Obs, Info) {
        let out = self.env.reset(seed);
        self.restart();
        out
    }
    fn step(&mut self, action: &Action) -> Result<Step, EnvError> {
        let mut step = self.env.step(action)?;
        if self.env.reports_episodes() {
            if step.info.episode.is_some() {
                self.episode_count += 1;
            }
            return Ok(step);
        }
        self.episode_return += step.reward;
        self.episode_length += 1;
        if step.done() {
            step.info.episode = Some(EpisodeStatistics {
                ret: self.episode_return,
                length: self.episode_length,
                time_s: self.episode_start.elapsed().as_secs_f64(),
            });
            self.episode_count += 1;
            self.restart();
        }
        Ok(step)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wrappers::test_env::CounterEnv;
    use crate::wrappers::TimeLimit;

    fn act() -> Action {
        Action::Continuous(vec![1.0, -1.0])
    }

    #[test]
    fn reports_return_and_length_on_the_last_step_only() {
        // Rewards are 1, 2, ..., k: an episode of k steps returns k (k + 1) / 2.
        let mut env = RecordEpisodeStatistics::new(CounterEnv::new(4));
        env.reset(Some(1));
        for t in 1..=4 {
            let step = env.step(&act()).expect("valid action");
            if t < 4 {
                assert_eq!(step.info.episode, None, "step {t}");
            } else {
                let stats = step.info.episode.expect("stats on the done step");
                assert!(
                    (stats.ret - 10.0).abs() <= 1e-12,
                    "return {} != 10 (tol 1e-12)",
                    stats.ret
                );
                assert_eq!(stats.length, 4);
                assert!(stats.time_s >= 0.0 && stats.time_s.is_finite());
            }
        }
        assert_eq!(env.episode_count(), 1);
    }

    #[test]
    fn resets_on_reset_and_counts_truncated_episodes() {
        let mut env = RecordEpisodeStatistics::new(TimeLimit::new(CounterEnv::new(100), 3));
        env.reset(Some(0));
        env.step(&act()).expect("valid action");
        assert_eq!(env.episode_length(), 1);
        env.reset(None);
        assert_eq!((env.episode_return(), env.episode_length()), (0.0, 0));
        let mut last = None;
        for _ in 0..3 {
            last = Some(env.step(&act()).expect("valid action"));
        }
        let stats = last
            .and_then(|s| s.info.episode)
            .expect("stats on the truncated step");
        assert!(
            (stats.ret - 6.0).abs() <= 1e-12,
            "return {} != 6 (tol 1e-12)",
            stats.ret
        );
        assert_eq!(stats.length, 3);
        assert_eq!(env.max_episode_steps(), Some(3));
    }
}
