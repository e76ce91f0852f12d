//! `AutoReset`: resets the env when an episode ends, in one of Gymnasium's two autoreset modes.

use crate::env::{Action, Env, EnvError, Info, Obs, Step};
use serde::{Deserialize, Serialize};

/// When and how [`AutoReset`] starts the next episode.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AutoresetMode {
    /// The step that ends an episode also resets the env (Gymnasium's `AutoresetMode.SAME_STEP`,
    /// SB3's `DummyVecEnv`): its `obs` is the *first* observation of the new episode, the finished
    /// episode's last observation is in `info.final_obs`, and `reward`, `terminated`, `truncated`
    /// and the rest of `info` (e.g. `info.episode` from an inner `RecordEpisodeStatistics`) belong
    /// to the finished episode. The reset's own info is dropped.
    ///
    /// Use this with a replay buffer: store the transition `(obs, action, reward,
    /// next_obs = info.final_obs, terminated)` on a done step, and continue from `obs`.
    #[default]
    SameStep,
    /// The step after a done step resets the env (the default of Gymnasium 1.x vector envs,
    /// `AutoresetMode.NEXT_STEP`): the done step returns the episode's last observation as usual;
    /// the following `step` ignores its action, resets, and returns the reset observation with
    /// `reward = 0`, `terminated = false`, `truncated = false` and the reset's info. A replay
    /// buffer must skip that step's transition (it spans two episodes).
    NextStep,
}

/// Resets the inner env on its own when an episode ends, so a rollout loop can call `step`
/// forever; see [`AutoresetMode`] for the two ways. Resets it triggers use `reset(None)`, which
/// continues the random stream (Gymnasium's autoreset does not re-seed).
///
/// If the inner env already reset itself on a done step (its step carries `info.final_obs`, e.g.
/// a nested `AutoReset`), the step is passed through untouched rather than reset twice.
#[derive(Debug, Clone)]
pub struct AutoReset<E: Env> {
    env: E,
    mode: AutoresetMode,
    /// `NextStep` mode: the last step ended an episode, so the next `step` resets.
    needs_reset: bool,
}

impl<E: Env> AutoReset<E> {
    /// Same-step autoreset ([`AutoresetMode::SameStep`]).
    pub fn new(env: E) -> Self {
        Self::with_mode(env, AutoresetMode::SameStep)
    }

    /// Wraps `env` with the given autoreset mode.
    pub fn with_mode(env: E, mode: AutoresetMode) -> Self {
        AutoReset {
            env,
            mode,
            needs_reset: false,
        }
    }

    /// The autoreset mode.
    pub fn mode(&self) -> AutoresetMode {
        self.mode
    }

    inner_accessors!();
}

/// Same-step autoreset of `step`, which `env` just returned: on a done step (that the env did not
/// already autoreset), resets `env` with `reset(None)`, moves the step's obs to `info.final_obs`
/// and puts the reset observation in `obs`.
pub(crate) fn same_step_autoreset<E: Env + ?Sized>(env: &mut E, mut step: Step) -> Step {
    if step.done() && step.info.final_obs.is_none() {
        let (first_obs, _reset_info) = env.reset(None);
        step.info.final_obs = Some(std::mem::replace(&mut step.obs, first_obs));
    }
    step
}

impl<E: Env> Env for AutoReset<E> {
    forward_env!(all but reset and step);
    fn reset(&mut self, seed: Option<u64>) -> (Obs, Info) {
        self.needs_reset = false;
        self.env.reset(seed)
    }
    fn step(&mut self, action: &Action) -> Result<Step, EnvError> {
        match self.mode {
            AutoresetMode::SameStep => {
                let step = self.env.step(action)?;
                Ok(same_step_autoreset(&mut self.env, step))
            }
            AutoresetMode::NextStep if self.needs_reset => {
                self.needs_reset = false;
                let (obs, info) = self.env.reset(None);
                Ok(Step {
                    obs,
                    reward: 0.0,
                    terminated: false,
                    truncated: false,
                    info,
                })
            }
            AutoresetMode::NextStep => {
                let step = self.env.step(action)?;
                self.needs_reset = step.done() && step.info.final_obs.is_none();
                Ok(step)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wrappers::test_env::CounterEnv;
    use crate::wrappers::{RecordEpisodeStatistics, TimeLimit};

    fn act() -> Action {
        Action::Continuous(vec![0.5, 0.5])
    }

    #[test]
    fn same_step_resets_at_once_and_keeps_final_obs_and_stats() {
        let mut env = AutoReset::new(RecordEpisodeStatistics::new(CounterEnv::new(3)));
        assert_eq!(env.mode(), AutoresetMode::SameStep);
        let (first, _) = env.reset(Some(7));
        assert_eq!(first[..2], [0.0, 7.0]);
        for episode in 0..3 {
            for t in 1..=3usize {
                let step = env.step(&act()).expect("valid action");
                assert!(
                    (step.reward - t as f64).abs() <= 1e-12,
                    "reward of step {t}"
                );
                if t < 3 {
                    assert!(
                        !step.done()
                            && step.info.final_obs.is_none()
                            && step.info.episode.is_none()
                    );
                    assert_eq!(step.obs[0], t as f64);
                } else {
                    assert!(step.terminated && !step.truncated, "episode {episode}");
                    // The finished episode's last obs, then the new episode's first.
                    assert_eq!(step.info.final_obs.as_ref().map(|o| o[0]), Some(3.0));
                    assert_eq!(step.obs[0], 0.0);
                    let stats = step
                        .info
                        .episode
                        .expect("episode stats survive the autoreset");
                    assert!((stats.ret - 6.0).abs() <= 1e-12 && stats.length == 3);
                }
            }
        }
        // One explicit reset plus one autoreset per episode.
        assert_eq!(env.inner().inner().resets, 4);
    }

    #[test]
    fn same_step_autoreset_continues_the_random_stream() {
        let mut env = AutoReset::new(CounterEnv::new(1));
        let mut reference = CounterEnv::new(1);
        env.reset(Some(5));
        reference.reset(Some(5));
        let step = env.step(&act()).expect("valid action");
        let (next_first, _) = reference.reset(None);
        assert_eq!(step.obs, next_first, "autoreset must use reset(None)");
    }

    #[test]
    fn next_step_resets_on_the_following_step_and_ignores_its_action() {
        let mut env = AutoReset::with_mode(
            TimeLimit::new(CounterEnv::new(100), 2),
            AutoresetMode::NextStep,
        );
        env.reset(Some(0));
        let s1 = env.step(&act()).expect("valid action");
        let s2 = env.step(&act()).expect("valid action");
        assert!(!s1.done() && s2.truncated && !s2.terminated);
        assert_eq!(
            s2.obs[0], 2.0,
            "the done step returns the episode's last obs"
        );
        assert_eq!(s2.info.final_obs, None);
        // The action is ignored: even an invalid one is not an error here.
        let s3 = env
            .step(&Action::Discrete(99))
            .expect("the reset step ignores the action");
        assert_eq!(s3.obs[0], 0.0);
        assert_eq!(
            (s3.reward, s3.terminated, s3.truncated),
            (0.0, false, false)
        );
        let s4 = env.step(&act()).expect("valid action");
        assert_eq!(s4.obs[0], 1.0);
        assert!(!s4.done());
        assert_eq!(env.inner().inner().resets, 2);
    }

    #[test]
    fn explicit_reset_clears_a_pending_next_step_reset() {
        let mut env = AutoReset::with_mode(CounterEnv::new(1), AutoresetMode::NextStep);
        env.reset(Some(0));
        assert!(env.step(&act()).expect("valid action").terminated);
        env.reset(Some(1));
        let step = env.step(&act()).expect("valid action");
        assert!(
            step.terminated && (step.reward - 1.0).abs() <= 1e-12,
            "a real step, not a reset step"
        );
    }

    #[test]
    fn nested_autoreset_does_not_reset_twice() {
        let mut env = AutoReset::new(AutoReset::new(CounterEnv::new(1)));
        env.reset(Some(0));
        let step = env.step(&act()).expect("valid action");
        assert!(step.info.final_obs.is_some());
        assert_eq!(env.inner().inner().resets, 2);
    }
}
